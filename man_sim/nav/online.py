"""Every filter run online: one sensor sample in, one estimate out.

A batch run and an online one share one code path. For the strapdown formulation both build the
kernel's arguments with :func:`man_sim.nav.man.strapdown_setup` and advance the filter with
:func:`man_sim.nav.strapdown.strapdown_steps`: the batch run over all steps at once, the online
one a step at a time, as the samples arrive (the thesis formulation likewise with
:func:`~man_sim.nav.man.man_setup` and :func:`~man_sim.nav.thesis.man_steps`, INS alone with
:func:`~man_sim.nav.ins.ins_steps`). Step k reads the sensor rows k − 1 and k only,
so an online run fed the batch run's samples gives its estimates bit for bit (``tests/test_online.py``).

Usage, with the same arguments as :func:`~man_sim.nav.man.run_strapdown`::

    f = OnlineStrapdown("full", airframe, x0, P0, tun, first=sample0, capacity=36_001)
    for s in samples:                 # Sample at t[1], t[2], ...
        est = f.step(s)               # Estimate: est.x (n,) NED layout, est.p_diag (n,)
    res = f.result()                  # the ManResult of the steps so far

A sample (:class:`Sample`) is one row of :class:`~man_sim.nav.man.StrapdownInputs`, in its units
(SI; the magnetometer as the body field divided by the Earth field's magnitude |mⁿ|): the IMU's
increments over (t[k−1], t[k]], the controls and density at t[k], and the aiding sensors'
samples of that step (NaN, or ``None``, where a sensor has none).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from man_sim.core.airframe import Airframe
from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav import strapdown as SD
from man_sim.nav.ins import ins_steps
from man_sim.nav.man import (
    ManInputs,
    ManResult,
    StrapdownInputs,
    man_result,
    man_setup,
    measurement_matrix,
    strapdown_result,
    strapdown_setup,
)
from man_sim.nav.thesis import man_steps
from man_sim.nav.tuning import Tuning

#: The aiding fields of :class:`Sample` that are vectors, with their length.
_VECTOR = {"mag": 3, "gps": L.N_GPS}
#: The aiding sensors' fields (optional: ``None`` is "no sample this step").
_AIDING = ("tas", "alpha", "beta", "h", "mag", "gps")


@dataclass(frozen=True)
class Sample:
    """One filter step's sensors (one row of :class:`~man_sim.nav.man.StrapdownInputs`, SI).

    ``t`` s; ``dv`` (3,) m/s and ``dth`` (3,) rad, the IMU increments over (t_prev, t]
    (ignored in the first sample); ``controls`` (4,) δe, δa, δr rad and δt 0..1 at ``t``;
    ``rho`` kg/m³; ``tas`` m/s, ``alpha``, ``beta`` rad, ``h`` m, ``mag`` (3,) body field / |mⁿ|,
    ``gps`` (6,) lat, lon rad, h m, vN, vE, vD m/s: ``None`` or NaN where no sample."""

    t: float
    dv: np.ndarray
    dth: np.ndarray
    controls: np.ndarray
    rho: float
    tas: float | None = None
    alpha: float | None = None
    beta: float | None = None
    h: float | None = None
    mag: np.ndarray | None = None
    gps: np.ndarray | None = None


class Estimate(NamedTuple):
    """The filter after one step: ``t`` s, ``x`` (n,) the state (the architecture's
    :attr:`~man_sim.nav.registry.Layout.labels`, velocity and wind NED; the first nine are
    always :data:`~man_sim.nav.layout.NAV_NAMES`), ``p_diag`` (n,) its variances (``None`` for
    INS alone), ``status`` ``ok``/``diverged`` and the ``message`` of a divergence."""

    t: float
    x: np.ndarray
    p_diag: np.ndarray | None
    status: str
    message: str


class OnlineFilter(Protocol):
    """What every online filter offers (:class:`OnlineStrapdown`, :class:`OnlineThesis`,
    :class:`OnlineIns`): :meth:`step` fuses the next :class:`Sample` and returns the
    :class:`Estimate` at its time; :attr:`k` is the last step taken (0: the initial state)."""

    @property
    def k(self) -> int: ...

    def step(self, s: Sample) -> Estimate: ...


def sample_at(inputs: StrapdownInputs, k: int) -> Sample:
    """Row ``k`` of ``inputs`` as a :class:`Sample` (the batch inputs fed one at a time)."""

    def row(name):
        a = getattr(inputs, name)
        return None if a is None else a[k]

    return Sample(
        float(inputs.t[k]),
        inputs.dv[k],
        inputs.dth[k],
        inputs.controls[k],
        float(inputs.rho[k]),
        *(row(n) for n in _AIDING),
    )


class _Stepped:
    """The step count and divergence state every online filter keeps."""

    _k: int = 0
    _code: int = 0
    _k_fail: int = 0

    @property
    def k(self) -> int:
        """The last step taken (0: none yet, the initial state)."""
        return self._k

    def _next(self, t: np.ndarray, s: Sample, ahead: int = 0) -> tuple[int, float]:
        """The next step (``ahead`` more for a block of samples) and its interval (s), checked:
        no step after a divergence, none past the capacity, none that does not move time
        forward."""
        if self._code:
            raise RuntimeError(f"the filter diverged at step {self._k_fail}: no further steps")
        k = self._k + 1 + ahead
        if k >= len(t):
            raise ValueError(f"step {k}: past the run's capacity of {len(t)} steps")
        if not s.t > t[k - 1]:
            raise ValueError(f"sample time {s.t} s is not after the last one, {t[k - 1]} s")
        return k, s.t - t[k - 1]

    def _done(self, k: int, s: Sample, code: int, kf: int, X, Pd) -> Estimate:
        """Step ``k`` taken with the kernel's ``code`` (failing at ``kf``): its estimate."""
        self._k = k
        if code:
            self._code, self._k_fail = code, kf
            r = self.result()
            return Estimate(float(s.t), X[k].copy(), Pd[k].copy(), r.status, r.message)
        return Estimate(float(s.t), X[k].copy(), Pd[k].copy(), "ok", "")


class OnlineStrapdown(_Stepped):
    """A strapdown-formulation architecture stepped sample by sample (module docstring).

    ``arch``, ``airframe``, ``x0``, ``P0``, ``tun``, ``sigma``, ``p9_every`` and ``t_consider`` are
    :func:`~man_sim.nav.man.run_strapdown`'s; ``first`` the sample at the initial time (its
    increments are not used) and ``capacity`` the most steps the run may take (its buffers are
    allocated once: N rows of inputs and outputs, as a batch run of N samples)."""

    def __init__(
        self,
        arch: str | registry.Architecture,
        airframe: Airframe,
        x0,
        P0,
        tun: Tuning,
        first: Sample,
        capacity: int,
        sigma=(0.5, 2.0, 0.0),
        p9_every: int = 10,
        t_consider: float = -math.inf,
    ):
        N = _capacity(capacity)
        self._raw = StrapdownInputs(
            np.full(N, np.nan),
            np.zeros((N, 3)),
            np.zeros((N, 3)),
            np.zeros((N, 4)),
            np.full(N, np.nan),
            *(np.full((N, _VECTOR[n]) if n in _VECTOR else N, np.nan) for n in _AIDING),
        )
        self._write(0, first)
        self._su = strapdown_setup(
            self._raw, arch, airframe, x0, P0, tun, sigma, p9_every, t_consider
        )
        su = self._su
        # the kernel's arrays are the raw ones (kernel_array copies only what is not already a
        # C-contiguous float64 array), so a row written to the raw inputs is the kernel's too
        pairs = (
            (su.inp.t, self._raw.t),
            (su.inp.dv, self._raw.dv),
            (su.inp.dth, self._raw.dth),
            (su.inp.ctrl, self._raw.controls),
            (su.inp.rho, self._raw.rho),
        )
        if not all(np.shares_memory(a, b) for a, b in pairs):
            raise RuntimeError("the kernel's inputs copied the online buffers (kernel_array)")
        self._measure(0)
        self._x, self._P, self._w, self._X, self._Pd, self._P9, self._INN = SD.strapdown_start(
            su.cfg, su.x0, su.P0, N
        )

    # -------------------------------------------------------------------------------- steps

    def step(self, s: Sample) -> Estimate:
        """Fuse the sample of the next step and return the estimate at ``s.t``."""
        return self.steps([s])

    def steps(self, samples: list[Sample]) -> Estimate:
        """Fuse the samples of the next ``len(samples)`` steps in one kernel call and return
        the estimate after the last: the estimates of :meth:`step` one by one, bit for bit
        (the kernel's loop over a range of steps, the measurement rows from the rows they
        read), at less cost per step (a filter in the flight loop fuses the ~5 steps of a
        guidance interval at once)."""
        if not samples:
            raise ValueError("steps() needs at least one sample")
        k0 = self._k + 1
        for i, s in enumerate(samples):
            k, _ = self._next(self._raw.t, s, i)
            self._write(k, s)
        k1 = k0 + len(samples)
        self._measure(k0, k1)
        su = self._su
        code, kf = SD.strapdown_steps(
            k0,
            k1,
            su.inp,
            su.model,
            su.cfg,
            self._x,
            self._P,
            self._w,
            self._X,
            self._Pd,
            self._P9,
            self._INN,
        )
        return self._done(k1 - 1, samples[-1], int(code), int(kf), self._X, self._Pd)

    def result(self) -> ManResult:
        """The run so far, steps 0 .. :attr:`k`, as :func:`~man_sim.nav.man.run_strapdown`
        returns it for these samples."""
        n = self._k + 1
        k9 = (n - 1) // self._su.cfg.dec + 1
        return strapdown_result(
            self._su,
            self._X[:n],
            self._Pd[:n],
            self._P9[:k9],
            self._INN[:n],
            self._code,
            self._k_fail,
            int(SD.n_gated(self._w)),
        )

    # -------------------------------------------------------------------------------- inputs

    def _write(self, k: int, s: Sample) -> None:
        """Row ``k`` of the raw inputs, which the kernel's own arrays share."""
        raw = self._raw
        raw.t[k] = s.t
        raw.dv[k] = s.dv
        raw.dth[k] = s.dth
        raw.controls[k] = s.controls
        raw.rho[k] = s.rho
        for n in _AIDING:
            v = getattr(s, n)
            getattr(raw, n)[k] = np.nan if v is None else v

    def _measure(self, k: int, k1: int | None = None) -> None:
        """Rows ``k`` … ``k1`` − 1 (default: row ``k``) of the kernel's measurement matrix, by
        :func:`~man_sim.nav.man.measurement_matrix` on rows k − 2 .. k1 − 1 (the rows it
        reads)."""
        k1 = k + 1 if k1 is None else k1
        j = max(0, k - 2)
        raw = self._raw
        win = StrapdownInputs(
            *(
                None if getattr(raw, f) is None else getattr(raw, f)[j:k1]
                for f in StrapdownInputs.__dataclass_fields__
            )
        )
        self._su.inp.z[k:k1] = measurement_matrix(win, win.t, win.dv)[k - j :]


class OnlineThesis(_Stepped):
    """A thesis-formulation architecture (thesis §2.4.3, :func:`~man_sim.nav.man.run_man`)
    stepped sample by sample, from the GPS/INS solution at the outage.

    ``x0`` (12,), ``P0`` and ``q``, ``r`` (12,)/(13,) per-step variances, ``tune``, ``alpha``,
    ``beta``, ``kappa``, ``wind`` are :func:`~man_sim.nav.man.run_man`'s (``q`` and ``r`` are
    required: a batch run derives them from the run's median step, which an online run cannot
    know). The filter takes the IMU as the GPS/INS EKF left it: each sample's increments less
    ``bias_accel``·dt and ``bias_gyro``·dt, the gyro as the interval-mean rate (Δθ − b_g dt)/dt,
    as :func:`man_sim.study.navigation.navigate` does for the batch run."""

    def __init__(
        self,
        arch: str,
        airframe: Airframe,
        x0,
        P0,
        first: Sample,
        capacity: int,
        q,
        r,
        tune: str = "man-sim",
        alpha: float = 1e-3,
        beta: float = 2.0,
        kappa: float = 0.0,
        wind=(0.0, 0.0, 0.0),
        bias_accel=(0.0, 0.0, 0.0),
        bias_gyro=(0.0, 0.0, 0.0),
    ):
        N = _capacity(capacity)
        raw = ManInputs(
            np.full(N, np.nan),
            np.zeros((N, 3)),
            np.zeros((N, 3)),
            np.zeros((N, 4)),
            np.full(N, np.nan),
            *(np.full(N, np.nan) for _ in range(4)),
        )
        self._su = man_setup(raw, arch, airframe, x0, P0, q, r, tune, alpha, beta, kappa, wind)
        self._ba = np.asarray(bias_accel, dtype=np.float64)
        self._bg = np.asarray(bias_gyro, dtype=np.float64)
        self._write(0, first, 0.0)
        n = len(self._su.x0)
        self._X = np.full((N, n), np.nan)
        self._Pd = np.full((N, n), np.nan)
        self._INN = np.full((N, len(self._su.params[1])), np.nan)
        self._x, self._P = self._su.x0.copy(), self._su.P0.copy()
        self._X[0], self._Pd[0] = self._x, np.diag(self._P)

    def step(self, s: Sample) -> Estimate:
        """Fuse the sample of the next step and return the estimate at ``s.t``."""
        k, dt = self._next(self._su.arrays[0], s)
        self._write(k, s, dt)
        code, kf = man_steps(
            k,
            k + 1,
            *self._su.arrays,
            *self._su.params,
            self._x,
            self._P,
            self._X,
            self._Pd,
            self._INN,
        )
        return self._done(k, s, int(code), int(kf), self._X, self._Pd)

    def result(self) -> ManResult:
        """The run so far, steps 0 .. :attr:`k`, as :func:`~man_sim.nav.man.run_man` returns it
        for these samples."""
        n = self._k + 1
        return man_result(
            self._su, self._X[:n], self._Pd[:n], self._INN[:n], self._code, self._k_fail
        )

    def _write(self, k: int, s: Sample, dt: float) -> None:
        t, dv, gyro, ctrl, rho, tas, alpha, beta, h = self._su.arrays
        t[k] = s.t
        dv[k] = np.asarray(s.dv) - self._ba * dt
        if k > 0:  # the interval-mean rate of the bias-corrected increments; row 0 has none
            gyro[k] = (np.asarray(s.dth) - self._bg * dt) / dt
        ctrl[k] = s.controls
        rho[k] = s.rho
        for a, v in ((tas, s.tas), (alpha, s.alpha), (beta, s.beta), (h, s.h)):
            a[k] = np.nan if v is None else v


class OnlineIns(_Stepped):
    """INS alone (:func:`~man_sim.nav.ins.run_ins`) stepped sample by sample from ``x9`` (9,),
    the increments less ``bias_accel``·dt and ``bias_gyro``·dt (the GPS/INS EKF's estimates)."""

    def __init__(
        self,
        x9,
        first: Sample,
        capacity: int,
        bias_accel=(0.0, 0.0, 0.0),
        bias_gyro=(0.0, 0.0, 0.0),
    ):
        N = _capacity(capacity)
        self._t = np.full(N, np.nan)
        self._dv = np.zeros((N, 3))
        self._dth = np.zeros((N, 3))
        self._X = np.full((N, L.NAV), np.nan)
        self._ba = np.asarray(bias_accel, dtype=np.float64)
        self._bg = np.asarray(bias_gyro, dtype=np.float64)
        self._t[0] = first.t
        self._X[0] = np.asarray(x9, dtype=np.float64)

    def step(self, s: Sample) -> Estimate:
        """Integrate the sample's increments and return the state at ``s.t``."""
        k, dt = self._next(self._t, s)
        self._t[k] = s.t
        self._dv[k] = np.asarray(s.dv) - self._ba * dt
        self._dth[k] = np.asarray(s.dth) - self._bg * dt
        ins_steps(k, k + 1, self._t, self._dv, self._dth, self._X)
        self._k = k
        ok = bool(np.isfinite(self._X[k]).all())
        if not ok:
            self._code, self._k_fail = 3, k
        return Estimate(
            float(s.t),
            self._X[k].copy(),
            None,
            "ok" if ok else "diverged",
            "" if ok else "non-finite INS state",
        )

    def states(self) -> np.ndarray:
        """(k + 1, 9) the states so far, as :func:`~man_sim.nav.ins.run_ins` returns them."""
        return self._X[: self._k + 1]


def _capacity(capacity: int) -> int:
    if capacity < 2:
        raise ValueError(f"capacity {capacity}: an online run needs room for 2 steps or more")
    return int(capacity)
