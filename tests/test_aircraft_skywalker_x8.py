"""Skywalker X8 (aircraft/skywalker_x8): same aerodynamic contract as the Aerosonde, and at 0 %
error the VDM's forces and moments are JSBSim's (the checks of tests/test_vdm.py, on this
aircraft). The long checks (a flown sortie logged at every JSBSim step, the envelope of every
shipped scenario, the one-step prediction) are marked slow."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from man_sim.core.airframe import COEFF_NAMES, default_xml, load_airframe
from man_sim.core.paths import shipped_dir
from man_sim.flight.excite import LOAD_LOG, VDM_LOG, excite, trimmed
from man_sim.flight.fdm import KT
from man_sim.nav.vdm import thrust_nb
from man_sim.study.fidelity import vdm_loads
from tests.conftest import one_step_residuals

AIRCRAFT_DIR, SCENARIO_DIR = shipped_dir("aircraft"), shipped_dir("scenarios")

XML = AIRCRAFT_DIR / "skywalker_x8" / "skywalker_x8.xml"
ELEVON_LIMIT = math.radians(30.0)

_PROPS = (
    VDM_LOG
    + (
        "velocities/vt-fps",
        "atmosphere/rho-slugs_ft3",
        "fcs/throttle-pos-norm",
        "fcs/left-elevon-pos-rad",
        "fcs/right-elevon-pos-rad",
        "fcs/left-elevon-cmd-rad",
    )
    + LOAD_LOG
    + ("forces/fbx-external-lbs", "forces/fby-external-lbs", "forces/fbz-external-lbs")
)
_AERO = (
    ("forces/fbx-aero-lbs", "force"),
    ("forces/fby-aero-lbs", "force"),
    ("forces/fbz-aero-lbs", "force"),
    ("moments/l-aero-lbsft", "moment"),
    ("moments/m-aero-lbsft", "moment"),
    ("moments/n-aero-lbsft", "moment"),
)


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def _vdm_aero(af, L) -> np.ndarray:
    """aero_hat_nb on logged JSBSim inputs, rate terms with the previous row's c/2V, b/2V
    (JSBSim 1.3.3's aerodynamics reads them one frame late; see tests/test_vdm.py)."""
    return vdm_loads(af, L)


def _aero_errors(af, L) -> dict[str, float]:
    from man_sim.flight.fdm import FT, LBF

    out = _vdm_aero(af, L)
    scale = {"force": LBF, "moment": LBF * FT}
    return {
        name: _rel(out[:, i], np.asarray(L[name])[1:] * scale[kind])
        for i, (name, kind) in enumerate(_AERO)
    }


def _thrust_error(af, L) -> float:
    from man_sim.flight.fdm import FT, LBF, SLUG_FT3

    pv = af.params_vector()
    T = np.array(
        [
            thrust_nb(pv, v * FT, d, r * SLUG_FT3)
            for v, d, r in zip(
                L["velocities/vt-fps"],
                L["fcs/throttle-pos-norm"],
                L["atmosphere/rho-slugs_ft3"],
                strict=True,
            )
        ]
    )
    assert (
        np.abs(L["forces/fby-external-lbs"]).max()
        == 0
        == np.abs(L["forces/fbz-external-lbs"]).max()
    )
    return _rel(T, np.asarray(L["forces/fbx-external-lbs"]) * LBF)


@pytest.fixture(scope="module")
def af():
    return load_airframe(XML)


@pytest.fixture(scope="module")
def jsb_log():
    """2 s of JSBSim at 400 Hz from trim at 25 m/s with elevator/aileron/rudder doublets, a
    throttle step, turbulence rates on man/turb/* and, at 1.2-1.4 s, a full aileron pulse with
    nose-down elevator that drives the left elevon command into its 30 deg stop."""
    return excite(trimmed(XML, 48.6 * KT), _PROPS, pulse=(1.2, 1.4))


def test_airframe_reads_the_contract(af):
    """The 30 derivatives, no rudder derivatives, [G18] mass/geometry, [K21] inertia with
    JSBSim's +ixz, and a physically valid (triangle-inequality) inertia tensor."""
    assert set(COEFF_NAMES) <= set(af.coeffs)
    assert af.coeffs["CY_dr"] == af.coeffs["Cl_dr"] == af.coeffs["Cn_dr"] == 0.0
    assert af.coeffs["CL_q"] == 3.87 and af.coeffs["Cm_de"] == -0.2292
    assert af.coeffs["alpha_stall-rad"] == 0.267
    assert (af.mass, af.S, af.b, af.c) == (3.364, 0.75, 2.1, 0.35714)
    np.testing.assert_array_equal(
        af.inertia, [[0.335, 0.0, -0.031], [0.0, 0.140, 0.0], [-0.031, 0.0, 0.400]]
    )
    i1, i2, i3 = np.linalg.eigvalsh(af.inertia)
    assert 0 < i1 and i3 <= i1 + i2
    assert (af.s_prop, af.c_prop, af.k_motor) == (0.0074932, 1.0, 93.677)


def test_same_force_and_moment_functions_as_aerosonde():
    """Only numbers differ: the coefficient functions, the six axis functions, the thrust
    force and the air-relative rates are the Aerosonde's, element for element."""
    x8, ref = ET.parse(XML).getroot(), ET.parse(default_xml()).getroot()

    def funcs(root):
        aero = root.find("aerodynamics")
        return [
            " ".join(ET.tostring(e, encoding="unicode").split())
            for e in aero
            if e.tag in ("function", "axis")
        ]

    assert funcs(x8) == funcs(ref)
    for path in ("external_reactions/force/function",):
        a, b = x8.find(path), ref.find(path)
        assert " ".join(ET.tostring(a, encoding="unicode").split()) == " ".join(
            ET.tostring(b, encoding="unicode").split()
        )
    rates = [s for s in x8.findall("system") if s.get("name") == "air-relative-rates"]
    rates_ref = [s for s in ref.findall("system") if s.get("name") == "air-relative-rates"]
    assert [ET.tostring(s) for s in rates] == [ET.tostring(s) for s in rates_ref]


def test_aero_forces_moments_match_jsbsim(af, jsb_log):
    """0 % error: aerodynamic forces and moments equal JSBSim's to 1e-6 relative."""
    L = jsb_log
    assert np.std(L["aero/beta-rad"]) > 1e-3 and np.std(L["man/aero/r-rad_sec"]) > 1e-2
    for name, err in _aero_errors(af, L).items():
        print(f"{name}: max relative error {err:.2e}")
        assert err < 1e-6, name


def test_thrust_matches_jsbsim(af, jsb_log):
    assert np.ptp(jsb_log["fcs/throttle-pos-norm"]) > 0.05
    assert _thrust_error(af, jsb_log) < 1e-6


def test_elevon_mix_and_limit(jsb_log):
    """de, da (what JSBSim's aerodynamics and the log use) are un-mixed from the two elevons,
    each of which stops at 30 deg; the aileron pulse drives the left command into the stop."""
    lft, rgt = jsb_log["fcs/left-elevon-pos-rad"], jsb_log["fcs/right-elevon-pos-rad"]
    np.testing.assert_allclose(0.5 * (lft + rgt), jsb_log["fcs/elevator-pos-rad"], atol=1e-15)
    np.testing.assert_allclose(0.5 * (lft - rgt), jsb_log["fcs/aileron-pos-rad"], atol=1e-15)
    assert np.abs(lft).max() <= ELEVON_LIMIT + 1e-12 and np.abs(rgt).max() <= ELEVON_LIMIT + 1e-12
    cmd = jsb_log["fcs/left-elevon-cmd-rad"]
    assert cmd.max() == pytest.approx(ELEVON_LIMIT, abs=1e-9)  # clipped (de + da > 30 deg)
    assert lft.max() > math.radians(28)


def _scenario(name: str, wind: str, duration: float | None = None):
    """A shipped scenario flown with the X8, the wind as the study runner applies it
    (man_sim.study.pipeline.scenario_for)."""
    from man_sim.flight.scenario import load_scenario

    sc, path = load_scenario(name)
    upd: dict = {"aircraft": "skywalker_x8"}
    if duration:
        upd["duration_s"] = duration
    if wind == "calm":
        upd["wind"] = sc.wind.model_copy(update={"enabled": False})
    else:
        tb = sc.wind.turbulence.model_copy(
            update={"enabled": True, "intensity": wind, "w20_mps": None}
        )
        upd["wind"] = sc.wind.model_copy(update={"enabled": True, "turbulence": tb})
    return sc.model_copy(update=upd), path


@pytest.mark.slow
def test_sortie_forces_moments_match_jsbsim(af, tmp_path):
    """The same 1e-6 check on a flown sortie (manoeuvres, moderate turbulence, 60 s), JSBSim
    logging every step through a CSV output directive."""
    import pandas as pd

    from man_sim.flight.sortie import fly

    sc, path = _scenario("manoeuvres", "moderate", 60.0)
    csv = (tmp_path / "fm.csv").resolve()
    directive = tmp_path / "fm.xml"
    props = "\n".join(f"  <property>{p}</property>" for p in _PROPS)
    directive.write_text(
        f'<?xml version="1.0"?>\n<output name="{csv}" type="CSV" rate="{sc.sim_rate_hz}">\n'
        f"{props}\n</output>\n"
    )
    tr = fly(sc, 0, sc.aircraft_xml(path), fg_out=str(directive.resolve()))
    assert tr.meta["status"] == "ok"
    df = pd.read_csv(csv)
    L = {c.replace("/fdm/jsbsim/", "").strip(): df[c].to_numpy() for c in df.columns}
    assert len(L["aero/qbar-psf"]) > 0.99 * 60 * sc.sim_rate_hz
    for name, err in _aero_errors(af, L).items():
        print(f"{name}: max relative error {err:.2e}")
        assert err < 1e-6, name
    assert _thrust_error(af, L) < 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("wind", ["calm", "moderate"])
def test_every_scenario_in_envelope(af, wind):
    """Every shipped scenario, full duration: h AGL 100 +- 30 m, alpha below alpha_stall,
    airspeed above 1.1 Vs (Vs from the trimmed CL_max at alpha_stall), no crash/NaN."""
    from man_sim.flight.sortie import fly

    c = af.coeffs
    a0 = c["alpha_stall-rad"]
    cl_max = (
        c["CL0"] + c["CL_alpha"] * a0 - c["CL_de"] * (c["Cm0"] + c["Cm_alpha"] * a0) / c["Cm_de"]
    )
    for p in sorted(SCENARIO_DIR.glob("*.yaml")):
        sc, path = _scenario(p.stem, wind)
        tr = fly(sc, 0, sc.aircraft_xml(path))
        d = tr.data
        vs = math.sqrt(2 * af.mass * 9.80665 / (d["rho"].max() * af.S * cl_max))
        assert tr.meta["status"] == "ok", (p.stem, tr.meta["message"])
        assert d["t"].iloc[-1] == pytest.approx(sc.duration_s)
        assert 70 < d["h_agl"].min() and d["h_agl"].max() < 130, p.stem
        assert d["alpha"].max() < a0, p.stem
        assert d["tas"].min() > 1.1 * vs, p.stem


@pytest.mark.slow
def test_prediction_consistent_with_jsbsim_sortie(af):
    """VDM one-step predictions along a calm 20 s racetrack of the X8 match the next truth
    state. Looser in velocity than the Aerosonde's (tests/test_vdm.py): the X8 has a side
    force from the ailerons (CY_da) and a quarter of the mass, so the mid-interval control
    average at the bank-command step (t = 13.9 s, aileron slewing 3 deg per 10 ms) costs
    ~1e-3 m/s; elsewhere the residual is ~4e-6 m/s (median)."""
    from man_sim.flight.sortie import fly

    sc, path = _scenario("racetrack", "calm", 20.0)
    tr = fly(sc, 0, sc.aircraft_xml(path))
    dv, da = one_step_residuals(tr, af)
    print(f"one-step VDM vs truth: |dv| max {dv.max():.2e} m/s, |datt| max {da.max():.2e} rad")
    assert np.median(np.linalg.norm(dv, axis=1)) < 2e-5
    assert dv.max() < 2e-3  # measured 1.1e-3 (aileron step)
    assert np.percentile(da, 99) < 5e-5  # measured 2.6e-5
    assert da.max() < 2e-3  # measured 9.9e-4
