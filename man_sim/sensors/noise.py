"""Discrete noise processes shared by the sensor models (vectorised, exact discretisations).

All take a ``numpy.random.Generator`` and draw a fixed number of normals whatever the
parameters (a zero sigma multiplies its draws by zero), so turning one error term on or off
never shifts the draws of another term of the same stream.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import lfilter


def gauss_markov(w: np.ndarray, sigma: float, tau: float, dt: float) -> np.ndarray:
    """First-order Gauss-Markov process from standard normals ``w`` (shape (n, ...)).

    Exact discretisation of db/dt = -b/tau + sqrt(2 sigma^2/tau) w(t) at interval dt
    (Brown & Hwang, *Random Signals and Applied Kalman Filtering*, 4th ed., §2.9):
    b_k = phi b_{k-1} + sigma sqrt(1-phi^2) w_k,
    phi = exp(-dt/tau), started from the stationary distribution b_0 = sigma w_0.
    Returns zeros when sigma == 0 or tau <= 0.
    """
    if sigma == 0.0 or tau <= 0.0:
        return np.zeros_like(w)
    phi = float(np.exp(-dt / tau))
    x = w * (sigma * np.sqrt(1.0 - phi * phi))
    x[0] = w[0] * sigma
    return lfilter([1.0], [1.0, -phi], x, axis=0)


def random_walk(w: np.ndarray, density: float, dt: float) -> np.ndarray:
    """Random walk with density ``density`` (units/sqrt(s)): b_k = b_{k-1} + density sqrt(dt) w_k.

    Starts at the first step (b_0 = density sqrt(dt) w_0); zeros when density == 0.
    """
    if density == 0.0:
        return np.zeros_like(w)
    return np.cumsum(w * (density * np.sqrt(dt)), axis=0)


class FirstOrderLag:
    """Exact ZOH discretisation of tau dy/dt = x - y, started in steady state y_0 = x_0, fed in
    blocks: :meth:`push` carries the filter state, so any split of a series gives the one-block
    output bit for bit (``scipy.signal.lfilter`` with its final state as the next initial one).
    """

    def __init__(self, tau: float, dt: float):
        self.a = float(np.exp(-dt / tau)) if tau > 0.0 else None
        self._zi: np.ndarray | None = None

    def push(self, x: np.ndarray) -> np.ndarray:
        """The lag's output over the next samples ``x`` (1-D)."""
        x = np.asarray(x, dtype=float)
        if self.a is None or len(x) == 0:
            return np.array(x, dtype=float, copy=True)
        a = self.a
        if self._zi is None:
            self._zi = np.array([a * x[0]])
        y, self._zi = lfilter([1.0 - a], [1.0, -a], x, zi=self._zi)
        return y


def first_order_lag(x: np.ndarray, tau: float, dt: float) -> np.ndarray:
    """Exact ZOH discretisation of tau dy/dt = x - y, started in steady state y_0 = x_0
    (:class:`FirstOrderLag` over the whole series)."""
    return FirstOrderLag(tau, dt).push(x)
