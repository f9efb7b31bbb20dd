# The main job: the thesis' four MAN architectures (in the thesis' own formulation, eq. 2.35-2.41),
# the full strapdown filter (default formulation: bias, gyro scale, wind, magnetometer, air data,
# and the VDM's model-error block) and the autopilot-class air-data EKF (no VDM) against INS
# alone, per IMU grade, after 60 s of GPS and a 300 s GPS outage, in calm air and in moderate wind
# (MIL-F-8785C moderate Dryden + the scenario's 4 m/s steady wind, shear, gust), in the default
# world (man_sim/study/spec.py: DEFAULT_WORLD): aiding sensors after a good calibration and a
# truth with the induced drag the VDM lacks. INS alone and the thesis filters start from the
# 15-state GPS/INS EKF at the outage (the thesis' initialisation); the strapdown filters fuse GPS
# themselves before the outage. 0 % VDM coefficient error.
# 5 seeds x 4 grades x 2 winds x (INS alone + 4 thesis + full + air-data EKF) = 280 runs, about
# 2-3 min on 2 cores.
name: imu_grades
description: Thesis MAN architectures, the full filter and the air-data EKF vs INS alone by IMU grade, calibrated aiding over the nonlinear truth (300 s GPS outage after GPS/INS, calm and moderate wind, 0 % VDM error)
scenarios: [racetrack_outage]
seeds: 5
study_seed: 2026
grid:
  architecture: [ins, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter, full, airdata_ekf]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0]
  wind: [calm, moderate]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, alt_drift, hpos_drift, att_err]
  plots: [drift_vs_time, bars_per_grade]
