"""The online strapdown filter (:mod:`man_sim.nav.online`) against the batch run: fed the batch
run's samples one at a time, it gives the batch run's states, variances, innovations and
navigation covariance bit for bit (issue 22, point 1)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav.online import OnlineStrapdown, sample_at
from man_sim.study import navigation as nv
from man_sim.study.keys import RunKey, Settings
from tests.conftest import strapdown_setup

#: Steps stepped online: 70 s at 100 Hz, across the GPS loss of racetrack_outage at 60 s.
STEPS = 7000
#: The sorties flown 75 s: the batch run is the whole of it.
SHORT = Settings(duration_s=75.0)


def _online_against_batch(key: RunKey, steps: int = STEPS):
    spec, _, inp, start = strapdown_setup(key, SHORT)
    prob = nv.strapdown_problem(spec, inp, start)
    batch = prob.run()
    si = prob.inputs
    f = prob.online()
    n = min(steps, len(si.t))
    for k in range(1, n):
        est = f.step(sample_at(si, k))
        assert est.t == si.t[k]
    return batch, f.result(), est, n


def _assert_same(batch, online, n):
    for name in ("x", "P_diag", "innov"):
        a, b = getattr(online, name), getattr(batch, name)[:n]
        assert np.array_equal(a, b, equal_nan=True), (name, np.nanmax(np.abs(a - b)))
    assert np.array_equal(online.P9, batch.P9[: len(online.P9)], equal_nan=True)
    assert online.status == batch.status == "ok"
    assert np.array_equal(online.t, batch.t[:n])


@pytest.mark.parametrize("arch, grade", [("full", "industrial"), ("airdata_ekf", "tactical")])
def test_online_equals_batch_bit_for_bit(arch, grade):
    """The default world (calibrated + nonlinear, moderate wind), through the GPS loss."""
    key = RunKey(
        "racetrack_outage", 0, arch, grade, 0.0, "moderate", aiding="calibrated", truth="nonlinear"
    )
    batch, online, est, n = _online_against_batch(key)
    _assert_same(batch, online, n)
    # the estimate of the last step is the batch run's row, NED
    assert np.array_equal(est.x, batch.x[n - 1]) and np.array_equal(est.p_diag, batch.P_diag[n - 1])


def test_a_block_of_steps_is_the_steps_one_by_one():
    """``OnlineStrapdown.steps`` (a guidance interval's samples in one kernel call, as the filter
    in the flight loop takes them) gives the batch run bit for bit, in ragged blocks."""
    key = RunKey(
        "racetrack_outage",
        0,
        "full",
        "industrial",
        0.0,
        "moderate",
        aiding="calibrated",
        truth="nonlinear",
    )
    spec, _, inp, start = strapdown_setup(key, SHORT)
    prob = nv.strapdown_problem(spec, inp, start)
    batch, si, f = prob.run(), prob.inputs, prob.online()
    k, sizes = 1, [5, 1, 7, 3, 250, 2]
    while k < STEPS:
        b = min(sizes[k % len(sizes)], STEPS - k)
        est = f.steps([sample_at(si, j) for j in range(k, k + b)])
        k += b
        assert est.t == si.t[k - 1]
    _assert_same(batch, f.result(), STEPS)
    with pytest.raises(ValueError, match="at least one"):
        f.steps([])


def test_online_steps_refuse_bad_samples():
    """A sample out of time order, and a step past the capacity, are errors naming the step."""
    key = RunKey("racetrack_outage", 0, "baseline", "industrial", 0.0, "calm")
    spec, _, inp, start = strapdown_setup(key, Settings())
    prob = nv.strapdown_problem(spec, inp, start)
    si = prob.inputs
    f = OnlineStrapdown(
        prob.arch, prob.airframe, prob.x0, prob.P0, prob.tuning, sample_at(si, 0), 3
    )
    f.step(sample_at(si, 1))
    with pytest.raises(ValueError, match="not after the last one"):
        f.step(sample_at(si, 1))
    f.step(sample_at(si, 2))
    with pytest.raises(ValueError, match="capacity of 3 steps"):
        f.step(sample_at(si, 3))
    with pytest.raises(ValueError, match="capacity"):
        OnlineStrapdown(
            prob.arch, prob.airframe, prob.x0, prob.P0, prob.tuning, sample_at(si, 0), 1
        )
    # an aiding sample may be absent: None is "no sample this step"
    g = OnlineStrapdown(
        prob.arch, prob.airframe, prob.x0, prob.P0, prob.tuning, sample_at(si, 0), 4
    )
    est = g.step(dataclasses.replace(sample_at(si, 1), tas=None, alpha=None, beta=None, h=None))
    assert est.status == "ok" and np.isfinite(est.x).all()


def _online_against_navigate(key: RunKey, steps: int, settings: Settings | None = None):
    """The run's filter online (:func:`man_sim.study.navigation.online_for`) against
    :func:`man_sim.study.navigation.navigate`, from the outage step (what the run row reduces)."""
    spec, _, inp, start = strapdown_setup(key, settings or Settings())
    batch = nv.navigate(spec, inp, start)
    f, first = nv.online_for(spec, inp, start)
    si = nv.strapdown_inputs(spec, inp, start)
    k0 = start.k0
    ks, est = [], []
    for k in range(first + 1, min(k0 + steps, len(si.t))):
        e = f.step(sample_at(si, k))
        assert e.status == "ok", e.message
        if k >= k0:  # navigate's row k − k0 (its row 0 is step k0)
            ks.append(k - k0)
            est.append(e)
    n = len(est)
    x = np.array([e.x[: L.NAV] for e in est])
    assert np.array_equal(x, batch.est[ks]), (
        key.architecture.name,
        np.nanmax(np.abs(x - batch.est[ks])),
    )
    if batch.p_diag is not None:
        p = np.array([e.p_diag for e in est])
        assert np.array_equal(p, batch.p_diag[ks]), key.architecture.name
    return n


@pytest.mark.parametrize("arch", ["ins", "thesis_baseline", "thesis_airspeed_altimeter"])
def test_ins_and_the_thesis_formulation_online_equal_their_batch_runs(arch):
    """INS alone and the thesis UKF, stepped from the GPS/INS solution at the outage, give
    the rows the sweep reduces, bit for bit (calibrated + nonlinear, moderate wind)."""
    key = RunKey(
        "racetrack_outage",
        0,
        arch,
        "industrial",
        0.1,
        "moderate",
        aiding="calibrated",
        truth="nonlinear",
    )
    assert _online_against_navigate(key, 1500, SHORT) > 1000


@pytest.mark.slow
@pytest.mark.parametrize("grade", ["industrial", "tactical"])
@pytest.mark.parametrize("scenario", ["racetrack_outage", "figure8"])
def test_every_architecture_online_equals_its_batch_run(scenario, grade):
    """Every registry architecture but the air-data floor (no filter), INS alone included,
    through :func:`man_sim.study.navigation.online_for`, two sorties (with a GPS phase, and
    GPS-denied from t = 0), two grades, light wind: the whole run (75 s), bit for bit."""
    for arch in registry.names():
        if arch == "floor":
            continue
        key = RunKey(scenario, 2, arch, grade, 0.0, "light", aiding="calibrated")
        assert _online_against_navigate(key, 10**6, SHORT) > 1000, arch
