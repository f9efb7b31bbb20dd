"""VDM: forces and moments at 0 % error reproduce JSBSim's; the prediction step is consistent."""

from __future__ import annotations

import re

import numpy as np
import pytest

from man_sim.core.airframe import default_xml, load_airframe
from man_sim.flight.excite import LOAD_LOG, VDM_LOG, excite, trimmed
from man_sim.flight.fdm import KT
from man_sim.nav.vdm import VDM, thrust_nb
from man_sim.study.fidelity import vdm_loads
from tests.conftest import one_step_residuals
from tests.reference import forces_moments

_PROPS = (
    VDM_LOG
    + ("velocities/vt-fps", "atmosphere/rho-slugs_ft3", "fcs/throttle-pos-norm")
    + LOAD_LOG
    + ("forces/fbx-external-lbs", "forces/fby-external-lbs", "forces/fbz-external-lbs")
)


@pytest.fixture(scope="module")
def jsb_log():
    """2 s of JSBSim at 400 Hz from trim with surface doublets, throttle steps and turbulence
    rates written to man/turb/* (so the air-relative rates differ from the body rates)."""
    return excite(trimmed(default_xml(), 48 * KT), _PROPS)


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_aero_forces_moments_match_jsbsim(jsb_log):
    """0 % error: aerodynamic forces and moments equal JSBSim's to 1e-6 relative.

    JSBSim 1.3.3's aerodynamics reads ``aero/ci2vel``/``aero/bi2vel`` as left by the previous
    frame (2.5 ms late), so the rate terms are formed with the previous row's c/2V, b/2V;
    :func:`aero_nb` uses c/(2V) of the current V (that lag is ~1e-4 of the roll moment here).
    """
    from man_sim.flight.fdm import FT, LBF, PSF

    L = jsb_log
    af = load_airframe(default_xml())
    assert np.std(L["aero/beta-rad"]) > 1e-3 and np.std(L["man/aero/r-rad_sec"]) > 1e-2
    out = vdm_loads(af, L)
    for i, (name, scale) in enumerate(
        (
            ("forces/fbx-aero-lbs", LBF),
            ("forces/fby-aero-lbs", LBF),
            ("forces/fbz-aero-lbs", LBF),
            ("moments/l-aero-lbsft", LBF * FT),
            ("moments/m-aero-lbsft", LBF * FT),
            ("moments/n-aero-lbsft", LBF * FT),
        )
    ):
        err = _rel(out[:, i], L[name][1:] * scale)
        print(f"{name}: max relative error {err:.2e}")
        assert err < 1e-6, name
    # q̄ from ρ and V (what aero_nb computes) is JSBSim's q̄
    from man_sim.flight.fdm import SLUG_FT3

    qbar = 0.5 * L["atmosphere/rho-slugs_ft3"] * SLUG_FT3 * (L["velocities/vt-fps"] * FT) ** 2
    assert _rel(qbar, L["aero/qbar-psf"] * PSF) < 1e-9
    # forces via aero_nb (V, ρ) directly: forces exact, moments within JSBSim's c/2V lag
    fm = forces_moments(
        af,
        L["velocities/vt-fps"] * FT,
        L["aero/alpha-rad"],
        L["aero/beta-rad"],
        L["man/aero/p-rad_sec"],
        L["man/aero/q-rad_sec"],
        L["man/aero/r-rad_sec"],
        L["fcs/elevator-pos-rad"],
        L["fcs/aileron-pos-rad"],
        L["fcs/rudder-pos-rad"],
        L["fcs/throttle-pos-norm"],
        L["atmosphere/rho-slugs_ft3"] * SLUG_FT3,
    )
    assert _rel(fm[:, 0], L["forces/fbx-aero-lbs"] * LBF) < 1e-6
    assert _rel(fm[:, 2], L["forces/fbz-aero-lbs"] * LBF) < 1e-6
    # diagnostic of JSBSim's one-frame c/2V lag only (the exact 1e-6 check is above): its size
    # depends on the manoeuvre; measured 1.03e-3 after the ixz sign fix of aerosonde.xml
    assert _rel(fm[:, 3], L["moments/l-aero-lbsft"] * LBF * FT) < 2e-3


def _thrust(jsb_log):
    from man_sim.flight.fdm import FT, LBF, SLUG_FT3

    L = jsb_log
    af = load_airframe(default_xml())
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
    assert np.ptp(L["fcs/throttle-pos-norm"]) > 0.05
    assert (
        np.abs(L["forces/fby-external-lbs"]).max()
        == 0
        == np.abs(L["forces/fbz-external-lbs"]).max()
    )
    return T, L["forces/fbx-external-lbs"] * LBF


def _xml_thrust_constant() -> float:
    m = re.search(r"<value>([0-9.]+)</value>\s*<!-- 515\.378818", default_xml().read_text())
    return float(m.group(1))


def test_thrust_matches_jsbsim_up_to_xml_constant(jsb_log):
    """Thrust equals JSBSim's external force to 1e-9 once the XML's rounded unit constant
    (ρ slug/ft³ → kg/m³ over N/lbf, written 115.86116) is accounted for."""
    from man_sim.flight.fdm import LBF, SLUG_FT3

    T, ref = _thrust(jsb_log)
    k_xml = _xml_thrust_constant()
    assert _rel(T * k_xml / (SLUG_FT3 / LBF), ref) < 1e-9


def test_thrust_matches_jsbsim_1e6(jsb_log):
    T, ref = _thrust(jsb_log)
    assert _rel(T, ref) < 1e-6


def test_prediction_consistent_with_jsbsim_sortie():
    """VDM one-step predictions along a calm-air JSBSim sortie match the next truth state
    (velocity to < 0.1 mm/s, attitude to ~1e-5 rad per 10 ms at the 99th percentile): the
    dynamics, gravity, inertia (JSBSim's +ixz) and kinematics are right, not just the forces.
    The largest attitude residuals (~1e-4 rad) are at bank-command steps, where the aileron
    servo moves within the 10 ms step and the mid-interval control average is only
    approximate."""
    from man_sim.flight.scenario import load_scenario
    from man_sim.flight.sortie import fly

    sc, p = load_scenario("racetrack")
    sc = sc.model_copy(update={"duration_s": 20.0})
    tr = fly(sc, 0, sc.aircraft_xml(p))
    dv, da = one_step_residuals(tr, load_airframe(default_xml()))
    print(f"one-step VDM vs truth: |dv| max {dv.max():.2e} m/s, |datt| max {da.max():.2e} rad")
    assert dv.max() < 1e-4, dv.max()
    # JSBSim now integrates attitude with Euler rates + Buss1 (man_sim/flight/fdm.py), the VDM
    # with a midpoint step: measured 3.9e-5 rad (was 1.6e-5 under AB2/AB2)
    assert np.percentile(da, 99) < 5e-5
    assert da.max() < 5e-4, da.max()  # measured 3.2e-4 (aileron steps) after the integrator change


def test_jsbsim_ixz_sign_beats_the_flipped_sign():
    """The VDM's inertia has JSBSim's +ixz (``man_sim.core.airframe``): along a JSBSim sortie with
    roll and yaw activity (the manoeuvres script's aileron and rudder doublets, banked turns),
    one-step yaw-rate predictions with the airframe's inertia are far better than with the
    sign of Ixz flipped, and the flipped model's extra error is the ixz coupling term: it
    follows the roll acceleration.

    Measured (manoeuvres, 40 s calm, seed 0; 3899 steps of 10 ms): RMS yaw-rate error
    3.0e-4 rad/s (nominal) vs 1.9e-3 rad/s (flipped), ratio 6.3 (racetrack 20 s: 5.7); on
    the ~93 % of steps where the surfaces move linearly (|Δ²δ| < 1e-3 rad) the ratio is 9.6;
    correlation of the flipped-minus-nominal error with ṗ: −0.990. The remaining nominal
    error is at the steps where a servo kinks within the interval (see the test above)."""
    import dataclasses

    from tests.conftest import flown

    tr = flown("manoeuvres", 0, None, 40.0)
    d = tr.data
    assert d.p_i.std() > 0.1 and d.r_i.std() > 0.05  # rad/s: there is roll and yaw activity
    af = load_airframe(tr.meta["aircraft"])
    J = af.inertia.copy()
    assert J[0, 2] == J[2, 0] != 0.0
    J[0, 2] = J[2, 0] = -J[0, 2]
    models = {"jsbsim": VDM(af), "flipped": VDM(dataclasses.replace(af, inertia=J))}
    cols = ["lat", "lon", "h", "vn", "ve", "vd", "roll", "pitch", "yaw", "p_i", "q_i", "r_i"]
    X = d[cols].to_numpy()
    U = d[["de", "da", "dr", "throttle"]].to_numpy()
    rho = d["rho"].to_numpy()
    ks = np.arange(100, len(d) - 1)
    err = {}
    for name, vdm in models.items():
        y = np.array(
            [
                vdm.predict(X[k], 0.5 * (U[k] + U[k + 1]), 0.5 * (rho[k] + rho[k + 1]), tr.dt)[0]
                for k in ks
            ]
        )
        err[name] = y[:, 11] - X[ks + 1, 11]  # yaw rate r
    rms = {n: float(np.sqrt(np.mean(e**2))) for n, e in err.items()}
    print(f"one-step yaw-rate RMS: {rms}, ratio {rms['flipped'] / rms['jsbsim']:.1f}")
    assert rms["jsbsim"] < 1e-3  # rad/s (measured 3.0e-4)
    assert rms["flipped"] > 4.0 * rms["jsbsim"]  # measured 6.3x
    pdot = np.gradient(d.p_i.to_numpy(), tr.dt)[ks]
    assert abs(np.corrcoef(err["flipped"] - err["jsbsim"], pdot)[0, 1]) > 0.95  # measured 0.990
