"""Mission metrics of a return to launch through GPS denial (``man_sim/study/mission.py``, issue
22): each metric against a synthetic truth and estimate whose answer is known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from man_sim.core.earth import local_ne, radii
from man_sim.study.mission import circle_fit, rtl_metrics, wilson_interval

T_CUT = T_RTL = 120.0


def _sortie(offset=(0.0, 0.0), radius=150.0, wind=0.0, dt=0.1, duration=460.0):
    """(t, true_ne) of a sortie whose final 300 s are a clockwise orbit about ``offset`` flown
    at 25 m/s airspeed: with a ``wind`` (m/s, east) the ground speed varies round the circle
    (the time samples bunch on the upwind side) while the track stays the circle."""
    t = np.arange(0.0, duration + dt / 2, dt)
    ang = np.empty_like(t)
    a = 0.0
    for i in range(t.size):  # ground speed along the circle's tangent: 25 + wind·sin(course)
        ang[i] = a
        course = a + math.pi / 2
        a += (25.0 + wind * math.sin(course)) / radius * dt
    ne = np.column_stack([offset[0] + radius * np.cos(ang), offset[1] + radius * np.sin(ang)])
    ne[t < 160] = ne[t < 160] + np.array([700.0, 0.0])  # the transit: elsewhere
    return t, ne


def test_circle_fit_is_exact_on_an_arc():
    ang = np.linspace(0.3, 2.0, 50) ** 2  # a third of a circle, unevenly spaced
    pts = np.column_stack([-40.0 + 150 * np.cos(ang), 25.0 + 150 * np.sin(ang)])
    cn, ce, r = circle_fit(pts)
    assert (cn, ce, r) == pytest.approx((-40.0, 25.0, 150.0), abs=1e-8)


def test_miss_is_the_loiter_centre_distance_from_home():
    """An orbit about (40, 0) m gives a 40 m miss within 1 m, in wind too (where the time mean
    of the positions is off by metres)."""
    for wind in (0.0, 10.0):
        t, ne = _sortie(offset=(40.0, 0.0), wind=wind)
        m = rtl_metrics(t, ne, ne, T_CUT, T_RTL)
        assert m["rtl_miss_m"] == pytest.approx(40.0, abs=1.0), wind
        assert m["rtl_loiter_radius_m"] == pytest.approx(150.0, abs=1.0)
    w = t >= t[-1] - 300
    assert abs(np.hypot(*ne[w].mean(axis=0)) - 40.0) > 5.0  # the mean would miss by > 5 m
    t, ne = _sortie(offset=(0.0, -30.0))
    m = rtl_metrics(t, ne, ne, T_CUT, T_RTL, home_ne=(0.0, -30.0))
    assert m["rtl_miss_m"] == pytest.approx(0.0, abs=1e-6)


def test_linear_drift_crosses_150_m_at_150_s():
    """An estimate drifting east at 1 m/s from the cut: the error is t − t_cut, so it crosses
    150 m at 150 s and 300 m at 300 s; max and final error 340 m; fails at 150 m."""
    t, ne = _sortie()
    est = ne.copy()
    est[:, 1] += np.maximum(t - T_CUT, 0.0)
    m = rtl_metrics(t, ne, est, T_CUT, T_RTL)
    assert m["rtl_t150_s"] == pytest.approx(150.0, abs=0.11)
    assert m["rtl_t300_s"] == pytest.approx(300.0, abs=0.11)
    assert m["rtl_max_err_m"] == pytest.approx(340.0, abs=1e-6)
    assert m["rtl_final_err_m"] == pytest.approx(340.0, abs=1e-6)
    assert m["rtl_pass"] is False


def test_error_before_the_cut_does_not_count_and_never_is_nan():
    t, ne = _sortie()
    est = ne.copy()
    est[t < T_CUT, 0] += 1000.0  # a bad estimate before the cut
    est[t >= T_CUT, 0] += 20.0
    m = rtl_metrics(t, ne, est, T_CUT, T_RTL)
    assert m["rtl_max_err_m"] == pytest.approx(20.0)
    assert math.isnan(m["rtl_t150_s"]) and math.isnan(m["rtl_t300_s"])
    assert m["rtl_pass"] is True


def test_pass_flips_at_the_limit():
    """100 m of error after the cut and one sample of 150.5 m at t = 300 s: fails a 150 m limit
    (crossed 180 s after the cut), passes a 151 m one; the limit is inclusive."""
    t, ne = _sortie()
    est = ne.copy()
    est[t >= T_CUT, 1] += 100.0
    k = np.searchsorted(t, 300.0)
    est[k, 1] += 50.5
    m = rtl_metrics(t, ne, est, T_CUT, T_RTL)
    assert m["rtl_max_err_m"] == pytest.approx(150.5)
    assert m["rtl_pass"] is False and m["rtl_t150_s"] == pytest.approx(t[k] - T_CUT)
    assert rtl_metrics(t, ne, est, T_CUT, T_RTL, limit_m=151.0)["rtl_pass"] is True
    limit = m["rtl_max_err_m"]
    assert rtl_metrics(t, ne, est, T_CUT, T_RTL, limit_m=limit)["rtl_pass"] is True
    assert (
        rtl_metrics(t, ne, est, T_CUT, T_RTL, limit_m=np.nextafter(limit, 0))["rtl_pass"] is False
    )


def test_a_lost_estimate_fails():
    t, ne = _sortie()
    est = ne.copy()
    est[t >= 200, :] = np.nan
    m = rtl_metrics(t, ne, est, T_CUT, T_RTL)
    assert m["rtl_pass"] is False and math.isnan(m["rtl_max_err_m"])
    assert m["rtl_t150_s"] == pytest.approx(80.0, abs=0.11)


def test_inputs_are_checked():
    t, ne = _sortie()
    with pytest.raises(ValueError, match="est_ne"):
        rtl_metrics(t, ne, ne[:, :1], T_CUT, T_RTL)
    with pytest.raises(ValueError, match="true_ne"):
        rtl_metrics(t, ne[:-1], ne, T_CUT, T_RTL)
    with pytest.raises(ValueError, match=r"t must be \(n,\)"):
        rtl_metrics(t[:, None], ne, ne, T_CUT, T_RTL)
    with pytest.raises(ValueError, match="non-decreasing"):
        rtl_metrics(t[::-1], ne, ne, T_CUT, T_RTL)
    with pytest.raises(ValueError, match="t_cut"):
        rtl_metrics(t, ne, ne, 500.0, T_RTL)
    with pytest.raises(ValueError, match="t_rtl"):
        rtl_metrics(t, ne, ne, T_CUT, -1.0)
    with pytest.raises(ValueError, match="starts before the RTL"):
        rtl_metrics(t, ne, ne, T_CUT, 200.0)
    with pytest.raises(ValueError, match="fewer than 3"):
        rtl_metrics(t, ne, ne, T_CUT, T_RTL, loiter_s=0.1)


def test_wilson_interval():
    lo, hi = wilson_interval(8, 10)
    # closed form: (p + z²/2n ± z √(p(1−p)/n + z²/4n²)) / (1 + z²/n)
    z, p, n = 1.959963984540054, 0.8, 10
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    assert (lo, hi) == pytest.approx((c - h, c + h), abs=1e-12)
    assert wilson_interval(0, 5)[0] == pytest.approx(0.0, abs=1e-12)
    assert wilson_interval(5, 5)[1] == pytest.approx(1.0)
    assert wilson_interval(8, 10, level=0.5)[1] < hi
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def test_local_ne_is_the_guidance_map():
    lat0, lon0, h0 = math.radians(39.0995), math.radians(-80.414), 309.0
    rn, re = radii(lat0)
    lat = lat0 + np.array([0.0, 700.0, -50.0]) / (rn + h0)
    lon = lon0 + np.array([0.0, 0.0, 30.0]) / ((re + h0) * math.cos(lat0))
    n, e = local_ne(lat, lon, lat0, lon0, h0)
    assert n == pytest.approx([0.0, 700.0, -50.0], abs=1e-9)
    assert e == pytest.approx([0.0, 0.0, 30.0], abs=1e-9)
    _, e = local_ne(lat0, -math.pi + 1e-6, lat0, math.pi - 1e-6)  # across the antimeridian
    assert e == pytest.approx(2e-6 * re * math.cos(lat0))
