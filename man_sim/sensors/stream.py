"""Every sensor of one run, synthesised as the truth arrives: :class:`SensorStream`.

The stream is built at the start of the flight from what is known then (the planned truth
grid, the first truth row, the configuration, the run seed): every random draw of the run is
made there, in the order and amount of the whole-flight synthesis, and each sensor's
truth-independent errors (biases, drifts, noise) with it. :meth:`SensorStream.advance` then
makes the samples that the truth rows so far complete, reading only the rows around each
sample. :func:`man_sim.sensors.synthesize` is one ``advance`` over the whole flight, so a
flight synthesised block by block, as it is flown, gives its SensorLog bit for bit
(``tests/test_sensor_stream.py``).

Truth columns are passed as a mapping ``cols[name] -> array`` over the planned grid, valid up to
the row given to :meth:`~SensorStream.advance` (the rows after it are never read).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from man_sim.core import lever
from man_sim.core import truth as T
from man_sim.core.seeds import rng
from man_sim.sensors.airdata import (
    BaroStream,
    PitotStream,
    VaneStream,
    baro_calibration,
    pitot_calibration,
    port_pressure,
    vane_calibration,
)
from man_sim.sensors.config import SensorConfig
from man_sim.sensors.gps import GpsStream, antenna_rows
from man_sim.sensors.grades import ImuGrade
from man_sim.sensors.imu import ImuStream
from man_sim.sensors.log import SensorLog
from man_sim.sensors.mag import MagStream, calibration, field_error, site_field

#: The SensorLog fields each sensor fills, in the order its samples come.
_FIELDS = {
    "imu": ("imu_t", "imu_dtheta", "imu_dv"),
    "pitot": ("pitot_t", "pitot_tas"),
    "vanes": ("vane_t", "vane_alpha", "vane_beta"),
    "baro": ("baro_t", "baro_h"),
    "gps": tuple(f"gps_{k}" for k in ("t", "lat", "lon", "h", "vn", "ve", "vd", "valid")),
    "mag": ("mag_t", "mag_b"),
}


def built_arm(nominal, sigma: float, seed, *stream: str) -> np.ndarray:
    """A lever arm as built for one run, m: ``nominal`` + σ N(0, I3), the 3 normals from the
    run's stream ``stream`` (drawn only when σ > 0, so the other streams never move)."""
    r = lever.arm(nominal).copy()
    if sigma > 0:
        r += sigma * rng(seed, *stream).standard_normal(3)
    return r


class SensorStream:
    """The sensors of one run over the planned truth grid ``t`` (s, log interval ``dt``).

    Parameters
    ----------
    t : the truth grid of the whole flight (``Truth`` column ``t``, or the planned one)
    first : the first truth row, a mapping with at least ``lat``, ``lon``, ``h``, ``p_static``
    config : the :class:`SensorConfig` as built (validated)
    seed : run seed; each sensor draws from its own named child stream
    grade : the IMU grade, resolved
    """

    def __init__(
        self,
        t: np.ndarray,
        dt: float,
        first: Mapping[str, float],
        config: SensorConfig,
        seed: int | np.random.SeedSequence,
        grade: ImuGrade,
        source: str = "<config>",
    ):
        self.t, self.dt, self.config = np.asarray(t, float), dt, config
        n = len(self.t)
        cal: dict = {}
        self._k = -1  # the last truth row consumed
        self.imu_arm = built_arm(
            config.imu.lever_arm, config.imu.lever_arm_sigma, seed, "imu", "lever_arm"
        )
        if self.imu_arm.any():  # the accelerometers away from the CG (man_sim.core.lever)
            cal["imu_lever_arm_m"] = self.imu_arm.tolist()
        self._dv = np.empty((n, 3))  # Δv at the accelerometers, log rows
        self._dth = np.empty((n, 3))
        self.imu = ImuStream(self.t, dt, grade, seed, config.imu.rate, source)
        self.pitot = self.vanes = self.baro = self.gps = self.mag = None
        if config.pitot.enabled:
            pit = pitot_calibration(config.pitot, rng(seed, "airdata", "pitot", "calibration"))
            if pit is not config.pitot:
                cal["pitot_calibration"] = {"bias_mps": pit.bias, "scale": pit.scale_factor}
            self.pitot = PitotStream(self.t, dt, pit, rng(seed, "airdata", "pitot"))
        if config.vanes.enabled:
            van = vane_calibration(config.vanes, rng(seed, "airdata", "vanes", "calibration"))
            if van is not config.vanes:
                cal["vane_calibration"] = {
                    f"{a}_{k}": getattr(getattr(van, a), f)
                    for a in ("alpha", "beta")
                    for k, f in (("bias_deg", "bias_deg"), ("upwash", "upwash"))
                }
            self.vane_arm = built_arm(
                van.position, van.position_sigma, seed, "airdata", "vanes", "position"
            )
            if self.vane_arm.any():  # the vanes on a boom see the flow of v_air + ω × r
                cal["vane_position_m"] = self.vane_arm.tolist()
            self._flow = np.empty((2, n))
            self.vanes = VaneStream(self.t, van, rng(seed, "airdata", "vanes"))
        if config.baro.enabled:
            self._bar = bar = baro_calibration(
                config.baro, rng(seed, "airdata", "baro", "calibration")
            )
            if bar is not config.baro:
                cal["baro_static_error"] = bar.static_error
            self._p_port = np.empty(n)
            p0, h0 = float(first["p_static"]), float(first["h"])
            self.baro = BaroStream(self.t, p0, h0, bar, rng(seed, "airdata", "baro"))
        if config.gps.enabled:
            self.ant = built_arm(
                config.gps.antenna, config.gps.antenna_sigma, seed, "gps", "antenna"
            )
            if self.ant.any():  # the antenna away from the CG: p + C_b^n r, v + C_b^n (ω × r)
                cal["gps_antenna_m"] = self.ant.tolist()
                self._ant_track = np.empty((6, n))
            self.gps = GpsStream(self.t, config.gps, rng(seed, "gps"))
        mag_cal = None
        if config.mag.enabled:
            mcfg = site_field(
                config.mag, math.degrees(first["lat"]), math.degrees(first["lon"]), first["h"]
            )
            mag_cal = calibration(mcfg, rng(seed, "mag", "calibration"))
            ferr = field_error(mcfg, rng(seed, "mag", "wmm"))
            if ferr != (0.0, 0.0):
                cal["mag_field_error"] = {
                    "declination_deg": math.degrees(ferr[0]),
                    "inclination_deg": math.degrees(ferr[1]),
                }
            self.mag = MagStream(self.t, mcfg, rng(seed, "mag"), mag_cal, ferr)
        self.meta = {
            "imu_grade": grade.name,
            "imu_dt": self.imu.dt,
            "seed": seed if isinstance(seed, int) else str(seed),
            "truth_dt": dt,
            "config": config.model_dump(mode="json"),
            "grade": grade.model_dump(mode="json"),
        }
        if mag_cal is not None and config.mag.has_residual_draws():
            self.meta["mag_calibration"] = mag_cal.as_dict()  # for analysis, never a filter
        self.meta.update(cal)
        self._chunks: dict[str, list] = {k: [] for k in _FIELDS}

    def advance(self, cols: Mapping[str, np.ndarray], k_valid: int) -> dict[str, tuple]:
        """Make every sample that truth rows 0..``k_valid`` of ``cols`` complete. Returns the new
        samples per sensor (``imu``: (t, Δθ, Δv); ``pitot``: (t, V); ``vanes``: (t, α, β);
        ``baro``: (t, h); ``gps``: the :class:`~man_sim.sensors.gps.GpsStream` dict; ``mag``:
        (t, m_b)), only the sensors that have new samples."""
        if k_valid <= self._k:
            return {}
        if k_valid >= len(self.t):
            raise ValueError(f"truth row {k_valid} is past the planned {len(self.t)} rows")
        r0 = self._k + 1
        rows = slice(r0, k_valid + 1)
        # the rows from one before the first new one (rates differenced at the IMU's arm)
        wrows = slice(max(r0 - 1, 0), k_valid + 1)
        self._dth[rows] = np.column_stack([cols[c][rows] for c in ("dthx", "dthy", "dthz")])
        dv = np.column_stack([cols[c][rows] for c in ("dvx", "dvy", "dvz")])
        if self.imu_arm.any():
            w = np.column_stack([cols[c][wrows] for c in T.INERTIAL_RATES])
            off = lever.dv_offset(w, self.dt, self.imu_arm)
            dv = dv + (off if r0 == 0 else off[1:])
        self._dv[rows] = dv
        new = {"imu": self.imu.advance(self._dth, self._dv, k_valid)}
        if self.pitot is not None:
            new["pitot"] = self.pitot.advance(cols["tas"], k_valid)
        if self.vanes is not None:
            alpha, beta = cols["alpha"][rows], cols["beta"][rows]
            if self.vane_arm.any():
                w = np.column_stack([cols[c][rows] for c in T.EARTH_RATES])
                _, alpha, beta = lever.flow_at(cols["tas"][rows], alpha, beta, w, self.vane_arm)
            self._flow[0, rows], self._flow[1, rows] = alpha, beta
            new["vanes"] = self.vanes.advance(self._flow[0], self._flow[1], k_valid)
        if self.baro is not None:
            qbar = None
            if self._bar.static_error:
                qbar = 0.5 * cols["rho"][rows] * cols["tas"][rows] ** 2
            self._p_port[rows] = port_pressure(cols["p_static"][rows], self._bar, qbar)
            new["baro"] = self.baro.advance(self._p_port, k_valid)
        if self.gps is not None:
            pos = [cols[c] for c in T.POSITION]
            vel = [cols[c] for c in T.VELOCITY]
            if self.ant.any():
                p, v = antenna_rows(
                    np.column_stack([cols[c][rows] for c in T.ATTITUDE]),
                    np.column_stack([cols[c][rows] for c in T.EARTH_RATES]),
                    [x[rows] for x in pos],
                    [x[rows] for x in vel],
                    self.ant,
                )
                for i, x in enumerate(p + v):
                    self._ant_track[i, rows] = x
                pos, vel = list(self._ant_track[:3]), list(self._ant_track[3:])
            new["gps"] = self.gps.advance(pos, vel, k_valid)
        if self.mag is not None:
            new["mag"] = self.mag.advance(
                cols["roll"], cols["pitch"], cols["yaw"], cols.get("throttle"), k_valid
            )
        self._k = k_valid
        new = {k: v for k, v in new.items() if v is not None}
        for k, v in new.items():
            self._chunks[k].append(
                tuple(v[f.removeprefix("gps_")] for f in _FIELDS["gps"]) if k == "gps" else v
            )
        return new

    def log(self) -> SensorLog:
        """The SensorLog of every sample made so far."""
        out = SensorLog(meta=dict(self.meta))
        for sensor, names in _FIELDS.items():
            chunks = self._chunks[sensor]
            if not chunks:  # disabled, or no sample yet: the SensorLog's empty default
                continue
            for i, name in enumerate(names):
                parts = [c[i] for c in chunks]
                setattr(out, name, parts[0].copy() if len(parts) == 1 else np.concatenate(parts))
        out.imu_gyro = out.imu_dtheta / self.imu.dt
        out.imu_accel = out.imu_dv / self.imu.dt
        return out
