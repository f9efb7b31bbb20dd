"""``python -m man_sim run SCENARIO --imu GRADE --arch ARCH --vdm-error PCT [--seed N] [--out DIR]``.

One navigation run end to end: flies (or reuses) the truth, synthesizes the sensors, runs INS
alone and the MAN filter of ``--arch`` from the same initial conditions, prints their metric
table and writes ``DIR/nav.parquet`` (truth, both estimates, the filter's σ and the errors at
the filter rate), ``DIR/metrics.csv``, ``DIR/manifest.json`` and ``DIR/errors.png`` (errors vs
time with the filter's ±3σ bounds). It is exactly the sweep's run with study seed
``--study-seed`` (default 0) and seed ``--seed``, so a sweep row can be reproduced and plotted.
"""

from __future__ import annotations

import time
from pathlib import Path

from man_sim.app.api import run_navigation
from man_sim.flight.truth_model import TRUTHS
from man_sim.nav import registry
from man_sim.sensors import aiding
from man_sim.study.keys import TOLD, TUNINGS, VDM_MODES, WINDS
from man_sim.study.spec import DEFAULT_WORLD, request

#: The command line's option names, by RunRequest field (for the one-line errors).
CLI_NAMES: dict[str, str] = {
    "scenario": "scenario",
    "seed": "--seed",
    "architecture": "--arch",
    "imu_grade": "--imu",
    "vdm_error": "--vdm-error",
    "vdm_mode": "--vdm-mode",
    "wind": "--wind",
    "rate_hz": "--rate",
    "aiding": "--aiding",
    "truth": "--truth",
    "tuning": "--tuning",
    "filter_told": "--told",
    "duration_s": "--duration",
    "study_seed": "--study-seed",
}


def add_arguments(p) -> None:
    p.add_argument(
        "scenario",
        help="scenario YAML: a path, or a name in ./scenarios, $MAN_SIM_PATH or the shipped ones",
    )
    p.add_argument(
        "--imu", default="industrial", help="IMU grade (see `python -m man_sim imu-grades`)"
    )
    p.add_argument(
        "--arch",
        default="full",
        choices=[a for a in registry.names() if a != "ins"],
        help="MAN architecture of man_sim.nav.registry, or floor (default full)",
    )
    p.add_argument("--vdm-error", type=float, default=0.0, help="VDM coefficient error, percent")
    p.add_argument("--vdm-mode", default="random_sign", choices=VDM_MODES)
    p.add_argument(
        "--wind", default="scenario", choices=WINDS, help="wind (default: the scenario's)"
    )
    p.add_argument("--rate", type=float, default=100.0, help="IMU/filter rate, Hz (default 100)")
    p.add_argument(
        "--aiding",
        default=DEFAULT_WORLD["aiding"],
        help="aiding-sensor world: a preset of man_sim/sensors/aiding.yaml "
        f"({', '.join(aiding.names())}; default {DEFAULT_WORLD['aiding']})",
    )
    p.add_argument(
        "--truth",
        default=DEFAULT_WORLD["truth"],
        choices=TRUTHS,
        help="the aircraft model JSBSim flies: linear (the VDM's own) or nonlinear "
        f"(+ induced drag; man_sim.flight.truth_model; default {DEFAULT_WORLD['truth']})",
    )
    p.add_argument(
        "--tuning",
        default="man-sim",
        choices=TUNINGS,
        help="thesis-formulation Q/R preset: man-sim (default) or thesis (Table 4.1)",
    )
    p.add_argument(
        "--told",
        default="matched",
        choices=TOLD,
        help="strapdown filters: told the run's VDM error and wind (matched, default) "
        "or 0 %% and calm air (mismatched)",
    )
    p.add_argument("--duration", type=float, default=None, help="override the sortie length, s")
    p.add_argument("--seed", type=int, default=0, help="run seed (default 0)")
    p.add_argument("--study-seed", type=int, default=0, help="study seed (default 0)")
    p.add_argument(
        "--out", type=Path, default=None, help="output folder (default ./results/run/<run id>)"
    )


def main(args) -> int:
    req = request(
        "<command line>",
        CLI_NAMES,
        scenario=args.scenario,
        seed=args.seed,
        architecture=args.arch,
        imu_grade=args.imu,
        vdm_error=args.vdm_error,
        vdm_mode=args.vdm_mode,
        wind=args.wind,
        rate_hz=args.rate,
        aiding=args.aiding,
        truth=args.truth,
        tuning=args.tuning,
        filter_told=args.told,
        duration_s=args.duration,
        study_seed=args.study_seed,
    )
    out = args.out or (Path("results") / "run" / req.key().run_id())
    t0 = time.perf_counter()
    nav = run_navigation(req, "<command line>", "--arch", out=out)
    wall = time.perf_counter() - t0
    r = nav.row
    print(
        f"{r['scenario']}, seed {args.seed}, {args.imu} IMU, {args.wind} wind, VDM error "
        f"{args.vdm_error:g} % ({r.get('start', 'truth')} start at t = {r.get('t_start', 0):.1f} s)"
    )
    print(nav.metrics.to_string())
    for row in (nav.reference, nav.row):
        if row is not None and row["status"] != "ok":
            print(f"{row['architecture']}: {row['status']}: {row['message']}")
    print(f"wrote {', '.join(p.name for p in nav.paths.values())} in {out} ({wall:.1f} s)")
    ok = nav.row["status"] == "ok" and nav.reference["status"] == "ok"
    return 0 if ok else 1
