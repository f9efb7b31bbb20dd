"""sin/cos shortcuts (man_sim.trig) equal libm to rounding, and the MAN kernel's sigma-point
trig and state-major VDM give the numbers of the plain per-point code."""

from __future__ import annotations

import math

import numpy as np

from man_sim.airframe import default_xml, load_airframe
from man_sim.nav.man import sigma_trig_nb
from man_sim.nav.ukf import merwe_weights, sigma_points_nb
from man_sim.nav.vdm import VDM, vdm_soa_work, vdm_step_nb, vdm_step_soa_nb
from man_sim.trig import D_MAX, sincos_near_nb, sincos_pm_nb, sincos_small_nb

EPS = np.finfo(float).eps


def test_series_within_one_ulp_of_libm():
    d = np.r_[np.linspace(-D_MAX, D_MAX, 40001), 1e-300, 0.0, -1e-12, 3e-9]
    for v in d:
        s, c = sincos_small_nb(float(v))
        assert abs(s - math.sin(v)) <= np.spacing(abs(math.sin(v))) or s == math.sin(v)
        assert abs(c - math.cos(v)) <= np.spacing(math.cos(v))


def test_near_and_pm_match_libm():
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(20000):
        a0 = rng.uniform(-4.0, 4.0)
        d = rng.uniform(-1.0, 1.0) * 10 ** rng.uniform(-9, 0)  # beyond D_MAX: libm fallback
        a = a0 + d
        s, c = sincos_near_nb(a, math.sin(a0), math.cos(a0), a - a0)
        worst = max(worst, abs(s - math.sin(a)), abs(c - math.cos(a)))
        sp, cp, sm, cm = sincos_pm_nb(math.sin(a0), math.cos(a0), d)
        worst = max(worst, abs(sp - math.sin(a0 + d)), abs(cm - math.cos(a0 - d)))
        worst = max(worst, abs(cp - math.cos(a0 + d)), abs(sm - math.sin(a0 - d)))
    assert worst <= 3 * EPS  # measured 1.0 eps


def _sigma(alpha):
    x = np.array([0.6853, -1.4011, 420.0, 20.0, -8.0, 0.5, 0.35, 0.06, 3.1, 0.2, -0.05, 0.1])
    A = np.diag([1e-11, 1e-11, 9.0, 1.0, 1.0, 0.5, 1e-2, 1e-2, 4e-2, 1e-2, 1e-2, 1e-2])
    A[3, 6] = A[6, 3] = 0.02
    Wm, Wc, lam = merwe_weights(12, alpha)
    U, S = np.empty((12, 12)), np.empty((25, 12))
    assert sigma_points_nb(x, A, lam, U, S)
    return x, U, S


def test_sigma_trig_equals_libm_at_sigma_points():
    for alpha in (1e-3, 0.5, 1.0):
        x, U, S = _sigma(alpha)
        TR = np.empty((8, 25))
        sigma_trig_nb(x, U, TR)
        ref = np.stack([np.sin(S[:, 0]), np.cos(S[:, 0])]
                       + sum(([np.sin(0.5 * S[:, j]), np.cos(0.5 * S[:, j])] for j in (6, 7, 8)),
                             []))  # fmt: skip
        # the sigma point is x ± U rounded; TR is of the exact sum: a few ulp of the angle
        assert np.abs(TR - ref).max() < 8 * EPS


def test_state_major_vdm_is_bit_identical_to_per_point():
    vdm = VDM(load_airframe(default_xml()))
    x, U, S = _sigma(0.5)
    u = np.array([-0.05, 0.01, 0.002, 0.6])
    wind = np.array([1.0, -2.0, 0.1])
    ref = np.empty_like(S)
    work = np.empty((2, 12))
    for s in range(25):
        vdm_step_nb(S[s], u, 1.19, wind, vdm.cv, vdm.pv, vdm.J, vdm.Jinv, 0.01, ref[s], work)
    XT = np.ascontiguousarray(S.T)
    T = np.empty((8, 25))
    for c, j in enumerate((6, 7, 8, 0)):
        T[2 * c], T[2 * c + 1] = np.sin(XT[j]), np.cos(XT[j])
    out = np.empty((12, 25))
    vdm_step_soa_nb(XT, T, u, 1.19, wind, vdm.cv, vdm.pv, vdm.J, vdm.Jinv, 0.01, out,
                    vdm_soa_work(25))  # fmt: skip
    assert np.array_equal(out.T, ref)
