"""Three-axis magnetometer: the local Earth field resolved in body axes, with the residuals a
compass keeps after its calibration.

    m_b = (I + S) C_n^b m_n + b + k δ_T + N(0, σ² I₃)      (nT)

C_n^b from the truth Euler 3-2-1 angles (Groves 2013 §2.2.2; the frames of
:mod:`man_sim.core.attitude`); m_n the Earth field in NED; b the hard-iron residual (a body-frame
bias: magnetised parts fixed to the airframe); S the soft-iron residual (a 3×3 scale and
cross-coupling: induced magnetisation and the sensor's own scale/misalignment, Gebre-Egziabher et
al. 2006, eq. 3); k the field of the motor current at full throttle, times the throttle δ_T
(0..1, the term ArduPilot's ``COMPASS_MOT`` calibrates). Streams: ``rng(seed, "mag")`` for the
noise, ``rng(seed, "mag", "calibration")`` for a run's residual draw (:func:`calibration`), so
drawing a residual never changes the noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from man_sim.core.attitude import euler_to_dcm_batch
from man_sim.sensors import wmm
from man_sim.sensors.config import MagConfig
from man_sim.sensors.sampling import Schedule, Unwrap


@dataclass(frozen=True)
class MagCalibration:
    """One run's calibration residual of the magnetometer (what the sensor has; a filter is
    told the statistics, never these): ``bias`` b (3,) nT, ``soft_iron`` S (3, 3), and
    ``throttle`` k (3,) nT at full throttle."""

    bias: np.ndarray
    soft_iron: np.ndarray
    throttle: np.ndarray

    def as_dict(self) -> dict:
        """Plain lists, for a log's metadata."""
        return {
            "bias_nT": self.bias.tolist(),
            "soft_iron": self.soft_iron.tolist(),
            "throttle_nT": self.throttle.tolist(),
        }


def calibration(cfg: MagConfig, gen: np.random.Generator | None) -> MagCalibration:
    """The residual of one run: the configured values plus, when ``cfg`` has a ``*_sigma`` > 0,
    a draw from ``gen`` (15 standard normals, always in the order b, S row-major, k, so that
    one σ never changes another term's draw)."""
    b = np.asarray(cfg.bias, float)
    S = np.asarray(cfg.soft_iron, float)
    k = np.asarray(cfg.throttle_interference, float)
    if cfg.has_residual_draws():
        if gen is None:
            raise ValueError("a magnetometer residual with a sigma > 0 needs a generator")
        w = gen.standard_normal(15)
        b = b + cfg.bias_sigma * w[:3]
        S = S + cfg.soft_iron_sigma * w[3:12].reshape(3, 3)
        k = k + cfg.throttle_sigma * w[12:]
    return MagCalibration(b, S, k)


def site_field(cfg: MagConfig, lat_deg: float, lon_deg: float, h_m: float) -> MagConfig:
    """``cfg`` with ``field_ned: "wmm"`` resolved to the WMM field at the site
    (:func:`man_sim.sensors.wmm.field_ned` on ``cfg.epoch``); ``cfg`` itself otherwise."""
    if cfg.field_ned != "wmm":
        return cfg
    return cfg.model_copy(update={"field_ned": wmm.field_ned(lat_deg, lon_deg, h_m, cfg.epoch)})


def field_error(cfg: MagConfig, gen: np.random.Generator | None) -> tuple[float, float]:
    """One run's error (ΔD, ΔI) rad of the model field the filter is told: 2 standard normals
    from ``gen`` times σ_D, σ_I (:class:`~man_sim.sensors.config.MagConfig`); (0, 0) when both σ
    are 0."""
    if cfg.declination_sigma_deg == 0.0 and cfg.inclination_sigma_deg == 0.0:
        return 0.0, 0.0
    if gen is None:
        raise ValueError("a field error with a sigma > 0 needs a generator")
    w = gen.standard_normal(2)
    return (
        float(np.radians(cfg.declination_sigma_deg) * w[0]),
        float(np.radians(cfg.inclination_sigma_deg) * w[1]),
    )


def dcm_nb(roll: np.ndarray, pitch: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """C_n^b (n, 3, 3): NED -> body for Euler 3-2-1 (yaw, pitch, roll), the transpose of
    :func:`man_sim.core.attitude.euler_to_dcm_batch` (C_b^n), laid out C-contiguous."""
    return np.ascontiguousarray(euler_to_dcm_batch(roll, pitch, yaw).swapaxes(-1, -2))


class MagStream:
    """The magnetometer made as the truth arrives (the module's equation): the noise drawn at
    the start, roll and yaw unwrapped across blocks (:class:`~man_sim.sensors.sampling.Unwrap`)
    before they are interpolated, the soft-iron product written out per axis so a block rounds
    as the whole flight does."""

    def __init__(
        self,
        t: np.ndarray,
        cfg: MagConfig,
        gen: np.random.Generator,
        cal: MagCalibration | None = None,
        field_err: tuple[float, float] = (0.0, 0.0),
    ):
        if cfg.field_ned == "wmm":
            raise ValueError(
                "sensors.mag.field_ned: wmm must be resolved at the site first (site_field)"
            )
        self.cfg, self.sch = cfg, Schedule(t, cfg.rate)
        self.cal = cal if cal is not None else calibration(cfg, None)
        m_n = np.asarray(cfg.field_ned, float)
        self._m_n = wmm.rotated(m_n, *field_err) if field_err != (0.0, 0.0) else m_n
        self._w = gen.standard_normal((self.sch.ts.size, 3))
        self._roll, self._yaw = np.empty(len(t)), np.empty(len(t))
        self._unwrap, self._k = (Unwrap(), Unwrap()), -1

    def advance(self, roll, pitch, yaw, throttle, k_valid: int):
        """(ts, m_b (k, 3) nT) of the samples that rows up to ``k_valid`` of the truth Euler
        angles (rad) and ``throttle`` (0..1; may be None without a throttle term) complete, or
        None."""
        rows = slice(self._k + 1, k_valid + 1)
        self._roll[rows] = self._unwrap[0].push(roll[rows])
        self._yaw[rows] = self._unwrap[1].push(yaw[rows])
        self._k = k_valid
        s = self.sch.due(k_valid)
        if s is None:
            return None
        at, cal = self.sch.at, self.cal
        mb = np.einsum(
            "nij,j->ni", dcm_nb(at(s, self._roll), at(s, pitch), at(s, self._yaw)), self._m_n
        )
        if cal.soft_iron.any():
            S = cal.soft_iron
            mb = mb + (mb[:, :1] * S[:, 0] + mb[:, 1:2] * S[:, 1] + mb[:, 2:] * S[:, 2])
        if cal.throttle.any():
            if throttle is None:
                raise ValueError("a magnetometer throttle interference needs the throttle")
            mb = mb + np.outer(at(s, throttle), cal.throttle)
        return self.sch.ts[s], mb + cal.bias + self.cfg.sigma * self._w[s]


def magnetometer(
    t,
    roll,
    pitch,
    yaw,
    cfg: MagConfig,
    gen: np.random.Generator,
    throttle=None,
    cal: MagCalibration | None = None,
    field_err: tuple[float, float] = (0.0, 0.0),
):
    """Samples (ts, m_b (n, 3) nT) of the module's equation. ``throttle`` (0..1, on ``t``) is
    needed when the residual has a throttle term; ``cal`` defaults to the configured values
    (:func:`calibration` without a draw); ``field_err`` (ΔD, ΔI) rad turns the Earth field the
    compass sees away from ``cfg.field_ned`` (:func:`field_error`). :class:`MagStream` over the
    whole flight."""
    st = MagStream(t, cfg, gen, cal, field_err)
    cols = [np.asarray(x, float) for x in (roll, pitch, yaw)]
    thr = None if throttle is None else np.asarray(throttle, float)
    out = st.advance(*cols, thr, len(t) - 1)
    return out if out is not None else (np.zeros(0), np.zeros((0, 3)))
