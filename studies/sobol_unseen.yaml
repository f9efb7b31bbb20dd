# Issue 12, correctness of the real-model analysis: a parameter the architecture cannot see must
# get a total-order index ST whose confidence interval contains 0 (and ST < 0.02).
# `baseline` uses neither the pitot nor the barometer (rows: VDM force + GPS), so for it the
# pitot scale factor and the baro bias are invisible; `full` uses both, so the same parameters
# must show up there. The lift group is seen by both (it is in the VDM's specific force), so the
# baseline outputs vary and its zero indices are estimated, not read off a constant output.
# (A moment group would not do: in the default formulation the VDM enters through its forces
# only, and every Cl/Cm/Cn index is exactly 0.)
# Industrial IMU, 300 s outage in moderate wind, N = 32, D = 3: 32 x 5 = 160 runs per
# architecture, 320 in all.
name: sobol_unseen
description: Sobol' check - parameters an architecture cannot see get ST = 0 (baseline vs full, industrial IMU, moderate wind)
scenarios: [racetrack_outage]
seeds: 1
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid: {architecture: [baseline, full], imu_grade: [industrial], vdm_error: [0], wind: [moderate], aiding: [ideal], truth: [linear]}
design: {method: sobol, samples: 32, second_order: false, seed: 7}
parameters:
  group.lift: {relative: [-0.2, 0.2]}
  sensor.pitot.scale_factor: {absolute: [-0.05, 0.05]}
  sensor.baro.bias: {absolute: [-5, 5]}
outputs: {tables: [], plots: []}
