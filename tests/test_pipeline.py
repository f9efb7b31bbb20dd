"""One run end to end through the sensor layer (the sweep's unit of work): physics checks."""

from __future__ import annotations

import numpy as np
import pytest

from man_sim.study.keys import RunKey, Settings
from man_sim.study.pipeline import run_one


def test_ideal_imu_chain_manoeuvres():
    """Truth → sensors (ideal grade) → INS alone over the 300 s manoeuvring sortie: the issue's
    bounds (< 5 m horizontal, < 2 m altitude, < 0.1 m/s, < 0.1°)."""
    r = run_one(RunKey("manoeuvres", 0, "ins", "ideal", wind="calm"), Settings()).row
    print({k: r[k] for k in ("hpos_drift_max", "alt_drift_max", "vel_drift_max", "att_err_max")})
    assert r["status"] == "ok" and r["t_end"] == pytest.approx(300.0)
    assert r["hpos_drift_max"] < 5.0 and r["alt_drift_max"] < 2.0
    assert r["vel_drift_max"] < 0.1 and r["att_err_max"] < 0.1


def test_ideal_imu_exact_vdm_thesis_filter_lags():
    """Ideal IMU, exact VDM, exact start: the thesis-formulation filter stays near the truth.
    Not at zero: the thesis' INS integrates the filter's random-walk *rate states* (eq. 2.35),
    one gyro sample behind, so attitude lags in the roll-ins (measured max 1.9°, final ~0.1°;
    velocity max 0.64 m/s at the autopilot's first aileron step, final 0.13 m/s). The
    strapdown formulation has no such lag (``tests/test_strapdown.py``)."""
    r = run_one(
        RunKey("racetrack", 0, "thesis_airspeed_altimeter", "ideal", 0.0, "calm"),
        Settings(duration_s=60),
    ).row
    print(
        {
            k: round(r[k], 3)
            for k in ("vel_drift", "vel_drift_max", "alt_drift_max", "att_err", "att_err_max")
        }
    )
    assert r["status"] == "ok"
    assert r["vel_drift"] < 0.2 and r["vel_drift_max"] < 1.0
    assert r["alt_drift_max"] < 1.0 and r["att_err"] < 0.5 and r["att_err_max"] < 2.5


def test_gps_outage_starts_from_gps_ins():
    """With ``gps.outage_start_s`` the filters start from the 15-state GPS/INS solution at the
    outage and are evaluated from there; INS alone from it beats INS alone from the truth at
    t = 0 with raw increments by far."""
    st = Settings(duration_s=120)
    r = run_one(RunKey("racetrack_outage", 0, "ins", "industrial", wind="calm"), st).row
    assert r["status"] == "ok" and r["start"] == "gps/ins" and r["t_start"] == pytest.approx(60.0)
    assert r["hpos_drift"] < 100.0 and r["vel_drift"] < 2.0
    raw = run_one(
        RunKey("racetrack", 0, "ins", "industrial", wind="calm"), Settings(duration_s=120)
    ).row
    assert raw["start"] == "truth" and raw["hpos_drift"] > 5 * r["hpos_drift"]
    for arch in ("thesis_baseline", "baseline", "full"):
        m = run_one(RunKey("racetrack_outage", 0, arch, "industrial", 0.0, "calm"), st).row
        assert m["status"] == "ok" and m["start"] == "gps/ins" and np.isfinite(m["vel_drift"])
        assert m["t_start"] == pytest.approx(60.0)


def test_the_strapdown_filters_see_gps_only_before_an_outage(monkeypatch):
    """The scenario contract (:class:`man_sim.flight.scenario.Gps`): a sortie without an
    outage is GPS-denied from t = 0 for the MAN filter, as for INS alone and the thesis
    filters. The strapdown filters then fuse the force rows and no GPS sample at all; with an
    outage, GPS samples before it and none after. (They used to fuse the no-outage sortie's GPS
    throughout, which made those runs GPS/INS: 0.12 m/s after 300 s with a consumer IMU.)"""
    from man_sim.nav import layout as L
    from man_sim.study import navigation as nv

    got = {}
    run0 = nv.StrapdownProblem.run

    def run(self):
        got["r"] = run0(self)
        return got["r"]

    monkeypatch.setattr(nv.StrapdownProblem, "run", run)
    gps = slice(L.M_GPS, L.M_GPS + 6)
    key = RunKey("racetrack", 0, "baseline", "industrial", 0.0, "calm")
    assert run_one(key, Settings(duration_s=20.0)).row["status"] == "ok"
    inn = got["r"].innov
    assert np.isfinite(inn[1:, L.M_FORCE]).mean() > 0.9
    assert not np.isfinite(inn[:, gps]).any()
    key = RunKey("racetrack_outage", 0, "baseline", "industrial", 0.0, "calm")
    assert run_one(key, Settings(duration_s=80.0)).row["status"] == "ok"
    r = got["r"]
    used = np.isfinite(r.innov[:, L.M_GPS])
    assert used[r.t < 60.0].sum() >= 250 and not used[r.t >= 60.0 + 1e-6].any()


@pytest.mark.slow
def test_drift_grows_with_vdm_error():
    """Tactical IMU, calm air, 3 seeds: the mean 300 s velocity and altitude drift grow with
    the VDM coefficient error 0 → 5 → 10 → 20 % (random signs). Measured means (m/s):
    thesis_baseline 1.62, 2.35, 4.93, 9.56; thesis_airspeed_altimeter 1.65, 2.69, 5.49, 12.8."""
    st = Settings()
    for arch in ("thesis_baseline", "thesis_airspeed_altimeter"):
        vel, alt = [], []
        for e in (0.0, 5.0, 10.0, 20.0):
            rows = [
                run_one(RunKey("racetrack", s, arch, "tactical", e, "calm"), st).row
                for s in range(3)
            ]
            assert all(r["status"] == "ok" for r in rows)
            vel.append(np.mean([r["vel_drift"] for r in rows]))
            alt.append(np.mean([r["alt_drift"] for r in rows]))
        print(arch, np.round(vel, 3), np.round(alt, 3))
        assert np.all(np.diff(vel) > 0), (arch, vel)
        assert np.all(np.diff(alt) > 0), (arch, alt)


@pytest.mark.slow
def test_headline_consumer_grade_sensor_layer():
    """The thesis' headline with the sensor layer's consumer grade (MPU-6050 class, 1 °/s
    residual gyro bias): MAN baseline drifts far less than INS alone on every seed, and the
    altimeter holds the altitude within metres while baseline and INS alone drift by hundreds.
    Measured (study seed 0, seeds 0-2): INS 216/300/627 m/s; baseline 24/42/42 m/s;
    airspeed_altimeter alt 12.8/4.6/7.9 m against baseline 610/96/475 m."""
    st = Settings()
    for s in range(3):
        ins = run_one(RunKey("racetrack", s, "ins", "consumer", wind="calm"), st).row
        base = run_one(RunKey("racetrack", s, "thesis_baseline", "consumer", 0.0, "calm"), st).row
        both = run_one(
            RunKey("racetrack", s, "thesis_airspeed_altimeter", "consumer", 0.0, "calm"), st
        ).row
        assert base["vel_drift"] < 0.5 * ins["vel_drift"]
        assert both["alt_drift"] < 20.0 and both["alt_drift"] < 0.2 * base["alt_drift"]
