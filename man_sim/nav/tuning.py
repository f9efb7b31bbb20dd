"""Filter tuning: the thesis presets, and the strapdown formulation's derived Q, R and P0.

Strapdown tuning (:func:`derive`) is not chosen, it is *derived* from three things:

1. the IMU grade's own error model (:class:`~man_sim.sensors.ImuGrade`: ARW/VRW N, in-run
   bias instability B with correlation time T_c, rate random walk K, turn-on bias, scale
   factor and misalignment);
2. the other sensors' configuration (:class:`~man_sim.sensors.SensorConfig`: pitot, vanes,
   altimeter, magnetometer, GPS sigmas and biases);
3. what the filter is told to expect (:class:`Expectation`): the VDM's relative coefficient
   error ε, the turbulence and the unknown steady wind. A study can tell the filter 0 % and
   calm air ("mismatched").

IMU biases and the gyro scale/misalignment matrix are always states (estimated, or consider
states in GPS denial: :mod:`man_sim.nav.registry`), so none of them is whitened.

Everything is per filter step of ``dt`` s (variances in state/measurement units²). The rules:

* **White noise** enters as it is: attitude ARW²·dt, velocity VRW²·dt (Groves 2013 §14.2.2,
  Q ≈ S dt), each with a small floor for the mechanization itself; an interval-mean specific
  force f~ = Δv/dt has variance VRW²/dt.
* **Random-walk states** get their PSD: bias residuals S = 2σ_GM²/T_c + K² (σ_GM = B/0.6174;
  the short-term growth of the grade's Gauss-Markov bias, as the GPS/INS EKF), the altimeter
  drift its density².
* **The wind** of a filter told of turbulence is its mean plus the turbulence, w = m + d
  (Etkin 1972 §13): m the ``wind_mean`` block (horizontal, a random constant with a walk of
  :data:`WIND_Q_FLOOR`), d a first-order Gauss-Markov process of Dryden's σ and τ = L/V at the
  flight height (MIL-F-8785C; its u spectrum exactly, its v/w ones to first order):
  w_h⁻ = m + φ(w_h − m), w_D⁻ = φ w_D, φ = e^(−dt/τ), Q = σ²(1 − φ²)
  (:func:`man_sim.nav.strapdown.wind_pull`), from t = 0. With GPS the filter learns m as the
  mean of the wind it sees, and m's σ says how well a short GPS phase knows the mean of a
  turbulent wind (about σ√(2τ/T): 1.3 m/s after 60 s in moderate turbulence). Through the
  outage d stays bounded about m and m's error is a constant of the outage, as it is. The
  former model, w̄ + δ with w̄ a 20 s running mean of the GPS phase and δ a Gauss-Markov process
  whose variance also held w̄'s error, let that error decay in τ: the filter believed the
  outage's mean wind to ±0.6 m/s when it knew it to ±1.3, pulled its velocity to it, and a wind
  block made ``airspeed_altimeter`` worse (81 → 122 m, tactical, 4 seeds). A wind block without
  the mean (built by hand: :func:`carried` always adds it in turbulence) walks with the PSD
  3σ²/τ of :func:`wind_psd`, the high-frequency limit of a Dryden spectrum
  Φ(ω) = σ²(τ/π)(1 + 3τ²ω²)/(1 + τ²ω²)². In calm air (σ = 0) the wind is a random constant:
  a walk, with nothing to observe it in the outage, let the wind estimate and the ground
  velocity wander together (measured on ``racetrack_outage``, 3 seeds: ``full`` 7-24 m against
  ``baseline``'s 0.3-3.6 m).
* **Time-correlated errors the filter does not estimate** are whitened by their correlation
  count: an error of σ correlated over τ, seen every dt, is entered as white noise of variance
  σ²·k with k = 2τ/dt, which gives the same low-frequency PSD (Gelb 1974 §4.5; Bar-Shalom et
  al. 2001 §8.2). This is how the filter is told about
  - the VDM coefficient error: R_force += ε²·k_vdm·σ_c², σ_c the RSS over coefficients of each
    term's contribution to the specific force (random signs), τ_vdm = 10 s (the flight condition
    changes between legs and turns);
  - accelerometer scale factor and misalignment, in two parts (never estimated: in turbulence
    such states latch on the filter's own lag):
    - the *plateau*: the lift-axis column m_a = M_a[:, z] (σ_m, σ_m, σ_s) is a consider block
      from t = 0 (:data:`man_sim.nav.registry.ALWAYS_CONSIDER`). A wing's specific force is
      ≈ (0, 0, −n g) and a turn holds n for 20 s, which a whitened error of 0.5 s under-counts
      and a bias state mistakes for a bias. The force row carries it as m_a F̄_z, F̄ the sigma
      point's own VDM force: with the measured f~_z as the regressor the gain would depend on
      the sample's noise, which the innovation also holds, and the update would be biased every
      step along m_a's cross-covariances. **Only in calm air**: a filter told to expect
      turbulence gets the block at a numerical σ (inert), since a gust moves the measured f_z
      and the force residual together and the whitened turbulence term (white by assumption,
      correlated in truth) would leak into the estimate through m_a's cross-covariances; there
      the whitened term below carries the scale error.
    - the *transients* at turn entry and exit: Q_vel and R_force += (σ_s² + 2σ_m²)·k·|f − f̄|²,
      τ = 0.5 s, f̄ a 5 s low-pass (the part a bias absorbs), on all three axes (it overlaps
      the m_a block in z at turn entry and exit: conservative).
  - the calibration residuals of the aiding sensors it does not estimate (:mod:`man_sim.sensors.
    aiding`): the pitot's bias and scale factor, the vanes' bias, misalignment and gain, the
    magnetometer's hard iron (constants: over the horizon T), and its soft iron and throttle
    interference (τ = 10 s, :data:`TAU_MAG_RESIDUAL`), each at its sensor's sample interval;
  - an unknown wind (architectures without wind states): R_force, R_air += Σ_j (∂h/∂w_j)²·W
    with W = σ_w²·2T_h/dt + σ_t²·2τ_t/dt (steady wind over the horizon T_h, turbulence over its
    τ), the sensitivities by finite differences at the central sigma point;
* **Sub-step turbulence**: f~ is an interval mean, the VDM's trapezoid two point values. With
  the truth state the difference is white, rms (0.045, 0.017, 0.075) m/s² on the Aerosonde in
  moderate turbulence (measured; 1-step correlation), and 1 mm/s² in calm air. It is entered as
  an equivalent wind error (:data:`TURB_FRACTION` · σ_u) through the aircraft's own wind
  sensitivity, so it scales with σ_turb and with the airframe. Outliers (a throttle step
  inside the interval) are gated out (χ²(3) > 25.9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from man_sim.core.earth import radii
from man_sim.core.units import G0
from man_sim.nav import layout as L

#: Sub-step turbulence of the force rows as an equivalent wind error, in units of σ_u: the rms
#: of Δv/dt against the trapezoid of the VDM at the truth, measured on the Aerosonde in moderate
#: turbulence (σ_u = 2.12 m/s) at 100 m AGL, 25 m/s on the racetrack, figure-eight and
#: manoeuvres — (0.040-0.045, 0.017, 0.075) m/s² — divided by σ_u and by its wind sensitivity
#: √Σ_j(∂f_i/∂w_j)² = (0.47, 0.59, 2.13) (m/s²)/(m/s) at cruise. The kernel multiplies back by
#: the aircraft's own sensitivity at each step, so a light aircraft (the X8: 6× the Aerosonde's
#: in z) gets its own, larger force noise.
TURB_FRACTION = (0.045 / 2.12 / 0.47, 0.017 / 2.12 / 0.59, 0.075 / 2.12 / 2.13)
#: Force-row floor in calm air (m/s²): the trapezoid's residual in manoeuvres (rms 0.2-0.8 mm/s²
#: in y/z, measured; x has throttle steps of up to 1.8 m/s², which the gate takes).
FORCE_FLOOR = 0.001
#: χ²(3) gate of the force rows (probability 1e-5 that a consistent sample is left out).
FORCE_GATE = 25.9
#: Correlation times (s) of the errors the filter does not estimate (see module docstring).
TAU_VDM = 10.0
#: Correlation time (s) of the VDM's structural force residual (the ``model_force`` block's
#: Gauss-Markov τ): the residual of a linear model follows the flight condition, which changes
#: between legs and turns, as for the coefficient error (:data:`TAU_VDM`).
TAU_MODEL_FORCE = TAU_VDM
TAU_ACCEL_SCALE = 0.5
TAU_ACCEL_MEAN = 5.0
#: Correlation time (s) of the magnetometer residuals that move with attitude and power (soft
#: iron, throttle interference): the flight condition changes between legs and turns, as for
#: the VDM error (:data:`TAU_VDM`).
TAU_MAG_RESIDUAL = 10.0
#: Horizon (s) over which constant errors are whitened (the outage length of the studies).
HORIZON_S = 300.0
#: Mean-wind random walk beside the turbulence's ((m/s)²/s): lets the wind state follow a slow
#: change of the mean wind (none in calm air, :func:`wind_psd`).
WIND_Q_FLOOR = 1e-4
#: Initial wind uncertainty (m/s) when the filter starts with GPS (it estimates it itself).
WIND_SIGMA0_GPS = 10.0
#: The wind's σ (m/s) of a filter told calm air (no steady wind, no turbulence): the wind is
#: known to be zero, as the filters without wind states assume (exactly); 5 mm/s keeps P > 0.
#: With the GPS-start 10 m/s (or 0.5, or 0.05 m/s) a calm-air filter learns a wind of ~0.02 m/s
#: from the air data's calibration residuals and the VDM's structural error in the GPS phase,
#: and that is 5 m after 300 s: `wind` 5.2 m against `baseline` 1.1 m, `full` 4.7 m
#: (racetrack_outage, calm, tactical, calibrated + nonlinear, 4 seeds; with 5 mm/s 1.1 and
#: 0.6 m), which broke "a state never hurts" in calm air.
CALM_WIND_SIGMA = 0.005
#: Moment rows (rad/s², per body axis): the floor of ω̇~, the central difference of 100 Hz
#: interval-mean rates, against the VDM's J⁻¹(M − ω × Jω) at t[k-1] — measured on the truth
#: (ideal IMU, the file's own coefficients, calm air, racetrack_outage, nonlinear truth, seeds
#: 0 and 1): rms 0.1005, 0.0009, 0.038 of a signal of 0.99, 0.029, 0.27. Roll is the
#: discretisation of the Aerosonde's fast roll subsidence (τ = J_xx/(|C_l,p| q̄ S b²/2V) ≈ 0.09 s)
#: through an aileron step.
MOMENT_FLOOR = (0.10, 0.001, 0.04)
#: The unknown turbulence rates (p_g, q_g, r_g) the moment rows' VDM does not see, as an
#: equivalent body rate per m/s of Dryden σ_u (rad/s per m/s), entering through the damping
#: |∂ω̇/∂ω| (:func:`man_sim.nav.strapdown.moment_sigma_nb`): measured as the residual of the
#: truth in moderate turbulence (σ_u = 2.13 m/s at 100 m; 1.96, 0.052, 0.67 rad/s² rms, the
#: calm floor taken out in quadrature) over the Aerosonde's damping at trim (10.8, 0.46,
#: 6.8 rad/s² per rad/s). The roll figure is MIL-HDBK-1797's σ_p = 1.9 σ_w/√(L_w b) = 0.17 rad/s
#: (σ_w = 1.54 m/s, L_w = 100 m, b = 2.9 m), 0.081 per σ_u.
MOMENT_TURB_RATE = (0.085, 0.053, 0.046)
#: Integral correlation times (s) of the two residuals, measured on the same runs: the calm
#: floor's and the turbulence's (to the first zero of the autocorrelation). Both are whitened
#: by their count 2τ/dt (module docstring): at 100 Hz 6, 14, 4 and 49, 24, 20 samples.
MOMENT_FLOOR_TAU = (0.031, 0.070, 0.021)
MOMENT_TURB_TAU = (0.24, 0.12, 0.10)
#: Initial attitude uncertainty with GPS from the start (rad): level, heading (as the EKF).
ATT_SIGMA0 = (math.radians(1.0), math.radians(3.0))
#: Initial uncertainty of an exact (truth) start: position m, height m, velocity m/s, attitude
#: rad — numerical floors: the start *is* the truth (a loose prior only lets the first aiding
#: samples move an exact state; with an ideal IMU that was 0.05° of attitude, measured).
TRUTH_SIGMA0 = (0.01, 0.01, 1e-3, 1e-5)
#: White-noise floors of the INS itself (mechanization from increments), m/s/√s and rad/√s: an
#: ideal IMU leaves 0.018 m/s and 2e-6° after 300 s of manoeuvres (``tests/test_pipeline.py``).
MECH_VRW = 1e-4
MECH_ARW = 1e-7
#: Airspeed scale-factor prior σ (–).
AIRSPEED_SCALE_SIGMA0 = 0.05
#: Magnetometer bias prior σ beside the told residual (nT): a floor that keeps the block's
#: covariance positive when the filter is told of no residual (the ``ideal`` world), of the order
#: of the sensor noise averaged over a turn (100 nT at 50 Hz over ~20 s). The told residual
#: (``MagConfig.bias_sigma``, an ``aiding`` preset) is what sizes the prior; with the former
#: 200 nT floor, ``full_learn`` in the ideal world was 31 % (velocity) and 49 % (position) worse
#: than ``full`` at tactical grade: a state that costs where there is nothing to learn.
MAG_BIAS_SIGMA0 = 20.0
#: The angle range (rad) over which a vane's gain residual (upwash/sidewash) acts, in R: |α| and
#: |β| of a small UAV in cruise and banked turns stay within about 6°.
VANE_ANGLE_SCALE = math.radians(6.0)
#: Time (s) over which the magnetometer bias may drift by its prior σ (a slow random walk:
#: the soft-iron and throttle residuals move it with attitude and power).
MAG_BIAS_DRIFT_T = 3600.0
#: σ of the synthetic sideslip measurement β = 0 (rad): ArduPilot's EKF2/EKF3 fuse it with
#: R_BETA = (10°)² ("a sideslip angle RMS of ~10 deg", ``AP_NavEKF3_AirDataFusion.cpp``); PX4
#: EKF2 with ``EKF2_BETA_NOISE`` (0.3 rad by default).
BETA0_SIGMA = math.radians(10.0)
#: Smallest variance a diagonal entry may have (keeps the Cholesky of ideal sensors defined).
VAR_FLOOR = 1e-20


def _vane_offset(spec) -> float:
    """A vane's offset residual (rad, RMS): its known bias and misalignment and the told σ of
    its bias draw (the ``vane_bias`` block's prior σ)."""
    return math.hypot(
        math.radians(spec.bias_deg + spec.misalignment_deg), math.radians(spec.bias_sigma_deg)
    )


def _vane_r(spec, k: float, estimated: bool = False) -> float:
    """A vane's R (rad²): its noise, plus its offset residual (:func:`_vane_offset`, unless the
    filter carries ``vane_bias``) and its gain residual over :data:`VANE_ANGLE_SCALE`,
    constants whitened by the count ``k``."""
    resid = (0.0 if estimated else _vane_offset(spec) ** 2) + (
        spec.upwash**2 + spec.upwash_sigma**2
    ) * VANE_ANGLE_SCALE**2
    return math.radians(spec.sigma_deg) ** 2 + resid * k + VAR_FLOOR


def carried(arch, sensors, expect: Expectation):
    """The filter a strapdown architecture runs as: ``arch`` with the blocks of the errors it is
    told of (:meth:`man_sim.nav.registry.Architecture.with_blocks`) — the VDM's model-error block
    ``model_force`` when its linear model has a structural residual (``expect.vdm_structural``)
    and it fuses the force rows, ``vane_bias`` when the vanes have an offset residual and it
    fuses them, ``mag_declination`` when the Earth field it is told has a declination
    uncertainty (the WMM's) and it fuses the magnetometer, ``wind_mean`` when it estimates the
    wind and is told of turbulence (the wind is then its mean plus a Gauss-Markov turbulence,
    :func:`man_sim.nav.strapdown.wind_pull`). Told of none (the ``ideal`` world, the
    ``linear`` truth, calm air), it is ``arch`` itself.

    Not carried: ``airspeed_bias``. At the one airspeed a sortie holds, the pitot bias b and the
    scale factor's s·V are one error (the GPS phase leaves b's σ at 0.29 of its 0.30 m/s prior),
    and carried it cost 3-12 % of horizontal drift (``airdata_ekf`` 190 → 195 m industrial, 86 →
    96 m tactical; ``full`` 180 → 186 m, 108 → 112 m: racetrack_outage, calibrated, nonlinear,
    moderate wind, 5 seeds); its residual stays whitened in R. An architecture may still list
    it."""
    add = []
    if arch.uses("force") and any(s > 0.0 for s in expect.vdm_structural):
        add.append("model_force")
    van = sensors.vanes
    if arch.uses("air") and max(_vane_offset(van.alpha), _vane_offset(van.beta)) > 0:
        add.append("vane_bias")
    if arch.uses("mag") and sensors.mag.declination_sigma_deg > 0:
        add.append("mag_declination")
    if arch.estimates("wind") and expect.turb_sigma[0] > 0.0:
        add.append("wind_mean")
    return arch.with_blocks(*add)


@dataclass(frozen=True)
class Expectation:
    """What the filter is told to expect (plain numbers; the study derives them).

    ``vdm_error_pct`` — relative coefficient error of its VDM, percent (random signs);
    ``wind_sigma`` — σ of the steady wind it cannot estimate (m/s; architectures without wind
    states); ``turb_sigma`` — Dryden σ (horizontal u/v, vertical w) m/s and ``turb_tau`` their
    correlation times L/V (s); ``gps_start`` — the filter fuses GPS from t = 0 (else it starts
    from the truth, GPS denied); ``horizon_s`` — see the module docstring; ``airspeed_mps`` —
    the trim airspeed the sortie flies at (m/s: the scale of a pitot scale-factor error the
    filter does not estimate); ``vdm_structural`` — the RMS structural specific-force residual
    of its linear VDM per body axis (m/s²: what ``check-aircraft --truth`` measures,
    :func:`man_sim.study.fidelity.structural_sigma`; 0 when the VDM is the aircraft's own
    model), the σ of the ``model_force`` block.
    """

    vdm_error_pct: float = 0.0
    wind_sigma: float = 0.0
    turb_sigma: tuple[float, float] = (0.0, 0.0)
    turb_tau: tuple[float, float] = (10.0, 4.0)
    gps_start: bool = True
    horizon_s: float = HORIZON_S
    airspeed_mps: float = 25.0
    vdm_structural: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class Tuning:
    """Derived tuning of one strapdown run: ``p0`` (n,) initial σ, ``q`` (n,) per-step process
    variances, ``tune`` (:data:`man_sim.nav.layout.TUNE_NAMES`), ``mag_ref`` the unit Earth field
    NED, and ``notes`` (a JSON-able record of the figures used, for the manifest)."""

    p0: np.ndarray
    q: np.ndarray
    tune: np.ndarray
    mag_ref: np.ndarray
    notes: dict = field(default_factory=dict)


def told_calm(expect: Expectation) -> bool:
    """Whether the filter is told calm air: no steady wind and no turbulence."""
    return expect.wind_sigma <= 0.0 and max(expect.turb_sigma) <= 0.0


def wind_psd(expect: Expectation) -> np.ndarray:
    """(3,) random-walk PSD of the NED wind states ((m/s)²/s): 3σ²/τ plus
    :data:`WIND_Q_FLOOR` (module docstring); 0 for a filter told calm air, whose wind is a
    random constant."""
    (sh, sv), (th, tv) = expect.turb_sigma, expect.turb_tau
    if sh <= 0 and sv <= 0:
        return np.zeros(3)
    qh = 3.0 * sh * sh / th if sh > 0 else 0.0
    qv = 3.0 * sv * sv / tv if sv > 0 else 0.0
    return np.array([qh, qh, qv]) + WIND_Q_FLOOR


#: rad/s²: RMS |ω̇| of the truth at 100 Hz on ``racetrack_outage`` in calm air (1.06) and its
#: growth with the Dryden σ_u the filter is told, (rad/s²)/(m/s): √(2.94² − 1.06²)/2.13 from the
#: moderate sortie (light: 1.74 predicted, 1.75 measured)
ANG_ACCEL_CALM, ANG_ACCEL_PER_TURB = 1.06, 1.29
#: the part of the ω̇ × r term the input stage's compensation leaves at 100 Hz (10 % measured
#: in moderate turbulence, tests/test_lever.py: the rates' content above ~15 Hz)
LEVER_RESIDUAL = 0.10


def lever_arm_var(imu, expect: Expectation) -> float:
    """(m/s²)² per axis: the specific force an IMU lever arm leaves after the input stage takes
    the told arm r back (:func:`man_sim.study.inputs.lever_compensated`), ω̇ × δr with δr the
    compensation's residual (:data:`LEVER_RESIDUAL` |r|) and the arm's measurement error σ_r
    per axis: Ω̇² (c² |r|² + 3 σ_r²)/3, Ω̇² = Ω̇_calm² + (k σ_u)² at the told turbulence. White at
    the IMU rate to the filter (ω̇ is mostly 1–5 Hz: a short correlation next to the horizon):
    into the velocity Q and the force rows' R. 0 for an IMU at the CG."""
    r2 = sum(x * x for x in imu.lever_arm)
    if r2 == 0.0 and imu.lever_arm_sigma == 0.0:
        return 0.0
    w2 = ANG_ACCEL_CALM**2 + (ANG_ACCEL_PER_TURB * expect.turb_sigma[0]) ** 2
    return w2 * (LEVER_RESIDUAL**2 * r2 + 3.0 * imu.lever_arm_sigma**2) / 3.0


def static_error_var(baro, expect: Expectation) -> float:
    """m²: the told static-source position error as a height error, (k² + σ_k²) (V²/2g)² at the
    trim airspeed V (the port reads p + k q̄, so h reads k q̄/(ρ g) = k V²/(2 g) low). A constant
    of the sortie to first order: the altimeter-bias block's P0, or a bias whitened in R."""
    k2 = baro.static_error**2 + baro.static_error_sigma**2
    return k2 * (expect.airspeed_mps**2 / (2.0 * G0)) ** 2


def derive(arch, grade, sensors, expect: Expectation, dt: float, lat0: float, h0: float) -> Tuning:
    """Q, R and P0 of a strapdown architecture (module docstring), per step of ``dt`` s at
    latitude ``lat0`` (rad) and height ``h0`` (m, for the lat/lon ↔ metre conversion)."""
    lay = arch.layout()
    n = lay.n
    rn, re = radii(lat0)
    mlat, mlon = rn + h0, (re + h0) * math.cos(lat0)
    g, a = grade.gyro, grade.accel
    p0 = np.zeros(n)
    q = np.zeros(n)
    gps = sensors.gps
    # --- navigation
    gps_h, gps_v, gps_vel = (max(x, 1e-2) for x in gps.filter_sigmas())
    if expect.gps_start:
        sh, sv = gps_h, gps_v
        p0[: L.NAV] = (
            [sh / mlat, sh / mlon, sv]
            + [gps_vel] * 3
            + [ATT_SIGMA0[0], ATT_SIGMA0[0], ATT_SIGMA0[1]]
        )
    else:
        sp, sh_, sv_, sa = TRUTH_SIGMA0
        p0[: L.NAV] = [sp / mlat, sp / mlon, sh_] + [sv_] * 3 + [sa] * 3
    q[L.LAT], q[L.LON], q[L.H] = (1e-3 / mlat) ** 2 * dt, (1e-3 / mlon) ** 2 * dt, 1e-6 * dt
    T = expect.horizon_s
    lever2 = lever_arm_var(sensors.imu, expect)
    q[L.VN : L.VD + 1] = (a.white**2 + MECH_VRW**2) * dt + lever2 * dt * dt
    q[L.ROLL : L.YAW + 1] = (g.white**2 + MECH_ARW**2) * dt
    # --- further blocks
    if arch.has("gyro_bias"):
        s = lay.block("gyro_bias")
        p0[s] = g.turn_on_bias
        q[s] = g.bias_psd * dt
    if arch.has("accel_bias"):
        s = lay.block("accel_bias")
        p0[s] = a.turn_on_bias
        q[s] = a.bias_psd * dt
    if arch.has("gyro_scale"):
        s = lay.block("gyro_scale")
        m = np.full((3, 3), g.misalignment)
        np.fill_diagonal(m, g.scale_factor)
        p0[s] = m.ravel()
    if arch.has("accel_scale") and expect.turb_sigma[0] <= 0.0:  # see the module docstring
        s = lay.block("accel_scale")
        p0[s] = [a.misalignment, a.misalignment, a.scale_factor]
    if arch.has("wind"):
        s = lay.block("wind")
        if told_calm(expect):
            p0[s] = CALM_WIND_SIGMA
        else:
            p0[s] = WIND_SIGMA0_GPS if expect.gps_start else max(expect.wind_sigma, 0.5)
        q[s] = wind_psd(expect) * dt
    if arch.has("wind_mean"):  # w = m + d: the turbulence's Q comes from its Gauss-Markov model
        s = lay.block("wind_mean")
        if expect.wind_sigma <= 0.0:  # told turbulence without a steady wind: its mean is zero
            p0[s] = CALM_WIND_SIGMA
        else:
            p0[s] = WIND_SIGMA0_GPS if expect.gps_start else max(expect.wind_sigma, 0.5)
        q[s] = WIND_Q_FLOOR * dt
        if not expect.gps_start:  # the wind's own σ: the mean's and the turbulence's
            iw = lay.block("wind")
            (sh, sv) = expect.turb_sigma
            p0[iw] = [math.hypot(p0[s][0], sh)] * 2 + [sv]
    if arch.has("baro_bias"):
        s = lay.block("baro_bias")
        p0[s] = math.sqrt(1.0 + sensors.baro.bias**2 + static_error_var(sensors.baro, expect))
        q[s] = sensors.baro.drift_rw**2 * dt
    if arch.has("airspeed_scale"):
        s = lay.block("airspeed_scale")
        pit = sensors.pitot
        p0[s] = max(AIRSPEED_SCALE_SIGMA0, math.hypot(pit.scale_factor, pit.scale_sigma))
    if arch.has("mag_bias"):
        s = lay.block("mag_bias")
        mag = sensors.mag
        b2 = np.square(np.asarray(mag.bias, float)) + mag.bias_sigma**2 + MAG_BIAS_SIGMA0**2
        p0[s] = np.sqrt(b2) / (float(np.linalg.norm(mag.field_ned)) or 1.0)
        q[s] = p0[s] ** 2 / MAG_BIAS_DRIFT_T * dt
    if arch.has("airspeed_bias"):
        s = lay.block("airspeed_bias")
        p0[s] = math.hypot(sensors.pitot.bias, sensors.pitot.bias_sigma)
    if arch.has("vane_bias"):
        s = lay.block("vane_bias")
        p0[s] = [_vane_offset(sensors.vanes.alpha), _vane_offset(sensors.vanes.beta)]
    if arch.has("model_force"):
        s = lay.block("model_force")
        sig = np.asarray(expect.vdm_structural, float)
        p0[s] = sig
        q[s] = sig**2 * (1.0 - math.exp(-2.0 * dt / TAU_MODEL_FORCE))
    if arch.has("mag_declination"):  # the WMM's declination error: a constant of the sortie
        p0[lay.block("mag_declination")] = math.radians(sensors.mag.declination_sigma_deg)
    # <recipe: the P0 and Q of a new block>
    p0 = np.maximum(p0, math.sqrt(VAR_FLOOR))
    q = np.maximum(q, VAR_FLOOR)
    # --- measurement noise and the whitened correlated errors
    t = np.zeros(L.N_TUNE)
    sh_t = expect.turb_sigma[0]
    for i in range(3):
        t[L.T_R_FX + i] = a.white**2 / dt + FORCE_FLOOR**2 + lever2
        t[L.T_TURB_X + i] = (TURB_FRACTION[i] * sh_t) ** 2
    eps = expect.vdm_error_pct / 100.0
    t[L.T_VDM_K] = eps * eps * 2.0 * TAU_VDM / dt
    # the calibration residuals a filter does not estimate (the known value and the told σ of
    # the per-run draw), whitened by their correlation count at the sensor's own sample
    # interval: a constant one (a bias, a scale factor, a gain) over the horizon T, the
    # magnetometer's soft iron and throttle interference over TAU_MAG_RESIDUAL (module
    # docstring). The estimated ones (airspeed_scale, airspeed_bias, vane_bias, mag_bias,
    # baro_bias) leave R.
    pit, van = sensors.pitot, sensors.vanes
    k_pit = 2.0 * T * pit.rate
    V = expect.airspeed_mps
    sf_tas = (
        0.0
        if arch.has("airspeed_scale")
        else (pit.scale_factor * V) ** 2 + (pit.scale_sigma * V) ** 2
    )
    bias_tas = 0.0 if arch.has("airspeed_bias") else pit.bias**2 + pit.bias_sigma**2
    t[L.T_R_TAS] = pit.sigma**2 + (bias_tas + sf_tas) * k_pit + VAR_FLOOR
    k_van = 2.0 * T * van.rate
    t[L.T_R_ALPHA] = _vane_r(van.alpha, k_van, arch.has("vane_bias"))
    t[L.T_R_BETA] = _vane_r(van.beta, k_van, arch.has("vane_bias"))
    baro = sensors.baro
    t[L.T_R_BARO] = (
        baro.sigma**2
        + (
            0.0
            if arch.has("baro_bias")
            else baro.bias**2 + static_error_var(baro, expect) + baro.drift_rw**2 * T
        )
        + VAR_FLOOR
    )
    mag = sensors.mag
    if mag.field_ned == "wmm":
        raise ValueError(
            "sensors.mag.field_ned: wmm is resolved at the site before tuning "
            "(man_sim.sensors.mag.site_field)"
        )
    mref = np.asarray(mag.field_ned, float)
    mn = float(np.linalg.norm(mref)) or 1.0
    # per axis: a known vector's mean square over the axes (|b|²/3), a drawn one's σ² (the σ
    # is per axis, per element for S: Var((S m)_i) = σ_S² |m|²)
    hard = (
        0.0 if arch.has("mag_bias") else float(np.dot(mag.bias, mag.bias)) / 3.0 + mag.bias_sigma**2
    )
    moving = (
        float(np.sum(np.square(mag.soft_iron))) * mn**2 / 3.0
        + float(np.dot(mag.throttle_interference, mag.throttle_interference)) / 3.0
        + mag.soft_iron_sigma**2 * mn**2
        + mag.throttle_sigma**2
    )
    # the error of the told model field (the WMM's σ_D, σ_I): an Earth-frame error no body bias
    # absorbs, |Δm|² ≈ |m_h|² σ_D² + |m|² σ_I², spread over the axes, constant over the sortie
    mh2 = float(mref[0] ** 2 + mref[1] ** 2)
    decl = 0.0 if arch.has("mag_declination") else math.radians(mag.declination_sigma_deg)
    model = (mh2 * decl**2 + mn**2 * math.radians(mag.inclination_sigma_deg) ** 2) / 3.0
    resid = (hard + model) * 2.0 * T * mag.rate + moving * 2.0 * TAU_MAG_RESIDUAL * mag.rate
    t[L.T_R_MAG] = (mag.sigma**2 + resid) / mn**2 + VAR_FLOOR
    t[L.T_R_GPS_LAT] = (gps_h / mlat) ** 2
    t[L.T_R_GPS_LON] = (gps_h / mlon) ** 2
    t[L.T_R_GPS_H] = gps_v**2
    t[L.T_R_GPS_V] = gps_vel**2
    t[L.T_R_BETA0] = BETA0_SIGMA**2
    t[L.T_MODEL_TAU] = TAU_MODEL_FORCE
    if arch.uses("moment"):  # the gyros' angular acceleration (strapdown.zr_moment)
        for i in range(3):
            # the gyros' white noise twice differenced (2N²/dt³), and the floor and the
            # turbulence whitened by their correlation counts 2τ/dt (they are not white)
            kf, kt = 2.0 * MOMENT_FLOOR_TAU[i] / dt, 2.0 * MOMENT_TURB_TAU[i] / dt
            t[L.T_R_MOM_P + i] = 2.0 * g.white**2 / dt**3 + MOMENT_FLOOR[i] ** 2 * max(kf, 1.0)
            t[L.T_MOM_TURB_P + i] = (MOMENT_TURB_RATE[i] * sh_t) ** 2 * max(kt, 1.0)
    # <recipe: the noise of a new row kind>
    ka = 2.0 * TAU_ACCEL_SCALE / dt
    s2 = a.scale_factor**2 + 2.0 * a.misalignment**2
    t[L.T_ACCEL_SF_Q] = s2 * ka
    t[L.T_ACCEL_SF_R] = s2 * ka
    t[L.T_ACCEL_SF_TAU] = TAU_ACCEL_MEAN
    t[L.T_FORCE_GATE] = FORCE_GATE
    # in turbulence, without a heading sensor, the outage's updates leave the yaw alone (a Schmidt
    # consider state; :mod:`man_sim.nav.strapdown`, "Heading in the outage")
    t[L.T_YAW_CONSIDER] = float(expect.turb_sigma[0] > 0.0 and not arch.uses("mag"))
    if arch.has("wind_mean"):  # the turbulence about the mean wind (strapdown.wind_pull)
        (sh, sv), (th, tv) = expect.turb_sigma, expect.turb_tau
        t[L.T_WIND_GM_TAU_H], t[L.T_WIND_GM_TAU_V] = th, tv
        t[L.T_WIND_GM_VAR_H], t[L.T_WIND_GM_VAR_V] = sh * sh, sv * sv
    if not arch.has("wind"):
        st, tt = expect.turb_sigma[0], expect.turb_tau[0]
        t[L.T_WIND_SIGMA2_K] = expect.wind_sigma**2 * 2.0 * T / dt + st * st * 2.0 * tt / dt
    notes = {
        "vdm_error_told_pct": expect.vdm_error_pct,
        "wind_sigma_told": expect.wind_sigma,
        "turb_sigma_told": list(expect.turb_sigma),
        "turb_tau_told": list(expect.turb_tau),
        "wind_psd": wind_psd(expect).tolist() if arch.has("wind") else None,
        "vdm_structural_told": list(expect.vdm_structural),
        "correlation_s": {
            "vdm": TAU_VDM,
            "model_force": TAU_MODEL_FORCE,
            "accel_scale": TAU_ACCEL_SCALE,
            "horizon": T,
        },
    }
    return Tuning(p0, q, t, mref / mn, notes)


def thesis_tuning(name: str = "man-sim", dt: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """(Q (12,), R (13,)) diagonal variances per filter step of the *thesis* formulation.

    ``"thesis"`` — Table 4.1 as printed, read as variances: Q = [5.6e-8 ×3 (lat, lon rad²;
    h m²), 8e-4 ×3 (m/s)², 3.05e-8 ×3 rad², 3.05e-6 ×3 (rad/s)²]; R = [1 ×3 (m/s)², 1 ×3 rad²,
    1 ×3 (rad/s)², 2 ×3 (m/s)², 1 m²]. Independent of dt.

    Why it does not aid at 100 Hz: the pseudo-measurements are differences of *one-step*
    predictions from the same prior, so they scale with dt — v_INS − v_VDM = dt·C_bⁿ(f̃ − F/m)
    is ~1e-4 m/s for a 0.01 m/s² force mismatch and Φ_INS − Φ_VDM ≈ ½dt²·E·ω̇ ~ 1e-6 rad. Against
    R = 1 (m/s)² and 1 rad² they carry almost no information (the equivalent specific-force
    noise is 1/dt = 100 m/s² per step). Q_vel = 8e-4 (m/s)² per step is a velocity random walk
    of 0.28 m/s/√s, larger than what the pseudo-measurements can pull back, and R_gyro = 1
    (rad/s)² with Q_rate = 3.05e-6 makes the rate states a ~6 s low-pass of the gyro (steady
    gain √(Q/R) ≈ 1.7e-3 per step), so attitude lags in every manoeuvre.

    ``"man-sim"`` — the same structure with dt-consistent, physical values (σ per step):
    position 1 mm (lat/lon as rad), velocity σ_a·dt with σ_a = 0.05 m/s² (accelerometer noise
    and bias not modelled as states), attitude 1e-5 rad, rates σ_ω̇·dt with σ_ω̇ = 3 rad/s²
    (manoeuvre angular acceleration); R: velocity pseudo-measurement σ_F·dt with σ_F = 0.05 m/s²
    (VDM force error in specific-force units), attitude pseudo-measurement 1e-5 rad, gyro
    5e-3 rad/s, u/v/w 0.5 m/s (pitot/vanes), altimeter 1 m. It is *not* derived from the IMU
    grade or the model error; the strapdown formulation's :func:`derive` is.
    """
    if name == "thesis":
        q = np.array([5.6e-8] * 3 + [8e-4] * 3 + [3.05e-8] * 3 + [3.05e-6] * 3)
        r = np.array([1.0] * 3 + [1.0] * 3 + [1.0] * 3 + [2.0] * 3 + [1.0])
        return q, r
    if name == "man-sim":
        r0 = 6378137.0
        pos = [(1e-3 / r0) ** 2, (1e-3 / r0) ** 2, 1e-6]
        q = np.array(pos + [(0.05 * dt) ** 2] * 3 + [1e-5**2] * 3 + [(3.0 * dt) ** 2] * 3)
        r = np.array([(0.05 * dt) ** 2] * 3 + [1e-5**2] * 3 + [5e-3**2] * 3 + [0.25] * 3 + [1.0])
        return q, r
    raise ValueError(f"unknown tuning {name!r}; expected 'thesis' or 'man-sim'")
