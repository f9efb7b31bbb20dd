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
     the VDM's specific force averaged over the interval's two ends (trapezoid)::

         h = F̄ + m_a F̄_z + b_a,   F̄ = ½ [F_VDM(χ_{k-1}, δ_{k-1}, ρ_{k-1}) + F_VDM(χ_f, δ_k, ρ_k)]/m
         F_VDM(χ, δ, ρ) = F(v_air^b, ω − C_n^b ω_ie^n, δ, ρ),   v_air^b = C_n^b (vⁿ − wⁿ)

     with F the aerodynamic + thrust force of :mod:`man_sim.nav.vdm` (the aircraft XML's own
     model), ω the corrected mean gyro rate of the point, δ the logged surfaces. (An end-point
     model leaves ½dt·Ḟ: 1.3-1.8 mm/s² rms in calm manoeuvres, up to 5 m/s² at throttle
     steps; the trapezoid 2-4e-5 m/s² on the racetrack, measured.) This is the VDM as a model
     of what the accelerometers must read: it constrains the air-relative velocity (V from the
     axial balance, α from lift, β from side force) and, through the INS, tilt and wind. A
     sample whose normalised innovation exceeds the χ²(3) gate (control steps inside the
     interval) is left out, at most :data:`GATE_RUN` steps in a row.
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
With NED states, a yaw sigma point moves the velocity along the linear generator v + δ(k×v),
which at 2.74 σ_ψ ≈ 30° is not a rotation (|v| +5 %, lift +10 %), and the filter took false
heading information from the force rows. Measured with NED states:
- σ_ψ 3–4° against yaw errors of 18–32° (GPS-denied `baseline`, industrial IMU);
- `wind` in moderate wind ending the outage at 5.71° of attitude against INS alone's 5.34°
  (automotive; ``studies/outage_wind.yaml``, 10 seeds).
In the heading frame a yaw point is a rigid rotation, and these rows no longer depend on ψ. The
wind then turns with the yaw, so it is a dynamic block of the predict.

**Heading in the outage.** After GPS is lost, an architecture without a magnetometer has no row
that depends on ψ. Its only route into ψ is the cross-covariance with v_h, w_h and the tilt: the
memory of the GPS phase's velocity, and the wind's pull towards w̄, which is held in NED.
- In calm air that route carries information. The yaw updates work against the gyro's drift
  (``airspeed``, consumer IMU, 6 seeds: opposite in sign to it in 5, the sixth 0.0°).
- In turbulence it carries an artefact. The yaw gain of the lateral force row co-varies with
  that row's innovation at the gusts' time scale (a sigma-point gain depends on the state the
  gust has just moved). So Σ K_ψ ν grows with one sign in every seed, while
  mean(K_ψ)·mean(ν)·N stays near 0. Measured for ``wind``, consumer IMU, moderate wind, over the
  300 s outage: +14.7° of yaw from f_y against −0.1° (4 seeds); +13.1° from all updates
  (10 seeds), the yaw error ending at 18.8°.
A filter told to expect turbulence therefore makes the yaw a Schmidt consider state of its
outage updates (tune ``yaw_consider``, :mod:`man_sim.nav.tuning`). The yaw's mean and variance
are not updated; its cross terms are. σ_ψ then grows with the gyro model only, and the heading
is the gyro's, calibrated in the GPS phase.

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
finite-difference wind sensitivities of the aircraft at that point (:func:`_wind_inflation`).

Outputs: ``X`` (N, n), ``Pd`` (N, n) variances, ``P9`` (⌈N/dec⌉, 9, 9) the navigation block of
P every ``dec`` steps (for the full-covariance NEES), ``INN`` (N, M_MAX) innovations by
:data:`~man_sim.nav.layout.MEAS_NAMES` (NaN where unused), the status code and step.
Divergence (Cholesky failure, non-finite state) ends the run; no exception escapes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from man_sim.attitude import (
    dcm_t_mul_nb,
    euler_to_quat_nb,
    quat_to_dcm_nb,
    quat_to_euler_nb,
    quat_to_euler_near_nb,
    wrap_pi_exact_nb,
)
from man_sim.earth import OMEGA_IE
from man_sim.nav import layout as L
from man_sim.nav.ins import ins_step_core, series_ok
from man_sim.nav.ukf import (
    predict_static_nb,
    sigma_points_lapack_nb,
    ukf_update_blas_nb,
)
from man_sim.nav.vdm import (
    aero_hat_cs_nb,
    air_data_nb,
    air_velocity_nb,
    rate_scales_nb,
    thrust_nb,
)


@njit(cache=True, error_model="numpy", inline="always")
def specific_force_nb(cv, pv, rho, V, al, be, sa, ca, p, q, r, de, da, dr, thr):
    """(F_x, F_y, F_z)/m (m/s²): the VDM's aerodynamic + thrust specific force in body axes
    (:func:`man_sim.nav.vdm.aero_hat_cs_nb`, :func:`~man_sim.nav.vdm.thrust_nb`), rates p, q, r
    relative to the air (rad/s)."""
    c2v, b2v = rate_scales_nb(pv, V)
    X, Y, Z, _, _, _ = aero_hat_cs_nb(cv, pv, 0.5 * rho * V * V, al, be, sa, ca, b2v * p,
                                      c2v * q, b2v * r, de, da, dr)  # fmt: skip
    m = pv[0]
    return (X + thrust_nb(pv, V, thr, rho)) / m, Y / m, Z / m


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, error_model="numpy")
def _wind_inflation(c, vn, ve, vd, cv, pv, rho, p, q, r, de, da, dr, thr, out):
    """Squared finite-difference sensitivities (per (m/s)² of wind, summed over the three NED
    axes) of the six wind-dependent rows — fx, fy, fz, V, α, β — at one state (no wind
    states), into ``out`` (6,)."""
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
            out[i] += (f[i] - f0[i]) ** 2
        out[3] += (V - V0) ** 2
        out[4] += (al - a0) ** 2
        out[5] += (be - b0) ** 2


#: Most consecutive steps the force rows may be gated out.
GATE_RUN = 5


@njit(cache=True, error_model="numpy")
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
         + v2 * (c02 * v0 + c12 * v1 + c22 * v2))  # fmt: skip
    return q / det


@njit(cache=True, error_model="numpy", inline="always")
def _rz(x, y, c, s):
    """R_z(ψ) (x, y) for c = cos ψ, s = sin ψ: a heading-frame pair (forward-level,
    right-level) to its NED (north, east) components; with −s, NED to the heading frame."""
    return c * x - s * y, s * x + c * y


@njit(cache=True, error_model="numpy")
def _rotate_pairs(P, x, iw, to_ned):
    """P ← J P Jᵀ in place for the change of coordinates of the velocity pair (v_N, v_E) and,
    with ``iw`` ≥ 0, the wind pair, between the heading frame and NED at the yaw x[YAW]
    (``to_ned``: x holds heading-frame pairs, P becomes the NED covariance; else x holds NED
    pairs and P becomes the heading-frame one). J is the identity but, per pair a,
    rows a, a+1: [R, ∂/∂ψ] — R = R_z(±ψ) and the yaw column ∂(pair)/∂ψ = (−y, x) of the
    *output* pair (x, y) (d/dψ R_z(ψ) h = k × (R_z(ψ) h); d/dψ R_z(−ψ) n = −k × (R_z(−ψ) n))."""
    n = x.shape[0]
    c, s = math.cos(x[L.YAW]), math.sin(x[L.YAW])
    if not to_ned:
        s = -s
    for a in (L.VN, iw):  # iw = −1: no wind block
        if a < 0:
            continue
        ox, oy = c * x[a] - s * x[a + 1], s * x[a] + c * x[a + 1]  # the output pair
        gx, gy = (-oy, ox) if to_ned else (oy, -ox)
        for j in range(n):  # rows: M = J P
            p0, p1, py = P[a, j], P[a + 1, j], P[L.YAW, j]
            P[a, j] = c * p0 - s * p1 + gx * py
            P[a + 1, j] = s * p0 + c * p1 + gy * py
        for j in range(n):  # columns: M Jᵀ
            p0, p1, py = P[j, a], P[j, a + 1], P[j, L.YAW]
            P[j, a] = c * p0 - s * p1 + gx * py
            P[j, a + 1] = s * p0 + c * p1 + gy * py


@njit(cache=True, error_model="numpy")
def strapdown_kernel(t, dv, dth, ctrl, rho, tas, alpha, beta, hbaro, magb, gps, x0, P0, Qd,
                     lay, flags, tune, magref, cv, pv, Wm, Wc, lam, dec, cons, t_cons, t_out):  # fmt: skip
    """The whole strapdown MAN run (module docstring). Returns (X, Pd, P9, INN, code, k_fail,
    n_gated); code 0 ok, 1 (n+λ)P not positive definite, 2 S not positive definite,
    3 non-finite; n_gated the force samples the innovation gate left out.

    ``cons`` (nc,) state indices of the consider blocks: from ``t_cons[i]`` (s: the GPS outage,
    or −inf) on, each update leaves the mean of state ``cons[i]`` and its own covariance with
    the other frozen states as they were (Schmidt's consider filter: the cross-covariance with
    the estimated states is updated as usual). ``t_out`` (s) is the GPS outage (−inf: none)."""
    N = t.shape[0]
    n = x0.shape[0]
    ns = 2 * n + 1
    ibg, iba, igs = lay[L.B_GYRO_BIAS], lay[L.B_ACCEL_BIAS], lay[L.B_GYRO_SCALE]
    iw, ibb, isf = lay[L.B_WIND], lay[L.B_BARO_BIAS], lay[L.B_AIRSPEED_SCALE]
    ias = lay[L.B_ACCEL_SCALE]
    X = np.full((N, n), np.nan)
    Pd = np.full((N, n), np.nan)
    P9 = np.full(((N - 1) // dec + 1, 9, 9), np.nan)
    INN = np.full((N, L.M_MAX), np.nan)
    x = x0.copy()
    P = P0.copy()
    for i in range(n):
        X[0, i] = x[i]
        Pd[0, i] = P[i, i]
    for i in range(9):
        for j in range(9):
            P9[0, i, j] = P[i, j]
    # the filter carries the horizontal velocity and wind in the heading frame (module docstring)
    _rotate_pairs(P, x, iw, False)
    cyx, syx = math.cos(x[L.YAW]), math.sin(x[L.YAW])
    x[L.VN], x[L.VE] = _rz(x[L.VN], x[L.VE], cyx, -syx)
    if iw >= 0:
        x[iw], x[iw + 1] = _rz(x[iw], x[iw + 1], cyx, -syx)
    Pn = np.empty((n, n))
    xn = np.empty(n)
    U = np.empty((n, n))
    Sg = np.empty((ns, n))
    Sf = np.empty((ns, n))
    CSF = np.empty((ns, 2))  # cos, sin of each propagated point's yaw (its heading frame)
    CT = np.empty((ns, 9))
    DX = np.empty((ns, n))
    WDT = np.empty((n, ns))
    Hz = np.empty((ns, L.M_MAX))
    z = np.zeros(L.M_MAX)
    Rm = np.empty(L.M_MAX)
    innov = np.empty(L.M_MAX)
    rows = np.empty(L.M_MAX, dtype=np.int64)
    FP = np.empty((ns, 3))
    RT = np.empty((ns, 3))
    Qk = Qd.copy()
    fbar = np.zeros(3)
    wsen = np.zeros(6)
    use_force = flags[L.F_FORCE] != 0
    ngate = 0
    run_gated = 0
    a_bar = 0.0
    nc = cons.shape[0]
    xc = np.empty(nc + 1)  # the consider states of this step's update (+ the yaw)
    Pcc = np.empty((nc + 1, nc + 1))
    fr = np.empty(nc + 1, dtype=np.int64)
    gm_on = have_wbar = False
    wbar = np.zeros(3)
    wvar = np.zeros(3)
    gmphi = np.ones(3)
    for k in range(1, N):
        dt = t[k] - t[k - 1]
        if not sigma_points_lapack_nb(x, P, lam, U, Sg):
            return X, Pd, P9, INN, 1, k, ngate
        # ---- f: the INS of each sigma point on its own corrected increments. Points of rows
        # r >= NAV of the upper factor leave the navigation states at the central values, so
        # they share the central quaternion and sin/cos L; the output Euler angles of every
        # point come from the central one's by the near-angle series (exact to rounding)
        d0, d1, d2 = dth[k, 0], dth[k, 1], dth[k, 2]
        e0, e1, e2 = dv[k, 0], dv[k, 1], dv[k, 2]
        c0q = euler_to_quat_nb(x[L.ROLL], x[L.PITCH], x[L.YAW])
        sl0, cl0 = math.sin(x[L.LAT]), math.cos(x[L.LAT])
        sr0 = cr0 = sp0 = cp0 = sy0 = cy0 = 0.0
        for s in range(ns):
            tx, ty, tz = d0, d1, d2
            vx, vy, vz = e0, e1, e2
            if igs >= 0:
                tx -= Sg[s, igs] * d0 + Sg[s, igs + 1] * d1 + Sg[s, igs + 2] * d2
                ty -= Sg[s, igs + 3] * d0 + Sg[s, igs + 4] * d1 + Sg[s, igs + 5] * d2
                tz -= Sg[s, igs + 6] * d0 + Sg[s, igs + 7] * d1 + Sg[s, igs + 8] * d2
            if ibg >= 0:
                tx -= Sg[s, ibg] * dt
                ty -= Sg[s, ibg + 1] * dt
                tz -= Sg[s, ibg + 2] * dt
            if iba >= 0:
                vx -= Sg[s, iba] * dt
                vy -= Sg[s, iba + 1] * dt
                vz -= Sg[s, iba + 2] * dt
            if ias >= 0:  # lift-axis column of M_a: Δv −= m_a Δv~_z
                vx -= Sg[s, ias] * e2
                vy -= Sg[s, ias + 1] * e2
                vz -= Sg[s, ias + 2] * e2
            la = Sg[s, L.LAT]
            # the point's NED velocity and wind (its own yaw; the wind is constant in NED)
            cyg, syg = math.cos(Sg[s, L.YAW]), math.sin(Sg[s, L.YAW])
            gvn, gve = _rz(Sg[s, L.VN], Sg[s, L.VE], cyg, syg)
            gwn = gwe = gwd = 0.0
            if iw >= 0:
                gwn, gwe = _rz(Sg[s, iw], Sg[s, iw + 1], cyg, syg)
                gwd = Sg[s, iw + 2]
            if s == 0 or (s - 1) % n >= L.NAV:
                q0, q1, q2, q3 = c0q
                sl, cl = sl0, cl0
            else:
                q0, q1, q2, q3 = euler_to_quat_nb(Sg[s, L.ROLL], Sg[s, L.PITCH], Sg[s, L.YAW])
                sl, cl = math.sin(la), math.cos(la)
            # corrected mean body rate over the interval (relative to the Earth, for the VDM)
            # and the VDM's specific force at the prior point (interval start)
            cp = quat_to_dcm_nb(q0, q1, q2, q3)
            wie_n, wie_d = OMEGA_IE * cl, -OMEGA_IE * sl
            RT[s, 0] = tx / dt - (cp[0] * wie_n + cp[6] * wie_d)
            RT[s, 1] = ty / dt - (cp[1] * wie_n + cp[7] * wie_d)
            RT[s, 2] = tz / dt - (cp[2] * wie_n + cp[8] * wie_d)
            if use_force:
                u, v, w = air_velocity_nb(cp, gvn, gve, Sg[s, L.VD], gwn, gwe, gwd)
                V, al, be, sa, ca = air_data_nb(u, v, w)
                FP[s, 0], FP[s, 1], FP[s, 2] = specific_force_nb(
                    cv, pv, rho[k - 1], V, al, be, sa, ca, RT[s, 0], RT[s, 1], RT[s, 2],
                    ctrl[k - 1, 0], ctrl[k - 1, 1], ctrl[k - 1, 2], ctrl[k - 1, 3])  # fmt: skip
            if series_ok(tx, ty, tz, gvn, dt):  # the branch-free series step is exact
                r = ins_step_core(la, Sg[s, L.LON], Sg[s, L.H], gvn, gve,
                                  Sg[s, L.VD], sl, cl, q0, q1, q2, q3,
                                  vx, vy, vz, tx, ty, tz, dt, True)  # fmt: skip
            else:
                r = ins_step_core(la, Sg[s, L.LON], Sg[s, L.H], gvn, gve,
                                  Sg[s, L.VD], sl, cl, q0, q1, q2, q3,
                                  vx, vy, vz, tx, ty, tz, dt, False)  # fmt: skip
            for i in range(6):
                Sf[s, i] = r[i]
            c = quat_to_dcm_nb(r[6], r[7], r[8], r[9])
            for i in range(9):
                CT[s, i] = c[i]
            if s == 0:
                ro, pi_, yo = quat_to_euler_nb(r[6], r[7], r[8], r[9])
                sr0, cr0 = math.sin(ro), math.cos(ro)
                sp0, cp0 = math.sin(pi_), math.cos(pi_)
                sy0, cy0 = math.sin(yo), math.cos(yo)
                Sf[0, L.ROLL], Sf[0, L.PITCH], Sf[0, L.YAW] = ro, pi_, yo
            else:
                Sf[s, L.ROLL], Sf[s, L.PITCH], Sf[s, L.YAW] = quat_to_euler_near_nb(
                    r[6], r[7], r[8], r[9], Sf[0, L.ROLL], sr0, cr0, Sf[0, L.PITCH], sp0, cp0,
                    Sf[0, L.YAW], sy0, cy0)  # fmt: skip
            for i in range(L.NAV, n):
                Sf[s, i] = Sg[s, i]
            # back to the heading frame of the point's new yaw (its cos/sin kept for the rows)
            cyf, syf = math.cos(Sf[s, L.YAW]), math.sin(Sf[s, L.YAW])
            CSF[s, 0], CSF[s, 1] = cyf, syf
            Sf[s, L.VN], Sf[s, L.VE] = _rz(Sf[s, L.VN], Sf[s, L.VE], cyf, -syf)
            if iw >= 0:
                Sf[s, iw], Sf[s, iw + 1] = _rz(gwn, gwe, cyf, -syf)
        # ---- Q this step: accelerometer scale/misalignment, whitened, ∝ |f − f̄|² (f̄ the part
        # a bias absorbs; :mod:`man_sim.nav.tuning`): the transients at turn entry and exit
        # (the lift-axis column's coherent part is the m_a block)
        a_bar = math.exp(-dt / tune[L.T_ASFTAU]) if k > 1 else 0.0
        ef2 = 0.0
        for i in range(3):
            fi = dv[k, i] / dt
            fbar[i] = a_bar * fbar[i] + (1.0 - a_bar) * fi
            ef2 += (fi - fbar[i]) ** 2
        qv = tune[L.T_ASFQ] * ef2 * dt * dt
        for i in range(3):
            Qk[L.VN + i] = Qd[L.VN + i] + qv
        # through the outage the wind is w̄ (its estimate when GPS was lost) plus a first-order
        # Gauss-Markov deviation: w⁻ = w̄ + φ(w − w̄), φ = e^(−dt/τ), Q = σ²(1 − φ²), applied
        # in NED to every point (the wind is a dynamic block of the predict below)
        if iw >= 0 and t[k] >= t_out and tune[L.T_WGM_TAUH] > 0.0:
            if not gm_on:  # the deviation's variance also holds w̄'s own error
                gm_on = True
                for j in range(3):
                    wvar[j] = P[iw + j, iw + j]
                if not have_wbar:
                    wbar[0], wbar[1] = _rz(x[iw], x[iw + 1], math.cos(x[L.YAW]),
                                           math.sin(x[L.YAW]))  # fmt: skip
                    wbar[2] = x[iw + 2]
            for j in range(3):
                tau = tune[L.T_WGM_TAUH] if j < 2 else tune[L.T_WGM_TAUV]
                var = (tune[L.T_WGM_VARH] if j < 2 else tune[L.T_WGM_VARV]) + wvar[j]
                phi = math.exp(-dt / tau)
                gmphi[j] = phi
                Qk[iw + j] = var * (1.0 - phi * phi)
            for s in range(ns):
                wn, we = _rz(Sf[s, iw], Sf[s, iw + 1], CSF[s, 0], CSF[s, 1])
                wn = wbar[0] + gmphi[0] * (wn - wbar[0])
                we = wbar[1] + gmphi[1] * (we - wbar[1])
                Sf[s, iw], Sf[s, iw + 1] = _rz(wn, we, CSF[s, 0], -CSF[s, 1])
                Sf[s, iw + 2] = wbar[2] + gmphi[2] * (Sf[s, iw + 2] - wbar[2])
        # the navigation block and the wind (heading frame: it turns with the yaw) are dynamic,
        # every other block static (random walk or constant); the transform's dynamic part
        # ends after the wind block
        predict_static_nb(Wm, Wc, Sf, L.YAW, iw + 3 if iw >= L.NAV else L.NAV, x, P, DX, WDT,
                          Qk)  # fmt: skip
        # ---- which rows this step
        use_air = (flags[L.F_AIR] != 0 and math.isfinite(tas[k]) and math.isfinite(alpha[k])
                   and math.isfinite(beta[k]))  # fmt: skip
        use_baro = flags[L.F_BARO] != 0 and math.isfinite(hbaro[k])
        use_mag = flags[L.F_MAG] != 0 and math.isfinite(magb[k, 0])
        use_gps = flags[L.F_GPS] != 0 and math.isfinite(gps[k, 0])
        de, da, dr, thr = ctrl[k, 0], ctrl[k, 1], ctrl[k, 2], ctrl[k, 3]
        rk = rho[k]
        # ---- h of every propagated sigma point; rows packed air, baro, mag, gps, then force
        # (last, so that the innovation gate can drop it by shortening m)
        nfix = 0
        if use_air:
            nfix += 3
        if use_baro:
            nfix += 1
        if use_mag:
            nfix += 3
        if use_gps:
            nfix += 6
        for s in range(ns):
            c = (CT[s, 0], CT[s, 1], CT[s, 2], CT[s, 3], CT[s, 4], CT[s, 5], CT[s, 6], CT[s, 7],
                 CT[s, 8])  # fmt: skip
            wn = we = wd = 0.0
            if iw >= 0:
                wn, we = _rz(Sf[s, iw], Sf[s, iw + 1], CSF[s, 0], CSF[s, 1])
                wd = Sf[s, iw + 2]
            fvn, fve = _rz(Sf[s, L.VN], Sf[s, L.VE], CSF[s, 0], CSF[s, 1])
            u, v, w = air_velocity_nb(c, fvn, fve, Sf[s, L.VD], wn, we, wd)
            V, al, be, sa, ca = air_data_nb(u, v, w)
            j = 0
            if use_air:
                sf = 1.0 + Sf[s, isf] if isf >= 0 else 1.0
                Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = sf * V, al, be
                j += 3
            if use_baro:
                Hz[s, j] = Sf[s, L.H] + (Sf[s, ibb] if ibb >= 0 else 0.0)
                j += 1
            if use_mag:
                Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = dcm_t_mul_nb(c, magref[0], magref[1],
                                                                    magref[2])  # fmt: skip
                j += 3
            if use_gps:
                for i in range(6):
                    Hz[s, j + i] = Sf[s, i]
                Hz[s, j + 3], Hz[s, j + 4] = fvn, fve
                j += 6
            if use_force:
                # Δv~/dt is the mean over the interval: the VDM averaged over its two ends
                # (the prior point with the controls of t[k-1], this one with those of t[k])
                fx, fy, fz = specific_force_nb(cv, pv, rk, V, al, be, sa, ca, RT[s, 0], RT[s, 1],
                                               RT[s, 2], de, da, dr, thr)  # fmt: skip
                fx = 0.5 * (fx + FP[s, 0])
                fy = 0.5 * (fy + FP[s, 1])
                fz = 0.5 * (fz + FP[s, 2])
                if ias >= 0:
                    # m_a times the point's own F̄_z (fz, updated last): the measured f~_z as
                    # the regressor would make the gain depend on this sample's noise, which
                    # the innovation also holds — a bias along m_a's cross-covariances
                    fx += Sf[s, ias] * fz
                    fy += Sf[s, ias + 1] * fz
                    fz += Sf[s, ias + 2] * fz
                if iba >= 0:
                    fx += Sf[s, iba]
                    fy += Sf[s, iba + 1]
                    fz += Sf[s, iba + 2]
                Hz[s, j], Hz[s, j + 1], Hz[s, j + 2] = fx, fy, fz
        # ---- z, R (the state-dependent R terms at the central propagated point)
        c = (CT[0, 0], CT[0, 1], CT[0, 2], CT[0, 3], CT[0, 4], CT[0, 5], CT[0, 6], CT[0, 7],
             CT[0, 8])  # fmt: skip
        # wind sensitivities S_i = Σ_j (∂h_i/∂w_j)² at the central point: they carry the
        # sub-step turbulence into the force rows (every aircraft by its own sensitivity) and,
        # without wind states, the unknown wind into the force and air rows
        wk = tune[L.T_WINDK] if iw < 0 else 0.0
        # the central point's NED velocity and wind, for the R terms below
        cvn, cve = _rz(Sf[0, L.VN], Sf[0, L.VE], CSF[0, 0], CSF[0, 1])
        cwn = cwe = cwd = 0.0
        if iw >= 0:
            cwn, cwe = _rz(Sf[0, iw], Sf[0, iw + 1], CSF[0, 0], CSF[0, 1])
            cwd = Sf[0, iw + 2]
        tx_, ty_, tz_ = tune[L.T_TURBX], tune[L.T_TURBY], tune[L.T_TURBZ]
        if (wk > 0.0 or tx_ + ty_ + tz_ > 0.0) and (use_force or use_air):
            _wind_inflation(c, cvn - cwn, cve - cwe, Sf[0, L.VD] - cwd, cv, pv, rk,
                            RT[0, 0], RT[0, 1], RT[0, 2], de, da, dr, thr, wsen)  # fmt: skip
            for i in range(3):
                wsen[i] *= wk + (tx_, ty_, tz_)[i]
            for i in range(3, 6):
                wsen[i] *= wk
        else:
            for i in range(6):
                wsen[i] = 0.0
        m = 0
        if use_air:
            z[m], z[m + 1], z[m + 2] = tas[k], alpha[k], beta[k]
            Rm[m] = tune[L.T_RTAS] + wsen[3]
            Rm[m + 1] = tune[L.T_RALPHA] + wsen[4]
            Rm[m + 2] = tune[L.T_RBETA] + wsen[5]
            for i in range(3):
                rows[m + i] = L.M_AIR + i
            m += 3
        if use_baro:
            z[m] = hbaro[k]
            rows[m] = L.M_BARO
            Rm[m] = tune[L.T_RBARO]
            m += 1
        if use_mag:
            for i in range(3):
                z[m + i] = magb[k, i]
                rows[m + i] = L.M_MAG + i
                Rm[m + i] = tune[L.T_RMAG]
            m += 3
        if use_gps:
            for i in range(6):
                z[m + i] = gps[k, i]
                rows[m + i] = L.M_GPS + i
            Rm[m], Rm[m + 1], Rm[m + 2] = tune[L.T_RGLAT], tune[L.T_RGLON], tune[L.T_RGH]
            Rm[m + 3] = Rm[m + 4] = Rm[m + 5] = tune[L.T_RGV]
            m += 6
        if use_force:
            u, v, w = air_velocity_nb(c, cvn, cve, Sf[0, L.VD], cwn, cwe, cwd)
            V, al, be, sa, ca = air_data_nb(u, v, w)
            sx, sy, sz = force_sigma_nb(cv, pv, rk, V, al, be, sa, ca, RT[0, 0], RT[0, 1],
                                        RT[0, 2], de, da, dr)  # fmt: skip
            rasf = tune[L.T_ASFR] * ef2
            for i in range(3):
                z[m + i] = dv[k, i] / dt
                rows[m + i] = L.M_FORCE + i
            Rm[m] = tune[L.T_RFX] + tune[L.T_VDMK] * sx * sx + rasf + wsen[0]
            Rm[m + 1] = tune[L.T_RFY] + tune[L.T_VDMK] * sy * sy + rasf + wsen[1]
            Rm[m + 2] = tune[L.T_RFZ] + tune[L.T_VDMK] * sz * sz + rasf + wsen[2]
            # innovation gate (Bar-Shalom et al. 2001 §7.4): a force sample whose normalised
            # innovation exceeds the χ²(3) gate is an outlier of the model (a control step
            # inside the interval) and is not fused
            # (never more than GATE_RUN steps in a row: a filter that has lost the model must
            # not stop listening to it)
            if (tune[L.T_GATE] > 0.0 and run_gated < GATE_RUN
                    and _nis3(Hz, m, z, Rm, Wm, Wc) > tune[L.T_GATE]):  # fmt: skip
                ngate += 1
                run_gated += 1
            else:
                run_gated = 0
                m += 3
        nf = 0
        for i in range(nc):
            if t[k] >= t_cons[i]:
                fr[nf] = cons[i]
                nf += 1
        if tune[L.T_YAW_CONS] != 0.0 and t[k] >= t_out:  # heading in the outage (docstring)
            fr[nf] = L.YAW
            nf += 1
        for i in range(nf):
            xc[i] = x[fr[i]]
            for j in range(nf):
                Pcc[i, j] = P[fr[i], fr[j]]
        if m > 0 and not ukf_update_blas_nb(x, P, WDT, Hz, m, z, Rm, Wm, Wc, innov):
            return X, Pd, P9, INN, 2, k, ngate
        for i in range(nf):
            x[fr[i]] = xc[i]
            for j in range(nf):
                P[fr[i], fr[j]] = Pcc[i, j]
        x[L.YAW] = wrap_pi_exact_nb(x[L.YAW])
        cyx, syx = math.cos(x[L.YAW]), math.sin(x[L.YAW])  # the mean's heading frame
        if iw >= 0 and not gm_on and tune[L.T_WMEAN_TAU] > 0.0:  # w̄: running mean (GPS phase)
            b = math.exp(-dt / tune[L.T_WMEAN_TAU]) if have_wbar else 0.0
            have_wbar = True
            wn, we = _rz(x[iw], x[iw + 1], cyx, syx)
            wbar[0] = b * wbar[0] + (1.0 - b) * wn
            wbar[1] = b * wbar[1] + (1.0 - b) * we
            wbar[2] = b * wbar[2] + (1.0 - b) * x[iw + 2]
        finite = True
        for i in range(n):
            if not math.isfinite(x[i]):
                finite = False
            for jj in range(i, n):
                if not math.isfinite(P[i, jj]):
                    finite = False
        if not finite:
            return X, Pd, P9, INN, 3, k, ngate
        # outputs in NED: the state's pairs by R_z(ψ), the covariance by J P Jᵀ
        for i in range(n):
            xn[i] = x[i]
            for jj in range(n):
                Pn[i, jj] = P[i, jj]
        _rotate_pairs(Pn, xn, iw, True)
        xn[L.VN], xn[L.VE] = _rz(x[L.VN], x[L.VE], cyx, syx)
        if iw >= 0:
            xn[iw], xn[iw + 1] = _rz(x[iw], x[iw + 1], cyx, syx)
        for i in range(n):
            X[k, i] = xn[i]
            Pd[k, i] = Pn[i, i]
        if k % dec == 0:
            for i in range(9):
                for jj in range(9):
                    P9[k // dec, i, jj] = Pn[i, jj]
        for jj in range(m):
            INN[k, rows[jj]] = innov[jj]
    return X, Pd, P9, INN, 0, N, ngate
