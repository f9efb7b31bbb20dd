# Issue 21, point 3: the moment rows (the VDM's angular acceleration against the gyros'
# differenced rates) added to `full`, in the default world (calibrated aiding, nonlinear
# truth), calm and moderate wind, the three grades the realism targets name, 0 % VDM error told.
# 3 architectures x 3 grades x 2 winds x 10 seeds = 180 runs.
name: moments
description: Issue 21's moment rows - full against full_moments (the VDM's angular acceleration against the gyros' differenced rates), INS alone beside them, calibrated + nonlinear, calm and moderate wind, 300 s outage (10 seeds)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
grid:
  architecture: [ins, full, full_moments]
  imu_grade: [consumer, industrial, tactical]
  vdm_error: [0]
  wind: [calm, moderate]
  aiding: [calibrated]
  truth: [nonlinear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, hpos_drift, att_err]
  stats: [mean, p50, p90]
  plots: [bars_per_grade]
