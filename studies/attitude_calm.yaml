# Issue 10, point 2: attitude of every architecture against INS alone after 60 s of GPS and a
# 300 s outage in calm air, every IMU grade, 10 seeds, 0 % VDM error (the moderate-wind half is
# outage_wind.yaml). 10 seeds x 4 grades x (INS alone + 12 filters) = 520 runs.
name: attitude_calm
description: Attitude error of every MAN architecture vs INS alone, 300 s outage in calm air (10 seeds, 0 % VDM error)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  architecture: [ins, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter, baseline, airspeed, altimeter, airspeed_altimeter, bias, wind, mag, full]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0]
  wind: [calm]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [imu_grade]
  metrics: [att_err, vel_drift, hpos_drift, alt_drift]
  plots: [bars_per_grade]
