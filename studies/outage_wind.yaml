# Issue 10, point 5: 300 s GPS outage after 60 s of GPS on the racetrack, in moderate wind
# (moderate Dryden, sigma about 2 m/s, plus the scenario's steady wind, shear and gust: about
# 8.5 m/s mean at 100 m AGL), 10 seeds, 0 and 10 % VDM error, every IMU grade. Every architecture
# of the registry - the thesis formulation and the strapdown one - against INS alone and the
# air-data floor (true attitude, airspeed and vanes, wind = mean of the GPS phase).
# 10 seeds x 4 grades x (2 references + 12 filters x 2 errors) = 1040 runs.
name: outage_wind
description: Every MAN architecture vs INS alone and the air-data floor, 300 s GPS outage in moderate wind (0/10 % VDM error, 10 seeds)
scenarios: [racetrack_outage]
seeds: 10
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid:
  architecture: [ins, floor, thesis_baseline, thesis_airspeed, thesis_altimeter, thesis_airspeed_altimeter, baseline, airspeed, altimeter, airspeed_altimeter, bias, wind, mag, full]
  imu_grade: [consumer, automotive, industrial, tactical]
  vdm_error: [0, 10]
  wind: [moderate]
  aiding: [ideal]
  truth: [linear]
outputs:
  tables: [vdm_error, outage]
  metrics: [vel_drift, hpos_drift, alt_drift, att_err]
  stats: [mean, p50, p90]
  threshold_m: 200
  plots: [drift_vs_time, bars_per_grade, drift_vs_outage]
