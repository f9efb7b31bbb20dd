"""A filter in the loop: the sensors, the filter-rate inputs and a registry filter made online as
the truth is flown, so the autopilot can fly on the estimate (issue 22).

:class:`InLoop` is the study side of :class:`man_sim.flight.sortie.Navigator`: at each guidance
instant the flight hands it the truth rows flown so far; it synthesises the samples they complete
(:class:`~man_sim.sensors.stream.SensorStream`), places them on the filter grid
(:class:`~man_sim.study.inputs.InputStream`) and steps the filter
(:class:`~man_sim.nav.online.OnlineStrapdown`) over every step that is final. Each stage is the
batch stage's own code fed in blocks, so the filter the aircraft flies on is, bit for bit, the
filter :func:`man_sim.study.navigation.navigate` runs afterwards over the same truth
(``tests/test_in_loop.py``). The filter runs one IMU step behind the truth (10 ms at 100 Hz, the
lever-arm compensation's look-ahead): the guidance reads the estimate of t_k − Δt.
"""

from __future__ import annotations

import numpy as np

from man_sim.core import truth as T
from man_sim.nav import layout as L
from man_sim.nav.online import Estimate, OnlineStrapdown, sample_at
from man_sim.nav.start import outage_step
from man_sim.sensors.stream import SensorStream
from man_sim.study.inputs import InputStream
from man_sim.study.navigation import (
    inputs_view,
    online_for,
    planned_problem,
    start_from,
    strapdown_plan,
    told_field,
)
from man_sim.study.runspec import RunSpec, sensor_seed


class InLoop:
    """The filter of ``spec`` online, fed by the flight (module docstring): a strapdown filter
    from t = 0, INS alone and the thesis formulation from the GPS/INS solution at the outage (the
    guidance flies on the truth before it)."""

    def __init__(self, spec: RunSpec):
        arch = spec.key.architecture
        if arch.name == "floor":
            raise ValueError(
                "guidance.arch: 'floor' cannot fly the aircraft (it is made from the true wind)"
            )
        self.spec = spec
        self._strapdown = arch.formulation == "strapdown"
        self.filter: OnlineStrapdown | None = None
        self.last: Estimate | None = None

    def start(self, cols, t_truth: np.ndarray, dt: float) -> None:
        """Before the first step: ``cols`` holds truth row 0; ``t_truth`` is the planned grid."""
        spec = self.spec
        first = {c: float(cols[c][0]) for c in ("lat", "lon", "h", "p_static")}
        self.sensors = SensorStream(
            t_truth, dt, first, spec.sensors, sensor_seed(spec), spec.grade, spec.key.scenario
        )
        t = np.concatenate([[t_truth[0]], self.sensors.imu.t])
        self.inputs = inp = InputStream(t, t_truth, spec.control_delay_s, spec.sensors_told)
        k0 = outage_step(t, spec.outage_s)
        self._k0 = k0 or 0  # where INS alone and the thesis formulation start
        self._truth0 = np.array([cols[c][0] for c in T.NAV])
        if self._strapdown:
            self._plan = strapdown_plan(spec, t, self._truth0, k0 is not None, k0 or 0)
        self._mag = np.full_like(inp.mag, np.nan)  # filled as the steps become final
        self._mn = told_field(spec)
        self.si = inputs_view(inp, self._mag, k0 is not None)

    def estimate(self, cols, k: int, last: bool = False) -> Estimate | None:
        """The filter after every step that truth rows 0..``k`` make final (None before its
        first step). ``last``: the flight has ended at row ``k``."""
        self.inputs.add(self.sensors.advance(cols, k))
        s = self.inputs.final(cols, last=last)
        if s is None:
            return self.last
        self._mag[s] = self.inputs.mag[s] / self._mn
        if not self._strapdown:
            for j in range(s.start, s.stop):
                self._step_from_start(j)
            return self.last
        j0 = s.start
        if j0 == 0:
            self.filter = planned_problem(self.spec, self.si, self._plan).online()
            j0 = 1
        if j0 < s.stop and (self.last is None or self.last.status == "ok"):
            # a diverged filter takes no further step: the guidance keeps its last estimate
            self.last = self.filter.steps([sample_at(self.si, j) for j in range(j0, s.stop)])
        return self.last

    def _step_from_start(self, j: int) -> None:
        """INS alone and the thesis formulation: nothing before the outage step (the guidance
        flies on the truth while GPS is up), there the GPS/INS EKF over the steps so far
        (:func:`~man_sim.study.navigation.start_from`) and the filter of
        :func:`~man_sim.study.navigation.online_for`, then a step per step."""
        if j < self._k0:
            return
        if j == self._k0:
            inp = self.inputs
            st = start_from(self.spec, inp.t, inp.dv, inp.dth, self._truth0, self.sensors.log())
            self.filter, _ = online_for(self.spec, inp, st)
        elif self.last is None or self.last.status == "ok":
            self.last = self.filter.step(sample_at(self.si, j))

    def nav(self, cols, k: int) -> tuple[float, float, float, float, float] | None:
        """What the guidance reads at truth row ``k``: (lat, lon rad, h m, vN, vE m/s) of the
        estimate, or None before the filter's first step."""
        e = self.estimate(cols, k)
        if e is None:
            return None
        x = e.x
        return float(x[L.LAT]), float(x[L.LON]), float(x[L.H]), float(x[L.VN]), float(x[L.VE])

    def finish(self, cols, k: int) -> None:
        """After the flight (last row ``k``): the filter through the last step."""
        self.estimate(cols, k, last=True)
