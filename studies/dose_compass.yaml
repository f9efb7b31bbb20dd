# Issue 20's first dose of reality: the ideal world (aiding, linear truth) plus one error, a
# magnetometer hard-iron residual of (600, -500, 400) nT (about 1.7 deg of heading), known to
# no filter but through the calibrated preset's statistics it is not told. Before issue 20,
# `full` went from 1.1 m/s / 135 m to 7-17 m/s / 1-2.8 km with NEES 100-260 under it.
# 5 architectures x 2 grades x 5 seeds = 50 runs.
name: dose_compass
description: Issue 20's compass dose - a hard-iron residual of (600, -500, 400) nT alone, ideal aiding otherwise, linear truth, moderate wind, 300 s outage (5 seeds)
scenarios: [racetrack_outage]
seeds: 5
study_seed: 2026
grid:
  architecture: [ins, mag, full, full_learn, airdata_ekf]
  imu_grade: [industrial, tactical]
  vdm_error: [0]
  wind: [moderate]
  aiding: [ideal]
  truth: [linear]
sensors: {mag: {bias: [600.0, -500.0, 400.0]}}
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, hpos_drift, att_err]
  stats: [mean]
  plots: []
