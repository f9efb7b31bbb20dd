# The grid of realism_targets.yaml in the ideal + linear world: aiding sensors with no
# calibration residual, and the VDM the truth's own model. The cost-free reference beside
# each of issue 20's targets. 420 runs.
name: realism_targets_ideal
description: The grid of realism_targets in the ideal + linear world (the cost-free reference beside each target), 300 s GPS outage, calm and moderate wind (10 seeds)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
grid:
  architecture: [ins, baseline, full, airdata_ekf]
  imu_grade: [consumer, industrial, tactical]
  vdm_error: [0, 10]
  wind: [calm, moderate]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [vdm_error, imu_grade]
  metrics: [vel_drift, hpos_drift, att_err]
  stats: [mean, p50, p90]
  threshold_m: 150
  plots: [bars_per_grade]
