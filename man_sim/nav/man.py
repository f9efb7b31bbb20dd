"""The model-aided navigation (MAN) UKF of the thesis (§2.4.3, eq. 2.35-2.41), as one numba run.

State (12): ``x = [lat lon h vN vE vD φ θ ψ p q r]`` — geodetic rad, m (WGS84), NED ground
velocity m/s, Euler 3-2-1 rad, and the *inertial* body rates ω_ib^b rad/s (what the gyros sense).

Per filter step k (interval (t[k-1], t[k]], dt):

1. sigma points χ of (x, P) (Merwe scaled, weights from filterpy; :mod:`man_sim.nav.ukf`);
2. **f** (eq. 2.35): each χ through the strapdown INS (:func:`man_sim.nav.ins.ins_step_scalar`)
   with the accelerometer increment Δv_k for velocity and the sigma point's *own* rates
   (p, q, r)·dt as the attitude increment — "these estimated p, q and r are used within the INS
   mechanism for attitude prediction as opposed to the IMU measured values"; the rates are a
   random walk (unchanged by f; Q adds the walk);
3. **h** (eq. 2.36-2.37): the *same prior* χ through the VDM (:mod:`man_sim.nav.vdm`, controls
   and ρ at the interval midpoint, an assumed wind, zero by default). Per sigma point::

       h(χ) = [ v_INS − v_VDM (3),  wrap(Φ_INS − Φ_VDM) (3),  p q r of χ_f (3),
                u v w of χ_f (3, airspeed archs),  h of χ_f (1, altimeter archs) ]
       z    = [ 0 0 0 0 0 0,  p_IMU q_IMU r_IMU,  u_m v_m w_m,  a_m ]

   with u_m = V cos α cos β, v_m = V sin β, w_m = V sin α cos β (eq. 2.38-2.40) from the
   measured airspeed V and vanes α, β, predicted as C_n^b(vⁿ − wⁿ) of χ_f, and a_m the
   altimeter (eq. 2.41);
4. the filterpy UKF update with R.

Architectures (:data:`ARCHS`): ``baseline`` (9 measurements), ``airspeed`` (12), ``altimeter``
(10), ``airspeed_altimeter`` (13). Air-data rows are used only at steps where the measurement
is finite (NaN = no sample this step).

Q and R (:func:`tuning`) are *diagonal variances per filter step* (units² of the state/
measurement). ``"thesis"`` is Table 4.1 read as variances — its attitude and rate entries are
(0.01°)² = 3.05e-8 rad² and (0.1°/s)² = 3.05e-6 (rad/s)², squares of round numbers, which is
what identifies them as variances. ``"man-sim"`` (the default) scales with dt; see
:func:`tuning` for why Table 4.1 cannot aid at 100 Hz.

Divergence (non-positive-definite (n+λ)P or S, non-finite state) ends the run with status
``diverged`` and the time; the rest of the output is NaN. No exception escapes the kernel.

Cost: the trig of each sigma point is computed once per step and shared by the INS and the VDM
(:func:`sigma_trig_nb`: one sin/cos pair per Cholesky row for the two points x ± U[k], by angle
addition); sin/cos half a step away, the rotation-vector terms and the INS/VDM output angles
come from series about the known values (:mod:`man_sim.trig`, exact to ~1e-16), so a step makes
~25 atan2 and a few dozen sin/cos calls instead of ~1,250 libm calls. The INS step and the VDM
run over all 25 sigma points at once in state-major work arrays with the fixed row length
:data:`~man_sim.nav.vdm.NS`, which LLVM vectorises (AVX2, 4 points per instruction): the loops
hold no libm calls (the INS uses its series-only form when :func:`~man_sim.nav.ins.series_ok`
holds for every point, else the guarded one point by point; the VDM's atan2/asin sit in a pass
of their own), no array arguments (coefficients go in as tuples) and no run-time overlap
checks (constant strides). All kernels use numba's ``error_model="numpy"`` (a division by zero
gives inf/NaN, caught as ``diverged``, instead of raising; without it every division carries
a zero test and no loop vectorises). ``benchmarks/nav.py`` measures the step.

Numerics (measured in ``tests/test_ukf.py``): :func:`man_kernel` equals
:func:`filterpy_reference` to a few 1e-8 of the filter's own σ per state over 100 steps at
α = 0.5, which is the round-off sensitivity of the filter itself (filterpy against filterpy
with a 1-ulp change of x0 differs by the same amount). Two things set it: the
pseudo-measurements are differences of one-step predictions of O(10) m/s and O(1) rad
quantities that resolve O(dt) discrepancies (≈10 significant digits survive), and lat/lon
are absolute radians whose ulp (1.4 nm) is ~1e-9 σ, summed with weights up to |W0|. At the
default α = 1e-3 (|W0| ≈ 1e6) the same round-off reaches ~1e-2 σ in 100 steps and 0.1-0.9 m
of horizontal position in 300 s (velocity ~1e-5 m/s): results there are reproducible bit for
bit, but any change of arithmetic (or a 1-ulp change of x0) moves them by that much.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from man_sim.airframe import Airframe
from man_sim.attitude import (
    euler_to_dcm_nb,
    euler_to_quat_sc_nb,
    quat_to_dcm_nb,
    quat_to_euler_near_nb,
)
from man_sim.nav.ins import ins_step_core, series_ok
from man_sim.nav.ukf import (
    merwe_weights,
    sigma_points_nb,
    ukf_update_nb,
    unscented_mean_cov_nb,
    update_work,
    wrap_angle,
    wrap_angle_nb,
)
from man_sim.nav.vdm import NS, VDM, vdm_soa_work, vdm_step_soa_nb
from man_sim.trig import sincos_pm_nb

#: State names, in order.
STATE_NAMES: tuple[str, ...] = (
    "lat", "lon", "h", "vn", "ve", "vd", "roll", "pitch", "yaw", "p", "q", "r",
)  # fmt: skip
#: Measurement names (rows of the 13-vector; an architecture uses a subset).
MEAS_NAMES: tuple[str, ...] = (
    "dvn", "dve", "dvd", "droll", "dpitch", "dyaw", "p", "q", "r", "u", "v", "w", "h",
)  # fmt: skip
#: architecture → (uses airspeed/vanes, uses altimeter)
ARCHS: dict[str, tuple[bool, bool]] = {
    "baseline": (False, False),
    "airspeed": (True, False),
    "altimeter": (False, True),
    "airspeed_altimeter": (True, True),
}
_STATUS = {0: "ok", 1: "diverged", 2: "diverged", 3: "diverged"}
_WHY = {
    1: "state covariance not positive definite (Cholesky of (n+λ)P failed)",
    2: "innovation covariance not positive definite (Cholesky of S failed)",
    3: "non-finite state or covariance",
}


def tuning(name: str = "man-sim", dt: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    """(Q (12,), R (13,)) diagonal variances per filter step for a named preset.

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
    5e-3 rad/s, u/v/w 0.5 m/s (pitot/vanes), altimeter 1 m.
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


@njit(cache=True, error_model="numpy")
def _h_sigma(xf, y, wind, use_air, use_alt, out):
    """Predicted measurements for one sigma point (χ_f = INS, y = VDM of the prior) into
    ``out``, compactly: rows 0-8 always, then u v w if ``use_air``, then h if ``use_alt``
    (the order of :data:`MEAS_NAMES`, skipping rows not used). Returns the row count."""
    _h_core(xf, y, out)
    m = 9
    if use_air:
        _h_air(xf, wind, out, m)
        m = 12
    if use_alt:
        out[m] = xf[2]
        m += 1
    return m


@njit(cache=True, error_model="numpy")
def _h_core(xf, y, out):
    """Rows 0-8 of h: v_INS − v_VDM, wrap(Φ_INS − Φ_VDM), p q r of χ_f (eq. 2.36-2.37)."""
    for i in range(3):
        out[i] = xf[3 + i] - y[3 + i]
    for i in range(3):
        out[3 + i] = wrap_angle_nb(xf[6 + i] - y[6 + i])
    for i in range(3):
        out[6 + i] = xf[9 + i]


@njit(cache=True, error_model="numpy")
def _h_air(xf, wind, out, j):
    """u v w = C_n^b (vⁿ − wⁿ) of χ_f into out[j:j+3] (eq. 2.38-2.40)."""
    _h_air_dcm(euler_to_dcm_nb(xf[6], xf[7], xf[8]), xf, wind, out, j)


@njit(cache=True, error_model="numpy")
def _h_air_dcm(c, xf, wind, out, j):
    """:func:`_h_air` with C_b^n (row-major 9-tuple) given (the kernel has it from the INS
    quaternion, no trig)."""
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = c
    an, ae, ad = xf[3] - wind[0], xf[4] - wind[1], xf[5] - wind[2]
    out[j] = c00 * an + c10 * ae + c20 * ad
    out[j + 1] = c01 * an + c11 * ae + c21 * ad
    out[j + 2] = c02 * an + c12 * ae + c22 * ad


@njit(cache=True, error_model="numpy")
def sigma_trig_nb(x, U, TR):
    """sin/cos of the latitude and of the *half* Euler angles at every Merwe sigma point into
    ``TR`` (8·(2n+1), state-major: row c at c·(2n+1)) = [sin L, cos L, sin φ/2, cos φ/2, sin θ/2, cos θ/2, sin ψ/2, cos ψ/2].

    ``U`` is the upper factor :func:`~man_sim.nav.ukf.sigma_points_nb` left (χ_{k+1} = x + U[k],
    χ_{n+k+1} = x − U[k]). The central values come from libm; the pair x ± U[k, j] shares one
    sin/cos of U[k, j] through the angle-addition formula (:func:`man_sim.trig.sincos_pm_nb`),
    and rows k > j of the triangular U leave state j at the central value. 27 sin/cos pairs
    instead of 100 per step; the values equal libm's at the sigma points to a few ulp.
    """
    n = x.shape[0]
    ns = 2 * n + 1
    for c in range(4):
        j = 0 if c == 0 else 5 + c
        f = 1.0 if c == 0 else 0.5
        s0, c0 = math.sin(f * x[j]), math.cos(f * x[j])
        TR[2 * c * ns], TR[(2 * c + 1) * ns] = s0, c0
        for k in range(n):
            u = U[k, j] if k <= j else 0.0
            if u == 0.0:
                TR[2 * c * ns + k + 1], TR[(2 * c + 1) * ns + k + 1] = s0, c0
                TR[2 * c * ns + n + k + 1], TR[(2 * c + 1) * ns + n + k + 1] = s0, c0
            else:
                sp_, cp_, sm_, cm_ = sincos_pm_nb(s0, c0, f * u)
                TR[2 * c * ns + k + 1], TR[(2 * c + 1) * ns + k + 1] = sp_, cp_
                TR[2 * c * ns + n + k + 1], TR[(2 * c + 1) * ns + n + k + 1] = sm_, cm_


@njit(cache=True, error_model="numpy", inline="always")
def _ins_points(XT, T, TR, dvx, dvy, dvz, dt, FT, series):
    """The INS step (eq. 2.35) of all NS sigma points, state-major (``XT``, ``T``, ``TR`` as in
    :func:`man_kernel`) into ``FT`` (10·NS: lat lon h vN vE vD q0..q3). ``series`` must be a
    constant at the call site: after inlining it selects the series-only step
    (:func:`~man_sim.nav.ins.ins_step_series`: branch-free, the loop vectorises) or the guarded
    one (:func:`~man_sim.nav.ins.ins_step_sc`)."""
    for s in range(NS):
        q0, q1, q2, q3 = euler_to_quat_sc_nb(TR[2 * NS + s], TR[3 * NS + s], TR[4 * NS + s],
                                             TR[5 * NS + s], TR[6 * NS + s], TR[7 * NS + s])  # fmt: skip
        r = ins_step_core(XT[s], XT[NS + s], XT[2 * NS + s], XT[3 * NS + s], XT[4 * NS + s],
                          XT[5 * NS + s], T[6 * NS + s], T[7 * NS + s], q0, q1, q2, q3,
                          dvx, dvy, dvz, XT[9 * NS + s] * dt, XT[10 * NS + s] * dt,
                          XT[11 * NS + s] * dt, dt, series)  # fmt: skip
        FT[s], FT[NS + s], FT[2 * NS + s], FT[3 * NS + s], FT[4 * NS + s] = r[:5]
        FT[5 * NS + s], FT[6 * NS + s], FT[7 * NS + s], FT[8 * NS + s] = r[5:9]
        FT[9 * NS + s] = r[9]


@njit(cache=True, error_model="numpy")
def man_kernel(t, dv, gyro, ctrl, rho, tas, alpha, beta, hbaro, x0, P0, Qd, Rd,
               use_air, use_alt, wind, cv, pv, J, Jinv, Wm, Wc, lam):  # fmt: skip
    """The whole MAN run (see module docstring). Returns (X, Pdiag, innov, code, k_fail).

    Every array is allocated once, before the loop; measurement-size arrays at the largest
    size (13) and used in their first m entries.
    """
    N = t.shape[0]
    n = 12
    ns = 2 * n + 1
    X = np.full((N, n), np.nan)
    Pd = np.full((N, n), np.nan)
    INN = np.full((N, 13), np.nan)
    x = x0.copy()
    P = P0.copy()
    for i in range(n):
        X[0, i] = x[i]
        Pd[0, i] = P[i, i]
    U = np.empty((n, n))
    Sg = np.empty((ns, n))
    Sf = np.empty((ns, n))
    # state-major work arrays, flat with the fixed row length NS = 2n+1 = 25 (element [i, s] at
    # i * NS + s): constant strides let LLVM vectorise the INS and VDM loops over sigma points
    TR = np.empty(8 * NS)
    FT = np.empty(10 * NS)
    XT = np.empty(n * NS)
    T = np.empty(8 * NS)
    YT = np.empty(n * NS)
    VW = vdm_soa_work()
    DX = np.empty((ns, n))
    Hz = np.empty((ns, 13))
    z = np.zeros(13)
    Rm = np.empty(13)
    innov = np.empty(13)
    rows = np.empty(13, dtype=np.int64)
    uwork = update_work(n, 13)
    u4 = np.empty(4)
    for k in range(1, N):
        dt = t[k] - t[k - 1]
        if not sigma_points_nb(x, P, lam, U, Sg):
            return X, Pd, INN, 1, k
        sigma_trig_nb(x, U, TR)
        # state-major copy of the sigma points (for the VDM passes)
        for s in range(NS):
            for i in range(n):
                XT[i * NS + s] = Sg[s, i]
        # sin/cos of φ, θ, ψ from those of the half angles (for the VDM and the INS output)
        for c in range(3):
            for s in range(NS):
                sh, ch = TR[(2 + 2 * c) * NS + s], TR[(3 + 2 * c) * NS + s]
                T[2 * c * NS + s] = 2.0 * sh * ch
                T[(2 * c + 1) * NS + s] = (ch - sh) * (ch + sh)
        for s in range(NS):
            T[6 * NS + s], T[7 * NS + s] = TR[s], TR[NS + s]
        # f: INS with the sigma point's own rates for attitude (eq. 2.35): all points at once
        # with the series-only step where it is exact for every point (vectorised), else one by
        # one with the guarded step
        series = True
        for s in range(NS):
            if not series_ok(XT[9 * NS + s] * dt, XT[10 * NS + s] * dt, XT[11 * NS + s] * dt,
                             XT[3 * NS + s], dt):  # fmt: skip
                series = False
        if series:
            _ins_points(XT, T, TR, dv[k, 0], dv[k, 1], dv[k, 2], dt, FT, True)
        else:
            _ins_points(XT, T, TR, dv[k, 0], dv[k, 1], dv[k, 2], dt, FT, False)
        for s in range(NS):
            for i in range(6):
                Sf[s, i] = FT[i * NS + s]
            Sf[s, 6], Sf[s, 7], Sf[s, 8] = quat_to_euler_near_nb(
                FT[6 * NS + s], FT[7 * NS + s], FT[8 * NS + s], FT[9 * NS + s], Sg[s, 6], T[s],
                T[NS + s], Sg[s, 7], T[2 * NS + s], T[3 * NS + s], Sg[s, 8], T[4 * NS + s],
                T[5 * NS + s])  # fmt: skip
            for i in range(9, 12):
                Sf[s, i] = Sg[s, i]
        # x⁻, P⁻ (yaw unwrapped about the central point for the mean, residuals wrapped)
        unscented_mean_cov_nb(Wm, Wc, Sf, 8, x, P, DX, Qd)
        # measurement vector (eq. 2.37-2.41): rows 0-8, u v w if sampled, h if sampled
        air = (
            use_air and math.isfinite(tas[k]) and math.isfinite(alpha[k]) and math.isfinite(beta[k])
        )
        alt = use_alt and math.isfinite(hbaro[k])
        for i in range(9):
            rows[i] = i
            z[i] = 0.0
            Rm[i] = Rd[i]
        z[6], z[7], z[8] = gyro[k, 0], gyro[k, 1], gyro[k, 2]
        m = 9
        if air:
            ca, cb = math.cos(alpha[k]), math.cos(beta[k])
            z[9] = tas[k] * ca * cb
            z[10] = tas[k] * math.sin(beta[k])
            z[11] = tas[k] * math.sin(alpha[k]) * cb
            for i in range(9, 12):
                rows[i] = i
                Rm[i] = Rd[i]
            m = 12
        if alt:
            z[m] = hbaro[k]
            rows[m] = 12
            Rm[m] = Rd[12]
            m += 1
        # h: VDM of the same prior sigma points (eq. 2.36)
        for i in range(4):
            u4[i] = 0.5 * (ctrl[k - 1, i] + ctrl[k, i])
        rk = 0.5 * (rho[k - 1] + rho[k])
        vdm_step_soa_nb(XT, T, u4, rk, wind, cv, pv, J, Jinv, dt, YT, VW)
        for s in range(ns):
            for i in range(3):
                Hz[s, i] = Sf[s, 3 + i] - YT[(3 + i) * NS + s]
            for i in range(3):
                Hz[s, 3 + i] = wrap_angle_nb(Sf[s, 6 + i] - YT[(6 + i) * NS + s])
            for i in range(3):
                Hz[s, 6 + i] = Sf[s, 9 + i]
        if air:
            for s in range(ns):
                _h_air_dcm(quat_to_dcm_nb(FT[6 * NS + s], FT[7 * NS + s], FT[8 * NS + s],
                                          FT[9 * NS + s]), Sf[s], wind,
                           Hz[s], 9)  # fmt: skip
        if alt:
            for s in range(ns):
                Hz[s, m - 1] = Sf[s, 2]
        if not ukf_update_nb(x, P, DX, Hz, m, z, Rm, Wm, Wc, uwork, innov):
            return X, Pd, INN, 2, k
        x[8] = wrap_angle_nb(x[8])
        finite = True
        for i in range(n):
            if not math.isfinite(x[i]):
                finite = False
            for j in range(i, n):
                if not math.isfinite(P[i, j]):
                    finite = False
        if not finite:
            return X, Pd, INN, 3, k
        for i in range(n):
            X[k, i] = x[i]
            Pd[k, i] = P[i, i]
        for j in range(m):
            INN[k, rows[j]] = innov[j]
    return X, Pd, INN, 0, N


@dataclass
class ManInputs:
    """Everything the MAN filter consumes, at the filter rate (N samples, SI).

    ``t`` (N,) s; ``dv`` (N, 3) accelerometer increments (m/s) and ``gyro`` (N, 3) measured
    inertial rates (rad/s, the interval mean Δθ/dt), row k over (t[k-1], t[k]]; ``controls``
    (N, 4) δe, δa, δr (rad), δt (0..1) at t[k]; ``rho`` (N,) air density kg/m³; optional air data
    ``tas`` m/s, ``alpha``, ``beta`` rad and altimeter ``h`` m (NaN where no sample).
    """

    t: np.ndarray
    dv: np.ndarray
    gyro: np.ndarray
    controls: np.ndarray
    rho: np.ndarray
    tas: np.ndarray | None = None
    alpha: np.ndarray | None = None
    beta: np.ndarray | None = None
    h: np.ndarray | None = None


@dataclass
class ManResult:
    """A NavSolution-like MAN output: ``t`` (N,), ``x`` (N, 12) (:data:`STATE_NAMES`), ``P_diag``
    (N, 12), ``innov`` (N, 13) (:data:`MEAS_NAMES`, NaN for rows not used that step),
    ``status`` (``ok``/``diverged``), ``message``, ``t_fail`` (s, NaN if ok), ``arch``."""

    t: np.ndarray
    x: np.ndarray
    P_diag: np.ndarray
    innov: np.ndarray
    status: str
    message: str
    arch: str
    t_fail: float = math.nan
    meta: dict = field(default_factory=dict)


def inputs_from_truth(truth, gyro=None, dv=None, tas=None, alpha=None, beta=None, h=None):
    """:class:`ManInputs` from a Truth (controls, ρ) plus sensor arrays at the log rate.

    Defaults: ideal IMU (``dv*``, ``dth*/dt`` of the truth); air data/altimeter absent unless
    given. ρ and the control positions are taken from the truth (the VDM is "driven by the
    logged control positions"; ρ stands for the air-data computer's density).
    """
    c = truth.col
    t = c("t")
    dtv = np.diff(t, prepend=t[0] - truth.dt)
    if dv is None:
        dv = np.column_stack([c("dvx"), c("dvy"), c("dvz")])
    if gyro is None:
        gyro = np.column_stack([c("dthx"), c("dthy"), c("dthz")]) / dtv[:, None]
    ctrl = np.column_stack([c("de"), c("da"), c("dr"), c("throttle")])
    return ManInputs(t, dv, gyro, ctrl, c("rho"), tas, alpha, beta, h)


def _arr(a, n, shape=None):
    if a is None:
        return np.full(n if shape is None else (n,) + shape, np.nan)
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64))


def run_man(inputs: ManInputs, arch: str, airframe: Airframe, x0, P0, q=None, r=None,
            tune: str = "man-sim", alpha: float = 1e-3, beta: float = 2.0, kappa: float = 0.0,
            wind=(0.0, 0.0, 0.0)) -> ManResult:  # fmt: skip
    """Run the MAN UKF over ``inputs`` (thesis §2.4.3).

    Parameters
    ----------
    inputs : :class:`ManInputs` (e.g. from :func:`inputs_from_truth`)
    arch : one of :data:`ARCHS`
    airframe : the VDM's :class:`~man_sim.airframe.Airframe` (perturbed for coefficient error)
    x0 : (12,) initial state (rates = inertial body rates)
    P0 : (12,) variances or (12, 12) initial covariance
    q, r : (12,) / (13,) diagonal variances per step; override ``tune``'s preset
    tune : ``"man-sim"`` (default) or ``"thesis"`` (Table 4.1), see :func:`tuning`
    alpha, beta, kappa : Merwe sigma-point parameters (filterpy's defaults for α = 1e-3)
    wind : assumed wind NED (m/s) for the VDM and the air-relative velocity (0 in GPS denial)

    Returns a :class:`ManResult`; a divergence returns status ``diverged`` with the time.
    """
    if arch not in ARCHS:
        raise ValueError(f"unknown architecture {arch!r}; expected one of {', '.join(ARCHS)}")
    use_air, use_alt = ARCHS[arch]
    t = np.ascontiguousarray(inputs.t, dtype=np.float64)
    n = len(t)
    dt0 = float(np.median(np.diff(t))) if n > 1 else 0.01
    q0, r0 = tuning(tune, dt0)
    Qd = np.ascontiguousarray(q0 if q is None else np.asarray(q, dtype=np.float64).reshape(12))
    Rd = np.ascontiguousarray(r0 if r is None else np.asarray(r, dtype=np.float64).reshape(13))
    P0 = np.asarray(P0, dtype=np.float64)
    P0 = np.diag(P0) if P0.ndim == 1 else P0
    vdm = VDM(airframe)
    Wm, Wc, lam = merwe_weights(12, alpha, beta, kappa)
    X, Pd, INN, code, kf = man_kernel(
        t, _arr(inputs.dv, n).reshape(n, 3), _arr(inputs.gyro, n).reshape(n, 3),
        _arr(inputs.controls, n).reshape(n, 4), _arr(inputs.rho, n), _arr(inputs.tas, n),
        _arr(inputs.alpha, n), _arr(inputs.beta, n), _arr(inputs.h, n),
        np.ascontiguousarray(np.asarray(x0, dtype=np.float64).reshape(12)),
        np.ascontiguousarray(P0), Qd, Rd, use_air, use_alt,
        np.asarray(wind, dtype=np.float64), vdm.cv, vdm.pv, vdm.J, vdm.Jinv, Wm, Wc, lam,
    )  # fmt: skip
    status = _STATUS[int(code)]
    t_fail = float(t[kf]) if code else math.nan
    msg = f"{_WHY[int(code)]} at t = {t_fail:.2f} s" if code else ""
    return ManResult(t, X, Pd, INN, status, msg, arch, t_fail,
                     {"q": Qd.tolist(), "r": Rd.tolist(), "tune": tune,
                      "sigma": {"alpha": alpha, "beta": beta, "kappa": kappa}})  # fmt: skip


def filterpy_reference(arch: str, airframe: Airframe, x0, P0, q, r, alpha: float = 1e-3,
                       beta: float = 2.0, kappa: float = 0.0, wind=(0.0, 0.0, 0.0)):  # fmt: skip
    """A plain filterpy ``UnscentedKalmanFilter`` of the same MAN model (reference, not the
    hot loop): Python ``fx``/``hx`` per sigma point. Returns ``step(k, inputs)`` → the filter.

    filterpy's ``hx`` sees only the propagated sigma points; the thesis' h runs the VDM on the
    *prior* sigma points, so ``fx`` (called once per sigma point, in order) records each prior
    point and ``hx`` (called in the same order) takes the matching one. Yaw is handled with
    filterpy's hooks (``x_mean_fn`` unwraps about the central point, ``residual_x`` wraps,
    both with :func:`man_sim.nav.ukf.wrap_angle`) and wrapped after each update, the same
    arithmetic as :func:`man_kernel`. Uses every measurement row of ``arch`` each step.

    filterpy 2.0's ``predict`` ends by re-drawing ``sigmas_f`` from (x⁻, P⁻); those points have
    no prior counterpart for the VDM, so the reference restores the propagated points (the
    classic UKF of Wan & van der Merwe, which :func:`man_kernel` implements) before ``update``.
    """
    from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

    from man_sim.nav.ins import ins_step

    use_air, use_alt = ARCHS[arch]
    rows = list(range(9)) + ([9, 10, 11] if use_air else []) + ([12] if use_alt else [])
    vdm = VDM(airframe)
    wind = np.asarray(wind, dtype=np.float64)
    prior: list[np.ndarray] = []
    ctx: dict = {}

    propagated: list[np.ndarray] = []

    def fx(x, dt, dv):
        prior.append(np.array(x))
        y = ins_step(np.ascontiguousarray(x[:9]), dv, np.ascontiguousarray(x[9:12] * dt), dt)
        out = np.concatenate([y, x[9:12]])
        propagated.append(out)
        return out

    def hx(xf):
        xp = prior[ctx["i"]]
        ctx["i"] += 1
        y = vdm.predict(xp, ctx["u"], ctx["rho"], ctx["dt"], wind)[0]
        out = np.empty(13)
        m = _h_sigma(np.ascontiguousarray(xf), y, wind, use_air, use_alt, out)
        return out[:m]

    def x_mean(sigmas, Wm):
        s = np.array(sigmas)
        s[1:, 8] = s[0, 8] + wrap_angle(s[1:, 8] - s[0, 8])
        return Wm @ s

    def residual_x(a, b):
        d = a - b
        d[8] = wrap_angle(d[8])
        return d

    pts = MerweScaledSigmaPoints(12, alpha=alpha, beta=beta, kappa=kappa)
    ukf = UnscentedKalmanFilter(dim_x=12, dim_z=len(rows), dt=0.01, fx=fx, hx=hx, points=pts,
                                x_mean_fn=x_mean, residual_x=residual_x)  # fmt: skip
    ukf.x = np.array(x0, dtype=np.float64)
    P0 = np.asarray(P0, dtype=np.float64)
    ukf.P = np.diag(P0) if P0.ndim == 1 else P0.copy()
    ukf.Q = np.diag(np.asarray(q, dtype=np.float64))
    ukf.R = np.diag(np.asarray(r, dtype=np.float64)[rows])

    def step(k: int, inp: ManInputs):
        dt = float(inp.t[k] - inp.t[k - 1])
        prior.clear()
        propagated.clear()
        ukf.predict(dt=dt, dv=np.ascontiguousarray(inp.dv[k], dtype=np.float64))
        # filterpy 2.0 re-draws sigma points from (x⁻, P⁻) at the end of predict(); the MAN h
        # needs the propagated points that correspond to the prior ones, so put them back
        ukf.sigmas_f = np.array(propagated)
        ctx.update(i=0, dt=dt, u=0.5 * (inp.controls[k - 1] + inp.controls[k]),
                   rho=0.5 * (inp.rho[k - 1] + inp.rho[k]))  # fmt: skip
        z = np.zeros(13)
        z[6:9] = inp.gyro[k]
        if use_air:
            V, a, b = inp.tas[k], inp.alpha[k], inp.beta[k]
            z[9:12] = V * np.cos(a) * np.cos(b), V * np.sin(b), V * np.sin(a) * np.cos(b)
        if use_alt:
            z[12] = inp.h[k]
        ukf.update(z[rows])
        ukf.x[8] = wrap_angle(ukf.x[8])  # as man_kernel: the yaw estimate kept in [-π, π)
        return ukf

    return step
