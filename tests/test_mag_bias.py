"""The magnetometer-bias block: observable while GPS is fused, and learned to its true value.

A compass keeps a hard-iron residual after calibration (``sensors.mag.bias_sigma``); a filter
that folds it into R averages a bias as if it were white noise, and its heading follows the
bias. ``mag_bias`` carries it as three states in units of the Earth field (PX4 EKF2 and
ArduPilot EKF3 carry the same body-frame bias)."""

from __future__ import annotations

import numpy as np
import pytest

from man_sim.core.airframe import default_xml, load_airframe
from man_sim.nav import layout as L
from man_sim.nav import registry, tuning
from man_sim.nav.man import run_strapdown
from man_sim.nav.tuning import Expectation, derive
from man_sim.sensors import SensorConfig, resolve_grade, synthesize
from man_sim.study import navigation as nv
from man_sim.study.inputs import nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.pipeline import truth_for


def _phase(mag: dict, seed: int):
    """(truth, sensor config, grade, log, nav inputs) of the first 60 s of racetrack_outage
    (GPS on, one full turn of heading), industrial IMU, with the compass residual ``mag``."""
    key = RunKey("racetrack_outage", 0, "ins", "industrial", 0.0, "calm")
    _, truth, _ = truth_for(key, Settings(duration_s=60.0))
    cfg = SensorConfig.parse({"mag": mag})
    grade = resolve_grade("industrial")
    log = synthesize(truth, cfg, seed=np.random.SeedSequence(seed), grade=grade)
    return truth, cfg, grade, log, nav_inputs(truth, log)


@pytest.fixture(scope="module")
def gps_phase():
    """The GPS phase with a hard-iron residual drawn with σ = 350 nT per axis."""
    return _phase({"bias_sigma": 350.0}, 5)


def _run(arch_name, gps_phase):
    truth, cfg, grade, log, inp = gps_phase
    arch = arch_name if isinstance(arch_name, registry.Architecture) else registry.get(arch_name)
    mn = float(np.linalg.norm(cfg.mag.field_ned))
    tun = derive(
        arch, grade, cfg, Expectation(gps_start=True), 0.01, inp.truth9[0, 0], inp.truth9[0, 2]
    )
    x0 = np.zeros(arch.n)
    x0[: L.NAV] = inp.truth9[0]
    si = nv.inputs_view(inp, inp.mag / mn, gps_start=True)
    res = run_strapdown(si, arch, load_airframe(default_xml()), x0, tun.p0**2, tun)
    return arch, tun, res


def test_the_bias_is_learned_in_the_gps_phase(gps_phase):
    """Its σ falls by more than 5× in one turn and the estimate ends within 3σ of the draw."""
    _, cfg, _, log, _ = gps_phase
    arch, tun, res = _run("mag_learn", gps_phase)
    assert res.status == "ok"
    s = arch.layout().block("mag_bias")
    truth_b = np.asarray(log.meta["mag_calibration"]["bias_nT"]) / np.linalg.norm(cfg.mag.field_ned)
    sigma = np.sqrt(res.P_diag[-1, s])
    assert np.all(sigma < tun.p0[s] / 5)
    assert np.all(np.abs(res.x[-1, s] - truth_b) < 3 * sigma), (res.x[-1, s], truth_b, sigma)
    assert np.abs(truth_b).max() > 5 * sigma.max()  # the draw is far from 0: learning is seen


def test_the_learned_bias_leaves_a_better_heading(gps_phase):
    """With the bias learned, the heading error at the end of the GPS phase is smaller than
    with the bias folded into R (``mag``, ``full``): the filter no longer steers the heading toward the
    biased field."""
    truth, *_ = gps_phase
    yaw_true = np.unwrap(truth.col("yaw"))[-1]

    def yaw_err(name):
        _, _, res = _run(name, gps_phase)
        d = res.x[-1, L.YAW] - yaw_true
        return abs((d + np.pi) % (2 * np.pi) - np.pi)

    # measured: mag 0.155° against mag_learn 0.114°; full 0.0158° against full_learn 0.0149°.
    # (Until stop 25 full was at 0.60°: its calm-air wind walk let heading and wind trade in the
    # GPS phase; told calm, the wind is now a constant and the air data hold the heading.)
    assert yaw_err("mag_learn") < 0.8 * yaw_err("mag")
    assert yaw_err("full_learn") < yaw_err("full")


@pytest.fixture(scope="module")
def declination_phase():
    """The same GPS phase with the told Earth field's declination wrong by a draw of σ = 1°
    (the WMM's own σ at WV23 is 0.37°, the ``calibrated`` world's); seed 8 draws −1.3σ."""
    return _phase({"declination_sigma_deg": 1.0}, 8)


def test_the_declination_error_is_learned_in_the_gps_phase(declination_phase):
    """``mag_declination`` (carried by a filter told of a declination σ that fuses the compass,
    :func:`man_sim.nav.tuning.carried`): its σ falls by more than 3× in one turn of heading (GPS
    holds the heading, the compass sees it turned by δD), and the estimate ends within 3σ of the
    drawn ΔD, which is far from 0."""
    _, cfg, grade, log, inp = declination_phase
    arch = tuning.carried(registry.get("mag"), cfg, Expectation(gps_start=True))
    assert arch.has("mag_declination") and arch.name == "mag"
    assert not tuning.carried(registry.get("mag"), SensorConfig(), Expectation()).has(
        "mag_declination"
    )
    _, tun, res = _run(arch, declination_phase)
    assert res.status == "ok"
    s = arch.layout().block("mag_declination")
    drawn = np.radians(log.meta["mag_field_error"]["declination_deg"])
    sigma = float(np.sqrt(res.P_diag[-1, s][0]))
    assert tun.p0[s][0] == pytest.approx(np.radians(1.0))
    assert sigma < tun.p0[s][0] / 3.0, sigma
    assert abs(res.x[-1, s][0] - drawn) < 3.0 * sigma, (res.x[-1, s], drawn, sigma)
    assert abs(drawn) > 3.0 * sigma
