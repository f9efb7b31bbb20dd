# Issue 11: the Aerosonde and the Skywalker X8 flying wing side by side, for the thesis
# architectures and every architecture of the registry, after 60 s of GPS and a 300 s outage,
# in calm air and moderate wind, industrial IMU, exact VDM (each aircraft's own XML), 5 seeds.
# 2 aircraft x 2 winds x 5 seeds x (INS alone + floor + 12 filters) = 280 runs.
name: aircraft
description: Aerosonde and Skywalker X8 side by side, every MAN architecture (industrial IMU, 300 s outage, calm and moderate wind)
scenarios: [racetrack_outage]
seeds: 5
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  aircraft: [aerosonde, skywalker_x8]
  architecture: [ins, floor, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter, baseline, airspeed, altimeter, airspeed_altimeter, bias, wind, mag, full]
  imu_grade: [industrial]
  vdm_error: [0]
  wind: [calm, moderate]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, hpos_drift, alt_drift, att_err, nees]
  plots: [bars_per_grade]
