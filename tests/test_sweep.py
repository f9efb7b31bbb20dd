"""The sweep runner: bad study files, determinism across workers and backends, kill + resume,
failing runs as rows."""

from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from man_sim.core.paths import PKG
from studies.sweep import cli as sweep_main

ROOT = PKG.parent

METRIC_COLS = [
    "vel_drift",
    "alt_drift",
    "hpos_drift",
    "att_err",
    "vel_drift_rms",
    "alt_drift_max",
    "hpos_drift_rms",
    "att_err_max",
    "nees",
]

TINY = """\
name: tiny
scenarios: [racetrack]
seeds: {seeds}
study_seed: 7
duration_s: {duration}
grid:
  architecture: [ins, thesis_baseline, airspeed_altimeter]
  imu_grade: [automotive, tactical]
  vdm_error: {errors}
  wind: [calm]
{extra}"""


def _study(tmp_path: Path, name="tiny.yaml", seeds=1, duration=15, errors="[0, 10]", extra=""):
    p = tmp_path / name
    p.write_text(TINY.format(seeds=seeds, duration=duration, errors=errors, extra=extra))
    return p


def _metrics(out: Path) -> pd.DataFrame:
    df = pd.read_parquet(out / "runs.parquet")
    return df.set_index("run_id").sort_index()[["status"] + METRIC_COLS]


# --------------------------------------------------------------------------- bad input


BAD = {
    "unknown axis": (
        "grid:\n  architecture: [baseline]\n  speed: [1]\n",
        "grid.speed",
        "unknown key",
    ),
    "unknown grade": ("grid:\n  imu_grade: [military]\n", "grid.imu_grade.0", "unknown IMU grade"),
    "unknown architecture": (
        "grid:\n  architecture: [kalman]\n",
        "grid.architecture",
        "unknown architecture",
    ),
    "negative error": (
        "grid:\n  vdm_error: [0, -5]\n",
        "grid.vdm_error.1",
        "greater than or equal to 0",
    ),
    "missing scenario": (None, "scenarios.0", "no such scenario"),
    "malformed YAML": ("grid: [unclosed\n", "line", "malformed YAML"),
    "wrong type": ("seeds: many\n", "seeds", ""),
    "rate does not divide": ("grid:\n  rate_hz: [30]\n", "grid.rate_hz.0", "does not divide"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_study_file(tmp_path, capsys, case):
    body, key, msg = BAD[case]
    p = tmp_path / "bad.yaml"
    if body is None:
        p.write_text("name: bad\nscenarios: [no_such_sortie]\n")
    else:
        p.write_text("name: bad\nscenarios: [racetrack]\n" + body)
    out = tmp_path / "out"
    rc = sweep_main([str(p), "--out", str(out), "-q"])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert err.count("\n") == 0 and err.startswith(f"error: {p}: ")
    assert key in err and msg in err
    assert not out.exists()


def test_missing_study_file_and_dry_run(tmp_path, capsys):
    assert sweep_main([str(tmp_path / "nope.yaml")]) == 2
    assert "no such study file" in capsys.readouterr().err
    p = _study(tmp_path)
    out = tmp_path / "out"
    assert sweep_main([str(p), "--dry-run", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "10 runs" in text and "estimated wall time" in text  # 2 grades x (1 + 2 x 2)
    assert not out.exists()


def test_study_files_shipped_validate():
    from man_sim.study.spec import load_study

    sizes = {}
    for f in ("smoke", "imu_grades", "vdm_error", "architectures", "wind", "thesis"):
        st, _ = load_study(f"{f}.yaml")
        sizes[f] = len(st.keys())
    assert sizes["thesis"] == 10 * 3 * (1 + 4 * 5)
    assert sizes["smoke"] <= 30


# --------------------------------------------------------------------------- determinism


#: A sampled design on the same grid (VDM error [0]: the design samples the pitch-moment group):
#: Morris r = 2 over 4 parameters, 2 x 5 = 10 samples per cell, 2 grades x 10 x 3 = 60 runs.
MORRIS = """\
design: {method: morris, trajectories: 2, levels: 4, seed: 3}
parameters:
  group.pitch_moment: {relative: [-0.2, 0.2]}
  sensor.pitot.scale_factor: {absolute: [-0.05, 0.05]}
  control_delay_s: {absolute: [0.0, 0.3]}
  imu.gyro_bias_instability: {scale: [0.5, 2.0]}
"""
#: (study arguments, runs): the plain grid and the sampled design
DESIGNS = {
    "grid": (dict(), 10),
    "morris": (dict(errors="[0]", extra=MORRIS), 60),
}


def _same_outputs(out: Path, ref: Path) -> None:
    """Run rows bit for bit, and every table (grid tables or SALib indices) byte for byte."""
    pd.testing.assert_frame_equal(_metrics(out), _metrics(ref), check_exact=True)
    for f in sorted((ref / "tables").iterdir()):
        assert (out / "tables" / f.name).read_text() == f.read_text(), f.name


def _dask_sweep(distributed, study: Path, out: Path) -> Path:
    """The sweep of ``study`` into ``out`` on a local 2-worker dask cluster (exit 0 asserted)."""
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    )
    try:
        args = ["--backend", "dask", "--scheduler", cluster.scheduler_address]
        assert sweep_main([str(study), "--out", str(out), "-q", *args]) == 0
    finally:
        cluster.close()
    return out


@pytest.mark.slow
@pytest.mark.parametrize("kind", list(DESIGNS))
def test_same_numbers_jobs_1_2_and_dask(tmp_path, kind):
    distributed = pytest.importorskip("distributed")
    study_args, n_runs = DESIGNS[kind]
    p = _study(tmp_path, **study_args)
    outs = {}
    for name, args in (("j1", ["--jobs", "1"]), ("j2", ["--jobs", "2"])):
        outs[name] = tmp_path / name
        assert sweep_main([str(p), "--out", str(outs[name]), "-q", *args]) == 0
    outs["dask"] = _dask_sweep(distributed, p, tmp_path / "dask")
    ref = _metrics(outs["j1"])
    assert len(ref) == n_runs and (ref["status"] == "ok").all()
    for name in ("j2", "dask"):
        _same_outputs(outs[name], outs["j1"])
    man = json.loads((outs["dask"] / "manifest.json").read_text())
    assert man["backend"] == "dask" and man["status"] == "finished" and man["runs_done"] == n_runs
    for sub in ("tables", "plots"):
        assert any((outs["j1"] / sub).iterdir())
    assert (outs["j1"] / "report.md").is_file() and (outs["j1"] / "runs.csv").is_file()
    if kind == "morris":  # the SALib indices were written, one row per parameter/output/arch
        mu = pd.read_csv(outs["j1"] / "tables" / "morris.csv")
        assert list(mu.columns[:6]) == [
            "parameter",
            "output",
            "architecture",
            "mu_star",
            "mu_star_conf",
            "sigma",
        ]
        assert set(mu["parameter"]) == {
            "group.pitch_moment",
            "sensor.pitot.scale_factor",
            "control_delay_s",
            "imu.gyro_bias_instability",
        }


def test_changing_one_axis_keeps_other_streams(tmp_path):
    """Adding an IMU grade to the grid changes no number of the runs already there."""
    from man_sim.study.keys import RunKey, Settings
    from man_sim.study.pipeline import run_one

    st = Settings(study_seed=7, duration_s=15)
    a = run_one(RunKey("racetrack", 0, "airspeed_altimeter", "tactical", 10.0, "calm"), st).row
    b = run_one(RunKey("racetrack", 0, "airspeed_altimeter", "automotive", 10.0, "calm"), st).row
    c = run_one(RunKey("racetrack", 0, "airspeed_altimeter", "tactical", 10.0, "calm"), st).row
    assert a["vel_drift"] == c["vel_drift"] and a["vel_drift"] != b["vel_drift"]
    assert a["flight_seed"] == b["flight_seed"] and a["vdm_seed"] == b["vdm_seed"]


# --------------------------------------------------------------------------- kill and resume


#: A sweep in a child process (its own process group) that stops itself from ``on_saved``
#: (:func:`man_sim.study.runner.sweep`) when the ``stop_at``-th run is saved: ``kill`` sends
#: SIGKILL to its whole group (the sweep and its loky workers, as a crash or the OOM killer
#: would), ``term`` sends SIGTERM to the sweep alone (as a batch scheduler does). It runs
#: through the command line's ``main`` (which installs the SIGTERM handler and maps the
#: interruption to the exit status), with the hook passed to the sweep it calls. Before
#: stopping it prints its group's live processes, ``[[pid, command line], ...]``, as JSON, and
#: arms a stack dump to stderr should it still be running 50 s later.
CHILD = """
import faulthandler, functools, json, os, signal, sys
from pathlib import Path

from man_sim.app.cli import sweep as cli
from man_sim.study import runner

study, out, jobs, stop_at, how = sys.argv[1:6]


def group():
    me, found = os.getpgrp(), []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
                cmd = (d / "cmdline").read_bytes().replace(b"\\0", b" ").decode()
            except OSError:
                continue
            if int(fields[2]) == me and fields[0] != "Z":
                found.append([int(d.name), cmd])
    return found


def on_saved(n, row):
    if n == int(stop_at):
        print(json.dumps(group()), flush=True)
        faulthandler.dump_traceback_later(50)
        if how == "kill":
            os.killpg(os.getpgrp(), signal.SIGKILL)
        else:
            os.kill(os.getpid(), signal.SIGTERM)


cli.sweep = functools.partial(runner.sweep, on_saved=on_saved)
sys.exit(cli.main(cli.parser().parse_args([study, "--out", out, "-q", "--jobs", jobs])))
"""


def _sweep_stopped(study: Path, out: Path, jobs: int, stop_at: int, how: str):
    """Run :data:`CHILD`; return (exit status, its pid = process group, its group's processes
    when it stopped). Waits for the stop (up to 20 min: a cold numba cache on a busy machine),
    then gives the sweep 60 s to end."""
    log = out.parent / f"{out.name}.stderr"
    with log.open("w") as err:
        proc = subprocess.Popen(
            [sys.executable, "-c", CHILD, str(study), str(out), str(jobs), str(stop_at), how],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=err,
            text=True,
            start_new_session=True,
        )
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 1200)
        line = proc.stdout.readline() if ready else ""
        assert line, f"run {stop_at} was never saved: {log.read_text()[-3000:]}"
        try:
            rc = proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            pytest.fail(
                f"the sweep did not end within 60 s of its {how} at run {stop_at}:\n"
                f"{log.read_text()[-6000:]}"
            )
    finally:
        if proc.poll() is None:  # take a hung child's group down
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        proc.stdout.close()
    return rc, proc.pid, json.loads(line)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["grid", "morris"])
def test_sigkill_then_resume(tmp_path, kind):
    if kind == "grid":  # 2 x 2 x (1 + 2 x 3) = 28
        p, n = _study(tmp_path, seeds=2, duration=30, errors="[0, 5, 10]"), 28
    else:
        p, n = _study(tmp_path, duration=30, **DESIGNS["morris"][0]), DESIGNS["morris"][1]
    ref = tmp_path / "ref"
    assert sweep_main([str(p), "--out", str(ref), "-q", "--jobs", "2"]) == 0
    out = tmp_path / "killed"
    rc, _, _ = _sweep_stopped(p, out, jobs=1, stop_at=8, how="kill")
    assert rc == -signal.SIGKILL
    rows = {q.name: q.stat().st_mtime_ns for q in (out / "runs").glob("*.json")}
    assert len(rows) == 8  # every run saved before the kill, and none after it
    assert len(list((out / "series").glob("*.parquet"))) == 8
    assert not list(out.rglob(".*.tmp"))  # no half-written file
    assert json.loads((out / "manifest.json").read_text())["status"] == "running"  # no epilogue
    assert not (out / "runs.parquet").exists()
    assert sweep_main(["--resume", str(out), "-q", "--jobs", "2"]) == 0
    after = {q.name: q.stat().st_mtime_ns for q in (out / "runs").glob("*.json")}
    assert len(after) == n
    assert all(after[k] == v for k, v in rows.items()), "a finished run was recomputed"
    _same_outputs(out, ref)
    assert len(json.loads((out / "manifest.json").read_text())["resumes"]) == 1


def _group_members(pgid: int) -> list[int]:
    """Live processes of process group ``pgid`` (Linux /proc)."""
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == pgid and fields[0] != "Z":
                out.append(int(d.name))
    return out


def _wait_exit(pid: int, timeout: float) -> bool:
    """Wait for process ``pid`` (not our child) to end, on its pidfd (no polling loop):
    True once it has ended (or was gone already)."""
    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        return True
    try:
        return bool(select.select([fd], [], [], timeout)[0])
    finally:
        os.close(fd)


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(os, "pidfd_open"), reason="needs Linux /proc and pidfd_open")
def test_sigterm_ends_the_sweep_and_its_workers(tmp_path):
    """SIGTERM to the sweep alone (as a batch scheduler sends it), between two runs, ends it as
    Ctrl-C does — exit status 143, manifest ``interrupted``, finished runs kept — and takes the
    loky workers with it (they used to go on running queued runs): when the sweep has exited
    its workers are gone, and the rest of its group (loky's and multiprocessing's resource
    trackers, which end when the sweep's pipes close) follows."""
    p = _study(tmp_path, seeds=2, duration=30, errors="[0, 5, 10]")
    out = tmp_path / "termed"
    rc, pgid, members = _sweep_stopped(p, out, jobs=2, stop_at=4, how="term")
    workers = [pid for pid, cmd in members if "LokyProcess" in cmd]
    assert pgid in [pid for pid, _ in members] and len(workers) == 2, members
    assert rc == 143
    man = json.loads((out / "manifest.json").read_text())
    assert man["status"] == "interrupted" and man["runs_done"] == 4
    assert len(list((out / "runs").glob("*.json"))) == 4
    assert not (out / "runs.parquet").exists()
    alive = set(_group_members(pgid))
    assert not alive & set(workers), "loky workers outlived the sweep"
    assert all(_wait_exit(pid, 30.0) for pid in alive), f"still running: {_group_members(pgid)}"
    assert _group_members(pgid) == []


def test_resume_refuses_a_different_study(tmp_path, capsys):
    p = _study(tmp_path, duration=10, errors="[0]")
    out = tmp_path / "o"
    assert sweep_main([str(p), "--out", str(out), "-q", "--jobs", "1"]) == 0
    q = _study(tmp_path, name="other.yaml", duration=10, errors="[0, 5]")
    assert sweep_main([str(q), "--resume", str(out), "-q"]) == 2
    assert "differs" in capsys.readouterr().err
    assert sweep_main(["--resume", str(tmp_path), "-q"]) == 2


# --------------------------------------------------------------------------- failures are rows


def test_failing_runs_are_rows(tmp_path):
    from man_sim.study.keys import RunKey, Settings
    from man_sim.study.pipeline import run_one

    bad = run_one(RunKey("racetrack", 0, "baseline", "no_such_grade"), Settings(duration_s=5)).row
    assert bad["status"] == "error" and "no_such_grade" in bad["message"]
    assert bad["vel_drift"] != bad["vel_drift"]  # NaN
    # sigma points with kappa = -60: (n + λ) < 0 for every filter here (n ≤ 31), the first
    # Cholesky fails -> diverged rows
    p = _study(tmp_path, duration=5, errors="[0]", extra="sigma: {alpha: 1.0, kappa: -60}\n")
    out = tmp_path / "o"
    assert sweep_main([str(p), "--out", str(out), "-q", "--jobs", "1"]) == 0
    runs = pd.read_parquet(out / "runs.parquet")
    man = runs[runs.architecture != "ins"]
    assert (man.status == "diverged").all() and man.message.str.contains("t = ").all()
    assert (runs[runs.architecture == "ins"].status == "ok").all()
    assert "diverged" in (out / "report.md").read_text()


RTL = """\
name: rtl_tiny
scenarios: [rtl_denied]
seeds: 1
study_seed: 7
duration_s: 135
grid:
  architecture: [ins, full]
  imu_grade: [tactical]
  aiding: [calibrated]
outputs:
  tables: [imu_grade]
  plots: [rtl_tracks]
"""


@pytest.mark.slow
def test_runs_flown_on_the_estimate_are_deterministic_and_resume(tmp_path):
    """Issue 22: rows whose sortie the run's own filter flies (``guidance: {source: nav}``)
    are the same numbers with 1 or 2 workers, on dask, and after a kill and a resume."""
    distributed = pytest.importorskip("distributed")
    p = tmp_path / "rtl_tiny.yaml"
    p.write_text(RTL)
    cols = ["status", "hpos_drift", "vel_drift", "rtl_max_err_m", "rtl_miss_m", "rtl_pass"]
    outs = {}
    for name, args in (("j1", ["--jobs", "1"]), ("j2", ["--jobs", "2"])):
        outs[name] = tmp_path / name
        assert sweep_main([str(p), "--out", str(outs[name]), "-q", *args]) == 0
    outs["dask"] = _dask_sweep(distributed, p, tmp_path / "dask")
    out = tmp_path / "killed"
    rc, _, _ = _sweep_stopped(p, out, jobs=1, stop_at=1, how="kill")
    assert rc == -signal.SIGKILL and len(list((out / "runs").glob("*.json"))) == 1
    assert sweep_main(["--resume", str(out), "-q", "--jobs", "2"]) == 0
    outs["resumed"] = out

    def rows(o):
        return pd.read_parquet(o / "runs.parquet").set_index("run_id").sort_index()[cols]

    ref = rows(outs["j1"])
    assert len(ref) == 2 and (ref["status"] == "ok").all()
    assert (ref["rtl_max_err_m"] > 0).all()
    for name in ("j2", "dask", "resumed"):
        pd.testing.assert_frame_equal(rows(outs[name]), ref, check_exact=True)
    assert (outs["j1"] / "tables" / "rtl.md").read_text().count("|") > 10
    assert (outs["j1"] / "plots" / "rtl_tracks_tactical.png").is_file()
