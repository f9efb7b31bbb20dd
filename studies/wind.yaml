# Wind sensitivity after 60 s of GPS and a 300 s outage: calm air, moderate turbulence alone, and
# the scenario's steady wind, shear and gust with light, moderate and severe MIL-F-8785C Dryden
# turbulence. The strapdown filters are told the wind the study sets (its Dryden sigma and L, the
# steady wind through the shear law); the thesis filter assumes zero wind, as published.
# 5 winds x 5 seeds x 6 = 150 runs.
name: wind
description: Drift in calm air, turbulence alone and light/moderate/severe wind (industrial IMU, 0 % VDM error, 300 s outage)
scenarios: [racetrack_outage]
seeds: 5
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  architecture: [ins, floor, thesis_baseline, baseline, wind, full]
  imu_grade: [industrial]
  vdm_error: [0]
  wind: [calm, turbulence, light, moderate, severe]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, alt_drift, hpos_drift, att_err]
  plots: [drift_vs_time, bars_per_grade]
