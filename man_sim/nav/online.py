"""The strapdown MAN filter run online: one sensor sample in, one estimate out.

A batch run (:func:`man_sim.nav.man.run_strapdown`) and an online one share one code path. Both
build the kernel's arguments with :func:`man_sim.nav.man.strapdown_setup` and advance the filter
with :func:`man_sim.nav.strapdown.strapdown_steps`: the batch run over all steps at once, the
online one a step at a time, as the samples arrive. Step k reads the sensor rows k − 1 and k only,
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
from typing import NamedTuple

import numpy as np

from man_sim.core.airframe import Airframe
from man_sim.nav import layout as L
from man_sim.nav import registry
from man_sim.nav import strapdown as SD
from man_sim.nav.man import (
    ManResult,
    StrapdownInputs,
    measurement_matrix,
    strapdown_result,
    strapdown_setup,
)
from man_sim.nav.tuning import Tuning

#: The per-step fields of :class:`Sample` that are vectors, with their length.
_VECTOR = {"dv": 3, "dth": 3, "controls": 4, "mag": 3, "gps": L.N_GPS}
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
    :attr:`~man_sim.nav.registry.Layout.labels`, velocity and wind NED), ``p_diag`` (n,) its
    variances, ``status`` ``ok``/``diverged`` and the ``message`` of a divergence."""

    t: float
    x: np.ndarray
    p_diag: np.ndarray
    status: str
    message: str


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


class OnlineStrapdown:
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
        if capacity < 2:
            raise ValueError(f"capacity {capacity}: an online run needs room for 2 steps or more")
        N = int(capacity)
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
        self._measure(0)
        su = self._su
        self._x, self._P, self._w, self._X, self._Pd, self._P9, self._INN = SD.strapdown_start(
            su.cfg, su.x0, su.P0, N
        )
        self._k = 0
        self._code, self._k_fail = SD.OK, 0

    # -------------------------------------------------------------------------------- steps

    @property
    def k(self) -> int:
        """The last step taken (0: none yet, the initial state)."""
        return self._k

    def step(self, s: Sample) -> Estimate:
        """Fuse the sample of the next step and return the estimate at ``s.t``."""
        if self._code != SD.OK:
            raise RuntimeError(f"the filter diverged at step {self._k_fail}: no further steps")
        k = self._k + 1
        if k >= len(self._raw.t):
            raise ValueError(f"step {k}: past the run's capacity of {len(self._raw.t)} steps")
        if not s.t > self._raw.t[k - 1]:
            raise ValueError(
                f"sample time {s.t} s is not after the last one, {self._raw.t[k - 1]} s"
            )
        self._write(k, s)
        self._measure(k)
        su = self._su
        code, kf = SD.strapdown_steps(
            k,
            k + 1,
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
        self._k = k
        if code != SD.OK:
            self._code, self._k_fail = int(code), int(kf)
        res_status, msg = ("ok", "") if code == SD.OK else self._why()
        return Estimate(float(s.t), self._X[k].copy(), self._Pd[k].copy(), res_status, msg)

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

    def _why(self) -> tuple[str, str]:
        r = self.result()
        return r.status, r.message

    def _write(self, k: int, s: Sample) -> None:
        """Row ``k`` of the raw inputs (and, after the setup, of the kernel's own arrays)."""
        raw = self._raw
        raw.t[k] = s.t
        raw.dv[k] = s.dv
        raw.dth[k] = s.dth
        raw.controls[k] = s.controls
        raw.rho[k] = s.rho
        for n in _AIDING:
            v = getattr(s, n)
            getattr(raw, n)[k] = np.nan if v is None else v
        if hasattr(self, "_su"):
            inp = self._su.inp
            inp.t[k] = s.t
            inp.dv[k] = s.dv
            inp.dth[k] = s.dth
            inp.ctrl[k] = s.controls
            inp.rho[k] = s.rho

    def _measure(self, k: int) -> None:
        """Row ``k`` of the kernel's measurement matrix, by
        :func:`~man_sim.nav.man.measurement_matrix` on rows k − 2 .. k (the rows it reads)."""
        j = max(0, k - 2)
        raw = self._raw
        win = StrapdownInputs(
            *(
                None if getattr(raw, f) is None else getattr(raw, f)[j : k + 1]
                for f in StrapdownInputs.__dataclass_fields__
            )
        )
        self._su.inp.z[k] = measurement_matrix(win, win.t, win.dv)[-1]
