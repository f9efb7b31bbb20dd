"""One navigation run end to end: RunSpec → truth → sensors → INS alone / MAN filter → run row.

A run is named by a :class:`~man_sim.study.keys.RunKey` (the sweep's grid axes) under
:class:`~man_sim.study.keys.Settings` (what a study holds fixed); :func:`run_one` resolves it
once into a :class:`~man_sim.study.runspec.RunSpec` (grade, sensors as built and as told, the
VDM's airframe, what the filter is told) and then the stages read only that:

1. the truth flight, flown once per process and disk-cached
   (:func:`man_sim.study.streams.truth_for`);
2. the sensor log, shared by every run of the same sensors
   (:func:`man_sim.study.streams.sensors_for`);
3. the filter-rate inputs (:func:`man_sim.study.inputs.nav_inputs`);
4. the start (:func:`man_sim.nav.start.start_state`: the GPS/INS solution at the outage);
5. the navigation (INS alone, the air-data floor, or a registry filter, :func:`navigate`);
6. the metrics (:mod:`man_sim.study.metrics`) into the run row.

GPS: a strapdown filter runs from t = 0 through the GPS phase with GPS rows of its own, so its
wind, bias and scale states are estimated before the outage. A sortie without an outage is
GPS-denied from t = 0 for every filter (the thesis' set-up): the GPS rows see no sample. INS
alone and the thesis filters start from the GPS/INS EKF at the outage (or the truth). The
evaluation window starts at the outage either way.

:func:`run_one` never raises for a failing run: a crashed flight, a diverged filter or any
exception is a row with ``status`` ``crashed``/``diverged``/``error`` and its ``message``.
"""

from __future__ import annotations

import functools
import math
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from man_sim.core.earth import local_ne
from man_sim.core.seeds import child
from man_sim.nav import layout as L
from man_sim.nav.start import Start
from man_sim.study import fidelity, metrics
from man_sim.study.inputs import NavInputs, nav_inputs
from man_sim.study.keys import RunKey, Settings, root_seed
from man_sim.study.mission import rtl_metrics
from man_sim.study.navigation import NavOut, navigate, start_for
from man_sim.study.runspec import RunSpec, flight_seed, resolve, scenario_for, sysid_key
from man_sim.study.streams import sensors_for, truth_for
from man_sim.study.sysid import identify_run

#: The true and estimated tracks (north, east m about the site) a return-to-launch run adds to
#: its series (:func:`rtl_row`), for the track plots.
TRACK_COLUMNS: tuple[str, ...] = ("true_n", "true_e", "est_n", "est_e")
#: The final loiter over home the RTL metrics take the miss distance over (s).
RTL_LOITER_S = 300.0

#: Columns of a run's 1 Hz error series (the sweep's ``series.parquet``).
SERIES_COLUMNS: tuple[str, ...] = (
    "run_id",
    "t",
    "vel_err",
    "alt_err",
    "hpos_err",
    "att_err",
    "nees",
)


# --------------------------------------------------------------------------- the run's VDM


@functools.lru_cache(maxsize=8)
def identified_model(key: RunKey, settings: Settings):
    """The :class:`~man_sim.nav.identify.Identification` of the flight of
    :func:`man_sim.study.runspec.sysid_key` (the study's identification sortie with the run's
    seed and world; cached per process): its airframe and its own force residual."""
    return identify_run(sysid_key(key, settings), settings).result


def resolve_run(key: RunKey, settings: Settings) -> RunSpec:
    """:func:`man_sim.study.runspec.resolve`, with the identified model of a
    ``vdm_source: identified`` run flown and fitted first."""
    ident = identified_model(key, settings) if key.vdm_source == "identified" else None
    return resolve(key, settings, identified=ident)


# --------------------------------------------------------------------------- sweep tasks


def fly_task(key: RunKey, settings: Settings) -> tuple[str, str, str]:
    """A sweep worker's flight: the truth of ``key`` flown (or found in the cache); returns
    (scenario, status, message). Never raises (a failure is reported per run later). A sortie
    flown on a filter's estimate (``guidance: {source: nav}``) is flown by each of its runs, as
    it depends on the filter: skipped here."""
    try:
        if scenario_for(key, settings)[0].guidance.source == "nav":
            return key.scenario, "ok", "flown per run (guidance: nav)"
        _, truth, _ = truth_for(key, settings)
        return key.scenario, truth.meta.get("status", "ok"), truth.meta.get("message", "")
    except Exception as exc:  # reported per run later, as a row with status error
        return key.scenario, "error", f"{type(exc).__name__}: {exc}"


def run_task(key: RunKey, settings: Settings) -> tuple[dict, pd.DataFrame]:
    """A sweep worker's run: (row, 1 Hz series) of :func:`run_one`."""
    r = run_one(key, settings)
    return r.row, r.series


# --------------------------------------------------------------------------- one run


@dataclass
class RunResult:
    """The tidy run row, the 1 Hz error series (sweep plots) and, on request, the full solution
    (``nav``: a DataFrame of the estimate, its σ and the errors at the filter rate)."""

    row: dict
    series: pd.DataFrame
    nav: pd.DataFrame | None = None


def _fail_row(row: dict, status: str, message: str) -> dict:
    row.update(status=status, message=message)
    for m in metrics.METRICS:
        for s in ("", "_rms", "_max"):
            row.setdefault(m + s, math.nan)
    for c in metrics.CONSISTENCY_COLUMNS + metrics.MODEL_COLUMNS:
        row.setdefault(c, math.nan)
    return row


def _row_head(key: RunKey, settings: Settings) -> dict:
    """The row's axes, formulation and derived seeds (known before anything runs)."""
    arch = key.architecture
    root = root_seed(settings.study_seed, key.scenario, key.seed)
    row: dict = {"run_id": key.run_id(), **key.axes()}
    if arch.is_reference:
        row["vdm_error"] = math.nan
    strap = arch.formulation == "strapdown"
    row.update(
        formulation="" if arch.is_reference else arch.formulation,
        tuning=("derived" if strap else settings.tuning) if not arch.is_reference else "",
        filter_told=settings.filter_told if strap else "",
        flight_seed=flight_seed(key, settings),
        sensor_seed=str(child(root, "sensors").spawn_key),
        vdm_seed=str(child(root, "vdm").spawn_key) if not arch.is_reference else "",
    )
    if key.aircraft is None:
        row.pop("aircraft")
    if key.sample is None:
        row.pop("sample")
    return row


def run_one(
    key: RunKey, settings: Settings | None = None, keep_solution: bool = False
) -> RunResult:
    """Resolve ``key`` (:func:`man_sim.study.runspec.resolve`), fly (or reuse) the truth,
    synthesize the sensors, run INS alone, the floor or the filter of ``key.architecture`` and
    reduce the errors to the run row (``settings`` default ``Settings()``). Never raises for a
    bad run."""
    settings = Settings() if settings is None else settings
    wall0 = time.perf_counter()
    row = _row_head(key, settings)
    empty = pd.DataFrame(columns=list(SERIES_COLUMNS))
    try:
        spec = resolve_run(key, settings)
        if spec.perturbation is not None:
            row.update(spec.perturbation.row())
        _, truth, _ = truth_for(key, settings)
        if truth.meta.get("status", "ok") != "ok":
            row = _fail_row(row, "crashed", f"flight: {truth.meta.get('message', '')}")
            row["wall_s"] = time.perf_counter() - wall0
            return RunResult(row, empty)
        log = sensors_for(spec)
        inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
        st = start_for(spec, inp, log)
        out = navigate(spec, inp, st)
        resid = None
        if spec.airframe is not None and spec.key.architecture.uses_vdm:
            resid = (truth.col("t"), fidelity.force_residual(truth, spec.airframe))
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a failing run is a row, never a crash of the sweep
        tb = traceback.extract_tb(exc.__traceback__)[-1]
        msg = f"{type(exc).__name__}: {exc} ({Path(tb.filename).name}:{tb.lineno})"
        row = _fail_row(row, "error", msg)
        row["wall_s"] = time.perf_counter() - wall0
        return RunResult(row, empty)
    return _reduce(row, spec, inp, st, out, keep_solution, wall0, resid)


def _reduce(
    row,
    spec: RunSpec,
    inp: NavInputs,
    st: Start,
    out: NavOut,
    keep_solution: bool,
    wall0: float,
    resid: tuple[np.ndarray, np.ndarray] | None = None,
) -> RunResult:
    """The run row's metrics, the 1 Hz series and (on request) the solution frame; ``resid``
    (truth times, |f − F_VDM/m|) gives ``vdm_residual`` over the evaluation window."""
    k0 = st.k0
    t = inp.t[k0:]
    truth9 = inp.truth9[k0:]
    err = metrics.errors(t, out.est, truth9)
    w0 = spec.settings.window[0] if spec.settings.window[0] is not None else float(t[0])
    w1 = spec.settings.window[1]
    row.update(metrics.drift_metrics(err, w0, w1))
    row["start"] = st.source
    row["t_start"] = float(t[0])
    row["t_end"] = float(t[-1] if w1 is None else min(w1, t[-1]))
    row["vdm_residual"] = math.nan
    if resid is not None:
        tr, r = resid
        sel = (tr >= w0) & (tr <= row["t_end"]) & np.isfinite(r)
        row["vdm_residual"] = float(np.sqrt(np.mean(r[sel] ** 2))) if sel.any() else math.nan
    nees_t = np.full(len(t), np.nan)
    row.update(dict.fromkeys(metrics.CONSISTENCY_COLUMNS, math.nan))
    if out.p_diag is not None:
        idx = None if out.P9 is None else out.p9_steps - k0
        cons, nees_t = metrics.consistency(t, out.est, truth9, out.p_diag, (w0, w1), out.P9, idx)
        row.update(cons)
    rtl, tracks = rtl_row(spec, t, out.est, truth9)
    row.update(rtl)
    row["status"] = out.status
    row["message"] = out.message
    err = err.assign(nees=nees_t, **tracks)
    ser = metrics.decimate(err[list(SERIES_COLUMNS[1:]) + list(tracks)])
    ser.insert(0, "run_id", row["run_id"])
    nav = _solution_frame(t, out.est, out.p_diag, err, truth9) if keep_solution else None
    row["wall_s"] = time.perf_counter() - wall0
    return RunResult(row, ser, nav)


def rtl_row(spec: RunSpec, t: np.ndarray, est: np.ndarray, truth9: np.ndarray):
    """The mission metrics of a return-to-launch sortie (:func:`man_sim.study.mission.rtl_metrics`,
    GPS cut at the outage, home the site origin, the loiter the last 300 s or what the sortie
    has after the RTL), with the autotest's limit: 150 m for a filter with airspeed rows, 300 m
    without; and the true and estimated tracks (north/east m, :data:`TRACK_COLUMNS`) for the
    series. Empty for a sortie without an ``rtl`` command."""
    sc = spec.scenario
    rtl = [c for c in sc.pilot if c.cmd == "rtl"]
    if not rtl or spec.outage_s is None:
        return {}, {}
    site = sc.site
    lat0, lon0 = math.radians(site.lat_deg), math.radians(site.lon_deg)
    ne = [
        np.column_stack(local_ne(x[:, L.LAT], x[:, L.LON], lat0, lon0, site.elevation_m))
        for x in (truth9, est)
    ]
    arch = spec.key.architecture
    limit = 150.0 if {"air", "pitot"} & set(arch.rows) or arch.name == "floor" else 300.0
    loiter = min(RTL_LOITER_S, float(t[-1]) - rtl[0].t)
    m = rtl_metrics(t, ne[0], ne[1], spec.outage_s, rtl[0].t, limit_m=limit, loiter_s=loiter)
    m["rtl_limit_m"] = limit
    m["guidance"] = sc.guidance.source
    tracks = dict(
        zip(TRACK_COLUMNS, (ne[0][:, 0], ne[0][:, 1], ne[1][:, 0], ne[1][:, 1]), strict=True)
    )
    return m, tracks


def _solution_frame(t, est, p_diag, err, truth9) -> pd.DataFrame:
    """nav.parquet content: t, truth, estimate, σ (if a filter) and the errors."""
    d = {"t": t}
    for i, n in enumerate(L.NAV_NAMES):
        d[f"true_{n}"] = truth9[:, i]
        d[f"est_{n}"] = est[:, i]
        if p_diag is not None:
            d[f"sigma_{n}"] = np.sqrt(p_diag[:, i])
    f = pd.DataFrame(d)
    return pd.concat([f, err.drop(columns=["t"])], axis=1)
