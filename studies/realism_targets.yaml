# Issue 20, point 6: the targets, in the target world - calibrated aiding sensors
# (man_sim/sensors/aiding.yaml) and a truth richer than the VDM (the induced drag
# C_L^2/(pi e AR) the VDM lacks: man_sim/flight/truth_model.py), for the three filters the
# targets name, every grade they name, calm and moderate wind, 0 and 10 % VDM error told.
# realism_targets_ideal.yaml is the same grid in the ideal + linear world, the cost-free
# reference beside every target.
# 10 seeds x 3 grades x 2 winds x (1 + 3 x 2) = 420 runs.
name: realism_targets
description: Issue 20's targets - full, baseline and the air-data EKF against INS alone, calibrated aiding over the nonlinear truth, 300 s GPS outage, calm and moderate wind (10 seeds)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
grid:
  architecture: [ins, baseline, full, airdata_ekf]
  imu_grade: [consumer, industrial, tactical]
  vdm_error: [0, 10]
  wind: [calm, moderate]
  aiding: [calibrated]
  truth: [nonlinear]
outputs:
  tables: [vdm_error, imu_grade]
  metrics: [vel_drift, hpos_drift, att_err]
  stats: [mean, p50, p90]
  threshold_m: 150
  plots: [bars_per_grade]
