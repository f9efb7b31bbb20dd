"""Sensors made as the truth arrives (issue 22, point 2): block by block, each block seeing only
the truth rows flown so far, they give the whole-flight SensorLog bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from man_sim.core import truth as T
from man_sim.sensors import SensorConfig, resolve_grade, synthesize
from man_sim.sensors.aiding import preset
from man_sim.sensors.stream import SensorStream

from .conftest import flown


def _config(aiding: str, grade: str, rate: float | None) -> SensorConfig:
    raw = preset(aiding)
    raw.setdefault("imu", {}).update(grade=grade, rate=rate)
    return SensorConfig.parse(raw, "<test>")


def _online(truth, config, seed, blocks):
    """The SensorLog made in blocks of rows; rows not flown yet are NaN in what the stream
    sees, so a sample that read ahead would be NaN or differ."""
    t = truth.col("t")
    full = {c: truth.col(c) for c in T.COLUMNS}
    seen = {c: np.full_like(v, np.nan) for c, v in full.items()}
    first = {c: full[c][0] for c in ("lat", "lon", "h", "p_static")}
    grade = resolve_grade(config.imu.grade, "<test>")
    st = SensorStream(t, truth.dt, first, config, seed, grade)
    k = -1
    for b in blocks:
        k1 = min(k + b, len(t) - 1)
        for c in seen:
            seen[c][k + 1 : k1 + 1] = full[c][k + 1 : k1 + 1]
        st.advance(seen, k1)
        k = k1
        if k == len(t) - 1:
            break
    return st.log()


@pytest.mark.parametrize(
    ("aiding", "grade", "rate", "blocks"),
    [
        ("calibrated", "consumer", None, [5]),  # the guidance interval at 100 Hz / 20 Hz
        ("calibrated", "industrial", 50.0, [1]),  # row by row, IMU at half the log rate
        ("uncalibrated", "tactical", None, [1, 7, 3, 250, 2, 11]),  # ragged
        ("ideal", "consumer", 25.0, [3]),
    ],
)
def test_block_by_block_is_the_whole_flight_bit_for_bit(aiding, grade, rate, blocks):
    truth = flown("racetrack", 0, wind="moderate", duration=40.0)
    config = _config(aiding, grade, rate)
    batch = synthesize(truth, config, seed=11)
    online = _online(truth, config, 11, blocks * 10_000)
    assert len(batch.imu_t) > 100 and len(batch.gps_t) > 10 and batch.mag_t is not None
    assert online.equals(batch)
    assert online.meta == batch.meta


def test_a_stream_refuses_rows_past_its_grid():
    truth = flown("racetrack", 0, duration=5.0)
    t = truth.col("t")
    config = _config("ideal", "industrial", None)
    first = {c: truth.col(c)[0] for c in ("lat", "lon", "h", "p_static")}
    st = SensorStream(t, truth.dt, first, config, 0, resolve_grade("industrial", "<test>"))
    with pytest.raises(ValueError, match="past the planned"):
        st.advance({c: truth.col(c) for c in T.COLUMNS}, len(t))
