# Every architecture of the registry against INS alone on every shipped sortie (racetrack,
# figure-eight, survey lawnmower, manoeuvres), industrial IMU, calm air, exact VDM, exact start.
# 4 scenarios x 3 seeds x 13 = 156 runs.
name: architectures
description: All MAN architectures on all four sorties (industrial IMU, calm air, 0 % VDM error)
scenarios: [racetrack, figure8, survey, manoeuvres]
seeds: 3
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  architecture: [ins, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter, baseline, airspeed, altimeter, airspeed_altimeter, bias, wind, mag, full]
  imu_grade: [industrial]
  vdm_error: [0]
  wind: [calm]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, alt_drift, hpos_drift, att_err]
  plots: [drift_vs_time, bars_per_grade]
