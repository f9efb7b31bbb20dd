# Issue 12: Morris screening (SALib) of every non-zero aerodynamic derivative of the Aerosonde
# (+-20 %; CL_q, CD_q, CD_de, CY0, CY_p, CY_r, CY_da, Cl0 and Cn0 are 0 and cannot be scaled)
# and five sensor / timing errors, for the full filter with an industrial IMU, 300 s outage in
# moderate wind. D = 26 parameters, r = 10 trajectories: 10 x 27 = 270 runs.
# The filter is told the ranges' RMS (11.5 % coefficient error, 1.15° vane bias ...), not the draws
# (man_sim.study.design.told). Tables: mu*, mu* confidence and sigma per output; a bar chart per output.
name: morris
description: Morris screening of the VDM coefficients and sensor errors (full MAN filter, industrial IMU, moderate wind, 300 s outage)
scenarios: [racetrack_outage]
seeds: 1
study_seed: 2026
# Pinned to the ideal world (no aiding-sensor residual, the VDM the truth's own model): its
# stored results (docs/results.md) are of that world; the default world is DEFAULT_WORLD
# (man_sim/study/spec.py: calibrated + nonlinear).
grid: {architecture: [full], imu_grade: [industrial], vdm_error: [0], wind: [moderate], aiding: [ideal], truth: [linear]}
design: {method: morris, trajectories: 10, levels: 4, seed: 7}
parameters:
  coeff.CL0: {relative: [-0.2, 0.2]}
  coeff.CL_alpha: {relative: [-0.2, 0.2]}
  coeff.CL_de: {relative: [-0.2, 0.2]}
  coeff.CD0: {relative: [-0.2, 0.2]}
  coeff.CD_alpha: {relative: [-0.2, 0.2]}
  coeff.CY_beta: {relative: [-0.2, 0.2]}
  coeff.CY_dr: {relative: [-0.2, 0.2]}
  coeff.Cl_beta: {relative: [-0.2, 0.2]}
  coeff.Cl_p: {relative: [-0.2, 0.2]}
  coeff.Cl_r: {relative: [-0.2, 0.2]}
  coeff.Cl_da: {relative: [-0.2, 0.2]}
  coeff.Cl_dr: {relative: [-0.2, 0.2]}
  coeff.Cm0: {relative: [-0.2, 0.2]}
  coeff.Cm_alpha: {relative: [-0.2, 0.2]}
  coeff.Cm_q: {relative: [-0.2, 0.2]}
  coeff.Cm_de: {relative: [-0.2, 0.2]}
  coeff.Cn_beta: {relative: [-0.2, 0.2]}
  coeff.Cn_p: {relative: [-0.2, 0.2]}
  coeff.Cn_r: {relative: [-0.2, 0.2]}
  coeff.Cn_da: {relative: [-0.2, 0.2]}
  coeff.Cn_dr: {relative: [-0.2, 0.2]}
  sensor.pitot.scale_factor: {absolute: [-0.05, 0.05]}
  sensor.vanes.alpha.bias_deg: {absolute: [-2, 2]}
  sensor.baro.bias: {absolute: [-5, 5]}
  control_delay_s: {absolute: [0.0, 0.3]}
  imu.gyro_bias_instability: {scale: [0.5, 2.0]}
outputs: {tables: [], plots: []}
