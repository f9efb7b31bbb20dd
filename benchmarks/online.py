"""µs per step of the online filters (:mod:`man_sim.nav.online`) against the batch run
of the same samples, in the same process, best of N: the cost of stepping the filter from
Python, one sample at a time (issue 22's loop).

    python benchmarks/online.py [--arch ARCH] [--steps K] [--repeat N] [--grade GRADE]

The workload is ``racetrack_outage`` in the default world (calibrated + nonlinear, moderate
wind), any architecture (:func:`man_sim.study.navigation.online_for`: a strapdown filter from
t = 0, the thesis formulation and INS alone from the outage). The batch figure is
:func:`~man_sim.study.navigation.navigate`'s µs per step it runs; the online one steps K
samples past the outage (:func:`man_sim.nav.online.sample_at` each; a strapdown filter steps
through the GPS phase too) and checks the last against the batch run.
The machine is shared and its speed drifts up to 2×: read the ratio.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from man_sim.nav.online import sample_at
from man_sim.study import navigation as nv
from man_sim.study import pipeline as pl
from man_sim.study.inputs import nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import resolve


def main(arch: str = "full", steps: int = 3000, repeat: int = 3, grade: str = "industrial"):
    st = Settings()
    key = RunKey(
        "racetrack_outage", 0, arch, grade, 0.0, "moderate", aiding="calibrated", truth="nonlinear"
    )
    spec = resolve(key, st)
    _, truth, _ = pl.truth_for(key, st)
    log = pl.sensors_for(spec)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    start = nv.start_for(spec, inp, log)
    si = nv.strapdown_inputs(spec, inp, start)
    out = nv.navigate(spec, inp, start)  # compile / load the numba caches
    batch, online = np.inf, np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = nv.navigate(spec, inp, start)
        f, first = nv.online_for(spec, inp, start)
        batch = min(batch, (time.perf_counter() - t0) / (len(si.t) - 1 - first))
        ks = range(first + 1, min(start.k0 + steps, len(si.t)))
        t0 = time.perf_counter()
        for k in ks:
            e = f.step(sample_at(si, k))
        online = min(online, (time.perf_counter() - t0) / len(ks))
        assert np.array_equal(e.x[:9], out.est[ks[-1] - start.k0])
    print(f"racetrack_outage, {arch}, {grade} IMU, default world; best of {repeat}, same process")
    print(f"  batch  {batch * 1e6:8.1f} us/step ({len(si.t) - 1 - first} steps)")
    print(f"  online {online * 1e6:8.1f} us/step ({len(ks)} steps, bit for bit the batch run's)")
    print(f"  online / batch: {online / batch:.1f}x")
    return {"batch_us": batch * 1e6, "online_us": online * 1e6, "ratio": online / batch}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", default="full")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--grade", default="industrial")
    a = ap.parse_args()
    main(a.arch, a.steps, a.repeat, a.grade)
