"""System identification (issue 21): equation-error least squares of the VDM's coefficients.

Exact on data the linear model made; the force coefficients of JSBSim's own noise-free flight
to 1e-6; a coefficient the manoeuvres do not excite reported as not identifiable; Morelli &
Klein's coloured-residual covariance against its double sum; the command line's file."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from man_sim.core.airframe import COEFF_NAMES, default_xml, load_airframe
from man_sim.nav import identify as ident
from man_sim.nav.vdm import forces_moments_batch
from man_sim.study import pipeline as pl
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import sysid_key
from man_sim.study.sysid import identify_run, write_coefficients
from tests.conftest import flown


def _synthetic(af, n=4000, seed=1, da=True):
    """Flight data whose specific force and angular acceleration are the VDM's own."""
    g = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    V = 25.0 + 3.0 * np.sin(0.2 * t) + 0.3 * g.standard_normal(n)
    a = 0.08 + 0.04 * g.standard_normal(n)
    b = 0.03 * g.standard_normal(n)
    w = 0.3 * g.standard_normal((n, 3))
    de, dr = 0.05 * g.standard_normal(n), 0.05 * g.standard_normal(n)
    dA = 0.05 * g.standard_normal(n) if da else np.zeros(n)
    thr = 0.4 + 0.1 * g.random(n)
    rho = np.full(n, 1.18)
    fm = forces_moments_batch(
        af.coeff_vector(), af.params_vector(), V, a, b, *w.T, de, dA, dr, thr, rho
    )
    f = np.column_stack([fm[:, 0] + fm[:, 6], fm[:, 1], fm[:, 2]]) / af.mass
    J = np.asarray(af.inertia)
    wdot = np.linalg.solve(J, (fm[:, 3:6] - np.cross(w, w @ J.T)).T).T
    return ident.FlightData(t, V, a, b, *w.T, w, wdot, f, de, dA, dr, thr, rho, "synthetic")


def test_identification_of_the_models_own_data_is_exact():
    af = load_airframe(default_xml())
    res = ident.identify(_synthetic(af), af)
    for n in COEFF_NAMES:
        assert res.airframe.coeffs[n] == pytest.approx(af.coeffs[n], rel=1e-8, abs=1e-10), n
    assert all(f.r2 > 1 - 1e-12 for f in res.fits.values() if math.isfinite(f.r2))
    assert all(all(f.identifiable) for f in res.fits.values())
    assert max(res.structural) < 1e-9  # its own force residual


def test_the_force_residual_is_the_smoothed_rms_of_measured_less_modelled_force():
    """:func:`~man_sim.nav.identify.force_residual_sigma`: white noise of σ on the measured
    specific force is averaged down by the 1 s mean (100 samples: σ/10), a constant offset is
    kept whole, and the model's own data has none."""
    af = load_airframe(default_xml())
    d = _synthetic(af, n=20000)
    g = np.random.default_rng(3)
    noisy = dataclasses.replace(d, f=d.f + 0.5 * g.standard_normal(d.f.shape))
    s = np.array(ident.force_residual_sigma(noisy, af))
    np.testing.assert_allclose(s, 0.05, rtol=0.15)
    off = dataclasses.replace(d, f=d.f + [0.2, 0.0, -0.1])
    np.testing.assert_allclose(ident.force_residual_sigma(off, af), [0.2, 0.0, 0.1], atol=1e-9)
    np.testing.assert_allclose(ident.force_residual_sigma(d, af), 0.0, atol=1e-9)


def test_a_surface_that_never_moves_is_not_identifiable_and_keeps_the_file_value():
    af = load_airframe(default_xml())
    res = ident.identify(_synthetic(af, da=False), af)
    tab = res.table().set_index("coefficient")
    for n in ("CY_da", "Cl_da", "Cn_da"):
        assert not tab.loc[n, "identifiable"], n
        assert res.airframe.coeffs[n] == af.coeffs[n]
        assert math.isnan(tab.loc[n, "se"])
    assert tab.loc["Cl_p", "identifiable"]
    assert res.airframe.coeffs["Cl_p"] == pytest.approx(af.coeffs["Cl_p"], rel=1e-8)


def test_collinear_regressors_are_not_identifiable():
    af = load_airframe(default_xml())
    d = _synthetic(af)
    d = dataclasses.replace(d, dr=d.da.copy())  # rudder and aileron moved together
    tab = ident.identify(d, af).table().set_index("coefficient")
    assert not tab.loc["Cl_dr", "identifiable"] and not tab.loc["Cl_da", "identifiable"]
    assert tab.loc["Cl_da", "max_corr"] == pytest.approx(1.0)


def test_the_coloured_covariance_is_its_double_sum():
    """D [Σ_i Σ_j x(i) R_vv(i − j) x(j)ᵀ] D by FFT against the direct double sum."""
    g = np.random.default_rng(4)
    n = 300
    X = np.column_stack([np.ones(n), g.standard_normal(n), np.sin(np.arange(n) / 9.0)])
    v = np.convolve(g.standard_normal(n + 20), np.ones(20) / 20, "valid")[:n]
    R = np.array([np.dot(v[: n - k], v[k:]) / n for k in range(n)])
    Rm = R[np.abs(np.subtract.outer(np.arange(n), np.arange(n)))]
    D = np.linalg.inv(X.T @ X)
    want = D @ X.T @ Rm @ X @ D
    np.testing.assert_allclose(ident.coloured_covariance(X, v), want, rtol=1e-9, atol=1e-15)
    white = np.diag(np.full(n, v @ v / n))
    ols = np.diag(D @ X.T @ white @ X @ D)
    # slowly varying residuals inflate the σ of the slowly varying regressors (the constant and
    # the sine) many times, not that of a white one (its spectrum misses theirs)
    assert np.all(np.diag(want)[[0, 2]] > 5 * ols[[0, 2]]), (np.diag(want), ols)
    assert np.diag(want)[1] < 2 * ols[1]


def test_jsbsims_noise_free_flight_gives_the_files_force_coefficients():
    """The sysid sortie's truth (JSBSim's own specific force, air data and surfaces): every
    force coefficient to 1e-6 (absolute for the file's zeros). The moment coefficients need ω̇,
    here the central difference of the rates logged at 100 Hz from JSBSim's 200 Hz Euler
    integration: they are not exact, and the test says how far (measured: up to 21 %)."""
    af = load_airframe(default_xml())
    res = ident.identify(ident.from_truth(flown("sysid", 0)), af)
    for n in COEFF_NAMES:
        if ident.axis_of(n) in ("CL", "CD", "CY"):
            assert res.airframe.coeffs[n] == pytest.approx(af.coeffs[n], rel=1e-6, abs=1e-6), n
    tab = res.table()
    mom = tab[tab.axis.isin(["Cl", "Cm", "Cn"]) & (tab.file != 0)]
    rel = ((mom.estimate - mom.file) / mom.file).abs()
    assert rel.max() < 0.25, rel.max()
    assert res.fits["CL"].r2 > 1 - 1e-12


def test_identify_writes_the_coefficient_file_and_refuses_a_bad_grade(tmp_path):
    out = tmp_path / "c.yaml"
    cmd = [sys.executable, "-m", "man_sim", "identify", "sysid", "--imu", "tactical"]
    r = subprocess.run([*cmd, "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    doc = yaml.safe_load(out.read_text())
    assert doc["identified_from"]["scenario"] == "sysid" and doc["identified_from"]["seed"] == 0
    assert set(doc["coefficients"]) == set(COEFF_NAMES)
    c = doc["coefficients"]["CL_alpha"]
    assert c["identifiable"] and 0 < c["se"] < 0.05 * abs(c["value"])
    assert out.with_suffix(".png").stat().st_size > 0
    bad = subprocess.run([*cmd[:-1], "platinum"], capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and "--imu" in bad.stderr and len(bad.stderr.splitlines()) == 1


def test_an_identified_vdm_is_the_coefficient_files_and_fits_the_nonlinear_truth_better(tmp_path):
    """``vdm_source: identified``: the run's VDM is the airframe the identification of its
    ``sysid`` flight writes (the coefficient file, value for value), the same run twice gives
    the same row, and over the nonlinear truth, calibrated world, its force residual on the
    held-out ``racetrack_outage`` is below the file's linear derivatives' (measured: 0.027
    against 0.167 m/s², seed 0)."""
    st = Settings(duration_s=90.0)
    world = {"aiding": "calibrated", "truth": "nonlinear"}
    key = RunKey(
        "racetrack_outage", 0, "full", "tactical", 0.0, "moderate", **world, vdm_source="identified"
    )
    doc = yaml.safe_load(
        write_coefficients(identify_run(sysid_key(key, st), st), tmp_path / "c.yaml").read_text()
    )
    af = pl.resolve_run(key, st).airframe
    for n in COEFF_NAMES:
        assert af.coeffs[n] == doc["coefficients"][n]["value"], n
    a, b = pl.run_one(key, st).row, pl.run_one(key, st).row
    assert a["status"] == "ok" and a["vdm_source"] == "identified"
    assert {k: v for k, v in a.items() if k != "wall_s"} == {
        k: v for k, v in b.items() if k != "wall_s"
    }
    f = pl.run_one(dataclasses.replace(key, vdm_source="file"), st).row
    assert a["vdm_residual"] < 0.5 * f["vdm_residual"], (a["vdm_residual"], f["vdm_residual"])
