"""The aircraft contract: what an aircraft XML must provide so that man-sim can fly it (the
flight loop and its autopilot) and model it (the VDM), and a check of a given aircraft.

An aircraft is a JSBSim folder ``NAME/NAME.xml`` with ``Systems/`` and ``Engines/``. Besides
being a valid JSBSim aircraft it must

* give the VDM its model (:mod:`man_sim.core.airframe`): ``<metrics>`` (wing area, span, chord),
  ``<mass_balance>`` (mass, inertia), a ``propulsion-constants`` system with S_prop, C_prop,
  k_motor (thrust T = ½ρ S_prop C_prop((k_motor δt)² − V²)), and its aerodynamic derivatives as
  ``aero/coeff/NAME`` properties: the linear terms of :data:`man_sim.core.airframe.COEFF_NAMES`. A
  derivative the XML does not give is zero (reported); a coefficient the VDM's model does not
  have is an error (the VDM could not reproduce JSBSim's forces);
* declare the properties the flight loop writes and the aerodynamics reads (:data:`PROPERTIES`):
  the inner-loop autopilot's set-points ``ap/*``, the pilot-script offsets ``man/script/*``,
  the turbulence rates ``man/turb/*`` that man-sim's Dryden model writes and the air-relative
  rates ``man/aero/*`` the aerodynamic functions use;
* with those, reproduce its own JSBSim forces and moments in the VDM to :data:`TOLERANCE`
  (checked on 2 s of excited flight from trim).

``python -m man_sim check-aircraft NAME|DIR|XML`` runs :func:`check` and exits 2 when the
aircraft cannot fly the pipeline.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from man_sim.core import paths
from man_sim.core.airframe import COEFF_NAMES, load_airframe
from man_sim.core.errors import ConfigError
from man_sim.flight.fdm import make_fdm
from man_sim.flight.truth_model import truth_xml
from man_sim.study.fidelity import LOADS, excited_loads, structural_residual

#: The properties the flight loop and the aerodynamics need, by purpose.
PROPERTIES: dict[str, tuple[str, ...]] = {
    "autopilot set-points (written by the guidance)": (
        "ap/enabled",
        "ap/roll-cmd-rad",
        "ap/h-agl-cmd-m",
        "ap/vt-cmd-mps",
        "ap/theta-trim-rad",
        "ap/terrain-elevation-ft",
        "ap/alt-hold",
        "ap/pitch-cmd-rad",
    ),
    "pilot-script offsets (written by the pilot plan)": (
        "man/script/elevator-offset-norm",
        "man/script/aileron-offset-norm",
        "man/script/rudder-offset-norm",
        "man/script/throttle-offset-norm",
    ),
    "turbulence rates (written by the wind model)": (
        "man/turb/p-rad_sec",
        "man/turb/q-rad_sec",
        "man/turb/r-rad_sec",
    ),
    "air-relative rates (read by the aerodynamics)": (
        "man/aero/p-rad_sec",
        "man/aero/q-rad_sec",
        "man/aero/r-rad_sec",
    ),
    "thrust constants (system propulsion-constants)": (
        "propulsion/model/S_prop-m2",
        "propulsion/model/C_prop",
        "propulsion/model/k_motor-mps",
    ),
    "surfaces and throttle (logged for the VDM)": (
        "fcs/elevator-pos-rad",
        "fcs/aileron-pos-rad",
        "fcs/rudder-pos-rad",
        "fcs/throttle-pos-norm",
    ),
}
#: Coefficients of an XML that are not derivatives of the VDM's model but are allowed.
NON_DERIVATIVES: tuple[str, ...] = ("alpha_stall-rad",)
#: Largest relative difference of the VDM's forces and moments from JSBSim's.
TOLERANCE = 1e-6


@dataclass(frozen=True)
class Finding:
    """One line of the check: ``level`` ``ok`` | ``warning`` | ``error``."""

    level: str
    item: str
    message: str


def vdm_vs_jsbsim(xml: Path, airspeed_mps: float = 25.0) -> dict[str, float]:
    """Largest relative difference of the VDM's aerodynamic forces and moments from JSBSim's
    over 2 s of excited flight from trim at ``airspeed_mps``, per component
    (:func:`man_sim.study.fidelity.excited_loads`)."""
    ref, vdm = excited_loads(xml, xml, airspeed_mps)
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-12)
    return dict(zip(LOADS, (np.abs(vdm - ref).max(axis=0) / scale).tolist(), strict=True))


def check(
    name: str | Path, airspeed_mps: float = 25.0, truth: str = "linear"
) -> tuple[Path | None, list[Finding]]:
    """Check aircraft ``name`` (a name on the search path, a folder, or an XML) against the
    contract; returns (its XML or None, the findings in order). With ``truth`` other than
    ``linear`` it also reports the VDM's *structural* residual against that truth
    (:func:`man_sim.study.fidelity.structural_residual`: what a filter is told of its linear
    model), a finding, not a failure."""
    out: list[Finding] = []
    p = Path(name)
    if p.is_dir():
        p = p / f"{p.name}.xml"
    try:
        xml = paths.find_aircraft(str(p) if p.suffix == ".xml" else str(name), "<check-aircraft>")
    except ConfigError as err:
        return None, [Finding("error", "aircraft", str(err))]
    out.append(Finding("ok", "file", str(xml)))
    try:
        af = load_airframe(xml)
    except ConfigError as err:
        return xml, out + [Finding("error", "VDM model", str(err))]
    out.append(
        Finding(
            "ok",
            "VDM model",
            f"mass {af.mass:g} kg, S {af.S:g} m², b {af.b:g} m, "
            f"c {af.c:g} m, thrust S_prop {af.s_prop:g} m², C_prop {af.c_prop:g}, "
            f"k_motor {af.k_motor:g} m/s",
        )
    )
    missing = [n for n in COEFF_NAMES if n not in af.coeffs]
    unknown = [n for n in af.coeffs if n not in COEFF_NAMES and n not in NON_DERIVATIVES]
    given = len(COEFF_NAMES) - len(missing)
    out.append(Finding("ok", "derivatives", f"{given} of the VDM's {len(COEFF_NAMES)} given"))
    if missing:
        out.append(Finding("warning", "derivatives", "absent, taken as 0: " + ", ".join(missing)))
    if unknown:
        out.append(
            Finding(
                "error",
                "derivatives",
                "not in the VDM's model (it could not reproduce JSBSim): " + ", ".join(unknown),
            )
        )
    try:
        fdm = make_fdm(xml, 1 / 400)
    except Exception as exc:  # JSBSim's own error, one line
        return xml, out + [Finding("error", "JSBSim", f"does not load: {exc}")]
    pm = fdm.get_property_manager()
    for purpose, props in PROPERTIES.items():
        absent = [q for q in props if not pm.hasNode(q)]
        if absent:
            out.append(Finding("error", purpose, "missing: " + ", ".join(absent)))
        else:
            out.append(Finding("ok", purpose, f"{len(props)} present"))
    if any(f.level == "error" for f in out):
        return xml, out
    try:
        err = vdm_vs_jsbsim(xml, airspeed_mps)
    except Exception as exc:
        return xml, out + [Finding("error", "VDM vs JSBSim", f"{type(exc).__name__}: {exc}")]
    worst = max(err.values())
    txt = ", ".join(f"{k} {v:.1e}" for k, v in err.items())
    level = "ok" if worst <= TOLERANCE else "error"
    out.append(
        Finding(
            level,
            "VDM vs JSBSim",
            f"max relative difference {txt} "
            f"(tolerance {TOLERANCE:g}, 2 s from trim at {airspeed_mps:g} m/s)",
        )
    )
    if truth != "linear" and level == "ok":
        try:
            res = structural_residual(truth_xml(xml, truth), xml, airspeed_mps)
        except ConfigError as err:
            return xml, out + [Finding("error", f"truth {truth}", str(err))]
        f = ", ".join(f"{k} {res[k]:.3g}" for k in LOADS[:3])
        m = ", ".join(f"{k} {res[k]:.3g}" for k in LOADS[3:])
        out.append(
            Finding(
                "ok",
                f"structural residual vs truth {truth}",
                f"RMS specific force {f} m/s², moments {m} N·m (2 s from trim at "
                f"{airspeed_mps:g} m/s): the σ of the filter's model-error block",
            )
        )
    return xml, out


def report(findings: list[Finding]) -> str:
    """The findings as aligned text lines."""
    w = max((len(f.item) for f in findings), default=0)
    mark = {"ok": "ok  ", "warning": "warn", "error": "FAIL"}
    return "\n".join(f"{mark[f.level]}  {f.item:<{w}}  {f.message}" for f in findings)
