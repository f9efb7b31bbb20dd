"""The strapdown-formulation MAN UKF (the default), as one numba run over state blocks.

State: the navigation block ``[lat lon h vN vE vD φ θ ψ]`` followed by the architecture's blocks
(:mod:`man_sim.nav.registry`; offsets in the slot vector ``lay`` of :mod:`man_sim.nav.layout`).

Per filter step k (interval (t[k-1], t[k]], dt), with Merwe sigma points χ of (x, P):

1. **Process model** f — each χ through the strapdown INS (:func:`man_sim.nav.ins.ins_step_sc`,
   Groves 2013 §5.5) driven by the IMU increments corrected with the sigma point's own error
   states (Groves eq. 4.16, 14.1: ω = ω~ − b_g, f = f~ − b_a)::

       Δθ = Δθ~ − M_g Δθ~ − b_g dt,     Δv = Δv~ − m_a Δv~_z − b_a dt

   so the attitude is the strapdown attitude of the gyro, not of lagged rate states (m_a is the
   lift-axis column of the accelerometer's scale/misalignment matrix M_a: a wing's specific
   force lies along body z); biases, wind and the altimeter bias are random walks, M_g, m_a and
   the pitot scale factor constants (their Q from :mod:`man_sim.nav.tuning`).
2. **Measurement model** h on the propagated χ, rows packed in :data:`~man_sim.nav.layout.
   ROW_KINDS` order, each only when its sensor has a sample this step (NaN = none):

   * ``force`` (every step): f~ = Δv~/dt, the mean specific force over the interval, against
     the VDM's specific force averaged over the interval's two ends (the trapezoid: an
     end-point model would leave ½dt·Ḟ)::

         h = F̄ + m_a F̄_z + b_a + δf,   F̄ = ½ [F_VDM(χ_{k-1}, δ_{k-1}, ρ_{k-1}) + F_VDM(χ_f, δ_k, ρ_k)]/m
         F_VDM(χ, δ, ρ) = F(v_air^b, ω − C_n^b ω_ie^n, δ, ρ),   v_air^b = C_n^b (vⁿ − wⁿ)

     with F the aerodynamic + thrust force of :mod:`man_sim.nav.vdm` (the aircraft XML's own
     model), ω the corrected mean gyro rate of the point, δ the logged surfaces. This is the
     VDM as a model of what the accelerometers must read: it constrains the air-relative velocity (V from the
     axial balance, α from lift, β from side force) and, through the INS, tilt and wind. A
     sample whose normalised innovation exceeds the χ²(3) gate (control steps inside the
     interval) is left out, at most :data:`GATE_RUN` steps in a row. δf is the VDM's
     structural residual, a Gauss-Markov block (``model_force``) of a filter told that its
     linear model is not the aircraft's (:func:`model_error_decay`).
   * ``air``: pitot V~ = (1 + s) V, vanes α, β of v_air^b (thesis eq. 2.38-2.40 in its
     measured coordinates, so the noise is diagonal);
   * ``baro``: h + b_baro (thesis eq. 2.41); ``mag``: C_n^b mⁿ/|mⁿ|; ``gps``: lat, lon, h, vⁿ
     (before the outage only; none on a sortie without one, GPS-denied from t = 0).
3. The unscented update of :mod:`man_sim.nav.ukf` (filterpy's algorithm), yaw wrapped.

**Heading frame.** Inside the kernel the horizontal ground velocity and the wind are carried in
the heading frame, v_h = R_z(−ψ) vⁿ and w_h = R_z(−ψ) wⁿ (forward-level, right-level). Each
point's INS and rows convert to NED with the point's own yaw, and the outputs (X, Pd, P9) are
taken back to NED (covariance by J P Jᵀ, J = ∂(vⁿ, wⁿ)/∂(v_h, w_h, ψ), :func:`_rotate_pairs`).
Why: rotating attitude, velocity and wind together about the vertical changes no force, air or
baro row and is an exact INS solution, so these rows hold no heading information of their own.
With NED states a yaw sigma point moves the velocity along the linear generator v + δ(k×v),
which at 2.74 σ_ψ is not a rotation (|v| and the lift grow), and the filter takes false heading
information from the force rows; in the heading frame a yaw point is a rigid rotation and these
rows do not depend on ψ. The wind then turns with the yaw: it is a dynamic block of the predict.

**Heading in the outage.** After GPS is lost, an architecture without a magnetometer has no row
that depends on ψ; its only route into ψ is the cross-covariance with v_h, w_h and the tilt. In
calm air that route carries information (the memory of the GPS phase's velocity). In turbulence
it carries an artefact: the yaw gain of the lateral force row co-varies with that row's
innovation at the gusts' time scale, so Σ K_ψ ν grows with one sign while mean(K_ψ)·mean(ν)·N
stays near 0. A filter told to expect turbulence therefore makes the yaw a Schmidt consider
state of its outage updates (tune ``yaw_consider``, :mod:`man_sim.nav.tuning`): the yaw's mean
and variance are not updated, its cross terms are, and the heading is the gyro's, calibrated in
the GPS phase.

Consider blocks (:attr:`man_sim.nav.registry.Architecture.consider`): the IMU error blocks an
architecture does not estimate are estimated while GPS is fused and frozen from the outage on
(``cons``, ``t_cons``; m_a from t = 0): their mean and own covariance are restored after each
update, the cross terms updated (Schmidt-Kalman; Simon 2006 §7.5). They still drive the INS of
each sigma point, so the filter knows the tilt/bias and heading/scale-factor correlations the
GPS phase left.

R per step (:mod:`man_sim.nav.tuning`): the force rows add, at the central point, the VDM
coefficient error ε²·k·σ_c² (:func:`force_sigma_nb`), the whitened accelerometer
scale/misalignment term (its transients; the coherent lift-axis part is the m_a block), the
sub-step turbulence and — without wind states — the unknown wind, both through the
finite-difference wind sensitivities of the aircraft at that point (:func:`wind_sensitivity`).

The kernel is :func:`strapdown_start` and :func:`strapdown_steps`, a sequence of named stages
(``docs/ARCHITECTURE.md`` lists them and the recipes for a new row kind or block). A batch run
takes every step in one call, an online run (:mod:`man_sim.nav.online`) one step per call. Outputs: ``X`` (N, n), ``Pd`` (N, n) variances, ``P9`` (⌈N/dec⌉, 9, 9) the navigation block of
P every ``dec`` steps (for the full-covariance NEES), ``INN`` (N, M_MAX) innovations by
:data:`~man_sim.nav.layout.MEAS_NAMES` (NaN where unused), the status code and step.
Divergence (Cholesky failure, non-finite state) ends the run; no exception escapes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numba.core import types
from numba.experimental import structref

from man_sim.core.attitude import (
    dcm_t_mul_nb,
    euler_to_quat_nb,
    quat_to_dcm_nb,
    quat_to_euler_nb,
    quat_to_euler_near_nb,
    wrap_pi_exact_nb,
)
from man_sim.core.earth import OMEGA_IE
from man_sim.core.jit import inlined, inner
from man_sim.nav import layout as L
from man_sim.nav.ins import ins_step_core, ins_step_sc, series_ok
from man_sim.nav.ukf import predict_static_nb, sigma_points_lapack_nb, ukf_update_blas_nb
from man_sim.nav.vdm import aero_hat_cs_nb, air_data_nb, air_velocity_nb, rate_scales_nb, thrust_nb

#: numba options of the kernel and of the helpers tests call from Python (compiled and cached
#: on their own). The stages are compiled-only (:func:`man_sim.core.jit.inner`: no CPython
#: wrapper, no cache file of their own; the kernel's holds them): the once-per-step ones that
#: take :class:`Work` are ordinary calls (one reference count for it), the per-point ones
#: (:func:`~man_sim.core.jit.inlined`) are inlined at numba IR level, where a call's argument
#: passing costs more than their arithmetic (measured: ``benchmarks/compile.py``).
JIT = dict(cache=True, error_model="numpy")
#: Most consecutive steps the force rows may be gated out.
GATE_RUN = 5
#: Status codes of the kernel (``code``): ok, (n+λ)P not positive definite, S not positive
#: definite, a non-finite state or covariance.
OK, BAD_P, BAD_S, NON_FINITE = 0, 1, 2, 3
#: The run's counters in ``Work.stat``: force samples gated in a row, gated in all (integers,
#: so that the stages take no literal scalars: one compiled specialisation each).
ST_RUN_GATED, ST_N_GATED = range(2)


# =============================================================================================
# the kernel's arguments (plain arrays and scalars, grouped)
# =============================================================================================


class Inputs(NamedTuple):
    """The sensors at the filter rate: N steps, row k over (t[k-1], t[k]] (row 0 the start)."""

    t: np.ndarray  #: (N,) s
    dv: np.ndarray  #: (N, 3) accelerometer increments Δv~ (m/s), body axes
    dth: np.ndarray  #: (N, 3) gyro increments Δθ~ (rad), body axes
    #: (N, 4) the surfaces (rad) and throttle at t[k], :data:`~man_sim.nav.layout.CTRL_NAMES`
    ctrl: np.ndarray
    rho: np.ndarray  #: (N,) air density (kg/m³)
    #: (N, M_MAX) the measured value of each :data:`~man_sim.nav.layout.MEAS_NAMES` row (NaN:
    #: no sample that step); the force rows hold Δv~/dt
    z: np.ndarray


class Model(NamedTuple):
    """What the filter knows of the world: the VDM's coefficients and parameters
    (:mod:`man_sim.nav.vdm`) and the unit Earth field NED (magnetometer rows)."""

    cv: np.ndarray  #: (30,) coefficient vector, :data:`man_sim.core.airframe.COEFF_NAMES`
    pv: np.ndarray  #: (7,) parameters, :data:`man_sim.core.airframe.PARAMS`
    magref: np.ndarray  #: (3,) unit Earth field, NED
    J: np.ndarray  #: (9,) inertia (kg m²) about the CG, body axes, row-major
    Jinv: np.ndarray  #: (9,) its inverse, row-major


class Config(NamedTuple):
    """The filter: its layout, rows, tuning and sigma points."""

    lay: np.ndarray  #: (N_SLOTS,) int64 offset of each block slot (-1: absent)
    flags: np.ndarray  #: (len(ROW_KINDS),) int64 1 for the row kinds the architecture fuses
    tune: np.ndarray  #: (N_TUNE,) :data:`~man_sim.nav.layout.TUNE_NAMES`
    qd: np.ndarray  #: (n,) process noise per step (variances)
    wm: np.ndarray  #: (2n+1,) Merwe mean weights
    wc: np.ndarray  #: (2n+1,) Merwe covariance weights
    lam: float  #: Merwe λ
    nd: int  #: the dynamic states, first in the vector (:attr:`man_sim.nav.registry.Layout.n_dynamic`)
    dec: int  #: keep the navigation block of P every ``dec`` steps
    cons: np.ndarray  #: (nc,) int64 state indices of the consider blocks
    t_cons: np.ndarray  #: (nc,) s, each frozen from then on
    t_out: float  #: s, the GPS outage (−inf: none)


@structref.register
class WorkType(types.StructRef):
    """numba's type of :class:`Work`."""

    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class Work(structref.StructRefProxy):
    """The kernel's work arrays (one allocation per run, :data:`WORK_FIELDS`), a numba structref:
    a stage receives it by reference, one reference count per call, where a named tuple of its 27
    arrays cost 27 (and typing it, in every stage that takes it, about 0.2 s of the compile)."""


#: :class:`Work`'s fields and what each holds (ns = 2n + 1 sigma points).
WORK_FIELDS: tuple[tuple[str, str], ...] = (
    ("U", "(n, n) Cholesky factor"),
    ("Sg", "(ns, n) prior sigma points (heading frame)"),
    ("Sf", "(ns, n) propagated points (heading frame)"),
    ("CSF", "(ns, 2) cos, sin of each propagated point's yaw"),
    ("CT", "(ns, 9) C_b^n of each propagated point, row-major"),
    ("RT", "(ns, 3) each point's corrected mean body rate relative to the Earth (rad/s)"),
    ("FP", "(ns, 3) each point's VDM specific force at the interval start (m/s²)"),
    ("MP", "(ns, 3) each point's VDM angular acceleration at the interval start (rad/s²)"),
    ("DX", "(ns, n) predicted state residuals"),
    ("WDT", "(n, ns) their weighted transpose"),
    ("Hz", "(ns, M_MAX) predicted measurements, packed"),
    ("z", "(M_MAX,) this step's measurements, packed"),
    ("Rm", "(M_MAX,) their noise variances"),
    ("innov", "(M_MAX,) innovations"),
    ("rows", "(M_MAX,) int64 the MEAS_NAMES row of each packed one"),
    ("Qk", "(n,) this step's process noise"),
    ("fbar", "(3,) low-passed specific force (accelerometer scale term)"),
    ("wsen", "(6,) wind sensitivities, WSEN_NAMES"),
    ("use", "(N_KINDS,) int64 1 for the row kinds fused this step"),
    ("stat", "(2,) int64 the run's counters, ST_* below"),
    ("fr", "(nc + 1,) int64 the states frozen this update"),
    ("xc", "(nc + 1,) their means"),
    ("Pcc", "(nc + 1, nc + 1) their covariance"),
    ("x9", "(9,) the navigation state (heading frame), for its NED covariance"),
    ("P9k", "(9, 9) the navigation block of P, rotated to NED every dec steps"),
)
structref.define_proxy(Work, WorkType, [f for f, _ in WORK_FIELDS])


# fmt: off
@inner
def _work(n, nc):
    ns = 2 * n + 1
    return Work(np.empty((n, n)), np.empty((ns, n)), np.empty((ns, n)), np.empty((ns, 2)),
                np.empty((ns, 9)), np.empty((ns, 3)), np.empty((ns, 3)), np.empty((ns, 3)),
                np.empty((ns, n)),
                np.empty((n, ns)), np.empty((ns, L.M_MAX)), np.zeros(L.M_MAX), np.empty(L.M_MAX),
                np.empty(L.M_MAX), np.empty(L.M_MAX, dtype=np.int64), np.empty(n), np.zeros(3),
                np.zeros(6), np.zeros(L.N_KINDS, dtype=np.int64), np.zeros(2, dtype=np.int64),
                np.empty(nc + 1, dtype=np.int64),
                np.empty(nc + 1),
                np.empty((nc + 1, nc + 1)), np.empty(L.NAV), np.empty((L.NAV, L.NAV)))
# fmt: on


# =============================================================================================
# helpers
# =============================================================================================


# fmt: off
@njit(**JIT, inline="always")
def specific_force_nb(cv, pv, rho, V, al, be, sa, ca, p, q, r, de, da, dr, thr):
    """(F_x, F_y, F_z)/m (m/s²): the VDM's aerodynamic + thrust specific force in body axes
    (:func:`man_sim.nav.vdm.aero_hat_cs_nb`, :func:`~man_sim.nav.vdm.thrust_nb`), rates p, q, r
    relative to the air (rad/s)."""
    c2v, b2v = rate_scales_nb(pv, V)
    X, Y, Z, _, _, _ = aero_hat_cs_nb(cv, pv, 0.5 * rho * V * V, al, be, sa, ca, b2v * p,
                                      c2v * q, b2v * r, de, da, dr)
    m = pv[0]
    return (X + thrust_nb(pv, V, thr, rho)) / m, Y / m, Z / m


@njit(**JIT)
def force_sigma_nb(cv, pv, rho, V, al, be, sa, ca, p, q, r, de, da, dr):
    """σ_c (m/s², per axis) of the specific-force error per unit relative coefficient error with
    independent random signs: the RSS over the 30 coefficients of each term's contribution
    (lift and drag terms rotated by α into body x/z, side-force terms into y)."""
    c2v, b2v = rate_scales_nb(pv, V)
    qs = 0.5 * rho * V * V * pv[1] / pv[0]
    qh, ph, rh = c2v * q, b2v * p, b2v * r
    sx = 0.0
    sz = 0.0
    for j in range(4):
        x = (1.0, al, qh, de)[j]
        tl = qs * cv[j] * x
        td = qs * cv[4 + j] * x
        sx += (sa * tl) ** 2 + (ca * td) ** 2
        sz += (ca * tl) ** 2 + (sa * td) ** 2
    sy = 0.0
    for j in range(6):
        x = (1.0, be, ph, rh, da, dr)[j]
        sy += (qs * cv[8 + j] * x) ** 2
    return math.sqrt(sx), math.sqrt(sy), math.sqrt(sz)


@njit(**JIT, inline="always")
def angular_accel_nb(cv, pv, J, Jinv, rho, V, al, be, sa, ca, p, q, r, de, da, dr):
    """(ṗ, q̇, ṙ) rad/s²: the VDM's angular acceleration, Euler's equation
    ω̇ = J⁻¹(M − ω × Jω) (Stevens, Lewis & Johnson 2016 eq. 1.7-4; thesis eq. 2.33), M the
    aerodynamic moment of :func:`~man_sim.nav.vdm.aero_hat_cs_nb` (the thrust acts through the
    CG), ω = (p, q, r) the body rates relative to the air (rad/s), J and J⁻¹ row-major (9,)."""
    c2v, b2v = rate_scales_nb(pv, V)
    _, _, _, ml, mm, mn = aero_hat_cs_nb(cv, pv, 0.5 * rho * V * V, al, be, sa, ca, b2v * p,
                                         c2v * q, b2v * r, de, da, dr)
    hx = J[0] * p + J[1] * q + J[2] * r
    hy = J[3] * p + J[4] * q + J[5] * r
    hz = J[6] * p + J[7] * q + J[8] * r
    ex, ey, ez = ml - (q * hz - r * hy), mm - (r * hx - p * hz), mn - (p * hy - q * hx)
    return (Jinv[0] * ex + Jinv[1] * ey + Jinv[2] * ez, Jinv[3] * ex + Jinv[4] * ey + Jinv[5] * ez,
            Jinv[6] * ex + Jinv[7] * ey + Jinv[8] * ez)


@njit(**JIT)
def moment_sigma_nb(cv, pv, Jinv, rho, V, al, be, p, q, r, de, da, dr):
    """Per body axis of ω̇ (rad/s²): σ_c, the error per unit relative coefficient error with
    independent random signs (the RSS over the 16 moment coefficients of each term's
    contribution, through J⁻¹'s diagonal), and the damping |∂ω̇_i/∂ω_i| = |J⁻¹_ii q̄ S l_i
    C_i,damp l_i/(2V)| (C_l,p, C_m,q, C_n,r; l = b, c, b), which carries an unknown turbulence
    rate into the rows. Returns (σ_p, σ_q, σ_r, d_p, d_q, d_r)."""
    c2v, b2v = rate_scales_nb(pv, V)
    qs = 0.5 * rho * V * V * pv[1]
    qh, ph, rh = c2v * q, b2v * p, b2v * r
    sl = 0.0
    sn = 0.0
    for j in range(6):
        x = (1.0, be, ph, rh, da, dr)[j]
        sl += (cv[14 + j] * x) ** 2
        sn += (cv[24 + j] * x) ** 2
    sm = 0.0
    for j in range(4):
        sm += (cv[20 + j] * (1.0, al, qh, de)[j]) ** 2
    kb, kc = qs * pv[2] * abs(Jinv[0]), qs * pv[3] * abs(Jinv[4])
    kn = qs * pv[2] * abs(Jinv[8])
    return (kb * math.sqrt(sl), kc * math.sqrt(sm), kn * math.sqrt(sn), kb * abs(cv[16]) * b2v,
            kc * abs(cv[22]) * c2v, kn * abs(cv[27]) * b2v)


@njit(**JIT)
def wind_sensitivity(c, vn, ve, vd, cv, pv, rho, p, q, r, de, da, dr, thr, out):
    """Squared finite-difference sensitivities (per (m/s)² of wind, summed over the three NED
    axes) of the six wind-dependent rows — :data:`~man_sim.nav.layout.WSEN_NAMES` — at one
    state (no wind states), into ``out`` (6,)."""
    u0, v0, w0 = air_velocity_nb(c, vn, ve, vd, 0.0, 0.0, 0.0)
    V0, a0, b0, sa0, ca0 = air_data_nb(u0, v0, w0)
    f0 = specific_force_nb(cv, pv, rho, V0, a0, b0, sa0, ca0, p, q, r, de, da, dr, thr)
    for i in range(6):
        out[i] = 0.0
    for j in range(3):
        wn = 1.0 if j == 0 else 0.0
        we = 1.0 if j == 1 else 0.0
        wd = 1.0 if j == 2 else 0.0
        u, v, w = air_velocity_nb(c, vn, ve, vd, wn, we, wd)
        V, al, be, sa, ca = air_data_nb(u, v, w)
        f = specific_force_nb(cv, pv, rho, V, al, be, sa, ca, p, q, r, de, da, dr, thr)
        for i in range(3):
            out[L.WS_FX + i] += (f[i] - f0[i]) ** 2
        out[L.WS_TAS] += (V - V0) ** 2
        out[L.WS_ALPHA] += (al - a0) ** 2
        out[L.WS_BETA] += (be - b0) ** 2


@inner
def _nis3(Hz, j, z, Rm, Wm, Wc):
    """Normalised innovation squared of the three rows at column ``j`` of the predicted
    measurements (their own unscented mean and covariance plus R)."""
    ns = Hz.shape[0]
    zh0 = zh1 = zh2 = 0.0
    for i in range(ns):
        zh0 += Wm[i] * Hz[i, j]
        zh1 += Wm[i] * Hz[i, j + 1]
        zh2 += Wm[i] * Hz[i, j + 2]
    s00 = s01 = s02 = s11 = s12 = s22 = 0.0
    for i in range(ns):
        a, b, c = Hz[i, j] - zh0, Hz[i, j + 1] - zh1, Hz[i, j + 2] - zh2
        w = Wc[i]
        s00 += w * a * a
        s01 += w * a * b
        s02 += w * a * c
        s11 += w * b * b
        s12 += w * b * c
        s22 += w * c * c
    s00 += Rm[j]
    s11 += Rm[j + 1]
    s22 += Rm[j + 2]
    v0, v1, v2 = z[j] - zh0, z[j + 1] - zh1, z[j + 2] - zh2
    # v^T S^-1 v by the adjugate of the symmetric 3x3 S
    c00 = s11 * s22 - s12 * s12
    c01 = s02 * s12 - s01 * s22
    c02 = s01 * s12 - s02 * s11
    c11 = s00 * s22 - s02 * s02
    c12 = s01 * s02 - s00 * s12
    c22 = s00 * s11 - s01 * s01
    det = s00 * c00 + s01 * c01 + s02 * c02
    q = (v0 * (c00 * v0 + c01 * v1 + c02 * v2) + v1 * (c01 * v0 + c11 * v1 + c12 * v2)
         + v2 * (c02 * v0 + c12 * v1 + c22 * v2))
    return q / det


@inlined
def _rz(x, y, c, s):
    """R_z(ψ) (x, y) for c = cos ψ, s = sin ψ: a heading-frame pair (forward-level,
    right-level) to its NED (north, east) components; with −s, NED to the heading frame."""
    return c * x - s * y, s * x + c * y


@inner
def _rotate_pairs(P, x, iw, sgn):
    """P ← J P Jᵀ in place for the change of coordinates of the velocity pair (v_N, v_E) and,
    with ``iw`` ≥ 0, the wind pair, between the heading frame and NED at the yaw x[YAW]
    (``sgn`` = 1.0: x holds heading-frame pairs, P becomes the NED covariance; −1.0: x holds
    NED pairs and P becomes the heading-frame one; a float, not a literal bool, so that both
    directions share one compiled specialisation). J is the identity but, per pair a,
    rows a, a+1: [R, ∂/∂ψ] — R = R_z(±ψ) and the yaw column ∂(pair)/∂ψ = (−y, x) of the
    *output* pair (x, y) (d/dψ R_z(ψ) h = k × (R_z(ψ) h); d/dψ R_z(−ψ) n = −k × (R_z(−ψ) n))."""
    n = x.shape[0]
    c, s = math.cos(x[L.YAW]), sgn * math.sin(x[L.YAW])
    for a in (L.VN, iw):  # iw = −1: no wind block
        if a < 0:
            continue
        ox, oy = c * x[a] - s * x[a + 1], s * x[a] + c * x[a + 1]  # the output pair
        gx, gy = -sgn * oy, sgn * ox
        for j in range(n):  # rows: M = J P
            p0, p1, py = P[a, j], P[a + 1, j], P[L.YAW, j]
            P[a, j] = c * p0 - s * p1 + gx * py
            P[a + 1, j] = s * p0 + c * p1 + gy * py
        for j in range(n):  # columns: M Jᵀ
            p0, p1, py = P[j, a], P[j, a + 1], P[j, L.YAW]
            P[j, a] = c * p0 - s * p1 + gx * py
            P[j, a + 1] = s * p0 + c * p1 + gy * py
# fmt: on


# =============================================================================================
# the stages of one step (module docstring, steps 1-3)
# =============================================================================================


# fmt: off
@inlined
def corrected_increments(Sg, s, lay, d0, d1, d2, e0, e1, e2, dt):
    """Sigma point s's IMU increments (Δθ~ = d, Δv~ = e) corrected by its own error states
    (Groves eq. 4.16, 14.1): Δθ = Δθ~ − M_g Δθ~ − b_g dt, Δv = Δv~ − m_a Δv~_z − b_a dt (m_a
    the lift-axis column of M_a). Returns (Δθ_x, Δθ_y, Δθ_z, Δv_x, Δv_y, Δv_z)."""
    ibg, iba, igs = lay[L.B_GYRO_BIAS], lay[L.B_ACCEL_BIAS], lay[L.B_GYRO_SCALE]
    ias = lay[L.B_ACCEL_SCALE]
    tx, ty, tz = d0, d1, d2
    vx, vy, vz = e0, e1, e2
    if igs >= 0:  # Δθ −= M_g Δθ~
        tx -= Sg[s, igs] * d0 + Sg[s, igs + 1] * d1 + Sg[s, igs + 2] * d2
        ty -= Sg[s, igs + 3] * d0 + Sg[s, igs + 4] * d1 + Sg[s, igs + 5] * d2
        tz -= Sg[s, igs + 6] * d0 + Sg[s, igs + 7] * d1 + Sg[s, igs + 8] * d2
    if ibg >= 0:  # Δθ −= b_g dt
        tx -= Sg[s, ibg] * dt
        ty -= Sg[s, ibg + 1] * dt
        tz -= Sg[s, ibg + 2] * dt
    if iba >= 0:  # Δv −= b_a dt
        vx -= Sg[s, iba] * dt
        vy -= Sg[s, iba + 1] * dt
        vz -= Sg[s, iba + 2] * dt
    if ias >= 0:  # lift-axis column of M_a: Δv −= m_a Δv~_z
        vx -= Sg[s, ias] * e2
        vy -= Sg[s, ias + 1] * e2
        vz -= Sg[s, ias + 2] * e2
    return tx, ty, tz, vx, vy, vz


@inlined
def point_ned(Sg, s, iw, cyg, syg):
    """Sigma point s's NED ground velocity (v_N, v_E) and wind (w_N, w_E, w_D) from its
    heading-frame pairs, by its own yaw of cos ``cyg``, sin ``syg`` (0 without a wind block)."""
    gvn, gve = _rz(Sg[s, L.VN], Sg[s, L.VE], cyg, syg)
    gwn = gwe = gwd = 0.0
    if iw >= 0:
        gwn, gwe = _rz(Sg[s, iw], Sg[s, iw + 1], cyg, syg)
        gwd = Sg[s, iw + 2]
    return gvn, gve, gwn, gwe, gwd


@inlined
def rate_vs_earth(s, tx, ty, tz, dt, cp, sl, cl, RT):
    """RT[s] = the corrected mean body rate over the interval relative to the Earth,
    Δθ/dt − C_n^b ω_ie^n (rad/s; ω_ie^n = Ω (cos L, 0, −sin L)), what the VDM's rate terms see."""
    wie_n, wie_d = OMEGA_IE * cl, -OMEGA_IE * sl
    RT[s, 0] = tx / dt - (cp[0] * wie_n + cp[6] * wie_d)
    RT[s, 1] = ty / dt - (cp[1] * wie_n + cp[7] * wie_d)
    RT[s, 2] = tz / dt - (cp[2] * wie_n + cp[8] * wie_d)


@inlined
def force_at_start(s, cv, pv, rho, de, da, dr, thr, air, RT, FP):
    """FP[s]: the VDM's specific force at the prior point, of air data ``air`` = (V, α, β,
    sin α, cos α), with the controls and density of t[k-1] (the interval's start, for the force
    rows' trapezoid)."""
    V, al, be, sa, ca = air
    FP[s, 0], FP[s, 1], FP[s, 2] = specific_force_nb(cv, pv, rho, V, al, be, sa, ca, RT[s, 0],
                                                     RT[s, 1], RT[s, 2], de, da, dr, thr)


@inlined
def moment_at_start(s, model, rho, de, da, dr, air, RT, shift, MP):
    """MP[s]: the VDM's angular acceleration (:func:`angular_accel_nb`) at the prior point, of
    air data ``air``, with the controls and density of t[k-1] and the point's corrected rate
    relative to the Earth at t[k-1] (its interval mean RT[s] less ``shift``)."""
    V, al, be, sa, ca = air
    MP[s, 0], MP[s, 1], MP[s, 2] = angular_accel_nb(
        model.cv, model.pv, model.J, model.Jinv, rho, V, al, be, sa, ca, RT[s, 0] - shift[0],
        RT[s, 1] - shift[1], RT[s, 2] - shift[2], de, da, dr)


@inlined
def ins_point(la, lon, h, vn, ve, vd, sl, cl, q, vx, vy, vz, tx, ty, tz, dt):
    """One INS step of a sigma point (:func:`man_sim.nav.ins.ins_step_core`, Groves 2013 §5.5):
    the branch-free series step (inlined) where it is exact (:func:`man_sim.nav.ins.series_ok`),
    else the guarded one (the rare case: an ordinary call of the compiled
    :func:`~man_sim.nav.ins.ins_step_sc`, not a second inlined copy). Returns the
    :data:`~man_sim.nav.layout.INS_OUT_NAMES` tuple."""
    q0, q1, q2, q3 = q
    if series_ok(tx, ty, tz, vn, dt):
        return ins_step_core(la, lon, h, vn, ve, vd, sl, cl, q0, q1, q2, q3, vx, vy, vz, tx, ty, tz,
                             dt, True)
    return ins_step_sc(la, lon, h, vn, ve, vd, sl, cl, q0, q1, q2, q3, vx, vy, vz, tx, ty, tz, dt)


@inlined
def point_out(s, r, Sg, Sf, CT, CSF, iw, gwn, gwe, e0):
    """Sf[s] from the INS output ``r``: position and NED velocity, the Euler angles (point 0
    by libm, every other from point 0's by the near-angle series ``e0`` = its (roll, sin, cos,
    pitch, sin, cos, yaw, sin, cos)), the other blocks carried, the pairs back to the heading
    frame of the new yaw (its cos/sin kept in CSF for the rows) and C_b^n in CT."""
    n = Sf.shape[1]
    for i in range(L.O_VD + 1):  # position and NED velocity (the state's first six)
        Sf[s, i] = r[i]
    c = quat_to_dcm_nb(r[L.O_Q0], r[L.O_Q1], r[L.O_Q2], r[L.O_Q3])
    for i in range(9):
        CT[s, i] = c[i]
    if s == 0:
        ro, pi_, yo = quat_to_euler_nb(r[L.O_Q0], r[L.O_Q1], r[L.O_Q2], r[L.O_Q3])
        Sf[0, L.ROLL], Sf[0, L.PITCH], Sf[0, L.YAW] = ro, pi_, yo
    else:
        Sf[s, L.ROLL], Sf[s, L.PITCH], Sf[s, L.YAW] = quat_to_euler_near_nb(
            r[L.O_Q0], r[L.O_Q1], r[L.O_Q2], r[L.O_Q3], e0[0], e0[1], e0[2], e0[3], e0[4], e0[5],
            e0[6], e0[7], e0[8])
    for i in range(L.NAV, n):
        Sf[s, i] = Sg[s, i]
    cyf, syf = math.cos(Sf[s, L.YAW]), math.sin(Sf[s, L.YAW])
    CSF[s, 0], CSF[s, 1] = cyf, syf
    Sf[s, L.VN], Sf[s, L.VE] = _rz(Sf[s, L.VN], Sf[s, L.VE], cyf, -syf)
    if iw >= 0:
        Sf[s, iw], Sf[s, iw + 1] = _rz(gwn, gwe, cyf, -syf)


@inner
def propagate_points(k, dt, inp, model, cfg, x, w):
    """f: every sigma point ``w.Sg`` through the INS on its own corrected increments into
    ``w.Sf`` (heading frame), with its yaw's cos/sin (``w.CSF``), its C_b^n (``w.CT``), its mean
    body rate relative to the Earth (``w.RT``) and its VDM specific force at the interval start
    (``w.FP``). Points of rows r >= NAV of the upper factor leave the navigation states at the
    central values, so they share the central quaternion and sin/cos L; points of rows r >= nd
    (a static state: the navigation and wind states central) also share its NED velocity, wind
    and prior air data, and its prior VDM force when their corrected rates are its own (the
    same numbers, not recomputed); the output Euler angles of every point come from the central
    one's by the near-angle series (exact to rounding)."""
    lay = cfg.lay
    iw = lay[L.B_WIND]
    use_force = cfg.flags[L.F_FORCE] != 0
    # the moment rows' ω̇~ is of t[k-1] (a central difference of the interval-mean rates of
    # steps k-1 and k): the VDM's at the prior point, its rate taken back from the interval mean
    # to t[k-1] by half the measured difference
    use_mom = cfg.flags[L.F_MOMENT] != 0 and math.isfinite(inp.z[k, L.M_MOMENT])
    shift = (0.0, 0.0, 0.0)
    if use_mom:
        shift = (0.5 * dt * inp.z[k, L.M_MOMENT], 0.5 * dt * inp.z[k, L.M_MOMENT + 1],
                 0.5 * dt * inp.z[k, L.M_MOMENT + 2])
    Sg, Sf, CT, CSF, RT, FP, MP = w.Sg, w.Sf, w.CT, w.CSF, w.RT, w.FP, w.MP
    cv, pv = model.cv, model.pv
    ns, n = Sg.shape
    d0, d1, d2 = inp.dth[k, 0], inp.dth[k, 1], inp.dth[k, 2]
    e0_, e1_, e2_ = inp.dv[k, 0], inp.dv[k, 1], inp.dv[k, 2]
    c = inp.ctrl  # the controls and density of t[k-1], the interval's start
    de, da, dr = c[k - 1, L.CTRL_DE], c[k - 1, L.CTRL_DA], c[k - 1, L.CTRL_DR]
    thr, rho = c[k - 1, L.CTRL_THROTTLE], inp.rho[k - 1]
    c0q = euler_to_quat_nb(x[L.ROLL], x[L.PITCH], x[L.YAW])
    sl0, cl0 = math.sin(x[L.LAT]), math.cos(x[L.LAT])
    cy0, sy0 = math.cos(x[L.YAW]), math.sin(x[L.YAW])
    e0 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ned0 = (0.0, 0.0, 0.0, 0.0, 0.0)
    air0 = (0.0, 0.0, 0.0, 0.0, 0.0)
    for s in range(ns):
        static = s > 0 and (s - 1) % n >= cfg.nd
        tx, ty, tz, vx, vy, vz = corrected_increments(Sg, s, lay, d0, d1, d2, e0_, e1_, e2_, dt)
        if static:
            ned = ned0
        elif s == 0 or (s - 1) % n >= L.NAV:  # the yaw is the central one: its cos/sin too
            ned = point_ned(Sg, s, iw, cy0, sy0)
        else:
            ned = point_ned(Sg, s, iw, math.cos(Sg[s, L.YAW]), math.sin(Sg[s, L.YAW]))
        gvn, gve, gwn, gwe, gwd = ned
        if s == 0 or (s - 1) % n >= L.NAV:
            q = c0q
            sl, cl = sl0, cl0
        else:
            q = euler_to_quat_nb(Sg[s, L.ROLL], Sg[s, L.PITCH], Sg[s, L.YAW])
            sl, cl = math.sin(Sg[s, L.LAT]), math.cos(Sg[s, L.LAT])
        cp = quat_to_dcm_nb(q[0], q[1], q[2], q[3])
        rate_vs_earth(s, tx, ty, tz, dt, cp, sl, cl, RT)
        if use_force or use_mom:
            if not static:
                u, v, ww = air_velocity_nb(cp, gvn, gve, Sg[s, L.VD], gwn, gwe, gwd)
                air = air_data_nb(u, v, ww)
            else:
                air = air0
            same = (static and RT[s, 0] == RT[0, 0] and RT[s, 1] == RT[0, 1]
                    and RT[s, 2] == RT[0, 2])
            if use_force:
                if same:
                    FP[s, 0], FP[s, 1], FP[s, 2] = FP[0, 0], FP[0, 1], FP[0, 2]
                else:
                    force_at_start(s, cv, pv, rho, de, da, dr, thr, air, RT, FP)
            if use_mom:
                if same:
                    MP[s, 0], MP[s, 1], MP[s, 2] = MP[0, 0], MP[0, 1], MP[0, 2]
                else:
                    moment_at_start(s, model, rho, de, da, dr, air, RT, shift, MP)
            if s == 0:
                air0 = air
        r = ins_point(Sg[s, L.LAT], Sg[s, L.LON], Sg[s, L.H], gvn, gve, Sg[s, L.VD], sl, cl, q,
                      vx, vy, vz, tx, ty, tz, dt)
        point_out(s, r, Sg, Sf, CT, CSF, iw, gwn, gwe, e0)
        if s == 0:  # the central point's NED pairs, Euler angles and their sin/cos, for the others
            ned0 = ned
            ro, pi_, yo = Sf[0, L.ROLL], Sf[0, L.PITCH], Sf[0, L.YAW]
            e0 = (ro, math.sin(ro), math.cos(ro), pi_, math.sin(pi_), math.cos(pi_), yo,
                  math.sin(yo), math.cos(yo))


@inner
def accel_scale_q(k, dt, inp, cfg, w):
    """This step's Q: the navigation block's, plus on the velocity the accelerometer scale/
    misalignment error whitened, ∝ |f − f̄|² (f̄ the part a bias absorbs, a low-pass of time
    constant ``accel_sf_tau``; :mod:`man_sim.nav.tuning`): the transients at turn entry and exit
    (the lift-axis column's coherent part is the m_a block). Returns |f − f̄|² (for R)."""
    tune = cfg.tune
    a_bar = math.exp(-dt / tune[L.T_ACCEL_SF_TAU]) if k > 1 else 0.0
    ef2 = 0.0
    for i in range(3):
        fi = inp.z[k, L.M_FORCE + i]
        w.fbar[i] = a_bar * w.fbar[i] + (1.0 - a_bar) * fi
        ef2 += (fi - w.fbar[i]) ** 2
    qv = tune[L.T_ACCEL_SF_Q] * ef2 * dt * dt
    for i in range(3):
        w.Qk[L.VN + i] = cfg.qd[L.VN + i] + qv
    return ef2


@inner
def wind_pull(dt, cfg, w):
    """The wind as its mean plus turbulence, w = m + d (Etkin 1972 §13; Gelb 1974 §3.8): the
    mean m (``wind_mean``, horizontal NED, a static block: a random constant with a slow walk)
    and d a first-order Gauss-Markov process of Dryden's σ and τ = L/V at the flight height,
    applied in NED to every propagated point (the wind is a dynamic block of the predict):

        w_h⁻ = m + φ_h (w_h − m),   w_D⁻ = φ_v w_D,   φ = e^(−dt/τ),   Q = σ²(1 − φ²).

    With GPS the filter learns m as the mean of what it sees of w (its σ then says how well a
    short GPS phase knows the mean of a turbulent wind); through the outage the turbulence
    stays bounded about m, and m's error stays a constant of the outage, as it is. A no-op
    without the mean block (a filter told calm air: the wind is a random constant)."""
    iw = cfg.lay[L.B_WIND]
    im = cfg.lay[L.B_WIND_MEAN]
    tune = cfg.tune
    if iw < 0 or im < 0 or tune[L.T_WIND_GM_TAU_H] <= 0.0:
        return
    ph = math.exp(-dt / tune[L.T_WIND_GM_TAU_H])
    pv = math.exp(-dt / tune[L.T_WIND_GM_TAU_V])
    w.Qk[iw] = w.Qk[iw + 1] = tune[L.T_WIND_GM_VAR_H] * (1.0 - ph * ph)
    w.Qk[iw + 2] = tune[L.T_WIND_GM_VAR_V] * (1.0 - pv * pv)
    Sf, CSF = w.Sf, w.CSF
    for s in range(Sf.shape[0]):
        wn, we = _rz(Sf[s, iw], Sf[s, iw + 1], CSF[s, 0], CSF[s, 1])
        wn = Sf[s, im] + ph * (wn - Sf[s, im])
        we = Sf[s, im + 1] + ph * (we - Sf[s, im + 1])
        Sf[s, iw], Sf[s, iw + 1] = _rz(wn, we, CSF[s, 0], -CSF[s, 1])
        Sf[s, iw + 2] = pv * Sf[s, iw + 2]


@inner
def model_error_decay(dt, cfg, x, P):
    """The VDM model-error block δf as a first-order Gauss-Markov process (Gelb 1974 §3.8):
    δf_k = φ δf_(k-1) + η, φ = e^(−dt/τ), Var η = σ²(1 − φ²) (in ``cfg.qd``, from the tuning).
    δf drives no state, so the transition is applied to the posterior before the sigma points
    are drawn: x_δ ← φ x_δ, the block's rows and columns of P scaled by φ (its own block by φ²);
    the predict then carries it as a static block and adds the Q."""
    imf = cfg.lay[L.B_MODEL_FORCE]
    if imf < 0:
        return
    phi = math.exp(-dt / cfg.tune[L.T_MODEL_TAU])
    n = x.shape[0]
    for i in range(imf, imf + 3):
        x[i] *= phi
        for j in range(n):
            P[i, j] *= phi
            P[j, i] *= phi


@inner
def rows_this_step(k, inp, cfg, w):
    """w.use: the row kinds fused at step k — those the architecture fuses (``cfg.flags``) whose
    every row has a sample (a finite ``inp.z``; the force rows have one from step 1 on)."""
    for r in range(L.N_KINDS):
        ok = cfg.flags[r] != 0
        m0 = L.ROW_START[r]
        for i in range(L.ROW_SIZE[r]):
            if not math.isfinite(inp.z[k, m0 + i]):
                ok = False
        w.use[r] = 1 if ok else 0
# fmt: on


# --- rows: the predicted measurement of one propagated point, one function each -------------


# fmt: off
@inlined
def h_air(V, al, be, Sf, s, lay):
    """Pitot and vanes (thesis eq. 2.38-2.40 in their measured coordinates): (1 + s) V + b,
    α + b_α, β + b_β (each term where the filter carries its block)."""
    iv = lay[L.B_VANE_BIAS]
    if iv >= 0:
        al += Sf[s, iv]
        be += Sf[s, iv + 1]
    return h_pitot(V, Sf, s, lay), al, be


@inlined
def h_baro(Sf, s, lay):
    """Barometric altimeter (thesis eq. 2.41): h + b_baro."""
    ibb = lay[L.B_BARO_BIAS]
    return Sf[s, L.H] + (Sf[s, ibb] if ibb >= 0 else 0.0)


@inlined
def h_mag(c, magref, Sf, s, lay):
    """Magnetometer: the unit Earth field in body axes, C_n^b R_z(δD) mⁿ/|mⁿ| (the told field
    turned by the declination error δD where the filter carries it), plus the bias b_m (in
    units of |mⁿ|) when the filter carries it."""
    mn, me = magref[0], magref[1]
    idd = lay[L.B_MAG_DECLINATION]
    if idd >= 0:
        sd, cd = math.sin(Sf[s, idd]), math.cos(Sf[s, idd])
        mn, me = cd * magref[0] - sd * magref[1], sd * magref[0] + cd * magref[1]
    mx, my, mz = dcm_t_mul_nb(c, mn, me, magref[2])
    ib = lay[L.B_MAG_BIAS]
    if ib >= 0:
        mx += Sf[s, ib]
        my += Sf[s, ib + 1]
        mz += Sf[s, ib + 2]
    return mx, my, mz


@inlined
def h_pitot(V, Sf, s, lay):
    """The pitot: (1 + s) V + b (the scale factor s and the bias b where the filter carries
    their blocks)."""
    isf, ib = lay[L.B_AIRSPEED_SCALE], lay[L.B_AIRSPEED_BIAS]
    v = (1.0 + Sf[s, isf]) * V if isf >= 0 else V
    return v + Sf[s, ib] if ib >= 0 else v


# <recipe: the h_<kind> function of a new row kind>
@inlined
def h_force(fx, fy, fz, fpx, fpy, fpz, Sf, s, lay):
    """Specific force over the interval: the trapezoid of the VDM at the prior point (``fp*``)
    and at this one (``f*``), plus m_a F̄_z, b_a and the structural residual δf (module
    docstring)."""
    fx = 0.5 * (fx + fpx)
    fy = 0.5 * (fy + fpy)
    fz = 0.5 * (fz + fpz)
    ias, iba = lay[L.B_ACCEL_SCALE], lay[L.B_ACCEL_BIAS]
    if ias >= 0:
        # m_a times the point's own F̄_z (fz, updated last): the measured f~_z as the
        # regressor would make the gain depend on this sample's noise, which the innovation
        # also holds — a bias along m_a's cross-covariances
        fx += Sf[s, ias] * fz
        fy += Sf[s, ias + 1] * fz
        fz += Sf[s, ias + 2] * fz
    if iba >= 0:
        fx += Sf[s, iba]
        fy += Sf[s, iba + 1]
        fz += Sf[s, iba + 2]
    imf = lay[L.B_MODEL_FORCE]
    if imf >= 0:  # the VDM's structural residual δf
        fx += Sf[s, imf]
        fy += Sf[s, imf + 1]
        fz += Sf[s, imf + 2]
    return fx, fy, fz


@inner
def measure_points(k, inp, model, cfg, w):
    """h of every propagated point into ``w.Hz``, the rows packed air, baro, mag, gps, then
    force (last, so that the innovation gate can drop it by shortening m)."""
    lay = cfg.lay
    iw = lay[L.B_WIND]
    Sf, Hz, CSF, CT, RT, FP, MP, use = w.Sf, w.Hz, w.CSF, w.CT, w.RT, w.FP, w.MP, w.use
    cv, pv, magref = model.cv, model.pv, model.magref
    ctrl, rk = inp.ctrl, inp.rho[k]
    de, da, dr, thr = ctrl[k, L.CTRL_DE], ctrl[k, L.CTRL_DA], ctrl[k, L.CTRL_DR], ctrl[k, L.CTRL_THROTTLE]
    for s in range(Sf.shape[0]):
        c = (CT[s, 0], CT[s, 1], CT[s, 2], CT[s, 3], CT[s, 4], CT[s, 5], CT[s, 6], CT[s, 7],
             CT[s, 8])
        wn = we = wd = 0.0
        if iw >= 0:
            wn, we = _rz(Sf[s, iw], Sf[s, iw + 1], CSF[s, 0], CSF[s, 1])
            wd = Sf[s, iw + 2]
        fvn, fve = _rz(Sf[s, L.VN], Sf[s, L.VE], CSF[s, 0], CSF[s, 1])
        u, v, ww = air_velocity_nb(c, fvn, fve, Sf[s, L.VD], wn, we, wd)
        V, al, be, sa, ca = air_data_nb(u, v, ww)
        j = 0
        if use[L.F_AIR]:
            Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = h_air(V, al, be, Sf, s, lay)
            j += 3
        if use[L.F_BARO]:
            Hz[s, j] = h_baro(Sf, s, lay)
            j += 1
        if use[L.F_MAG]:
            Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = h_mag(c, magref, Sf, s, lay)
            j += 3
        if use[L.F_GPS]:
            for i in range(L.N_GPS):
                Hz[s, j + i] = Sf[s, L.GPS_STATES[i]]
            Hz[s, j + L.G_VN], Hz[s, j + L.G_VE] = fvn, fve  # the GPS velocity is NED
            j += L.N_GPS
        if use[L.F_PITOT]:
            Hz[s, j] = h_pitot(V, Sf, s, lay)
            j += 1
        if use[L.F_BETA0]:  # synthetic sideslip: the point's β against a measured 0
            Hz[s, j] = be
            j += 1
        if use[L.F_MOMENT]:  # the prior point's ω̇ (propagate_points)
            Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = MP[s, 0], MP[s, 1], MP[s, 2]
            j += 3
        # <recipe: the h of a new row kind>
        if use[L.F_FORCE]:
            # Δv~/dt is the mean over the interval: the VDM averaged over its two ends (the
            # prior point with the controls of t[k-1], this one with those of t[k])
            fx, fy, fz = specific_force_nb(cv, pv, rk, V, al, be, sa, ca, RT[s, 0], RT[s, 1],
                                           RT[s, 2], de, da, dr, thr)
            Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = h_force(fx, fy, fz, FP[s, 0], FP[s, 1],
                                                           FP[s, 2], Sf, s, lay)


@inner
def wind_terms(k, inp, model, cfg, c, vn, ve, vd, wn, we, wd, w):
    """w.wsen: the wind sensitivities S_i = Σ_j (∂h_i/∂w_j)² of the force and air rows at the
    central point (NED velocity ``v*`` and wind ``w*``), scaled by what they carry: the sub-step
    turbulence into the force rows (every aircraft by its own sensitivity) and, without wind
    states, the unknown wind into the force and air rows (:mod:`man_sim.nav.tuning`)."""
    tune = cfg.tune
    wk = tune[L.T_WIND_SIGMA2_K] if cfg.lay[L.B_WIND] < 0 else 0.0
    tx_, ty_, tz_ = tune[L.T_TURB_X], tune[L.T_TURB_Y], tune[L.T_TURB_Z]
    wsen = w.wsen
    if (wk > 0.0 or tx_ + ty_ + tz_ > 0.0) and (w.use[L.F_FORCE] or w.use[L.F_AIR]):
        ctrl = inp.ctrl
        wind_sensitivity(c, vn - wn, ve - we, vd - wd, model.cv, model.pv, inp.rho[k], w.RT[0, 0],
                         w.RT[0, 1], w.RT[0, 2], ctrl[k, L.CTRL_DE], ctrl[k, L.CTRL_DA],
                         ctrl[k, L.CTRL_DR], ctrl[k, L.CTRL_THROTTLE], wsen)
        for i in range(3):
            wsen[L.WS_FX + i] *= wk + (tx_, ty_, tz_)[i]
        for i in range(L.WS_TAS, L.WS_BETA + 1):
            wsen[i] *= wk
    else:
        for i in range(6):
            wsen[i] = 0.0


# --- z and R of each row kind, packed from ``m``; each returns the next free row ------------


@inner
def zr_air(m, k, z, tune, w):
    """Pitot and vanes: their noise plus the unknown wind's share (``wsen``)."""
    for i in range(3):
        w.z[m + i] = z[k, L.M_AIR + i]
        w.rows[m + i] = L.M_AIR + i
    w.Rm[m] = tune[L.T_R_TAS] + w.wsen[L.WS_TAS]
    w.Rm[m + 1] = tune[L.T_R_ALPHA] + w.wsen[L.WS_ALPHA]
    w.Rm[m + 2] = tune[L.T_R_BETA] + w.wsen[L.WS_BETA]
    return m + 3


@inner
def zr_scalar(m, k, z, row, r, w):
    """One row of ``MEAS_NAMES`` index ``row`` with noise variance ``r``."""
    w.z[m] = z[k, row]
    w.rows[m] = row
    w.Rm[m] = r
    return m + 1


@inner
def zr_baro(m, k, z, tune, w):
    """The altimeter."""
    return zr_scalar(m, k, z, L.M_BARO, tune[L.T_R_BARO], w)


@inner
def zr_mag(m, k, z, tune, w):
    """The magnetometer (unit field, per axis)."""
    for i in range(3):
        w.z[m + i] = z[k, L.M_MAG + i]
        w.rows[m + i] = L.M_MAG + i
        w.Rm[m + i] = tune[L.T_R_MAG]
    return m + 3


@inner
def zr_gps(m, k, z, tune, w):
    """GPS position (lat, lon rad; h m) and NED velocity."""
    for i in range(L.N_GPS):
        w.z[m + i] = z[k, L.M_GPS + i]
        w.rows[m + i] = L.M_GPS + i
    w.Rm[m + L.G_LAT], w.Rm[m + L.G_LON] = tune[L.T_R_GPS_LAT], tune[L.T_R_GPS_LON]
    w.Rm[m + L.G_H] = tune[L.T_R_GPS_H]
    w.Rm[m + L.G_VN] = w.Rm[m + L.G_VE] = w.Rm[m + L.G_VD] = tune[L.T_R_GPS_V]
    return m + L.N_GPS


@inner
def zr_pitot(m, k, z, tune, w):
    """Pitot alone: the airspeed row's noise (``r_tas``)."""
    return zr_scalar(m, k, z, L.M_PITOT, tune[L.T_R_TAS], w)


@inner
def zr_beta0(m, k, z, tune, w):
    """Synthetic sideslip: z = 0 with the told sideslip spread (``r_beta0``)."""
    return zr_scalar(m, k, z, L.M_BETA0, tune[L.T_R_BETA0], w)


@inner
def zr_moment(m, k, inp, model, cfg, c, vn, ve, vd, wn, we, wd, w):
    """The differenced gyro rates ω̇~ of t[k-1]: their noise and the model floor (``r_mom_*``,
    :func:`man_sim.nav.tuning.derive`), the told VDM error ε²·k·σ_c² and the unknown
    turbulence rates through the damping (``mom_turb_*`` · d², :func:`moment_sigma_nb` at the
    central point, with the controls and density of t[k-1])."""
    tune, ctrl, rk = cfg.tune, inp.ctrl, inp.rho[k - 1]
    u, v, ww = air_velocity_nb(c, vn, ve, vd, wn, we, wd)
    V, al, be, _, _ = air_data_nb(u, v, ww)
    sp, sq, sr, kp, kq, kr = moment_sigma_nb(model.cv, model.pv, model.Jinv, rk, V, al, be,
                                             w.RT[0, 0], w.RT[0, 1], w.RT[0, 2],
                                             ctrl[k - 1, L.CTRL_DE], ctrl[k - 1, L.CTRL_DA],
                                             ctrl[k - 1, L.CTRL_DR])
    for i in range(3):
        w.z[m + i] = inp.z[k, L.M_MOMENT + i]
        w.rows[m + i] = L.M_MOMENT + i
    vk = tune[L.T_VDM_K]
    w.Rm[m] = tune[L.T_R_MOM_P] + vk * sp * sp + tune[L.T_MOM_TURB_P] * kp * kp
    w.Rm[m + 1] = tune[L.T_R_MOM_Q] + vk * sq * sq + tune[L.T_MOM_TURB_Q] * kq * kq
    w.Rm[m + 2] = tune[L.T_R_MOM_R] + vk * sr * sr + tune[L.T_MOM_TURB_R] * kr * kr
    return m + 3


# <recipe: the zr_<kind> function of a new row kind>
@inner
def zr_force(m, k, ef2, inp, model, cfg, c, vn, ve, vd, wn, we, wd, w):
    """The specific force: the accelerometer noise and model floor, the told VDM error ε²·k·σ_c²
    (:func:`force_sigma_nb` at the central point), the whitened accelerometer scale term and
    the wind's share (``wsen``)."""
    tune, ctrl, rk = cfg.tune, inp.ctrl, inp.rho[k]
    u, v, ww = air_velocity_nb(c, vn, ve, vd, wn, we, wd)
    V, al, be, sa, ca = air_data_nb(u, v, ww)
    sx, sy, sz = force_sigma_nb(model.cv, model.pv, rk, V, al, be, sa, ca, w.RT[0, 0], w.RT[0, 1],
                                w.RT[0, 2], ctrl[k, L.CTRL_DE], ctrl[k, L.CTRL_DA],
                                ctrl[k, L.CTRL_DR])
    rasf = tune[L.T_ACCEL_SF_R] * ef2
    for i in range(3):
        w.z[m + i] = inp.z[k, L.M_FORCE + i]
        w.rows[m + i] = L.M_FORCE + i
    w.Rm[m] = tune[L.T_R_FX] + tune[L.T_VDM_K] * sx * sx + rasf + w.wsen[L.WS_FX]
    w.Rm[m + 1] = tune[L.T_R_FY] + tune[L.T_VDM_K] * sy * sy + rasf + w.wsen[L.WS_FY]
    w.Rm[m + 2] = tune[L.T_R_FZ] + tune[L.T_VDM_K] * sz * sz + rasf + w.wsen[L.WS_FZ]
    return m + 3


@inner
def measurements(k, ef2, inp, model, cfg, w):
    """z and R of this step, packed as :func:`measure_points` packs h (``w.z``, ``w.Rm``,
    ``w.rows``); the state-dependent R terms at the central propagated point. Returns m, the rows
    fused; ``ST_RUN_GATED``/``ST_N_GATED`` count the force samples the innovation gate left out (Bar-Shalom
    et al. 2001 §7.4: a force sample whose normalised innovation exceeds the χ²(3) gate is an
    outlier of the model, a control step inside the interval; never more than
    :data:`GATE_RUN` steps in a row: a filter that has lost the model must not stop listening
    to it)."""
    tune, z = cfg.tune, inp.z
    iw = cfg.lay[L.B_WIND]
    Sf, CSF, CT = w.Sf, w.CSF, w.CT
    c = (CT[0, 0], CT[0, 1], CT[0, 2], CT[0, 3], CT[0, 4], CT[0, 5], CT[0, 6], CT[0, 7], CT[0, 8])
    vn, ve = _rz(Sf[0, L.VN], Sf[0, L.VE], CSF[0, 0], CSF[0, 1])  # the central point, NED
    wn = we = wd = 0.0
    if iw >= 0:
        wn, we = _rz(Sf[0, iw], Sf[0, iw + 1], CSF[0, 0], CSF[0, 1])
        wd = Sf[0, iw + 2]
    vd = Sf[0, L.VD]
    wind_terms(k, inp, model, cfg, c, vn, ve, vd, wn, we, wd, w)
    m = 0
    if w.use[L.F_AIR]:
        m = zr_air(m, k, z, tune, w)
    if w.use[L.F_BARO]:
        m = zr_baro(m, k, z, tune, w)
    if w.use[L.F_MAG]:
        m = zr_mag(m, k, z, tune, w)
    if w.use[L.F_GPS]:
        m = zr_gps(m, k, z, tune, w)
    if w.use[L.F_PITOT]:
        m = zr_pitot(m, k, z, tune, w)
    if w.use[L.F_BETA0]:
        m = zr_beta0(m, k, z, tune, w)
    if w.use[L.F_MOMENT]:
        m = zr_moment(m, k, inp, model, cfg, c, vn, ve, vd, wn, we, wd, w)
    # <recipe: the z and R of a new row kind>
    if w.use[L.F_FORCE]:
        mf = zr_force(m, k, ef2, inp, model, cfg, c, vn, ve, vd, wn, we, wd, w)
        if (tune[L.T_FORCE_GATE] > 0.0 and w.stat[ST_RUN_GATED] < GATE_RUN
                and _nis3(w.Hz, m, w.z, w.Rm, cfg.wm, cfg.wc) > tune[L.T_FORCE_GATE]):
            w.stat[ST_N_GATED] += 1
            w.stat[ST_RUN_GATED] += 1
        else:
            w.stat[ST_RUN_GATED] = 0
            m = mf
    else:
        w.stat[ST_RUN_GATED] = 0
    return m


@inner
def freeze(k, inp, cfg, x, P, w):
    """The states this update leaves alone (Schmidt's consider filter: the consider blocks from
    their freeze time, and the yaw in the outage when ``yaw_consider`` is set): their indices,
    means and own covariance saved in ``w.fr``, ``w.xc``, ``w.Pcc``. Returns their count."""
    nf = 0
    for i in range(cfg.cons.shape[0]):
        if inp.t[k] >= cfg.t_cons[i]:
            w.fr[nf] = cfg.cons[i]
            nf += 1
    if cfg.tune[L.T_YAW_CONSIDER] != 0.0 and inp.t[k] >= cfg.t_out:  # heading in the outage
        w.fr[nf] = L.YAW
        nf += 1
    for i in range(nf):
        w.xc[i] = x[w.fr[i]]
        for j in range(nf):
            w.Pcc[i, j] = P[w.fr[i], w.fr[j]]
    return nf


@inner
def restore(nf, x, P, w):
    """The frozen states' means and own covariance put back after the update (their cross
    terms with the estimated states keep the update)."""
    for i in range(nf):
        x[w.fr[i]] = w.xc[i]
        for j in range(nf):
            P[w.fr[i], w.fr[j]] = w.Pcc[i, j]


@inlined
def all_finite(x, P):
    """The state and the upper triangle of P are finite."""
    n = x.shape[0]
    for i in range(n):
        if not math.isfinite(x[i]):
            return False
        for j in range(i, n):
            if not math.isfinite(P[i, j]):
                return False
    return True


@inner
def write_outputs(k, m, cfg, x, P, w, X, Pd, P9, INN):
    """Step k's outputs in NED: the state's pairs by R_z(ψ), the variances of J P Jᵀ (only the
    pairs' change: :func:`_rotated_pair_variances`), the navigation block of J P Jᵀ every
    ``dec`` steps (the wind pair leaves it alone, :func:`_rotate_pairs` on the 9×9 block), the
    innovations by row. The same arithmetic as rotating the whole P."""
    n = x.shape[0]
    iw = cfg.lay[L.B_WIND]
    for i in range(n):
        X[k, i] = x[i]
        Pd[k, i] = P[i, i]
    cyx, syx = math.cos(x[L.YAW]), math.sin(x[L.YAW])
    X[k, L.VN], X[k, L.VE] = _rz(x[L.VN], x[L.VE], cyx, syx)
    Pd[k, L.VN], Pd[k, L.VE] = _rotated_pair_variances(P, x, L.VN, 1.0)
    if iw >= 0:
        X[k, iw], X[k, iw + 1] = _rz(x[iw], x[iw + 1], cyx, syx)
        Pd[k, iw], Pd[k, iw + 1] = _rotated_pair_variances(P, x, iw, 1.0)
    if k % cfg.dec == 0:
        x9, P9k = w.x9, w.P9k
        for i in range(L.NAV):
            x9[i] = x[i]
            for j in range(L.NAV):
                P9k[i, j] = P[i, j]
        _rotate_pairs(P9k, x9, -1, 1.0)
        for i in range(L.NAV):
            for j in range(L.NAV):
                P9[k // cfg.dec, i, j] = P9k[i, j]
    for j in range(m):
        INN[k, w.rows[j]] = w.innov[j]


@inlined
def _rotated_pair_variances(P, x, a, sgn):
    """The diagonal entries (a, a), (a+1, a+1) of J P Jᵀ for the pair at ``a`` (velocity or
    wind; :func:`_rotate_pairs`'s arithmetic, in its order): the rows' pass at the pair's and the
    yaw's columns, then the columns' pass at the pair's rows."""
    c, s = math.cos(x[L.YAW]), sgn * math.sin(x[L.YAW])
    ox, oy = c * x[a] - s * x[a + 1], s * x[a] + c * x[a + 1]
    gx, gy = -sgn * oy, sgn * ox
    Y = L.YAW
    r_aa = c * P[a, a] - s * P[a + 1, a] + gx * P[Y, a]
    r_ab = c * P[a, a + 1] - s * P[a + 1, a + 1] + gx * P[Y, a + 1]
    r_ay = c * P[a, Y] - s * P[a + 1, Y] + gx * P[Y, Y]
    r_ba = s * P[a, a] + c * P[a + 1, a] + gy * P[Y, a]
    r_bb = s * P[a, a + 1] + c * P[a + 1, a + 1] + gy * P[Y, a + 1]
    r_by = s * P[a, Y] + c * P[a + 1, Y] + gy * P[Y, Y]
    return c * r_aa - s * r_ab + gx * r_ay, s * r_ba + c * r_bb + gy * r_by
# fmt: on


# =============================================================================================
# the kernel
# =============================================================================================


@njit(**JIT)
def strapdown_start(cfg, x0, P0, N):
    """The run's state before step 1: ``x0`` (n,) and ``P0`` (n, n) in NED turned into the heading
    frame the filter carries (module docstring), the work arrays (:class:`Work`) and the outputs
    for ``N`` steps with row 0 written. Returns (x, P, w, X, Pd, P9, INN): the state and its
    covariance (heading frame); the state (N, n) and its variances (N, n) in NED, the navigation
    block of P every ``cfg.dec`` steps, the innovations (N, M_MAX) by
    :data:`~man_sim.nav.layout.MEAS_NAMES`, each row written as its step is taken
    (:func:`strapdown_steps`).

    The run: ``inp`` :class:`Inputs`, ``model`` :class:`Model`, ``cfg`` :class:`Config`."""
    n = x0.shape[0]
    iw = cfg.lay[L.B_WIND]
    X = np.full((N, n), np.nan)
    Pd = np.full((N, n), np.nan)
    P9 = np.full(((N - 1) // cfg.dec + 1, L.NAV, L.NAV), np.nan)
    INN = np.full((N, L.M_MAX), np.nan)
    x = x0.copy()
    P = P0.copy()
    for i in range(n):
        X[0, i] = x[i]
        Pd[0, i] = P[i, i]
    for i in range(L.NAV):
        for j in range(L.NAV):
            P9[0, i, j] = P[i, j]
    # the filter carries the horizontal velocity and wind in the heading frame (module docstring)
    _rotate_pairs(P, x, iw, -1.0)
    cyx, syx = math.cos(x[L.YAW]), math.sin(x[L.YAW])
    x[L.VN], x[L.VE] = _rz(x[L.VN], x[L.VE], cyx, -syx)
    if iw >= 0:
        x[iw], x[iw + 1] = _rz(x[iw], x[iw + 1], cyx, -syx)
    w = _work(n, cfg.cons.shape[0])
    for i in range(n):
        w.Qk[i] = cfg.qd[i]
    return x, P, w, X, Pd, P9, INN


# fmt: off
@njit(**JIT)
def strapdown_steps(k0, k1, inp, model, cfg, x, P, w, X, Pd, P9, INN):
    """Steps k0 .. k1 − 1 of the run, in place on the state ``x``, ``P`` (heading frame), the work
    arrays ``w`` and the outputs (:func:`strapdown_start`). Step k reads ``inp`` at rows k − 1 and
    k only, so a caller may fill the rows as the samples arrive (:mod:`man_sim.nav.online`); a
    batch run (:func:`man_sim.nav.man.run_strapdown`) takes steps 1 .. N − 1 in one call.
    Returns (code, k): :data:`OK` and k1, or the failure code (:data:`BAD_P`, :data:`BAD_S`,
    :data:`NON_FINITE`) and its step.

    Each step: :func:`model_error_decay`, sigma points, :func:`propagate_points`,
    :func:`accel_scale_q`, :func:`wind_pull`, the predict (:func:`~man_sim.nav.ukf.
    predict_static_nb`), :func:`rows_this_step`, :func:`measure_points`, :func:`measurements`,
    the update between :func:`freeze` and :func:`restore`, :func:`write_outputs`."""
    t = inp.t
    for k in range(k0, k1):
        dt = t[k] - t[k - 1]
        model_error_decay(dt, cfg, x, P)
        if not sigma_points_lapack_nb(x, P, cfg.lam, w.U, w.Sg):
            return BAD_P, k
        propagate_points(k, dt, inp, model, cfg, x, w)
        ef2 = accel_scale_q(k, dt, inp, cfg, w)
        wind_pull(dt, cfg, w)
        # the predict transforms the dynamic states (navigation, wind: it turns with the heading
        # frame); every other block is static, a random walk or a constant
        predict_static_nb(cfg.wm, cfg.wc, w.Sf, L.YAW, cfg.nd, x, P, w.DX, w.WDT, w.Qk)
        rows_this_step(k, inp, cfg, w)
        measure_points(k, inp, model, cfg, w)
        m = measurements(k, ef2, inp, model, cfg, w)
        nf = freeze(k, inp, cfg, x, P, w)
        if m > 0 and not ukf_update_blas_nb(x, P, w.WDT, w.Hz, m, w.z, w.Rm, cfg.wm, cfg.wc,
                                            w.innov):
            return BAD_S, k
        restore(nf, x, P, w)
        x[L.YAW] = wrap_pi_exact_nb(x[L.YAW])
        if not all_finite(x, P):
            return NON_FINITE, k
        write_outputs(k, m, cfg, x, P, w, X, Pd, P9, INN)
    return OK, k1
# fmt: on


@njit(**JIT)
def n_gated(w):
    """The force samples the innovation gate has left out so far (:class:`Work`'s counter, which
    Python cannot read from the structref itself)."""
    return w.stat[ST_N_GATED]
