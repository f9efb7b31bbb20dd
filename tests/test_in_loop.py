"""A filter in the flight loop (issue 22): made online from the truth as it is flown, it is the
batch pipeline's filter over the same truth, bit for bit; flying on it moves the aircraft."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from man_sim.flight.sortie import fly
from man_sim.nav import registry
from man_sim.sensors import synthesize
from man_sim.study.in_loop import InLoop
from man_sim.study.inputs import nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.navigation import navigate, start_for, strapdown_problem
from man_sim.study.runspec import resolve, sensor_seed


class OnTruth(InLoop):
    """The filter in the loop, but the guidance flies on the truth (``guidance: truth``)."""

    def nav(self, cols, k):
        super().nav(cols, k)
        return None


def _spec(arch, grade, aiding, scenario="racetrack_outage", duration=75.0):
    key = RunKey(
        scenario=scenario,
        seed=1,
        architecture=registry.get(arch),
        imu_grade=grade,
        aiding=aiding,
        wind="moderate",
    )
    return resolve(key, Settings(duration_s=duration))


def _batch(spec, truth):
    log = synthesize(truth, spec.sensors, sensor_seed(spec), grade=spec.grade)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    return log, strapdown_problem(spec, inp, start_for(spec, inp, log)).run()


@pytest.mark.parametrize(
    ("arch", "grade", "aiding"),
    [("full", "industrial", "calibrated"), ("airdata_ekf", "tactical", "uncalibrated")],
)
def test_the_filter_in_the_loop_is_the_batch_filter_bit_for_bit(arch, grade, aiding):
    spec = _spec(arch, grade, aiding)
    nav = OnTruth(spec)
    truth = fly(spec.scenario, spec.flight_seed, spec.scenario.aircraft_xml(), navigator=nav)
    log, res = _batch(spec, truth)
    assert nav.sensors.log().equals(log)
    online = nav.filter.result()
    assert online.status == res.status == "ok"
    assert np.array_equal(online.x, res.x)
    assert np.array_equal(online.P_diag, res.P_diag)


@pytest.mark.parametrize("arch", ["ins", "thesis_airspeed"])
def test_ins_alone_and_the_thesis_formulation_in_the_loop_are_their_batch_runs(arch):
    """They start at the outage from the GPS/INS solution over the steps flown so far."""
    spec = _spec(arch, "industrial", "calibrated")
    nav = OnTruth(spec)
    truth = fly(spec.scenario, spec.flight_seed, spec.scenario.aircraft_xml(), navigator=nav)
    log = synthesize(truth, spec.sensors, sensor_seed(spec), grade=spec.grade)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    out = navigate(spec, inp, start_for(spec, inp, log))
    f = nav.filter
    online = f.states() if arch == "ins" else f.result().x[:, :9]
    assert len(online) == len(out.est) > 1000
    assert np.array_equal(online, out.est)


def test_flying_on_the_estimate_moves_the_aircraft_and_the_filter_follows_it():
    spec = _spec("full", "industrial", "calibrated")
    xml = spec.scenario.aircraft_xml()
    nav = InLoop(spec)
    truth = fly(spec.scenario, spec.flight_seed, xml, navigator=nav)
    on_truth = fly(spec.scenario, spec.flight_seed, xml)
    assert truth.meta["status"] == "ok"
    d = np.hypot(*(truth.col(c) - on_truth.col(c) for c in ("lat", "lon")))
    assert d.max() > 0  # the guidance read the estimate, not the truth
    _, res = _batch(spec, truth)  # the batch filter over the truth that was flown
    assert np.array_equal(nav.filter.result().x, res.x)


def test_the_floor_cannot_fly():
    spec = _spec("full", "industrial", "ideal")
    floor = dataclasses.replace(
        spec, key=dataclasses.replace(spec.key, architecture=registry.get("floor"))
    )
    with pytest.raises(ValueError, match="guidance.arch"):
        InLoop(floor)


@pytest.mark.parametrize(
    ("guidance", "message"),
    [
        ("{source: compass}", "guidance.source: Input should be 'truth' or 'nav'"),
        ("{source: nav, arch: kalman}", "guidance.arch: 'kalman' cannot fly the aircraft"),
    ],
)
def test_bad_guidance_is_a_one_line_error(tmp_path, monkeypatch, capsys, guidance, message):
    from man_sim.core.paths import PKG
    from studies.sweep import cli as sweep_main

    text = (PKG.parent / "scenarios" / "rtl_denied.yaml").read_text()
    (tmp_path / "scenarios").mkdir()
    bad = text.replace("guidance: {source: nav}", f"guidance: {guidance}")
    (tmp_path / "scenarios" / "rtl_bad.yaml").write_text(
        bad.replace("name: rtl_denied", "name: rtl_bad")
    )
    study = tmp_path / "bad.yaml"
    study.write_text("name: bad\nscenarios: [rtl_bad]\ngrid:\n  architecture: [full]\n")
    monkeypatch.setenv("MAN_SIM_PATH", str(tmp_path))
    assert sweep_main([str(study), "--dry-run"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and "scenarios.0" in err[0]
