# Issue 20's second dose of reality: the ideal aiding world over a truth with the terms the
# linear VDM lacks (the induced drag of the parabolic polar and the stall blend:
# man_sim/flight/truth_model.py), the filter told 0 or 10 % coefficient error. Before issue 20,
# `full` told 0 % went to 9.9 m/s / 1.7 km (industrial) and 8.3 m/s / 1.3 km (tactical) under it.
# 6 architectures x 2 grades x 2 told errors x 5 seeds = 120 runs (INS alone once per grade).
name: dose_drag
description: Issue 20's model dose - a truth with an induced drag and stall the VDM lacks, ideal aiding, 0 and 10 % told coefficient error, moderate wind, 300 s outage (5 seeds)
scenarios: [racetrack_outage]
seeds: 5
study_seed: 2026
grid:
  architecture: [ins, wind, mag, full, full_learn, airdata_ekf]
  imu_grade: [industrial, tactical]
  vdm_error: [0, 10]
  wind: [moderate]
  aiding: [ideal]
  truth: [nonlinear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, hpos_drift, att_err]
  stats: [mean]
  plots: []
