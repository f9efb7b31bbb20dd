"""The VDM's model error (issue 20, point 3): its structural residual against a richer truth,
measured as ``check-aircraft --truth`` measures it, told to the filter, and carried by the
``model_force`` Gauss-Markov block."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from man_sim.core.airframe import default_xml, load_airframe
from man_sim.flight.excite import excite, trimmed
from man_sim.flight.truth_model import (
    induced_drag_factor,
    stall_parameters,
    stall_sigma,
    truth_xml,
)
from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav.tuning import TAU_MODEL_FORCE, carried, derive
from man_sim.sensors import SensorConfig, resolve_grade
from man_sim.study import fidelity
from man_sim.study import navigation as nv
from man_sim.study import pipeline as pl
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import resolve

from .conftest import flown, strapdown_setup


def test_the_structural_residual_is_the_induced_drag_and_the_stall_the_vdm_lacks():
    """Against the nonlinear truth the residual is JSBSim's induced drag ΔC_D = k C_L² and the
    stall blend's lift ΔC_L = σ(α) [2 sign α sin²α cos α − (C_L0 + C_Lα α)] (Beard & McLain
    eq. 4.9), in body axes (ΔX = q̄S(−ΔC_D cos α + ΔC_L sin α), ΔZ = q̄S(−ΔC_D sin α −
    ΔC_L cos α); no side force, no moment): its RMS over the same excitation from trim, divided
    by the mass, is what the filter is told."""
    lin = default_xml()
    nl = truth_xml(lin, "nonlinear")
    k = induced_drag_factor(lin.read_text())
    log = excite(trimmed(nl, 25.0), ("aero/qbar-psf", "aero/alpha-rad", "aero/coeff/CL-total"))
    af = load_airframe(lin)
    qbar = log["aero/qbar-psf"][1:] * 47.88025898033584
    al, cl = log["aero/alpha-rad"][1:], log["aero/coeff/CL-total"][1:]
    a0, M = stall_parameters(lin.read_text())
    flat = 2.0 * np.sign(al) * np.sin(al) ** 2 * np.cos(al)
    dcl = stall_sigma(al, a0, M) * (flat - (af.coeffs["CL0"] + af.coeffs["CL_alpha"] * al))
    dcd = k * cl * cl
    want_x = math.sqrt(np.mean((qbar * af.S * (-dcd * np.cos(al) + dcl * np.sin(al))) ** 2))
    want_z = math.sqrt(np.mean((qbar * af.S * (-dcd * np.sin(al) - dcl * np.cos(al))) ** 2))
    got = fidelity.structural_residual(nl, lin, 25.0)
    assert got["X"] == pytest.approx(want_x / af.mass, rel=1e-3)
    assert got["Z"] == pytest.approx(want_z / af.mass, rel=1e-3)
    assert got["Y"] < 1e-6 and max(got["L"], got["M"], got["N"]) < 1e-5
    assert fidelity.structural_sigma(nl, lin, 25.0) == (got["X"], got["Y"], got["Z"])
    assert fidelity.structural_sigma(lin, lin, 25.0) == (0.0, 0.0, 0.0)  # the file's own model


def test_a_filter_is_told_the_structural_residual_and_carries_the_block_only_then():
    """``truth: linear``: the filter is told 0 and has no model-error block (the ideal world
    bit for bit); ``nonlinear``: told the measured σ, with the block's P0 = σ and the
    Gauss-Markov Q = σ²(1 − e^(−2dt/τ)). A filter without the VDM's force rows has none."""
    st = Settings()
    lin = resolve(RunKey("racetrack_outage", 0, "full", "industrial"), st)
    assert lin.expectation.vdm_structural == (0.0, 0.0, 0.0)
    nl = resolve(RunKey("racetrack_outage", 0, "full", "industrial", truth="nonlinear"), st)
    sig = np.array(nl.expectation.vdm_structural)
    assert sig[0] > 0.1 and sig[2] > 0.005  # the Aerosonde's induced drag and stall, m/s²
    air = resolve(RunKey("racetrack_outage", 0, "airdata_ekf", "industrial", truth="nonlinear"), st)
    assert air.expectation.vdm_structural == (0.0, 0.0, 0.0)
    a = registry.get("full").with_blocks("model_force")
    assert a.name == "full" and a.has("model_force") and a.n == registry.get("full").n + 3
    assert registry.get("full").with_blocks() is registry.get("full")
    tun = derive(a, resolve_grade("industrial"), SensorConfig(), nl.expectation, 0.01, 0.7, 400)
    s = a.layout().block("model_force")
    np.testing.assert_allclose(tun.p0[s], np.maximum(sig, 1e-10))
    np.testing.assert_allclose(
        tun.q[s], np.maximum(sig**2 * (1 - math.exp(-0.02 / TAU_MODEL_FORCE)), 1e-20)
    )


def test_the_sortie_residual_is_zero_for_the_files_own_model_and_the_drag_otherwise():
    """``vdm_residual``'s series: |f − F_VDM/m| at the truth state is round-off on a sortie the
    VDM's own file flew, and of the told σ's size on the nonlinear truth's."""
    af = load_airframe(default_xml())
    lin = fidelity.force_residual(flown("racetrack", 0, duration=20.0), af)
    assert np.nanmax(lin) < 1e-5
    key = RunKey("racetrack_outage", 0, "full", "industrial", truth="nonlinear")
    _, truth, _ = pl.truth_for(key, Settings(duration_s=30.0))
    r = fidelity.force_residual(truth, af)
    sig = resolve(key, Settings()).expectation.vdm_structural
    rms = float(np.sqrt(np.nanmean(r**2)))
    assert 0.5 * math.hypot(*sig) < rms < 2.0 * math.hypot(*sig), (rms, sig)


@pytest.mark.slow
def test_the_block_is_learned_in_the_gps_phase_and_saves_full_at_0_percent():
    """racetrack_outage, tactical, moderate wind, the nonlinear truth, 0 % coefficient error
    told (so at least the coefficient floor, :data:`man_sim.study.runspec.VDM_FLOOR_PCT`):
    δf_x's σ shrinks while GPS is fused (observable: to 0.58 of the told σ at 60 s, measured;
    below 0.5 before the floor made the force rows less sharp), stays bounded by the told σ in
    the outage (a Gauss-Markov process, not a walk), the run is consistent and beats INS alone, and
    without the block (the filter told its linear model is exact) it is several times worse."""
    st = Settings()
    key = RunKey("racetrack_outage", 0, "full", "tactical", 0.0, "moderate", truth="nonlinear")
    spec, truth, inp, start = strapdown_setup(key, st)
    prob = nv.strapdown_problem(spec, inp, start)
    assert prob.arch.has("model_force")
    res = prob.run()
    assert res.status == "ok"
    ix = prob.arch.layout().block("model_force").start
    told = spec.expectation.vdm_structural[0]
    k60 = int(np.searchsorted(res.t, 60.0))
    sd = np.sqrt(res.P_diag[:, ix])
    assert sd[k60] < 0.65 * told, (sd[0], sd[k60], told)
    assert np.all(sd[k60:] <= told * (1 + 1e-9))
    row = pl.run_one(key, st).row
    ins = pl.run_one(dataclasses.replace(key, architecture="ins"), st).row
    assert 0.33 <= row["nees"] <= 3.0, row["nees"]
    assert row["hpos_drift"] < ins["hpos_drift"] and row["vel_drift"] < ins["vel_drift"]
    exact = dataclasses.replace(  # told that its linear model is exact: no block, no floor
        spec,
        expectation=dataclasses.replace(
            spec.expectation, vdm_structural=(0.0, 0.0, 0.0), vdm_error_pct=0.0
        ),
    )
    bare = nv.strapdown_problem(exact, inp, start)
    assert not bare.arch.has("model_force")
    rb = bare.run()
    k = int(np.searchsorted(res.t, res.t[-1]))
    err = np.hypot(*(res.x[k - 1, 3:5] - truth.data[["vn", "ve"]].to_numpy()[-1]))
    err_b = np.hypot(*(rb.x[k - 1, 3:5] - truth.data[["vn", "ve"]].to_numpy()[-1]))
    assert err < err_b / 3.0, (err, err_b)


def test_a_filter_carries_the_blocks_of_the_residuals_it_is_told_of():
    """:func:`man_sim.nav.tuning.carried`: the ideal world and the linear truth add nothing (the
    thesis' world bit for bit); the calibrated world adds the vane bias block to the filters
    that fuse the vanes and the WMM declination block to those that fuse the compass, the
    nonlinear truth the model-error block to the VDM filters. An
    estimated residual leaves the whitened R; a listed ``airspeed_bias`` (not carried by
    default) takes the pitot bias out of R and holds its told σ as its prior."""
    st = Settings()
    grade = resolve_grade("industrial")
    nl = {"aiding": "calibrated", "truth": "nonlinear"}
    for arch, world, want in (
        ("full", {}, ()),
        ("full", {"aiding": "calibrated"}, ("vane_bias", "mag_declination")),
        ("full", nl, ("model_force", "vane_bias", "mag_declination")),
        ("airdata_ekf", nl, ("mag_declination",)),
        ("baseline", nl, ("model_force",)),
    ):
        spec = resolve(RunKey("racetrack_outage", 0, arch, "industrial", **world), st)
        a = carried(spec.key.architecture, spec.sensors_told, spec.expectation)
        assert a.blocks[len(spec.key.architecture.blocks) :] == want, (arch, world)
    spec = resolve(RunKey("racetrack_outage", 0, "full", "industrial", **nl), st)
    a = carried(spec.key.architecture, spec.sensors_told, spec.expectation)

    def tune(arch):
        return derive(arch, grade, spec.sensors_told, spec.expectation, 0.01, 0.7, 400)

    bare = spec.key.architecture.with_blocks("model_force")
    assert tune(a).tune[L.T_R_ALPHA] < tune(bare).tune[L.T_R_ALPHA] / 10
    pb = a.with_blocks("airspeed_bias")
    assert tune(pb).tune[L.T_R_TAS] < tune(a).tune[L.T_R_TAS] / 10
    pit = spec.sensors_told.pitot
    assert tune(pb).p0[pb.layout().block("airspeed_bias")][0] == pytest.approx(
        math.hypot(pit.bias, pit.bias_sigma)
    )


@pytest.mark.slow
def test_the_vane_bias_states_are_learned_in_the_gps_phase_and_the_pitot_bias_is_not():
    """racetrack_outage (60 s of GPS, one turn), tactical, moderate wind, the calibrated world:
    the vane biases' σ shrink by more than 30 % while GPS is fused (measured 0.50° → 0.30°). A
    listed pitot bias does not (0.30 → 0.29 m/s): at the one airspeed a sortie holds, b and the
    scale factor's s·V are one error, which is why it is not carried by default."""
    key = RunKey("racetrack_outage", 0, "full", "tactical", 0.0, "moderate", aiding="calibrated")
    spec, truth, inp, start = strapdown_setup(key, Settings())
    prob = nv.strapdown_problem(spec, inp, start)
    k60 = int(np.searchsorted(inp.t, 60.0))
    res = prob.run()
    assert res.status == "ok"
    for label in ("b_alpha", "b_beta"):
        s0, s60 = np.sqrt(res.P_diag[[0, k60], prob.arch.layout().index(label)])
        assert s60 < 0.7 * s0, (label, s0, s60)
    arch = prob.arch.with_blocks("airspeed_bias")
    tun = derive(
        arch,
        spec.grade_nominal,
        spec.sensors_told,
        spec.expectation,
        float(np.median(np.diff(inp.t))),
        float(inp.truth9[0, 0]),
        float(inp.truth9[0, 2]),
    )
    x0 = np.zeros(arch.n)
    x0[: L.NAV] = inp.truth9[0]
    pb = dataclasses.replace(prob, arch=arch, tuning=tun, x0=x0, P0=tun.p0**2)
    rb = pb.run()
    assert rb.status == "ok"
    s0, s60 = np.sqrt(rb.P_diag[[0, k60], arch.layout().index("b_tas")])
    assert 0.9 * s0 < s60 <= s0, (s0, s60)
