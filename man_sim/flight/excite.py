"""Excited flight from trim: the short JSBSim record that the aircraft check and the VDM's
fidelity measure compare the model with (:mod:`man_sim.app.contract`,
:mod:`man_sim.study.fidelity`)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from man_sim.flight.fdm import KT, make_fdm

#: What the VDM reads of an excitation: air data, rate scales, air-relative rates, surfaces.
VDM_LOG = (
    "aero/alpha-rad",
    "aero/beta-rad",
    "aero/qbar-psf",
    "aero/ci2vel",
    "aero/bi2vel",
    "man/aero/p-rad_sec",
    "man/aero/q-rad_sec",
    "man/aero/r-rad_sec",
    "fcs/elevator-pos-rad",
    "fcs/aileron-pos-rad",
    "fcs/rudder-pos-rad",
)
#: JSBSim's aerodynamic loads, body axes: forces X, Y, Z (lbf), moments L, M, N (lbf·ft).
LOAD_LOG = (
    "forces/fbx-aero-lbs",
    "forces/fby-aero-lbs",
    "forces/fbz-aero-lbs",
    "moments/l-aero-lbsft",
    "moments/m-aero-lbsft",
    "moments/n-aero-lbsft",
)
#: What :func:`excite` logs by default.
EXCITE_LOG = VDM_LOG + LOAD_LOG
#: The excitation's JSBSim rate (Hz), and the trim point: 330 ft above a 1000 ft terrain.
RATE_HZ = 400
TERRAIN_FT, AGL_FT = 1000, 330


def excite(fdm, names=EXCITE_LOG, n: int = 800, pulse: tuple[float, float] | None = None):
    """``n`` steps at the FDM's rate from trim with surface and throttle excitation and
    turbulence rates (so the air-relative rates differ from the body rates); returns the log of
    the properties ``names`` as ``{name: array}``. Pilot offsets: elevator 0.1 sin 4t, aileron
    0.2 sin 3t, rudder 0.15 sin(2t + 1), throttle +0.1 after 1 s; man/turb p, q, r = 0.05 sin 5t,
    0.02 sin 6t, 0.03 cos 7t rad/s. ``pulse = (t0, t1)``: elevator 0.3 and full aileron inside
    that window (drives surfaces into their stops)."""
    dt = fdm.get_delta_t()
    rows = []
    for k in range(n):
        t = k * dt
        hit = pulse is not None and pulse[0] < t < pulse[1]
        fdm["man/script/elevator-offset-norm"] = 0.3 if hit else 0.1 * math.sin(4 * t)
        fdm["man/script/aileron-offset-norm"] = 1.0 if hit else 0.2 * math.sin(3 * t)
        fdm["man/script/rudder-offset-norm"] = 0.15 * math.sin(2 * t + 1)
        fdm["man/script/throttle-offset-norm"] = 0.1 if t > 1 else 0.0
        fdm["man/turb/p-rad_sec"] = 0.05 * math.sin(5 * t)
        fdm["man/turb/q-rad_sec"] = 0.02 * math.sin(6 * t)
        fdm["man/turb/r-rad_sec"] = 0.03 * math.cos(7 * t)
        fdm.run()
        rows.append([fdm[p] for p in names])
    return dict(zip(names, np.asarray(rows).T, strict=True))


def trimmed(xml: Path, airspeed_mps: float):
    """A JSBSim FDM of ``xml`` at :data:`RATE_HZ`, trimmed in level flight at ``airspeed_mps``
    (:data:`AGL_FT` above a :data:`TERRAIN_FT` terrain)."""
    fdm = make_fdm(xml, 1 / RATE_HZ)
    fdm["ic/terrain-elevation-ft"] = TERRAIN_FT
    fdm["ic/h-agl-ft"] = AGL_FT
    fdm["ic/vt-kts"] = airspeed_mps / KT
    fdm.run_ic()
    fdm.do_trim(0)
    return fdm
