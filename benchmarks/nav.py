"""µs per MAN filter step: the numba whole-run kernel per architecture beside a plain filterpy
``UnscentedKalmanFilter`` of the baseline model (:func:`man_sim.nav.man.filterpy_reference`,
Python fx/hx per sigma point), measured in the same process, interleaved, best of N.

    python benchmarks/nav.py [SECONDS] [--repeat N]

Default: a 300 s racetrack sortie (so the "300 s run" column is a measured run, not an
extrapolation), ideal IMU, air data and altimeter every step. The machine is shared: read the
ratio, which is measured in the same process; absolute figures move with the load.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from man_sim.airframe import default_xml, load_airframe
from man_sim.flight.scenario import load_scenario
from man_sim.flight.sortie import fly
from man_sim.nav.man import ARCHS, filterpy_reference, inputs_from_truth, run_man, tuning

X_COLS = ["lat", "lon", "h", "vn", "ve", "vd", "roll", "pitch", "yaw", "p_i", "q_i", "r_i"]
P0 = np.array([1e-14, 1e-14, 1, 0.01, 0.01, 0.01, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6])
#: targets (issue 4): ≥ 30x filterpy, a 300 s run at 100 Hz ≤ 1 s on one core. The sweep
#: target (issue 5: 630 runs on 2 cores in ≤ 5 min) leaves, after ~10 s of flights and ~6 s of
#: tables/plots, 284 s x 2 workers / 630 runs = 0.90 s per run per worker; two busy cores run
#: ~1.15-1.25x slower each than one (measured, even for a bare numba loop) and a run spends
#: ~50 ms outside the filter, so the filter may take ~0.67 s per 300 s run: ≈ 22 µs per step
TARGET_RATIO, TARGET_RUN_S, TARGET_SWEEP_US = 30.0, 1.0, 22.0


def _filterpy_us(af, x0, q, r, inp, steps: int) -> float:
    step = filterpy_reference("baseline", af, x0, P0, q, r)
    for k in range(1, 4):  # warm: first calls load the numba caches of ins_step/VDM
        step(k, inp)
    t0 = time.perf_counter()
    for k in range(4, 4 + steps):
        step(k, inp)
    return (time.perf_counter() - t0) / steps * 1e6


def main(seconds: float = 300.0, repeat: int = 5, fp_steps: int = 200) -> None:
    sc, p = load_scenario("racetrack")
    tr = fly(sc.model_copy(update={"duration_s": seconds}), 0, sc.aircraft_xml(p))
    d = tr.data
    inp = inputs_from_truth(tr, tas=d.tas.values, alpha=d.alpha.values, beta=d.beta.values,
                            h=d.h.values)  # fmt: skip
    af = load_airframe(default_xml())
    x0 = d.loc[0, X_COLS].to_numpy(float)
    q, r = tuning("man-sim", tr.dt)
    n = len(d) - 1
    head = type(inp)(*(None if a is None else a[:50] for a in vars(inp).values()))
    for arch in ARCHS:  # compile / load the numba cache
        run_man(head, arch, af, x0, P0)
    run_s: dict[str, list[float]] = {a: [] for a in ARCHS}
    fp: list[float] = []
    for _ in range(repeat):
        for arch in ARCHS:
            t0 = time.perf_counter()
            res = run_man(inp, arch, af, x0, P0)
            run_s[arch].append(time.perf_counter() - t0)
            assert res.status == "ok", res.message
        fp.append(_filterpy_us(af, x0, q, r, inp, min(fp_steps, n - 4)))
    fp_us = min(fp)
    print(f"{n} filter steps ({seconds:g} s at {1 / tr.dt:g} Hz), best of {repeat}")
    print(f"filterpy UnscentedKalmanFilter (baseline, Python fx/hx): {fp_us:8.1f} us/step")
    measured = abs(seconds - 300.0) < 1e-9
    print(f"{'numba MAN':22s} {'us/step':>8s} {'x filterpy':>11s} {'300 s run':>10s}"
          + ("" if measured else "  (extrapolated: us/step x 30000)"))  # fmt: skip
    for arch in ARCHS:
        best = min(run_s[arch])
        us = best / n * 1e6
        run300 = best if measured else us * 30000 / 1e6
        print(f"  {arch:20s} {us:8.1f} {fp_us / us:10.1f}x {run300:9.2f} s")
    print(f"targets: >= {TARGET_RATIO:g}x filterpy, 300 s run <= {TARGET_RUN_S:g} s; sweep "
          f"(630 runs, 2 cores, 5 min): <= ~{TARGET_SWEEP_US:g} us/step = "
          f"{TARGET_SWEEP_US * 30000 / 1e6:.2f} s/run")  # fmt: skip


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("seconds", nargs="?", type=float, default=300.0)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    main(a.seconds, a.repeat)
