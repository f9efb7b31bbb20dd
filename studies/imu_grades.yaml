# The main job: velocity and altitude drift of every MAN architecture against INS alone, per
# IMU grade, over five-minute GPS-denied racetrack sorties in calm air with an exact VDM
# (thesis ch. 4 comparison). 5 seeds x 4 grades x (INS alone + 4 architectures) = 100 runs,
# about a minute on 2 cores.
name: imu_grades
description: MAN architectures vs INS alone by IMU grade (calm air, 0 % VDM error, 300 s racetrack)
scenarios: [racetrack]
seeds: 5
study_seed: 2026
grid:
  architecture: [ins, baseline, airspeed, altimeter, airspeed_altimeter]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0]
  wind: [calm]
outputs:
  tables: [imu_grade]
  plots: [drift_vs_time, bars_per_grade]
