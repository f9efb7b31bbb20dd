"""The online strapdown filter (:mod:`man_sim.nav.online`) against the batch run: fed the batch
run's samples one at a time, it gives the batch run's states, variances, innovations and
navigation covariance bit for bit (issue 22, point 1)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from man_sim.nav import registry
from man_sim.nav.online import OnlineStrapdown, sample_at
from man_sim.study import pipeline as pl
from man_sim.study.keys import RunKey, Settings
from tests.conftest import strapdown_setup

#: Steps stepped online: 70 s at 100 Hz, across the GPS loss of racetrack_outage at 60 s.
STEPS = 7000


def _online_against_batch(key: RunKey, steps: int = STEPS):
    spec, _, inp, start = strapdown_setup(key, Settings())
    prob = pl.strapdown_problem(spec, inp, start)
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


@pytest.mark.slow
@pytest.mark.parametrize("grade", ["industrial", "tactical"])
@pytest.mark.parametrize("scenario", ["racetrack_outage", "figure8"])
def test_every_strapdown_architecture_online_equals_batch(scenario, grade):
    """Every strapdown architecture of the registry, two sorties, two grades, 10 % VDM error."""
    for arch in registry.names("strapdown"):
        key = RunKey(scenario, 1, arch, grade, 0.1, "moderate", aiding="calibrated")
        batch, online, _, n = _online_against_batch(key, steps=2500)
        _assert_same(batch, online, n)


def test_online_steps_refuse_bad_samples():
    """A sample out of time order, and a step past the capacity, are errors naming the step."""
    key = RunKey("racetrack_outage", 0, "baseline", "industrial", 0.0, "calm")
    spec, _, inp, start = strapdown_setup(key, Settings())
    prob = pl.strapdown_problem(spec, inp, start)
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
