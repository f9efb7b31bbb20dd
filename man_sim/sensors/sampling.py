"""Sample times for the non-IMU sensors, interpolation of truth columns onto them, and the
bookkeeping that lets a sensor be synthesised as the truth arrives (:class:`Schedule`,
:class:`Unwrap`): each sample reads only the truth rows around its time, so a block of rows
gives the same samples, bit for bit, as the whole flight at once."""

from __future__ import annotations

import numpy as np


def sample_times(t: np.ndarray, rate: float) -> np.ndarray:
    """t[0] + k/rate for every k with the time inside the truth span (s).

    When ``rate`` divides the log rate these fall on truth rows, and interpolation is exact.
    """
    span = float(t[-1] - t[0])
    n = int(np.floor(span * rate + 1e-9)) + 1
    return t[0] + np.arange(n) / rate


def interp(ts: np.ndarray, t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Linear interpolation of a truth column ``x(t)`` at ``ts``."""
    return np.interp(ts, t, x)


class Schedule:
    """The samples of a sensor at ``rate`` Hz on the truth grid ``t`` (s), made as the truth
    rows arrive.

    Sample i at ``ts[i]`` interpolates rows ``lo[i]`` (the last row at or before it) and
    ``need[i]`` (the first row at or after it, the same row when it falls on one), so it can be
    made once row ``need[i]`` exists; :func:`numpy.interp` over just those rows gives the
    value it gives over the whole column."""

    def __init__(self, t: np.ndarray, rate: float):
        self.t = np.asarray(t, dtype=float)
        self.ts = sample_times(self.t, rate)
        last = len(self.t) - 1
        self.lo = np.clip(np.searchsorted(self.t, self.ts, side="right") - 1, 0, last)
        self.need = np.minimum(np.searchsorted(self.t, self.ts, side="left"), last)
        self.i = 0  #: samples made so far

    def due(self, k_valid: int) -> slice | None:
        """The samples that rows 0..``k_valid`` complete and that are not made yet (marked
        made), or None."""
        i1 = int(np.searchsorted(self.need, k_valid, side="right"))
        if i1 <= self.i:
            return None
        s = slice(self.i, i1)
        self.i = i1
        return s

    def at(self, s: slice, x: np.ndarray) -> np.ndarray:
        """Column ``x`` (on ``t``) interpolated at the samples ``s``, from their rows only."""
        w = slice(int(self.lo[s.start]), int(self.need[s.stop - 1]) + 1)
        return interp(self.ts[s], self.t[w], x[w])


class Unwrap:
    """:func:`numpy.unwrap` (period 2π) of an angle series fed in blocks, bit for bit: the
    running sum of the 2π corrections and the last angle are carried between blocks."""

    def __init__(self):
        self._last: float | None = None
        self._sum = 0.0

    def push(self, p: np.ndarray) -> np.ndarray:
        """The unwrapped angles of the next samples ``p`` (rad)."""
        p = np.asarray(p, dtype=float)
        if len(p) == 0:
            return p.copy()
        first = self._last is None
        ext = p if first else np.concatenate([[self._last], p])
        dd = np.diff(ext)
        ddmod = np.mod(dd + np.pi, 2 * np.pi) - np.pi
        np.copyto(ddmod, np.pi, where=(ddmod == -np.pi) & (dd > 0))
        corr = ddmod - dd
        np.copyto(corr, 0, where=abs(dd) < np.pi)
        cum = np.cumsum(np.concatenate([[self._sum], corr]))[1:]
        up = np.array(p, copy=True)
        if first:
            up[1:] = p[1:] + cum
        else:
            up[:] = p + cum
        if len(cum):
            self._sum = float(cum[-1])
        self._last = float(p[-1])
        return up
