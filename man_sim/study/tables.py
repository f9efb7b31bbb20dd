"""Thesis-style drift tables of a sweep: INS alone against the MAN architectures.

Input is the tidy run frame (one row per run; the run row of ``docs/ARCHITECTURE.md``). :func:`summary` is the
one statistic everything else (tables, plots, report) builds on: mean, sample std (ddof 1),
number of ok runs ``n`` and of all runs ``n_total`` of a metric per group, over ``status ==
"ok"`` rows with a finite metric. :func:`write_tables` renders two layouts, each as Markdown,
LaTeX booktabs (a ``table`` environment ready for ``\\input{}``) and long CSV:

* ``imu_grade`` — rows IMU grade, columns INS alone then the MAN architectures, at the
  reference VDM error (0 %, or the smallest one run; the caption says which);
* ``vdm_error`` — rows VDM coefficient error (%) within each IMU grade, columns the
  architectures, INS alone repeated as the (error-independent) reference.

Axes that vary in the sweep besides those (``scenario``, ``wind``, ``rate_hz``, ``r_scale``)
become leading columns, so nothing unlike is pooled; pass ``by=()`` to pool them instead.
Drift = absolute error at the end of the evaluation window (m/s, m, m, deg).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from man_sim.nav import registry
from man_sim.sensors.grades import load_grades
from man_sim.study.keys import AXIS_LABEL as _KEY_LABEL
from man_sim.study.keys import SPLIT_AXES
from man_sim.study.metrics import METRICS

#: The references (not filters): INS alone and the air-data floor.
REFERENCES: tuple[str, ...] = registry.names("reference")
#: Architectures in column order: the registry's (references first).
ARCH_ORDER: tuple[str, ...] = registry.names()
#: IMU grades in the packaged file's order (worst to best); others follow alphabetically.
GRADE_ORDER: tuple[str, ...] = tuple(g for g in load_grades() if g != "ideal")
#: Wind settings from calm to severe (the scenario's own wind last).
WIND_ORDER: tuple[str, ...] = ("calm", "turbulence", "light", "moderate", "severe", "scenario")
#: Display label of each axis and of the outage tables' time column.
AXIS_LABEL: dict[str, str] = {**_KEY_LABEL, "tau": "Since GPS loss (s)"}
#: Metric name -> (description, unit); ``*_rms`` / ``*_max`` variants are derived.
METRIC_INFO: dict[str, tuple[str, str]] = {
    "vel_drift": ("Velocity drift", "m/s"),
    "alt_drift": ("Altitude drift", "m"),
    "hpos_drift": ("Horizontal position drift", "m"),
    "att_err": ("Attitude error", "deg"),
    "nees": ("NEES per state", "-"),
    "in3s_vel": ("Velocity samples within ±3σ (worst axis)", "fraction"),
    "in3s_att": ("Attitude samples within ±3σ (worst axis)", "fraction"),
    "vdm_residual": ("VDM specific-force residual at the truth (RMS)", "m/s²"),
}
NOTE_N = (
    "(n/N): only n of the N runs of that cell ended ok (the rest diverged, crashed or "
    "errored); the statistics are over the n ok runs."
)


def metric_info(metric: str) -> tuple[str, str]:
    """(description, unit) of ``metric``, e.g. ``vel_drift_rms`` -> ("Velocity drift (RMS)", "m/s")."""
    for suffix, word in (("_rms", "RMS"), ("_max", "max")):
        if metric.endswith(suffix) and metric[: -len(suffix)] in METRIC_INFO:
            desc, unit = METRIC_INFO[metric[: -len(suffix)]]
            return f"{desc} ({word})", unit
    return METRIC_INFO.get(metric, (metric, ""))


def ordered(values: Iterable, order: Sequence = ()) -> list:
    """Distinct non-NaN ``values``: those in ``order`` first (in that order), then the rest sorted."""
    vals = list(dict.fromkeys(v for v in values if not (isinstance(v, float) and math.isnan(v))))
    head = [o for o in order if o in vals]
    return head + sorted((v for v in vals if v not in head), key=lambda v: (str(type(v)), v))


def axis_order(runs: pd.DataFrame, axis: str) -> list:
    """Display order of the values of ``axis`` present in ``runs``."""
    order = {"architecture": ARCH_ORDER, "imu_grade": GRADE_ORDER, "wind": WIND_ORDER}
    return ordered(runs[axis], order.get(axis, ()))


def split_axes(runs: pd.DataFrame, candidates: Sequence[str] = SPLIT_AXES) -> list[str]:
    """The axes of ``candidates`` present in ``runs`` with more than one value."""
    return [a for a in candidates if a in runs and runs[a].nunique(dropna=True) > 1]


def reference_vdm_error(runs: pd.DataFrame) -> float | None:
    """The VDM error (%) of the headline MAN numbers: 0 if run, else the smallest; None if no MAN rows."""
    errs = runs.loc[~runs["architecture"].isin(REFERENCES), "vdm_error"].dropna()
    return None if errs.empty else float(errs.min())


def at_reference(runs: pd.DataFrame, ref: float | None = None) -> pd.DataFrame:
    """Reference rows (INS alone, floor) plus the MAN rows at VDM error ``ref`` (default
    :func:`reference_vdm_error`)."""
    ref = reference_vdm_error(runs) if ref is None else ref
    ins = runs["architecture"].isin(REFERENCES)
    return runs[ins | (runs["vdm_error"] == ref)]


def _keys(x: str | Sequence[str]) -> list[str]:
    return [x] if isinstance(x, str) else list(x)


#: Statistics a table can show: mean ± std, or a percentile over the runs of a cell.
STATS: dict[str, str] = {"mean": "mean ± std", "p50": "median", "p90": "90th percentile"}


def summary(
    runs: pd.DataFrame,
    metric: str,
    index: str | Sequence[str],
    columns: str | Sequence[str],
    stat: str = "mean",
) -> pd.DataFrame:
    """Statistics of ``metric`` per group of ``index`` + ``columns`` (NaN keys kept as groups).

    Returns a frame indexed by those keys (a MultiIndex when more than one) with ``mean`` and
    ``std`` (sample, ddof 1; NaN below 2 runs) over the ok runs with a finite metric, in the
    metric's unit, ``n`` (number of those runs) and ``n_total`` (all runs of the group). With
    ``stat`` ``p50``/``p90`` the ``mean`` column holds that percentile (linear interpolation)
    and ``std`` is NaN.
    """
    keys = _keys(index) + _keys(columns)
    v = runs[metric].astype(float)
    v = v.where(runs["status"].eq("ok") & np.isfinite(v))
    g = v.groupby([runs[k] for k in keys], dropna=False, sort=True)
    if stat == "mean":
        centre, spread = g.mean(), g.std()
    else:
        centre = g.quantile(float(stat[1:]) / 100.0)
        spread = centre * np.nan
    out = pd.DataFrame({"mean": centre, "std": spread, "n": g.count(), "n_total": g.size()})
    return out.astype({"n": int, "n_total": int})


def _fmt(x: float, dec: int | None) -> str:
    return f"{x:.{dec}f}" if dec is not None else f"{x:.2e}"


def fmt_cell(mean: float, std: float, n: int, n_total: int, pm: str = "±", sig: int = 3) -> str:
    """``"1.23 ± 0.10"``, plus ``" (n/N)"`` when runs failed; ``"–"`` without ok runs.

    ``sig`` significant digits of the larger of |mean| and std, the std to the same decimals;
    scientific notation outside [1e-3, 1e6).
    """
    mark = f" ({n}/{n_total})" if n < n_total else ""
    if n == 0 or not np.isfinite(mean):
        return "–" + mark
    ref = max(abs(mean), std if np.isfinite(std) else 0.0)
    if ref == 0.0:
        dec: int | None = sig - 1
    elif 1e-3 <= ref < 1e6:
        dec = max(0, sig - 1 - math.floor(math.log10(ref)))
    else:
        dec = None
    s = _fmt(mean, dec)
    if np.isfinite(std):
        s += f" {pm} {_fmt(std, dec)}"
    return s + mark


@dataclass
class Table:
    """One rendered table: leading key columns, value columns, rows of cells, caption and note."""

    name: str
    caption: str
    lead: list[str]  # raw axis names of the leading columns
    cols: list[str]  # architectures
    rows: list[tuple[tuple, list[tuple]]] = field(default_factory=list)  # (keys, [stats...])
    note: str = ""
    extra: dict = field(default_factory=dict)  # extra constant CSV columns
    #: per (row key, architecture): a cell text that replaces the default, and extra CSV fields
    extra_cells: dict = field(default_factory=dict)
    cell_fields: dict = field(default_factory=dict)

    def cell_text(self, key: tuple, arch: str, stats: tuple) -> str:
        return self.extra_cells.get((key, arch)) or fmt_cell(*stats)


def _stats(s: pd.DataFrame, key: tuple) -> tuple:
    if key in s.index:
        r = s.loc[key]
        return float(r["mean"]), float(r["std"]), int(r["n"]), int(r["n_total"])
    return math.nan, math.nan, 0, 0


def _pooled(runs: pd.DataFrame, by: Sequence[str]) -> str:
    """Caption fragment: the statistic, the seeds and the pooled (not split) axes that vary."""
    n = runs["seed"].nunique() if "seed" in runs else 0
    txt = "mean of 1 seed" if n == 1 else f"mean ± std over {n} seeds" if n else "mean ± std"
    for a in SPLIT_AXES:
        if a in runs and a not in by and runs[a].nunique() > 1:
            txt += f", pooled over {runs[a].nunique()} {AXIS_LABEL[a].lower()} values"
    return txt


def _split(by: Sequence[str]) -> str:
    return (
        "; rows also split by " + ", ".join(AXIS_LABEL.get(a, a).lower() for a in by) if by else ""
    )


def _note(runs: pd.DataFrame) -> str:
    bad = runs.loc[runs["status"] != "ok", "status"].value_counts()
    if bad.empty:
        return ""
    return NOTE_N + " Not ok: " + ", ".join(f"{v} {k}" for k, v in bad.items()) + "."


def combos(runs: pd.DataFrame, axes: Sequence[str]) -> list[tuple]:
    """Key tuples of ``axes`` present in ``runs``, in display order."""
    if not axes:
        return [()]
    present = set(map(tuple, runs[list(axes)].drop_duplicates().itertuples(index=False)))
    out: list[tuple] = [()]
    for a in axes:
        out = [c + (v,) for c in out for v in axis_order(runs, a)]
    return [c for c in out if c in present]


def _pooled_stat(runs: pd.DataFrame, by: Sequence[str], stat: str) -> str:
    txt = _pooled(runs, by)
    if stat == "mean":
        return txt
    return txt.replace("mean ± std", STATS[stat]).replace(
        "mean of 1 seed", f"{STATS[stat]} of 1 seed"
    )


def grade_table(runs: pd.DataFrame, metric: str, by: Sequence[str], stat: str = "mean") -> Table:
    """Rows (by…, IMU grade), columns INS alone + architectures at the reference VDM error."""
    ref = reference_vdm_error(runs)
    sel = at_reference(runs, ref)
    lead = [*by, "imu_grade"]
    s = summary(sel, metric, lead, "architecture", stat)
    cols = axis_order(sel, "architecture")
    desc, unit = metric_info(metric)
    where = (
        ""
        if ref is None
        else f" MAN columns at VDM error {ref:g} %"
        + ("." if ref == 0 else " (the smallest run; no 0 % runs).")
    )
    cap = (
        f"{desc} ({unit}) at the end of the evaluation window by IMU grade and architecture: "
        f"{_pooled_stat(sel, by, stat)}{_split(by)}.{where}"
    )
    sfx = "" if stat == "mean" else f"_{stat}"
    t = Table(
        f"imu_grade_{metric}{sfx}",
        cap,
        lead,
        cols,
        note=_note(sel),
        extra={"vdm_error_ref": ref, "statistic": stat},
    )
    for k in combos(sel, lead):
        t.rows.append((k, [_stats(s, (*k, a)) for a in cols]))
    return t


def vdm_table(
    runs: pd.DataFrame, metric: str, by: Sequence[str], stat: str = "mean"
) -> Table | None:
    """Rows (by…, IMU grade, VDM error), columns architectures with INS alone repeated; None without MAN rows."""
    man = runs[~runs["architecture"].isin(REFERENCES)]
    if man.empty:
        return None
    ins = runs[runs["architecture"].isin(REFERENCES)]
    lead = [*by, "imu_grade", "vdm_error"]
    s = summary(man, metric, lead, "architecture", stat)
    si = summary(ins, metric, lead[:-1], "architecture", stat) if not ins.empty else None
    cols = axis_order(runs, "architecture")
    desc, unit = metric_info(metric)
    cap = (
        f"{desc} ({unit}) at the end of the evaluation window against the VDM coefficient error, "
        f"per IMU grade: {_pooled_stat(runs, by, stat)}{_split(by)}. INS alone (and the air-data "
        "floor) do not use the VDM and are repeated as references."
    )
    sfx = "" if stat == "mean" else f"_{stat}"
    t = Table(
        f"vdm_error_{metric}{sfx}", cap, lead, cols, note=_note(runs), extra={"statistic": stat}
    )
    for k in combos(man, lead):
        cells = [
            _stats(si, (*k[:-1], a)) if a in REFERENCES and si is not None else _stats(s, (*k, a))
            for a in cols
        ]
        t.rows.append((k, cells))
    return t


# --- rendering -------------------------------------------------------------------------------

_TEX_ESC = {c: "\\" + c for c in "&%$#_{}"} | {"~": r"\textasciitilde{}", "^": r"\^{}"}
_TEX_ESC["\\"] = r"\textbackslash{}"
_TEX_UNI = {"±": r"$\pm$", "–": "--", "—": "---", "≥": r"$\geq$", "≤": r"$\leq$", "×": r"$\times$"}
#: Shrinks the tabular (held in box 0) to the line width if it is wider and graphicx is loaded.
_TEX_FIT = (
    r"\ifdefined\resizebox\ifdim\wd0>\linewidth\resizebox{\linewidth}{!}{\box0}"
    r"\else\leavevmode\box0\fi\else\leavevmode\box0\fi"
)


def latex_open(source: str, caption: str, name: str, spec: str) -> list[str]:
    """The opening lines of a booktabs ``table`` float (caption, ``tab:`` label, the tabular of
    column ``spec`` boxed so :func:`latex_close` can shrink it to the line width)."""
    return [
        f"% generated by {source}; needs \\usepackage{{booktabs}}; with graphicx",
        "% loaded, a table wider than the line is shrunk to \\linewidth",
        r"\begin{table}[htbp]",
        r"\centering",
        r"\small",
        r"\setlength{\tabcolsep}{4pt}",
        rf"\caption{{{tex_escape(caption)}}}",
        rf"\label{{tab:{name.replace('_', '-')}}}",
        r"\setbox0=\hbox{%",
        rf"\begin{{tabular}}{{{spec}}}",
        r"\toprule",
    ]


def latex_close(lines: list[str], note: str = "") -> str:
    """``lines`` (from :func:`latex_open` and the rows) closed: bottom rule, the fit-to-width
    box, an optional footnote-size ``note``, ``\\end{table}``."""
    out = [*lines, r"\bottomrule", r"\end{tabular}}%", _TEX_FIT]
    if note:
        out += [r"\par\smallskip", rf"\parbox{{\linewidth}}{{\footnotesize {tex_escape(note)}}}"]
    return "\n".join(out + [r"\end{table}"]) + "\n"


def arch_tex(name: str) -> str:
    """The LaTeX column head of an architecture: the registry's, else its name escaped."""
    a = registry.ARCHITECTURES.get(name)
    return a.tex if a is not None else tex_escape(name)


def tex_escape(s: str) -> str:
    """``s`` with LaTeX specials escaped and ±, dashes etc. as LaTeX (safe for pdflatex)."""
    return "".join(_TEX_UNI.get(c) or _TEX_ESC.get(c) or c for c in str(s))


def key_str(axis: str, v) -> str:
    """Display string of an axis value: numbers as ``%g``, grade and wind capitalised."""
    if isinstance(v, (float, np.floating)):
        return f"{v:g}"
    s = str(v)
    return s[:1].upper() + s[1:] if axis in ("imu_grade", "wind") else s


def _lead_cells(t: Table) -> list[list[str]]:
    """Leading key strings per row, blank where equal to the row above (block style)."""
    out, prev = [], None
    for k, _ in t.rows:
        out.append(
            [
                "" if prev is not None and prev[: i + 1] == k[: i + 1] else key_str(a, k[i])
                for i, a in enumerate(t.lead)
            ]
        )
        prev = k
    return out


def to_markdown(t: Table) -> str:
    """The table as GitHub Markdown: a bold caption line, the table, the note in italics."""
    head = [AXIS_LABEL.get(a, a) for a in t.lead] + [registry.label(a) for a in t.cols]
    lines = [f"**Table: {t.caption}**", "", "| " + " | ".join(head) + " |"]
    lines.append("|" + "---|" * len(t.lead) + "---:|" * len(t.cols))
    for lead, (k, cells) in zip(_lead_cells(t), t.rows, strict=True):
        txt = [t.cell_text(k, a, c) for a, c in zip(t.cols, cells, strict=True)]
        lines.append("| " + " | ".join(lead + txt) + " |")
    if t.note:
        lines += ["", f"*{t.note}*"]
    return "\n".join(lines) + "\n"


def to_latex(t: Table) -> str:
    """The table as a LaTeX ``table`` float with booktabs rules, caption and ``tab:`` label."""
    nl, nc = len(t.lead), len(t.cols)
    man = [i for i, a in enumerate(t.cols) if a not in REFERENCES]
    spec = "".join("c" if a in ("vdm_error", "rate_hz", "r_scale") else "l" for a in t.lead)
    out = latex_open("man_sim.study.tables", t.caption, t.name, spec + "c" * nc)
    if man:
        a, b = nl + man[0] + 1, nl + man[-1] + 1
        out.append(" & " * (a - 1) + rf"\multicolumn{{{b - a + 1}}}{{c}}{{MAN}} \\")
        out.append(rf"\cmidrule(lr){{{a}-{b}}}")
    head = [tex_escape(AXIS_LABEL.get(a, a)) for a in t.lead]
    head += [arch_tex(a) for a in t.cols]
    out += [" & ".join(head) + r" \\", r"\midrule"]
    prev = None
    for lead, (k, cells) in zip(_lead_cells(t), t.rows, strict=True):
        if prev is not None and nl > 1 and prev[:-1] != k[:-1]:
            i = next(i for i in range(nl) if prev[i] != k[i])
            out.append(r"\midrule" if i == 0 else rf"\cmidrule(l){{{i + 1}-{nl + nc}}}")
        txt = [t.cell_text(k, a, c) for a, c in zip(t.cols, cells, strict=True)]
        out.append(" & ".join(tex_escape(s) for s in lead + txt) + r" \\")
        prev = k
    return latex_close(out, t.note)


def to_frame(t: Table) -> pd.DataFrame:
    """The table in long form: lead axes, ``architecture``, ``mean, std, n, n_total`` (+ extras)."""
    recs = [
        dict(zip(t.lead, k, strict=True))
        | {"architecture": a, "mean": m, "std": s, "n": n, "n_total": nt}
        | t.cell_fields.get((k, a), {})
        for k, cells in t.rows
        for a, (m, s, n, nt) in zip(t.cols, cells, strict=True)
    ]
    extra = sorted({f for d in t.cell_fields.values() for f in d})
    cols = [*t.lead, "architecture", "mean", "std", "n", "n_total", *extra]
    return pd.DataFrame.from_records(recs, columns=cols).assign(**t.extra)


def write_tables(
    runs: pd.DataFrame,
    outdir: Path,
    which: Sequence[str] = ("imu_grade", "vdm_error"),
    metrics: Sequence[str] = ("vel_drift", "alt_drift"),
    *,
    by: Sequence[str] | None = None,
    stats: Sequence[str] = ("mean",),
) -> list[Path]:
    """Write ``{which}_{metric}.md/.tex/.csv`` into ``outdir``; return the paths written.

    ``by``: axes kept apart as leading columns (default :func:`split_axes`, the varying ones of
    ``scenario, wind, rate_hz, r_scale``). A ``vdm_error`` table needs MAN rows, else it is skipped.
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    by = split_axes(runs) if by is None else list(by)
    build = {"imu_grade": grade_table, "vdm_error": vdm_table}
    paths: list[Path] = []
    for w in which:
        if w not in build:
            raise ValueError(f"unknown table {w!r}; choose from {sorted(build)}")
        for m in metrics:
            for stat in stats:
                t = build[w](runs, m, by, stat)
                if t is None:
                    continue
                paths += _write(t, outdir)
    return paths


def _write(t: Table, outdir: Path) -> list[Path]:
    """``t`` as ``.md``, ``.tex`` and ``.csv`` in ``outdir``."""
    paths = []
    for ext, text in (("md", to_markdown(t)), ("tex", to_latex(t))):
        p = outdir / f"{t.name}.{ext}"
        p.write_text(text, encoding="utf-8")
        paths.append(p)
    p = outdir / f"{t.name}.csv"
    to_frame(t).to_csv(p, index=False)
    paths.append(p)
    return paths


#: Times since GPS loss (s) of the outage-length table.
OUTAGE_TIMES: tuple[float, ...] = (10.0, 30.0, 60.0, 120.0, 300.0)
#: Error series (1 Hz) behind the outage tables and plots, with their metric names.
OUTAGE_SERIES: dict[str, str] = {"hpos_err": "hpos_drift", "vel_err": "vel_drift"}


def since_loss(runs: pd.DataFrame, series: pd.DataFrame) -> pd.DataFrame:
    """The ok runs' 1 Hz error series with ``tau`` = time since the start of the evaluation
    window (the GPS loss of an outage scenario) and the run's axes."""
    if series is None or series.empty or "t_start" not in runs:
        return pd.DataFrame()
    ok = runs[runs["status"] == "ok"]
    axes = [c for c in ("architecture", "imu_grade", "vdm_error", *SPLIT_AXES) if c in ok]
    df = series.merge(ok[["run_id", "t_start", *axes]], on="run_id", how="inner")
    return df.assign(tau=(df["t"] - df["t_start"]).round(6))


def outage_table(
    runs: pd.DataFrame,
    series: pd.DataFrame,
    err: str,
    by: Sequence[str],
    threshold_m: float | None = None,
) -> Table | None:
    """Rows (by…, IMU grade, time since GPS loss at :data:`OUTAGE_TIMES`), columns
    architectures: the median error with its 90th percentile in brackets, and with
    ``threshold_m`` (horizontal) the fraction of runs within it."""
    df = since_loss(runs, series)
    if df.empty:
        return None
    ref = reference_vdm_error(runs)
    if ref is not None:
        df = df[df["architecture"].isin(REFERENCES) | (df["vdm_error"] == ref)]
    df = df[df["tau"].isin(OUTAGE_TIMES)]
    if df.empty:
        return None
    metric = OUTAGE_SERIES[err]
    desc, unit = metric_info(metric)
    lead = [*by, "imu_grade", "tau"]
    cols = axis_order(df, "architecture")
    g = df.groupby([*lead, "architecture"])[err]
    p50, p90, n = g.quantile(0.5), g.quantile(0.9), g.count()
    passed = g.apply(lambda v: float(np.mean(v <= threshold_m))) if threshold_m else None
    thr = f"; [x %] the runs within {threshold_m:g} m" if threshold_m and err == "hpos_err" else ""
    cap = (
        f"{desc} ({unit}) against the time since GPS loss: median (90th percentile) over the "
        f"ok runs{thr}{_split(by)}" + ("" if ref is None else f"; MAN at VDM error {ref:g} %") + "."
    )
    t = Table(f"outage_{metric}", cap, lead, cols, note=_note(runs), extra={"statistic": "p50"})
    for k in combos(df, lead):
        cells = []
        for a in cols:
            key = (*k, a)
            if key in p50.index:
                cells.append((float(p50[key]), math.nan, int(n[key]), int(n[key])))
                lab = f"{fmt_cell(float(p50[key]), math.nan, 1, 1)} ({fmt_cell(float(p90[key]), math.nan, 1, 1)})"
                t.cell_fields[(k, a)] = {"p90": float(p90[key])}
                if passed is not None and err == "hpos_err":
                    lab += f" [{100 * passed[key]:.0f} %]"
                    t.cell_fields[(k, a)]["pass_rate"] = float(passed[key])
                t.extra_cells[(k, a)] = lab
            else:
                cells.append((math.nan, math.nan, 0, 0))
        t.rows.append((k, cells))
    return t


def write_outage_tables(
    runs: pd.DataFrame, series: pd.DataFrame | None, outdir: Path, outputs
) -> list[Path]:
    """The outage-length tables (:func:`outage_table`) when the study asks for them
    (``outputs.tables`` has ``outage``), in md, tex and csv."""
    if "outage" not in getattr(outputs, "tables", ()) or series is None:
        return []
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    by = split_axes(runs)
    paths = []
    for err in OUTAGE_SERIES:
        t = outage_table(runs, series, err, by, getattr(outputs, "threshold_m", None))
        if t is not None:
            paths += _write(t, outdir)
    return paths


def run_metric_table(rows: list[dict]) -> pd.DataFrame:
    """Final / RMS / max of the four metrics, NEES per state and the ±3σ fractions of one run,
    one column per solution (``INS alone``, ``MAN <architecture>``): what ``python -m man_sim
    run`` prints."""
    idx, data = [], {}
    for m, unit in METRICS.items():
        for lab in ("final", "rms", "max"):
            idx.append(f"{m} {lab} ({unit})")
    for r in rows:
        name = "INS alone" if r["architecture"] == "ins" else f"MAN {r['architecture']}"
        data[name] = [r.get(m + s, np.nan) for m in METRICS for s in ("", "_rms", "_max")]
    df = pd.DataFrame(data, index=idx)
    df.loc["NEES / state"] = [r.get("nees", np.nan) for r in rows]
    df.loc["within ±3σ, velocity"] = [r.get("in3s_vel", np.nan) for r in rows]
    df.loc["within ±3σ, attitude"] = [r.get("in3s_att", np.nan) for r in rows]
    for key, label in RTL_ROWS.items():  # a return-to-launch sortie's mission metrics
        if any(key in r for r in rows):
            df.loc[label] = [float(r.get(key, np.nan)) for r in rows]
    return df.round(4)


#: The mission metrics of a return-to-launch run (:mod:`man_sim.study.mission`) in
#: :func:`run_metric_table`, with their labels.
RTL_ROWS: dict[str, str] = {
    "rtl_max_err_m": "RTL: largest error after the cut (m)",
    "rtl_final_err_m": "RTL: final error (m)",
    "rtl_miss_m": "RTL: loiter centre from home (m)",
    "rtl_t150_s": "RTL: time to a 150 m error (s)",
    "rtl_pass": "RTL: pass (1) at the limit",
    "rtl_limit_m": "RTL: limit (m)",
}
