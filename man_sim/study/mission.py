"""Mission metrics of a return to launch through GPS denial (issue 22), after ArduPilot's
``Deadreckoning`` autotest (``Tools/autotest/arduplane.py``): GPS is cut at ``t_cut``, the
aircraft flies RTL on its own estimate from ``t_rtl`` and loiters over home; the run passes
while its horizontal position estimate stays within a limit of the true position.

Positions are horizontal north/east metres in the local frame of the site (home at
``home_ne``; :func:`man_sim.core.earth.local_ne` maps latitude and longitude to it). With the
horizontal error e(t) = ‖p̂(t) − p(t)‖ (m) of the estimate p̂ against the truth p:

* ``rtl_max_err_m`` = max e(t) over t ≥ t_cut; ``rtl_final_err_m`` = e at the last sample;
* ``rtl_t150_s``, ``rtl_t300_s`` = t* − t_cut, t* the first t ≥ t_cut with e(t) > 150 m
  (300 m) or e(t) NaN; NaN if e never exceeds it;
* ``rtl_miss_m`` = ‖c − home‖, c the centre of the true loiter: the least-squares circle
  (:func:`circle_fit`) through the true positions of the final ``loiter_s`` seconds;
  ``rtl_loiter_radius_m`` its radius;
* ``rtl_pass`` = ``rtl_max_err_m`` ≤ ``limit_m`` (the autotest's limit is 200 m).

A NaN in the estimate (a diverged filter) makes the error figures NaN and the run fail.
:func:`wilson_interval` is the confidence interval of a pass rate k/n.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.stats import binomtest

#: The error thresholds of the ``rtl_t{thr}_s`` metrics (m).
THRESHOLDS_M = (150, 300)


def circle_fit(ne: np.ndarray) -> tuple[float, float, float]:
    """Centre (north, east) (m) and radius (m) of the least-squares circle through the points
    ``ne`` (n, 2), n ≥ 3: Kåsa's algebraic fit (Kåsa 1976; Chernov 2010 §5.1),

        min over (D, E, F) of Σ (x² + y² + D x + E y + F)²,
        centre (−D/2, −E/2), radius √(D²/4 + E²/4 − F),

    a linear least-squares problem, solved about the points' mean for conditioning. It is exact
    for points on a circle however they are spaced along it (a time mean of an orbit flown in
    wind is not: the aircraft spends longer on the upwind side), and nearly so for a full orbit
    with scatter about the circle."""
    ne = np.asarray(ne, dtype=np.float64)
    m = ne.mean(axis=0)
    x, y = (ne - m).T
    a = np.column_stack([x, y, np.ones_like(x)])
    (d, e, f), *_ = np.linalg.lstsq(a, -(x * x + y * y), rcond=None)
    cn, ce = -0.5 * d, -0.5 * e
    return cn + m[0], ce + m[1], math.sqrt(max(cn * cn + ce * ce - f, 0.0))


def _first_exceed(t: np.ndarray, err: np.ndarray, t0: float, threshold: float) -> float:
    """t* − t0 for the first sample with ``err`` > ``threshold`` or NaN (a lost estimate);
    NaN if none. ``t``, ``err`` already restricted to t ≥ t0."""
    over = np.flatnonzero(~(err <= threshold))
    return float(t[over[0]] - t0) if over.size else math.nan


def rtl_metrics(
    t: np.ndarray,
    true_ne: np.ndarray,
    est_ne: np.ndarray,
    t_cut: float,
    t_rtl: float,
    home_ne: tuple[float, float] = (0.0, 0.0),
    limit_m: float = 150.0,
    loiter_s: float = 300.0,
) -> dict[str, float | bool]:
    """The RTL metrics of the module docstring.

    Parameters
    ----------
    t : (n,) s, non-decreasing
    true_ne, est_ne : (n, 2) true and estimated north/east position (m, local frame)
    t_cut : GPS cut (s), inside ``t``
    t_rtl : RTL command (s), inside ``t``; the loiter window [t_end − loiter_s, t_end] must
        start at or after it
    home_ne : home (north, east) (m)
    limit_m : pass limit on the horizontal error after the cut (m)
    loiter_s : length of the final loiter window (s) the miss distance is taken over

    Returns a dict with ``rtl_max_err_m``, ``rtl_final_err_m``, ``rtl_miss_m``,
    ``rtl_loiter_radius_m`` (m), ``rtl_t150_s``, ``rtl_t300_s`` (s) and ``rtl_pass`` (bool).
    Raises ValueError on shapes that do not match or times outside ``t``.
    """
    t = np.asarray(t, dtype=np.float64)
    true_ne = np.asarray(true_ne, dtype=np.float64)
    est_ne = np.asarray(est_ne, dtype=np.float64)
    if t.ndim != 1 or t.size < 3:
        raise ValueError(f"t must be (n,) with n >= 3, got shape {t.shape}")
    if np.any(np.diff(t) < 0) or not np.isfinite(t).all():
        raise ValueError("t must be finite and non-decreasing")
    for name, a in (("true_ne", true_ne), ("est_ne", est_ne)):
        if a.shape != (t.size, 2):
            raise ValueError(f"{name} must be (n, 2) = ({t.size}, 2), got {a.shape}")
    if not np.isfinite(true_ne).all():
        raise ValueError("true_ne must be finite")
    t0, t_end = t[0], t[-1]
    for name, v in (("t_cut", t_cut), ("t_rtl", t_rtl)):
        if not t0 <= v <= t_end:
            raise ValueError(f"{name} = {v} s is outside t = [{t0}, {t_end}] s")
    if not loiter_s > 0:
        raise ValueError(f"loiter_s must be > 0, got {loiter_s}")
    w0 = t_end - loiter_s
    if w0 < t_rtl:
        raise ValueError(
            f"the loiter window [{w0}, {t_end}] s starts before the RTL at t_rtl = {t_rtl} s"
        )
    loiter = t >= w0
    if loiter.sum() < 3:
        raise ValueError(f"the loiter window [{w0}, {t_end}] s holds fewer than 3 samples")

    after = t >= t_cut
    ta = t[after]
    err = np.hypot(*(est_ne[after] - true_ne[after]).T)
    # any NaN (a diverged estimate) makes the maximum NaN, and NaN <= limit is False
    max_err = float(np.max(err))
    cn, ce, radius = circle_fit(true_ne[loiter])
    out: dict[str, float | bool] = {
        "rtl_max_err_m": max_err,
        "rtl_final_err_m": float(err[-1]),
        "rtl_miss_m": math.hypot(cn - home_ne[0], ce - home_ne[1]),
        "rtl_loiter_radius_m": radius,
    }
    for thr in THRESHOLDS_M:
        out[f"rtl_t{thr}_s"] = _first_exceed(ta, err, t_cut, thr)
    out["rtl_pass"] = bool(max_err <= limit_m)
    return out


def wilson_interval(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval (lo, hi) of a proportion k/n at confidence ``level`` (Wilson 1927;
    Brown, Cai & DasGupta 2001): the p with |k/n − p| ≤ z √(p(1 − p)/n), z the normal
    (1 + level)/2 quantile, from :func:`scipy.stats.binomtest`. (nan, nan) for n = 0."""
    if n == 0:
        return math.nan, math.nan
    ci = binomtest(int(k), int(n)).proportion_ci(confidence_level=level, method="wilson")
    return float(ci.low), float(ci.high)


def rtl_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The pass rates of a return-to-launch study, one row per (architecture, IMU grade) and
    every other axis that varies: runs, passes, the pass rate with its 95 % Wilson interval
    (%), the mean and 90th percentile of the miss distance ``rtl_miss_m`` and of the largest
    error ``rtl_max_err_m`` (m), and the median time to 150 m (s; never reached counts as the
    sortie's end). A run that failed (crashed, diverged, error) counts as a fail."""
    if "rtl_pass" not in runs:
        return pd.DataFrame()
    by = [
        c
        for c in ("scenario", "architecture", "imu_grade", "aiding", "truth", "vdm_error")
        if c in runs and (c in ("architecture", "imu_grade") or runs[c].nunique() > 1)
    ]
    out = []
    for key, g in runs.groupby(by, sort=False):
        n = len(g)
        k = int(g["rtl_pass"].fillna(False).astype(bool).sum())
        lo, hi = wilson_interval(k, n)
        miss, worst = g["rtl_miss_m"].astype(float), g["rtl_max_err_m"].astype(float)
        t150 = g["rtl_t150_s"].astype(float).fillna(g["t_end"].astype(float) - g["t_start"])
        out.append(
            dict(zip(by, key if isinstance(key, tuple) else (key,), strict=True))
            | {
                "runs": n,
                "passed": k,
                "pass_%": 100.0 * k / n,
                "wilson95_lo_%": 100.0 * lo,
                "wilson95_hi_%": 100.0 * hi,
                "limit_m": float(g["rtl_limit_m"].dropna().iloc[0])
                if g["rtl_limit_m"].notna().any()
                else math.nan,
                "miss_mean_m": float(miss.mean()),
                "miss_p90_m": float(miss.quantile(0.9)),
                "max_err_mean_m": float(worst.mean()),
                "max_err_p90_m": float(worst.quantile(0.9)),
                "t150_median_s": float(t150.median()),
            }
        )
    return pd.DataFrame(out)


def rtl_markdown(table: pd.DataFrame) -> str:
    """:func:`rtl_table` as a Markdown table: pass k/n and the rate with its interval."""
    axes = [c for c in table.columns if c not in _NUMERIC]
    head = [
        *axes,
        "pass (k/n)",
        "pass rate [95 % Wilson]",
        "limit",
        "miss mean / p90",
        "max error mean / p90",
        "t to 150 m (median)",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table.iterrows():
        cells = [str(r[a]) for a in axes] + [
            f"{int(r['passed'])}/{int(r['runs'])}",
            f"{r['pass_%']:.0f} % [{r['wilson95_lo_%']:.0f}, {r['wilson95_hi_%']:.0f}]",
            f"{r['limit_m']:.0f} m",
            f"{r['miss_mean_m']:.0f} / {r['miss_p90_m']:.0f} m",
            f"{r['max_err_mean_m']:.0f} / {r['max_err_p90_m']:.0f} m",
            f"{r['t150_median_s']:.0f} s",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


_NUMERIC = (
    "runs",
    "passed",
    "pass_%",
    "wilson95_lo_%",
    "wilson95_hi_%",
    "limit_m",
    "miss_mean_m",
    "miss_p90_m",
    "max_err_mean_m",
    "max_err_p90_m",
    "t150_median_s",
)
