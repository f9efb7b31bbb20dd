# Sensitivity to the VDM's aerodynamic-coefficient error (thesis ch. 4): every coefficient
# scaled by 1 +- e/100 with a random sign per coefficient and run, industrial-grade IMU,
# calm air, 300 s racetrack. 5 seeds x (INS alone + 4 architectures x 5 errors) = 105 runs.
name: vdm_error
description: Drift vs VDM coefficient error (0-30 %), industrial IMU, calm air, 300 s racetrack
scenarios: [racetrack]
seeds: 5
study_seed: 2026
grid:
  architecture: [ins, baseline, airspeed, altimeter, airspeed_altimeter]
  imu_grade: [industrial]
  vdm_error: [0, 5, 10, 20, 30]
  wind: [calm]
vdm: {mode: random_sign}
outputs:
  tables: [vdm_error]
  plots: [drift_vs_time, drift_vs_vdm_error]
