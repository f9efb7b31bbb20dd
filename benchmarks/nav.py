"""µs per MAN filter step for every architecture of the registry, beside a plain filterpy
``UnscentedKalmanFilter`` of the thesis baseline (:func:`man_sim.nav.man.filterpy_reference`,
Python fx/hx per sigma point), measured in the same process, interleaved, best of N.

    python benchmarks/nav.py [--repeat N] [--grade GRADE] [--wind WIND] [--aiding A] [--truth T]

``--aiding``/``--truth`` (default ``ideal``/``linear``, the world the earlier figures were
measured in) set the world: in the default world of the studies (``calibrated``, ``nonlinear``)
the filters carry the model-error and air-data bias blocks (:func:`man_sim.nav.tuning.carried`),
and the ``n`` column counts them.

The workload is the real one: ``racetrack_outage`` (60 s of GPS, 300 s outage) with the sensor
layer's IMU, air data, altimeter, magnetometer and GPS at their own rates, through the same
pipeline the sweeps use. Thesis filters run the 300 s outage from the GPS/INS solution (their
initialisation), strapdown filters the whole 360 s (they fuse GPS themselves); µs/step is per
step each filter actually takes. The machine is shared and its speed drifts up to 2×: read
the ratios, which are measured in the same process.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from man_sim.nav import registry
from man_sim.nav.man import ManInputs, filterpy_reference, run_man
from man_sim.nav.tuning import thesis_tuning
from man_sim.study import navigation as nv
from man_sim.study import pipeline as pl
from man_sim.study.inputs import nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import resolve

#: targets: issue 4 (≥ 30× filterpy for the thesis kernel), issue 10 (full ≤ 2.5× baseline)
TARGET_RATIO, TARGET_FULL_OVER_BASELINE = 30.0, 2.5


def _problems(grade: str, wind: str, world: dict):
    """(thesis runner, {strapdown name: problem}, filterpy inputs) over one flown sortie."""
    st = Settings()
    key = RunKey("racetrack_outage", 0, "full", grade, 0.0, wind, **world)
    spec = resolve(key, st)
    _, truth, _ = pl.truth_for(key, st)
    log = pl.sensors_for(spec)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    start = nv.start_for(spec, inp, log)
    probs = {}
    for name in registry.names("strapdown"):
        sp = resolve(RunKey("racetrack_outage", 0, name, grade, 0.0, wind, **world), st)
        probs[name] = nv.strapdown_problem(sp, inp, start)
    k0 = start.k0
    t = inp.t[k0:]
    dtv = np.diff(t, prepend=t[0])
    dv = inp.dv[k0:] - start.bias_accel * dtv[:, None]
    dth = inp.dth[k0:] - start.bias_gyro * dtv[:, None]
    gyro = np.empty_like(dth)
    gyro[1:] = dth[1:] / dtv[1:, None]
    gyro[0] = gyro[1]
    mi = ManInputs(
        t,
        dv,
        gyro,
        inp.controls[k0:],
        inp.rho[k0:],
        inp.tas[k0:],
        inp.alpha[k0:],
        inp.beta[k0:],
        inp.h[k0:],
    )
    x0 = np.concatenate([start.x9, gyro[1]])
    af = probs["full"].airframe
    q, r = thesis_tuning("man-sim", float(np.median(np.diff(t))))

    def thesis(name):
        return run_man(mi, name, af, x0, start.P0, q=q, r=r, alpha=0.5)

    return thesis, probs, (af, x0, start.P0, q, r, mi)


def _filterpy_us(af, x0, P0, q, r, mi, steps: int) -> float:
    step = filterpy_reference("thesis_baseline", af, x0, P0, q, r, alpha=0.5)
    for k in range(1, 4):  # warm: first calls load the numba caches of ins_step/VDM
        step(k, mi)
    t0 = time.perf_counter()
    for k in range(4, 4 + steps):
        step(k, mi)
    return (time.perf_counter() - t0) / steps * 1e6


def main(
    repeat: int = 5,
    grade: str = "industrial",
    wind: str = "moderate",
    fp_steps: int = 200,
    aiding: str = "ideal",
    truth: str = "linear",
) -> dict:
    thesis, probs, fp_args = _problems(grade, wind, {"aiding": aiding, "truth": truth})
    names = list(registry.names("thesis")) + list(probs)
    steps = {n: len(fp_args[-1].t) - 1 for n in registry.names("thesis")}
    steps |= {n: len(p.inputs.t) - 1 for n, p in probs.items()}
    for n in registry.names("thesis"):  # compile / load the numba caches
        thesis(n)
    for p in probs.values():
        p.run()
    best: dict[str, float] = {n: np.inf for n in names}
    fp = np.inf
    for _ in range(repeat):
        for n in names:
            t0 = time.perf_counter()
            res = thesis(n) if n in steps and n.startswith("thesis_") else probs[n].run()
            best[n] = min(best[n], time.perf_counter() - t0)
            assert res.status == "ok", (n, res.message)
        fp = min(fp, _filterpy_us(*fp_args, steps=fp_steps))
    us = {n: best[n] / steps[n] * 1e6 for n in names}
    print(
        f"racetrack_outage, {grade} IMU, {wind} wind, {aiding} aiding, {truth} truth; best of "
        f"{repeat}, same process"
    )
    print(f"filterpy UnscentedKalmanFilter (thesis baseline, Python fx/hx): {fp:8.1f} us/step")
    print(
        f"{'architecture':26s} {'n':>3s} {'steps':>6s} {'us/step':>8s} {'x filterpy':>11s} "
        f"{'run (s)':>8s}"
    )
    for n in names:
        a = probs[n].arch if n in probs else registry.get(n)
        print(f"  {n:24s} {a.n:3d} {steps[n]:6d} {us[n]:8.1f} {fp / us[n]:10.1f}x {best[n]:8.2f}")
    r_thesis = us["full"] / us["thesis_baseline"]
    r_base = us["full"] / us["baseline"]
    print(
        f"full / baseline: {r_base:.2f}x (strapdown baseline, {probs['baseline'].arch.n} "
        f"states with its consider blocks), {r_thesis:.2f}x (thesis baseline); target <= "
        f"{TARGET_FULL_OVER_BASELINE:g}x. Thesis kernel target >= {TARGET_RATIO:g}x filterpy."
    )
    return {
        "us": us,
        "filterpy_us": fp,
        "full_over_baseline": r_base,
        "full_over_thesis_baseline": r_thesis,
    }


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--grade", default="industrial")
    ap.add_argument("--wind", default="moderate")
    ap.add_argument("--aiding", default="ideal")
    ap.add_argument("--truth", default="linear")
    a = ap.parse_args()
    main(a.repeat, a.grade, a.wind, aiding=a.aiding, truth=a.truth)
