"""The VDM's fidelity to the aircraft that flies: its force and moment residual against JSBSim.

The VDM (:mod:`man_sim.nav.vdm`) reads the aircraft file's linear derivatives. Flown by the same
file (``truth: linear``) it reproduces JSBSim's loads to round-off; flown against a richer truth
(``truth: nonlinear``, :mod:`man_sim.flight.truth_model`) it has a *structural* residual that no
coefficient error describes. This module measures both on the excitation of
:func:`man_sim.flight.excite.excite` (2 s from trim at 400 Hz, surfaces, throttle and
turbulence rates excited):

    ΔF = F_JSBSim(truth) − F_VDM(model),     ΔM likewise,

the VDM evaluated on JSBSim's own air data, rates and surfaces (the rate terms with the
previous frame's c/2V, b/2V, as JSBSim forms them). :func:`structural_sigma` reduces the force
residual to the RMS specific force per body axis (m/s²): what the strapdown filter is told of
its model's structural error (:class:`man_sim.nav.tuning.Expectation`), and what
``check-aircraft --truth`` reports.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from man_sim.core.airframe import load_airframe
from man_sim.flight.excite import LOAD_LOG, excite, trimmed
from man_sim.flight.fdm import FT, LBF, PSF
from man_sim.nav.vdm import aero_hat_nb, forces_moments_batch

#: The loads compared, body axes: forces X, Y, Z (N), moments L, M, N (N·m).
LOADS: tuple[str, ...] = ("X", "Y", "Z", "L", "M", "N")
_SCALE = (LBF, LBF, LBF, LBF * FT, LBF * FT, LBF * FT)


def vdm_loads(airframe, log: dict) -> np.ndarray:
    """(K, 6) the VDM's aerodynamic loads (:data:`LOADS`, SI) of ``airframe`` on JSBSim's own
    logged inputs (:data:`man_sim.flight.excite.VDM_LOG`) from row 1 on, the rate terms with the
    previous row's c/2V, b/2V (JSBSim 1.3's aerodynamics reads them one frame late)."""
    cv, pv = airframe.coeff_vector(), airframe.params_vector()
    L = log
    return np.array(
        [
            aero_hat_nb(
                cv,
                pv,
                L["aero/qbar-psf"][k] * PSF,
                L["aero/alpha-rad"][k],
                L["aero/beta-rad"][k],
                L["aero/bi2vel"][k - 1] * L["man/aero/p-rad_sec"][k],
                L["aero/ci2vel"][k - 1] * L["man/aero/q-rad_sec"][k],
                L["aero/bi2vel"][k - 1] * L["man/aero/r-rad_sec"][k],
                L["fcs/elevator-pos-rad"][k],
                L["fcs/aileron-pos-rad"][k],
                L["fcs/rudder-pos-rad"][k],
            )
            for k in range(1, len(L["aero/qbar-psf"]))
        ]
    )


def jsbsim_loads(log: dict) -> np.ndarray:
    """(K, 6) JSBSim's logged aerodynamic loads (:data:`man_sim.flight.excite.LOAD_LOG`) in SI,
    from row 1 on (the rows :func:`vdm_loads` gives)."""
    return np.column_stack([log[p][1:] * s for p, s in zip(LOAD_LOG, _SCALE, strict=True)])


def excited_loads(
    xml_truth: Path, xml_model: Path, airspeed_mps: float = 25.0
) -> tuple[np.ndarray, np.ndarray]:
    """(JSBSim's, the VDM's) aerodynamic loads (K, 6) in :data:`LOADS` order, SI, over the
    excitation from trim at ``airspeed_mps`` flown by ``xml_truth``, the VDM read from
    ``xml_model`` (module docstring)."""
    log = excite(trimmed(xml_truth, airspeed_mps))
    return jsbsim_loads(log), vdm_loads(load_airframe(xml_model), log)


@lru_cache(maxsize=16)
def _structural(xml_truth: str, xml_model: str, airspeed_mps: float) -> tuple[float, ...]:
    ref, vdm = excited_loads(Path(xml_truth), Path(xml_model), airspeed_mps)
    m = load_airframe(Path(xml_model)).mass
    d = ref - vdm
    return tuple(float(v) for v in np.sqrt(np.mean(d[:, :3] ** 2, axis=0)) / m) + tuple(
        float(v) for v in np.sqrt(np.mean(d[:, 3:] ** 2, axis=0))
    )


def structural_residual(
    xml_truth: Path, xml_model: Path, airspeed_mps: float = 25.0
) -> dict[str, float]:
    """RMS residual of each load over the excitation: the forces as specific force (N/kg =
    m/s², divided by the model's mass), the moments in N·m (:data:`LOADS`). Cached per process."""
    vals = _structural(
        str(Path(xml_truth).resolve()), str(Path(xml_model).resolve()), float(airspeed_mps)
    )
    return dict(zip(LOADS, vals, strict=True))


def structural_sigma(xml_truth: Path, xml_model: Path, airspeed_mps: float) -> tuple[float, ...]:
    """(σ_x, σ_y, σ_z) m/s²: the RMS structural specific-force residual of the model read from
    ``xml_model`` against the aircraft ``xml_truth`` flies; exactly 0 when they are the same
    file (the VDM *is* that aircraft's model, to round-off: ``check-aircraft``)."""
    if Path(xml_truth).resolve() == Path(xml_model).resolve():
        return (0.0, 0.0, 0.0)
    r = structural_residual(xml_truth, xml_model, airspeed_mps)
    return (r["X"], r["Y"], r["Z"])


@lru_cache(maxsize=4)
def _excitation(xml_truth: str, airspeed_mps: float) -> dict:
    return excite(trimmed(Path(xml_truth), airspeed_mps))


def force_residual(truth, airframe) -> np.ndarray:
    """(N,) |f − F_VDM/m| (m/s²) along a sortie: the specific force at the CG the truth logged
    against the VDM's (aerodynamic + thrust, :func:`man_sim.nav.vdm.forces_moments_batch`) at
    the truth's own air data, air-relative rates (body rate minus the turbulence rate) and
    surfaces — the model error a filter with this ``airframe`` meets: the coefficient error it
    was given plus the structural residual of the truth it flies. Row 0 is NaN (no turbulence
    rate is logged for it)."""
    c = truth.col
    rates = [c(a) - c(b) for a, b in (("p", "p_turb"), ("q", "q_turb"), ("r", "r_turb"))]
    F = forces_moments_batch(
        airframe.coeff_vector(),
        airframe.params_vector(),
        c("tas"),
        c("alpha"),
        c("beta"),
        *rates,
        c("de"),
        c("da"),
        c("dr"),
        c("throttle"),
        c("rho"),
    )
    m = airframe.mass
    d = np.column_stack(
        [c("fx") - (F[:, 0] + F[:, 6]) / m, c("fy") - F[:, 1] / m, c("fz") - F[:, 2] / m]
    )
    out = np.sqrt(np.sum(d * d, axis=1))
    out[0] = np.nan
    return out
