"""The pilot script's return to launch (issue 22, point 4): ``cmd: rtl`` in the scenario schema,
its mode events, the guidance's switch to the orbit about home, and the shipped RTL scenarios
(after ArduPilot's ``Deadreckoning`` autotest) flown home."""

from __future__ import annotations

import math

import numpy as np
import pytest

from man_sim.core.config import validate
from man_sim.core.earth import local_ne
from man_sim.core.errors import ConfigError
from man_sim.flight.autopilot import G0, Guidance, compile_script
from man_sim.flight.paths import Arc
from man_sim.flight.scenario import PilotCmd, Scenario, load_scenario
from man_sim.study.mission import circle_fit
from tests.conftest import flown


def _scenario(pilot: list[dict], **upd) -> Scenario:
    raw = {
        "name": "t",
        "path": {"type": "orbit", "center_north_m": 700.0, "radius_m": 150.0},
        "pilot": pilot,
        **upd,
    }
    return validate(Scenario, raw, "<test>")


def test_rtl_command_schema():
    c = PilotCmd(t=120, cmd="rtl")
    assert c.radius_m == 150.0
    assert PilotCmd(t=1, cmd="rtl", radius_m=40).radius_m == 40
    with pytest.raises(ConfigError, match="radius_m"):
        _scenario([{"t": 120, "cmd": "rtl", "radius_m": 39}])
    with pytest.raises(ConfigError, match="centre"):  # unknown keys stay errors
        _scenario([{"t": 120, "cmd": "rtl", "centre": [0, 0]}])
    with pytest.raises(ConfigError, match="cmd"):
        _scenario([{"t": 120, "cmd": "home"}])


def test_rtl_compiles_to_its_mode_events():
    sc = _scenario([{"t": 120, "cmd": "rtl", "radius_m": 200}])
    ev = compile_script(sc)
    step = 120 * sc.sim_rate_hz
    assert [(e.step, e.prop, e.value) for e in ev] == [
        (step, "man/mode/rtl", 1.0),
        (step, "man/mode/rtl-radius-m", 200.0),
    ]
    g = Guidance(sc)
    assert all(g.handles(e.prop) for e in ev)


def test_guidance_switches_to_the_orbit_about_home():
    sc = _scenario([{"t": 120, "cmd": "rtl", "radius_m": 200}])
    g = Guidance(sc)
    path_course = g.course
    for e in compile_script(sc):  # the order the flight loop applies them in
        g.set(e.prop, e.value)
    assert g.course != path_course
    (arc,) = g.home_follower.segs
    assert arc == Arc(0.0, 0.0, 200.0, 1, math.inf)
    # far north of home the commanded course points (nearly) home, south
    chi, curv = g.course(3000.0, 0.0)
    assert abs(abs(chi) - math.pi) < math.radians(5) and curv == pytest.approx(1 / 200)
    # on the circle, west of home, a clockwise orbit flies north
    chi, _ = g.course(0.0, -200.0)
    assert chi == pytest.approx(0.0, abs=1e-12)
    # the scenario path's follower is untouched, and RTL off restores it
    g.set("man/mode/rtl", 0.0)
    assert g.course == path_course


def test_bank_hold_keeps_priority_over_rtl():
    sc = _scenario([{"t": 100, "cmd": "bank", "deg": 20, "duration": 30}, {"t": 120, "cmd": "rtl"}])
    g = Guidance(sc)
    for e in compile_script(sc):
        if e.step <= 120 * sc.sim_rate_hz:
            g.set(e.prop, e.value)
    assert g.bank_command(3000.0, 0.0, 25.0, 0.0) == pytest.approx(math.radians(20))
    g.set("man/mode/bank", 0.0)  # the hold's end: the RTL orbit again
    assert g.bank_command(3000.0, 0.0, 25.0, 0.0) != pytest.approx(math.radians(20))


def test_point_mass_flies_home_and_orbits_it():
    """A coordinated-turn point mass (ψ̇ = g tan φ / V, φ the guidance's command, 20 Hz) in
    calm air, RTL from 3 km north heading north: it turns back, flies home and ends on the
    200 m orbit about home (fit centre within 2 m, radius within 2 m)."""
    sc = _scenario([{"t": 0, "cmd": "rtl", "radius_m": 200}])
    g = Guidance(sc)
    for e in compile_script(sc):
        g.set(e.prop, e.value)
    v, dt = 25.0, 0.05
    n, e, psi = 3000.0, 0.0, 0.0
    track = []
    for _ in range(int(400 / dt)):
        phi = g.bank_command(n, e, v * math.cos(psi), v * math.sin(psi))
        psi += G0 * math.tan(phi) / v * dt
        n, e = n + v * math.cos(psi) * dt, e + v * math.sin(psi) * dt
        track.append((n, e))
    last = np.array(track[-int(100 / dt) :])  # the final 100 s: two orbits
    cn, ce, r = circle_fit(last)
    assert math.hypot(cn, ce) < 2.0 and r == pytest.approx(200.0, abs=2.0)


@pytest.mark.parametrize("name, centre", [("rtl_denied", 700.0), ("rtl_long", 3000.0)])
def test_rtl_scenarios_start_on_their_loiter_and_rtl_at_the_gps_cut(name, centre):
    sc, _ = load_scenario(name)
    p, ini = sc.path, sc.initial
    assert (p.type, p.center_north_m, p.center_east_m) == ("orbit", centre, 0.0)
    # on the circle, tangent to it, clockwise
    assert math.hypot(ini.north_m - centre, ini.east_m) == pytest.approx(p.radius_m)
    bearing = math.atan2(ini.east_m, ini.north_m - centre)
    assert math.radians(ini.heading_deg) == pytest.approx((bearing + math.pi / 2) % (2 * math.pi))
    (cmd,) = sc.pilot
    assert (cmd.cmd, cmd.t, cmd.radius_m) == ("rtl", sc.gps.outage_start_s, 150.0)
    assert sc.wind.enabled and sc.wind.steady.from_deg == 270
    assert sc.wind.turbulence.enabled and sc.wind.shear.enabled


@pytest.mark.slow
def test_rtl_denied_flies_home_and_loiters_over_it():
    """JSBSim flies ``rtl_denied`` (10 m/s west wind at 100 m, moderate turbulence): no crash,
    and the final 5 min are an orbit about home (measured seed 0: centre 6.2 m from home,
    radius 155 m; seeds 1, 2: 11, 17 m)."""
    sc, _ = load_scenario("rtl_denied")
    tr = flown("rtl_denied")
    assert tr.meta["status"] == "ok", tr.meta["message"]
    d = tr.data
    s = sc.site
    n, e = local_ne(
        d.lat.to_numpy(),
        d.lon.to_numpy(),
        math.radians(s.lat_deg),
        math.radians(s.lon_deg),
        s.elevation_m,
    )
    w = d.t.to_numpy() >= sc.duration_s - 300
    cn, ce, r = circle_fit(np.column_stack([n[w], e[w]]))
    assert math.hypot(cn, ce) < 30.0
    assert r == pytest.approx(150.0, abs=20.0)
    wind = math.hypot(d.wn.mean(), d.we.mean())
    assert wind == pytest.approx(10.0, abs=1.0)  # measured 9.8 m/s
