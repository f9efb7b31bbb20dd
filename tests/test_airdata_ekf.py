"""``airdata_ekf``, the autopilot-class reference (issue 20, point 4): INS, IMU biases, wind and
the magnetometer bias, fusing airspeed, the synthetic sideslip β = 0, the altimeter, the
magnetometer and GPS, with no vehicle model. Its rows against their definition, its states
observable while GPS is fused, and its consistency in a world with calibration residuals."""

from __future__ import annotations

import numpy as np
import pytest

from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav.man import StrapdownInputs, measurement_matrix
from man_sim.study import navigation as nv
from man_sim.study import pipeline as pl
from man_sim.study.keys import RunKey, Settings
from tests.conftest import strapdown_setup


def test_it_has_no_vehicle_model_and_its_rows_are_the_pitot_and_a_zero_sideslip():
    a = registry.get("airdata_ekf")
    assert not a.uses("force") and not a.uses("air") and a.uses("pitot") and a.uses("beta0")
    n = 7
    t = np.arange(n) * 0.01
    tas = np.array([np.nan, 25.0, np.nan, 25.5, np.nan, np.nan, 24.8])
    si = StrapdownInputs(t, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 4)), np.ones(n), tas)
    z = measurement_matrix(si, t, np.zeros((n, 3)))
    assert np.array_equal(z[:, L.M_PITOT], tas, equal_nan=True)
    assert np.array_equal(z[:, L.M_BETA0], np.where(np.isfinite(tas), 0.0, np.nan), equal_nan=True)


@pytest.mark.slow
def test_its_states_are_learned_in_the_gps_phase_and_it_is_consistent():
    """racetrack_outage (60 s of GPS, one turn), tactical IMU, moderate wind, the calibrated
    world: the wind σ shrinks while GPS is fused, the run is consistent (NEES/state in
    [0.33, 3]) and beats INS alone. (The magnetometer bias is learned where the hard iron is the
    residual that dominates: ``tests/test_mag_bias.py``; the calibrated world's soft iron, whitened
    in R, leaves it little to learn in one turn.)"""
    st = Settings()
    key = RunKey(
        "racetrack_outage", 0, "airdata_ekf", "tactical", 0.0, "moderate", aiding="calibrated"
    )
    spec, truth, inp, start = strapdown_setup(key, st)
    prob = nv.strapdown_problem(spec, inp, start)
    res = prob.run()
    assert res.status == "ok"
    lay = registry.get("airdata_ekf").layout()
    k60 = int(np.searchsorted(res.t, 60.0))
    for block, shrink in (("wind", 3.0),):
        s = lay.block(block)
        sigma0, sigma60 = np.sqrt(res.P_diag[0, s]), np.sqrt(res.P_diag[k60, s])
        assert np.all(sigma60 < sigma0 / shrink), (block, sigma0, sigma60)
    row = pl.run_one(key, st).row
    ins = pl.run_one(
        RunKey("racetrack_outage", 0, "ins", "tactical", 0.0, "moderate", aiding="calibrated"), st
    ).row
    assert 0.33 <= row["nees"] <= 3.0, row["nees"]
    assert row["hpos_drift"] < ins["hpos_drift"] and row["vel_drift"] < ins["vel_drift"]
