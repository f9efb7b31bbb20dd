"""The numba MAN UKF equals filterpy's UnscentedKalmanFilter on the same nonlinear model.

Equivalence is measured per state in units of the filter's own standard deviation,
``|x_kernel − x_filterpy| / sqrt(P_filterpy,ii)`` (yaw difference wrapped), max over 100 steps
and the 12 states, and ``|ΔP_ii| / P_ii`` for the covariance diagonal. σ is the scale on which
two filters are "the same estimate"; it also puts lat/lon (rad, σ ≈ 3e-7) and velocity (m/s)
on one footing. (Relative to each state's magnitude the differences are ≤ 3e-10 — east
velocity, which passes near zero — and ~1e-14 for lat/lon: that norm meets 1e-9, but it would
let 1e-9 of latitude be 6 m, so it is not the one asserted.)

On a well-conditioned nonlinear model (two coupled Van der Pol oscillators, nonlinear h) the
same kernels equal filterpy's unmodified UnscentedKalmanFilter to ~1e-13 σ over 100 steps
(``test_ukf_kernels_equal_filterpy_1e9``): the 1e-9 criterion holds for the UKF itself; on the
MAN model the agreement is bounded by that model's round-off, as follows.

1e-9 σ cannot be met by any implementation that does not repeat filterpy's rounding bit for
bit: filterpy against *itself* with a 1-ulp change of x0 (or P0) differs by 2-6e-8 σ after
100 steps (measured, not asserted: it is filterpy's round-off, not man-sim's), and
perturbations from 1 ulp up to 1e-11 relative all land on that same level — it is the
filter's own round-off noise, not a smooth sensitivity. It comes from (a) the
pseudo-measurements, differences of O(25 m/s) and O(3 rad) one-step predictions resolving
1e-4 m/s and 1e-5 rad (≈ 10 significant digits), whose relative error is magnified by cond(S)
and by innovations of up to 30 σ in this start-off-truth case, and (b) lat/lon in absolute
radians: 1 ulp of longitude (2.2e-16 rad = 1.4 nm) is 7e-10 of σ_lon = 2 m, summed
with |W0| = 3 (α = 0.5) every step with no measurement to pull it back — lat/lon carry the
largest σ-normalised differences (25-100 ulp of lat/lon, i.e. 0.05-0.12 µm, after 100 steps).
"""

from __future__ import annotations

import numpy as np
import pytest

from man_sim.core.airframe import default_xml, load_airframe
from man_sim.core.attitude import wrap_pi_exact, wrap_pi_exact_nb, wrap_pi_nb
from man_sim.nav.man import filterpy_reference, run_man
from man_sim.nav.tuning import thesis_tuning as tuning
from man_sim.nav.ukf import (
    cho_solve_nb,
    cholesky_upper_lapack_nb,
    cholesky_upper_nb,
    merwe_weights,
    sigma_points_nb,
)
from tests.conftest import inputs_from_truth

X_COLS = ["lat", "lon", "h", "vn", "ve", "vd", "roll", "pitch", "yaw", "p_i", "q_i", "r_i"]
NK = 101
P0 = np.array([1e-13, 1e-13, 4, 0.25, 0.25, 0.25, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4])


@pytest.fixture(scope="module")
def short_truth():
    from man_sim.flight.scenario import load_scenario
    from man_sim.flight.sortie import fly

    sc, p = load_scenario("racetrack")
    sc = sc.model_copy(update={"duration_s": 3.0})
    return fly(sc, 0, sc.aircraft_xml(p))


@pytest.fixture(scope="module")
def case(short_truth):
    tr = short_truth
    inp = _inputs(tr)
    af = load_airframe(default_xml()).perturbed(10, "all_plus")
    x0 = tr.data.loc[0, X_COLS].to_numpy(float).copy()
    x0[3] += 0.5  # start off the truth so that the updates do real work
    x0[7] += 0.01
    q, r = tuning("man-sim", tr.dt)
    return inp, af, x0, q, r


def _inputs(tr):
    d = tr.data
    n = len(d)
    g = np.random.default_rng(5)
    dv = d[["dvx", "dvy", "dvz"]].to_numpy() + 2e-4 * g.standard_normal((n, 3))
    gyro = d[["dthx", "dthy", "dthz"]].to_numpy() / tr.dt + 3e-3 * g.standard_normal((n, 3))
    return inputs_from_truth(
        tr,
        gyro=gyro,
        dv=dv,
        tas=d.tas.values + 0.3 * g.standard_normal(n),
        alpha=d.alpha.values + 0.01 * g.standard_normal(n),
        beta=d.beta.values + 0.01 * g.standard_normal(n),
        h=d.h.values + g.standard_normal(n),
    )


def _head(inp, nk):
    return type(inp)(*(None if a is None else a[:nk] for a in vars(inp).values()))


def _reference(arch, af, x0, P0_, q, r, inp, alpha):
    step = filterpy_reference(arch, af, x0, P0_, q, r, alpha=alpha)
    xs, ps = [], []
    for k in range(1, NK):
        ukf = step(k, inp)
        xs.append(ukf.x.copy())
        ps.append(np.diag(ukf.P).copy())
    return np.array(xs), np.array(ps)


def _sigma_err(xa, xb, pb):
    """Per-state max over steps of |xa − xb| / sqrt(P_b,ii), yaw difference wrapped."""
    dx = xa - xb
    dx[:, 8] = (dx[:, 8] + np.pi) % (2 * np.pi) - np.pi
    return (np.abs(dx) / np.sqrt(pb)).max(axis=0)


def test_weights_cholesky_sigma_points():
    import scipy.linalg
    from filterpy.kalman import MerweScaledSigmaPoints

    # the weights are filterpy's; man-sim's own part is λ, which the kernels scale the sigma
    # points with: it must be the λ of those weights (van der Merwe 2004, eq. 3.12)
    for alpha, beta, kappa in ((1e-3, 2.0, 0.0), (0.5, 2.0, 0.0), (1.0, 0.0, 3.0 - 12)):
        Wm, Wc, lam = merwe_weights(12, alpha, beta, kappa)
        assert Wm.shape == Wc.shape == (25,)
        assert Wm[0] == pytest.approx(lam / (12 + lam), rel=1e-12)
        assert Wc[0] == pytest.approx(lam / (12 + lam) + 1 - alpha**2 + beta, rel=1e-12)
        np.testing.assert_allclose(Wm[1:], 1 / (2 * (12 + lam)), rtol=1e-12)
    # upper factor as scipy.linalg.cholesky (filterpy's sqrt), reading only the upper triangle
    g = np.random.default_rng(1)
    B = g.standard_normal((12, 12))
    A = B @ B.T + 12 * np.eye(12)
    U = A.copy()
    U[np.tril_indices(12, -1)] = np.nan  # must not be read
    assert cholesky_upper_nb(U, 12)
    Us = scipy.linalg.cholesky(A)
    assert np.abs(np.triu(U) - Us).max() < 1e-14 * np.abs(Us).max()
    assert not cholesky_upper_nb(np.array([[1.0, 2.0], [2.0, 1.0]]), 2)
    assert not cholesky_upper_nb(np.array([[np.nan, 0.0], [0.0, 1.0]]), 2)
    # sigma points as MerweScaledSigmaPoints(…).sigma_points(x, P)
    x = g.standard_normal(12)
    for alpha in (1e-3, 0.5):
        Wm, Wc, lam = merwe_weights(12, alpha)
        S = np.empty((25, 12))
        assert sigma_points_nb(x, A, lam, np.empty((12, 12)), S)
        ref = MerweScaledSigmaPoints(12, alpha, 2.0, 0.0).sigma_points(x, A)
        assert np.abs(S - ref).max() < 1e-13 * np.abs(ref).max()


def test_cholesky_lapack_and_solve_one_convention():
    """The LAPACK factor is the loop factor (upper, UᵀU = A, A's upper triangle read) to
    rounding, and cho_solve_nb solves A X = B with it."""
    import scipy.linalg

    g = np.random.default_rng(3)
    for n in (1, 6, 13, 29):
        B = g.standard_normal((n, n))
        A = B @ B.T + n * np.eye(n)
        U1, U2 = A.copy(), A.copy()
        U1[np.tril_indices(n, -1)] = np.nan  # not read
        U2[np.tril_indices(n, -1)] = np.nan  # not read (becomes 0)
        assert cholesky_upper_nb(U1, n) and cholesky_upper_lapack_nb(U2, n)
        assert np.abs(np.triu(U1) - U2).max() < 1e-14 * np.abs(U2).max()
        assert (np.tril(U2, -1) == 0).all()
        Bm = g.standard_normal((n, 7))
        X = np.empty_like(Bm)
        cho_solve_nb(U2, n, Bm, X, np.empty(7))
        ref = scipy.linalg.cho_solve((scipy.linalg.cholesky(A), False), Bm)
        assert np.abs(X - ref).max() < 1e-12 * np.abs(ref).max()
    bad = np.array([[1.0, 2.0], [2.0, 1.0]])
    assert not cholesky_upper_lapack_nb(bad.copy(), 2)
    assert not cholesky_upper_lapack_nb(np.array([[np.inf, 0.0], [0.0, 1.0]]), 2)


def test_wrap_angle():
    a = np.array([-np.pi, -3.0, -1e-7, 0.0, 2e-9, 3.0, np.nextafter(np.pi, 0)])
    for v in a:  # in range: returned exactly
        assert wrap_pi_exact_nb(v) == v and wrap_pi_exact(float(v)) == v
    for v in (np.pi, 3.5, -3.5, 7.0, -20.0, 1e3):  # out of range: as wrap_pi_nb
        assert wrap_pi_exact_nb(v) == wrap_pi_nb(v) == wrap_pi_exact(v)
    assert np.array_equal(wrap_pi_exact(np.r_[a, 7.0]), np.r_[a, wrap_pi_nb(7.0)])


@pytest.mark.parametrize(
    "arch", ["thesis_baseline", "thesis_airspeed", "thesis_altimeter", "thesis_airspeed_altimeter"]
)
def test_equals_filterpy_100_steps(case, arch):
    inp, af, x0, q, r = case
    res = run_man(_head(inp, NK), arch, af, x0, P0, q=q, r=r, alpha=0.5)
    assert res.status == "ok"
    xs, ps = _reference(arch, af, x0, P0, q, r, inp, 0.5)
    err = _sigma_err(res.x[1:NK], xs, ps)
    err_p = (np.abs(res.P_diag[1:NK] - ps) / ps).max()
    print(
        f"{arch}: max |x - x_fp|/sigma = {err.max():.2e} (lat/lon {err[:2].max():.2e}, "
        f"others {err[2:].max():.2e}); max |dP_ii|/P_ii = {err_p:.2e}"
    )
    assert np.abs(res.x[NK - 1, 3:6] - x0[3:6]).max() > 0.1  # the filter moved
    # measured (α = 0.5): 2.2-9.6e-8 σ overall (lat/lon), ≤ 5.7e-9 σ for h…r, P 5e-11-8e-10;
    # filterpy's own 1-ulp floor (x0 or P0 moved by 1 ulp, filterpy against filterpy) was
    # 2.6-5.9e-8 σ when last measured. The bounds sit at that floor's level, the tightest that
    # the model's round-off allows; the same UKF kernels meet 1e-13 σ on a well-conditioned
    # model: test_ukf_kernels_equal_filterpy_1e9 below.
    assert err.max() < 1e-7
    assert err[2:].max() < 3e-8
    assert err_p < 1e-8


def test_equals_filterpy_default_alpha(case):
    """α = 1e-3 (the default): W0 = 1 − 1/α² ≈ −1e6, so the weighted sums cancel 6 digits and
    filterpy's own 1-ulp floor is ~1e-2 σ after 100 steps; measured kernel vs filterpy
    1.3-1.5e-2 σ, floor 0.7-1.0e-2 σ."""
    inp, af, x0, q, r = case
    res = run_man(_head(inp, NK), "thesis_baseline", af, x0, P0, q=q, r=r)
    xs, ps = _reference("thesis_baseline", af, x0, P0, q, r, inp, 1e-3)
    err = _sigma_err(res.x[1:NK], xs, ps).max()
    print(f"alpha = 1e-3: max |x - x_fp|/sigma = {err:.2e}")
    assert err < 0.1


def test_missing_air_data_rows(case):
    """A step without an air-data sample uses the other rows only: an airspeed architecture
    with no airspeed samples is exactly the baseline (altimeter) one."""
    inp, af, x0, q, r = case
    sub = _head(inp, 40)
    ref = {
        a: run_man(sub, a, af, x0, P0, q=q, r=r, alpha=0.5)
        for a in ("thesis_baseline", "thesis_altimeter")
    }
    for arch, same in (
        ("thesis_airspeed", "thesis_baseline"),
        ("thesis_airspeed_altimeter", "thesis_altimeter"),
    ):
        no_air = _head(inp, 40)
        no_air.tas = np.full(40, np.nan)
        res = run_man(no_air, arch, af, x0, P0, q=q, r=r, alpha=0.5)
        assert np.array_equal(res.x, ref[same].x) and np.isnan(res.innov[1:, 9:12]).all()
    # gaps: NaN rows only where the sample is missing
    gap = _head(inp, 40)
    gap.h = gap.h.copy()
    gap.h[10:20] = np.nan
    res = run_man(gap, "thesis_airspeed_altimeter", af, x0, P0, q=q, r=r, alpha=0.5)
    assert res.status == "ok"
    assert np.isnan(res.innov[10:20, 12]).all() and np.isfinite(res.innov[20:, 12]).all()
    assert np.isfinite(res.innov[1:, :12]).all()


# --- the generic UKF machinery against filterpy on a well-conditioned nonlinear model -------
# The MAN comparison above is limited by the MAN model's own round-off floor; on a model whose
# arithmetic is well conditioned the same kernels (sigma_points_nb, unscented_mean_cov_nb,
# ukf_update_nb — exactly what man_steps calls) equal filterpy to 1e-9 σ and far below.
def _vdp_f(x, dt):
    """Two coupled Van der Pol oscillators, one RK2 step (nonlinear f)."""

    def d(y):
        return np.array(
            [
                y[1],
                1.5 * (1 - y[0] ** 2) * y[1] - y[0] + 0.3 * y[2],
                y[3],
                0.8 * (1 - y[2] ** 2) * y[3] - 2.0 * y[2] + 0.2 * y[0] * y[1],
            ]
        )

    return x + dt * d(x + 0.5 * dt * d(x))


def _vdp_h(x):
    return np.array([x[0], x[0] * x[2], np.sin(x[1]), x[3] ** 2 + x[1]])


@pytest.mark.parametrize("alpha", [0.5, 1.0])
def test_ukf_kernels_equal_filterpy_1e9(alpha):
    from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

    from man_sim.nav.ukf import ukf_update_nb, unscented_mean_cov_nb, update_work

    n, m, dt = 4, 4, 0.05
    rng = np.random.default_rng(11)
    q = np.array([1e-4, 4e-4, 1e-4, 4e-4])
    r = np.array([0.01, 0.02, 0.01, 0.05])
    xt = np.array([1.0, 0.0, -0.5, 0.3])
    zs = []
    for _ in range(100):
        xt = _vdp_f(xt, dt) + np.sqrt(q) * rng.standard_normal(n)
        zs.append(_vdp_h(xt) + np.sqrt(r) * rng.standard_normal(m))
    x0, P0 = np.array([0.8, 0.2, -0.3, 0.0]), np.diag([0.1, 0.1, 0.1, 0.1])

    pts = MerweScaledSigmaPoints(n, alpha=alpha, beta=2.0, kappa=0.0)
    ukf = UnscentedKalmanFilter(dim_x=n, dim_z=m, dt=dt, fx=_vdp_f, hx=_vdp_h, points=pts)
    ukf.x, ukf.P, ukf.Q, ukf.R = x0.copy(), P0.copy(), np.diag(q), np.diag(r)
    Wm, Wc, lam = merwe_weights(n, alpha)
    x, P = x0.copy(), P0.copy()
    U, S, Sf, D = (
        np.empty((n, n)),
        np.empty((2 * n + 1, n)),
        np.empty((2 * n + 1, n)),
        np.empty((2 * n + 1, n)),
    )
    work, innov = update_work(n, m), np.empty(m)
    ex, ep = 0.0, 0.0
    for z in zs:
        ukf.predict()
        assert sigma_points_nb(x, P, lam, U, S)
        for i in range(2 * n + 1):
            Sf[i] = _vdp_f(S[i], dt)
        unscented_mean_cov_nb(Wm, Wc, Sf, -1, x, P, D, q)
        # filterpy 2.0 re-draws the sigma points from (x⁻, P⁻) at the end of predict() and
        # runs h on those (the MAN kernel keeps the propagated ones; see filterpy_reference)
        assert sigma_points_nb(x, P, lam, U, S)
        Hz = np.array([_vdp_h(s) for s in S])
        assert ukf_update_nb(x, P, S - x, Hz, m, z, r, Wm, Wc, work, innov)
        ukf.update(z)
        sig = np.sqrt(np.diag(ukf.P))
        ex = max(ex, (np.abs(x - ukf.x) / sig).max())
        ep = max(ep, (np.abs(P - ukf.P) / np.sqrt(np.outer(np.diag(ukf.P), np.diag(ukf.P)))).max())
    print(f"alpha={alpha}: max |x - x_fp|/sigma = {ex:.2e}, max |dP|/sqrt(Pii Pjj) = {ep:.2e}")
    assert ex < 1e-9 and ep < 1e-9
