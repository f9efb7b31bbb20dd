"""The thesis formulation of the MAN UKF (§2.4.3, eq. 2.35-2.41), as one numba run (its kernels).

Kept bit for bit so the thesis' architectures (``thesis_*`` in :mod:`man_sim.nav.registry`)
reproduce. It is not the default, for reasons measured on the shipped sorties:

* **It lags.** The attitude is integrated from the *rate states* (eq. 2.35), which are a random
  walk updated by the gyro as a measurement. At step k the INS propagates with the posterior
  rates of step k-1, so every angular acceleration is followed one step late and then low-passed
  by the gain √(Q_rate/R_gyro): with an ideal IMU and an exact VDM the roll error reaches 1.9°
  in roll-ins (``tests/test_pipeline.py``), where the gyro-driven INS alone stays at 2e-6°.
* **Its pseudo-measurements are one-step differences.** v_INS − v_VDM from the same prior is
  dt·C_bⁿ(f~ − F/m): the specific-force comparison scaled by dt, so any fixed R over- or
  under-weights it by the step size, and Φ_INS − Φ_VDM ≈ ½dt²·E·ω̇ carries almost nothing.
* **It has no place for what moves the error in GPS denial**: gyro bias, scale factor and
  misalignment, and the wind. With the VDM assuming zero wind it tips the attitude over in
  moderate wind (86° against INS alone's 3.5°, industrial IMU, before issue 10).

The default, :mod:`man_sim.nav.strapdown`, instead drives the attitude with the bias- and
scale-corrected gyro increments (so an ideal IMU gives the INS's own attitude), states the VDM
as a model of the interval's specific force with a noise derived from the IMU and the model
error, and carries bias, scale, wind and sensor states as blocks.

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
come from series about the known values (:mod:`man_sim.core.trig`, exact to ~1e-16), so a step makes
~25 atan2 and a few dozen sin/cos calls instead of ~1,250 libm calls. The INS step and the VDM
run over all 25 sigma points at once in state-major work arrays with the fixed row length
:data:`NS`, which LLVM vectorises (AVX2, 4 points per instruction): the loops hold no libm calls
(the INS uses its series-only form when :func:`~man_sim.nav.ins.series_ok` holds for every
point, else the guarded one point by point; the VDM's atan2/asin sit in a pass of their own),
no array arguments (coefficients go in as tuples) and no run-time overlap checks (constant
strides). Every row of those arrays has a name in :mod:`man_sim.nav.layout` (its "thesis
formulation work arrays" section: ``X_*`` the state rows of ``XT``/``YT`` and the VDM's ``D``,
``XM``; ``TR_*``, ``SC_*`` the sin/cos tables; ``FT_*`` the INS output; ``A_*`` the air data;
``W_*`` the VDM scratch blocks; ``H_*`` the measurement columns), compile-time constants, so the
kernels index ``ARRAY[ROW + s]`` for sigma point s. All kernels use numba's
``error_model="numpy"`` (a division by zero gives inf/NaN, caught as ``diverged``, instead of
raising; without it every division carries a zero test and no loop vectorises).
``benchmarks/nav.py`` measures the step.

Numerics (measured in ``tests/test_ukf.py``): :func:`man_steps` equals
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

import numpy as np
from numba import njit

from man_sim.core.attitude import (
    euler_to_dcm_nb,
    euler_to_dcm_sc_nb,
    euler_to_quat_sc_nb,
    quat_to_dcm_nb,
    quat_to_euler_near_nb,
    wrap_pi_exact_nb,
    wrap_pi_nb,
)
from man_sim.core.jit import inlined, inner
from man_sim.core.trig import D_MAX, sincos_double_nb, sincos_pm_nb, sincos_small_nb
from man_sim.nav import layout as L
from man_sim.nav.ins import ins_step_core, series_ok
from man_sim.nav.ukf import (
    sigma_points_nb,
    ukf_update_nb,
    unscented_mean_cov_nb,
    update_work,
)
from man_sim.nav.vdm import (
    air_angles_nb,
    air_angles_near_nb,
    air_velocity_nb,
    coeff_tuple_nb,
    deriv_given_air_nb,
    mat9_nb,
    params_tuple_nb,
)

#: Sigma points of the thesis' 12-state filter (2n + 1): the fixed row length of the state-major
#: work arrays of this module (:data:`man_sim.nav.layout.NS_THESIS`; the VDM itself knows
#: nothing of the filter's size).
NS: int = L.NS_THESIS


# fmt: off
@inner
def vdm_deriv_soa_nb(X, SC, ctrl, rho, wind, cv, pv, J, Jinv, A, D, A0, near):
    """:func:`vdm_deriv_sc_nb` for the NS = 25 sigma points at once, state-major in flat arrays
    (element [r, s] at ``r * NS + s``; rows named in :mod:`man_sim.nav.layout`): ``X``
    (``X_*``, 12·NS) states, ``SC`` (``SC_*``, 8·NS) their sin/cos, ``A`` (``A_*``, 8·NS) air
    data, ``D`` (``X_*``, 12·NS) receives ẋ.

    Three passes: air velocity, α/β (atan2/asin), the rest. The row length is a compile-time
    constant and the coefficients are passed as tuples (values), so LLVM vectorises the first
    and last passes over the sigma points (AVX2, 4 lanes; checked in ``tests/test_trig.py``'s
    equality test and ``benchmarks/nav.py``'s speed): no array reference counting and no
    run-time overlap checks in the loop. Same expressions as the scalar kernel, so the same
    numbers; with ``near`` (the midpoint of :func:`vdm_step_soa_nb`) α and β come from the
    first evaluation's air data ``A0`` by :func:`air_angles_near_nb` (equal to libm's to
    ~1e-16 rad, no atan2/asin calls)."""
    wn, we, wd = wind[0], wind[1], wind[2]
    for s in range(NS):
        c = euler_to_dcm_sc_nb(SC[L.SC_SIN_ROLL + s], SC[L.SC_COS_ROLL + s],
                               SC[L.SC_SIN_PITCH + s], SC[L.SC_COS_PITCH + s],
                               SC[L.SC_SIN_YAW + s], SC[L.SC_COS_YAW + s])
        u, v, w = air_velocity_nb(c, X[L.X_VN + s], X[L.X_VE + s], X[L.X_VD + s], wn, we, wd)
        A[L.A_U + s] = u
        A[L.A_V + s] = v
        A[L.A_W + s] = w
        A[L.A_TAS + s] = math.sqrt(u * u + v * v + w * w)
    if near:
        # the midpoint: α, β half a step from those of the first evaluation (A0)
        for s in range(NS):
            u, v, w, V = A[L.A_U + s], A[L.A_V + s], A[L.A_W + s], A[L.A_TAS + s]
            V0 = A0[L.A_TAS + s]
            if V0 > 1e-9:
                u0, w0 = A0[L.A_U + s], A0[L.A_W + s]
                sb0 = A0[L.A_V + s] / V0
                cb0 = math.sqrt(u0 * u0 + w0 * w0) / V0
                r = air_angles_near_nb(u, v, w, V, A0[L.A_ALPHA + s], A0[L.A_SIN_ALPHA + s],
                                       A0[L.A_COS_ALPHA + s], A0[L.A_BETA + s], sb0,
                                       cb0)
            else:
                r = air_angles_nb(u, v, w, V)
            A[L.A_ALPHA + s], A[L.A_BETA + s], A[L.A_SIN_ALPHA + s], A[L.A_COS_ALPHA + s] = r
    else:
        for s in range(NS):
            r = air_angles_nb(A[L.A_U + s], A[L.A_V + s], A[L.A_W + s], A[L.A_TAS + s])
            A[L.A_ALPHA + s], A[L.A_BETA + s], A[L.A_SIN_ALPHA + s], A[L.A_COS_ALPHA + s] = r
    de, da, dr, thr = ctrl[0], ctrl[1], ctrl[2], ctrl[3]
    cvt, pvt, Jt, Jit = coeff_tuple_nb(cv), params_tuple_nb(pv), mat9_nb(J), mat9_nb(Jinv)
    for s in range(NS):
        r = deriv_given_air_nb(X[L.X_H + s], X[L.X_VN + s], X[L.X_VE + s], X[L.X_VD + s],
                               X[L.X_P + s], X[L.X_Q + s], X[L.X_R + s],
                               SC[L.SC_SIN_ROLL + s], SC[L.SC_COS_ROLL + s],
                               SC[L.SC_SIN_PITCH + s], SC[L.SC_COS_PITCH + s],
                               SC[L.SC_SIN_YAW + s], SC[L.SC_COS_YAW + s],
                               SC[L.SC_SIN_LAT + s], SC[L.SC_COS_LAT + s],
                               A[L.A_TAS + s], A[L.A_ALPHA + s], A[L.A_BETA + s],
                               A[L.A_SIN_ALPHA + s], A[L.A_COS_ALPHA + s],
                               de, da, dr, thr, rho, cvt, pvt, Jt, Jit)
        (D[L.X_LAT + s], D[L.X_LON + s], D[L.X_H + s], D[L.X_VN + s], D[L.X_VE + s],
         D[L.X_VD + s], D[L.X_ROLL + s], D[L.X_PITCH + s], D[L.X_YAW + s], D[L.X_P + s],
         D[L.X_Q + s], D[L.X_R + s]) = r


@njit(cache=True, error_model="numpy")
def vdm_step_soa_nb(X, SC, ctrl, rho, wind, cv, pv, J, Jinv, dt, OUT, W):
    """:func:`vdm_step_sc_nb` (explicit midpoint) for the NS sigma points, state-major flat
    arrays (see :func:`vdm_deriv_soa_nb`): ``X`` (``X_*``), ``SC`` (``SC_*``) their sin/cos,
    ``OUT`` (``X_*``) the predicted states (yaw wrapped), ``W`` scratch from
    :func:`vdm_soa_work` (blocks ``W_*``). The midpoint sin/cos come from ``SC`` by the
    angle-addition series (libm only where |Δ| > D_MAX), its α, β from the first evaluation's
    (:func:`air_angles_near_nb`)."""
    D = W[L.W_D : L.W_D + L.X_SIZE]
    XM = W[L.W_XM : L.W_XM + L.X_SIZE]
    TM = W[L.W_TM : L.W_TM + L.SC_SIZE]
    A0 = W[L.W_A0 : L.W_A0 + L.A_SIZE]
    A = W[L.W_A : L.W_A + L.A_SIZE]
    vdm_deriv_soa_nb(X, SC, ctrl, rho, wind, cv, pv, J, Jinv, A0, D, A0, False)
    h = 0.5 * dt
    for k in range(L.X_SIZE):
        XM[k] = X[k] + h * D[k]
    for c in range(len(L.SC_PAIRS)):
        rs, rc, j = L.SC_PAIRS[c]
        for s in range(NS):
            sd, cd = sincos_small_nb(XM[j + s] - X[j + s])
            s0, c0 = SC[rs + s], SC[rc + s]
            TM[rs + s] = s0 * cd + c0 * sd
            TM[rc + s] = c0 * cd - s0 * sd
        for s in range(NS):
            a = XM[j + s]
            if not abs(a - X[j + s]) <= D_MAX:
                TM[rs + s] = math.sin(a)
                TM[rc + s] = math.cos(a)
    vdm_deriv_soa_nb(XM, TM, ctrl, rho, wind, cv, pv, J, Jinv, A, D, A0, True)
    for k in range(L.X_SIZE):
        OUT[k] = X[k] + dt * D[k]
    for s in range(NS):
        OUT[L.X_YAW + s] = wrap_pi_nb(OUT[L.X_YAW + s])


@njit(cache=True, error_model="numpy")
def vdm_soa_work():
    """Scratch for :func:`vdm_step_soa_nb`: :data:`~man_sim.nav.layout.W_SIZE` (48·NS) doubles."""
    return np.empty(L.W_SIZE)


@njit(cache=True, error_model="numpy")
def _h_sigma(xf, y, wind, use_air, use_alt, out):
    """Predicted measurements for one sigma point (χ_f = INS, y = VDM of the prior) into
    ``out``, compactly: columns ``H_DV``-``H_RATES`` always, then u v w if ``use_air``, then h
    if ``use_alt`` (the order of :data:`~man_sim.nav.layout.THESIS_MEAS_NAMES`, skipping rows
    not used). Returns the row count."""
    _h_core(xf, y, out)
    m = L.H_UVW
    if use_air:
        _h_air(xf, wind, out, m)
        m += 3
    if use_alt:
        out[m] = xf[L.H]
        m += 1
    return m


@inner
def _h_core(xf, y, out):
    """Rows 0-8 of h: v_INS − v_VDM, wrap(Φ_INS − Φ_VDM), p q r of χ_f (eq. 2.36-2.37)."""
    for i in range(3):
        out[L.H_DV + i] = xf[L.VN + i] - y[L.VN + i]
    for i in range(3):
        out[L.H_DATT + i] = wrap_pi_exact_nb(xf[L.ROLL + i] - y[L.ROLL + i])
    for i in range(3):
        out[L.H_RATES + i] = xf[L.P + i]


@inner
def _h_air(xf, wind, out, j):
    """u v w = C_n^b (vⁿ − wⁿ) of χ_f into out[j:j+3] (eq. 2.38-2.40)."""
    _h_air_dcm(euler_to_dcm_nb(xf[L.ROLL], xf[L.PITCH], xf[L.YAW]), xf, wind, out, j)


@inner
def _h_air_dcm(c, xf, wind, out, j):
    """:func:`_h_air` with C_b^n (row-major 9-tuple) given (the kernel has it from the INS
    quaternion, no trig)."""
    out[j], out[j + 1], out[j + 2] = air_velocity_nb(c, xf[L.VN], xf[L.VE], xf[L.VD], wind[0],
                                                     wind[1], wind[2])


@njit(cache=True, error_model="numpy")
def sigma_trig_nb(x, U, TR):
    """sin/cos of the latitude and of the *half* Euler angles at every Merwe sigma point of the
    12-state x into ``TR`` (8·NS, rows ``TR_*`` of :mod:`man_sim.nav.layout`: sin L, cos L,
    sin φ/2, cos φ/2, sin θ/2, cos θ/2, sin ψ/2, cos ψ/2; element of point s at ``ROW + s``).

    ``U`` is the upper factor :func:`~man_sim.nav.ukf.sigma_points_nb` left (χ_{k+1} = x + U[k],
    χ_{n+k+1} = x − U[k]). The central values come from libm; the pair x ± U[k, j] shares one
    sin/cos of U[k, j] through the angle-addition formula (:func:`man_sim.core.trig.sincos_pm_nb`),
    and rows k > j of the triangular U leave state j at the central value. 27 sin/cos pairs
    instead of 100 per step; the values equal libm's at the sigma points to a few ulp.
    """
    n = x.shape[0]
    for c in range(len(L.TR_PAIRS)):
        rs, rc, j = L.TR_PAIRS[c]
        f = 1.0 if j == L.LAT else 0.5
        s0, c0 = math.sin(f * x[j]), math.cos(f * x[j])
        TR[rs], TR[rc] = s0, c0
        for k in range(n):
            u = U[k, j] if k <= j else 0.0
            if u == 0.0:
                TR[rs + k + 1], TR[rc + k + 1] = s0, c0
                TR[rs + n + k + 1], TR[rc + n + k + 1] = s0, c0
            else:
                sp_, cp_, sm_, cm_ = sincos_pm_nb(s0, c0, f * u)
                TR[rs + k + 1], TR[rc + k + 1] = sp_, cp_
                TR[rs + n + k + 1], TR[rc + n + k + 1] = sm_, cm_


@inlined
def _ins_points(XT, SC, TR, dvx, dvy, dvz, dt, FT, series):
    """The INS step (eq. 2.35) of all NS sigma points, state-major (``XT``, ``SC``, ``TR`` as in
    :func:`man_steps`) into ``FT`` (rows ``FT_*``: lat lon h vN vE vD q0..q3). ``series`` must
    be a constant at the call site: after inlining it selects the series-only step of
    :func:`~man_sim.nav.ins.ins_step_core` (branch-free, the loop vectorises) or the guarded
    one."""
    for s in range(NS):
        q0, q1, q2, q3 = euler_to_quat_sc_nb(
            TR[L.TR_SIN_HROLL + s], TR[L.TR_COS_HROLL + s], TR[L.TR_SIN_HPITCH + s],
            TR[L.TR_COS_HPITCH + s], TR[L.TR_SIN_HYAW + s], TR[L.TR_COS_HYAW + s])
        r = ins_step_core(XT[L.X_LAT + s], XT[L.X_LON + s], XT[L.X_H + s], XT[L.X_VN + s],
                          XT[L.X_VE + s], XT[L.X_VD + s], SC[L.SC_SIN_LAT + s],
                          SC[L.SC_COS_LAT + s], q0, q1, q2, q3, dvx, dvy, dvz,
                          XT[L.X_P + s] * dt, XT[L.X_Q + s] * dt, XT[L.X_R + s] * dt, dt,
                          series)
        (FT[L.FT_LAT + s], FT[L.FT_LON + s], FT[L.FT_H + s], FT[L.FT_VN + s], FT[L.FT_VE + s],
         FT[L.FT_VD + s], FT[L.FT_Q0 + s], FT[L.FT_Q1 + s], FT[L.FT_Q2 + s],
         FT[L.FT_Q3 + s]) = r


@njit(cache=True, error_model="numpy")
def man_start(x0, P0, N):
    """The run before step 1: the state ``x0`` (12,) and covariance ``P0`` (12, 12) copied and
    the outputs for ``N`` steps, row 0 written. Returns (x, P, X, Pd, INN): the state (N, 12),
    its variances (N, 12) and the innovations (N, H_MAX), each row written by :func:`man_steps`
    as its step is taken."""
    n = L.N_THESIS
    X = np.full((N, n), np.nan)
    Pd = np.full((N, n), np.nan)
    INN = np.full((N, L.H_MAX), np.nan)
    x = x0.copy()
    P = P0.copy()
    for i in range(n):
        X[0, i] = x[i]
        Pd[0, i] = P[i, i]
    return x, P, X, Pd, INN


@njit(cache=True, error_model="numpy")
def man_steps(k0, k1, t, dv, gyro, ctrl, rho, tas, alpha, beta, hbaro, Qd, Rd, use_air, use_alt,
              wind, cv, pv, J, Jinv, Wm, Wc, lam, x, P, X, Pd, INN):
    """Steps k0 .. k1 − 1 of the MAN run, in place on the state ``x``, ``P`` and the outputs
    ``X``, ``Pd``, ``INN`` (:func:`man_start`'s). Step k reads the inputs at rows k − 1 and k
    only, so a caller may fill them as the samples arrive (:mod:`man_sim.nav.online`); a batch
    run (:func:`man_sim.nav.man.run_man`) takes steps 1 .. N − 1 in one call. Returns
    (code, k): 0 and k1, or the failure code (1 P, 2 S not positive definite, 3 non-finite) and
    its step.

    The scratch arrays are allocated once per call, before the loop; measurement-size arrays at
    the largest size (:data:`~man_sim.nav.layout.H_MAX` = 13) and used in their first m entries.
    No value in them outlives a step.
    """
    n = L.N_THESIS
    ns = NS
    nm = L.H_MAX
    U = np.empty((n, n))
    Sg = np.empty((ns, n))
    Sf = np.empty((ns, n))
    # state-major work arrays, flat with the fixed row length NS = 2n+1 = 25 (element [row, s]
    # at row * NS + s; rows named in man_sim.nav.layout): constant strides let LLVM vectorise
    # the INS and VDM loops over sigma points
    TR = np.empty(L.TR_SIZE)
    FT = np.empty(L.FT_SIZE)
    XT = np.empty(L.X_SIZE)
    SC = np.empty(L.SC_SIZE)
    YT = np.empty(L.X_SIZE)
    VW = vdm_soa_work()
    DX = np.empty((ns, n))
    Hz = np.empty((ns, nm))
    z = np.zeros(nm)
    Rm = np.empty(nm)
    innov = np.empty(nm)
    rows = np.empty(nm, dtype=np.int64)
    uwork = update_work(n, nm)
    u4 = np.empty(4)
    for k in range(k0, k1):
        dt = t[k] - t[k - 1]
        if not sigma_points_nb(x, P, lam, U, Sg):
            return 1, k
        sigma_trig_nb(x, U, TR)
        # state-major copy of the sigma points (for the VDM passes): state i in row i
        for s in range(NS):
            for i in range(n):
                XT[i * NS + s] = Sg[s, i]
        # sin/cos of φ, θ, ψ from those of the half angles (for the VDM and the INS output)
        for s in range(NS):
            SC[L.SC_SIN_ROLL + s], SC[L.SC_COS_ROLL + s] = sincos_double_nb(
                TR[L.TR_SIN_HROLL + s], TR[L.TR_COS_HROLL + s])
            SC[L.SC_SIN_PITCH + s], SC[L.SC_COS_PITCH + s] = sincos_double_nb(
                TR[L.TR_SIN_HPITCH + s], TR[L.TR_COS_HPITCH + s])
            SC[L.SC_SIN_YAW + s], SC[L.SC_COS_YAW + s] = sincos_double_nb(
                TR[L.TR_SIN_HYAW + s], TR[L.TR_COS_HYAW + s])
            SC[L.SC_SIN_LAT + s], SC[L.SC_COS_LAT + s] = TR[L.TR_SIN_LAT + s], TR[L.TR_COS_LAT + s]
        # f: INS with the sigma point's own rates for attitude (eq. 2.35): all points at once
        # with the series-only step where it is exact for every point (vectorised), else one by
        # one with the guarded step
        series = True
        for s in range(NS):
            if not series_ok(XT[L.X_P + s] * dt, XT[L.X_Q + s] * dt, XT[L.X_R + s] * dt,
                             XT[L.X_VN + s], dt):
                series = False
        if series:
            _ins_points(XT, SC, TR, dv[k, 0], dv[k, 1], dv[k, 2], dt, FT, True)
        else:
            _ins_points(XT, SC, TR, dv[k, 0], dv[k, 1], dv[k, 2], dt, FT, False)
        for s in range(NS):
            Sf[s, L.LAT], Sf[s, L.LON], Sf[s, L.H] = (FT[L.FT_LAT + s], FT[L.FT_LON + s],
                                                      FT[L.FT_H + s])
            Sf[s, L.VN], Sf[s, L.VE], Sf[s, L.VD] = (FT[L.FT_VN + s], FT[L.FT_VE + s],
                                                     FT[L.FT_VD + s])
            Sf[s, L.ROLL], Sf[s, L.PITCH], Sf[s, L.YAW] = quat_to_euler_near_nb(
                FT[L.FT_Q0 + s], FT[L.FT_Q1 + s], FT[L.FT_Q2 + s], FT[L.FT_Q3 + s],
                Sg[s, L.ROLL], SC[L.SC_SIN_ROLL + s], SC[L.SC_COS_ROLL + s],
                Sg[s, L.PITCH], SC[L.SC_SIN_PITCH + s], SC[L.SC_COS_PITCH + s],
                Sg[s, L.YAW], SC[L.SC_SIN_YAW + s], SC[L.SC_COS_YAW + s])
            for i in range(L.P, n):
                Sf[s, i] = Sg[s, i]
        # x⁻, P⁻ (yaw unwrapped about the central point for the mean, residuals wrapped)
        unscented_mean_cov_nb(Wm, Wc, Sf, L.YAW, x, P, DX, Qd)
        # measurement vector (eq. 2.37-2.41): columns H_DV..H_RATES, u v w if sampled, h if
        # sampled
        air = (
            use_air and math.isfinite(tas[k]) and math.isfinite(alpha[k]) and math.isfinite(beta[k])
        )
        alt = use_alt and math.isfinite(hbaro[k])
        for i in range(L.H_UVW):
            rows[i] = i
            z[i] = 0.0
            Rm[i] = Rd[i]
        z[L.H_RATES], z[L.H_RATES + 1], z[L.H_RATES + 2] = gyro[k, 0], gyro[k, 1], gyro[k, 2]
        m = L.H_UVW
        if air:
            sa, ca = math.sin(alpha[k]), math.cos(alpha[k])
            sb, cb = math.sin(beta[k]), math.cos(beta[k])
            z[L.H_UVW] = tas[k] * ca * cb
            z[L.H_UVW + 1] = tas[k] * sb
            z[L.H_UVW + 2] = tas[k] * sa * cb
            for i in range(L.H_UVW, L.H_ALT):
                rows[i] = i
                Rm[i] = Rd[i]
            m = L.H_ALT
        if alt:
            z[m] = hbaro[k]
            rows[m] = L.H_ALT
            Rm[m] = Rd[L.H_ALT]
            m += 1
        # h: VDM of the same prior sigma points (eq. 2.36)
        for i in range(4):
            u4[i] = 0.5 * (ctrl[k - 1, i] + ctrl[k, i])
        rk = 0.5 * (rho[k - 1] + rho[k])
        vdm_step_soa_nb(XT, SC, u4, rk, wind, cv, pv, J, Jinv, dt, YT, VW)
        for s in range(ns):
            for i in range(3):
                Hz[s, L.H_DV + i] = Sf[s, L.VN + i] - YT[L.X_VN + i * NS + s]
            for i in range(3):
                Hz[s, L.H_DATT + i] = wrap_pi_exact_nb(Sf[s, L.ROLL + i]
                                                       - YT[L.X_ROLL + i * NS + s])
            for i in range(3):
                Hz[s, L.H_RATES + i] = Sf[s, L.P + i]
        if air:
            for s in range(ns):
                _h_air_dcm(quat_to_dcm_nb(FT[L.FT_Q0 + s], FT[L.FT_Q1 + s], FT[L.FT_Q2 + s],
                                          FT[L.FT_Q3 + s]), Sf[s], wind,
                           Hz[s], L.H_UVW)
        if alt:
            for s in range(ns):
                Hz[s, m - 1] = Sf[s, L.H]
        if not ukf_update_nb(x, P, DX, Hz, m, z, Rm, Wm, Wc, uwork, innov):
            return 2, k
        x[L.YAW] = wrap_pi_exact_nb(x[L.YAW])
        finite = True
        for i in range(n):
            if not math.isfinite(x[i]):
                finite = False
            for j in range(i, n):
                if not math.isfinite(P[i, j]):
                    finite = False
        if not finite:
            return 3, k
        for i in range(n):
            X[k, i] = x[i]
            Pd[k, i] = P[i, i]
        for j in range(m):
            INN[k, rows[j]] = innov[j]
    return 0, k1
# fmt: on
