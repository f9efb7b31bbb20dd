"""Shared fixtures: truth flights are cached per test session (they take ~1.5 s each)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from man_sim.core import truth as T
from man_sim.core.attitude import angle_diff
from man_sim.flight.scenario import load_scenario
from man_sim.flight.sortie import fly
from man_sim.nav.man import ManInputs
from man_sim.nav.vdm import VDM


def windy(sc, intensity="moderate"):
    """The scenario with its wind block switched on and Dryden turbulence of ``intensity``."""
    tb = sc.wind.turbulence.model_copy(update={"enabled": True, "intensity": intensity})
    return sc.model_copy(
        update={"wind": sc.wind.model_copy(update={"enabled": True, "turbulence": tb})}
    )


@functools.lru_cache(maxsize=32)
def flown(name: str, seed: int = 0, wind: str | None = None, duration: float | None = None):
    sc, p = load_scenario(name)
    if wind:
        sc = windy(sc, wind)
    if duration:
        sc = sc.model_copy(update={"duration_s": duration})
    return fly(sc, seed, sc.aircraft_xml(p))


@pytest.fixture(scope="session")
def racetrack_truth():
    return flown("racetrack", 0)


#: The VDM state row along a truth: position, velocity, attitude and the interval-mean rates.
VDM_STATE_COLS = ("lat", "lon", "h", "vn", "ve", "vd", "roll", "pitch", "yaw", "p_i", "q_i", "r_i")


def one_step_residuals(tr, af, k0: int = 100):
    """|VDM one-step prediction − next truth state| along the truth ``tr`` from step ``k0``,
    with the mid-interval controls and density: (velocity (n, 3) m/s, attitude (n, 3) rad)."""
    d = tr.data
    vdm = VDM(af)
    X = d[list(VDM_STATE_COLS)].to_numpy(np.float64)
    U = d[list(T.CONTROLS)].to_numpy()
    rho = d["rho"].to_numpy()
    dv, da = [], []
    for k in range(k0, len(d) - 1):
        y = vdm.predict(X[k], 0.5 * (U[k] + U[k + 1]), 0.5 * (rho[k] + rho[k + 1]), tr.dt)[0]
        dv.append(y[3:6] - X[k + 1, 3:6])
        da.append(angle_diff(y[6:9], X[k + 1, 6:9]))
    return np.abs(dv), np.abs(da)


def inputs_from_truth(truth, gyro=None, dv=None, tas=None, alpha=None, beta=None, h=None):
    """:class:`~man_sim.nav.man.ManInputs` of the thesis filter from a Truth (controls, ρ) plus
    sensor arrays at the log rate. Defaults: an ideal IMU (the truth's ``dv*``, ``dth*/dt``);
    air data and altimeter absent unless given."""
    c = truth.col
    t = c("t")
    dtv = np.diff(t, prepend=t[0] - truth.dt)
    if dv is None:
        dv = np.column_stack([c(n) for n in T.DV])
    if gyro is None:
        gyro = np.column_stack([c(n) for n in T.DTHETA]) / dtv[:, None]
    ctrl = np.column_stack([c(n) for n in T.CONTROLS])
    return ManInputs(t, dv, gyro, ctrl, c("rho"), tas, alpha, beta, h)


def strapdown_setup(key, settings):
    """(spec, truth, nav inputs, start) of a strapdown run of ``key``: what
    :func:`man_sim.study.navigation.strapdown_problem` takes, for tests that look inside a run."""
    from man_sim.study import navigation as nv
    from man_sim.study import pipeline as pl
    from man_sim.study.inputs import nav_inputs
    from man_sim.study.runspec import resolve

    spec = resolve(key, settings)
    _, truth, _ = pl.truth_for(key, settings)
    log = pl.sensors_for(spec)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    return spec, truth, inp, nv.start_for(spec, inp, log)
