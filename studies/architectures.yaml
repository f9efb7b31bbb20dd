# The four MAN architectures against INS alone on every shipped sortie (racetrack,
# figure-eight, survey lawnmower, manoeuvres), industrial IMU, calm air, exact VDM.
# 4 scenarios x 3 seeds x 5 = 60 runs.
name: architectures
description: MAN architectures on all four sorties (industrial IMU, calm air, 0 % VDM error)
scenarios: [racetrack, figure8, survey, manoeuvres]
seeds: 3
study_seed: 2026
grid:
  architecture: [ins, baseline, airspeed, altimeter, airspeed_altimeter]
  imu_grade: [industrial]
  vdm_error: [0]
  wind: [calm]
outputs:
  tables: [imu_grade]
  plots: [drift_vs_time, bars_per_grade]
