# Issue 10, point 5: the full filter against INS alone in calm air and in moderate turbulence
# alone (no steady wind, shear or gust), every IMU grade, 10 seeds, 0 % VDM error, 300 s outage
# after 60 s of GPS: full must never be worse than INS alone on any metric.
# 10 seeds x 4 grades x 2 winds x 2 = 160 runs.
name: never_worse
description: Full filter vs INS alone in calm air and in turbulence alone (300 s outage, 0 % VDM error, 10 seeds)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  architecture: [ins, full]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0]
  wind: [calm, turbulence]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, alt_drift, hpos_drift, att_err, vel_drift_max, hpos_drift_max, att_err_max]
  plots: [drift_vs_time, bars_per_grade]
