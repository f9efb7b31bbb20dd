"""Lever arms: what a sensor away from the centre of gravity sees, and the way back.

A rigid body turning at ω (rad/s, body axes, relative to inertial space) carries a point at
r (m, body axes, from the centre of gravity) with (Groves 2013 §2.5.5 and eq. 10.38; Titterton
& Weston 2004 §10.3)::

    f_r = f_cg + ω̇ × r + ω × (ω × r)          specific force at r (the IMU away from the CG)
    v_r = v_cg + ω × r                         velocity of r (vanes on a boom, the GNSS antenna)
    p_r = p_cg + C_b^n r                       position of r (the GNSS antenna)

Integrated over an IMU interval (t_{k-1}, t_k] of length dt, the velocity increment an
accelerometer at r measures on top of the CG's is (the ω̇ term integrates exactly; the
centripetal term by the trapezoid)::

    Δv_r − Δv_cg = (ω_k − ω_{k-1}) × r + ½ dt [ω_k × (ω_k × r) + ω_{k-1} × (ω_{k-1} × r)]

The sensor layer adds these terms with the truth's rates and the lever arm *as built*; the
navigation input stage takes them away with the gyro's rates and the lever arm the filter is
*told* (:func:`man_sim.study.inputs.nav_inputs`), so what is left is the error of the told arm.
Angles of the local flow at a vane are those of v_air + ω × r (:func:`flow_at`)."""

from __future__ import annotations

import numpy as np


def arm(r) -> np.ndarray:
    """A lever arm as a float (3,) array, m (body axes x fwd, y right, z down)."""
    a = np.asarray(r, dtype=np.float64).reshape(3)
    return a


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b row by row for (n, 3) or (3,) operands, written out (a₁b₂ − a₂b₁, a₂b₀ − a₀b₂,
    a₀b₁ − a₁b₀): the arithmetic of :func:`numpy.cross`, bit for bit, without its per-call
    overhead (these run at every guidance step of a filter in the loop)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def centripetal(w: np.ndarray, r: np.ndarray) -> np.ndarray:
    """ω × (ω × r) for rates ``w`` (n, 3) rad/s and one arm ``r`` (3,) m: (n, 3) m/s²."""
    return cross3(w, cross3(w, r))


def dv_offset(w: np.ndarray, dt: float | np.ndarray, r) -> np.ndarray:
    """Δv at r minus Δv at the CG over each interval (module docstring), m/s: ``w`` (n, 3) the
    body rates at the interval ends t_0 … t_{n-1} (rad/s), ``dt`` the interval(s) (s). Row 0
    (no interval before t_0) is zero."""
    r = arm(r)
    w = np.asarray(w, dtype=np.float64)
    out = np.zeros_like(w)
    if not r.any() or len(w) < 2:
        return out
    cen = centripetal(w, r)
    dt = np.asarray(dt, dtype=np.float64)
    dts = dt[1:, None] if dt.ndim else dt
    out[1:] = cross3(w[1:] - w[:-1], r) + 0.5 * dts * (cen[1:] + cen[:-1])
    return out


def flow_at(tas, alpha, beta, w: np.ndarray, r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(V, α, β) of the local flow at r, from the CG's airspeed ``tas`` (m/s), angle of attack
    ``alpha`` and sideslip ``beta`` (rad) and the body rates ``w`` (n, 3) rad/s::

        v_air^b = V (cos α cos β, sin β, sin α cos β),   v_r = v_air^b + ω × r
        α_r = atan2(w_r, u_r),   β_r = asin(v_r / |v_r|)

    With r = (x, 0, 0) on a nose boom: α_r ≈ α − q x / V, β_r ≈ β + r x / V."""
    r = arm(r)
    V = np.asarray(tas, dtype=np.float64)
    a = np.asarray(alpha, dtype=np.float64)
    b = np.asarray(beta, dtype=np.float64)
    uvw = np.column_stack([V * np.cos(a) * np.cos(b), V * np.sin(b), V * np.sin(a) * np.cos(b)])
    uvw = uvw + cross3(w, r)
    Vr = np.linalg.norm(uvw, axis=1)
    return (
        Vr,
        np.arctan2(uvw[:, 2], uvw[:, 0]),
        np.arcsin(np.clip(uvw[:, 1] / np.maximum(Vr, 1e-9), -1.0, 1.0)),
    )


def flow_at_cg(tas, alpha, beta, w: np.ndarray, r) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The inverse of :func:`flow_at`: (V, α, β) at the CG from the flow measured at r, given
    the body rates ``w`` (v_cg = v_r − ω × r)."""
    return flow_at(tas, alpha, beta, w, -arm(r))
