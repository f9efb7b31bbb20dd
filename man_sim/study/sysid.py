"""System identification from a flown sortie: fly, synthesize the sensors, identify, write.

The data flow of every run (:mod:`man_sim.study.pipeline`): the scenario's truth, the sensors as
built for the run's world (``aiding``, ``truth``, IMU grade, seed), the filter-rate inputs
(:func:`man_sim.study.inputs.nav_inputs`, the lever arms taken back to the CG), then
:func:`man_sim.nav.identify.identify` on *measured* data only (:func:`flight_data`): the IMU's
specific force and rates, their differenced rates, pitot and vanes, the altimeter's ISA density,
the logged surfaces and throttle, with V, α and β reconstructed from the GPS/INS EKF's velocity
and attitude (GPS on throughout) and a constant wind the air data give. The gyros' rates stand
for the aerodynamic ones (calm air; the Earth rate they also hold, 7·10⁻⁵ rad/s, is 3·10⁻⁷ of
q̂).

:func:`write_coefficients` writes what a flight-test engineer reads: each coefficient with its
file value, its estimate and standard errors (OLS, and corrected for coloured residuals), R² and
the residual RMS per axis, and the coefficients the manoeuvres do not identify.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml
from scipy.signal import butter, filtfilt

from man_sim.core.airframe import load_airframe
from man_sim.core.attitude import euler_to_dcm_batch
from man_sim.nav import identify as ident
from man_sim.nav.gpsins import GpsInsNoise, gps_inputs, run_gpsins
from man_sim.nav.ins import gyro_rates
from man_sim.sensors.airdata import ISA_L, ISA_R, ISA_T0, isa_pressure
from man_sim.study import streams
from man_sim.study.inputs import NavInputs, at_step_ends, held, nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import resolve


@dataclass
class SysidRun:
    """One identification: the run key it flew, the measured data and the result."""

    key: RunKey
    data: ident.FlightData
    result: ident.Identification


def isa_density(h: np.ndarray) -> np.ndarray:
    """ρ (kg/m³) of the ISA troposphere at pressure altitude ``h`` (m): p(h)/(R T(h))."""
    h = np.asarray(h, dtype=np.float64)
    return isa_pressure(h) / (ISA_R * (ISA_T0 - ISA_L * h))


def air_from_inertial(est: np.ndarray, tas, alpha, beta, iterations: int = 4) -> tuple:
    """(V, α, β, wind NED, pitot scale factor, pitot bias) reconstructed from the GPS/INS
    estimate ``est`` (N, 9): the air-relative body velocity C_n^b (vⁿ − ŵ), with the sortie's
    constant horizontal wind ŵ and the pitot's calibration found together (the data-compatibility step of a
    flight test, Klein & Morelli 2006 ch. 10), by a fixed point: ŵ the mean over the air-data
    samples of vⁿ − C_b^n v_air^b((V~ − b)/(1 + s), α~, β~); then (s, b) the least-squares fit of
    V~ = (1 + s) V + b to the reconstructed V (the sortie's three trim airspeeds separate them).
    The pitot's and vanes' own noise (2 m/s and 0.2° by default) would put errors in the
    regressors, which bias an equation-error fit; the inertial velocity's are centimetres per
    second. A pitot scale factor left in (2 % in the ``calibrated`` world) would scale q̄, so
    every coefficient, by 4 %."""
    cbn = euler_to_dcm_batch(est[:, 6], est[:, 7], est[:, 8])
    vn = est[:, 3:6]
    at = np.isfinite(tas) & np.isfinite(alpha) & np.isfinite(beta)
    ca, sa, cb, sb = np.cos(alpha[at]), np.sin(alpha[at]), np.cos(beta[at]), np.sin(beta[at])
    unit = np.column_stack([ca * cb, sb, sa * cb])
    scale, bias = 0.0, 0.0
    for _ in range(iterations):
        vb = ((tas[at] - bias) / (1.0 + scale))[:, None] * unit
        wind = np.mean(vn[at] - np.einsum("nij,nj->ni", cbn[at], vb), axis=0)
        wind[2] = 0.0  # horizontal: a vane's α bias would otherwise come back as a vertical wind
        u, v, w = np.einsum("nji,nj->ni", cbn, vn - wind).T
        V = np.sqrt(u * u + v * v + w * w)
        (g, bias), *_ = np.linalg.lstsq(
            np.column_stack([V[at], np.ones(int(at.sum()))]), tas[at], rcond=None
        )
        scale = g - 1.0
    return V, np.arctan2(w, u), np.arcsin(v / V), wind, scale, bias


#: Hz: the crossover of the angle of attack's complementary filter (:func:`complementary`)
CROSSOVER_HZ = 0.2
#: Hz: the zero-phase low-pass of the vane's sideslip (:func:`smoothed`; the inputs' content is
#: below ~2 Hz; the vane's white noise, 0.2° at 50 Hz, shrinks to 0.07°)
SMOOTH_HZ = 3.0


def compatible(vane: np.ndarray, inertial: np.ndarray, gain: bool = True) -> np.ndarray:
    """The vane corrected for its bias b and gain error u, fitted against the inertial angle
    over the sortie (vane = (1 + u) inertial + b, least squares; the data-compatibility step of
    a flight test, Klein & Morelli 2006 ch. 10): (vane − b)/(1 + u). A calibrated vane keeps
    0.5° of bias and 2 % of gain (``aiding: calibrated``); left in, the bias goes into C_L0 and
    the identified model misses the held-out sortie's lift by 5 %. ``gain=False`` fits the bias
    alone (the sideslip: the inertial β carries the EKF's heading error, which would attenuate
    the fitted gain)."""
    ok = np.isfinite(vane) & np.isfinite(inertial)
    if ok.sum() < 30:
        return vane
    if not gain:
        return vane - float(np.mean(vane[ok] - inertial[ok]))
    A = np.column_stack([inertial[ok], np.ones(int(ok.sum()))])
    (g, b), *_ = np.linalg.lstsq(A, vane[ok], rcond=None)
    return (vane - b) / g


def smoothed(t: np.ndarray, x: np.ndarray, cutoff_hz: float = SMOOTH_HZ) -> np.ndarray:
    """``x`` (NaN where no sample) held between samples, then low-passed without phase shift
    (a 4th-order Butterworth run forward and backward, scipy's ``filtfilt``) at ``cutoff_hz``;
    NaN before the first sample."""
    x = np.asarray(x, dtype=np.float64)
    ok = np.isfinite(x)
    out = np.full_like(x, np.nan)
    if ok.sum() < 30:
        return out
    fs = 1.0 / float(np.median(np.diff(t)))
    b, a = butter(4, cutoff_hz / (0.5 * fs))
    first = int(np.argmax(ok))
    out[first:] = filtfilt(b, a, held(x)[first:])
    return out


def complementary(
    t: np.ndarray, inertial: np.ndarray, vane: np.ndarray, crossover_hz: float = CROSSOVER_HZ
) -> np.ndarray:
    """A flow angle from the inertial reconstruction above ``crossover_hz`` and the vane below
    it: x = x_in + LP(x_vane − x_in), LP a 2nd-order Butterworth run forward and backward
    (scipy's ``filtfilt``: no phase shift), the vane held between its samples. The inertial
    angle is precise from sample to sample but carries the EKF's slowly varying attitude error
    (0.09° of pitch, tenths of a degree of heading with a tactical IMU); the vane is unbiased
    on average (up to its calibration) but noisy (0.2° at 50 Hz). Regressor errors bias an
    equation-error fit, the more the more collinear the regressors (α with δe across trims):
    measured on ``sysid``, tactical: the inertial α alone left C_Lα 2.3 % low, the smoothed vane
    alone 1.1 %, blended at 0.02 / 0.05 / 0.2 / 1 Hz 1.5 / 1.3 / 0.4 / 0.5 %."""
    ok = np.isfinite(vane)
    out = np.array(inertial, dtype=np.float64, copy=True)
    if ok.sum() < 30:
        return out
    fs = 1.0 / float(np.median(np.diff(t)))
    b, a = butter(2, crossover_hz / (0.5 * fs))
    first = int(np.argmax(ok))
    out[first:] += filtfilt(b, a, held(vane)[first:] - inertial[first:])
    out[:first] = np.nan
    return out


def flight_data(
    inp: NavInputs, est: np.ndarray, bias_accel, bias_gyro, geoid_m: float = 0.0
) -> ident.FlightData:
    """Measured flight data (module docstring): f = Δv/dt − b̂_a and ω = Δθ/dt − b̂_g (the
    interval means taken to the step ends, :func:`~man_sim.study.inputs.at_step_ends`; the
    GPS/INS EKF's bias estimates taken off), ω̇ their central differences,
    V from the EKF's velocity and attitude (:func:`air_from_inertial`), α the inertial one
    blended with the vane's (:func:`complementary`), β the vane's (:func:`smoothed`), both vanes
    corrected for bias and gain against the inertial angles (:func:`compatible`), ρ from the
    altimeter through the ISA at its height above mean sea level (``inp.h`` is ellipsoidal:
    less the site's geoid undulation ``geoid_m``), the logged surfaces and throttle."""
    t = np.asarray(inp.t, dtype=np.float64)
    dt = np.diff(t, prepend=t[0])
    dt[0] = dt[1] if len(dt) > 1 else 1.0
    # the IMU's means over each step taken to the step ends, where the air data, the surfaces
    # and the EKF's state are: a mean is half a step (5 ms) late, which the fit would read as a
    # lag between α and lift
    f = at_step_ends(inp.dv / dt[:, None]) - bias_accel
    w = at_step_ends(gyro_rates(t, inp.dth)) - bias_gyro
    V, a_in, b_in, *_ = air_from_inertial(est, inp.tas, inp.alpha, inp.beta)
    alpha = complementary(t, a_in, compatible(inp.alpha, a_in))
    # β from the vane alone: the EKF's heading error (tenths of a degree, varying in the turns)
    # would be a sideslip error of the size of β's own motion (~0.5°)
    beta = smoothed(t, compatible(inp.beta, b_in, gain=False))
    rho = isa_density(held(inp.h) - geoid_m)
    keep = np.isfinite(rho) & np.isfinite(V) & np.isfinite(beta) & np.isfinite(f).all(axis=1)
    keep[0] = False
    d = ident.FlightData(
        t=t,
        V=V,
        alpha=alpha,
        beta=beta,
        p=w[:, 0],
        q=w[:, 1],
        r=w[:, 2],
        w=w,
        wdot=ident.derivative(t, w),
        f=f,
        de=inp.controls[:, 0],
        da=inp.controls[:, 1],
        dr=inp.controls[:, 2],
        throttle=inp.controls[:, 3],
        rho=rho,
        source="measured",
    )
    return d.select(keep)


def identify_run(key: RunKey, settings: Settings | None = None) -> SysidRun:
    """Fly ``key``'s scenario (cached), synthesize its sensors and identify the VDM of its
    aircraft from the measurements (module docstring)."""
    settings = Settings() if settings is None else settings
    spec = resolve(key, settings)
    _, truth, _ = streams.truth_for(key, settings)
    log = streams.sensors_for(spec)
    inp = nav_inputs(truth, log, spec.control_delay_s, spec.sensors_told)
    noise = GpsInsNoise.from_grade(spec.grade_nominal, spec.sensors_nominal.gps)
    gps_t, gpos, gvel, valid = gps_inputs(log)
    ekf = run_gpsins(inp.t, inp.dv, inp.dth, gps_t, gpos, gvel, valid, inp.truth9[0], noise=noise)
    if ekf.status != "ok":
        raise RuntimeError(f"GPS/INS of the identification sortie: {ekf.message}")
    af = load_airframe(spec.scenario.aircraft_xml(spec.scenario_path))
    geoid = float(truth.meta.get("terrain_h", 0.0)) - spec.scenario.site.elevation_m
    d = flight_data(inp, ekf.x, ekf.bias_accel, ekf.bias_gyro, geoid)
    return SysidRun(key, d, ident.identify(d, af))


def coefficients_document(run: SysidRun) -> dict:
    """The YAML document of :func:`write_coefficients` (plain data)."""
    res = run.result
    tab = res.table()
    coeffs = {}
    for row in tab.itertuples():
        coeffs[row.coefficient] = {
            "value": float(row.estimate),
            "file": float(row.file),
            "se": None if math.isnan(row.se) else float(row.se),
            "se_ols": None if math.isnan(row.se_ols) else float(row.se_ols),
            "identifiable": bool(row.identifiable),
            "max_corr": float(row.max_corr),
            "corr_with": row.partner,
        }
    return {
        "aircraft": res.airframe.name,
        "identified_from": {
            "scenario": run.key.scenario,
            "seed": run.key.seed,
            "imu_grade": run.key.imu_grade,
            "aiding": run.key.aiding,
            "truth": run.key.truth,
            "wind": run.key.wind,
            "samples": res.n_samples,
            "data": res.source,
        },
        "axes": {
            a: {"r2": float(f.r2), "residual_rms": float(f.resid_rms)} for a, f in res.fits.items()
        },
        "not_identifiable": [row.coefficient for row in tab.itertuples() if not row.identifiable],
        "force_residual_mps2": dict(zip("xyz", res.structural, strict=True)),
        "coefficients": coeffs,
    }


def write_coefficients(run: SysidRun, path: str | Path) -> Path:
    """Write the coefficient file (atomic: a temporary file, then a rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(yaml.safe_dump(coefficients_document(run), sort_keys=False))
    tmp.replace(path)
    return path
