"""Strapdown INS: Groves (2013) local-navigation-frame (NED) mechanization, thesis eq. 2.27-2.34.

State (the MAN filter's first 9 states): ``x9 = [lat, lon, h, vN, vE, vD, roll, pitch, yaw]``
(geodetic rad, m above the WGS84 ellipsoid, NED ground velocity m/s, Euler 3-2-1 rad of the body
w.r.t. local NED). Inputs are IMU *increments* over one interval ``dt``: ``dv`` = ∫ f_ib^b dt
(m/s) and ``dth`` = ∫ ω_ib^b dt (rad), exactly what the Truth contract's ``dv*``/``dth*``
columns and an ideal IMU deliver.

Continuous equations (thesis):

* eq. 2.27  ṗ = v^n  → lat/lon/h via RN, RE (eq. 2.33-2.34; Groves eq. 5.56)
* eq. 2.28  v̇^n = C_b^n f^b + g^n − (Ω_en^n + 2Ω_ie^n) v^n  (Groves eq. 5.53)
* eq. 2.29  Φ̇ = E ω_nb^b, ω_nb^b = ω_ib^b − C_n^b(ω_ie^n + ω_en^n)  (Groves eq. 5.44/5.45)
* eq. 2.30-2.32 Ω_en^n, ω_en^n, Ω_ie^n; gravity g^n from :mod:`man_sim.core.earth` (JSBSim's J2 model
  plus centrifugal), so an ideal IMU gives near-zero drift against JSBSim truth.

Discrete "precision" form used here (Groves 2013 §5.5, applied with increments):

1. attitude (Groves eq. 5.75-5.77 in quaternion form)::

       q_b^n(+) = q(−ξ) ⊗ q_b^n(−) ⊗ q(α),   α = Δθ_ib^b,  ξ = ω_in^n τ (mid-interval)

   ``q(·)`` is the exact rotation-vector exponential, so the body update is exact whenever the
   rotation axis is fixed over the interval (no coning correction is possible from a single
   increment);
2. specific-force frame transformation (Groves eq. 5.84-5.86)::

       Δv^n = C_b^n(−) [Δv + a1 α×Δv + a2 α×(α×Δv)] − ½ ξ × (C_b^n(−) Δv),
       a1 = (1−cos|α|)/|α|²,  a2 = (1 − sin|α|/|α|)/|α|²,

   i.e. Δv rotated to the mid-interval attitude (exact for constant rate and constant f);
3. velocity (Groves eq. 5.54 with mid-interval terms): v(+) = v(−) + Δv^n
   + [g^n − (ω_en^n + 2ω_ie^n) × v^n] τ, the bracket at the mid-interval position and velocity
   (one predictor pass, then a corrector);
4. position (Groves eq. 5.56): trapezoidal h, then lat, then lon.

Coriolis/transport/gravity terms are second-order accurate; the only first-order-in-dt
approximation left is the absence of coning/sculling *between sub-samples* of one increment,
which an increment-only interface cannot resolve.

Truth logging that makes this INS exact against JSBSim 1.3.3 (measured in tests/test_ins.py):
JSBSim integrators rate/rotational=1, rate/translational=3 (AB2), position/rotational=6 (Buss1)
or 1, position/translational=4 (AB3) — the defaults except Buss1; Δθ = Σ ω_ib·dt of
``velocities/{p,q,r}i-rad_sec`` read *before* each ``run()``; Δv = Σ ½(f_j + f_{j+1})·dt of
``forces/fb*-total-lbs / inertia/mass-slugs``. With raw ∫ω over two sub-steps per 100 Hz row
the residual is sub-step coning only (c172x, 300 s: 5e-4 deg, 1.9 m horizontal); logging Δθ as
the composed rotation vector (:func:`man_sim.core.attitude.compose_rotvecs`) removes it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from man_sim.core.attitude import (
    euler_to_quat_nb,
    quat_mult_nb,
    quat_normalize_nb,
    quat_rotate_nb,
    quat_to_euler_nb,
)
from man_sim.core.earth import OMEGA_IE, geo_nb, gravity_ned_sc_nb, radii_sin_nb
from man_sim.core.jit import inner, kernel_array
from man_sim.core.trig import sincos_near_nb, sincos_near_series_nb


# fmt: off
@inner
def _rates_accel(sl, cl, rn, re, h, vn, ve, vd):
    wie_n, wie_e, wie_d = OMEGA_IE * cl, 0.0, -OMEGA_IE * sl
    wen_n, wen_e, wen_d = ve / (re + h), -vn / (rn + h), -ve * (sl / cl) / (re + h)
    wx = wen_n + 2.0 * wie_n
    wy = wen_e + 2.0 * wie_e
    wz = wen_d + 2.0 * wie_d
    gn, ge, gd = gravity_ned_sc_nb(sl, cl, re, h)
    return (
        wie_n + wen_n,
        wie_e + wen_e,
        wie_d + wen_d,
        gn - (wy * vd - wz * ve),
        ge - (wz * vn - wx * vd),
        gd - (wx * ve - wy * vn),
    )


@inner
def _rates(lat, h, vn, ve):
    """(ω_ie^n, ω_en^n) as 6 scalars (thesis eq. 2.31-2.32); used by the GPS/INS Jacobian."""
    sl, cl, rn, re = geo_nb(lat)
    return (OMEGA_IE * cl, 0.0, -OMEGA_IE * sl,
            ve / (re + h), -vn / (rn + h), -ve * (sl / cl) / (re + h))


@inner
def _accel_terms(lat, h, vn, ve, vd):
    """g^n − (ω_en^n + 2ω_ie^n) × v^n (m/s²): the non-specific-force part of eq. 2.28."""
    sl, cl, rn, re = geo_nb(lat)
    r = _rates_accel(sl, cl, rn, re, h, vn, ve, vd)
    return r[3], r[4], r[5]


@inner
def _vel_height_lat(lat, h, vn, ve, vd, rn0, un_x, un_y, un_z, fn_x, fn_y, fn_z,
                    xi_x, xi_y, xi_z, an, ae, ad, dt):
    """One pass of steps 2-4 (Groves eq. 5.54, 5.56, 5.84-5.86): v(+) from the rotated Δv,
    the ½ξ×(C Δv) frame-rotation term (ξ = ω_in^n τ) and the gravity/Coriolis/transport terms
    a, then trapezoidal h and lat. Called as predictor and as corrector."""
    vn1 = vn + (un_x - 0.5 * (xi_y * fn_z - xi_z * fn_y)) + an * dt
    ve1 = ve + (un_y - 0.5 * (xi_z * fn_x - xi_x * fn_z)) + ae * dt
    vd1 = vd + (un_z - 0.5 * (xi_x * fn_y - xi_y * fn_x)) + ad * dt
    h1 = h - 0.5 * dt * (vd + vd1)
    lat1 = lat + 0.5 * dt * (vn / (rn0 + h) + vn1 / (rn0 + h1))
    return vn1, ve1, vd1, h1, lat1


@njit(cache=True, error_model="numpy")
def rotation_terms(a2):
    """Functions of a rotation angle a from a² alone: (a1, a2c, sin(a/2)/a, cos(a/2)) with
    a1 = (1−cos a)/a², a2c = (1−sin a/a)/a² (Groves 2013 eq. 5.86) and the exponential-map
    quaternion terms (Groves eq. 5.75 / E.4; q(a) = (cos(a/2), sin(a/2)/a · a)):
    :func:`rotation_series` for a² < :data:`ROT_SERIES_MAX2` (a < 0.2 rad), libm beyond."""
    if a2 < ROT_SERIES_MAX2:
        return rotation_series(a2)
    a = math.sqrt(a2)
    c1 = (1.0 - math.cos(a)) / a2
    c2 = (1.0 - math.sin(a) / a) / a2
    ch = math.cos(0.5 * a)
    return c1, c2, math.sin(0.5 * a) / a, ch
# fmt: on


#: a² below which :func:`rotation_series` is exact to rounding (a < 0.2 rad per step)
ROT_SERIES_MAX2: float = 0.04
#: |vN|·dt (m) below which the latitude moves far less than :data:`man_sim.core.trig.D_MAX` in one
#: step (1e5 m is 0.016 rad of latitude), so its sin/cos series are exact (:func:`series_ok`)
SERIES_MAX_NORTH_STEP: float = 1e5


# fmt: off
@njit(cache=True, error_model="numpy")
def rotation_series(a2):
    """:func:`rotation_terms` by Taylor series in a² (valid for a² < ROT_SERIES_MAX2: the next
    term is < 1e-19 relative, i.e. exact to rounding; no sqrt/sin/cos)."""
    c1 = 0.5 - a2 * (1.0 / 24.0 - a2 * (1.0 / 720.0 - a2 * (1.0 / 40320.0 - a2 * (
        1.0 / 3628800.0 - a2 * (1.0 / 479001600.0)))))
    c2 = 1.0 / 6.0 - a2 * (1.0 / 120.0 - a2 * (1.0 / 5040.0 - a2 * (1.0 / 362880.0 - a2 * (
        1.0 / 39916800.0 - a2 * (1.0 / 6227020800.0)))))
    x = 0.25 * a2
    ch = 1.0 - x * 0.5 * (1.0 - x * (1.0 / 12.0) * (1.0 - x * (1.0 / 30.0) * (
        1.0 - x * (1.0 / 56.0) * (1.0 - x * (1.0 / 90.0)))))
    sh = 0.5 * (1.0 - x * (1.0 / 6.0) * (1.0 - x * (1.0 / 20.0) * (1.0 - x * (1.0 / 42.0) * (
        1.0 - x * (1.0 / 72.0) * (1.0 - x * (1.0 / 110.0))))))
    return c1, c2, sh, ch


@njit(cache=True, error_model="numpy", inline="always")
def ins_step_core(lat, lon, h, vn, ve, vd, sl, cl, q0, q1, q2, q3,
                  dvx, dvy, dvz, dthx, dthy, dthz, dt, series):
    """The INS step of :func:`ins_step_sc`. ``series`` (a constant at each call site, folded
    away after inlining) selects the series-only helpers — :func:`rotation_series` for Δθ and
    ξ, :func:`man_sim.core.trig.sincos_near_series_nb` for the mid and end latitudes — instead of
    the guarded ones (:func:`rotation_terms`, :func:`man_sim.core.trig.sincos_near_nb`): branch-
    and libm-free, so a loop over sigma points vectorises, and exact to rounding (equal to the
    guarded step to a few ulp, ``tests/test_ins_series.py``) when :func:`series_ok` holds,
    which the caller checks."""
    a2 = dthx * dthx + dthy * dthy + dthz * dthz
    c1, c2, bs, bc = rotation_series(a2) if series else rotation_terms(a2)
    cx = dthy * dvz - dthz * dvy
    cy = dthz * dvx - dthx * dvz
    cz = dthx * dvy - dthy * dvx
    ccx = dthy * cz - dthz * cy
    ccy = dthz * cx - dthx * cz
    ccz = dthx * cy - dthy * cx
    ubx = dvx + c1 * cx + c2 * ccx
    uby = dvy + c1 * cy + c2 * ccy
    ubz = dvz + c1 * cz + c2 * ccz
    un_x, un_y, un_z = quat_rotate_nb(q0, q1, q2, q3, ubx, uby, ubz)
    fn_x, fn_y, fn_z = quat_rotate_nb(q0, q1, q2, q3, dvx, dvy, dvz)
    s0, c0 = sl, cl
    rn0, re0 = radii_sin_nb(s0)
    # predictor
    tn, te, td, an, ae, ad = _rates_accel(s0, c0, rn0, re0, h, vn, ve, vd)
    xi_x, xi_y, xi_z = tn * dt, te * dt, td * dt
    vn1, ve1, vd1, h1, lat1 = _vel_height_lat(lat, h, vn, ve, vd, rn0, un_x, un_y, un_z,
                                              fn_x, fn_y, fn_z, xi_x, xi_y, xi_z, an, ae, ad, dt)
    # corrector
    latm = 0.5 * (lat + lat1)
    hm = 0.5 * (h + h1)
    vnm = 0.5 * (vn + vn1)
    vem = 0.5 * (ve + ve1)
    vdm = 0.5 * (vd + vd1)
    if series:
        sm, cm = sincos_near_series_nb(latm, s0, c0, latm - lat)
    else:
        sm, cm = sincos_near_nb(latm, s0, c0, latm - lat)
    rnm, rem = radii_sin_nb(sm)
    tn, te, td, an, ae, ad = _rates_accel(sm, cm, rnm, rem, hm, vnm, vem, vdm)
    xi_x, xi_y, xi_z = tn * dt, te * dt, td * dt
    vn1, ve1, vd1, h1, lat1 = _vel_height_lat(lat, h, vn, ve, vd, rn0, un_x, un_y, un_z,
                                              fn_x, fn_y, fn_z, xi_x, xi_y, xi_z, an, ae, ad, dt)
    if series:
        s1, c1_ = sincos_near_series_nb(lat1, s0, c0, lat1 - lat)
    else:
        s1, c1_ = sincos_near_nb(lat1, s0, c0, lat1 - lat)
    re1 = radii_sin_nb(s1)[1]
    lon1 = lon + 0.5 * dt * (ve / ((re0 + h) * c0) + ve1 / ((re1 + h1) * c1_))
    # attitude: q(−ξ) ⊗ q ⊗ q(Δθ) (Groves eq. 5.75-5.77)
    r0, r1, r2, r3 = quat_mult_nb(q0, q1, q2, q3, bc, bs * dthx, bs * dthy, bs * dthz)
    x2 = xi_x * xi_x + xi_y * xi_y + xi_z * xi_z
    _, _, ns, nc = rotation_series(x2) if series else rotation_terms(x2)
    r0, r1, r2, r3 = quat_mult_nb(nc, -ns * xi_x, -ns * xi_y, -ns * xi_z, r0, r1, r2, r3)
    r0, r1, r2, r3 = quat_normalize_nb(r0, r1, r2, r3)
    return lat1, lon1, h1, vn1, ve1, vd1, r0, r1, r2, r3


@inner
def ins_step_sc(lat, lon, h, vn, ve, vd, sl, cl, q0, q1, q2, q3,
                dvx, dvy, dvz, dthx, dthy, dthz, dt):
    """One INS step (module docstring) from sin/cos of the latitude (``sl``, ``cl``) and the
    attitude as the unit quaternion q_b^n; returns ``(lat, lon, h, vN, vE, vD, q0..q3)`` after
    the step, the quaternion normalised with q0 ≥ 0.

    sin/cos at the mid-interval and final latitudes come from (sl, cl) by the angle-addition
    series (:func:`man_sim.core.trig.sincos_near_nb`, exact to rounding), RN/RE from sin L; the
    rotation-vector functions of Δθ and ξ from :func:`rotation_terms`. With ``sl, cl`` the
    caller's, the sigma points of the MAN filter share them (:mod:`man_sim.nav.man`).
    """
    return ins_step_core(lat, lon, h, vn, ve, vd, sl, cl, q0, q1, q2, q3,
                         dvx, dvy, dvz, dthx, dthy, dthz, dt, False)


@njit(cache=True, error_model="numpy")
def series_ok(dthx, dthy, dthz, vn, dt):
    """True if the series-only step (``ins_step_core(..., series=True)``) is exact for this
    step: |Δθ|² < ROT_SERIES_MAX2 and |vN|·dt < SERIES_MAX_NORTH_STEP (the latitude moves far
    less than D_MAX; ξ = ω_in^n dt is then tiny too)."""
    return (dthx * dthx + dthy * dthy + dthz * dthz < ROT_SERIES_MAX2
            and abs(vn) * dt < SERIES_MAX_NORTH_STEP)


@inner
def ins_step_scalar(lat, lon, h, vn, ve, vd, roll, pitch, yaw,
                    dvx, dvy, dvz, dthx, dthy, dthz, dt):
    """One INS step on scalars; returns the 9 new states as a tuple (see module docstring):
    :func:`ins_step_sc` with sin/cos L and the quaternion of the Euler angles."""
    q0, q1, q2, q3 = euler_to_quat_nb(roll, pitch, yaw)
    lat1, lon1, h1, vn1, ve1, vd1, r0, r1, r2, r3 = ins_step_sc(
        lat, lon, h, vn, ve, vd, math.sin(lat), math.cos(lat), q0, q1, q2, q3,
        dvx, dvy, dvz, dthx, dthy, dthz, dt)
    roll1, pitch1, yaw1 = quat_to_euler_nb(r0, r1, r2, r3)
    return lat1, lon1, h1, vn1, ve1, vd1, roll1, pitch1, yaw1


@njit(cache=True, error_model="numpy")
def ins_step(x9, dv3, dth3, dt):
    """One strapdown step: ``x9`` (9,) → new (9,) array, from increments ``dv3`` (m/s) and
    ``dth3`` (rad) over ``dt`` (s). Pure function; the output array is the only allocation."""
    out = np.empty(9)
    r = ins_step_scalar(x9[0], x9[1], x9[2], x9[3], x9[4], x9[5], x9[6], x9[7], x9[8],
                        dv3[0], dv3[1], dv3[2], dth3[0], dth3[1], dth3[2], dt)
    for i in range(9):
        out[i] = r[i]
    return out


@njit(cache=True, error_model="numpy")
def ins_step_batch_into(X, DV, DTH, dt, out):
    """Batched step in place: ``X`` (n, 9), ``DV`` and ``DTH`` (n, 3) → ``out`` (n, 9).
    ``out`` may be ``X`` itself. For sigma points (each may carry its own rates → Δθ)."""
    for k in range(X.shape[0]):
        r = ins_step_scalar(X[k, 0], X[k, 1], X[k, 2], X[k, 3], X[k, 4], X[k, 5],
                            X[k, 6], X[k, 7], X[k, 8],
                            DV[k, 0], DV[k, 1], DV[k, 2], DTH[k, 0], DTH[k, 1], DTH[k, 2],
                            dt)
        for i in range(9):
            out[k, i] = r[i]
    return out
# fmt: on


def ins_step_batch(X, dv, dth, dt) -> np.ndarray:
    """Batched step over many states: ``X`` (n, 9); ``dv``, ``dth`` (3,) shared or (n, 3)."""
    X = np.ascontiguousarray(X, dtype=np.float64)
    n = X.shape[0]
    DV = np.ascontiguousarray(np.broadcast_to(np.asarray(dv, dtype=np.float64), (n, 3)))
    DTH = np.ascontiguousarray(np.broadcast_to(np.asarray(dth, dtype=np.float64), (n, 3)))
    return ins_step_batch_into(X, DV, DTH, float(dt), np.empty((n, 9)))


# fmt: off
@njit(cache=True, error_model="numpy")
def ins_steps(k0, k1, t, dv, dth, out):
    """INS steps k0 .. k1 − 1 in place on ``out`` (N, 9): row k from row k − 1 and the
    increments of row k (:func:`ins_step_scalar`). The batch run (:func:`run_ins`) and the
    online one (:class:`man_sim.nav.online.OnlineIns`) both run it."""
    for k in range(k0, k1):
        r = ins_step_scalar(out[k - 1, 0], out[k - 1, 1], out[k - 1, 2], out[k - 1, 3],
                            out[k - 1, 4], out[k - 1, 5], out[k - 1, 6], out[k - 1, 7],
                            out[k - 1, 8], dv[k, 0], dv[k, 1], dv[k, 2],
                            dth[k, 0], dth[k, 1], dth[k, 2], t[k] - t[k - 1])
        for i in range(9):
            out[k, i] = r[i]
# fmt: on


def run_ins(x0, t, dv, dth) -> np.ndarray:
    """INS alone: free-inertial coasting from ``x0`` (9,) at ``t[0]``.

    ``t`` (N,) times; ``dv``, ``dth`` (N, 3) increments where row k integrates over
    (t[k-1], t[k]] (row 0 is ignored), as in the Truth contract. Returns (N, 9) states, row 0
    = ``x0``. Yaw is wrapped to (-π, π].
    """
    t = kernel_array(t)
    dv = kernel_array(dv).reshape(-1, 3)
    dth = kernel_array(dth).reshape(-1, 3)
    if not (len(t) == len(dv) == len(dth)):
        raise ValueError(f"length mismatch: t {len(t)}, dv {len(dv)}, dth {len(dth)}")
    out = np.empty((len(t), 9))
    if len(t):
        out[0] = kernel_array(x0, shape=(9,))
    ins_steps(1, len(t), t, dv, dth, out)
    return out


def gyro_rates(t: np.ndarray, dth: np.ndarray) -> np.ndarray:
    """The gyro's mean rate over each step, Δθ~/dt (rad/s); row 0 (no interval) takes row 1's."""
    w = np.zeros_like(dth)
    if len(t) > 1:
        w[1:] = dth[1:] / np.diff(t)[:, None]
        w[0] = w[1]
    return w
