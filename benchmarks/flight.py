"""Real-time factor of a 300 s sortie (moderate turbulence, autopilot, logging) beside bare
JSBSim stepping of the same aircraft, measured in the same process (the machine is shared
and noisy: read the ratio, not the absolute figures).

Bare stepping is ``fdm.run()`` alone on the trimmed aircraft with its XML autopilot holding
altitude and airspeed (no Python in the loop); the sortie is :func:`~man_sim.flight.sortie.fly`
as a study calls it: trim, turbulence series, guidance, wind injection, Truth logging and
the increments, DataFrame out. The two are measured alternately, best of ``--repeat``.

    python benchmarks/flight.py [SCENARIO] [--repeat N]

Targets (issue 2): >= 400x real time and >= 0.6 of the bare stepping speed.
"""

from __future__ import annotations

import argparse
import os
import time

from man_sim.flight.fdm import FT, KT, make_fdm
from man_sim.flight.scenario import load_scenario
from man_sim.flight.sortie import fly

TARGET_RT, TARGET_RATIO = 400.0, 0.6


def windy(sc):
    tb = sc.wind.turbulence.model_copy(update={"enabled": True, "intensity": "moderate"})
    return sc.model_copy(
        update={"wind": sc.wind.model_copy(update={"enabled": True, "turbulence": tb})}
    )


def bare(sc, xml, steps: int) -> float:
    """Seconds per step of plain fdm.run() on the trimmed aircraft (its XML autopilot on)."""
    fdm = make_fdm(xml, 1.0 / sc.sim_rate_hz)
    fdm["ic/lat-geod-deg"], fdm["ic/long-gc-deg"] = sc.site.lat_deg, sc.site.lon_deg
    fdm["ic/terrain-elevation-ft"] = fdm["ap/terrain-elevation-ft"] = sc.site.elevation_m / FT
    fdm["ic/h-agl-ft"] = sc.initial.h_agl_m / FT
    fdm["ic/vt-kts"] = sc.initial.airspeed_mps / KT
    fdm.run_ic()
    fdm.do_trim(0)
    fdm["ap/theta-trim-rad"] = fdm["attitude/theta-rad"]
    fdm["ap/h-agl-cmd-m"] = sc.autopilot.h_agl_m
    fdm["ap/vt-cmd-mps"] = sc.autopilot.airspeed_mps
    fdm["ap/enabled"] = 1.0
    run = fdm.run
    t = time.perf_counter()
    for _ in range(steps):
        run()
    return (time.perf_counter() - t) / steps


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", nargs="?", default="racetrack")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    sc, p = load_scenario(a.scenario)
    sc = windy(sc)
    xml = sc.aircraft_xml(p)
    steps = int(round(sc.duration_s * sc.sim_rate_hz))
    fly(sc.model_copy(update={"duration_s": 2.0}), 0, xml)  # warm numba and scipy caches
    load0 = os.getloadavg()
    t_bare, t_fly = [], []
    for i in range(a.repeat):
        t_bare.append(bare(sc, xml, steps) * steps)
        t = time.perf_counter()
        tr = fly(sc, i, xml)
        t_fly.append(time.perf_counter() - t)
        assert tr.meta["status"] == "ok", tr.meta["message"]
    load1 = os.getloadavg()
    b, f = min(t_bare), min(t_fly)
    rt_bare, rt_fly, ratio = sc.duration_s / b, sc.duration_s / f, b / f
    print(
        f"scenario {sc.name}: {sc.duration_s:.0f} s, JSBSim {sc.sim_rate_hz} Hz, "
        f"log {sc.log_rate_hz} Hz, moderate turbulence, autopilot; best of {a.repeat}"
    )
    print(
        f"bare JSBSim stepping : {b:6.3f} s  ({b / steps * 1e6:5.2f} us/step, {rt_bare:5.0f}x real time)"
    )
    print(
        f"full sortie          : {f:6.3f} s  ({f / steps * 1e6:5.2f} us/step, {rt_fly:5.0f}x real time)"
    )
    print(f"speed ratio sortie/bare: {ratio:.2f}")
    pairs = ", ".join(f"{tb / tf:.2f}" for tb, tf in zip(t_bare, t_fly, strict=True))
    print(f"  (per repeat: {pairs}; load average {load0[0]:.2f} -> {load1[0]:.2f})")
    print(
        f"targets: >= {TARGET_RT:.0f}x real time [{'met' if rt_fly >= TARGET_RT else 'NOT met'}], "
        f">= {TARGET_RATIO} of bare [{'met' if ratio >= TARGET_RATIO else 'NOT met'}]"
    )


if __name__ == "__main__":
    main()
