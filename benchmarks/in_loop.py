"""The cost of the loop (issue 22): a sortie flown on a filter's estimate against the same
sortie flown on the truth plus the offline navigation of it, in the same process, best of N.

    python benchmarks/in_loop.py [--arch ARCH] [--scenario NAME] [--grade GRADE] [--repeat N]

Workload: ``rtl_denied`` (460 s) in the default world (calibrated + nonlinear), ``full``,
industrial IMU. *truth + offline*: :func:`man_sim.flight.sortie.fly` on the truth, then
:func:`~man_sim.sensors.synthesize`, :func:`~man_sim.study.inputs.nav_inputs` and
:func:`~man_sim.study.navigation.navigate`; *in the loop*: ``fly`` with
:class:`~man_sim.study.in_loop.InLoop`, whose filter already is the navigation. The target is
in the loop ≤ 2× truth + offline. The machine is shared and its speed drifts up to 2×: read the
ratio.
"""

from __future__ import annotations

import argparse
import time

from man_sim.flight.sortie import fly
from man_sim.sensors import synthesize
from man_sim.study import navigation as nv
from man_sim.study.in_loop import InLoop
from man_sim.study.inputs import nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import resolve, sensor_seed


def _offline(spec, xml):
    truth = fly(spec.scenario, spec.flight_seed, xml)
    log = synthesize(truth, spec.sensors, sensor_seed(spec), grade=spec.grade)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    return nv.navigate(spec, inp, nv.start_for(spec, inp, log))


def main(arch="full", scenario="rtl_denied", grade="industrial", repeat=3):
    key = RunKey(scenario, 0, arch, grade, aiding="calibrated", truth="nonlinear")
    spec = resolve(key, Settings())
    xml = spec.scenario.aircraft_xml()
    _offline(spec, xml)  # compile / load the numba caches
    off, loop = float("inf"), float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        _offline(spec, xml)
        off = min(off, time.perf_counter() - t0)
        t0 = time.perf_counter()
        fly(spec.scenario, spec.flight_seed, xml, navigator=InLoop(spec))
        loop = min(loop, time.perf_counter() - t0)
    print(f"{scenario}, {arch}, {grade} IMU, default world; best of {repeat}, same process")
    print(f"  truth flight + offline navigation  {off:6.1f} s")
    print(f"  flown on the estimate (in the loop) {loop:6.1f} s")
    print(f"  in the loop / (truth + offline): {loop / off:.2f}x (target <= 2)")
    return {"offline_s": off, "loop_s": loop, "ratio": loop / off}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", default="full")
    ap.add_argument("--scenario", default="rtl_denied")
    ap.add_argument("--grade", default="industrial")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    main(a.arch, a.scenario, a.grade, a.repeat)
