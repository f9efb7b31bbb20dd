"""Where INS alone and the MAN filters start: the truth (GPS denied from t = 0) or the GPS/INS
solution at the GPS outage (Groves 2013 §14.2, :mod:`man_sim.nav.gpsins`).

A scenario with a GPS outage flies with GPS up to it; the 15-state GPS/INS EKF runs to it and
INS alone starts from its solution there, with the increments corrected by its bias estimates —
as a real system would. A thesis-formulation filter starts from the same solution (the thesis'
initialisation). Without an outage, GPS is denied from t = 0 and everything starts from the
truth.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from man_sim.core.earth import radii
from man_sim.nav.gpsins import GpsInsNoise, GpsInsResult, run_gpsins

#: Initial covariance of the MAN filter when it starts from the truth (GPS denied from t = 0):
#: the start is exact, so small — lat/lon 1e-14 rad² (σ ≈ 0.64 m), h 0.1 m,
#: velocity 0.01 m/s, attitude 1e-3 rad, rates 1e-3 rad/s (variances: rad², m², (m/s)², rad²,
#: (rad/s)²). A loose velocity σ (0.1 m/s) lets the very precise VDM pseudo-measurement
#: (R from σ_F·dt) drag the velocity by ~3 m/s in the first 0.1 s of an ideal-IMU run while the
#: autopilot's first aileron step is in the interval; measured max 3.0 vs 0.66 m/s.
P0_TRUTH = np.array([1e-14, 1e-14, 1e-2] + [1e-4] * 3 + [1e-6] * 3 + [1e-6] * 3)
#: Floor of the initial variances taken from the GPS/INS solution.
P0_FLOOR = np.array([1e-16, 1e-16, 1e-4] + [1e-6] * 3 + [1e-8] * 3 + [1e-6] * 3)


@dataclass
class Start:
    """Where INS alone and the MAN filter start: step index ``k0`` of the filter-rate inputs,
    the 9-state ``x9``, the IMU bias estimates removed from the increments after it, the
    source (``"truth"`` or ``"gps/ins"``), the thesis filter's 12-state initial variances ``P0``
    and the GPS/INS run itself (None from the truth)."""

    k0: int
    x9: np.ndarray
    bias_accel: np.ndarray
    bias_gyro: np.ndarray
    source: str
    P0: np.ndarray = field(default_factory=lambda: P0_TRUTH.copy())
    gpsins: GpsInsResult | None = None

    @property
    def gps_start(self) -> bool:
        """The filters had GPS before the evaluation starts."""
        return self.gpsins is not None


def start_state(
    t: np.ndarray,
    dv: np.ndarray,
    dth: np.ndarray,
    truth0: np.ndarray,
    t_out: float | None,
    gps: tuple,
    noise: GpsInsNoise,
) -> Start:
    """Initial conditions: the truth ``truth0`` (9,) at t = 0 without an outage (``t_out`` None
    or at the start); the GPS/INS solution at the outage otherwise.

    ``t``, ``dv``, ``dth``: the filter-rate increments (row k over (t[k-1], t[k]]); ``gps``:
    (times, positions (M, 3) lat/lon/h, velocities (M, 3) NED, valid flags) of the GPS samples;
    ``noise``: the EKF's :class:`~man_sim.nav.gpsins.GpsInsNoise`."""
    k0 = outage_step(t, t_out)
    if k0 is None:
        return Start(0, truth0.copy(), np.zeros(3), np.zeros(3), "truth")
    if k0 >= len(t) - 1:
        raise ValueError(f"GPS outage at {t_out} s is after the end of the sortie")
    gps_t, gpos, gvel, valid = gps
    res = run_gpsins(
        t[: k0 + 1], dv[: k0 + 1], dth[: k0 + 1], gps_t, gpos, gvel, valid, truth0, noise=noise
    )
    if res.status != "ok":
        raise RuntimeError(f"GPS/INS before the outage: {res.message}")
    return Start(
        k0,
        res.x[-1].copy(),
        res.bias_accel[-1].copy(),
        res.bias_gyro[-1].copy(),
        "gps/ins",
        p0_from_gpsins(res.x[-1], res.P_diag[-1]),
        res,
    )


def outage_step(t: np.ndarray, t_out: float | None) -> int | None:
    """The first filter step at or after the GPS outage ``t_out`` (s) on the grid ``t``; None
    without a GPS phase (no outage, or one at the start)."""
    if t_out is None or t_out <= t[0]:
        return None
    return int(np.searchsorted(t, t_out - 1e-9))


def p0_from_gpsins(x9: np.ndarray, p15: np.ndarray) -> np.ndarray:
    """The MAN filter's 12-state initial variances from the GPS/INS error-state covariance:
    δr_N, δr_E (m) → lat, lon (rad) through R_N, R_E (Groves eq. 2.105-2.106); h, velocity and
    the small-angle attitude error as they are (≈ Euler-angle errors at small roll and pitch);
    rates from the gyro-bias variance. Floored by :data:`P0_FLOOR`."""
    rn, re = radii(x9[0])
    p = np.empty(12)
    p[0] = p15[0] / (rn + x9[2]) ** 2
    p[1] = p15[1] / ((re + x9[2]) * np.cos(x9[0])) ** 2
    p[2:9] = p15[2:9]
    p[9:12] = p15[12:15]
    return np.maximum(p, P0_FLOOR)
