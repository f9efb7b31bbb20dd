"""``python -m man_sim identify SCENARIO [--seed N] [--imu GRADE] [--aiding PRESET] [--truth T]
--out coeffs.yaml``: the VDM's coefficients identified from a flown sortie.

Flies (or reuses) ``SCENARIO`` (default the shipped ``sysid``: 3-2-1-1 and doublet inputs on every
surface and throttle steps at three airspeeds, GPS throughout), synthesizes its sensors in the
chosen world, and fits every force and moment coefficient by equation-error least squares on the
measured data (:mod:`man_sim.nav.identify`, :mod:`man_sim.study.sysid`). Prints the coefficient
table (file value, estimate, standard error corrected for coloured residuals, identifiable),
R² and the residual RMS per axis, and warns of the coefficients the manoeuvres cannot identify
and of collinear regressors; writes ``--out`` (YAML) and, beside it, ``<out>.png`` (measured
against modelled coefficients per axis).
"""

from __future__ import annotations

import time
from pathlib import Path

from man_sim.app.api import identify
from man_sim.nav.identify import COLLINEAR

#: The command line's option names, by RunRequest field (for the one-line errors).
CLI_NAMES: dict[str, str] = {
    "scenario": "scenario",
    "seed": "--seed",
    "imu_grade": "--imu",
    "aiding": "--aiding",
    "truth": "--truth",
    "wind": "--wind",
    "study_seed": "--study-seed",
}


def add_arguments(p) -> None:
    p.add_argument(
        "scenario", nargs="?", default="sysid", help="scenario (default sysid: the shipped one)"
    )
    p.add_argument("--seed", type=int, default=0, help="run seed (default 0)")
    p.add_argument("--imu", default="tactical", help="IMU grade of the identification flight")
    p.add_argument(
        "--aiding", default="ideal", help="aiding-sensor world (default ideal; see `run --help`)"
    )
    p.add_argument(
        "--truth", default="linear", help="the aircraft JSBSim flies: linear or nonlinear"
    )
    p.add_argument("--wind", default="calm", help="wind (default calm)")
    p.add_argument("--study-seed", type=int, default=0, help="study seed (default 0)")
    p.add_argument("--out", type=Path, default=Path("coeffs.yaml"), help="coefficient file")


def main(args) -> int:
    t0 = time.perf_counter()
    run = identify(
        args.scenario,
        args.imu,
        args.seed,
        aiding=args.aiding,
        truth=args.truth,
        wind=args.wind,
        study_seed=args.study_seed,
        names=CLI_NAMES,
        source="<command line>",
        out=args.out,
    )
    wall = time.perf_counter() - t0
    tab = run.result.table()
    print(
        f"{args.scenario}, seed {args.seed}, {args.imu} IMU, aiding {args.aiding}, truth "
        f"{args.truth}, {args.wind} wind: {run.result.n_samples} samples ({wall:.1f} s)"
    )
    show = tab.assign(z=(tab.estimate - tab.file) / tab.se)
    cols = ["coefficient", "file", "estimate", "se", "se_ols", "z", "identifiable"]
    print(show[cols].to_string(index=False, float_format=lambda x: f"{x:.5g}"))
    for a, f in run.result.fits.items():
        print(f"{a}: R² {f.r2:.4f}, residual RMS {f.resid_rms:.3g}")
    sx, sy, sz = run.result.structural
    print(
        f"force residual (1 s mean, body x/y/z): {sx:.3g} / {sy:.3g} / {sz:.3g} m/s² "
        "(what a filter flying this model is told of its structural error)"
    )
    bad = tab[~tab.identifiable]
    if len(bad):
        print("not identifiable (kept at the file's value): " + ", ".join(bad.coefficient))
    for r in tab[tab.max_corr > COLLINEAR].itertuples():
        print(
            f"warning: {r.coefficient}'s regressor correlates {r.max_corr:.3f} with {r.partner}'s"
        )
    print(f"wrote {args.out} and {args.out.with_suffix('.png')}")
    return 0
