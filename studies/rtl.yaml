# Issue 22, point 5: home through GPS denial, ArduPilot's Deadreckoning autotest on our UAV
# (scenarios/rtl_denied.yaml: a loiter 700 m from home in a 10 m/s west wind, GPS cut at 120 s,
# return to launch and a 5 min loiter over home with GPS still off). Each run's own filter flies
# the aircraft (guidance: {source: nav}); INS alone and the references fly on the truth while GPS
# is up and on their own estimate from the cut. In the default world (calibrated aiding, a truth
# with induced drag). Pass: the estimate within 150 m of the truth all the way after the cut
# (300 m for a filter without airspeed), the autotest's limits; the table gives the pass rates
# with their 95 % Wilson intervals and the miss distance of the loiter over home.
# 30 seeds (the autotest's 30-run habit) x 6 x 2 = 360 runs.
name: rtl
description: Return to launch through GPS denial (ArduPilot's Deadreckoning protocol), each filter flying the aircraft, 30 seeds
scenarios: [rtl_denied]
seeds: 30
study_seed: 2026
grid:
  architecture: [ins, baseline, airspeed_altimeter, wind, full, airdata_ekf]
  imu_grade: [industrial, tactical]
  aiding: [calibrated]
  truth: [nonlinear]
outputs:
  tables: [imu_grade]
  metrics: [vel_drift, hpos_drift]
  stats: [mean, p90]
  plots: [rtl_tracks]
