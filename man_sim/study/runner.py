"""The sweep runner: a study's grid on joblib (loky, dask, ray), persisted run by run.

Layout of a result folder ``./results/<study>/<YYYY-MM-DD_HHMMSS>/`` (in the working directory)::

    study.yaml        the study file as run (what --resume re-reads)
    manifest.json     study, settings, package versions, git commit, host, start/end, status
    runs/<id>.json    one finished run row each, written atomically (tmp + rename) as it
                      completes — a killed sweep keeps every finished run
    series/<id>.parquet   its 1 Hz error series (written before the row: row present = done)
    runs.parquet, runs.csv, series.parquet   consolidated at the end (tidy run rows)
    tables/ plots/ report.md

Order of work: first every truth the grid needs is flown once per (scenario, seed, wind), in
parallel, into the content-hashed truth cache (:mod:`man_sim.flight.cache`); then the runs.
Workers keep the truth and sensor logs they last used in memory, and the run order puts runs
over one truth next to each other. A run's numbers depend only on its key and the settings
(:mod:`man_sim.study.pipeline`), never on the worker or backend.
"""

from __future__ import annotations

import json
import os
import platform
import socket
import time
import warnings
from collections.abc import Callable
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path

import joblib
import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from joblib.externals.loky import get_reusable_executor, reusable_executor
from tqdm import tqdm

from man_sim.core.errors import ConfigError
from man_sim.core.provenance import record
from man_sim.flight.cache import cache_path
from man_sim.study import mission, never_hurts, sensitivity
from man_sim.study.design import samples_of
from man_sim.study.keys import RunKey
from man_sim.study.pipeline import fly_task, run_task
from man_sim.study.plots import write_plots
from man_sim.study.report import write_report
from man_sim.study.runspec import flight_seed, flight_xml, scenario_for
from man_sim.study.spec import Study
from man_sim.study.tables import write_outage_tables, write_tables
from man_sim.study.warm import needed, warm

#: Rough costs on this 2-core machine, for --dry-run (s per simulated second).
EST_FLIGHT_S_PER_S = 1.0 / 250.0
EST_MAN_S_PER_STEP = 30e-6  # thesis formulation (12 states)
EST_INS_S_PER_STEP = 1e-6  # INS alone, the floor
#: strapdown formulation, per step and per sigma point (its cost grows about linearly in 2n+1)
EST_STRAPDOWN_S_PER_POINT_STEP = 1.0e-6
EST_RUN_OVERHEAD_S = 0.05


# --------------------------------------------------------------------------- backends


@contextmanager
def backend_context(backend: str, jobs: int, scheduler: str | None):
    """joblib's backend for the sweep: ``loky`` (processes on this machine), ``dask`` (an
    existing ``distributed`` scheduler at ``scheduler``, or a LocalCluster of ``jobs``
    single-threaded worker processes) or ``ray`` (``ray.util.joblib``)."""
    if backend == "loky":
        with joblib.parallel_config(backend="loky", n_jobs=jobs):
            yield jobs
    elif backend == "dask":
        try:
            from dask.distributed import Client, LocalCluster  # noqa: PLC0415 - optional extra
        except ImportError:
            raise ConfigError(
                "<command line>", "--backend", "dask needs the dask extra: pip install -e '.[dask]'"
            ) from None
        if scheduler:
            client = Client(scheduler)
            cluster = None
        else:
            cluster = LocalCluster(
                n_workers=jobs,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                host="127.0.0.1",
            )
            client = Client(cluster)
        try:
            n = max(1, len(client.scheduler_info().get("workers", {})))
            with joblib.parallel_config(backend="dask", n_jobs=-1):
                yield n
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    elif backend == "ray":
        try:
            import ray  # noqa: PLC0415 - optional extra
            from ray.util.joblib import register_ray  # noqa: PLC0415 - optional extra
        except ImportError:
            raise ConfigError(
                "<command line>", "--backend", "ray is not installed: pip install -e '.[ray]'"
            ) from None
        register_ray()
        if not ray.is_initialized():
            ray.init(
                address=scheduler, num_cpus=None if scheduler else jobs, include_dashboard=False
            )
        with joblib.parallel_config(backend="ray", n_jobs=jobs):
            yield jobs
    else:
        raise ConfigError("<command line>", "--backend", f"unknown backend {backend!r}")


# --------------------------------------------------------------------------- persistence


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def save_run(outdir: Path, row: dict, series: pd.DataFrame) -> None:
    """Persist one finished run: its series, then its row (the row's presence marks it done)."""
    rid = row["run_id"]
    sdir, rdir = outdir / "series", outdir / "runs"
    sdir.mkdir(exist_ok=True)
    rdir.mkdir(exist_ok=True)
    if len(series):
        tmp = sdir / f".{rid}.{os.getpid()}.tmp"
        series.to_parquet(tmp, index=False)
        os.replace(tmp, sdir / f"{rid}.parquet")
    _atomic_write(rdir / f"{rid}.json", json.dumps(row, default=_json_default, indent=1).encode())


def _json_default(o):
    if isinstance(o, np.integer | np.floating):
        return o.item()
    return str(o)


def done_ids(outdir: Path) -> set[str]:
    """run_ids whose rows are on disk."""
    d = outdir / "runs"
    return {p.stem for p in d.glob("*.json")} if d.is_dir() else set()


def load_rows(outdir: Path, order: list[str] | None = None) -> pd.DataFrame:
    """Every persisted row as a DataFrame (in ``order`` of run_ids when given)."""
    rows = [json.loads(p.read_text()) for p in sorted((outdir / "runs").glob("*.json"))]
    df = pd.DataFrame(rows)
    if order is not None and len(df):
        pos = {r: i for i, r in enumerate(order)}
        df = df.assign(_o=df["run_id"].map(pos)).sort_values("_o").drop(columns="_o")
    return df.reset_index(drop=True)


def load_series(outdir: Path, ids: list[str]) -> pd.DataFrame:
    parts = [pd.read_parquet(p) for i in ids if (p := outdir / "series" / f"{i}.parquet").is_file()]
    if not parts:
        return pd.DataFrame(columns=["run_id", "t", "vel_err", "alt_err", "hpos_err", "att_err"])
    return pd.concat(parts, ignore_index=True)


# --------------------------------------------------------------------------- manifest


def new_outdir(study: Study, out: Path | None) -> Path:
    """``out`` or ``./results/<study>/<YYYY-MM-DD_HHMMSS>`` in the working directory (a suffix
    if that exists already)."""
    base = (
        out
        if out is not None
        else Path("results") / study.name / datetime.now().strftime("%Y-%m-%d_%H%M%S")
    )
    p, i = Path(base), 1
    while p.exists() and any(p.iterdir()):
        p = Path(f"{base}_{i}")
        i += 1
    return p


# --------------------------------------------------------------------------- the sweep


#: Wall time (s) per sortie second of a flight with its filter in the loop, on top of the batch
#: run (measured: the 10-seed rtl study, 120 runs of rtl_denied, 460 s, in 1,201 s on 2 workers).
EST_IN_LOOP_S_PER_S = 0.035


def _step_cost(arch) -> float:
    """Estimated wall time (s) per filter step of an architecture (a registry entry; measured
    on this machine's kind, ``benchmarks/nav.py`` measures them)."""
    if arch.is_reference:
        return EST_INS_S_PER_STEP
    if arch.formulation == "thesis":
        return EST_MAN_S_PER_STEP
    return EST_STRAPDOWN_S_PER_POINT_STEP * (2 * arch.n + 1)


def kernels_for(keys: list[RunKey], settings) -> set[str]:
    """The numba kernels the runs of ``keys`` need (:func:`man_sim.study.warm.needed`)."""
    gps_start = any(
        scenario_for(f, settings)[0].gps.outage_start_s for f in {k.flight() for k in keys}
    )
    return needed({k.arch for k in keys}, bool(gps_start))


def estimate(study: Study, keys: list[RunKey], jobs: int) -> dict:
    """Grid size and a rough wall-time estimate (s) for --dry-run."""
    settings = study.settings()
    flights = {k.flight() for k in keys}
    to_fly, fly_s = 0, 0.0
    for fk in flights:
        sc, path = scenario_for(fk, settings)
        if not cache_path(sc, flight_seed(fk, settings), flight_xml(fk, sc, path)).is_file():
            to_fly += 1
            fly_s += sc.duration_s * EST_FLIGHT_S_PER_S
    run_s = 0.0
    for k in keys:
        sc, _ = scenario_for(k, settings)
        steps = sc.duration_s * k.rate_hz
        run_s += EST_RUN_OVERHEAD_S + steps * _step_cost(k.architecture)
        if sc.guidance.source == "nav":  # flown by the run, its filter online in the loop
            run_s += sc.duration_s * EST_IN_LOOP_S_PER_S
    n_man = sum(not k.architecture.is_reference for k in keys)
    return {
        "runs": len(keys),
        "man_runs": n_man,
        "ins_runs": len(keys) - n_man,
        "flights": len(flights),
        "flights_to_fly": to_fly,
        "est_wall_s": (fly_s + run_s) / max(1, jobs) / 0.9,
    }


def sweep(
    study: Study,
    study_path: Path,
    outdir: Path,
    jobs: int = 1,
    backend: str = "loky",
    scheduler: str | None = None,
    resume: bool = False,
    verbose: int = 1,
    on_saved: Callable[[int, dict], None] | None = None,
) -> Path:
    """Run the study into ``outdir`` (creating it), skipping runs already persisted there when
    ``resume``. Returns ``outdir``. Ctrl-C (or SIGTERM, :mod:`man_sim.app.cli.sweep`) leaves a
    resumable folder and re-raises. ``on_saved(n, row)`` is called after each run is saved,
    with the count saved so far in this call (a progress hook; the tests stop a sweep with it
    at a chosen run)."""
    settings = study.settings()
    keys = study.keys()
    order = [k.run_id() for k in keys]
    outdir.mkdir(parents=True, exist_ok=True)
    manifest_path = outdir / "manifest.json"
    manifest = json.loads(manifest_path.read_text()) if resume and manifest_path.is_file() else {}
    manifest.update(
        {
            "study": study.model_dump(mode="json"),
            "study_file": str(study_path),
            "settings": json.loads(settings.token()),
            **record(),
            "host": socket.gethostname(),
            "platform": platform.platform(),
            "backend": backend,
            "jobs": jobs,
            "runs_total": len(keys),
            "status": "running",
        }
    )
    manifest.setdefault("started", datetime.now().isoformat(timespec="seconds"))
    manifest.setdefault("resumes", [])
    if resume:
        manifest["resumes"].append(datetime.now().isoformat(timespec="seconds"))
    _atomic_write(manifest_path, json.dumps(manifest, indent=1).encode())
    if not (outdir / "study.yaml").is_file():
        _atomic_write(outdir / "study.yaml", Path(study_path).read_bytes())
    done = done_ids(outdir) if resume else set()
    todo = [k for k in keys if k.run_id() not in done]
    t0 = time.perf_counter()
    status = "finished"
    try:
        if todo:
            with backend_context(backend, jobs, scheduler):
                flights = list(dict.fromkeys(k.flight() for k in todo))
                fl = Parallel(return_as="generator_unordered")(
                    delayed(fly_task)(k, settings) for k in flights
                )
                for _ in tqdm(
                    fl,
                    total=len(flights),
                    desc="flights",
                    unit="sortie",
                    disable=verbose < 1,
                    leave=False,
                ):
                    pass
                t_warm = time.perf_counter()
                manifest["wall_flights_s"] = manifest.get("wall_flights_s", 0.0) + t_warm - t0
                if (
                    backend == "loky"
                ):  # compile once here, not once per worker (remote workers compile their own)
                    compiled = warm(kernels_for(todo, settings), jobs)
                    if compiled and verbose >= 1:
                        tqdm.write(
                            "compiled " + ", ".join(f"{k} ({v:.0f} s)" for k, v in compiled.items())
                        )
                t_runs = time.perf_counter()
                manifest["wall_compile_s"] = manifest.get("wall_compile_s", 0.0) + t_runs - t_warm
                gen = Parallel(return_as="generator_unordered")(
                    delayed(run_task)(k, settings) for k in todo
                )
                bar = tqdm(
                    total=len(todo),
                    desc=study.name,
                    unit="run",
                    disable=verbose < 1,
                    initial=0,
                    dynamic_ncols=True,
                )
                for n_saved, (row, series) in enumerate(gen, 1):
                    save_run(outdir, row, series)
                    bar.update(1)
                    if on_saved is not None:
                        on_saved(n_saved, row)
                    if verbose >= 2:
                        tqdm.write(
                            f"{row['run_id']}: {row['status']} vel {row.get('vel_drift', float('nan')):.3g} m/s "
                            f"alt {row.get('alt_drift', float('nan')):.3g} m ({row['wall_s']:.2f} s)"
                        )
                bar.close()
                manifest["wall_runs_s"] = (
                    manifest.get("wall_runs_s", 0.0) + time.perf_counter() - t_runs
                )
    except KeyboardInterrupt:
        status = "interrupted"
        _stop_workers(backend)
        raise
    finally:
        manifest["status"] = status
        manifest["runs_done"] = len(done_ids(outdir))
        manifest["wall_s"] = manifest.get("wall_s", 0.0) + (time.perf_counter() - t0)
        manifest["ended"] = datetime.now().isoformat(timespec="seconds")
        _atomic_write(manifest_path, json.dumps(manifest, indent=1).encode())
    t_out = time.perf_counter()
    finish(outdir, study, order, manifest)
    manifest["wall_outputs_s"] = time.perf_counter() - t_out
    _atomic_write(manifest_path, json.dumps(manifest, indent=1).encode())
    return outdir


def _stop_workers(backend: str) -> None:
    """Kill the local loky workers of an interrupted sweep (Ctrl-C or SIGTERM): joblib keeps its
    reusable executor alive, and its workers would go on running queued runs after the sweep
    has ended. Other backends own their workers (dask, ray).

    The live executor is shut down directly (``loky.reusable_executor._executor``, private):
    ``get_reusable_executor()`` without joblib's arguments would first shut it down gracefully,
    waiting for every queued run, and only then kill a fresh one."""
    if backend != "loky":
        return
    # loky warns that a worker "stopped while some jobs were given": that is the point here
    warnings.filterwarnings("ignore", message="A worker stopped", category=UserWarning)
    live = getattr(reusable_executor, "_executor", None)
    (live if live is not None else get_reusable_executor()).shutdown(wait=True, kill_workers=True)


def finish(outdir: Path, study: Study, order: list[str], manifest: dict) -> dict[str, list[Path]]:
    """Consolidate the rows and series, write tables, plots and report.md."""
    runs = load_rows(outdir, order)
    series = load_series(outdir, list(runs["run_id"])) if len(runs) else load_series(outdir, [])
    _write_frame(runs, outdir / "runs.parquet", outdir / "runs.csv")
    tmp = outdir / ".series.parquet.tmp"
    series.to_parquet(tmp, index=False)
    os.replace(tmp, outdir / "series.parquet")
    tables = write_tables(
        runs,
        outdir / "tables",
        which=tuple(w for w in study.outputs.tables if w != "outage"),
        metrics=tuple(study.outputs.metrics),
        stats=tuple(study.outputs.stats),
    )
    plots = write_plots(
        runs,
        series,
        outdir / "plots",
        which=tuple(study.outputs.plots),
        threshold_m=study.outputs.threshold_m,
    )
    tables += write_outage_tables(runs, series, outdir / "tables", study.outputs)
    sections: list[str] = []
    rtl = mission.rtl_table(runs) if len(runs) else pd.DataFrame()
    if len(rtl):  # a return-to-launch study: pass rates, miss distances
        (outdir / "tables").mkdir(parents=True, exist_ok=True)
        md = mission.rtl_markdown(rtl)
        rtl.to_csv(outdir / "tables" / "rtl.csv", index=False)
        (outdir / "tables" / "rtl.md").write_text(md)
        tables += [outdir / "tables" / "rtl.csv", outdir / "tables" / "rtl.md"]
        sections.append("## Return to launch through GPS denial\n\n" + md)
    if study.design.method != "grid":
        design, params, X = samples_of(study.design_json())
        pb = {
            "num_vars": len(params),
            "names": [p.name for p in params],
            "bounds": [[p.lo, p.hi] for p in params],
        }
        _, st_tabs, st_plots, text = sensitivity.write_all(runs, design, pb, X, outdir)
        sections.append(text)  # the section shows its own tables and figures
    else:
        st_tabs, st_plots = [], []
        hurts = never_hurts.check(runs)
        if len(hurts):  # the study has nested filters or INS alone beside a filter
            (outdir / "tables").mkdir(parents=True, exist_ok=True)
            path = outdir / "tables" / "never_hurts.csv"
            hurts.to_csv(path, index=False)
            st_tabs.append(path)
            sections.append("## A sensor never hurts\n\n" + never_hurts.markdown(hurts))
    report = write_report(
        outdir, study.model_dump(mode="json"), runs, tables, plots, manifest, sections=sections
    )
    return {"tables": tables + st_tabs, "plots": plots + st_plots, "report": [report]}


def _write_frame(df: pd.DataFrame, parquet: Path, csv: Path) -> None:
    tmp = parquet.with_name(f".{parquet.name}.tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, parquet)
    tmpc = csv.with_name(f".{csv.name}.tmp")
    df.to_csv(tmpc, index=False)
    os.replace(tmpc, csv)
