"""``python -m man_sim check-aircraft NAME|DIR|XML``: check an aircraft against the contract.

Lists every model part, property and coefficient the flight loop and the VDM need
(:mod:`man_sim.app.contract`), says which are missing or malformed, compares the VDM's forces and
moments with JSBSim's (``--truth nonlinear``: and reports the structural residual of its
linear model against that truth), and exits 2 when the aircraft cannot fly the pipeline (0 otherwise;
warnings, such as an absent derivative taken as zero, do not fail).
"""

from __future__ import annotations

from man_sim.app.contract import check, report
from man_sim.flight.truth_model import TRUTHS


def add_arguments(p) -> None:
    p.add_argument("aircraft", help="aircraft name (search path), its folder, or its XML")
    p.add_argument(
        "--airspeed",
        type=float,
        default=25.0,
        help="trim airspeed of the VDM-vs-JSBSim check, m/s (default 25)",
    )
    p.add_argument(
        "--truth",
        choices=TRUTHS,
        default="linear",
        help="also report the VDM's structural residual against this truth (default linear: "
        "none, the VDM is the file's own model)",
    )


def main(args) -> int:
    _, findings = check(args.aircraft, args.airspeed, args.truth)
    print(report(findings))
    bad = [f for f in findings if f.level == "error"]
    print(
        f"{args.aircraft}: {'cannot fly the pipeline' if bad else 'fits the contract'} "
        f"({len(bad)} error(s), {sum(f.level == 'warning' for f in findings)} warning(s))"
    )
    return 2 if bad else 0
