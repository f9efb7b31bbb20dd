# Wind sensitivity: calm air and MIL-F-8785C Dryden turbulence of light, moderate and severe
# intensity (the VDM assumes zero wind, as in GPS denial). The sortie's steady wind, shear and
# gust blocks stay as the scenario has them when the turbulence is switched on.
# 4 winds x 5 seeds x 5 = 100 runs.
name: wind
description: Drift in calm air and light/moderate/severe turbulence (industrial IMU, 0 % VDM error)
scenarios: [racetrack]
seeds: 5
study_seed: 2026
grid:
  architecture: [ins, baseline, airspeed, altimeter, airspeed_altimeter]
  imu_grade: [industrial]
  vdm_error: [0]
  wind: [calm, light, moderate, severe]
outputs:
  tables: [imu_grade]
  plots: [drift_vs_time, bars_per_grade]
