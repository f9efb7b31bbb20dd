# Issue 20 (first part): the aiding-sensor worlds. INS alone, the strapdown filters with and
# without the learned magnetometer bias, and the autopilot-class air-data EKF (no VDM), racetrack_outage (300 s GPS outage after 60 s of GPS),
# moderate wind, 10 seeds, 0 and 10 % VDM error, industrial and tactical IMUs, in the `ideal`
# world (today's sensors) and the `calibrated` and `uncalibrated` ones (per-run calibration
# residuals of magnetometer, pitot and vanes: man_sim/sensors/aiding.yaml). The truth is still
# the VDM's own linear model (issue 20's `truth` axis is not built yet).
# 10 seeds x 2 grades x 3 worlds x (1 + 6 x 2) = 780 runs.
name: realism
description: Strapdown filters, the air-data EKF and INS alone in the ideal, calibrated and uncalibrated aiding-sensor worlds, 300 s GPS outage in moderate wind (10 seeds)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
grid:
  architecture: [ins, airspeed_altimeter, wind, mag, full, full_learn, airdata_ekf]
  imu_grade: [industrial, tactical]
  vdm_error: [0, 10]
  wind: [moderate]
  aiding: [ideal, calibrated, uncalibrated]
  truth: [linear]
outputs:
  tables: [vdm_error, imu_grade]
  metrics: [vel_drift, hpos_drift, att_err]
  stats: [mean, p50, p90]
  threshold_m: 200
  plots: [bars_per_grade]
