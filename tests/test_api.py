"""The notebook API (``man_sim.fly`` ...): pandas out, the pipeline's numbers, paths written,
one-line errors. Short sorties (10-20 s)."""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd
import pytest
from scipy.stats import chi2

import man_sim
from man_sim.core.errors import ConfigError
from man_sim.core.truth import COLUMNS, Truth
from man_sim.study import plots
from tests import figtools


def test_lazy_top_level_names():
    import subprocess

    code = (
        "import sys, man_sim; assert 'man_sim.app.api' not in sys.modules; f = man_sim.navigate; "
        "assert 'man_sim.app.api' in sys.modules and f is man_sim.app.api.navigate; "
        "print(sorted(set(man_sim.__all__) - set(dir(man_sim))))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stderr
    with pytest.raises(AttributeError):
        man_sim.no_such_thing  # noqa: B018


def test_fly_returns_truth_and_writes_it(tmp_path):
    truth, path = man_sim.fly("racetrack", seed=1, duration_s=10, wind="calm")
    assert path is None
    assert list(truth.columns) == list(COLUMNS) and len(truth) == 1001
    assert truth.attrs["status"] == "ok" and truth.attrs["run_seed"] == 1
    truth2, path = man_sim.fly("racetrack", seed=1, duration_s=10, wind="calm", out=tmp_path / "f")
    assert path == tmp_path / "f" / "truth.parquet"
    assert Truth.load(path).data.equals(truth) and truth2.equals(truth)
    other, _ = man_sim.fly("racetrack", seed=2, duration_s=10, wind="moderate")
    assert truth.attrs["flight_seed"] != other.attrs["flight_seed"]


def test_sensors_are_the_runs_draws(tmp_path):
    from man_sim.sensors import SensorLog
    from man_sim.study.keys import RunKey, Settings
    from man_sim.study.pipeline import sensors_for
    from man_sim.study.spec import DEFAULT_WORLD

    streams, path = man_sim.synthesize_sensors(
        "racetrack",
        seed=0,
        imu="tactical",
        rate_hz=50,
        duration_s=10,
        wind="calm",
        out=tmp_path / "s",
    )
    assert {"imu", "pitot", "vanes", "baro", "gps"} <= set(streams)
    imu = streams["imu"]
    assert len(imu) == 500 and imu["t"].iloc[-1] == pytest.approx(10.0)
    assert {"dtheta_x", "dv_z", "gyro_y", "accel_x"} <= set(imu.columns)
    log = sensors_for(
        RunKey("racetrack", 0, "ins", "tactical", 0.0, "calm", 50.0, **DEFAULT_WORLD),
        Settings(duration_s=10.0),
    )
    np.testing.assert_array_equal(imu["dv_x"].to_numpy(), log.imu_dv[:, 0])
    assert streams["gps"]["valid"].dtype == bool
    assert path == tmp_path / "s" and SensorLog.load(path).equals(log)


def test_navigate_is_the_pipeline_run(tmp_path):
    from man_sim.study.keys import RunKey, Settings
    from man_sim.study.pipeline import run_one
    from man_sim.study.spec import DEFAULT_WORLD

    nav = man_sim.navigate(
        "racetrack",
        arch="baseline",
        imu="industrial",
        vdm_error=5,
        wind="calm",
        seed=0,
        duration_s=15,
        out=tmp_path / "n",
    )
    ref = run_one(
        RunKey("racetrack", 0, "baseline", "industrial", 5.0, "calm", **DEFAULT_WORLD),
        Settings(duration_s=15.0),
    ).row
    assert isinstance(nav.row, pd.Series) and nav.row["status"] == "ok"
    for m in ("vel_drift", "alt_drift", "hpos_drift", "att_err", "nees"):
        assert nav.row[m] == ref[m]
    assert nav.reference["architecture"] == "ins"
    assert list(nav.metrics.columns) == ["INS alone", "MAN baseline"]
    assert nav.metrics.loc["vel_drift final (m/s)", "MAN baseline"] == pytest.approx(
        ref["vel_drift"], abs=1e-4
    )
    assert set(nav.errors["architecture"]) == {"ins", "baseline"}
    assert {"t", "vel_err", "alt_err", "hpos_err", "att_err", "nees"} <= set(nav.errors.columns)
    s = nav.solution
    assert len(s) == 1501 and {
        "true_h",
        "man_est_h",
        "man_sigma_h",
        "ins_est_h",
        "man_vel_err",
    } <= set(s.columns)
    assert s["man_vel_err"].iloc[-1] == pytest.approx(nav.row["vel_drift"])
    assert set(nav.paths) == {"solution", "metrics", "plot", "nees", "manifest"}
    assert all(p.is_file() for p in nav.paths.values())
    assert pd.read_parquet(nav.paths["solution"]).equals(s)
    # the errors figure draws the solution: MAN, its ±3σ band, INS alone dashed
    fig = nav.figure()
    figtools.assert_errors_figure(fig, s, ins=True, band=True)
    assert fig.get_suptitle() == "racetrack seed 0: industrial IMU, MAN baseline, VDM error 5 %"
    assert figtools.png_size(nav.plot().data) == (13 * 120, 9 * 120)  # that figure, 120 dpi
    assert nav.plot(tmp_path / "e.png").is_file()
    # NEES (nees.png): the filter's NEES series against the 95 % χ²(9)/9 band of one run
    man = nav.errors[nav.errors["architecture"] == "baseline"]
    fig = plots.nees_figure(man, runs=1, dof=9, title="t")
    (ax,) = fig.axes
    line = figtools.lines(ax)["NEES / state"]
    figtools.assert_xy(line, man["t"], man["nees"])
    assert ax.get_yscale() == "log" and ax.get_ylabel() == "NEES / state"
    (band,) = ax.patches
    assert figtools.span(band) == pytest.approx((chi2.ppf(0.025, 9) / 9, chi2.ppf(0.975, 9) / 9))
    assert figtools.legend(ax) == ["NEES / state", "95 % χ² band (1 run)"]
    assert np.isfinite(man["nees"]).all() and man["nees"].iloc[1:].gt(0).all()  # 0 at the start


def test_navigate_filter_alone_and_floor():
    nav = man_sim.navigate("racetrack", arch="floor", wind="calm", duration_s=10, reference=False)
    assert nav.reference is None and nav.row["architecture"] == "floor"
    assert list(nav.metrics.columns) == ["MAN floor"]
    assert "man_est_lat" in nav.solution and not any(c.startswith("ins_") for c in nav.solution)
    assert set(nav.errors["architecture"]) == {"floor"}
    # no covariance: no band; no reference: no INS alone line
    figtools.assert_errors_figure(nav.figure(), nav.solution, ins=False, band=False)
    assert nav.plot().data[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "kwargs,key",
    [
        ({"arch": "ins"}, "arch"),
        ({"arch": "kalman9000"}, "arch"),
        ({"imu": "military"}, "imu"),
        ({"vdm_error": -1}, "vdm_error"),
        ({"wind": "hurricane"}, "wind"),
        ({"rate_hz": 30}, "rate_hz"),
        ({"duration_s": 0}, "duration_s"),
        ({"filter_told": "lies"}, "filter_told"),
    ],
)
def test_bad_arguments_are_one_line_config_errors(kwargs, key):
    with pytest.raises(ConfigError) as e:
        man_sim.navigate("racetrack", **kwargs)
    assert e.value.path == "man_sim.navigate" and e.value.key == key
    assert "\n" not in str(e.value)


def test_unknown_scenario_says_where_it_looked():
    with pytest.raises(
        ConfigError, match=r"no_such_sortie: no such scenario file \(looked as given"
    ):
        man_sim.fly("no_such_sortie")


STUDY = {
    "name": "api_tiny",
    "scenarios": ["racetrack"],
    "seeds": 1,
    "study_seed": 3,
    "duration_s": 10,
    "grid": {
        "architecture": ["ins", "baseline"],
        "imu_grade": ["automotive", "tactical"],
        "wind": ["calm"],
    },
    "outputs": {"tables": ["imu_grade"], "plots": ["drift_vs_time"]},
}


def test_run_study_from_a_dict(tmp_path):
    runs, tables, path = man_sim.run_study(STUDY, jobs=1, out=tmp_path / "st")
    assert path == tmp_path / "st" and (path / "report.md").is_file()
    assert len(runs) == 4 and (runs["status"] == "ok").all()
    assert set(runs["architecture"]) == {"ins", "baseline"}
    t = tables["imu_grade_vel_drift"]
    assert {"imu_grade", "architecture", "mean", "std", "n"} <= set(t.columns) and len(t) == 4
    assert (path / "study.yaml").is_file() and (
        path / "tables" / "imu_grade_vel_drift.md"
    ).is_file()
    # the same study as a file gives the same numbers
    f = tmp_path / "api_tiny.yaml"
    f.write_text((path / "study.yaml").read_text())
    runs2, _, path2 = man_sim.run_study(f, jobs=1, out=tmp_path / "st2")
    cols = ["run_id", "vel_drift", "alt_drift"]
    pd.testing.assert_frame_equal(
        runs[cols].sort_values("run_id").reset_index(drop=True),
        runs2[cols].sort_values("run_id").reset_index(drop=True),
    )


def test_run_study_bad_dict_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    bad = {**STUDY, "grid": {**STUDY["grid"], "imu_grade": ["military"]}}
    with pytest.raises(ConfigError) as e:
        man_sim.run_study(bad, jobs=1)
    assert e.value.path == "man_sim.run_study(<dict>)" and e.value.key == "grid.imu_grade.0"
    with pytest.raises(ConfigError, match="bogus: unknown key"):
        man_sim.run_study({**STUDY, "bogus": 1}, jobs=1)
    assert list(tmp_path.iterdir()) == []
