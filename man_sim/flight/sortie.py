"""Fly one scenario closed-loop in JSBSim and return its :class:`~man_sim.core.truth.Truth`.

Loop per log interval (``sim_rate/log_rate`` JSBSim steps): apply the script events due at
each step, ``fdm.run()``, sample specific force and inertial rates (for the IMU increments);
at the log instant read the Truth state, update the wind (turbulence, gusts, shear) and, at
the guidance rate, the bank command. Increments are the trapezoidal integral of the per-step
samples (Δv: trapezoid, second order like JSBSim's AB2 velocity integrator; Δθ: the pieces
ω_j·dt that JSBSim's attitude integrator uses, composed with the coning term).

A NaN never stops JSBSim's ``fdm.run()``: the state is checked at every log instant and
the flight ends early with ``status`` ``crashed`` (ground contact) or ``nan``.

Speed (``benchmarks/flight.py``): the loop is what Python must do per step and no more —
property nodes read by unrolled calls packed straight into preallocated double buffers,
the wind's shear and body→NED rotation compiled (:func:`~man_sim.flight.wind.wind_ned`),
the turbulence series precomputed, no per-row Python objects; the Truth arrays are built
once, vectorised, after the flight. What remains per log step is ~34 node reads, 8 wind
writes, 2 ``run()`` calls and a few dozen bytecodes; JSBSim's own step is ~70 % of the time.
"""

from __future__ import annotations

import math
import struct
import time
from collections.abc import Callable
from pathlib import Path
from typing import Protocol

import numpy as np
import pandas as pd

from man_sim.core import seeds
from man_sim.core.earth import radii
from man_sim.core.truth import COLUMNS, Truth
from man_sim.core.units import FT, G0, KT, LBF, PSF, RANKINE, SLUG, SLUG_FT3
from man_sim.flight.autopilot import Guidance, compile_script
from man_sim.flight.fdm import make_fdm
from man_sim.flight.scenario import Scenario
from man_sim.flight.wind import W20_KT, dryden_series, gust_factor, wind_constants, wind_ned

# JSBSim properties read at every log instant, in order, with their SI scale
_LOG = (
    ("position/lat-geod-rad", 1.0),
    ("position/long-gc-rad", 1.0),
    ("position/geod-alt-ft", FT),
    ("velocities/v-north-fps", FT),
    ("velocities/v-east-fps", FT),
    ("velocities/v-down-fps", FT),
    ("attitude/phi-rad", 1.0),
    ("attitude/theta-rad", 1.0),
    ("attitude/psi-rad", 1.0),
    ("velocities/p-rad_sec", 1.0),
    ("velocities/q-rad_sec", 1.0),
    ("velocities/r-rad_sec", 1.0),
    ("velocities/vt-fps", FT),
    ("aero/alpha-rad", 1.0),
    ("aero/beta-rad", 1.0),
    ("atmosphere/P-psf", PSF),
    ("atmosphere/rho-slugs_ft3", SLUG_FT3),
    ("atmosphere/T-R", RANKINE),
    ("fcs/elevator-pos-rad", 1.0),
    ("fcs/aileron-pos-rad", 1.0),
    ("fcs/rudder-pos-rad", 1.0),
    ("fcs/throttle-pos-norm", 1.0),
)
_LOG_NAMES = (
    "lat",
    "lon",
    "h",
    "vn",
    "ve",
    "vd",
    "roll",
    "pitch",
    "yaw",
    "p",
    "q",
    "r",
    "tas",
    "alpha",
    "beta",
    "p_static",
    "rho",
    "temp",
    "de",
    "da",
    "dr",
    "throttle",
)
# (h_agl is not read: JSBSim's position/h-agl-ft, FGDefaultGroundCallback::GetAGLevel, is
# geod-alt-ft minus the terrain elevation, computed here the same way, bit for bit, without
# the ground-callback query that each read of it costs)

# sampled at every JSBSim step: non-gravitational force (lbf) and inertial body rates (rad/s)
_SUB = (
    "forces/fbx-total-lbs",
    "forces/fby-total-lbs",
    "forces/fbz-total-lbs",
    "velocities/pi-rad_sec",
    "velocities/qi-rad_sec",
    "velocities/ri-rad_sec",
)
_WIND_W = (
    "atmosphere/wind-north-fps",
    "atmosphere/wind-east-fps",
    "atmosphere/gust-north-fps",
    "atmosphere/gust-east-fps",
    "atmosphere/gust-down-fps",
    "man/turb/p-rad_sec",
    "man/turb/q-rad_sec",
    "man/turb/r-rad_sec",
)


RAMP_S = 5.0  #: s over which turbulence is faded in after the trimmed start


class WindField:
    """Pre-computed turbulence series plus gust and shear evaluated at each log instant."""

    def __init__(self, sc: Scenario, n_log: int, dt_log: float, span_m: float, seed):
        w = sc.wind
        self.on = w.enabled
        st = w.steady
        self.w20 = st.speed_mps if self.on else 0.0
        # direction the wind blows towards (NED unit vector)
        to = math.radians(st.from_deg) + math.pi
        self.un, self.ue = math.cos(to), math.sin(to)
        sh = w.shear
        self.shear = self.on and sh.enabled and self.w20 > 0
        self.z0 = sh.z0_ft if sh.z0_ft is not None else (0.15 if sh.phase == "C" else 2.0)
        self._hmin = max(self.z0 * 1.01, 1.0)
        self._inv_ln20 = 1.0 / math.log(20.0 / self.z0)
        tb = w.turbulence
        self.turb: np.ndarray | None = None
        if self.on and tb.enabled:
            w20t = tb.w20_mps if tb.w20_mps is not None else W20_KT[tb.intensity] * KT
            series = dryden_series(
                n_log + 1,
                dt_log,
                sc.autopilot.airspeed_mps,
                sc.autopilot.h_agl_m,
                w20t,
                span_m,
                seeds.rng(seed, "turbulence"),
            )
            ramp = np.minimum(1.0, np.arange(n_log + 1) * dt_log / RAMP_S)[:, None]
            self.turb = series * ramp  # (n_log + 1, 6) body [u, v, w, p, q, r], faded in
        self.dt, self.n = dt_log, n_log + 1
        # discrete gusts: (start s, hold m, shape, [(axis, amplitude m/s, length m) if nonzero])
        self.gusts = [
            (
                g.start_s,
                g.hold_m,
                g.shape,
                [
                    (ax, g.amplitude_mps[ax], g.length_m[ax])
                    for ax in range(3)
                    if g.amplitude_mps[ax]
                ],
            )
            for g in (w.gusts if self.on else [])
        ]
        self.gx = [0.0] * len(self.gusts)

    def steady_ned(self, h_agl: float) -> tuple[float, float]:
        """Steady wind (m/s, NED north/east) at height ``h_agl`` (shear law if enabled;
        scalar math form of :func:`~man_sim.flight.wind.shear_speed`)."""
        if not self.on:
            return 0.0, 0.0
        if self.shear:
            h_ft = max(h_agl / FT, self._hmin)
            s = self.w20 * math.log(h_ft / self.z0) * self._inv_ln20
        else:
            s = self.w20
        return s * self.un, s * self.ue

    def writer(self, setters, i_tas: int, i_att: int):
        """Bind the wind to JSBSim: returns ``apply(k, log, i0, h_agl_ft)`` which, from the log
        row read at instant ``k`` (``log[i0:]``, JSBSim units: ``log[i0 + i_tas]`` TAS ft/s,
        ``log[i0 + i_att:][:3]`` φ θ ψ) and the height there, writes the wind for the interval
        that starts there through ``setters`` (``_WIND_W``: steady north/east + shear, body
        turbulence and gusts rotated to NED with the attitude at ``k``, all ft/s; turbulence
        rates rad/s) and returns the total wind ``[wn, we, wd]`` (m/s).

        Per log instant, so written flat for speed: shear (:meth:`steady_ned`) and rotation
        are the compiled :func:`~man_sim.flight.wind.wind_ned`, the gusts the 1−cos of
        :func:`~man_sim.flight.wind.gust_factor` in distance flown."""
        s_wn, s_we, s_gn, s_ge, s_gd, s_p, s_q, s_r = setters
        consts = wind_constants(self.w20, self.un, self.ue, self.shear, self.z0)
        # the turbulence as six flat lists of floats (no per-sample lists: 30 000 small
        # containers would trigger full garbage collections)
        tu, tv, tw, tp, tq, tr = (
            self.turb.T.tolist() if self.turb is not None else [[0.0] * self.n] * 6
        )
        gusts, gx, dt = self.gusts, self.gx, self.dt

        def apply(k: int, log, i0: int, h_agl_ft: float) -> list[float]:
            u, v, w, p, q, r = tu[k], tv[k], tw[k], tp[k], tq[k], tr[k]
            if gusts:
                t = k * dt
                tas = log[i0 + i_tas] * FT
                for i, (start, hold, shape, axes) in enumerate(gusts):
                    if t >= start:
                        gx[i] += tas * dt
                        for ax, a, d in axes:
                            f = gust_factor(gx[i], d, hold, shape)
                            if ax == 0:
                                u += a * f
                            elif ax == 1:
                                v += a * f
                            else:
                                w += a * f
            i = i0 + i_att
            wn, we, gn, ge, gd, *total = wind_ned(
                u, v, w, log[i], log[i + 1], log[i + 2], h_agl_ft, consts
            )
            s_wn(wn)
            s_we(we)
            s_gn(gn)
            s_ge(ge)
            s_gd(gd)
            s_p(p)
            s_q(q)
            s_r(r)
            return total

        return apply


def _recorder(getters, buf: bytearray) -> Callable[[int], None]:
    """``record(offset)``: read the property nodes ``getters`` and store the values as native
    doubles in ``buf`` at byte ``offset`` — one ``struct.pack_into`` over the unrolled calls
    ``g0(), g1(), …``, so no list or tuple is built per row (the JSBSim bindings have no
    vector read; unrolled calls cost about half a list comprehension over the getters, and
    packing while the values are hot beats holding ~10⁶ Python floats to convert at the end)."""
    names = [f"g{i}" for i in range(len(getters))]
    ns = dict(zip(names, getters, strict=True))
    ns["pack"], ns["buf"] = struct.Struct(f"{len(getters)}d").pack_into, buf
    args = ", ".join(f"{n}={n}" for n in ("pack", "buf", *names))
    src = f"def record(off, {args}):\n    pack(buf, off, {', '.join(f'{n}()' for n in names)})\n"
    exec(src, ns)  # noqa: S102 (source built from the names above only)
    return ns["record"]


class Navigator(Protocol):
    """A filter in the flight loop (:func:`fly`): ``start`` gets truth row 0 and the planned
    grid (s) and interval; ``nav`` the truth rows flown so far (``cols[name]`` valid to row
    ``k``) and returns what the guidance reads, (lat, lon rad, h m, vN, vE m/s), or None to fly
    on the truth; ``finish`` the last row once the flight has ended."""

    def start(self, cols, t_truth: np.ndarray, dt: float) -> None: ...

    def nav(self, cols, k: int) -> tuple[float, float, float, float, float] | None: ...

    def finish(self, cols, k: int) -> None: ...


class TruthRows:
    """The Truth's columns made from the flight's raw buffers a block of log rows at a time
    (:meth:`fill`), so a navigator in the loop sees the truth as it is flown; filled once over
    the whole flight, it is the Truth of :func:`fly`, and any split gives the same bits (every
    column is made row by row: the increments per interval from that interval's steps).

    ``cols[name]`` is the column over the planned rows, valid up to :attr:`k`."""

    def __init__(
        self, log_rows, sub_rows, wind_rows, turb, nsub, sub, dt_log, dt_sim, mass, terrain_ft
    ):
        self._A, self._B, self._W, self._turb = log_rows, sub_rows, wind_rows, turb
        self._nsub, self._sub = nsub, sub
        self._dt, self._dt_sim, self._f_scale = dt_log, dt_sim, LBF / mass
        self._terrain_ft = terrain_ft
        self.M = np.empty((len(COLUMNS), len(log_rows)))
        self.cols = dict(zip(COLUMNS, self.M, strict=True))
        self.k = -1  #: the last row filled

    def fill(self, k1: int) -> None:
        """Make rows :attr:`k` + 1 … ``k1`` (their log rows and the steps before them exist)."""
        r0 = self.k + 1
        if k1 < r0:
            return
        nsub, sub, dt_sim = self._nsub, self._sub, self._dt_sim
        A = self._A[r0 : k1 + 1].T  # one row per property
        col = {c: v[r0 : k1 + 1] for c, v in self.cols.items()}
        col["t"][:] = np.arange(r0, k1 + 1) * self._dt
        for j, ((_, scale), name) in enumerate(zip(_LOG, _LOG_NAMES, strict=True)):
            np.multiply(A[nsub + j], scale, out=col[name])
        np.multiply(A[nsub + _LOG_NAMES.index("h")] - self._terrain_ft, FT, out=col["h_agl"])
        # per-step samples in time order, from the log row before the block (the first
        # interval's start): log-instant samples interleaved with the sub-steps
        a = max(r0 - 1, 0)
        nint = k1 - a  # intervals a+1 … k1
        S = np.empty((nsub, nint * sub + 1))
        S[:, ::sub] = self._A[a : k1 + 1, :nsub].T
        if sub > 1 and nint > 0:
            B = self._B[a:k1]
            for j in range(1, sub):
                S[:, j::sub] = B[:, j - 1].T
        S[:3] *= self._f_scale
        # log-instant samples of specific force and inertial rates
        for i, c in enumerate(("fx", "fy", "fz", "p_i", "q_i", "r_i")):
            col[c][:] = S[i, (r0 - a) * sub :: sub]
        # increments over each log interval from the per-step samples: Δv the trapezoid, Δθ the
        # angle pieces ω_j·dt (ω at the start of each step, as JSBSim's Buss1/Euler integrators)
        first = 1 if r0 == 0 else 0  # row 0 has no interval before it
        if first:
            for c in ("dvx", "dvy", "dvz", "dthx", "dthy", "dthz"):
                col[c][0] = 0.0
        if nint > 0:
            trap = 0.5 * dt_sim * (S[:3, 1:] + S[:3, :-1])
            ang = dt_sim * S[3:, :-1]
            dv = trap.reshape(3, nint, sub)
            acc = dv[:, :, 0].copy()
            for j in range(1, sub):
                acc += dv[:, :, j]
            for i, c in enumerate(("dvx", "dvy", "dvz")):
                col[c][first:] = acc[i]
            # Δθ: rotation vector of the interval, the sub-step pieces composed with the coning
            # term (Bortz; Groves 2013 eq. 5.97): rv ← rv + b + ½ rv × b
            pieces = ang.reshape(3, nint, sub)
            r_0, r_1, r_2 = (pieces[i, :, 0].copy() for i in range(3))
            for j in range(1, sub):
                b0, b1, b2 = pieces[0, :, j], pieces[1, :, j], pieces[2, :, j]
                c0, c1, c2 = r_1 * b2 - r_2 * b1, r_2 * b0 - r_0 * b2, r_0 * b1 - r_1 * b0
                r_0, r_1, r_2 = r_0 + b0 + 0.5 * c0, r_1 + b1 + 0.5 * c1, r_2 + b2 + 0.5 * c2
            col["dthx"][first:], col["dthy"][first:], col["dthz"][first:] = r_0, r_1, r_2
        W = self._W[r0 : k1 + 1]
        col["wn"][:], col["we"][:], col["wd"][:] = W[:, 0], W[:, 1], W[:, 2]
        # turbulence rates applied during (t_k-1, t_k] were written at row k-1
        for i, c in enumerate(("p_turb", "q_turb", "r_turb")):
            if first:
                col[c][0] = 0.0
            col[c][first:] = (
                self._turb[r0 + first - 1 : k1, 3 + i] if self._turb is not None else 0.0
            )
        self.k = k1


def fly(
    sc: Scenario,
    seed: int | np.random.SeedSequence,
    xml: Path,
    scenario_path: str = "",
    fg_out: str | None = None,
    realtime: float | None = None,
    navigator: Navigator | None = None,
) -> Truth:
    """Fly ``sc`` with the aircraft ``xml``; ``seed`` drives turbulence. Returns the Truth.

    ``fg_out``: a JSBSim output-directive XML (e.g. FlightGear streaming); ``realtime``: if
    given, pace the loop to that multiple of real time (1.0 = real time) for live watching.
    ``navigator``: a filter in the loop (:class:`Navigator`): the guidance then flies on its
    estimate, and the altitude hold holds the estimated height (its command is moved by the
    filter's height error, h_cmd + h − ĥ); the inner loops (attitude, airspeed) stay on the truth.
    """
    wall0 = time.perf_counter()
    sub = sc.sim_rate_hz // sc.log_rate_hz
    dt_sim = 1.0 / sc.sim_rate_hz
    dt_log = 1.0 / sc.log_rate_hz
    n_log = int(round(sc.duration_s * sc.log_rate_hz))
    fdm = make_fdm(xml, dt_sim)
    if fg_out:
        fdm.set_output_directive(fg_out)

    site, ini, ap = sc.site, sc.initial, sc.autopilot
    lat0, lon0 = math.radians(site.lat_deg), math.radians(site.lon_deg)
    rn0, re0 = radii(lat0)
    h0 = site.elevation_m
    mperlat, mperlon = rn0 + h0, (re0 + h0) * math.cos(lat0)
    span = fdm["metrics/bw-ft"] * FT
    wind = WindField(sc, n_log, dt_log, span, seed)

    fdm["ic/lat-geod-rad"] = lat0 + ini.north_m / mperlat
    fdm["ic/long-gc-rad"] = lon0 + ini.east_m / mperlon
    fdm["ic/terrain-elevation-ft"] = fdm["ap/terrain-elevation-ft"] = h0 / FT
    fdm["ic/h-agl-ft"] = ini.h_agl_m / FT
    # start in the steady wind at the commanded airspeed, level, along the heading (β = 0):
    # the ground velocity is the air velocity plus the wind, and JSBSim keeps a ground velocity
    # set in NED when the wind is set after it (ic/vw-north-fps is read-only: written, it is
    # ignored, and a wind set before ic/vt-kts turns the air velocity, measured)
    wn0, we0 = wind.steady_ned(ini.h_agl_m)
    psi0 = math.radians(ini.heading_deg)
    fdm["ic/psi-true-rad"] = psi0
    fdm["ic/vn-fps"] = (ini.airspeed_mps * math.cos(psi0) + wn0) / FT
    fdm["ic/ve-fps"] = (ini.airspeed_mps * math.sin(psi0) + we0) / FT
    fdm["ic/vd-fps"] = 0.0
    fdm["ic/vw-mag-fps"] = math.hypot(wn0, we0) / FT
    fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(we0, wn0))  # the way it blows (NED)
    fdm.run_ic()
    fdm["atmosphere/wind-north-fps"], fdm["atmosphere/wind-east-fps"] = wn0 / FT, we0 / FT
    status, message = "ok", ""
    try:
        fdm.do_trim(0)
    except Exception as exc:  # JSBSim raises TrimFailureException as a generic error
        status, message = "error", f"trim failed: {exc}"
    trim_res = (
        max(
            abs(fdm["accelerations/udot-ft_sec2"]),
            abs(fdm["accelerations/vdot-ft_sec2"]),
            abs(fdm["accelerations/wdot-ft_sec2"]),
        )
        * FT
        / G0
    )
    fdm["ap/theta-trim-rad"] = fdm["attitude/theta-rad"]
    fdm["ap/h-agl-cmd-m"] = ap.h_agl_m
    fdm["ap/vt-cmd-mps"] = ap.airspeed_mps
    fdm["ap/enabled"] = 1.0
    mass = fdm["inertia/mass-slugs"] * SLUG

    pm = fdm.get_property_manager()
    get_sub = tuple(pm.get_node(p).get_double_value for p in _SUB)
    # at log instants one read covers the per-step sample and the state: row = sub + log values
    get_all = get_sub + tuple(pm.get_node(p).get_double_value for p, _ in _LOG)
    nsub, ncol = len(get_sub), len(get_all)
    set_wind = tuple(pm.get_node(p).set_double_value for p in _WIND_W)
    set_roll = pm.get_node("ap/roll-cmd-rad").set_double_value
    events = compile_script(sc)
    h_cmd = [ap.h_agl_m, 0.0]  # the altitude hold's command and the filter's height error
    set_h_cmd = pm.get_node("ap/h-agl-cmd-m").set_double_value
    guid = Guidance(sc)
    bank_command = guid.bank_command
    g_every = max(1, int(round(sc.log_rate_hz / ap.guidance_hz)))
    run = fdm.run
    I_LAT, I_LON, I_ALT, I_TAS, I_VN, I_VE, I_PHI = (
        nsub + _LOG_NAMES.index(c) for c in ("lat", "lon", "h", "tas", "vn", "ve", "roll")
    )
    # the ground callback's terrain elevation, exactly (reading ic/terrain-elevation-ft back
    # gives a recomputed value that differs in the last bits)
    terrain_ft = h0 / FT
    h_floor = 0.3 / FT

    # preallocated C-double buffers filled in place row by row (numpy views them at the end):
    # log rows of ncol values at each log instant, nsub values per sub-step between them
    log_bytes = bytearray((n_log + 1) * ncol * 8)
    sub_bytes = bytearray(n_log * (sub - 1) * nsub * 8)
    log = memoryview(log_bytes).cast("d")  # to read back the few values the loop needs
    record_all, record_sub = _recorder(get_all, log_bytes), _recorder(get_sub, sub_bytes)
    sub_row_bytes = nsub * 8
    i0 = 0  # index in log of the current row
    sub_off = 0  # byte offset of the next sub-step row
    record_all(0)
    wind_rows = np.empty((n_log + 1, 3))  # wind applied over the interval ending there
    wind_rows[0] = wn0, we0, 0.0
    rows = TruthRows(
        np.frombuffer(log_bytes).reshape(n_log + 1, ncol),
        np.frombuffer(sub_bytes).reshape(n_log, sub - 1, nsub) if sub > 1 else None,
        wind_rows,
        wind.turb,
        nsub,
        sub,
        dt_log,
        dt_sim,
        mass,
        terrain_ft,
    )
    cur_wind = [wn0, we0, 0.0]
    if navigator is not None:
        rows.fill(0)
        navigator.start(rows.cols, np.arange(n_log + 1) * dt_log, dt_log)

    # script events: an event at step s is applied just before the s-th fdm.run() (steps
    # counted from 1; one at step 0 with the first); only the log intervals that hold one
    # are stepped through the event check
    ev_steps = [max(e_.step, 1) for e_ in events]
    ev_i, n_ev = 0, len(events)

    def interval_of(i: int) -> int:  # log interval k holds the steps (k-1)·sub+1 … k·sub
        return (ev_steps[i] + sub - 1) // sub if i < n_ev else -1

    ev_k = interval_of(0)

    def step_with_events(k: int) -> None:
        nonlocal ev_i, sub_off
        for step in range((k - 1) * sub + 1, k * sub + 1):
            while ev_i < n_ev and ev_steps[ev_i] <= step:
                e_ = events[ev_i]
                if guid.handles(e_.prop):
                    guid.set(e_.prop, e_.value)
                elif e_.prop == "ap/h-agl-cmd-m":
                    h_cmd[0] = e_.value
                    fdm[e_.prop] = e_.value + h_cmd[1]
                else:
                    fdm[e_.prop] = e_.value
                ev_i += 1
            run()
            if step < k * sub:
                record_sub(sub_off)
                sub_off += sub_row_bytes

    wind_on = wind.on
    apply_wind = wind.writer(set_wind, I_TAS, I_PHI)
    if wind_on:
        cur_wind = apply_wind(0, log, 0, log[I_ALT] - terrain_ft)

    sub_m1 = (None,) * (sub - 1)
    g_left = 1  # log intervals to the next guidance update
    pace0 = time.perf_counter()
    for k in range(1, n_log + 1 if status == "ok" else 1):
        if realtime:
            lag = k * dt_log / realtime - (time.perf_counter() - pace0)
            if lag > 0:
                time.sleep(lag)
        g_left -= 1
        if not g_left:
            g_left = g_every
            est = None
            if navigator is not None:
                rows.fill(k - 1)
                est = navigator.nav(rows.cols, k - 1)
            if est is None:
                set_roll(
                    bank_command(
                        (log[i0 + I_LAT] - lat0) * mperlat,
                        (log[i0 + I_LON] - lon0) * mperlon,
                        log[i0 + I_VN] * FT,
                        log[i0 + I_VE] * FT,
                    )
                )
            else:
                lat_e, lon_e, h_e, vn_e, ve_e = est
                set_roll(
                    bank_command((lat_e - lat0) * mperlat, (lon_e - lon0) * mperlon, vn_e, ve_e)
                )
                h_cmd[1] = log[i0 + I_ALT] * FT - h_e
                set_h_cmd(h_cmd[0] + h_cmd[1])
        if k == ev_k:
            step_with_events(k)
            ev_k = interval_of(ev_i)
        else:
            for _ in sub_m1:
                run()
                record_sub(sub_off)
                sub_off += sub_row_bytes
            run()
        i0 += ncol
        record_all(i0 * 8)
        wind_rows[k] = cur_wind
        h_agl_ft = log[i0 + I_ALT] - terrain_ft
        if not h_agl_ft > h_floor:  # also catches NaN
            status = "nan" if math.isnan(h_agl_ft) else "crashed"
            message = f"{'state became NaN' if status == 'nan' else 'ground contact'} at t = {k * dt_log:.2f} s"
            break
        if wind_on:
            cur_wind = apply_wind(k, log, i0, h_agl_ft)

    nrow = i0 // ncol + 1
    log.release()
    rows.fill(nrow - 1)
    if navigator is not None:
        navigator.finish(rows.cols, nrow - 1)
    M = rows.M[:, :nrow]
    df = pd.DataFrame(M.T, columns=list(COLUMNS), copy=False)
    meta = {
        "dt": dt_log,
        "dt_sim": dt_sim,
        "scenario": sc.name,
        "scenario_path": str(scenario_path),
        "aircraft": str(xml),
        "terrain_h": h0,
        "mass": mass,
        "trim_residual_g": trim_res,
        "site": sc.site.model_dump(),
        "status": status,
        "message": message,
        "wall_s": time.perf_counter() - wall0,
        "gps_outage_start_s": sc.gps.outage_start_s,
        "seed": int(seed) if not isinstance(seed, np.random.SeedSequence) else str(seed.entropy),
    }
    return Truth(df, meta)
