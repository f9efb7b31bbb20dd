# The thesis-style comparison from an exact start: the thesis' four architectures (thesis
# formulation, man-sim preset) against INS alone, GPS denied from t = 0 (both start from the truth),
# five-minute racetrack in calm air, exact VDM. This was the main job until issue 10 and keeps its
# numbers (e.g. consumer velocity drift 301 / 33.3 / 21.8 m/s for INS alone / baseline /
# airspeed + altimeter). 5 seeds x 4 grades x 5 = 100 runs, about a minute on 2 cores.
name: imu_grades_truth
description: Thesis MAN architectures vs INS alone by IMU grade from an exact start (calm air, 0 % VDM error, 300 s racetrack, GPS denied from t = 0)
scenarios: [racetrack]
seeds: 5
study_seed: 2026
# The thesis' world: aiding sensors with no calibration residual and the VDM the truth's own
# model (its numbers stay bit for bit).
grid:
  architecture: [ins, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0]
  wind: [calm]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [imu_grade]
  plots: [drift_vs_time, bars_per_grade]
