"""Navigation error metrics: the drift figures of the run rows (the run row of ``docs/ARCHITECTURE.md``).

Errors are estimate − truth at the estimate's time stamps:

* ``vel_err`` — ‖v̂ⁿ − vⁿ‖ (m/s), the thesis' "velocity drift" (norm of the NED error);
* ``alt_err`` — |ĥ − h| (m), altitude drift;
* ``hpos_err`` — horizontal position error (m): (δlat·(R_N + h), δlon·(R_E + h)·cos lat),
  R_N, R_E from :func:`man_sim.core.earth.radii` (Groves 2013 eq. 2.105-2.106);
* ``att_err`` — the rotation angle of C_true^T·C_est (deg), i.e. the smallest rotation that
  takes the true body frame to the estimated one (independent of the Euler singularities).

:func:`drift_metrics` reduces them over an evaluation window to the run-row metrics
``vel_drift, alt_drift, hpos_drift, att_err`` (absolute error at the end of the window) with
``*_rms`` and ``*_max``. :func:`nees` is the normalised estimation error squared with the
filter's *diagonal* covariance (what a NavSolution stores), per sample, averaged over the
window: ≈ 1 per state for a consistent filter.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.stats import chi2

from man_sim.core.attitude import euler_to_dcm_batch, wrap_pi
from man_sim.core.earth import radii

#: The four headline metrics, with units, in the order of the tables.
METRICS: dict[str, str] = {
    "vel_drift": "m/s",
    "alt_drift": "m",
    "hpos_drift": "m",
    "att_err": "deg",
}
#: Column of :func:`errors` behind each metric.
SOURCE: dict[str, str] = {
    "vel_drift": "vel_err",
    "alt_drift": "alt_err",
    "hpos_drift": "hpos_err",
    "att_err": "att_err",
}
#: Run-row columns of a filter's consistency (NaN for the references and for failed runs).
CONSISTENCY_COLUMNS: tuple[str, ...] = ("nees", "nees_diag", "in3s_vel", "in3s_att")
#: Run-row columns of the VDM's fidelity over the evaluation window (NaN for the references):
#: ``vdm_residual``, the RMS of |f − F_VDM/m| (m/s²) at the truth state
#: (:func:`man_sim.study.fidelity.force_residual`).
MODEL_COLUMNS: tuple[str, ...] = ("vdm_residual",)
#: Every metric column of a run row: the four metrics, their ``_rms`` and ``_max``, then the
#: consistency and model columns (what a study's ``outputs.metrics`` may list).
ROW_METRICS: tuple[str, ...] = (
    tuple(m + s for m in METRICS for s in ("", "_rms", "_max"))
    + CONSISTENCY_COLUMNS
    + MODEL_COLUMNS
)
#: Per-state error columns of :func:`errors` (m, m, m, m/s ×3, deg ×3).
COMPONENTS: tuple[str, ...] = ("dn", "de", "dd", "dvn", "dve", "dvd", "droll", "dpitch", "dyaw")


def errors(t: np.ndarray, est: np.ndarray, truth: np.ndarray) -> pd.DataFrame:
    """Error time series of a 9-state solution against the truth at the same times.

    Parameters
    ----------
    t : (N,) s
    est, truth : (N, 9) ``[lat lon h vn ve vd roll pitch yaw]`` (rad, m, m/s, rad)

    Returns a DataFrame with ``t``, ``vel_err`` (m/s), ``alt_err`` (m), ``hpos_err`` (m),
    ``att_err`` (deg) and the signed components :data:`COMPONENTS` (north/east/down position
    error m, NED velocity error m/s, Euler-angle errors deg, yaw wrapped).
    """
    est = np.asarray(est, dtype=np.float64)
    truth = np.asarray(truth, dtype=np.float64)
    if est.shape != truth.shape or est.shape[1:] != (9,):
        raise ValueError(f"shapes differ or are not (N, 9): {est.shape} vs {truth.shape}")
    lat, h = truth[:, 0], truth[:, 2]
    rn, re = radii(lat)
    dn = (est[:, 0] - truth[:, 0]) * (rn + h)
    de = wrap_pi(est[:, 1] - truth[:, 1]) * (re + h) * np.cos(lat)
    dd = -(est[:, 2] - truth[:, 2])
    dv = est[:, 3:6] - truth[:, 3:6]
    datt = est[:, 6:9] - truth[:, 6:9]
    datt[:, 2] = wrap_pi(datt[:, 2])
    ct = euler_to_dcm_batch(truth[:, 6], truth[:, 7], truth[:, 8])
    ce = euler_to_dcm_batch(est[:, 6], est[:, 7], est[:, 8])
    tr = np.einsum("nij,nij->n", ct, ce)  # trace(C_tᵀ C_e)
    ang = np.degrees(np.arccos(np.clip(0.5 * (tr - 1.0), -1.0, 1.0)))
    d = {
        "t": np.asarray(t, dtype=np.float64),
        "vel_err": np.linalg.norm(dv, axis=1),
        "alt_err": np.abs(dd),
        "hpos_err": np.hypot(dn, de),
        "att_err": ang,
        "dn": dn,
        "de": de,
        "dd": dd,
        "dvn": dv[:, 0],
        "dve": dv[:, 1],
        "dvd": dv[:, 2],
        "droll": np.degrees(datt[:, 0]),
        "dpitch": np.degrees(datt[:, 1]),
        "dyaw": np.degrees(datt[:, 2]),
    }
    return pd.DataFrame(d)


def window_mask(t: np.ndarray, start: float | None, end: float | None) -> np.ndarray:
    """Boolean mask of ``start <= t <= end`` (None = open)."""
    t = np.asarray(t)
    m = np.ones(len(t), dtype=bool)
    if start is not None:
        m &= t >= start - 1e-9
    if end is not None:
        m &= t <= end + 1e-9
    return m


def drift_metrics(err: pd.DataFrame, start: float | None = None, end: float | None = None) -> dict:
    """Run-row metrics over the window [start, end] of an :func:`errors` frame.

    ``vel_drift, alt_drift, hpos_drift, att_err``: the error at the last sample of the
    window; ``*_rms``: root mean square over the window; ``*_max``: maximum. A window without
    samples, or a solution that is non-finite anywhere in it (a diverged filter), gives NaN.
    """
    m = window_mask(err["t"].to_numpy(), start, end)
    out = {}
    for name, col in SOURCE.items():
        v = err[col].to_numpy()[m]
        if len(v) == 0 or not np.isfinite(v).all():
            out[name] = out[f"{name}_rms"] = out[f"{name}_max"] = math.nan
            continue
        out[name] = float(v[-1])
        out[f"{name}_rms"] = float(np.sqrt(np.mean(v * v)))
        out[f"{name}_max"] = float(v.max())
    return out


def nees(err_states: np.ndarray, p_diag: np.ndarray) -> np.ndarray:
    """NEES per sample with a diagonal covariance: Σᵢ eᵢ²/Pᵢᵢ (N,) over the given states.

    ``err_states`` (N, k) estimate − truth in the filter's own units (rad, m, m/s);
    ``p_diag`` (N, k) the matching covariance diagonal. For a consistent filter the mean is ≈ k.
    """
    e = np.asarray(err_states, dtype=np.float64)
    p = np.asarray(p_diag, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.sum(e * e / p, axis=1)


def state_errors(est: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """(N, 9) estimate − truth in state units (rad, m, m/s, rad) with longitude and yaw wrapped
    — the vector :func:`nees` normalises."""
    e = np.asarray(est, dtype=np.float64) - np.asarray(truth, dtype=np.float64)
    e[:, 1] = wrap_pi(e[:, 1])
    e[:, 8] = wrap_pi(e[:, 8])
    return e


def decimate(err: pd.DataFrame, every_s: float = 1.0) -> pd.DataFrame:
    """Rows of ``err`` at multiples of ``every_s`` (plus the last row): the sweep's series."""
    t = err["t"].to_numpy()
    if len(t) == 0:
        return err
    k = np.round((t - t[0]) / every_s, 6)
    keep = np.isclose(k, np.round(k), atol=1e-6)
    keep[-1] = True
    return err.loc[keep].reset_index(drop=True)


def nees_full(err_states: np.ndarray, cov: np.ndarray) -> np.ndarray:
    """NEES per sample with the full covariance: eᵀ P⁻¹ e (K,) for ``err_states`` (K, k) and
    ``cov`` (K, k, k) — the statistic a consistent filter keeps χ²(k)-distributed (mean k;
    Bar-Shalom, Li & Kirubarajan 2001 §5.4). Samples with a non-finite P give NaN."""
    e = np.asarray(err_states, dtype=np.float64)
    P = np.asarray(cov, dtype=np.float64)
    out = np.full(len(e), np.nan)
    ok = np.isfinite(P).all(axis=(1, 2)) & np.isfinite(e).all(axis=1)
    if ok.any():
        sol = np.linalg.solve(P[ok], e[ok][..., None])[..., 0]
        out[ok] = np.einsum("ki,ki->k", e[ok], sol)
    return out


def within_3sigma(err_states: np.ndarray, p_diag: np.ndarray) -> np.ndarray:
    """Fraction of samples with |eᵢ| ≤ 3σᵢ, per state (k,) — ≥ 0.997 for a Gaussian error that
    the filter's σ describes."""
    e = np.abs(np.asarray(err_states, dtype=np.float64))
    s = 3.0 * np.sqrt(np.asarray(p_diag, dtype=np.float64))
    with np.errstate(invalid="ignore"):
        return np.mean(e <= s, axis=0)


def nees_band(runs: int, dof: int = 9, p: float = 0.95) -> tuple[float, float]:
    """Two-sided ``p`` acceptance band of the mean over ``runs`` runs of NEES/``dof``: the
    χ²(runs·dof) quantiles (1−p)/2 and (1+p)/2 divided by runs·dof (Bar-Shalom, Li &
    Kirubarajan 2001 §5.4.2)."""
    k = runs * dof
    return float(chi2.ppf(0.5 * (1 - p), k) / k), float(chi2.ppf(0.5 * (1 + p), k) / k)


def consistency(
    t: np.ndarray,
    est: np.ndarray,
    truth9: np.ndarray,
    p_diag: np.ndarray,
    window: tuple[float, float | None],
    P9: np.ndarray | None = None,
    p9_index: np.ndarray | None = None,
) -> tuple[dict, np.ndarray]:
    """A filter's consistency over the evaluation window: the run-row columns
    (:data:`CONSISTENCY_COLUMNS`) and the NEES/state series (N,) at every sample of ``t``.

    ``nees_diag`` — :func:`nees` with the variances ``p_diag`` (N, ≥9) of the 9 navigation
    states, per state, averaged over the window; ``in3s_vel``/``in3s_att`` — the worst axis's
    fraction of samples within ±3σ (:func:`within_3sigma`); ``nees`` — :func:`nees_full` with
    the 9×9 navigation covariances ``P9`` (K, 9, 9) at the samples ``p9_index`` (K,) of ``t``
    (when given), else ``nees_diag``. All NaN when the solution or its variances are not finite
    in the window. The series is the full-covariance NEES where ``P9`` is given (NaN between),
    else the diagonal one."""
    row = dict.fromkeys(CONSISTENCY_COLUMNS, math.nan)
    nees_t = np.full(len(t), np.nan)
    m = window_mask(t, *window)
    e9 = state_errors(est, truth9)
    if not (m.any() and np.isfinite(e9[m]).all() and np.isfinite(p_diag[m, :9]).all()):
        return row, nees_t
    row["nees_diag"] = float(np.mean(nees(e9[m], p_diag[m, :9])) / 9.0)
    ins = within_3sigma(e9[m], p_diag[m, :9])
    row["in3s_vel"] = float(ins[3:6].min())
    row["in3s_att"] = float(ins[6:9].min())
    nees_t = nees(e9, p_diag[:, :9]) / 9.0
    if P9 is None:
        row["nees"] = row["nees_diag"]
        return row, nees_t
    idx = np.asarray(p9_index)
    keep = (idx >= 0) & m[np.clip(idx, 0, len(t) - 1)]
    nf = nees_full(e9[idx[keep]], P9[keep]) / 9.0
    row["nees"] = float(np.nanmean(nf)) if np.isfinite(nf).any() else math.nan
    nees_t = np.full(len(t), np.nan)
    nees_t[idx[idx >= 0]] = nees_full(e9[idx[idx >= 0]], P9[idx >= 0]) / 9.0
    return row, nees_t
