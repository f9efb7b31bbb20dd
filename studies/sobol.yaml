# Issue 12: Sobol' indices (SALib, Saltelli sampling, first and total order) of the eight VDM
# groups (one draw scales every member) and five sensor / timing errors, for the full filter
# with an industrial IMU, 300 s outage in moderate wind. Thrust and mass/inertia +-10 %: the
# thrust group scales S_prop, C_prop and k_motor together, so T changes roughly as (1+x)^4.
# D = 13, N = 128: 128 x 15 = 1920 runs. The filter is told the ranges' RMS, not the draws
# (man_sim.study.design.told).
name: sobol
description: Sobol' indices of the VDM groups and sensor errors (full MAN filter, industrial IMU, moderate wind, 300 s outage)
scenarios: [racetrack_outage]
seeds: 1
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid: {architecture: [full], imu_grade: [industrial], vdm_error: [0], wind: [moderate], aiding: [ideal], truth: [linear]}
design: {method: sobol, samples: 128, second_order: false, seed: 7}
parameters:
  group.lift: {relative: [-0.2, 0.2]}
  group.drag: {relative: [-0.2, 0.2]}
  group.side_force: {relative: [-0.2, 0.2]}
  group.roll_moment: {relative: [-0.2, 0.2]}
  group.pitch_moment: {relative: [-0.2, 0.2]}
  group.yaw_moment: {relative: [-0.2, 0.2]}
  group.thrust: {relative: [-0.1, 0.1]}
  group.mass_inertia: {relative: [-0.1, 0.1]}
  sensor.pitot.scale_factor: {absolute: [-0.05, 0.05]}
  sensor.vanes.alpha.bias_deg: {absolute: [-2, 2]}
  sensor.baro.bias: {absolute: [-5, 5]}
  control_delay_s: {absolute: [0.0, 0.3]}
  imu.gyro_bias_instability: {scale: [0.5, 2.0]}
outputs: {tables: [], plots: []}
