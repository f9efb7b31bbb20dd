"""Compile the numba kernels a run needs before it runs: once per machine, in parallel.

numba compiles a kernel on its first call and keeps it in man_sim's kernel cache
(:mod:`man_sim.core.jit`); a cold cache costs tens of seconds per kernel, which every process
would pay on its first call — a sweep's workers each, at the same time. :func:`warm` compiles
the kernels that are not cached yet by running each once on a tiny problem built through the
same public calls as a real run (:func:`~man_sim.nav.man.run_strapdown`,
:func:`~man_sim.nav.gpsins.run_gpsins`, :func:`~man_sim.nav.man.run_man`,
:func:`~man_sim.nav.ins.run_ins`), so the argument types — and the cached specialisation — are
the ones a run loads. With ``jobs`` > 1 the kernels compile in separate processes at once, the
costliest first; a warm cache costs a file check per kernel.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from man_sim.core.airframe import default_xml, load_airframe
from man_sim.nav import gpsins, ins, registry, strapdown, thesis
from man_sim.nav.gpsins import GpsInsNoise, run_gpsins
from man_sim.nav.man import ManInputs, StrapdownInputs, run_man, run_strapdown
from man_sim.nav.tuning import Expectation, derive, thesis_tuning
from man_sim.sensors import SensorConfig, resolve_grade

#: The kernels, costliest to compile first (the order :func:`warm` starts them in).
KERNELS: tuple[str, ...] = ("strapdown", "gpsins", "thesis", "ins")
#: The numba dispatcher behind each kernel.
DISPATCHERS = {
    "strapdown": strapdown.strapdown_steps,
    "gpsins": gpsins.gpsins_kernel,
    "thesis": thesis.man_steps,
    "ins": ins.ins_steps,
}
#: Steps of the tiny problems.
_N = 4


def _problem():
    t = np.arange(_N) * 0.01
    dv = np.tile([0.0, 0.0, -9.81 * 0.01], (_N, 1))
    dth = np.zeros((_N, 3))
    ctrl = np.tile([0.0, 0.0, 0.0, 0.5], (_N, 1))
    x9 = np.array([0.7, -1.4, 400.0, 25.0, 0.0, 0.0, 0.0, 0.05, 0.0])
    return t, dv, dth, ctrl, np.full(_N, 1.2), x9


def _strapdown() -> None:
    t, dv, dth, ctrl, rho, x9 = _problem()
    a = registry.get("full")
    tun = derive(a, resolve_grade("industrial"), SensorConfig(), Expectation(), 0.01, x9[0], x9[2])
    x0 = np.zeros(a.n)
    x0[:9] = x9
    run_strapdown(
        StrapdownInputs(t, dv, dth, ctrl, rho),
        "full",
        load_airframe(default_xml()),
        x0,
        tun.p0**2,
        tun,
    )


def _gpsins() -> None:
    t, dv, dth, *_, x9 = _problem()
    noise = GpsInsNoise(1e-4, 1e-4, 1e-8, 1e-8)
    gt = t[1:2]
    run_gpsins(
        t,
        dv,
        dth,
        gt,
        np.tile(x9[:3], (1, 1)),
        np.tile(x9[3:6], (1, 1)),
        np.ones(1, bool),
        x9,
        noise=noise,
    )


def _thesis() -> None:
    t, dv, dth, ctrl, rho, x9 = _problem()
    q, r = thesis_tuning("man-sim", 0.01)
    mi = ManInputs(
        t,
        dv,
        np.zeros((_N, 3)),
        ctrl,
        rho,
        np.full(_N, 25.0),
        np.zeros(_N),
        np.zeros(_N),
        np.full(_N, 400.0),
    )
    run_man(
        mi,
        "thesis_airspeed_altimeter",
        load_airframe(default_xml()),
        np.r_[x9, 0, 0, 0],
        np.full(12, 1e-4),
        q=q,
        r=r,
        alpha=0.5,
    )


def _ins() -> None:
    t, dv, dth, *_, x9 = _problem()
    ins.run_ins(x9, t, dv, dth)


_RUN = {"strapdown": _strapdown, "gpsins": _gpsins, "thesis": _thesis, "ins": _ins}


def is_cached(name: str) -> bool:
    """Whether kernel ``name`` has an entry in the kernel cache (its index file; numba's own
    cache layout, :mod:`man_sim.core.jit`)."""
    cache = getattr(DISPATCHERS[name], "_cache", None)
    index = getattr(getattr(cache, "_cache_file", None), "_index_path", None)
    return index is not None and Path(index).is_file()


def _compile(name: str) -> float:
    t0 = time.perf_counter()
    _RUN[name]()
    return time.perf_counter() - t0


def warm(names, jobs: int = 1) -> dict[str, float]:
    """Compile the kernels of ``names`` (:data:`KERNELS`) that are not cached, in up to ``jobs``
    processes at once (1: in this one). Returns the seconds each compile took (empty when all
    were cached). Compiling is idempotent: a kernel another process cached meanwhile loads."""
    todo = [k for k in KERNELS if k in set(names) and not is_cached(k)]
    if not todo:
        return {}
    if jobs <= 1 or len(todo) == 1:
        return {k: _compile(k) for k in todo}
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(jobs, len(todo)), mp_context=ctx) as ex:
        return dict(zip(todo, ex.map(_compile, todo), strict=True))


def needed(architectures, gps_start: bool) -> set[str]:
    """The kernels runs of ``architectures`` (registry names or entries) need; ``gps_start``:
    some sortie has a GPS outage (its runs start from the GPS/INS EKF)."""
    out = {"gpsins"} if gps_start else set()
    for a in architectures:
        a = registry.get(str(a))
        if a.name == "ins":
            out.add("ins")
        elif a.formulation in ("strapdown", "thesis"):
            out.add(a.formulation)
    return out
