"""A run resolved once: :func:`resolve` turns (:class:`~man_sim.study.keys.RunKey`,
:class:`~man_sim.study.keys.Settings`) into a plain, frozen :class:`RunSpec`.

Everything a run needs from the study file, the IMU grade file and a sampled design is read
here, once, before the run starts; no later stage re-reads any of them:

* the **scenario** as the run flies it (the wind axis, the duration override, the aircraft
  axis) and its truth-flight seed;
* the **IMU grade**, from the study's ``sensors.imu.grades_file`` when it gives one: *as built*
  (with a sample's ``imu.`` parameters, what the synthesis draws from) and *nominal* (what the
  GPS/INS EKF and the MAN filters are tuned to);
* the **sensor configuration**: as built (the study's overrides, the grade, the rate, the GPS
  outage, a sample's ``sensor.`` parameters), nominal, and *told* (what the strapdown tuning
  reads: the nominal one, or with a ``matched`` sampled design each ``sensor.`` parameter at its
  range's RMS, :func:`man_sim.study.design.told`);
* the **VDM's airframe**: the aircraft XML perturbed by the run's ``vdm_error`` (random signs
  from the ``vdm`` stream) and by a sample's ``coeff.``/``group.`` parameters;
* the **control delay** the VDM sees, and what the strapdown filter is **told**
  (:class:`~man_sim.nav.tuning.Expectation`: its VDM error — at least :data:`VDM_FLOOR_PCT`
  against a nonlinear truth —, its linear model's structural residual against the aircraft
  that flies — for an identified model its own force residual over the identification
  sortie, :func:`man_sim.nav.identify.force_residual_sigma` —, the wind, the trim airspeed).

Random streams, from :func:`~man_sim.study.keys.root_seed` (study seed, scenario, seed):
``flight`` → the JSBSim/turbulence seed; ``sensors`` → :func:`man_sim.sensors.synthesize`
(which splits it into ``imu/gyro``, ``imu/accel``, ``airdata/*``, ``gps``, ``mag``); ``vdm``
→ the signs of the VDM coefficient error. So every architecture and VDM error of a (scenario,
seed, grade) sees the same sensor draws and every grade the same flight (common random
numbers), and a run's numbers do not depend on the worker that ran it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from man_sim.core.airframe import Airframe, load_airframe
from man_sim.core.config import deep_merge
from man_sim.core.errors import ConfigError
from man_sim.core.seeds import child, int_seed, rng
from man_sim.core.units import KT
from man_sim.flight.scenario import Scenario, Wind, load_scenario
from man_sim.flight.truth_model import truth_xml
from man_sim.flight.wind import W20_KT, dryden_params, shear_speed
from man_sim.nav.identify import Identification
from man_sim.nav.tuning import Expectation
from man_sim.sensors import ImuGrade, SensorConfig, aiding, resolve_grade
from man_sim.sensors.mag import site_field
from man_sim.study import design
from man_sim.study.fidelity import structural_sigma
from man_sim.study.keys import RunKey, Settings, root_seed


@dataclass(frozen=True)
class RunSpec:
    """One run, resolved (module docstring). Plain data: what every later stage reads."""

    key: RunKey
    settings: Settings
    #: root of the run's random streams
    root: np.random.SeedSequence
    #: the scenario as flown (wind, duration and aircraft axes applied) and its file
    scenario: Scenario
    scenario_path: Path
    #: JSBSim's turbulence seed (the ``flight`` stream)
    flight_seed: int
    #: the IMU as built (a sample's ``imu.`` parameters applied) and as the filters know it
    grade: ImuGrade
    grade_nominal: ImuGrade
    #: sensors as built (what the synthesis draws), nominal, and as the strapdown tuning reads
    sensors: SensorConfig
    sensors_nominal: SensorConfig
    sensors_told: SensorConfig
    #: the sample a run's sensor log depends on (None: the log is shared by the grid cell)
    sensor_sample: int | None
    #: the VDM's aircraft model (perturbed) and the time-tag delay of the surfaces it sees (s)
    airframe: Airframe | None
    control_delay_s: float
    #: what a strapdown filter is told; None for the other formulations and the references
    expectation: Expectation | None
    #: the sample's values, for the run row (None for a grid run)
    perturbation: design.Perturbation | None

    @property
    def outage_s(self) -> float | None:
        """The scenario's GPS outage start (s), None without one."""
        return self.scenario.gps.outage_start_s


def scenario_for(key: RunKey, settings: Settings) -> tuple[Scenario, Path]:
    """(Scenario, path) with the wind, duration and aircraft overrides of ``key``/``settings``."""
    sc, path = load_scenario(key.scenario)
    upd = {}
    if key.aircraft is not None:
        upd["aircraft"] = key.aircraft
    if settings.duration_s is not None:
        upd["duration_s"] = float(settings.duration_s)
    if key.wind == "calm":
        upd["wind"] = sc.wind.model_copy(update={"enabled": False})
    elif key.wind == "turbulence":
        tb = sc.wind.turbulence.model_copy(
            update={"enabled": True, "intensity": "moderate", "w20_mps": None}
        )
        upd["wind"] = Wind(enabled=True, turbulence=tb)
    elif key.wind != "scenario":
        tb = sc.wind.turbulence.model_copy(
            update={"enabled": True, "intensity": key.wind, "w20_mps": None}
        )
        upd["wind"] = sc.wind.model_copy(update={"enabled": True, "turbulence": tb})
    return (sc.model_copy(update=upd) if upd else sc), path


def flight_xml(key: RunKey, sc: Scenario, path) -> Path:
    """The aircraft file the run's truth flies: the scenario's (or the key's) aircraft, or its
    nonlinear copy for ``truth: nonlinear`` (:func:`man_sim.flight.truth_model.truth_xml`); the
    VDM always reads the original (:func:`airframe_for`)."""
    return truth_xml(sc.aircraft_xml(path), key.truth)


def flight_seed(key: RunKey, settings: Settings) -> int:
    """JSBSim's turbulence seed of the run's flight (the ``flight`` stream)."""
    return int_seed(root_seed(settings.study_seed, key.scenario, key.seed), "flight")


def study_sensors(settings: Settings) -> dict:
    """The study's SensorConfig overrides (a fresh plain dict)."""
    return json.loads(settings.sensors_json)


def grades_file(settings: Settings) -> str | None:
    """The study's user IMU grade file (``sensors.imu.grades_file``), or None."""
    return study_sensors(settings).get("imu", {}).get("grades_file")


def sensor_dict(key: RunKey, settings: Settings, outage_s: float | None) -> dict:
    """The nominal SensorConfig dict of a run: the aiding preset of ``key``
    (:mod:`man_sim.sensors.aiding`) with the study's overrides merged over it, the grade and
    rate of ``key``, and the scenario's GPS outage (GPS valid before it)."""
    base = aiding.preset(key.aiding, key.scenario, "grid.aiding")
    cfg = deep_merge(base, study_sensors(settings)) if base else study_sensors(settings)
    imu = dict(cfg.get("imu", {}))
    imu.update(grade=key.imu_grade, rate=key.rate_hz)
    cfg["imu"] = imu
    if outage_s is not None:
        gps = dict(cfg.get("gps", {}))
        gps["outages"] = [(float(outage_s), 1e9)]
        cfg["gps"] = gps
    return cfg


#: %: the least coefficient error a filter is told of a linear VDM flown against a nonlinear
#: aircraft (a structural residual > 0): such a model's derivatives are a fit, or a handbook's,
#: never exact. ASSUMED; measured (``full``, calibrated + nonlinear, moderate wind, 5 seeds, 0 %
#: told → 2 %): industrial attitude ±3σ containment 0.84 → 0.96, NEES 1.69 → 1.02, 291 → 275 m;
#: tactical 0.96 → 1.00, 136 → 130 m; consumer 0.27 → 0.94, 402 → 376 m; 5 % gave the same.
#: The linear truth (the thesis' world: the VDM is the file JSBSim flies) is told what it is told.
VDM_FLOOR_PCT = 2.0


def expectation(
    key: RunKey,
    settings: Settings,
    sc: Scenario,
    told_vdm_pct: float,
    structural: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> Expectation:
    """What the strapdown filter is told (:class:`man_sim.nav.tuning.Expectation`).

    VDM error: ``told_vdm_pct`` (``matched``) or 0 (``mismatched``), and the ``structural``
    residual of its linear model against the aircraft that flies (m/s² per body axis,
    :func:`man_sim.study.fidelity.structural_sigma`: what ``check-aircraft --truth`` measures
    on an excitation from trim, not on the run's own flight; 0 for ``mismatched``). Wind: the scenario as the
    run flies it — the steady wind at the commanded height through the MIL-F-8785C shear law,
    and the Dryden σ_u, σ_w and L_u/V, L_w/V at that height
    (:func:`man_sim.flight.wind.dryden_params`); calm for ``mismatched``. The airspeed is the
    sortie's trim (the commanded airspeed the flight is trimmed at)."""
    V = sc.autopilot.airspeed_mps
    gps_start = sc.gps.outage_start_s is not None and sc.gps.outage_start_s > 0
    if settings.filter_told == "mismatched":
        return Expectation(0.0, gps_start=gps_start, airspeed_mps=V)
    w = sc.wind
    h = sc.autopilot.h_agl_m
    steady = 0.0
    turb = (0.0, 0.0)
    tau = (10.0, 4.0)
    if w.enabled:
        steady = w.steady.speed_mps
        if w.shear.enabled and steady > 0:
            z0 = (
                w.shear.z0_ft
                if w.shear.z0_ft is not None
                else (0.15 if w.shear.phase == "C" else 2.0)
            )
            steady = float(shear_speed(h, steady, z0))
        tb = w.turbulence
        if tb.enabled:
            w20 = tb.w20_mps if tb.w20_mps is not None else W20_KT[tb.intensity] * KT
            d = dryden_params(h, w20)
            turb = (d["sig_u"], d["sig_w"])
            tau = (d["L_u"] / V, d["L_w"] / V)
    return Expectation(
        told_vdm_pct, steady, turb, tau, gps_start, airspeed_mps=V, vdm_structural=structural
    )


def sysid_key(key: RunKey, settings: Settings) -> RunKey:
    """The identification flight of a ``vdm_source: identified`` run: the study's
    identification sortie with the run's seed, aiding world, truth and aircraft, in calm air,
    with the study's identification IMU grade (default the run's own)."""
    return RunKey(
        settings.sysid_scenario,
        key.seed,
        "ins",
        settings.sysid_imu or key.imu_grade,
        0.0,
        "calm",
        aircraft=key.aircraft,
        aiding=key.aiding,
        truth=key.truth,
    )


def airframe_for(
    key: RunKey,
    settings: Settings,
    sc: Scenario,
    root,
    pert: design.Perturbation | None,
    identified: Identification | None = None,
) -> Airframe:
    """The VDM's airframe: the scenario's aircraft (``vdm_source: file``) or the one identified
    from the study's identification sortie (``identified``: the identification
    :func:`man_sim.study.pipeline.identified_model` fitted), perturbed by ``vdm_error`` and
    by a sample's ``coeff.``/``group.`` parameters."""
    af = load_airframe(sc.aircraft_xml())
    if key.vdm_source == "identified":
        if identified is None:
            raise ValueError(
                "a vdm_source: identified run needs its identified model "
                "(man_sim.study.pipeline.resolve_run)"
            )
        af = identified.airframe
    if key.vdm_error > 0:
        af = af.perturbed(
            key.vdm_error,
            settings.vdm_mode,
            rng(root, "vdm"),
            list(settings.vdm_subset) if settings.vdm_subset else None,
        )
    if pert is not None:
        af = design.apply_airframe(af, pert)
    return af


def resolve(key: RunKey, settings: Settings, identified: Identification | None = None) -> RunSpec:
    """The :class:`RunSpec` of ``key`` under ``settings`` (module docstring). Raises
    :class:`~man_sim.core.errors.ConfigError` for a grade or sensor override that does not
    resolve; :func:`man_sim.study.pipeline.run_one` turns that into a row with status error."""
    sc, path = scenario_for(key, settings)
    root = root_seed(settings.study_seed, key.scenario, key.seed)
    source = f"{key.scenario}: sensors"
    gfile = grades_file(settings)
    nominal = resolve_grade(key.imu_grade, source, gfile)
    pert = None
    if key.sample is not None and settings.design_json:
        pert = design.perturbation_for(settings.design_json, key.sample)
    cfg = sensor_dict(key, settings, sc.gps.outage_start_s)
    if cfg.get("mag", {}).get("field_ned") == "wmm":  # the WMM field at the site, resolved once
        m = SensorConfig.parse(cfg, source).mag
        h = sc.site.elevation_m + sc.autopilot.h_agl_m
        m = site_field(m, sc.site.lat_deg, sc.site.lon_deg, h)
        cfg["mag"] = dict(cfg["mag"], field_ned=list(m.field_ned))
    sens_nominal = SensorConfig.parse(cfg, source)
    sens_built, grade, sensor_sample = sens_nominal, nominal, None
    told_cfg = sens_nominal
    told_vdm = key.vdm_error
    delay = 0.0
    if pert is not None:
        sens_built = SensorConfig.parse(design.apply_sensors(cfg, pert, source), source)
        grade = design.apply_grade(nominal, pert)
        sensor_sample = key.sample if pert.sensor_part() else None
        delay = pert.control_delay_s
        if settings.filter_told == "matched":
            vdm_rms, sens_rms = design.told(settings.design_json)
            told_vdm = max(told_vdm, vdm_rms)
            told_cfg = SensorConfig.parse(design.apply_sensors(cfg, sens_rms, source), source)
    arch = key.architecture
    airframe = (
        None if arch.is_reference else airframe_for(key, settings, sc, root, pert, identified)
    )
    expect = None
    if arch.formulation == "strapdown":
        structural = (0.0, 0.0, 0.0)
        if settings.filter_told != "mismatched" and arch.uses("force"):
            if key.vdm_source == "identified":  # what the identification's own residual says
                structural = identified.structural
            else:
                structural = structural_sigma(
                    flight_xml(key, sc, path), sc.aircraft_xml(path), sc.autopilot.airspeed_mps
                )
        if any(structural) or key.vdm_source == "identified":
            # a linear model fitted to a nonlinear aircraft, or identified from noisy data
            told_vdm = max(told_vdm, VDM_FLOOR_PCT)
        expect = expectation(key, settings, sc, told_vdm, structural)
    return RunSpec(
        key=key,
        settings=settings,
        root=root,
        scenario=sc,
        scenario_path=path,
        flight_seed=int_seed(root, "flight"),
        grade=grade,
        grade_nominal=nominal,
        sensors=sens_built,
        sensors_nominal=sens_nominal,
        sensors_told=told_cfg,
        sensor_sample=sensor_sample,
        airframe=airframe,
        control_delay_s=float(delay),
        expectation=expect,
        perturbation=pert,
    )


def sensor_seed(spec: RunSpec) -> np.random.SeedSequence:
    """The ``sensors`` stream of the run."""
    return child(spec.root, "sensors")


def check_rate(sc: Scenario, rate_hz: float, source: str | Path, key: str) -> None:
    """``rate_hz`` must divide the scenario's log rate (the IMU samples fall on truth rows)."""
    ratio = sc.log_rate_hz / rate_hz if rate_hz > 0 else 0.0
    if rate_hz <= 0 or abs(ratio - round(ratio)) > 1e-9 or ratio < 1 or not math.isfinite(ratio):
        raise ConfigError(
            source,
            key,
            f"{rate_hz:g} Hz does not divide scenario {sc.name!r}'s log rate {sc.log_rate_hz} Hz",
        )
