"""The filter-rate view of a run: the SensorLog's streams aligned with the truth on the IMU grid.

Row k of every array covers the interval (t[k-1], t[k]] (row 0 is the start, with zero
increments); a sensor without a sample at step k is NaN there. This is the glue between the
sensor layer and ``nav/``: plain arrays, SI units, NED, radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from man_sim.core import lever
from man_sim.core import truth as T
from man_sim.nav import layout as L
from man_sim.nav.ins import gyro_rates

#: The truth columns of the navigation state, in the navigation layout's order.
NAV_COLUMNS: tuple[str, ...] = L.NAV_NAMES
#: The GPS log fields on the grid, in the layout of the GPS rows (:data:`~man_sim.nav.layout.GPS_NAMES`).
GPS_FIELDS: tuple[str, ...] = tuple(f"gps_{n}" for n in L.GPS_NAMES)


@dataclass
class NavInputs:
    """The filter-rate streams of one run (N steps, row k over (t[k-1], t[k]]).

    ``t`` (N,) s; ``rows`` the truth row of each step; ``dv`` (N, 3) m/s and ``dth`` (N, 3) rad
    the IMU increments; ``truth9`` (N, 9) the true navigation state and ``truth_rates`` (N, 3)
    the true inertial body rates (rad/s); ``controls`` (N, 4) the surfaces and throttle the VDM
    sees (:data:`~man_sim.nav.layout.CTRL_NAMES`); ``rho`` (N,) kg/m³; ``tas`` m/s, ``alpha``,
    ``beta`` rad (pitot, vanes), ``h`` m (altimeter), ``mag`` (N, 3) body field nT, ``gps``
    (N, 6) lat, lon, h, vN, vE, vD of valid GPS samples — NaN where no sample; ``wind`` (N, 3)
    the true wind NED (m/s), for the air-data floor only."""

    t: np.ndarray
    rows: np.ndarray
    dv: np.ndarray
    dth: np.ndarray
    truth9: np.ndarray
    truth_rates: np.ndarray
    controls: np.ndarray
    rho: np.ndarray
    tas: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    h: np.ndarray
    mag: np.ndarray
    gps: np.ndarray
    wind: np.ndarray


def on_grid(t_grid: np.ndarray, ts: np.ndarray, vals: np.ndarray) -> np.ndarray:
    """Samples ``vals`` at times ``ts`` placed on the filter steps of ``t_grid`` they coincide
    with (to 1 µs); NaN on the other steps (no sample that step)."""
    out = np.full(len(t_grid), np.nan)
    if len(ts) == 0:
        return out
    idx, ok = grid_steps(t_grid, ts)
    out[idx[ok]] = vals[ok]
    return out


def grid_steps(t_grid: np.ndarray, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The filter step of each sample time ``ts`` and whether it coincides with it (to 1 µs)."""
    idx = np.searchsorted(t_grid, ts - 1e-6)
    ok = (idx < len(t_grid)) & (np.abs(t_grid[np.minimum(idx, len(t_grid) - 1)] - ts) < 1e-6)
    return idx, ok


def delayed(t: np.ndarray, values: np.ndarray, delay_s: float) -> np.ndarray:
    """``values`` (N, k) as seen ``delay_s`` late: row i = values(t[i] − delay_s), linear
    interpolation between rows, the first row held before t[0]. 0 returns the input."""
    if delay_s == 0.0:
        return values
    t = np.asarray(t, dtype=np.float64)
    c = np.asarray(values, dtype=np.float64)
    out = np.empty_like(c)
    for j in range(c.shape[1]):
        out[:, j] = np.interp(t - float(delay_s), t, c[:, j])
    return out


def held(x: np.ndarray) -> np.ndarray:
    """NaN gaps filled with the last sample (leading NaNs with the first)."""
    x = np.asarray(x, dtype=np.float64).copy()
    ok = np.isfinite(x)
    if not ok.any():
        return x
    idx = np.where(ok, np.arange(len(x)), 0)
    np.maximum.accumulate(idx, out=idx)
    x = x[idx]
    x[: int(np.argmax(ok))] = x[int(np.argmax(ok))]
    return x


def at_step_ends(x: np.ndarray) -> np.ndarray:
    """A quantity at the step ends t_k from its means over the steps (row k over
    (t[k-1], t[k]]): ½(x̄_k + x̄_{k+1}), second order; the last row keeps its mean, row 0 takes
    row 1's. It looks one step ahead."""
    out = np.array(x, dtype=np.float64, copy=True)
    out[:-1] = 0.5 * (out[:-1] + out[1:])
    if len(out) > 1:
        out[0] = out[1]
    return out


def lever_compensated(t, dv, dth, tas, alpha, beta, imu_arm, vane_arm):
    """The IMU increments and the vane angles taken back to the centre of gravity with the lever
    arms the filter is told (m, body axes) and the gyro's own rates (:mod:`man_sim.core.lever`):
    Δv − [(ω_k − ω_{k−1}) × r + ½ dt (ω_k × (ω_k × r) + ω_{k−1} × (ω_{k−1} × r))], ω_k ≈
    ½(ω̄_k + ω̄_{k+1}) the rate at t_k from the mean rates ω̄ = Δθ~/dt, and the (α, β) of
    v_vane − ω_k × r, with V from the pitot (held from its last sample). Arms of 0 return the
    inputs unchanged."""
    r_imu, r_van = lever.arm(imu_arm), lever.arm(vane_arm)
    if not (r_imu.any() or r_van.any()):
        return dv, alpha, beta
    # the rate at the step's end t_k from the two means around it, ½(ω̄_k + ω̄_{k+1}): the ω̇ × r
    # term then leaves 10 % of itself in moderate turbulence, the means alone 31 % (measured,
    # tests/test_lever.py). It looks one IMU step ahead: online, the increments and vane
    # samples reach the filter one step (10 ms) late.
    w = at_step_ends(gyro_rates(t, dth))
    if r_imu.any():
        dv = dv - lever.dv_offset(w, np.diff(t, prepend=t[0]), r_imu)
    if r_van.any():
        at = np.isfinite(alpha) & np.isfinite(beta)
        V = held(tas)
        if not np.isfinite(V[at]).all():
            raise ValueError("the vanes' lever-arm compensation needs the pitot's airspeed")
        alpha, beta = alpha.copy(), beta.copy()
        _, alpha[at], beta[at] = lever.flow_at_cg(V[at], alpha[at], beta[at], w[at], r_van)
    return dv, alpha, beta


def nav_inputs(truth, log, control_delay_s: float = 0.0, told=None) -> NavInputs:
    """Align the SensorLog's IMU increments (rate f ≤ log rate) and aiding samples with the
    truth. ``control_delay_s``: the time-tag error of the surfaces the VDM sees (it gets the
    surfaces of t − delay, :func:`delayed`; the truth and the autopilot are unchanged).
    ``told``: the :class:`~man_sim.sensors.SensorConfig` the filter is told, whose IMU and vane
    lever arms are taken back to the centre of gravity here (:func:`lever_compensated`), so
    every filter and INS alone navigate the CG."""
    d = truth.data
    tt = d["t"].to_numpy()
    t = np.concatenate([[tt[0]], log.imu_t])
    rows = np.searchsorted(tt, t - 1e-9)
    if np.any(np.abs(tt[rows] - t) > 1e-6):
        raise ValueError("IMU time stamps do not fall on truth rows")
    dv = np.vstack([np.zeros(3), log.imu_dv])
    dth = np.vstack([np.zeros(3), log.imu_dtheta])
    sub = d.iloc[rows]
    mag = np.full((len(t), 3), np.nan)
    if log.mag_t is not None:
        for i in range(3):
            mag[:, i] = on_grid(t, log.mag_t, log.mag_b[:, i])
    gps = np.full((len(t), len(GPS_FIELDS)), np.nan)
    ok = np.asarray(log.gps_valid, bool)
    if ok.any():
        for i, nm in enumerate(GPS_FIELDS):
            gps[:, i] = on_grid(t, np.asarray(log.gps_t)[ok], np.asarray(getattr(log, nm))[ok])
    controls = d[list(T.CONTROLS)].to_numpy(np.float64)
    controls = delayed(tt, controls, control_delay_s)[rows] if control_delay_s else controls[rows]
    tas = on_grid(t, log.pitot_t, log.pitot_tas)
    alpha = on_grid(t, log.vane_t, log.vane_alpha)
    beta = on_grid(t, log.vane_t, log.vane_beta)
    if told is not None:
        dv, alpha, beta = lever_compensated(
            t, dv, dth, tas, alpha, beta, told.imu.lever_arm, told.vanes.position
        )
    return NavInputs(
        t=t,
        rows=rows,
        dv=dv,
        dth=dth,
        truth9=sub[list(NAV_COLUMNS)].to_numpy(np.float64),
        truth_rates=sub[list(T.INERTIAL_RATES)].to_numpy(np.float64),
        controls=controls,
        rho=sub["rho"].to_numpy(np.float64),
        tas=tas,
        alpha=alpha,
        beta=beta,
        h=on_grid(t, log.baro_t, log.baro_h),
        mag=mag,
        gps=gps,
        wind=sub[list(T.WIND)].to_numpy(np.float64),
    )


class InputStream:
    """:func:`nav_inputs` made as the sensor samples arrive, step by step, bit for bit.

    The filter grid ``t`` (N,) s is the planned IMU grid (t0, then the IMU sample times); the
    samples of :meth:`man_sim.sensors.stream.SensorStream.advance` are placed on it as they come
    (:meth:`add`). Step k is final once the IMU sample of step k + 1 is in: the lever-arm
    compensation takes the rate at t_k from the mean rates of steps k and k + 1
    (:func:`at_step_ends`), so the filter runs one IMU step (10 ms at 100 Hz) behind the sensors.
    :meth:`final` gives the steps made final since the last call; at the end of the flight,
    ``final(cols, last=True)`` makes the last step final too (with its own mean rate, as
    :func:`at_step_ends` does). Rows not final yet hold placeholders: read only final rows."""

    def __init__(self, t: np.ndarray, t_truth: np.ndarray, control_delay_s: float, told=None):
        self.t = np.asarray(t, float)
        n = len(self.t)
        self._tt = np.asarray(t_truth, float)
        self.rows = np.searchsorted(self._tt, self.t - 1e-9)
        self._delay = float(control_delay_s)
        self._arms = (
            (lever.arm(told.imu.lever_arm), lever.arm(told.vanes.position))
            if told is not None
            else (np.zeros(3), np.zeros(3))
        )
        self.dv, self.dth = np.zeros((n, 3)), np.zeros((n, 3))
        self.tas, self.alpha, self.beta, self.h = (np.full(n, np.nan) for _ in range(4))
        self.mag, self.gps = np.full((n, 3), np.nan), np.full((n, len(GPS_FIELDS)), np.nan)
        self.controls, self.rho = np.empty((n, 4)), np.empty(n)
        self._imu = 0  # IMU samples in (steps 1 … _imu)
        self._done = 0  # steps made final (0 … _done − 1)
        self._held = np.nan  # the last pitot sample of the final steps

    def _place(self, ts, vals, out) -> None:
        if len(ts):
            idx, ok = grid_steps(self.t, ts)
            out[idx[ok]] = vals[ok]

    def add(self, new: dict) -> None:
        """Place the samples of one :meth:`~man_sim.sensors.stream.SensorStream.advance`."""
        if "imu" in new:
            ts, dth, dv = new["imu"]
            i0 = self._imu + 1
            self.dth[i0 : i0 + len(ts)], self.dv[i0 : i0 + len(ts)] = dth, dv
            self._imu += len(ts)
        if "pitot" in new:
            self._place(*new["pitot"], self.tas)
        if "vanes" in new:
            ts, a, b = new["vanes"]
            self._place(ts, a, self.alpha)
            self._place(ts, b, self.beta)
        if "baro" in new:
            self._place(*new["baro"], self.h)
        if "mag" in new:
            ts, mb = new["mag"]
            for i in range(3):
                self._place(ts, mb[:, i], self.mag[:, i])
        if "gps" in new:
            g = new["gps"]
            ok = np.asarray(g["valid"], bool)
            for i, nm in enumerate(GPS_FIELDS):
                self._place(g["t"][ok], g[nm.removeprefix("gps_")][ok], self.gps[:, i])

    def final(self, cols, last: bool = False) -> slice | None:
        """Make final the steps whose inputs are all in (``cols``: the truth columns, for the
        controls and density); returns their slice, or None. ``last``: the flight has ended."""
        k1 = self._imu + 1 if last else self._imu  # steps _done … k1 − 1 become final
        k0 = self._done
        if k1 <= k0:
            return None
        rows = self.rows[k0:k1]
        if self._delay:
            tt = self._tt
            w0 = max(int(np.searchsorted(tt, tt[rows[0]] - self._delay)) - 1, 0)
            w = slice(w0, int(rows[-1]) + 1)
            ctrl = np.column_stack([cols[c][w] for c in T.CONTROLS])
            self.controls[k0:k1] = delayed(tt[w], ctrl, self._delay)[rows - w0]
        else:
            self.controls[k0:k1] = np.column_stack([cols[c][rows] for c in T.CONTROLS])
        self.rho[k0:k1] = cols["rho"][rows]
        r_imu, r_van = self._arms
        if r_imu.any() or r_van.any():
            self._compensate(k0, k1, last)
        self._done = k1
        return slice(k0, k1)

    def _compensate(self, k0: int, k1: int, last: bool) -> None:
        """:func:`lever_compensated` on steps k0 … k1 − 1, from the rows around them only."""
        # the rates at t_{k0-1} … t_{k1-1}: the window's first two rates are its own (row 0
        # takes row 1's), so it starts two steps back; and it reaches one step ahead
        a = max(k0 - 2, 0)
        b = k1 if last else k1 + 1
        t = self.t[a:b]
        w = at_step_ends(gyro_rates(t, self.dth[a:b]))
        s = slice(k0 - a, k1 - a)
        r_imu, r_van = self._arms
        if r_imu.any():
            off = lever.dv_offset(w, np.diff(t, prepend=t[0]), r_imu)
            self.dv[k0:k1] = self.dv[k0:k1] - off[s]
        if r_van.any():
            alpha, beta = self.alpha[k0:k1], self.beta[k0:k1]
            at = np.isfinite(alpha) & np.isfinite(beta)
            tas = self.tas[k0:k1]
            V = held(np.concatenate([[self._held], tas]))[1:]
            ok = np.isfinite(tas)
            if ok.any():
                self._held = float(tas[ok][-1])
            if not np.isfinite(V[at]).all():
                raise ValueError("the vanes' lever-arm compensation needs the pitot's airspeed")
            _, alpha[at], beta[at] = lever.flow_at_cg(V[at], alpha[at], beta[at], w[s][at], r_van)
