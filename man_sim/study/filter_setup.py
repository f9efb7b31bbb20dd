"""What a strapdown filter of a run starts from, known before its first sample (shared by the
batch run, :mod:`man_sim.study.pipeline`, and the filter in the loop, :mod:`man_sim.study.in_loop`)."""

from __future__ import annotations

import math

import numpy as np

from man_sim.nav import layout as L
from man_sim.nav.tuning import carried, derive
from man_sim.study.runspec import RunSpec


def told_field(spec: RunSpec) -> float:
    """|mⁿ| of the Earth field the filters are told (nT; 1 without one): the magnetometer rows
    take the body field over it."""
    return float(np.linalg.norm(spec.sensors_told.mag.field_ned)) or 1.0


def strapdown_plan(spec: RunSpec, t: np.ndarray, truth0: np.ndarray, gps_start: bool, k0: int):
    """What a strapdown run of ``spec`` starts from, known before its first sample: the
    architecture with the blocks of the errors it is told of (the VDM's structural residual,
    the pitot and vane biases: :func:`man_sim.nav.tuning.carried`), x0 (the truth ``truth0`` at
    t = 0), the derived tuning (:func:`man_sim.nav.tuning.derive`) of the nominal grade and the
    told sensors on the filter grid ``t``, and the time its consider blocks freeze (the outage
    step ``k0`` with a GPS phase, never without)."""
    scfg = spec.sensors_told
    arch = carried(spec.key.architecture, scfg, spec.expectation)
    dt = float(np.median(np.diff(t)))
    x0 = np.zeros(arch.n)
    x0[: L.NAV] = truth0
    tun = derive(
        arch, spec.grade_nominal, scfg, spec.expectation, dt, float(x0[L.LAT]), float(x0[L.H])
    )
    return arch, x0, tun, float(t[k0]) if gps_start else -math.inf
