"""Thesis-style sweep figures (PNG, 150 dpi), built on :func:`man_sim.study.tables.summary`,
and the figures of one run (errors with their ±3σ band, NEES against its χ² band).

Every figure is drawn on a bare :class:`matplotlib.figure.Figure` (no pyplot, no backend
switch: a notebook's backend is left alone). Each kind has a builder that yields
``(file name, Figure)`` — what the tests inspect — and :func:`write_plots` saves them.

* ``drift_vs_time`` — |velocity error| (m/s) and |altitude error| (m) against time (s), one
  line per architecture (mean over the ok runs, shaded ±1 std), INS alone included; one
  figure per IMU grade, MAN at the reference VDM error (0 % or the smallest run);
* ``drift_vs_vdm_error`` — final velocity and altitude drift against VDM error (%), one line
  per architecture with ±1 std error bars, one panel column per IMU grade, INS alone dashed;
* ``bars_per_grade`` — grouped bars (groups IMU grade, bars INS alone + architectures), mean
  with std error bars, velocity and altitude panels; log y when the means span > 2 decades.

A figure whose axis is missing from the data (no ``series``, a single VDM error, no ok run)
is skipped: no file, no error. Axes that vary besides (``scenario, wind, rate_hz, r_scale``,
see :func:`man_sim.study.tables.split_axes`) give one figure per combination.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from man_sim.core.earth import radii
from man_sim.nav import identify as ident
from man_sim.nav import registry
from man_sim.study.metrics import nees_band
from man_sim.study.tables import (
    AXIS_LABEL,
    REFERENCES,
    at_reference,
    axis_order,
    combos,
    key_str,
    metric_info,
    reference_vdm_error,
    since_loss,
    split_axes,
    summary,
)

DPI = 150
#: Series column plotted for each run-row metric.
SERIES_OF = {"vel_drift": "vel_err", "alt_drift": "alt_err"}
PANELS = ("vel_drift", "alt_drift")


def arch_style(arch: str) -> dict:
    """Matplotlib line style of an architecture: its registry entry's colour, line style and
    label (:class:`man_sim.nav.registry.Style`); an unregistered name draws grey."""
    a = registry.ARCHITECTURES.get(arch)
    if a is None:
        return {"color": "0.3", "linestyle": "-", "label": arch}
    return {"color": a.style.color, "linestyle": a.style.linestyle, "label": a.label}


def _bar_style(arch: str) -> dict:
    """:func:`arch_style` for bars: a dashed line becomes a hatch."""
    st = dict(arch_style(arch))
    if st.pop("linestyle", "-") != "-":
        st["hatch"] = "//"
        st["edgecolor"] = "white"
    return st


def _groups(runs: pd.DataFrame, by: Sequence[str]) -> Iterator[tuple[str, str, pd.DataFrame]]:
    """(file suffix, title suffix, rows) per combination of the ``by`` axes."""
    for k in combos(runs, by):
        sub = runs
        for a, v in zip(by, k, strict=True):
            sub = sub[sub[a] == v]
        words = [key_str(a, v) for a, v in zip(by, k, strict=True)]
        raw = [f"{v:g}" if isinstance(v, float) else str(v) for v in k]
        slug = "".join("_" + re.sub(r"[^A-Za-z0-9.+-]+", "-", w) for w in raw)
        title = "".join(
            f", {AXIS_LABEL.get(a, a).lower()} {w}" for a, w in zip(by, words, strict=True)
        )
        yield slug, title, sub


def _ok(runs: pd.DataFrame) -> pd.DataFrame:
    return runs[runs["status"] == "ok"]


def _ref_txt(runs: pd.DataFrame) -> str:
    ref = reference_vdm_error(runs)
    return "" if ref is None else f", MAN at VDM error {ref:g} %"


def _maybe_log(ax, values: np.ndarray) -> None:
    """Log y when the positive finite ``values`` span more than two decades."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size and v.max() / v.min() > 100.0:
        ax.set_yscale("log")


def save(fig: Figure, path: Path, dpi: int = DPI) -> Path:
    """``fig`` laid out and written to ``path`` (PNG)."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    return path


def drift_vs_time(
    runs: pd.DataFrame, series: pd.DataFrame | None, by: Sequence[str]
) -> Iterator[tuple[str, Figure]]:
    """``drift_vs_time_{grade}[_{by…}].png``: mean ±1 std error vs time per architecture."""
    need = {"run_id", "t", *SERIES_OF.values()}
    if series is None or series.empty or not need <= set(series.columns):
        return
    sel, ref = _ok(at_reference(runs)), _ref_txt(runs)
    keys = ["run_id", "architecture", "imu_grade", *by]
    df = series.merge(sel[keys], on="run_id", how="inner")
    for slug, title, sub in _groups(df, by):
        for g in axis_order(sub, "imu_grade"):
            dg = sub[sub["imu_grade"] == g]
            fig = Figure(figsize=(12, 4.5))
            axs = fig.subplots(1, 2)
            for ax, m in zip(axs, PANELS, strict=True):
                col = SERIES_OF[m]
                finals = [
                    dg.loc[(dg["architecture"] == a) & (dg["t"] == dg["t"].max()), col].abs().mean()
                    for a in axis_order(dg, "architecture")
                ]
                fv = np.asarray(finals, dtype=float)
                fv = fv[np.isfinite(fv) & (fv > 0)]
                logy = bool(fv.size) and fv.max() / fv.min() > 100.0
                for a in axis_order(dg, "architecture"):
                    d = dg[dg["architecture"] == a]
                    st = d.assign(e=d[col].abs()).groupby("t")["e"].agg(["mean", "std"])
                    sty = arch_style(a)
                    n = d["run_id"].nunique()
                    ax.plot(
                        st.index,
                        st["mean"],
                        lw=1.4,
                        label=f"{sty['label']} (n={n})",
                        c=sty["color"],
                        ls=sty.get("linestyle", "-"),
                    )
                    lo = st["mean"] - st["std"].fillna(0)
                    if logy:  # a ±1 std band below zero has no log: floor it at mean/10
                        lo = np.maximum(lo, st["mean"] / 10.0)
                    ax.fill_between(
                        st.index,
                        lo,
                        st["mean"] + st["std"].fillna(0),
                        color=sty["color"],
                        alpha=0.2,
                        lw=0,
                    )
                desc, unit = metric_info(m)
                ax.set(xlabel="time (s)", ylabel=f"|{desc.split()[0].lower()} error| ({unit})")
                ax.set_title(f"{desc.split()[0]} error")
                if logy:  # INS alone dwarfs MAN by > 2 decades: log scale keeps both readable
                    ax.set_yscale("log")
                    ax.set_ylim(bottom=max(fv.min() / 30.0, 1e-4))
                else:
                    ax.set_ylim(bottom=0)
                ax.grid(alpha=0.3)
                ax.legend(fontsize=8)
            fig.suptitle(f"{key_str('imu_grade', g)} IMU: error vs time, mean ± 1 std{ref}{title}")
            yield f"drift_vs_time_{g}{slug}.png", fig


def drift_vs_vdm_error(runs: pd.DataFrame, by: Sequence[str]) -> Iterator[tuple[str, Figure]]:
    """``drift_vs_vdm_error[_{by…}].png``: final drift vs VDM error; skipped below 2 errors."""
    ok = _ok(runs)
    man = ok[~ok["architecture"].isin(REFERENCES)]
    if man["vdm_error"].nunique() < 2:
        return
    for slug, title, sub in _groups(ok, by):
        grades = axis_order(sub, "imu_grade")
        if not grades:
            continue
        fig = Figure(figsize=(4.5 * len(grades), 7.5))
        axs = fig.subplots(2, len(grades), squeeze=False, sharex=True)
        for j, g in enumerate(grades):
            dg = sub[sub["imu_grade"] == g]
            for i, m in enumerate(PANELS):
                ax, allv = axs[i, j], []
                dm = dg[~dg["architecture"].isin(REFERENCES)]
                s = summary(dm, m, "architecture", "vdm_error") if not dm.empty else None
                for a in axis_order(dm, "architecture"):
                    r = s.loc[a]
                    sty = arch_style(a)
                    ax.errorbar(
                        r.index, r["mean"], yerr=r["std"], marker="o", ms=4, capsize=3, **sty
                    )
                    allv += list(r["mean"])
                di = dg.loc[dg["architecture"] == "ins", m].dropna()
                if not di.empty:
                    ax.axhline(di.mean(), color="black", ls="--", label=f"INS alone (n={di.size})")
                    allv.append(di.mean())
                _maybe_log(ax, np.array(allv))
                desc, unit = metric_info(m)
                ax.set(xlabel="VDM coefficient error (%)", ylabel=f"{desc.lower()} ({unit})")
                ax.set_title(f"{key_str('imu_grade', g)} IMU: {desc.lower()}")
                ax.grid(alpha=0.3)
                if i == j == 0:
                    ax.legend(fontsize=7)
        fig.suptitle(f"Final drift vs VDM error, mean ± 1 std over the ok runs{title}")
        yield f"drift_vs_vdm_error{slug}.png", fig


def bars_per_grade(runs: pd.DataFrame, by: Sequence[str]) -> Iterator[tuple[str, Figure]]:
    """``bars_per_grade[_{by…}].png``: grouped bars of final drift per IMU grade; no ok run -> none."""
    sel, ref = _ok(at_reference(runs)), _ref_txt(runs)
    for slug, title, sub in _groups(sel, by):
        if sub.empty:
            continue
        grades, archs = axis_order(sub, "imu_grade"), axis_order(sub, "architecture")
        fig = Figure(figsize=(max(8.0, 2.2 * len(grades) * 2), 4.8))
        axs = fig.subplots(1, 2)
        w = 0.8 / len(archs)
        x = np.arange(len(grades))
        for ax, m in zip(axs, PANELS, strict=True):
            s = summary(sub, m, "architecture", "imu_grade")
            means = []
            for i, a in enumerate(archs):
                r = s.loc[a].reindex(grades)
                mu, sd = r["mean"].to_numpy(), r["std"].fillna(0).to_numpy()
                lo = np.minimum(sd, 0.95 * np.where(mu > 0, mu, 0))  # keep bars on a log axis
                ax.bar(
                    x + (i - (len(archs) - 1) / 2) * w,
                    mu,
                    w,
                    yerr=[lo, sd],
                    capsize=2,
                    **_bar_style(a),
                )
                means += list(mu)
            _maybe_log(ax, np.array(means))
            desc, unit = metric_info(m)
            ax.set_xticks(x, grades)
            ax.set(xlabel="IMU grade", ylabel=f"{desc.lower()} ({unit})", title=desc)
            ax.grid(alpha=0.3, axis="y")
            ax.legend(fontsize=7)
        fig.suptitle(f"Final drift per IMU grade, mean ± 1 std{ref}{title}")
        yield f"bars_per_grade{slug}.png", fig


def nees_vs_time(
    runs: pd.DataFrame, series: pd.DataFrame | None, by: Sequence[str]
) -> Iterator[tuple[str, Figure]]:
    """``nees_vs_time_{grade}[_{by…}].png``: per filter, the mean NEES per state over its runs
    against time (log scale), each with its two-sided 95 % χ² band for that mean
    (χ²(9N) quantiles over 9N, N runs; Bar-Shalom, Li & Kirubarajan 2001 §5.4.2): a
    consistent filter stays inside its band."""
    if series is None or series.empty or "nees" not in series.columns:
        return
    sel = _ok(runs[~runs["architecture"].isin(REFERENCES)])
    if sel.empty:
        return
    keys = ["run_id", "architecture", "imu_grade", "vdm_error", *by]
    df = series.merge(sel[keys], on="run_id", how="inner").dropna(subset=["nees"])
    for slug, title, sub in _groups(df, by):
        for g in axis_order(sub, "imu_grade"):
            dg = sub[sub["imu_grade"] == g]
            errs = axis_order(dg, "vdm_error")
            fig = Figure(figsize=(6 * len(errs), 4))
            axs = fig.subplots(1, len(errs), squeeze=False)
            for ax, e in zip(axs[0], errs, strict=True):
                de = dg[dg["vdm_error"] == e]
                for a in axis_order(de, "architecture"):
                    d = de[de["architecture"] == a]
                    n = d["run_id"].nunique()
                    st = d.groupby("t")["nees"].mean()
                    sty = arch_style(a)
                    ax.semilogy(
                        st.index,
                        st.to_numpy(),
                        lw=1.2,
                        c=sty["color"],
                        ls=sty.get("linestyle", "-"),
                        label=f"{sty['label']} (n={n})",
                    )
                    ax.axhspan(*nees_band(n, 9), color=sty["color"], alpha=0.12, lw=0)
                ax.axhline(1.0, color="black", lw=0.8)
                ax.set(
                    xlabel="time (s)",
                    ylabel="mean NEES per state",
                    title=f"{g} IMU, VDM error {e:g} %{title}",
                )
                ax.grid(alpha=0.3, which="both")
                ax.legend(fontsize=7)
            yield f"nees_vs_time_{g}{slug}.png", fig


def drift_vs_outage(
    runs: pd.DataFrame,
    series: pd.DataFrame | None,
    by: Sequence[str],
    threshold_m: float | None = None,
) -> Iterator[tuple[str, Figure]]:
    """``drift_vs_outage_{grade}[_{by…}].png``: horizontal drift and velocity error against the
    time since GPS loss (log-log), per architecture the median (line) and the band up to the
    90th percentile over the runs; with ``threshold_m`` the threshold line and, in the legend,
    the fraction of runs within it at the end."""
    df = since_loss(at_reference(runs), series) if series is not None else pd.DataFrame()
    if df.empty:
        return
    df = df[df["tau"] >= 1.0]
    for slug, title, sub in _groups(df, by):
        for g in axis_order(sub, "imu_grade"):
            dg = sub[sub["imu_grade"] == g]
            fig = Figure(figsize=(12, 4.5))
            axs = fig.subplots(1, 2)
            for ax, (col, lab) in zip(
                axs,
                (("hpos_err", "horizontal drift (m)"), ("vel_err", "velocity error (m/s)")),
                strict=True,
            ):
                for a in axis_order(dg, "architecture"):
                    d = dg[dg["architecture"] == a]
                    q = d.groupby("tau")[col].quantile([0.5, 0.9]).unstack()
                    sty = arch_style(a)
                    txt = sty["label"]
                    if threshold_m and col == "hpos_err":
                        last = d[d["tau"] == d["tau"].max()][col]
                        txt += f" ({100 * np.mean(last <= threshold_m):.0f} % ≤ {threshold_m:g} m)"
                    ax.plot(
                        q.index,
                        q[0.5],
                        c=sty["color"],
                        ls=sty.get("linestyle", "-"),
                        lw=1.3,
                        label=txt,
                    )
                    ax.fill_between(q.index, q[0.5], q[0.9], color=sty["color"], alpha=0.15, lw=0)
                if threshold_m and col == "hpos_err":
                    ax.axhline(threshold_m, color="black", lw=0.8, ls=":")
                ax.set_xscale("log")
                ax.set_yscale("log")
                ax.set(
                    xlabel="time since GPS loss (s)",
                    ylabel=lab,
                    title=f"{g} IMU: p50 (line) to p90 (band){title}",
                )
                ax.grid(alpha=0.3, which="both")
                ax.legend(fontsize=7)
            yield f"drift_vs_outage_{g}{slug}.png", fig


def write_plots(
    runs: pd.DataFrame,
    series: pd.DataFrame | None,
    outdir: Path,
    which: Sequence[str] = ("drift_vs_time", "drift_vs_vdm_error", "bars_per_grade"),
    *,
    by: Sequence[str] | None = None,
    threshold_m: float | None = None,
) -> list[Path]:
    """Write the figures named in ``which`` into ``outdir``; return the PNG paths written."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    by = split_axes(runs) if by is None else list(by)
    for w in which:
        if w not in PLOTS:
            raise ValueError(f"unknown plot {w!r}; choose from {sorted(PLOTS)}")
    paths: list[Path] = []
    for w in which:
        for name, fig in figures(w, runs, series, by, threshold_m):
            paths.append(save(fig, outdir / name))
    return paths


#: The sweep figures by name (``outputs.plots`` of a study).
PLOTS: tuple[str, ...] = (
    "drift_vs_time",
    "drift_vs_vdm_error",
    "bars_per_grade",
    "nees_vs_time",
    "drift_vs_outage",
    "rtl_tracks",
)


def figures(
    which: str,
    runs: pd.DataFrame,
    series: pd.DataFrame | None,
    by: Sequence[str] | None = None,
    threshold_m: float | None = None,
) -> Iterator[tuple[str, Figure]]:
    """The ``(file name, Figure)`` pairs of one sweep figure kind (:data:`PLOTS`); ``by``
    defaults to :func:`~man_sim.study.tables.split_axes`."""
    by = split_axes(runs) if by is None else list(by)
    if which == "drift_vs_time":
        yield from drift_vs_time(runs, series, by)
    elif which == "drift_vs_vdm_error":
        yield from drift_vs_vdm_error(runs, by)
    elif which == "bars_per_grade":
        yield from bars_per_grade(runs, by)
    elif which == "nees_vs_time":
        yield from nees_vs_time(runs, series, by)
    elif which == "drift_vs_outage":
        yield from drift_vs_outage(runs, series, by, threshold_m)
    elif which == "rtl_tracks":
        if series is not None:
            yield from rtl_tracks(runs, series)
    else:
        raise ValueError(f"unknown plot {which!r}; choose from {sorted(PLOTS)}")


# --------------------------------------------------------------------------- one run

#: The error components of one run's figure: solution column suffix → axis label.
ERROR_PANELS: dict[str, str] = {
    "dn": "north (m)",
    "de": "east (m)",
    "dd": "down (m)",
    "dvn": "v north (m/s)",
    "dve": "v east (m/s)",
    "dvd": "v down (m/s)",
    "droll": "roll (deg)",
    "dpitch": "pitch (deg)",
    "dyaw": "yaw (deg)",
}


def error_sigmas(nav: pd.DataFrame) -> dict[str, np.ndarray] | None:
    """The filter's 1σ of each :data:`ERROR_PANELS` component (m, m/s, deg) from the
    ``man_sigma_*`` columns of a solution frame; None without them (the air-data floor)."""
    if "man_sigma_lat" not in nav:
        return None
    lat, h = nav["true_lat"].to_numpy(), nav["true_h"].to_numpy()
    rn, re = radii(lat)
    return {
        "dn": nav["man_sigma_lat"] * (rn + h),
        "de": nav["man_sigma_lon"] * (re + h) * np.cos(lat),
        "dd": nav["man_sigma_h"],
        "dvn": nav["man_sigma_vn"],
        "dve": nav["man_sigma_ve"],
        "dvd": nav["man_sigma_vd"],
        "droll": np.degrees(nav["man_sigma_roll"]),
        "dpitch": np.degrees(nav["man_sigma_pitch"]),
        "dyaw": np.degrees(nav["man_sigma_yaw"]),
    }


def errors_figure(nav: pd.DataFrame, title: str = "") -> Figure:
    """Errors vs time of one run (:data:`ERROR_PANELS`, one panel each): the filter (``man_*``
    columns) with its ±3σ band (shaded; none for the air-data floor, which has no σ) and INS
    alone (``ins_*``, dashed) when present."""
    t = nav["t"].to_numpy()
    sig = error_sigmas(nav)
    fig = Figure(figsize=(13, 9))
    axes = fig.subplots(3, 3, sharex=True)
    for ax, (c, lab) in zip(axes.T.ravel(), ERROR_PANELS.items(), strict=True):
        s3 = np.zeros(len(t)) if sig is None else 3 * np.asarray(sig[c], dtype=float)
        if sig is not None:
            ax.fill_between(t, -s3, s3, color="C0", alpha=0.2, lw=0, label="MAN ±3σ")
        ax.plot(t, nav[f"man_{c}"], color="C0", lw=1, label="MAN")
        if f"ins_{c}" in nav:
            ax.plot(t, nav[f"ins_{c}"], color="C3", lw=1, ls="--", label="INS alone")
        ax.set_ylabel(f"error {lab}")
        ax.grid(alpha=0.3)
        m = np.nanmax(np.abs(np.concatenate([nav[f"man_{c}"].to_numpy(), s3])))
        if np.isfinite(m) and m > 0:
            ax.set_ylim(-1.3 * m, 1.3 * m)  # INS alone may run off: keep the filter readable
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    axes[0, 0].legend(loc="upper left", fontsize=8)
    fig.suptitle(title)
    return fig


def nees_figure(series: pd.DataFrame, runs: int = 1, dof: int = 9, title: str = "") -> Figure:
    """NEES per state against time (``series`` has ``t`` and ``nees``) with the two-sided 95 %
    χ² band of the mean over ``runs`` runs of NEES/``dof`` (:func:`man_sim.study.metrics.nees_band`)."""
    lo, hi = nees_band(runs, dof)
    fig = Figure(figsize=(9, 3.6))
    ax = fig.subplots()
    ax.semilogy(series["t"], series["nees"], lw=1, label="NEES / state")
    ax.axhspan(lo, hi, color="C2", alpha=0.2, label=f"95 % χ² band ({runs} run{'s' * (runs > 1)})")
    ax.axhline(1.0, color="C2", lw=0.8)
    ax.set(xlabel="time (s)", ylabel="NEES / state", title=title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return fig


def identification_figure(run) -> Figure:
    """Measured against modelled coefficients per axis over the identification sortie: the
    measured C_L … C_n (:func:`man_sim.nav.identify.measured_coefficients`), the identified
    model's and the aircraft file's (``run``: a :class:`man_sim.study.sysid.SysidRun`)."""
    d, res = run.data, run.result
    meas = ident.measured_coefficients(d, res.airframe)
    fit = ident.modelled(d, res.airframe)
    fig = Figure(figsize=(10, 9))
    axs = fig.subplots(len(ident.AXES), 1, sharex=True)
    for ax, a in zip(axs, ident.AXES, strict=True):
        ax.plot(d.t, meas[a], color="0.6", lw=0.6, label="measured")
        ax.plot(d.t, fit[a], color="C0", lw=0.9, label="identified model")
        f = res.fits.get(a)
        ax.set_ylabel(a)
        if f is not None:
            ax.set_title(f"R² {f.r2:.4f}, residual RMS {f.resid_rms:.3g}", fontsize=8, loc="right")
    axs[0].legend(loc="upper left", fontsize=8)
    axs[-1].set_xlabel("t (s)")
    fig.suptitle(f"{res.airframe.name}: equation-error identification ({res.source} data)")
    fig.tight_layout()
    return fig


def rtl_tracks(runs: pd.DataFrame, series: pd.DataFrame) -> Iterator[tuple[str, Figure]]:
    """``rtl_tracks`` — the true (solid) and estimated (dashed) ground tracks, north against
    east (m about home, the cross), of the worst and the median run by ``rtl_max_err_m`` of each
    architecture (among the runs that flew to the end; the title counts the others), one panel
    per architecture (three to a row) and one figure per IMU grade; the dotted circles are the
    150 m and 300 m limits about home."""
    if "rtl_pass" not in runs or "true_n" not in series:
        return
    for grade, g in runs.groupby("imu_grade", sort=False):
        archs = list(dict.fromkeys(g["architecture"]))
        ncol = min(3, len(archs))
        nrow = -(-len(archs) // ncol)
        fig = Figure(figsize=(4.6 * ncol, 4.4 * nrow))
        for i, arch in enumerate(archs):
            ax = fig.add_subplot(nrow, ncol, i + 1)
            ga = g[g["architecture"] == arch]
            flown = ga[np.isfinite(ga["rtl_max_err_m"].astype(float))].sort_values("rtl_max_err_m")
            n_pass = int(ga["rtl_pass"].fillna(False).astype(bool).sum())
            lost = len(ga) - len(flown)
            title = f"{arch} — {n_pass}/{len(ga)} pass" + (f", {lost} lost" if lost else "")
            ax.set_title(title)
            if len(flown):
                picks = {"median": flown.iloc[(len(flown) - 1) // 2], "worst": flown.iloc[-1]}
                for (label, r), color in zip(picks.items(), ("tab:blue", "tab:red"), strict=True):
                    s = series[series["run_id"] == r["run_id"]]
                    txt = f"{label}: true ({r['rtl_max_err_m']:.0f} m)"
                    ax.plot(s["true_e"], s["true_n"], color=color, lw=1.0, label=txt)
                    ax.plot(s["est_e"], s["est_n"], color=color, lw=1.0, ls="--", label="estimate")
            for rad in (150.0, 300.0):
                a = np.linspace(0, 2 * np.pi, 181)
                ax.plot(rad * np.sin(a), rad * np.cos(a), color="0.6", lw=0.6, ls=":")
            ax.plot(0, 0, "k+", ms=10)
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel("east (m)")
            ax.set_ylabel("north (m)")
            ax.legend(fontsize=7, loc="best")
        fig.suptitle(f"Return to launch through GPS denial, {grade} IMU")
        fig.tight_layout()
        yield f"rtl_tracks_{grade}", fig
