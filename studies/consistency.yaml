# Filter consistency (issue 10, point 3): the strapdown baseline and full filters after 60 s of
# GPS and a 300 s outage, in calm air and moderate wind, every IMU grade, 0 and 10 % VDM error
# (the filters are told the error), 10 seeds. Tables: NEES per state (full 9x9 navigation
# covariance, mean over the outage; 1 = consistent) and the worst-axis fraction of velocity and
# attitude samples inside +-3 sigma; the nees_vs_time figures show the mean NEES with its 95 %
# chi-square band. 10 seeds x 4 grades x 2 winds x (INS alone + 2 x 2) = 400 runs.
name: consistency
description: NEES and 3-sigma containment of the strapdown baseline and full filters (300 s outage, calm and moderate wind, 0/10 % VDM error)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  architecture: [ins, baseline, full]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0, 10]
  wind: [calm, moderate]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [vdm_error]
  metrics: [nees, in3s_vel, in3s_att, vel_drift, hpos_drift, att_err]
  plots: [nees_vs_time]
