# Sensitivity to the VDM's aerodynamic-coefficient error (thesis ch. 4): every coefficient
# scaled by 1 +- e/100 with a random sign per coefficient and run, industrial-grade IMU, calm air,
# 300 s racetrack from an exact start. The thesis formulation beside the strapdown filters, which
# are told the error they face (their force-measurement noise grows with it).
# 5 seeds x (INS alone + 6 filters x 5 errors) = 155 runs.
name: vdm_error
description: Drift vs VDM coefficient error (0-30 %), industrial IMU, calm air, 300 s racetrack
scenarios: [racetrack]
seeds: 5
study_seed: 2026
# The thesis' world: aiding sensors with no calibration residual and the VDM the truth's own
# model (its numbers stay bit for bit).
grid:
  architecture: [ins, thesis_baseline, thesis_airspeed_altimeter, baseline, airspeed_altimeter, bias, full]
  imu_grade: [industrial]
  vdm_error: [0, 5, 10, 20, 30]
  wind: [calm]
  aiding: [ideal]
  truth: [linear]
vdm: {mode: random_sign}
outputs:
  tables: [vdm_error]
  metrics: [vel_drift, alt_drift, hpos_drift, att_err]
  plots: [drift_vs_time, drift_vs_vdm_error]
