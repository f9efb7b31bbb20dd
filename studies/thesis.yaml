# The full thesis grid, in the thesis formulation (eq. 2.35-2.41): every MAN architecture x automotive, industrial and tactical IMUs x
# 0/5/10/20/30 % VDM coefficient error x 10 seeds, plus INS alone, over five-minute calm-air
# racetrack sorties. 10 x 3 x (1 + 4 x 5) = 630 runs (600 filter runs).
name: thesis
description: Full grid - architecture x IMU grade x VDM error x 10 seeds, plus INS alone (300 s racetrack, calm air)
scenarios: [racetrack]
seeds: 10
study_seed: 2026
# The thesis' world: aiding sensors with no calibration residual and the VDM the truth's own
# model (its numbers stay bit for bit).
grid:
  architecture: [ins, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter]
  imu_grade: [automotive, industrial, tactical]
  vdm_error: [0, 5, 10, 20, 30]
  wind: [calm]
  aiding: [ideal]
  truth: [linear]
vdm: {mode: random_sign}
outputs:
  tables: [imu_grade, vdm_error]
  plots: [drift_vs_time, drift_vs_vdm_error, bars_per_grade]
