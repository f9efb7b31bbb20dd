"""Strapdown IMU error model: per-axis gyro and accelerometer errors on the truth increments.

Measurement model, per triad, in rate form (Groves 2013 §4.4.6, the IMU error model, without the
g-dependent gyro term)::

    w~ = (I + M) w + b_to + b_gm(t) + b_rrw(t) + n_white

with ``M`` the scale-factor (diagonal) and misalignment (off-diagonal) matrix drawn once per
run, ``b_to`` the turn-on bias (a random constant per run), ``b_gm`` a first-order
Gauss-Markov bias of sigma = B/0.6174 and correlation time T_c (see :mod:`.grades`), ``b_rrw``
a random walk of density K, and ``n_white`` white noise of density N (ARW/VRW). Over an IMU
interval T (an integer number m of truth log intervals) the increments are::

    dtheta~_k = (I + M) dtheta_k + (b_to + b_gm,k + b_rrw,k) T + N sqrt(T) w_k

where ``dtheta_k`` is the sum of the truth increments over the interval (so an ideal IMU
reproduces the truth integrals exactly), the biases are held over the interval, and
N sqrt(T) is the standard deviation of the integral of white noise of density N over T
(IEEE Std 952-1997 Annex C: ADEV(tau) = N/sqrt(tau)). Quantization rounds the running sum of
increments to the LSB and outputs its differences, the way IMUs carry the residue, so the
error of the integrated angle stays below one LSB. Rates are the interval means
``dtheta~/T`` (the same noise, so rate ADEV(1 s) = N).

Streams: gyro and accelerometer each draw from their own generator (``rng(seed, "imu",
"gyro")`` / ``"accel"``) in a fixed order and count whatever the grade.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from man_sim.core.errors import ConfigError
from man_sim.core.seeds import rng
from man_sim.sensors.grades import ImuGrade, SensorSpec
from man_sim.sensors.noise import gauss_markov, random_walk

_OFFDIAG = ((0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1))


@dataclass(frozen=True)
class TriadErrors:
    """The per-run constants drawn for one triad (for inspection and tests), SI."""

    turn_on_bias: np.ndarray  # (3,) rad/s or m/s^2
    matrix: np.ndarray  # (3, 3) M: scale factors on the diagonal, misalignments off it


class TriadStream:
    """One triad's errors for ``n`` intervals of ``dt`` s, drawn at once (the draw order of
    :func:`corrupt_increments`), applied to the true increments as they arrive (:meth:`apply`).

    What does not depend on the truth (biases, noise) is made here; the scale-factor and
    misalignment product is written out per axis, ``Σ_j x_j M_ij``, so a block of rows rounds
    as the whole run does; quantisation carries its running sum between blocks."""

    def __init__(self, n: int, dt: float, spec: SensorSpec, gen: np.random.Generator):
        b_to = spec.turn_on_bias * gen.standard_normal(3)
        sf = spec.scale_factor * gen.standard_normal(3)
        mis = spec.misalignment * gen.standard_normal(6)
        w_gm = gen.standard_normal((n, 3))
        w_white = gen.standard_normal((n, 3))
        w_rrw = gen.standard_normal((n, 3))
        m = np.diag(sf)
        for (i, j), v in zip(_OFFDIAG, mis, strict=True):
            m[i, j] = v
        bias = b_to + gauss_markov(w_gm, spec.gm_sigma, spec.bias_tau, dt)
        bias = bias + random_walk(w_rrw, spec.rrw, dt)
        self.errors = TriadErrors(b_to, m)
        self._bias_dt = bias * dt
        self._white = (spec.white * np.sqrt(dt)) * w_white
        self._q = spec.quantization
        self._sum = np.zeros((1, 3))  # running sum of the unquantised outputs
        self._cum = np.zeros((1, 3))  # its last quantised value
        self.i = 0  #: intervals applied so far

    def apply(self, true_inc: np.ndarray) -> np.ndarray:
        """Measured increments (k, 3) of the next k intervals from their true increments."""
        x = np.asarray(true_inc, dtype=np.float64)
        i0, i1 = self.i, self.i + len(x)
        if i1 > len(self._bias_dt):
            raise ValueError(f"interval {i1} is past the {len(self._bias_dt)} drawn")
        m = self.errors.matrix
        mx = x[:, :1] * m[:, 0] + x[:, 1:2] * m[:, 1] + x[:, 2:] * m[:, 2]  # (M x)_i per row
        out = x + mx + self._bias_dt[i0:i1] + self._white[i0:i1]
        if self._q > 0.0:
            q = self._q
            run = np.cumsum(np.vstack([self._sum, out]), axis=0)[1:]
            cum = np.round(run / q) * q
            out = np.diff(np.vstack([self._cum, cum]), axis=0)
            if len(cum):
                self._sum, self._cum = run[-1:], cum[-1:]
        self.i = i1
        return out


def corrupt_increments(
    true_inc: np.ndarray, dt: float, spec: SensorSpec, gen: np.random.Generator
) -> tuple[np.ndarray, TriadErrors]:
    """Measured increments (n, 3) from true increments (n, 3) over intervals of ``dt`` s.

    Units follow the triad: rad (gyro) or m/s (accelerometer). Draw order (fixed): turn-on
    bias (3), scale factors (3), misalignments (6), then (n, 3) each of Gauss-Markov, white
    and rate-random-walk normals (:class:`TriadStream` over the whole series).
    """
    true_inc = np.asarray(true_inc, dtype=np.float64)
    tri = TriadStream(true_inc.shape[0], dt, spec, gen)
    return tri.apply(true_inc), tri.errors


def imu_divisor(dt_log: float, rate: float | None, source: str = "<config>") -> int:
    """Truth log intervals per IMU interval; ConfigError unless the rate divides the log rate."""
    if rate is None:
        return 1
    if rate <= 0:
        raise ConfigError(source, "imu.rate", f"must be > 0 Hz, got {rate}")
    ratio = 1.0 / (dt_log * rate)
    m = int(round(ratio))
    if m < 1 or abs(ratio - m) > 1e-6 * ratio:
        raise ConfigError(
            source,
            "imu.rate",
            f"{rate} Hz does not divide the truth log rate {1.0 / dt_log:g} Hz",
        )
    return m


def group_sums(rows: np.ndarray, m: int) -> np.ndarray:
    """Sums of consecutive groups of ``m`` rows (a whole number of them), each on its own: a
    block of groups gives the sums the whole series gives."""
    if m == 1:
        return np.array(rows, dtype=float, copy=True)
    return rows.reshape(-1, m, 3).sum(axis=1)


@dataclass
class ImuOutput:
    """IMU samples: ``t`` (k,) s, end of each interval (t - T, t]; ``dtheta`` (k, 3) rad;
    ``dv`` (k, 3) m/s; ``gyro`` (k, 3) rad/s and ``accel`` (k, 3) m/s^2 (interval means)."""

    t: np.ndarray
    dtheta: np.ndarray
    dv: np.ndarray
    gyro: np.ndarray
    accel: np.ndarray
    dt: float
    gyro_errors: TriadErrors
    accel_errors: TriadErrors


def simulate_imu(
    t: np.ndarray,
    dtheta_true: np.ndarray,
    dv_true: np.ndarray,
    dt: float,
    grade: ImuGrade,
    seed: int | np.random.SeedSequence,
) -> ImuOutput:
    """Corrupt true IMU-rate increments (already summed to the IMU interval ``dt``)."""
    dth, gerr = corrupt_increments(dtheta_true, dt, grade.gyro, rng(seed, "imu", "gyro"))
    dv, aerr = corrupt_increments(dv_true, dt, grade.accel, rng(seed, "imu", "accel"))
    return ImuOutput(np.asarray(t, float), dth, dv, dth / dt, dv / dt, dt, gerr, aerr)


def imu_from_truth(t, dtheta_log, dv_log, dt_log, grade, seed, rate=None, source="<config>"):
    """IMU at ``rate`` Hz (default: the log rate) from truth log-rate increment columns
    (:class:`ImuStream`'s arguments; over the whole flight at once): an :class:`ImuOutput`.

    Sample k (k = 1, 2, ...) covers truth rows (k-1)m+1 .. km and is tagged t[km].
    """
    st = ImuStream(t, dt_log, grade, seed, rate, source)
    made = st.advance(np.asarray(dtheta_log, float), np.asarray(dv_log, float), len(t) - 1)
    tt, dth, dv = made if made is not None else (np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3)))
    return ImuOutput(tt, dth, dv, dth / st.dt, dv / st.dt, st.dt, st.gyro.errors, st.accel.errors)


class ImuStream:
    """The IMU of one run made as the truth arrives: sample j (j = 1, 2, …) sums the truth
    log rows (j−1)m+1 … jm (:func:`imu_divisor`) and is made once row jm exists
    (:meth:`advance`). Over the whole flight at once it is :func:`imu_from_truth`."""

    def __init__(
        self,
        t: np.ndarray,
        dt_log: float,
        grade: ImuGrade,
        seed: int | np.random.SeedSequence,
        rate: float | None = None,
        source: str = "<config>",
    ):
        self.m = m = imu_divisor(dt_log, rate, source)
        k = (len(t) - 1) // m
        self.t = np.asarray(t, float)[m : k * m + 1 : m]
        self.dt = m * dt_log
        self.gyro = TriadStream(k, self.dt, grade.gyro, rng(seed, "imu", "gyro"))
        self.accel = TriadStream(k, self.dt, grade.accel, rng(seed, "imu", "accel"))
        self.j = 0  #: samples made so far

    def advance(self, dtheta_log: np.ndarray, dv_log: np.ndarray, k_valid: int):
        """The samples that log rows up to ``k_valid`` complete, from the log-rate increment
        columns ``dtheta_log``, ``dv_log`` (row-indexed, valid up to ``k_valid``): (t, Δθ, Δv)
        of the new samples, or None."""
        j1 = min(k_valid // self.m, len(self.t))
        if j1 <= self.j:
            return None
        rows = slice(self.j * self.m + 1, j1 * self.m + 1)
        dth = self.gyro.apply(group_sums(np.asarray(dtheta_log[rows], float), self.m))
        dv = self.accel.apply(group_sums(np.asarray(dv_log[rows], float), self.m))
        t = self.t[self.j : j1]
        self.j = j1
        return t, dth, dv
