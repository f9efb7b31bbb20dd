"""Sensor layer: Truth -> SensorLog.

Entry point :func:`synthesize`. IMU grades are data (``grades.yaml``, :mod:`.grades`); the
IMU error model is :mod:`.imu`; air data :mod:`.airdata`; GNSS :mod:`.gps`; magnetometer
:mod:`.mag`. Each sensor draws from its own named stream of the run seed
(:func:`man_sim.core.seeds.rng`): ``imu/gyro``, ``imu/accel``, ``airdata/pitot``,
``airdata/vanes``, ``airdata/baro``, ``gps``, ``mag``, and the per-run calibration residuals
``airdata/pitot/calibration``, ``airdata/vanes/calibration`` and ``mag/calibration`` — so
changing the IMU grade never changes the air-data or GNSS draws, a residual's sigma never changes
the noise, and the same seed gives identical output.
"""

from __future__ import annotations

import numpy as np

from man_sim.core import truth as T
from man_sim.sensors.config import (
    BaroConfig,
    GpsConfig,
    ImuConfig,
    MagConfig,
    PitotConfig,
    SensorConfig,
    VaneConfig,
)
from man_sim.sensors.grades import ImuGrade, load_grades, resolve_grade
from man_sim.sensors.log import SensorLog
from man_sim.sensors.stream import SensorStream

__all__ = [
    "BaroConfig",
    "GpsConfig",
    "ImuConfig",
    "ImuGrade",
    "MagConfig",
    "PitotConfig",
    "SensorConfig",
    "SensorLog",
    "VaneConfig",
    "load_grades",
    "resolve_grade",
    "synthesize",
]


def synthesize(
    truth,
    config: SensorConfig | dict | None = None,
    seed: int | np.random.SeedSequence = 0,
    source: str = "<config>",
    grade: ImuGrade | None = None,
) -> SensorLog:
    """Every sensor stream for one truth flight (:class:`~man_sim.sensors.stream.SensorStream`
    over the whole flight at once).

    Parameters
    ----------
    truth : :class:`man_sim.core.truth.Truth` (log interval ``truth.dt``)
    config : :class:`SensorConfig` or a plain dict (validated; errors name ``source``)
    seed : run seed (int or SeedSequence); each sensor uses its own named child stream
    grade : the IMU grade, already resolved (a study resolves it once per run,
        :mod:`man_sim.study.runspec`); default: ``config.imu.grade`` resolved with
        ``config.imu.grades_file``
    """
    if not isinstance(config, SensorConfig):
        config = SensorConfig.parse(config, source)
    if grade is None:
        grade = resolve_grade(config.imu.grade, source, config.imu.grades_file)
    t = truth.col("t")
    cols = {c: truth.col(c) for c in T.COLUMNS}
    first = {c: cols[c][0] for c in ("lat", "lon", "h", "p_static")}
    stream = SensorStream(t, truth.dt, first, config, seed, grade, source)
    stream.advance(cols, len(t) - 1)
    return stream.log()
