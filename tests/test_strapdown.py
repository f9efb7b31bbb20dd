"""The strapdown-formulation MAN filter: its fast kernels against their references, the VDM as a
specific-force model against JSBSim, the consider blocks, the derived tuning, and the filter's
physics (no attitude lag with an ideal IMU; consistency and never worse than INS alone)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from man_sim.core.airframe import default_xml, load_airframe
from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav.strapdown import air_data_nb, force_sigma_nb, specific_force_nb, wind_sensitivity
from man_sim.nav.ukf import (
    merwe_weights,
    predict_static_nb,
    sigma_points_lapack_nb,
    sigma_points_nb,
    ukf_update_blas_nb,
    ukf_update_nb,
    unscented_mean_cov_nb,
    update_work,
)
from man_sim.nav.vdm import VDM
from man_sim.study.keys import RunKey, Settings
from man_sim.study.pipeline import run_one


def _random_pd(n, rng, scale=1e-2):
    A = rng.standard_normal((n, n)) * scale
    return A @ A.T + np.eye(n) * scale**2


@pytest.mark.parametrize("n", [9, 15, 29])
def test_static_predict_equals_the_full_unscented_transform(n):
    """States after the 9th are static (their sigma points unchanged by f): the block predict
    equals filterpy's full transform (``unscented_mean_cov_nb``) to rounding."""
    rng = np.random.default_rng(n)
    P = _random_pd(n, rng)
    x = rng.standard_normal(n)
    Wm, Wc, lam = merwe_weights(n, 0.5, 2.0, 0.0)
    U, S = np.empty((n, n)), np.empty((2 * n + 1, n))
    assert sigma_points_nb(x, P, lam, U, S)
    S[:, :9] = np.sin(S[:, :9]) * 1.3 + S[:, :9] ** 2  # a nonlinear dynamic part
    S[:, 8] += 3.1  # near the yaw wrap
    Q = np.full(n, 1e-9)
    x1, P1, D1 = x.copy(), P.copy(), np.empty_like(S)
    unscented_mean_cov_nb(Wm, Wc, S, 8, x1, P1, D1, Q)
    x2, P2, D2, WDT = x.copy(), P.copy(), np.empty_like(S), np.empty((n, 2 * n + 1))
    predict_static_nb(Wm, Wc, S, 8, 9, x2, P2, D2, WDT, Q)
    assert np.abs(x1 - x2).max() < 1e-13
    assert np.abs(P1 - P2).max() < 1e-13 * np.abs(P1).max()
    np.testing.assert_allclose(WDT, (Wc[:, None] * D2).T, rtol=0, atol=0)
    if n == 9:
        return
    # what makes the block predict exact, checked on the full transform against the prior: the
    # static states come out with their prior mean and covariance (plus Q)
    ps = P[9:, 9:] + np.diag(Q[9:])
    assert np.abs(x1[9:] - x[9:]).max() < 1e-13 * np.abs(x[9:]).max()
    assert np.abs(P1[9:, 9:] - ps).max() < 1e-13 * np.abs(ps).max()
    # ... and only when they are static: move one static state's points and the full transform
    # sees it while the block predict (which keeps P_ss) does not, far beyond the tolerance
    S[:, 9] += 0.3 * np.sin(3.0 * S[:, 9])
    x1, P1 = x.copy(), P.copy()
    unscented_mean_cov_nb(Wm, Wc, S, 8, x1, P1, D1, Q)
    x2, P2 = x.copy(), P.copy()
    predict_static_nb(Wm, Wc, S, 8, 9, x2, P2, D2, WDT, Q)
    assert abs(P1[9, 9] - P2[9, 9]) > 1e-6 * np.abs(P1).max()
    assert np.array_equal(P2[9:, 9:], ps)


@pytest.mark.parametrize("m", [3, 10, 16])
def test_blas_update_equals_the_reference_update(m):
    n = 29
    rng = np.random.default_rng(m)
    P = _random_pd(n, rng)
    x = rng.standard_normal(n)
    Wm, Wc, _ = merwe_weights(n, 0.5, 2.0, 0.0)
    ns = 2 * n + 1
    D = rng.standard_normal((ns, n)) * 1e-2
    Hz = rng.standard_normal((ns, 16))
    z = rng.standard_normal(16)
    R = rng.uniform(0.5, 2.0, 16)
    x1, P1, inn1 = x.copy(), P.copy(), np.empty(16)
    assert ukf_update_nb(x1, P1, D, Hz, m, z, R, Wm, Wc, update_work(n, 16), inn1)
    x2, P2, inn2 = x.copy(), P.copy(), np.empty(16)
    assert ukf_update_blas_nb(
        x2, P2, np.ascontiguousarray((Wc[:, None] * D).T), Hz, m, z, R, Wm, Wc, inn2
    )
    assert np.abs(x1 - x2).max() < 1e-12 * np.abs(x1).max()
    assert np.abs(P1 - P2).max() < 1e-12 * np.abs(P1).max()
    np.testing.assert_allclose(inn1[:m], inn2[:m], rtol=1e-13)
    assert np.array_equal(P2, P2.T)


def test_lapack_sigma_points_equal_the_reference_and_fail_as_a_status():
    n = 24
    rng = np.random.default_rng(3)
    P = _random_pd(n, rng)
    x = rng.standard_normal(n)
    _, _, lam = merwe_weights(n, 0.5, 2.0, 0.0)
    S1, S2 = np.empty((2 * n + 1, n)), np.empty((2 * n + 1, n))
    assert sigma_points_nb(x, P, lam, np.empty((n, n)), S1)
    assert sigma_points_lapack_nb(x, P, lam, np.empty((n, n)), S2)
    assert np.abs(S1 - S2).max() < 1e-14
    bad = P.copy()
    bad[3, 3] = -1.0
    assert not sigma_points_lapack_nb(x, bad, lam, np.empty((n, n)), S2)
    bad[3, 3] = np.nan
    assert not sigma_points_lapack_nb(x, bad, lam, np.empty((n, n)), S2)


@pytest.fixture(scope="module")
def vdm():
    return VDM(load_airframe(default_xml()))


def test_specific_force_is_the_vdm_force(vdm):
    """The force row's model equals :mod:`man_sim.nav.vdm`'s force/moment model over mass."""
    from tests.reference import forces_moments

    af = vdm.airframe
    V, a, b, p, q, r = 24.0, 0.07, -0.03, 0.1, -0.05, 0.2
    u, v, w = V * math.cos(a) * math.cos(b), V * math.sin(b), V * math.sin(a) * math.cos(b)
    Vv, al, be, sa, ca = air_data_nb(u, v, w)
    assert (Vv, al, be) == pytest.approx((V, a, b), rel=1e-14)
    f = specific_force_nb(vdm.cv, vdm.pv, 1.1, Vv, al, be, sa, ca, p, q, r, 0.02, -0.01, 0.03, 0.4)
    fm = forces_moments(af, V, a, b, p, q, r, 0.02, -0.01, 0.03, 0.4, 1.1)[0]
    ref = np.array([fm[0] + fm[6], fm[1], fm[2]]) / af.mass
    np.testing.assert_allclose(f, ref, rtol=1e-12)


def test_angular_accel_is_eulers_equation_of_the_vdm_moment(vdm):
    """The moment rows' model: ω̇ = J⁻¹(M − ω × Jω), M the VDM's aerodynamic moment (the
    reference implementation's), J the file's inertia with its product J_xz."""
    from man_sim.nav.strapdown import angular_accel_nb
    from tests.reference import forces_moments

    af = vdm.airframe
    V, a, b, p, q, r = 24.0, 0.07, -0.03, 0.1, -0.05, 0.2
    got = angular_accel_nb(
        vdm.cv,
        vdm.pv,
        vdm.J.ravel(),
        vdm.Jinv.ravel(),
        1.1,
        V,
        a,
        b,
        math.sin(a),
        math.cos(a),
        p,
        q,
        r,
        0.02,
        -0.01,
        0.03,
    )
    fm = forces_moments(af, V, a, b, p, q, r, 0.02, -0.01, 0.03, 0.4, 1.1)[0]
    J = np.asarray(af.inertia)
    w = np.array([p, q, r])
    ref = np.linalg.solve(J, np.asarray(fm[3:6]) - np.cross(w, J @ w))
    assert J[0, 2] != 0
    np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_moment_sigma_is_the_rss_of_the_moment_terms_and_the_damping(vdm):
    """σ_c of the moment rows: each coefficient perturbed alone by ε, the RSS of the ω̇ changes
    through J⁻¹'s diagonal equals ε·σ_c; the damping is ∂ω̇_i/∂ω_i of the diagonal terms."""
    from man_sim.nav.strapdown import angular_accel_nb, moment_sigma_nb

    V, a, b, p, q, r, de, da, dr, rho = 25.0, 0.05, 0.02, 0.1, 0.05, -0.1, -0.03, 0.01, 0.02, 1.1
    Jd = np.diag(np.diag(vdm.J)).ravel()  # the diagonal inertia the σ is defined through
    Jdi = np.linalg.inv(np.diag(np.diag(vdm.J))).ravel()
    out = np.array(moment_sigma_nb(vdm.cv, vdm.pv, Jdi, rho, V, a, b, p, q, r, de, da, dr))

    def wdot(cv, p=p, q=q, r=r):
        return np.array(
            angular_accel_nb(
                cv, vdm.pv, Jd, Jdi, rho, V, a, b, math.sin(a), math.cos(a), p, q, r, de, da, dr
            )
        )

    w0, eps, acc = wdot(vdm.cv), 0.1, np.zeros(3)
    for j in range(14, 30):
        cv = vdm.cv.copy()
        cv[j] *= 1 + eps
        acc += (wdot(cv) - w0) ** 2
    np.testing.assert_allclose(eps * out[:3], np.sqrt(acc), rtol=1e-10)
    # damping: the aerodynamic part of ∂ω̇_i/∂ω_i (the gyroscopic term ω × Jω taken out)
    h = 1e-6
    for i, cl in enumerate((16, 22, 27)):
        cv = vdm.cv.copy()
        cv[cl] = 0.0
        rates = [p, q, r]
        up = list(rates)
        up[i] += h
        num = (wdot(vdm.cv, *up) - wdot(vdm.cv, *rates))[i] - (wdot(cv, *up) - wdot(cv, *rates))[i]
        assert abs(num / h) == pytest.approx(out[3 + i], rel=1e-5), i


def test_force_sigma_is_the_rss_of_the_coefficient_terms(vdm):
    """σ_c: perturb each coefficient alone by ε and take the RSS of the force changes; the
    force is linear in the coefficients, so this equals ε·σ_c exactly."""
    V, a, b, p, q, r, de, da, dr, rho = 25.0, 0.05, 0.02, 0.1, 0.05, -0.1, -0.03, 0.01, 0.02, 1.1
    ca, sa = math.cos(a), math.sin(a)
    s = np.array(force_sigma_nb(vdm.cv, vdm.pv, rho, V, a, b, sa, ca, p, q, r, de, da, dr))
    f0 = np.array(specific_force_nb(vdm.cv, vdm.pv, rho, V, a, b, sa, ca, p, q, r, de, da, dr, 0.5))
    eps, acc = 0.1, np.zeros(3)
    for j in range(len(vdm.cv)):
        cv = vdm.cv.copy()
        cv[j] *= 1 + eps
        f = np.array(specific_force_nb(cv, vdm.pv, rho, V, a, b, sa, ca, p, q, r, de, da, dr, 0.5))
        acc += (f - f0) ** 2
    np.testing.assert_allclose(eps * s, np.sqrt(acc), rtol=1e-10)
    assert s[2] > 0.5  # lift dominates the z row: q̄S/m·CL ≈ g


def test_wind_sensitivities():
    """Level flight north at 25 m/s, body = NED: ∂V/∂w_N = −1, ∂α/∂w_D = −1/V,
    ∂β/∂w_E = −1/V (the squared sums the kernel adds to R without wind states)."""
    vd = VDM(load_airframe(default_xml()))
    c = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    out = np.zeros(6)
    wind_sensitivity(c, 25.0, 0.0, 0.0, vd.cv, vd.pv, 1.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, out)
    assert out[3] == pytest.approx(1.0, rel=0.05)
    assert out[4] == pytest.approx(1.0 / 25.0**2, rel=0.1)
    assert out[5] == pytest.approx(1.0 / 25.0**2, rel=0.1)
    assert out[2] > out[1] > 0  # lift is the most wind-sensitive force


def test_derived_tuning_follows_the_error_model():
    """Q and R from the grade, the sensors and what the filter is told (module docstring of
    :mod:`man_sim.nav.tuning`)."""
    from man_sim.nav.tuning import (
        FORCE_FLOOR,
        MECH_ARW,
        MECH_VRW,
        TURB_FRACTION,
        Expectation,
        carried,
        derive,
    )
    from man_sim.sensors import SensorConfig, resolve_grade

    g = resolve_grade("industrial")
    full, base = registry.get("full"), registry.get("baseline")
    dt = 0.01
    calm = Expectation()
    t = derive(full, g, SensorConfig(), calm, dt, 0.68, 400.0)
    lay = full.layout()
    assert t.q[L.ROLL] == pytest.approx((g.gyro.white**2 + MECH_ARW**2) * dt)
    assert t.q[L.VN] == pytest.approx((g.accel.white**2 + MECH_VRW**2) * dt)
    bg = lay.block("gyro_bias")
    sg = g.gyro
    assert t.q[bg][0] == pytest.approx((2 * sg.gm_sigma**2 / sg.bias_tau + sg.rrw**2) * dt)
    assert t.p0[bg][0] == pytest.approx(sg.turn_on_bias)
    assert t.tune[L.T_R_FX] == pytest.approx(g.accel.white**2 / dt + FORCE_FLOOR**2)
    assert t.tune[L.T_VDM_K] == 0 and t.tune[L.T_WIND_SIGMA2_K] == 0
    assert t.tune[L.T_R_TAS] == pytest.approx(SensorConfig().pitot.sigma ** 2)
    wind = Expectation(10.0, 8.5, (2.1, 1.5), (10.5, 4.0))
    tw = derive(full, g, SensorConfig(), wind, dt, 0.68, 400.0)
    assert tw.q[lay.block("wind")] == pytest.approx(
        (np.array([3 * 2.1**2 / 10.5] * 2 + [3 * 1.5**2 / 4.0]) + 1e-4) * dt
    )
    assert tw.tune[L.T_R_FZ] == pytest.approx(g.accel.white**2 / dt + FORCE_FLOOR**2)
    assert tw.tune[L.T_TURB_Z] == pytest.approx((TURB_FRACTION[2] * 2.1) ** 2)
    assert t.tune[L.T_TURB_Z] == 0  # calm air: no sub-step turbulence
    assert tw.tune[L.T_VDM_K] == pytest.approx(0.1**2 * 2 * 10.0 / dt)
    assert tw.tune[L.T_WIND_SIGMA2_K] == 0  # full estimates the wind
    # told of turbulence, the filter carries the mean wind m and its wind is m + a Gauss-Markov
    # turbulence of Dryden's σ, τ; told calm air it carries no mean and its wind is a constant
    fw = carried(full, SensorConfig(), wind)
    assert fw.has("wind_mean") and not carried(full, SensorConfig(), calm).has("wind_mean")
    assert not carried(base, SensorConfig(), wind).has("wind_mean")  # it has no wind states
    tm = derive(fw, g, SensorConfig(), wind, dt, 0.68, 400.0)
    assert (tm.tune[L.T_WIND_GM_TAU_H], tm.tune[L.T_WIND_GM_TAU_V]) == (10.5, 4.0)
    assert (tm.tune[L.T_WIND_GM_VAR_H], tm.tune[L.T_WIND_GM_VAR_V]) == pytest.approx(
        (2.1**2, 1.5**2)
    )
    wm = fw.layout().block("wind_mean")
    np.testing.assert_allclose(tm.q[wm], 1e-4 * dt)
    np.testing.assert_allclose(tm.p0[wm], 10.0)  # a steady wind of unknown direction
    turb_only = Expectation(10.0, 0.0, (2.1, 1.5), (10.5, 4.0))  # turbulence, no steady wind
    np.testing.assert_allclose(
        derive(fw, g, SensorConfig(), turb_only, dt, 0.68, 400.0).p0[wm], 0.005
    )
    assert tw.tune[L.T_WIND_GM_TAU_H] == 0  # no mean block: no Gauss-Markov model
    assert t.tune[L.T_WIND_GM_TAU_H] == 0  # calm air
    tb = derive(base, g, SensorConfig(), wind, dt, 0.68, 400.0)
    assert tb.tune[L.T_WIND_SIGMA2_K] == pytest.approx(
        8.5**2 * 2 * 300 / dt + 2.1**2 * 2 * 10.5 / dt
    )
    # the lift-axis column of M_a: a consider block of the grade's σ in calm air, inert (a
    # numerical σ) for a filter told to expect turbulence
    sa = lay.block("accel_scale")
    np.testing.assert_allclose(t.p0[sa], [g.accel.misalignment] * 2 + [g.accel.scale_factor])
    assert np.all(tw.p0[sa] < 1e-9) and np.all(t.q[sa] < 1e-19)
    # the yaw is a consider state of the outage updates only in turbulence, and only without a
    # magnetometer (the strapdown module docstring, "Heading in the outage")
    assert t.tune[L.T_YAW_CONSIDER] == 0 and tw.tune[L.T_YAW_CONSIDER] == 0
    assert tb.tune[L.T_YAW_CONSIDER] == 1
    assert derive(base, g, SensorConfig(), calm, dt, 0.68, 400.0).tune[L.T_YAW_CONSIDER] == 0


def _ideal_run(arch, scenario="manoeuvres"):
    return run_one(RunKey(scenario, 0, arch, "ideal", 0.0, "calm"), Settings()).row


def test_ideal_imu_attitude_is_no_worse_than_ins_alone():
    """Issue 10, point 2: ideal IMU, exact VDM, exact start on the manoeuvring sortie (300 s):
    the strapdown filters' attitude error stays within 0.05° of INS alone's (final and max).
    The thesis formulation lags by up to ~2° here (``test_pipeline.py``). Measured: INS alone
    max 1.7e-6°; baseline and full below 0.01°."""
    ins = _ideal_run("ins")
    for arch in ("baseline", "full"):
        r = _ideal_run(arch)
        print(arch, {k: r[k] for k in ("att_err", "att_err_max", "vel_drift_max", "nees")})
        assert r["status"] == "ok"
        assert r["att_err"] <= ins["att_err"] + 0.05
        assert r["att_err_max"] <= ins["att_err_max"] + 0.05


def _exact_start(arch: str, imu: str, duration_s: float, told: str | None = None):
    """A truth-start strapdown problem on ``racetrack`` (seed 0, calm air, GPS denied): the
    nav inputs of the ``imu`` grade, the architecture, its derived tuning for the ``told``
    grade (default ``imu``) and x0 = the truth at t = 0. Returns (inp, a, tun, x0)."""
    from man_sim.nav.tuning import Expectation, derive
    from man_sim.sensors import SensorConfig, resolve_grade
    from man_sim.study.inputs import nav_inputs
    from man_sim.study.pipeline import sensors_for, truth_for

    key = RunKey("racetrack", 0, "ins", imu, 0.0, "calm")
    st = Settings(duration_s=duration_s)
    _, truth, _ = truth_for(key, st)
    inp = nav_inputs(truth, sensors_for(key, st))
    a = registry.get(arch)
    tun = derive(
        a,
        resolve_grade(told or imu),
        SensorConfig(),
        Expectation(gps_start=False),
        0.01,
        inp.truth9[0, 0],
        inp.truth9[0, 2],
    )
    x0 = np.zeros(a.n)
    x0[:9] = inp.truth9[0]
    return inp, a, tun, x0


def test_consider_blocks_are_frozen_after_the_outage():
    """A consider block keeps its mean and its own covariance block through every update once
    frozen (Schmidt): with t_consider at the start, the IMU error states of ``baseline`` stay
    at x0 and their covariance grows by Q alone."""
    from man_sim.nav.man import StrapdownInputs, run_strapdown

    inp, a, tun, x0 = _exact_start("baseline", "industrial", 5)
    si = StrapdownInputs(inp.t, inp.dv, inp.dth, inp.controls, inp.rho)
    res = run_strapdown(
        si, "baseline", load_airframe(default_xml()), x0, tun.p0**2, tun, t_consider=-math.inf
    )
    assert res.status == "ok"
    c = a.layout().consider_mask().astype(bool)
    assert np.all(res.x[:, c] == x0[c])
    k = len(inp.t) - 1
    np.testing.assert_allclose(res.P_diag[-1, c], tun.p0[c] ** 2 + k * tun.q[c], rtol=1e-9)
    assert np.any(res.x[-1, :9] != x0[:9])  # the estimated states did move


def test_yaw_is_a_consider_state_of_the_outage_updates_when_told():
    """With ``yaw_consider`` set, no update after the outage moves the yaw's variance (Schmidt:
    its mean and own variance are kept, the cross terms updated), so σ_ψ only grows; before the
    outage, and without the flag, the force rows do reduce it."""
    import dataclasses

    from man_sim.nav.man import StrapdownInputs, run_strapdown

    inp, a, tun, x0 = _exact_start("baseline", "industrial", 6)
    si = StrapdownInputs(inp.t, inp.dv, inp.dth, inp.controls, inp.rho)
    af = load_airframe(default_xml())
    P0 = tun.p0**2
    P0[L.YAW] = math.radians(3.0) ** 2  # room for the rows to act on
    k2 = int(np.searchsorted(inp.t, 2.0))

    def dvar(flag):
        tu = tun.tune.copy()
        tu[L.T_YAW_CONSIDER] = flag
        res = run_strapdown(
            si, "baseline", af, x0, P0, dataclasses.replace(tun, tune=tu), t_consider=2.0
        )
        assert res.status == "ok"
        return res.P_diag[:, L.YAW]

    on, off = dvar(1.0), dvar(0.0)
    assert np.all(np.diff(on[k2:]) >= 0.0)  # after the outage the yaw variance never shrinks
    assert np.any(np.diff(on[: k2 - 1]) < 0.0)  # ... before it the updates do reduce it
    assert np.array_equal(on[:k2], off[:k2])
    assert off[-1] < on[-1] * 0.999  # without the flag they go on reducing it after it


def test_always_consider_blocks_are_frozen_from_the_start():
    """The accelerometer lift-axis block (``ALWAYS_CONSIDER``) is never updated, even before the
    outage, while the other consider blocks are estimated until it and frozen after it."""
    from man_sim.nav.man import StrapdownInputs, run_strapdown

    inp, a, tun, x0 = _exact_start("baseline", "consumer", 4)
    lay = a.layout()
    si = StrapdownInputs(inp.t, inp.dv, inp.dth, inp.controls, inp.rho)
    res = run_strapdown(
        si, "baseline", load_airframe(default_xml()), x0, tun.p0**2, tun, t_consider=2.0
    )
    assert res.status == "ok"
    sa, ba = lay.block("accel_scale"), lay.block("accel_bias")
    assert np.all(res.x[:, sa] == 0.0)
    np.testing.assert_allclose(
        res.P_diag[-1, sa], tun.p0[sa] ** 2 + (len(inp.t) - 1) * tun.q[sa], rtol=1e-9
    )
    k2 = int(np.searchsorted(inp.t, 2.0))
    assert np.any(res.x[k2 - 1, ba] != 0.0)  # estimated before the outage ...
    assert np.all(res.x[k2:, ba] == res.x[k2, ba])  # ... frozen from it on


def test_an_accel_scale_block_with_no_scale_error_does_not_bias_the_accel_bias():
    """The m_a block's force-row regressor is the point's own VDM F_z, not the measured f~_z:
    with the measured one the gain held the sample's noise, which the innovation holds too, and
    the accel-bias estimate ran away along the block's cross-covariances (automotive IMU: to
    50 mg). Here the IMU has a 20 mg z bias and white noise and *no* scale error, the filter is
    told the automotive grade's (m_a σ 0.3 %): its z-bias estimate must stay within 3σ."""
    from man_sim.nav.man import StrapdownInputs, run_strapdown
    from man_sim.nav.tuning import Expectation, derive
    from man_sim.sensors import SensorConfig, resolve_grade

    inp, a, tun, x0 = _exact_start("bias", "ideal", 60, told="automotive")
    g = resolve_grade("automotive")
    dt = 0.01
    rng = np.random.default_rng(3)
    b = np.array([0.0, 0.0, 0.02 * 9.80665])
    dv = inp.dv + b * dt + g.accel.white * math.sqrt(dt) * rng.standard_normal(inp.dv.shape)
    dv[0] = inp.dv[0]
    P0 = tun.p0**2  # navigation prior of a GPS start, so that the aiding has work to do
    P0[:9] = derive(a, g, SensorConfig(), Expectation(), dt, x0[0], x0[2]).p0[:9] ** 2
    si = StrapdownInputs(inp.t, dv, inp.dth, inp.controls, inp.rho)
    res = run_strapdown(si, "bias", load_airframe(default_xml()), x0, P0, tun)
    assert res.status == "ok"
    iz = a.layout().index("ba_z")
    err = res.x[::100, iz] - b[2]
    sig = np.sqrt(res.P_diag[::100, iz])
    print(
        "ba_z err (mg)",
        np.round(err[::10] / 9.80665e-3, 2),
        "3σ",
        np.round(3 * sig[-1] / 9.80665e-3, 2),
    )
    assert np.all(np.abs(err[5:]) <= 3 * sig[5:])


def test_divergence_is_a_status():
    from man_sim.nav.man import StrapdownInputs, run_strapdown

    inp, a, tun, x0 = _exact_start("full", "industrial", 3)
    dv = inp.dv.copy()
    dv[150] = np.nan
    si = StrapdownInputs(
        inp.t, dv, inp.dth, inp.controls, inp.rho, inp.tas, inp.alpha, inp.beta, inp.h
    )
    res = run_strapdown(si, "full", load_airframe(default_xml()), x0, tun.p0**2, tun)
    assert res.status == "diverged" and res.t_fail == pytest.approx(inp.t[150])
    assert np.isnan(res.x[-1]).all() and "t = 1.50 s" in res.message
    with pytest.raises(ValueError, match="thesis architecture"):
        run_strapdown(si, "thesis_baseline", load_airframe(default_xml()), x0, tun.p0**2, tun)


def _rows(arch, grade, wind, seeds, err=0.0):
    st = Settings()
    return [run_one(RunKey("racetrack_outage", s, arch, grade, err, wind), st).row for s in seeds]


@pytest.mark.slow
@pytest.mark.parametrize("grade", ["industrial", "tactical"])
@pytest.mark.parametrize("err", [0.0, 10.0])
def test_consistency_calm_air(grade, err):
    """Issue 10, point 3, on 3 of the consistency study's 10 seeds: baseline and full after a
    300 s outage in calm air, 0 and 10 % VDM error (told): NEES per state within [0.33, 3],
    ≥ 95 % of velocity and ≥ 90 % of attitude samples within ±3σ (worst axis)."""
    for arch in ("baseline", "full"):
        rows = _rows(arch, grade, "calm", range(3), err)
        assert all(r["status"] == "ok" for r in rows)
        nees = np.mean([r["nees"] for r in rows])
        print(arch, grade, err, round(nees, 3), [round(r["in3s_vel"], 3) for r in rows])
        assert 0.33 <= nees <= 3.0
        assert np.mean([r["in3s_vel"] for r in rows]) >= 0.95
        assert np.mean([r["in3s_att"] for r in rows]) >= 0.90


@pytest.mark.slow
@pytest.mark.parametrize("grade", ["consumer", "automotive", "tactical"])
def test_wind_architecture_attitude_in_moderate_wind(grade):
    """Issue 10, point 2 (was short): moderate wind, 10 seeds, ``wind`` (no air data, no
    magnetometer) ends the outage with less mean attitude error than INS alone. With NED states
    it did not (automotive 5.71° against 5.34°, tactical 0.367° against 0.293°), nor with the
    heading frame alone (consumer 19.0° against 18.0°): the yaw took a biased push from the
    lateral force row (``man_sim.nav.strapdown``, "Heading in the outage")."""
    from joblib import Parallel, delayed

    st = Settings(study_seed=2026)  # the seeds of ``studies/outage_wind.yaml``

    def runs(arch):
        keys = [RunKey("racetrack_outage", s, arch, grade, 0.0, "moderate") for s in range(10)]
        return [r.row for r in Parallel(n_jobs=2)(delayed(run_one)(k, st) for k in keys)]

    ins, rows = runs("ins"), runs("wind")
    assert all(r["status"] == "ok" for r in rows)
    a, b = np.mean([r["att_err"] for r in rows]), np.mean([r["att_err"] for r in ins])
    print(grade, "wind", round(a, 3), "ins", round(b, 3))
    assert a <= b


@pytest.mark.slow
def test_bias_architecture_attitude_in_calm_air_with_a_consumer_imu():
    """Issue 10, point 2 (was short): consumer IMU, calm air, 3 seeds — ``bias`` (accelerometer
    bias states updated in GPS denial) ends the outage with less attitude error than INS alone,
    and is not overconfident by orders of magnitude. Before the lift-axis block of M_a the
    accelerometer-bias states absorbed the scale-factor error of every turn: 16.8° against INS
    alone's 15.4° (10 seeds), NEES/state 912; with it 2.09°, 0.78 (``attitude_calm``)."""
    ins = _rows("ins", "consumer", "calm", range(3))
    rows = _rows("bias", "consumer", "calm", range(3))
    a, b = np.mean([r["att_err"] for r in rows]), np.mean([r["att_err"] for r in ins])
    nees = np.mean([r["nees"] for r in rows])
    print("bias", round(a, 3), "ins", round(b, 3), "nees", round(nees, 2))
    assert a <= b
    assert nees <= 10.0


@pytest.mark.slow
@pytest.mark.parametrize("wind", ["calm", "turbulence", "moderate"])
def test_full_never_worse_than_ins_alone(wind):
    """Issue 10, points 2 and 5, on 3 seeds: the full filter's mean velocity, horizontal,
    altitude and attitude error at the end of the outage are below INS alone's, for every grade."""
    for grade in ("consumer", "automotive", "industrial", "tactical"):
        ins = _rows("ins", grade, wind, range(3))
        full = _rows("full", grade, wind, range(3))
        for m in ("vel_drift", "hpos_drift", "alt_drift", "att_err"):
            a, b = np.mean([r[m] for r in full]), np.mean([r[m] for r in ins])
            print(grade, wind, m, round(a, 3), round(b, 3))
            assert a <= b, (grade, wind, m)


@pytest.mark.slow
@pytest.mark.parametrize("grade,nseed", [("automotive", 3), ("industrial", 3), ("tactical", 10)])
def test_no_default_architecture_worse_than_ins_in_wind(grade, nseed):
    """Issue 10, point 5: in moderate wind at 10 % VDM error no default-formulation
    architecture ends the outage with more mean velocity or horizontal drift than INS alone.
    The ``wind`` architecture (no air data) holds this only because its outage wind is bounded
    (a Gauss-Markov turbulence about the mean wind, :mod:`man_sim.nav.tuning`): as a random walk it
    reached 61 m/s against INS alone's 55 (automotive, 0 %). With the tactical IMU the
    architectures without an altimeter or a magnetometer barely aid (4.24 against 4.68 m/s over
    the issue's 10 seeds) and differ from INS alone mostly by their own GPS-phase calibration,
    so 3 seeds cannot tell them apart: that grade uses all 10."""
    from joblib import Parallel, delayed

    def runs(arch, err):
        st = Settings()
        keys = [RunKey("racetrack_outage", s, arch, grade, err, "moderate") for s in range(nseed)]
        return [r.row for r in Parallel(n_jobs=2)(delayed(run_one)(k, st) for k in keys)]

    ins = runs("ins", 0.0)
    for arch in registry.names("strapdown"):
        rows = runs(arch, 10.0)
        assert all(r["status"] == "ok" for r in rows), arch
        for m in ("vel_drift", "hpos_drift"):
            a, b = np.mean([r[m] for r in rows]), np.mean([r[m] for r in ins])
            print(grade, arch, m, round(a, 3), round(b, 3))
            assert a <= b, (grade, arch, m)


@pytest.mark.slow
def test_mean_wind_learned_with_gps_and_held_through_the_outage():
    """The wind as its mean plus a Gauss-Markov turbulence (:func:`man_sim.nav.strapdown.
    wind_pull`): over 60 s of GPS in moderate turbulence (Dryden σ_u ≈ 2.1 m/s, τ = L_u/V ≈
    10.5 s) the mean wind m is known to about σ√(2τ/T) ≈ 1.3 m/s, not better; through the
    outage only the INS (against the air data) observes it, so its σ shrinks slowly with a
    tactical IMU (to ≈ 0.6 m/s after 300 s) and never grows; its error at the outage and at the
    end lies within 3σ of the truth's mean wind over the outage; and the wind block does not
    make ``airspeed_altimeter`` worse. With the former model (a GM about a 20 s
    running mean whose error decayed in τ) the filter's outage wind was ±0.6 m/s of what it
    knew to ±1.3, and the wind block cost 81 → 122 m (tactical, 4 seeds)."""
    from man_sim.core.earth import radii
    from man_sim.study import navigation as nv
    from man_sim.study import pipeline as pl
    from man_sim.study.inputs import nav_inputs
    from man_sim.study.streams import sensors_for, truth_for

    st = Settings(study_seed=2026)
    aa = registry.get("airspeed_altimeter")
    hpos = {}
    for arch in (aa, aa.with_blocks("wind")):
        for seed in range(3):
            key = RunKey(
                "racetrack_outage",
                seed,
                arch,
                "tactical",
                0.0,
                "moderate",
                aiding="calibrated",
                truth="nonlinear",
            )
            spec = pl.resolve_run(key, st)
            _, truth, _ = truth_for(key, st)
            log = sensors_for(spec)
            inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
            s0 = nv.start_for(spec, inp, log)
            prob = nv.strapdown_problem(spec, inp, s0)
            res = prob.run()
            assert res.status == "ok"
            k0, t = s0.k0, inp.t
            la0, h0 = inp.truth9[k0, L.LAT], inp.truth9[k0, L.H]
            rn, re = radii(la0)
            d = (res.x[-1, :2] - inp.truth9[-1, :2]) * [rn + h0, (re + h0) * math.cos(la0)]
            hpos.setdefault(arch.n, []).append(float(np.hypot(*d)))
            if not prob.arch.has("wind"):
                continue
            lay = prob.arch.layout()
            im, iw = lay.block("wind_mean"), lay.block("wind")
            sig0 = np.sqrt(res.P_diag[k0, im])
            sig1 = np.sqrt(res.P_diag[-1, im])
            wt = np.c_[[np.interp(t, truth.col("t"), truth.col(c)) for c in ("wn", "we")]].T
            mean_out = wt[k0:].mean(axis=0)
            assert np.all((0.6 < sig0) & (sig0 < 2.5)), sig0
            assert np.all((0.3 * sig0 < sig1) & (sig1 <= 1.01 * sig0)), (sig0, sig1)
            assert np.all(np.abs(res.x[k0, im] - mean_out) < 3 * sig0), (res.x[k0, im], mean_out)
            assert np.all(np.abs(res.x[-1, im] - mean_out) < 3 * sig1), (res.x[-1, im], mean_out)
            err = (res.x[k0:, iw][:, :2] - wt[k0:]).mean(axis=0)
            assert np.all(np.abs(err) < 3 * sig0), err
            print(
                seed,
                "sigma_m",
                sig0.round(2),
                sig1.round(2),
                "m err",
                (res.x[k0, im] - mean_out).round(2),
                (res.x[-1, im] - mean_out).round(2),
            )
    a, b = (np.array(v) for v in hpos.values())
    print("hpos airspeed_altimeter", a.round(1), "with wind", b.round(1))
    assert b.mean() <= max(1.1 * a.mean(), a.mean() + 2 * np.std(b - a, ddof=1) / np.sqrt(3))


def test_the_moment_rows_reproduce_jsbsims_angular_acceleration(racetrack_truth, vdm):
    """A 0 % VDM reproduces JSBSim's moments: the moment rows' measurement (the central
    difference of the interval-mean rates, :func:`man_sim.nav.man.measurement_matrix`) against
    the VDM's ω̇ at the truth's t[k-1] (rate taken back by half the difference), over the calm
    racetrack. The residual is the floor the filter is told
    (:data:`man_sim.nav.tuning.MOMENT_FLOOR`): within 25 % of it per axis, and far below the
    signal (roll 1 rad/s² rms)."""
    from man_sim.nav.man import StrapdownInputs, measurement_matrix
    from man_sim.nav.strapdown import angular_accel_nb
    from man_sim.nav.tuning import MOMENT_FLOOR

    tr = racetrack_truth
    c = tr.col
    t = c("t")
    dth = np.c_[c("dthx"), c("dthy"), c("dthz")]
    dv = np.c_[c("dvx"), c("dvy"), c("dvz")]
    inp = StrapdownInputs(t, dv, dth, np.zeros((len(t), 4)), c("rho"))
    z = measurement_matrix(inp, t, dv)[:, L.M_MOMENT : L.M_MOMENT + 3]
    assert np.isnan(z[:2]).all() and np.isfinite(z[2:]).all()
    earth = np.c_[c("p"), c("q"), c("r")] - np.c_[c("p_i"), c("q_i"), c("r_i")]
    res = []
    for k in range(200, len(t), 3):
        j = k - 1
        w = dth[k] / (t[k] - t[k - 1]) - 0.5 * (t[k] - t[k - 1]) * z[k] + earth[j]
        a = c("alpha")[j]
        h = angular_accel_nb(
            vdm.cv,
            vdm.pv,
            vdm.J.ravel(),
            vdm.Jinv.ravel(),
            c("rho")[j],
            c("tas")[j],
            a,
            c("beta")[j],
            math.sin(a),
            math.cos(a),
            *w,
            c("de")[j],
            c("da")[j],
            c("dr")[j],
        )
        res.append(z[k] - np.array(h))
    rms = np.sqrt(np.mean(np.square(res), axis=0))
    sig = np.sqrt(np.mean(z[200:] ** 2, axis=0))
    print("residual rms", rms.round(4), "signal rms", sig.round(3))
    np.testing.assert_allclose(rms, MOMENT_FLOOR, rtol=0.25, atol=5e-4)
    assert np.all(rms < 0.2 * sig)
