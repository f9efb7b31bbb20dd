"""Outer-loop autopilot: path guidance and the time-tagged pilot-command script.

The inner loops (roll, pitch, altitude, airspeed holds and the yaw damper) run inside JSBSim
(``aircraft/<name>/Systems/autopilot.xml``) at the simulation rate. This module runs at the
guidance rate and writes their set-points: the bank command from the course error
(φ_c = k_χ·(χ_c − χ) + atan(V²/(g R)) on arcs, Beard & McLain 2012 eq. 6.12 and 10.13), and
the pilot script's commands, which are compiled once into a time-ordered list of property
writes executed at the exact simulation step they fall on. The script's ``rtl`` command switches
the course guidance from the scenario path to an endless orbit about home (the site origin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from man_sim.flight.paths import Follower, build
from man_sim.flight.scenario import GroundPath, PilotCmd, Scenario

G0 = 9.80665
NORM = 1.0 / math.radians(25.0)
_TWO_PI = 2 * math.pi  # surface angle (rad) -> normalised command (±25 deg travel)
RTL_RADIUS_M = PilotCmd.model_fields["radius_m"].default  # the home orbit's radius until told (m)


@dataclass(order=True, frozen=True)
class Event:
    """Set property ``prop`` to ``value`` at simulation step ``step`` (SI set-points)."""

    step: int
    prop: str
    value: float


def compile_script(sc: Scenario) -> list[Event]:
    """Turn the pilot commands into property writes at simulation steps (sorted).

    Mode properties: ``man/mode/bank`` (1: the script holds the bank in ``man/mode/bank-rad``),
    ``man/mode/heading`` (1: hold course ``man/mode/heading-rad``), ``man/mode/rtl`` (1: orbit
    home clockwise at the radius ``man/mode/rtl-radius-m``, m), handled by :class:`Guidance`.
    """
    hz = sc.sim_rate_hz
    ev: list[Event] = []

    def at(t: float, prop: str, value: float) -> None:
        ev.append(Event(int(round(t * hz)), prop, float(value)))

    for c in sc.pilot:
        end = c.t + c.duration if c.duration > 0 else None
        if c.cmd == "bank":
            at(c.t, "man/mode/bank-rad", math.radians(c.deg))
            at(c.t, "man/mode/bank", 1)
            if end is not None:
                at(end, "man/mode/bank", 0)
        elif c.cmd == "heading":
            at(c.t, "man/mode/heading-rad", math.radians(c.deg))
            at(c.t, "man/mode/heading", 1)
            if end is not None:
                at(end, "man/mode/heading", 0)
        elif c.cmd == "rtl":
            at(c.t, "man/mode/rtl-radius-m", c.radius_m)
            at(c.t, "man/mode/rtl", 1)
        elif c.cmd == "pitch":
            at(c.t, "ap/pitch-cmd-rad", math.radians(c.deg))
            at(c.t, "ap/alt-hold", 0)
            if end is not None:
                at(end, "ap/pitch-cmd-rad", 0)
                at(end, "ap/alt-hold", 1)
        elif c.cmd.endswith(("_doublet", "_3211")):
            surf = {"pitch": "elevator", "aileron": "aileron", "rudder": "rudder"}[
                c.cmd.split("_")[0]
            ]
            prop = f"man/script/{surf}-offset-norm"
            a = math.radians(c.deg) * NORM
            # a doublet: +a, −a for half the period each; a 3-2-1-1: +a, −a, +a, −a for
            # 3, 2, 1, 1 sevenths of it (Klein & Morelli 2006 §9.2)
            steps = (1, 1) if c.cmd.endswith("_doublet") else (3, 2, 1, 1)
            dt_step, t = c.period / sum(steps), c.t
            for i, n in enumerate(steps):
                at(t, prop, a if i % 2 == 0 else -a)
                t += n * dt_step
            at(c.t + c.period, prop, 0.0)
        elif c.cmd == "throttle_step":
            at(c.t, "man/script/throttle-offset-norm", c.delta)
            if end is not None:
                at(end, "man/script/throttle-offset-norm", 0.0)
        elif c.cmd == "altitude":
            at(c.t, "ap/h-agl-cmd-m", c.value)
        elif c.cmd == "airspeed":
            at(c.t, "ap/vt-cmd-mps", c.value)
    return sorted(ev)


class Guidance:
    """Course guidance along the scenario path, overridable by the script's bank/heading modes.

    The script's RTL mode replaces the path for good by a clockwise orbit of radius R about home
    (north 0, east 0: an :class:`~man_sim.flight.paths.Arc` of endless sweep), flown by the same
    vector field with the same gains: far from the circle its commanded course points home
    (χ_c = γ + λ(π/2 + atan(k (d − R)/R)) → γ + λπ as d ≫ R, γ the aircraft's bearing from home,
    d its distance; Beard & McLain 2012 eq. 10.13). A bank or heading hold active
    at the RTL keeps priority until its own end, as it does over the path.
    """

    def __init__(self, sc: Scenario):
        ap = sc.autopilot
        self._gains = (ap.path_gain, ap.orbit_gain, math.radians(ap.chi_inf_deg))
        self.follower = Follower(build(sc.path), *self._gains)
        self.home_follower: Follower | None = None  # the RTL orbit's, once commanded
        self.course = self.follower.course
        self.k_chi = ap.course_gain
        self.max_bank = math.radians(ap.max_bank_deg)
        self.modes = {
            "man/mode/bank": 0.0,
            "man/mode/bank-rad": 0.0,
            "man/mode/heading": 0.0,
            "man/mode/heading-rad": 0.0,
            "man/mode/rtl": 0.0,
            "man/mode/rtl-radius-m": RTL_RADIUS_M,
        }
        self._bank_hold = self._heading_hold = 0.0  # modes["man/mode/bank"], [".../heading"]

    def handles(self, prop: str) -> bool:
        return prop in self.modes

    def set(self, prop: str, value: float) -> None:
        self.modes[prop] = value
        self._bank_hold = self.modes["man/mode/bank"]
        self._heading_hold = self.modes["man/mode/heading"]
        if prop.startswith("man/mode/rtl"):
            self._route()

    def _route(self) -> None:
        """Point :attr:`course` at the scenario path, or (RTL on) at a fresh orbit about home of
        the radius now in ``man/mode/rtl-radius-m``."""
        if self.modes["man/mode/rtl"]:
            home = GroundPath(
                type="orbit",
                center_north_m=0.0,
                center_east_m=0.0,
                radius_m=self.modes["man/mode/rtl-radius-m"],
                direction="cw",
            )
            self.home_follower = Follower(build(home), *self._gains)
            self.course = self.home_follower.course
        else:
            self.course = self.follower.course

    def bank_command(self, n: float, e: float, vn: float, ve: float) -> float:
        """Bank command (rad) from position (m, local NE) and ground velocity (m/s), limited
        to ±``max_bank``."""
        if self._bank_hold:
            return self.modes["man/mode/bank-rad"]
        chi = math.atan2(ve, vn)
        vg2 = vn * vn + ve * ve
        if self._heading_hold:
            chi_c, curv = self.modes["man/mode/heading-rad"], 0.0
        else:
            chi_c, curv = self.course(n, e)
        # k_χ·wrap(χ_c − χ) + atan(V²κ/g), wrap inlined for speed (the one home is attitude.wrap_pi)
        err = (chi_c - chi + math.pi) % _TWO_PI - math.pi
        phi = self.k_chi * err + math.atan(vg2 * curv / G0)
        # max(-limit, min(limit, phi)), spelt out (the builtins cost more than the guidance)
        lim = self.max_bank
        phi = phi if phi < lim else lim
        return phi if phi > -lim else -lim
