"""WGS84 Earth model: radii of curvature, Earth and transport rates, ECEF frames, and gravity.

Everything the strapdown INS (``man_sim.nav.ins``) needs about the Earth, in SI units and
radians, as plain Python/NumPy functions plus ``@njit`` scalar kernels (suffix ``_nb``) that
the numba filter kernels call.

Constants (WGS84, NIMA TR8350.2; thesis §2.4.2):

* ``R0 = 6378137 m`` equatorial radius, ``E = 0.0818191908426`` eccentricity. The thesis prints
  ``e = 0.0818191918425``, a transcription typo of the WGS84 value (the printed value would put
  the polar radius 0.4 mm off the WGS84 one; b = R0·sqrt(1-e²) = 6356752.3142 m).
* ``OMEGA_IE = 7.292115e-5 rad/s``; the thesis prints "7.29212 rad/s" (lost exponent).

Gravity is the model JSBSim 1.3.3 flies with by default (``FGInertial``, ``gtWGS84``), so that an
ideal IMU built from JSBSim's specific force gives (near) zero INS drift: the J2 gravitation of
Stevens & Lewis eq. 1.4-16 in ECEF, with JSBSim's constants (given there in feet)::

    GM = 14.0764417572e15 ft^3/s^2, J2 = 1.08262982e-3, a = 20925646.32546 ft,

and ``sin(latitude)`` the *geocentric* latitude z/r. Groves' (2013) gravity g^n (§2.4.7,
eq. 2.133) is gravitation plus the centrifugal term ``-ω_ie × (ω_ie × r)`` resolved in the local
NED frame; that is what :func:`gravity_ned` returns. ``accelerations/gravity-ft_sec2`` in
JSBSim is the magnitude of the *gravitation* only (:func:`gravitation_ecef`).

A Somigliana normal-gravity formula (:func:`gravity_somigliana`) is provided for comparison
only; it differs from the J2 model by up to ~1e-4 m/s^2 (the J2 model truncates the series).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from man_sim.core.attitude import wrap_pi
from man_sim.core.jit import inlined, inner
from man_sim.core.units import FT

# --- WGS84 (thesis eq. 2.33-2.34) --------------------------------------------------------------
R0: float = 6378137.0  #: equatorial radius (m)
E: float = 0.0818191908426  #: eccentricity (thesis prints 0.0818191918425: typo)
E2: float = E * E  #: eccentricity squared
RP: float = R0 * math.sqrt(1.0 - E2)  #: polar radius (m)
OMEGA_IE: float = 7.292115e-5  #: Earth rotation rate (rad/s) (thesis prints 7.29212)

# --- JSBSim 1.3.3 FGInertial defaults, converted from feet ------------------------------------
GM: float = 14.0764417572e15 * FT**3  #: gravitational constant (m^3/s^2) = 3.986004418e14
J2: float = 1.08262982e-3  #: second zonal harmonic (JSBSim's value)
A_JSB: float = 20925646.32546 * FT  #: JSBSim semi-major axis (m) (= R0 to 2e-7 m)
B_JSB: float = 20855486.5951 * FT  #: JSBSim semi-minor axis (m) (= RP to 6e-5 m)

# Somigliana normal gravity (WGS84), for comparison only
_GE_SOM = 9.7803253359
_GP_SOM = 9.8321849378
_K_SOM = (RP * _GP_SOM) / (R0 * _GE_SOM) - 1.0


# =============================================================================================
# numba scalar kernels
# =============================================================================================
# fmt: off
@njit(cache=True, error_model="numpy")
def radii_nb(lat):
    """(RN, RE): meridian and transverse radii of curvature (m), thesis eq. 2.33-2.34.

    Groves (2013) eq. 2.105-2.106: RN = R0(1-e²)/(1-e² sin²L)^{3/2}, RE = R0/sqrt(1-e² sin²L).
    """
    return radii_sin_nb(math.sin(lat))


@inner
def geodetic_to_ecef_nb(lat, lon, h):
    """ECEF position (m) of geodetic (lat, lon, h), Groves (2013) eq. 2.112."""
    rn, re = radii_nb(lat)
    cl = math.cos(lat)
    return ((re + h) * cl * math.cos(lon), (re + h) * cl * math.sin(lon),
            ((1.0 - E2) * re + h) * math.sin(lat))


@inner
def _re_height_nb(lat, p, z):
    """(R_E, h) of a latitude estimate for an ECEF point at axis distance p and height z
    (near the poles, where cos L -> 0, h from z)."""
    s = math.sin(lat)
    re = R0 / math.sqrt(1.0 - E2 * s * s)
    c = math.cos(lat)
    if abs(c) > 1e-8:
        return re, p / c - re
    return re, abs(z) - re * (1.0 - E2)


@njit(cache=True, error_model="numpy")
def ecef_to_geodetic_nb(x, y, z):
    """Geodetic (lat, lon, h) of an ECEF position (iterated to convergence, < 1e-12 rad)."""
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1.0 - E2))
    h = 0.0
    for _ in range(20):
        re, h = _re_height_nb(lat, p, z)
        new = math.atan2(z, p * (1.0 - E2 * re / (re + h)))
        if abs(new - lat) < 1e-15:
            lat = new
            break
        lat = new
    re, h = _re_height_nb(lat, p, z)
    return lat, lon, h


@njit(cache=True, error_model="numpy", inline="always")
def gravitation_ecef_nb(x, y, z):
    """J2 gravitation γ^e (m/s²) in ECEF at position (x, y, z) — JSBSim's ``GetGravityJ2``.

    Stevens & Lewis (2004) eq. 1.4-16 with JSBSim's GM, J2 and a; sin(lat) is geocentric (z/r).
    """
    r2 = x * x + y * y + z * z
    r = math.sqrt(r2)
    zr = z / r
    ar = A_JSB / r
    sl2 = zr * zr
    pre = 1.5 * J2 * (ar * ar)
    gm_r3 = GM / (r2 * r)
    kxy = 1.0 + pre * (1.0 - 5.0 * sl2)
    kz = 1.0 + pre * (3.0 - 5.0 * sl2)
    return -gm_r3 * kxy * x, -gm_r3 * kxy * y, -gm_r3 * kz * z


@njit(cache=True, error_model="numpy")
def gravity_ecef_nb(x, y, z):
    """Gravity g^e = γ^e - ω_ie × (ω_ie × r^e) (m/s²), Groves (2013) eq. 2.132."""
    gx, gy, gz = gravitation_ecef_nb(x, y, z)
    w2 = OMEGA_IE * OMEGA_IE
    return gx + w2 * x, gy + w2 * y, gz


@njit(cache=True, error_model="numpy")
def gravity_ned_nb(lat, h):
    """Gravity g^n (N, E, D) (m/s²) at geodetic latitude/height: JSBSim's J2 gravitation plus
    centrifugal, resolved in local NED (Groves 2013 eq. 2.133). Independent of longitude;
    the east component is exactly zero."""
    sl, cl, _, re = geo_nb(lat)
    return gravity_ned_sc_nb(sl, cl, re, h)


@inner
def geo_nb(lat):
    """(sin L, cos L, RN, RE) of a latitude: the trig computed once for callers that need
    several of radii, Earth rate and gravity at one latitude (same expressions as radii_nb)."""
    s = math.sin(lat)
    rn, re = radii_sin_nb(s)
    return s, math.cos(lat), rn, re


@inlined
def radii_sin_nb(s):
    """(RN, RE) (m) from s = sin L (thesis eq. 2.33-2.34, Groves 2013 eq. 2.105-2.106), for
    callers that already hold sin L (:func:`radii_nb`, :func:`geo_nb`, the MAN kernel)."""
    d = 1.0 - E2 * s * s
    re = R0 / math.sqrt(d)
    return re * (1.0 - E2) / d, re


@inlined
def gravity_ned_sc_nb(sl, cl, re, h):
    """:func:`gravity_ned_nb` from sin L, cos L and RE: geodetic_to_ecef_nb(lat, 0, h) →
    :func:`gravitation_ecef_nb` plus centrifugal → NED (lon = 0 is exact: cos 0 = 1, y = 0)."""
    x = (re + h) * cl
    z = ((1.0 - E2) * re + h) * sl
    gx, _, gz = gravitation_ecef_nb(x, 0.0, z)
    gx += OMEGA_IE * OMEGA_IE * x
    return -sl * gx + cl * gz, 0.0, -cl * gx - sl * gz


@njit(cache=True, error_model="numpy")
def ned_to_ecef_dcm_nb(lat, lon):
    """C_n^e (row-major 9-tuple): NED → ECEF rotation, Groves (2013) eq. 2.150 transposed."""
    sl, cl = math.sin(lat), math.cos(lat)
    so, co = math.sin(lon), math.cos(lon)
    return (-sl * co, -so, -cl * co,
            -sl * so, co, -cl * so,
            cl, 0.0, -sl)
# fmt: on


# =============================================================================================
# Python / NumPy API (vectorised over arrays)
# =============================================================================================
def radii(lat):
    """(RN, RE) (m) of geodetic latitude ``lat`` (rad, scalar or array), thesis eq. 2.33-2.34."""
    s = np.sin(lat)
    d = 1.0 - E2 * s * s
    re = R0 / np.sqrt(d)
    return re * (1.0 - E2) / d, re


def local_ne(lat, lon, lat0: float, lon0: float, h0: float = 0.0):
    """(north, east) (m) of geodetic ``lat``, ``lon`` (rad, scalars or arrays) in the local
    frame about the origin ``lat0``, ``lon0`` (rad) at height ``h0`` (m): the flat-Earth map the
    flight's guidance flies in (:mod:`man_sim.flight.sortie`, the site origin at its elevation),

        n = (lat − lat0)·(R_N(lat0) + h0),   e = wrap(lon − lon0)·(R_E(lat0) + h0)·cos lat0,

    R_N, R_E of :func:`radii` (thesis eq. 2.33-2.34), wrap of
    :func:`~man_sim.core.attitude.wrap_pi`. A map for a few kilometres about a field: its
    distortion grows as the square of the distance from the origin."""
    rn0, re0 = radii(lat0)
    n = (np.asarray(lat) - lat0) * (rn0 + h0)
    return n, wrap_pi(np.asarray(lon) - lon0) * (re0 + h0) * math.cos(lat0)


def skew(w) -> np.ndarray:
    """The skew-symmetric matrix [w×] (thesis eq. 2.30 for Ω_en, eq. 2.32 for Ω_ie)."""
    w = np.asarray(w, dtype=float)
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def gravitation_ecef(r) -> np.ndarray:
    """JSBSim's J2 gravitation (3,) (m/s²) at ECEF position ``r``."""
    return np.array(gravitation_ecef_nb(float(r[0]), float(r[1]), float(r[2])))


def gravity_ned(lat, h) -> np.ndarray:
    """Gravity g^n (…, 3) (m/s²) (NED) consistent with JSBSim 1.3.3: see module docstring."""
    lat = np.asarray(lat, dtype=float)
    h = np.broadcast_to(np.asarray(h, dtype=float), lat.shape)
    out = np.empty(lat.shape + (3,))
    for idx in np.ndindex(lat.shape):
        out[idx] = gravity_ned_nb(float(lat[idx]), float(h[idx]))
    return out


def gravity_somigliana(lat, h=0.0):
    """Magnitude of WGS84 normal gravity (Somigliana + free-air correction, Groves eq. 2.134,
    2.139) (m/s²): 9.7803253359 at the equator, 9.8321849378 at the pole. Comparison only."""
    s2 = np.sin(lat) ** 2
    g0 = _GE_SOM * (1.0 + _K_SOM * s2) / np.sqrt(1.0 - E2 * s2)
    f = (R0 - RP) / R0
    m = OMEGA_IE**2 * R0**2 * RP / (GM)
    return g0 * (1.0 - 2.0 / R0 * (1.0 + f + m - 2.0 * f * s2) * h + 3.0 * h * h / R0**2)
