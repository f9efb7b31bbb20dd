"""A run's navigation, built and run: where INS alone and the filters start, the strapdown
filter's problem (start, tuning, inputs), the batch run of any architecture (:func:`navigate`)
and the same filter online (:func:`online_for`). Shared by the end-to-end run
(:mod:`man_sim.study.pipeline`) and the filter in the flight loop (:mod:`man_sim.study.in_loop`);
it reads a resolved :class:`~man_sim.study.runspec.RunSpec` and the run's inputs, never a study
file."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from man_sim.nav import layout as L
from man_sim.nav.floor import air_data_floor
from man_sim.nav.gpsins import GpsInsNoise, gps_inputs
from man_sim.nav.ins import gyro_rates, run_ins
from man_sim.nav.man import ManInputs, StrapdownInputs, run_man, run_strapdown
from man_sim.nav.online import OnlineFilter, OnlineIns, OnlineStrapdown, OnlineThesis, sample_at
from man_sim.nav.registry import Architecture
from man_sim.nav.start import Start, start_state
from man_sim.nav.tuning import Tuning, carried, derive, thesis_tuning
from man_sim.study.inputs import NavInputs
from man_sim.study.runspec import RunSpec


def start_for(spec: RunSpec, inp: NavInputs, log) -> Start:
    """Where INS alone and the filters start (:func:`man_sim.nav.start.start_state`), with the
    GPS/INS EKF tuned to the nominal grade and GPS."""
    return start_from(spec, inp.t, inp.dv, inp.dth, inp.truth9[0], log)


def start_from(spec: RunSpec, t, dv, dth, truth0, log) -> Start:
    """:func:`start_for` from the filter grid ``t``, the increments (final to the outage step at
    least) and the truth at t = 0: what the filter in the loop has at the outage."""
    noise = GpsInsNoise.from_grade(spec.grade_nominal, spec.sensors_nominal.gps)
    return start_state(t, dv, dth, truth0, spec.outage_s, gps_inputs(log), noise)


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


@dataclass
class NavOut:
    """What a navigation run hands back, from the outage (step ``k0``) on: ``est`` (N−k0, 9),
    ``p_diag`` (N−k0, ≥9) or None, ``P9`` (K, 9, 9) the navigation block of P at the steps
    ``p9_steps`` (absolute step indices) or None, status and message."""

    est: np.ndarray
    p_diag: np.ndarray | None
    status: str
    message: str
    P9: np.ndarray | None = None
    p9_steps: np.ndarray | None = None


def navigate(spec: RunSpec, inp: NavInputs, st: Start) -> NavOut:
    """The run's navigation from the outage step ``st.k0`` on (:class:`NavOut`)."""
    arch = spec.key.architecture
    k0 = st.k0
    t = inp.t[k0:]
    dtv = np.diff(t, prepend=t[0])
    if arch.name == "floor":
        return NavOut(air_data_floor(inp.t, inp.truth9, inp.wind, k0), None, "ok", "")
    if arch.name == "ins":
        dv = inp.dv[k0:] - st.bias_accel * dtv[:, None]
        dth = inp.dth[k0:] - st.bias_gyro * dtv[:, None]
        est = run_ins(st.x9, t, dv, dth)
        ok = np.isfinite(est).all()
        return NavOut(est, None, "ok" if ok else "diverged", "" if ok else "non-finite INS state")
    if arch.formulation == "strapdown":
        res = strapdown_problem(spec, inp, st).run()
        every = int(res.meta["p9_every"])
        steps = np.arange(0, len(inp.t), every)
        keep = steps >= k0
        return NavOut(
            res.x[k0:, : L.NAV], res.P_diag[k0:], res.status, res.message, res.P9[keep], steps[keep]
        )
    dv = inp.dv[k0:] - st.bias_accel * dtv[:, None]
    dth = inp.dth[k0:] - st.bias_gyro * dtv[:, None]
    gyro = gyro_rates(t, dth)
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
    q, r = thesis_tuning(spec.settings.tuning, float(np.median(np.diff(t))))
    r = r * spec.key.r_scale
    x0 = np.concatenate([st.x9, gyro[1] if len(t) > 1 else np.zeros(3)])
    a, b, kp = spec.settings.sigma
    res = run_man(
        mi,
        arch.name,
        spec.airframe,
        x0,
        st.P0,
        q=q,
        r=r,
        tune=spec.settings.tuning,
        alpha=a,
        beta=b,
        kappa=kp,
    )
    return NavOut(res.x[:, : L.NAV], res.P_diag, res.status, res.message)


@dataclass
class StrapdownProblem:
    """Everything one strapdown run needs, as :func:`man_sim.nav.man.run_strapdown` takes it."""

    inputs: StrapdownInputs
    arch: Architecture
    airframe: object
    x0: np.ndarray
    P0: np.ndarray
    tuning: Tuning
    sigma: tuple[float, float, float]
    t_consider: float

    def run(self):
        return run_strapdown(
            self.inputs,
            self.arch,
            self.airframe,
            self.x0,
            self.P0,
            self.tuning,
            self.sigma,
            t_consider=self.t_consider,
        )

    def online(self) -> OnlineStrapdown:
        """The same run as :meth:`run`, to be stepped a sample at a time: fed
        ``sample_at(self.inputs, k)`` for k = 1, 2, … it gives :meth:`run`'s rows bit for bit
        (:mod:`man_sim.nav.online`)."""
        return OnlineStrapdown(
            self.arch,
            self.airframe,
            self.x0,
            self.P0,
            self.tuning,
            sample_at(self.inputs, 0),
            len(self.inputs.t),
            self.sigma,
            t_consider=self.t_consider,
        )


def strapdown_inputs(spec: RunSpec, inp: NavInputs, st: Start) -> StrapdownInputs:
    """The run's sensors as the filters take them (:class:`~man_sim.nav.man.StrapdownInputs`,
    from t = 0): raw increments, every aiding row, the magnetometer over the told Earth field's
    magnitude, and GPS only when the sortie has a GPS phase."""
    return inputs_view(inp, inp.mag / told_field(spec), st.gps_start)


def inputs_view(inp, mag: np.ndarray, gps_start: bool) -> StrapdownInputs:
    """:class:`~man_sim.nav.man.StrapdownInputs` over the arrays of ``inp`` (a
    :class:`~man_sim.study.inputs.NavInputs` or an :class:`~man_sim.study.inputs.InputStream`),
    with the magnetometer rows ``mag`` (the body field over the told |mⁿ|); the GPS rows are
    ``inp.gps`` when the sortie has a GPS phase, NaN otherwise (a sortie without a GPS outage is
    GPS-denied from t = 0 for every filter, the scenario contract of
    :class:`man_sim.flight.scenario.Gps`)."""
    gps = inp.gps if gps_start else np.full_like(inp.gps, np.nan)
    return StrapdownInputs(
        inp.t,
        inp.dv,
        inp.dth,
        inp.controls,
        inp.rho,
        inp.tas,
        inp.alpha,
        inp.beta,
        inp.h,
        mag,
        gps,
    )


def strapdown_problem(spec: RunSpec, inp: NavInputs, st: Start) -> StrapdownProblem:
    """The strapdown run of ``spec`` from t = 0: raw increments (the filter calibrates the IMU
    itself while GPS is up; consider blocks freeze at the outage), all sensor rows
    (:func:`strapdown_inputs`) and :func:`strapdown_plan`'s start and tuning."""
    plan = strapdown_plan(spec, inp.t, inp.truth9[0], st.gps_start, st.k0)
    return planned_problem(spec, strapdown_inputs(spec, inp, st), plan)


def planned_problem(spec: RunSpec, si: StrapdownInputs, plan) -> StrapdownProblem:
    """The :class:`StrapdownProblem` of :func:`strapdown_plan`'s (arch, x0, tuning, t_consider)
    over the inputs ``si``."""
    arch, x0, tun, t_cons = plan
    return StrapdownProblem(
        si, arch, spec.airframe, x0, tun.p0**2, tun, spec.settings.sigma, t_cons
    )


def online_for(spec: RunSpec, inp: NavInputs, st: Start) -> tuple[OnlineFilter, int]:
    """The run's filter online (:mod:`man_sim.nav.online`) and the step it starts at: a
    strapdown filter from t = 0, the thesis formulation and INS alone from the outage step
    ``st.k0`` with the GPS/INS EKF's solution and bias estimates, as :func:`navigate` runs them.
    Fed ``sample_at(strapdown_inputs(spec, inp, st), k)`` from the next step on, it gives
    :func:`navigate`'s estimates bit for bit (``tests/test_online.py``)."""
    arch = spec.key.architecture
    if arch.formulation == "strapdown":
        return strapdown_problem(spec, inp, st).online(), 0
    k0 = st.k0
    first = sample_at(strapdown_inputs(spec, inp, st), k0)
    cap = len(inp.t) - k0
    if arch.name == "ins":
        return OnlineIns(st.x9, first, cap, st.bias_accel, st.bias_gyro), k0
    if arch.formulation != "thesis":
        raise ValueError(f"{arch.name!r} has no online filter (formulation {arch.formulation})")
    t = inp.t[k0:]
    q, r = thesis_tuning(spec.settings.tuning, float(np.median(np.diff(t))))
    dth1 = inp.dth[k0 + 1] - st.bias_gyro * (t[1] - t[0])
    x0 = np.concatenate([st.x9, dth1 / (t[1] - t[0])])
    a, b, kp = spec.settings.sigma
    f = OnlineThesis(
        arch.name,
        spec.airframe,
        x0,
        st.P0,
        first,
        cap,
        q,
        r * spec.key.r_scale,
        spec.settings.tuning,
        a,
        b,
        kp,
        bias_accel=st.bias_accel,
        bias_gyro=st.bias_gyro,
    )
    return f, k0
