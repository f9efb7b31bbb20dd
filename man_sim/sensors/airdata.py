"""Air-data sensors: pitot airspeed, alpha/beta vanes and the barometric altimeter.

Each model takes the truth columns at the log rate, a frozen config and its own generator
(``rng(seed, "airdata", "pitot" | "vanes" | "baro")``), and returns time-tagged samples.

Barometric height and truth ``h``
---------------------------------
The altimeter measures static pressure and inverts the ISA troposphere (ICAO Doc 7488; US
Standard Atmosphere 1976)::

    H(p) = T0/L (1 - (p/p0)^(R L / g0)),  T0 = 288.15 K, L = 0.0065 K/m, p0 = 101325 Pa,
                                          R = 287.05287 J/(kg K), g0 = 9.80665 m/s^2

H is a *pressure altitude* (geopotential, above the ISA sea-level pressure surface). Truth
``h`` is geometric height above the WGS84 ellipsoid. They differ by (i) the geoid undulation
and whatever sea-level reference the flight model uses (a constant), (ii) non-standard
atmosphere (sea-level pressure/temperature offsets: a constant plus a slope error
proportional to height change), and (iii) geopotential vs geometric height
(z - H ≈ z^2 / R_E: under 0.1 m for a change of a few hundred metres). The default
``reference="t0"`` sets the altimeter at t0, as a pilot sets QFE/field elevation before take-off::

    h_baro(t) = H(p(t)) - H(p(t0)) + h(t0) + bias + drift(t) + noise

so h_baro is in the truth ``h`` frame, the constant offset (i) is removed exactly, and what
is left of (ii)-(iii) is a small error that grows with height change from t0 (that is the
physics of a barometric altimeter). ``reference="none"`` reports the raw H(p).
"""

from __future__ import annotations

import numpy as np

from man_sim.core.units import G0
from man_sim.sensors.config import BaroConfig, PitotConfig, VaneConfig
from man_sim.sensors.noise import FirstOrderLag, random_walk
from man_sim.sensors.sampling import Schedule

ISA_T0 = 288.15  # K
ISA_L = 0.0065  # K/m
ISA_P0 = 101325.0  # Pa
ISA_R = 287.05287  # J/(kg K)
ISA_G0 = G0  # m/s^2 (standard gravity)
_EXP = ISA_R * ISA_L / ISA_G0  # ≈ 0.190263


def isa_pressure_altitude(p: np.ndarray) -> np.ndarray:
    """ISA pressure altitude H (m, geopotential) from static pressure p (Pa), troposphere."""
    return (ISA_T0 / ISA_L) * (1.0 - (np.asarray(p, float) / ISA_P0) ** _EXP)


def isa_pressure(h: np.ndarray) -> np.ndarray:
    """ISA static pressure (Pa) at pressure altitude h (m): p0 (1 - L h/T0)^(g0/(R L))."""
    return ISA_P0 * (1.0 - ISA_L * np.asarray(h, float) / ISA_T0) ** (1.0 / _EXP)


class PitotStream:
    """The pitot made as the truth arrives: (1 + sf)·lag_τ(V) + bias + σ w, the lag at the log
    rate ``dt`` carried between blocks, then sampled at ``cfg.rate`` (:meth:`advance`)."""

    def __init__(self, t: np.ndarray, dt: float, cfg: PitotConfig, gen: np.random.Generator):
        self.cfg, self.sch = cfg, Schedule(t, cfg.rate)
        self._w = gen.standard_normal(self.sch.ts.size)
        self._lag, self._lagged, self._k = FirstOrderLag(cfg.tau, dt), np.empty(len(t)), -1

    def advance(self, tas: np.ndarray, k_valid: int):
        """(ts, V_m) of the samples that rows up to ``k_valid`` of ``tas`` (m/s) complete, or
        None."""
        rows = slice(self._k + 1, k_valid + 1)
        self._lagged[rows] = self._lag.push(tas[rows])
        self._k = k_valid
        s = self.sch.due(k_valid)
        if s is None:
            return None
        c = self.cfg
        return self.sch.ts[s], (1.0 + c.scale_factor) * self.sch.at(s, self._lagged) + c.bias + (
            c.sigma * self._w[s]
        )


def pitot(t: np.ndarray, tas: np.ndarray, dt: float, cfg: PitotConfig, gen: np.random.Generator):
    """Airspeed samples (ts, tas_m), m/s: (1 + sf) * lag_tau(tas) + bias + N(0, sigma^2).

    The first-order lag (a pneumatic line / filter, time constant tau s) runs on the truth at
    the log rate ``dt`` (exact ZOH discretisation), then is sampled at ``cfg.rate``
    (:class:`PitotStream` over the whole flight).
    """
    out = PitotStream(t, dt, cfg, gen).advance(np.asarray(tas, float), len(t) - 1)
    return out if out is not None else (np.zeros(0), np.zeros(0))


class VaneStream:
    """The vanes made as the truth arrives: (1 + upwash) angle + misalignment + bias + σ w."""

    def __init__(self, t: np.ndarray, cfg: VaneConfig, gen: np.random.Generator):
        self.cfg, self.sch = cfg, Schedule(t, cfg.rate)
        self._w = gen.standard_normal((self.sch.ts.size, 2))

    def advance(self, alpha: np.ndarray, beta: np.ndarray, k_valid: int):
        """(ts, α_m, β_m) of the samples that rows up to ``k_valid`` complete, or None."""
        s = self.sch.due(k_valid)
        if s is None:
            return None
        out = []
        for k, (x, spec) in enumerate(((alpha, self.cfg.alpha), (beta, self.cfg.beta))):
            off = np.deg2rad(spec.misalignment_deg + spec.bias_deg)
            x = self.sch.at(s, x)
            if spec.upwash != 0.0:
                x = (1.0 + spec.upwash) * x
            out.append(x + off + np.deg2rad(spec.sigma_deg) * self._w[s, k])
        return self.sch.ts[s], out[0], out[1]


def vanes(
    t: np.ndarray, alpha: np.ndarray, beta: np.ndarray, cfg: VaneConfig, gen: np.random.Generator
):
    """Vane samples (ts, alpha_m, beta_m), rad:
    (1 + upwash) angle + misalignment + bias + N(0, sigma^2) (:class:`VaneStream` over the whole
    flight)."""
    a, b = np.asarray(alpha, float), np.asarray(beta, float)
    out = VaneStream(t, cfg, gen).advance(a, b, len(t) - 1)
    return out if out is not None else (np.zeros(0),) * 3


def pitot_calibration(cfg: PitotConfig, gen: np.random.Generator | None) -> PitotConfig:
    """The pitot as built for one run: ``cfg`` with its residual drawn (module
    :class:`~man_sim.sensors.config.PitotConfig`): 2 standard normals from ``gen``, in the order
    bias, scale factor, so that one sigma never changes the other's draw. ``cfg`` itself when it
    draws nothing."""
    if not cfg.has_residual_draws():
        return cfg
    if gen is None:
        raise ValueError("a pitot residual with a sigma > 0 needs a generator")
    w = gen.standard_normal(2)
    return cfg.model_copy(
        update=dict(
            bias=cfg.bias + cfg.bias_sigma * w[0],
            scale_factor=cfg.scale_factor + cfg.scale_sigma * w[1],
            bias_sigma=0.0,
            scale_sigma=0.0,
        )
    )


def vane_calibration(cfg: VaneConfig, gen: np.random.Generator | None) -> VaneConfig:
    """The vanes as built for one run: 4 standard normals from ``gen`` in the order alpha bias,
    alpha upwash, beta bias, beta upwash (:class:`~man_sim.sensors.config.VaneSpec`). ``cfg``
    itself when it draws nothing."""
    if not cfg.has_residual_draws():
        return cfg
    if gen is None:
        raise ValueError("a vane residual with a sigma > 0 needs a generator")
    w = gen.standard_normal(4)
    built = {}
    for i, name in enumerate(("alpha", "beta")):
        spec = getattr(cfg, name)
        built[name] = spec.model_copy(
            update=dict(
                bias_deg=spec.bias_deg + spec.bias_sigma_deg * w[2 * i],
                upwash=spec.upwash + spec.upwash_sigma * w[2 * i + 1],
                bias_sigma_deg=0.0,
                upwash_sigma=0.0,
            )
        )
    return cfg.model_copy(update=built)


def baro_calibration(cfg: BaroConfig, gen: np.random.Generator | None) -> BaroConfig:
    """The static source as built for one run: k = ``static_error`` + σ N(0, 1), one normal from
    ``gen``. ``cfg`` itself when it draws nothing."""
    if not cfg.has_residual_draws():
        return cfg
    if gen is None:
        raise ValueError("a static-error residual with a sigma > 0 needs a generator")
    k = cfg.static_error + cfg.static_error_sigma * float(gen.standard_normal())
    return cfg.model_copy(update=dict(static_error=k, static_error_sigma=0.0))


class BaroStream:
    """The altimeter made as the truth arrives (:func:`baro`): the reference at t0 and the
    drift are made at the start, the pressure altitude per block."""

    def __init__(
        self, t: np.ndarray, p0: float, h0: float, cfg: BaroConfig, gen: np.random.Generator
    ):
        self.cfg, self.sch = cfg, Schedule(t, cfg.rate)
        w = gen.standard_normal((2, self.sch.ts.size))
        drift = random_walk(w[0], cfg.drift_rw, 1.0 / cfg.rate)
        self._drift = drift - drift[0] if len(drift) else drift
        self._noise = cfg.sigma * w[1]
        self._ref = (isa_pressure_altitude(p0), float(h0)) if cfg.reference == "t0" else None

    def advance(self, p_port: np.ndarray, k_valid: int):
        """(ts, h_baro) of the samples that rows up to ``k_valid`` of the port pressure
        ``p_port`` (Pa) complete, or None."""
        s = self.sch.due(k_valid)
        if s is None:
            return None
        hp = isa_pressure_altitude(self.sch.at(s, p_port))
        if self._ref is not None:
            hp = hp - self._ref[0] + self._ref[1]
        return self.sch.ts[s], hp + self.cfg.bias + self._drift[s] + self._noise[s]


def port_pressure(p_static: np.ndarray, cfg: BaroConfig, qbar: np.ndarray | None) -> np.ndarray:
    """The pressure at the static port, Pa: p + k q̄ (k = ``cfg.static_error``)."""
    p_port = np.asarray(p_static, float)
    if cfg.static_error:
        if qbar is None:
            raise ValueError("a static-source position error needs the dynamic pressure")
        p_port = p_port + cfg.static_error * np.asarray(qbar, float)
    return p_port


def baro(
    t: np.ndarray,
    p_static: np.ndarray,
    h: np.ndarray,
    cfg: BaroConfig,
    gen: np.random.Generator,
    qbar: np.ndarray | None = None,
):
    """Barometric height samples (ts, h_baro), m, in the truth ``h`` frame (module docstring).

    drift: random walk of density ``drift_rw`` m/sqrt(s), zero at t0. ``qbar`` (Pa, on ``t``):
    the dynamic pressure, needed when the static source has a position error: the port reads
    p + k q̄ (:class:`~man_sim.sensors.config.BaroConfig`; the altimeter is set at t0 against the
    true p(t0), as on the ground before take-off, so the error is k q̄ all flight).
    :class:`BaroStream` over the whole flight.
    """
    p_static = np.asarray(p_static, float)
    st = BaroStream(t, float(p_static[0]), float(h[0]), cfg, gen)
    out = st.advance(port_pressure(p_static, cfg, qbar), len(t) - 1)
    return out if out is not None else (np.zeros(0), np.zeros(0))
