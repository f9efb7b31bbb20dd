"""GNSS receiver: position (lat, lon, h) and NED velocity with noise, rate and outages.

Position errors are drawn in metres along N, E, D (white, or first-order Gauss-Markov with
``pos_tau`` s, the usual model of slowly varying GNSS errors) and mapped to geodetic
coordinates with the WGS84 meridian and transverse radii (:func:`man_sim.core.earth.radii`, Groves
2013 eqs. 2.105-2.106)::

    dlat = dN / (R_N + h),   dlon = dE / ((R_E + h) cos lat),   dh = -dD

Velocity errors are white per axis. Samples with t0 <= t < t1 for any outage (t0, t1) are
invalid: flagged (``valid=False``, values NaN) or dropped. Stream: ``rng(seed, "gps")``.
"""

from __future__ import annotations

import numpy as np

from man_sim.core import lever
from man_sim.core import truth as T
from man_sim.core.attitude import euler_to_dcm_batch
from man_sim.core.earth import radii
from man_sim.sensors.config import GpsConfig
from man_sim.sensors.noise import gauss_markov
from man_sim.sensors.sampling import Schedule


def in_outage(ts: np.ndarray, outages) -> np.ndarray:
    """Boolean mask of sample times inside any [t0, t1) window."""
    mask = np.zeros(ts.shape, dtype=bool)
    for a, b in outages:
        mask |= (ts >= a) & (ts < b)
    return mask


def antenna_track(truth, r) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The antenna's (lat, lon, h) and (vN, vE, vD) at the log rate, for an antenna at ``r``
    (m, body axes) from the truth's CG (:func:`antenna_rows` over the whole flight)."""
    return antenna_rows(
        truth.cols(T.ATTITUDE),
        truth.cols(T.EARTH_RATES),
        [truth.col(n) for n in T.POSITION],
        [truth.col(n) for n in T.VELOCITY],
        r,
    )


def antenna_rows(att, rates, pos, vel, r) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The antenna's (lat, lon, h) and (vN, vE, vD) on the truth rows given, for an antenna at
    ``r`` (m, body axes) from the CG (:mod:`man_sim.core.lever`)::

        p_a = p + C_b^n r,   v_a = v + C_b^n (ω × r)      (NED offset d → Δlat = d_N/(R_N+h),
                                                           Δlon = d_E/((R_E+h) cos lat), Δh = −d_D)

    with ``att`` (n, 3) roll, pitch, yaw rad, ``rates`` (n, 3) the body rates relative to the
    Earth (truth ``p, q, r``), ``pos`` and ``vel`` the CG's three columns each. Row by row."""
    r = lever.arm(r)
    cbn = euler_to_dcm_batch(att[:, 0], att[:, 1], att[:, 2])
    d = cbn @ r
    dv = np.einsum("nij,nj->ni", cbn, lever.cross3(rates, r))
    lat, lon, h = pos
    rn, re = radii(lat)
    pos = [lat + d[:, 0] / (rn + h), lon + d[:, 1] / ((re + h) * np.cos(lat)), h - d[:, 2]]
    vel = [v + dv[:, i] for i, v in enumerate(vel)]
    return pos, vel


class GpsStream:
    """The receiver made as the truth arrives: the position errors (white or Gauss-Markov) and
    the velocity noise drawn at the start, the truth sampled per block (:meth:`advance`)."""

    def __init__(self, t: np.ndarray, cfg: GpsConfig, gen: np.random.Generator):
        self.cfg, self.sch = cfg, Schedule(t, cfg.rate)
        n = self.sch.ts.size
        w_pos = gen.standard_normal((n, 3))
        self._w_vel = gen.standard_normal((n, 3))
        sig = np.array([cfg.pos_sigma_h, cfg.pos_sigma_h, cfg.pos_sigma_v])
        if cfg.pos_tau > 0:
            self._e_pos = gauss_markov(w_pos, 1.0, cfg.pos_tau, 1.0 / cfg.rate) * sig
        else:
            self._e_pos = w_pos * sig
        self._bad = in_outage(self.sch.ts, cfg.outages)

    def advance(self, pos, vel, k_valid: int) -> dict | None:
        """The samples (dict of t, lat, lon rad, h m, vn, ve, vd m/s, valid) that rows up to
        ``k_valid`` of the columns ``pos`` (lat, lon, h) and ``vel`` (vN, vE, vD) complete, or
        None."""
        s = self.sch.due(k_valid)
        if s is None:
            return None
        e = self._e_pos[s]
        la, lo, hh = (self.sch.at(s, x) for x in pos)
        rn, re = radii(la)
        out = {
            "t": self.sch.ts[s],
            "lat": la + e[:, 0] / (rn + hh),
            "lon": lo + e[:, 1] / ((re + hh) * np.cos(la)),
            "h": hh - e[:, 2],
        }
        for k, (name, x) in enumerate(zip(("vn", "ve", "vd"), vel, strict=True)):
            out[name] = self.sch.at(s, x) + self.cfg.vel_sigma * self._w_vel[s, k]
        bad = self._bad[s]
        if self.cfg.outage_mode == "drop":
            out = {k: v[~bad] for k, v in out.items()}
            out["valid"] = np.ones(out["t"].shape, dtype=bool)
        else:
            for k in ("lat", "lon", "h", "vn", "ve", "vd"):
                out[k][bad] = np.nan
            out["valid"] = ~bad
        return out


def gps(t, lat, lon, h, vn, ve, vd, cfg: GpsConfig, gen: np.random.Generator) -> dict:
    """GNSS samples: dict of t, lat, lon (rad), h (m), vn, ve, vd (m/s), valid (bool)
    (:class:`GpsStream` over the whole flight)."""
    cols = [np.asarray(x, float) for x in (lat, lon, h, vn, ve, vd)]
    out = GpsStream(t, cfg, gen).advance(cols[:3], cols[3:], len(t) - 1)
    if out is None:
        e = np.zeros(0)
        return {"t": e, **dict.fromkeys(("lat", "lon", "h", "vn", "ve", "vd"), e), "valid": e > 0}
    return out
