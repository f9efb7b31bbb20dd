"""One navigation run end to end: truth → sensors → INS alone / MAN UKF → metrics.

A run is named by a :class:`RunKey` (the sweep's grid axes) and shaped by :class:`Settings`
(what a study holds fixed). Everything random derives from one root ``SeedSequence`` per
(study seed, scenario, seed) — :func:`root_seed` — through named streams:

* ``flight`` → the JSBSim/turbulence seed (an int, so the truth cache can key on it);
* ``sensors`` → :func:`man_sim.sensors.synthesize` (which splits it into ``imu/gyro``,
  ``imu/accel``, ``airdata/*``, ``gps``);
* ``vdm`` → the signs of the VDM coefficient error.

So every architecture and every VDM error of a (scenario, seed, grade) sees the same sensor
draws, every grade sees the same flight and air data (common random numbers), and a run's
numbers do not depend on which worker ran it or what else was in the sweep. ``python -m
man_sim run --seed N`` is the sweep run with study seed 0 and seed N.

GPS: a scenario with ``gps.outage_start_s`` flies with GPS up to the outage; the 15-state
GPS/INS EKF (:mod:`man_sim.nav.gpsins`) runs to it and INS alone starts from its solution there,
with the increments corrected by its bias estimates — as a real system would. A thesis-
formulation filter starts from the same solution (the thesis' initialisation). A strapdown
filter runs from t = 0 through the GPS phase with GPS rows of its own, so its wind, bias and
scale states are estimated before the outage; architectures without bias states use the EKF's
running bias estimates instead (known at each step, frozen at the outage), like INS alone.
Without an outage, GPS is denied from t = 0 and everything starts from the truth. The
evaluation window starts at the outage either way.

What the filter is told to expect (:func:`expectation_for`) comes from the study's settings,
not from the truth: its VDM error (the run's, or 0 % when ``filter_told`` is
``"mismatched"``), and the wind the scenario and the study's wind setting describe (MIL-F-8785C
σ and L at the flight height, the steady wind through the shear law). ``floor`` is the
air-data dead-reckoning reference: true attitude, airspeed and vanes, the wind as the mean of
the GPS phase (:func:`air_data_floor`).

:func:`run_one` never raises for a failing run: a crashed flight, a diverged filter or any
exception is a row with ``status`` ``crashed``/``diverged``/``error`` and its ``message``.
"""

from __future__ import annotations

import functools
import math
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from man_sim.nav import registry
from man_sim.seeds import child, int_seed, rng
from man_sim.study.metrics import (
    decimate,
    drift_metrics,
    errors,
    nees,
    nees_full,
    state_errors,
    window_mask,
    within_3sigma,
)

#: Architectures a run may have: the references (INS alone, the air-data floor), then the
#: registry's filters (:mod:`man_sim.nav.registry`).
ARCHITECTURES: tuple[str, ...] = registry.all_names()
#: Wind settings: the scenario's own wind block, calm, its wind with Dryden turbulence of an
#: intensity, or ``turbulence`` alone (moderate Dryden, no steady wind, shear or gust).
WINDS: tuple[str, ...] = ("scenario", "calm", "light", "moderate", "severe", "turbulence")
#: What a filter may be told (:func:`expectation_for`).
TOLD: tuple[str, ...] = ("matched", "mismatched")
#: The architectures that are not filters (no VDM, no tuning).
REFERENCES: tuple[str, ...] = tuple(registry.REFERENCES)
#: The 9 navigation states compared with the truth.
NAV9: list[str] = ["lat", "lon", "h", "vn", "ve", "vd", "roll", "pitch", "yaw"]
#: Initial covariance of the MAN filter when it starts from the truth (GPS denied from t = 0):
#: the start is exact, so small — lat/lon 1e-14 rad² (σ ≈ 0.64 m), h 0.1 m,
#: velocity 0.01 m/s, attitude 1e-3 rad, rates 1e-3 rad/s (variances: rad², m², (m/s)², rad²,
#: (rad/s)²). A loose velocity σ (0.1 m/s) lets the very precise VDM pseudo-measurement
#: (R from σ_F·dt) drag the velocity by ~3 m/s in the first 0.1 s of an ideal-IMU run while the
#: autopilot's first aileron step is in the interval; measured max 3.0 vs 0.66 m/s.
P0_TRUTH = np.array([1e-14, 1e-14, 1e-2] + [1e-4] * 3 + [1e-6] * 3 + [1e-6] * 3)
#: Floor of the initial variances taken from the GPS/INS solution.
P0_FLOOR = np.array([1e-16, 1e-16, 1e-4] + [1e-6] * 3 + [1e-8] * 3 + [1e-6] * 3)


@dataclass(frozen=True)
class RunKey:
    """The grid axes of one run. ``vdm_error`` in percent; ``rate_hz`` the IMU/filter rate;
    ``aircraft`` the aircraft flown and modelled (None: the scenario's own); ``sample`` the row
    of a sampled design (None: a grid run; :mod:`man_sim.study.design`)."""

    scenario: str
    seed: int
    architecture: str
    imu_grade: str
    vdm_error: float = 0.0
    wind: str = "scenario"
    rate_hz: float = 100.0
    r_scale: float = 1.0
    aircraft: str | None = None
    sample: int | None = None

    def run_id(self) -> str:
        """Readable, unique and stable identifier (the file name of the run's row); the
        aircraft and sample parts appear only when set, so grid run ids stay as they were."""
        err = "na" if self.architecture in REFERENCES else f"{self.vdm_error:g}"
        ac = "" if self.aircraft is None else f"_a{Path(self.aircraft).stem}"
        smp = "" if self.sample is None else f"_x{self.sample:05d}"
        return (f"{Path(self.scenario).stem}_s{self.seed}_{self.imu_grade}_{self.architecture}"
                f"_e{err}_{self.wind}_{self.rate_hz:g}hz_r{self.r_scale:g}{ac}{smp}")  # fmt: skip

    def flight(self) -> RunKey:
        """The key of the run's truth flight (what the flight depends on)."""
        return RunKey(self.scenario, self.seed, "ins", "ideal", wind=self.wind,
                      aircraft=self.aircraft)  # fmt: skip


@dataclass(frozen=True)
class Settings:
    """What a study holds fixed. ``window`` = (start_s, end_s) of the evaluation window (None:
    from the GPS outage, or t = 0, to the end); ``duration_s`` overrides the scenarios'."""

    study_seed: int = 0
    tuning: str = "man-sim"
    vdm_mode: str = "random_sign"
    vdm_subset: tuple[str, ...] | None = None
    duration_s: float | None = None
    window: tuple[float | None, float | None] = (None, None)
    sensors_json: str = "{}"
    #: Merwe (α, β, κ). α = 0.5, not filterpy's 1e-3: at 1e-3 the central weight is
    #: W0 ≈ −1e6, which multiplies the ulps of lat/lon (absolute radians) so that the 300 s
    #: horizontal drift carries ±0.5 m of pure round-off (a 1-ulp change of x0 moves it);
    #: at 0.5, W0 = −3. The drifts at α = 1e-3, 0.1, 0.5, 1 agree to 3 figures otherwise
    #: (industrial and tactical, 3 seeds, baseline and airspeed_altimeter, measured).
    sigma: tuple[float, float, float] = (0.5, 2.0, 0.0)
    #: ``matched``: the strapdown filter is told the run's VDM error and the study's wind;
    #: ``mismatched``: told 0 % and calm air whatever the truth.
    filter_told: str = "matched"
    #: a sampled design's canonical text (:meth:`man_sim.study.spec.Study.design_json`)
    design_json: str = ""

    @property
    def sensors(self) -> dict:
        """The study's SensorConfig overrides (held as canonical JSON so Settings hashes)."""
        import json

        return json.loads(self.sensors_json)

    def token(self) -> str:
        """Canonical text of the settings (part of the sweep's identity)."""
        import json

        d = asdict(self)
        return json.dumps(d, sort_keys=True, default=str)


def root_seed(study_seed: int, scenario: str, seed: int) -> np.random.SeedSequence:
    """Root SeedSequence of the runs over (scenario, seed) in a study."""
    return child(np.random.SeedSequence(int(study_seed)), "run", Path(scenario).stem, str(seed))


# --------------------------------------------------------------------------- scenario & truth


def scenario_for(key: RunKey, settings: Settings):
    """(Scenario, path) with the wind and duration overrides of ``key``/``settings`` applied."""
    from man_sim.flight.scenario import load_scenario

    sc, path = load_scenario(key.scenario)
    upd = {}
    if key.aircraft is not None:
        upd["aircraft"] = key.aircraft
    if settings.duration_s is not None:
        upd["duration_s"] = float(settings.duration_s)
    if key.wind == "calm":
        upd["wind"] = sc.wind.model_copy(update={"enabled": False})
    elif key.wind == "turbulence":
        from man_sim.flight.scenario import Wind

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


@functools.lru_cache(maxsize=4)
def _truth_cached(scenario: str, seed: int, wind: str, aircraft: str | None, settings: Settings):
    from man_sim.flight.cache import cached_fly

    key = RunKey(scenario, seed, "ins", "ideal", wind=wind, aircraft=aircraft)
    sc, path = scenario_for(key, settings)
    fseed = int_seed(root_seed(settings.study_seed, scenario, seed), "flight")
    truth, _ = cached_fly(sc, fseed, sc.aircraft_xml(path), scenario_path=str(path))
    return sc, truth, fseed


def truth_for(key: RunKey, settings: Settings):
    """(Scenario, Truth, flight seed) of the run, flown once per process and disk-cached."""
    return _truth_cached(key.scenario, key.seed, key.wind, key.aircraft, settings)


# --------------------------------------------------------------------------- sensors


def perturbation_of(key: RunKey, settings: Settings):
    """The :class:`~man_sim.study.design.Perturbation` of a sampled run (None for a grid run)."""
    if key.sample is None or not settings.design_json:
        return None
    from man_sim.study.design import perturbation_for

    return perturbation_for(settings.design_json, key.sample)


def sensor_config(key: RunKey, settings: Settings, outage_start: float | None,
                  pert=None) -> dict:  # fmt: skip
    """The SensorConfig dict of a run: the study's overrides, the grade and rate of ``key``,
    and the scenario's GPS outage (GPS valid before it). With a sample's perturbation
    ``pert`` the ``sensor.`` and ``imu.`` parameters are applied: that is the sensor *as built*,
    which only the synthesis sees; the filters are tuned for the nominal one."""
    cfg = {k: dict(v) if isinstance(v, dict) else v for k, v in settings.sensors.items()}
    imu = dict(cfg.get("imu", {}))
    imu.update(grade=key.imu_grade, rate=key.rate_hz)
    cfg["imu"] = imu
    if outage_start is not None:
        gps = dict(cfg.get("gps", {}))
        gps["outages"] = [(float(outage_start), 1e9)]
        cfg["gps"] = gps
    if pert is not None:
        from man_sim.study.design import apply_sensors, grade_override

        cfg = apply_sensors(cfg, pert, f"{key.scenario}: sensors")
        cfg["imu"] = dict(cfg["imu"], grade=grade_override(key.imu_grade, pert))
    return cfg


@functools.lru_cache(maxsize=4)
def _sensors_cached(key: RunKey, settings: Settings):
    from man_sim.sensors import synthesize

    sc, truth, _ = truth_for(key, settings)
    root = root_seed(settings.study_seed, key.scenario, key.seed)
    cfg = sensor_config(key, settings, sc.gps.outage_start_s, perturbation_of(key, settings))
    return synthesize(truth, cfg, child(root, "sensors"), source=f"{key.scenario}: sensors")


def sensors_for(key: RunKey, settings: Settings):
    """SensorLog of the run (shared by every architecture and VDM error of the same grade,
    and by every sample whose parameters leave the sensors alone)."""
    pert = perturbation_of(key, settings)
    smp = key.sample if pert is not None and pert.sensor_part() else None
    k = RunKey(key.scenario, key.seed, "ins", key.imu_grade, 0.0, key.wind, key.rate_hz, 1.0,
               key.aircraft, smp)  # fmt: skip
    return _sensors_cached(k, settings)


def _on_grid(t_grid: np.ndarray, ts: np.ndarray, vals: np.ndarray) -> np.ndarray:
    """Samples ``vals`` at times ``ts`` placed on the filter steps of ``t_grid`` they coincide
    with (to 1 µs); NaN on the other steps (no sample that step)."""
    out = np.full(len(t_grid), np.nan)
    if len(ts) == 0:
        return out
    idx = np.searchsorted(t_grid, ts - 1e-6)
    ok = (idx < len(t_grid)) & (np.abs(t_grid[np.minimum(idx, len(t_grid) - 1)] - ts) < 1e-6)
    out[idx[ok]] = vals[ok]
    return out


@dataclass
class NavInputs:
    """The filter-rate streams of one run (N steps, row k over (t[k-1], t[k]])."""

    t: np.ndarray
    rows: np.ndarray  # truth row of each step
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
    mag: np.ndarray  # (N, 3) body field, nT (NaN where no sample)
    gps: np.ndarray  # (N, 6) lat, lon, h, vN, vE, vD of valid GPS samples (NaN elsewhere)
    wind: np.ndarray  # (N, 3) true wind NED (m/s), for the air-data floor only


def nav_inputs(truth, log) -> NavInputs:
    """Align the SensorLog's IMU increments (rate f ≤ log rate) and air data with the truth."""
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
            mag[:, i] = _on_grid(t, log.mag_t, log.mag_b[:, i])
    gps = np.full((len(t), 6), np.nan)
    ok = np.asarray(log.gps_valid, bool)
    if ok.any():
        for i, nm in enumerate(("gps_lat", "gps_lon", "gps_h", "gps_vn", "gps_ve", "gps_vd")):
            gps[:, i] = _on_grid(t, np.asarray(log.gps_t)[ok], np.asarray(getattr(log, nm))[ok])
    return NavInputs(
        t=t,
        rows=rows,
        dv=dv,
        dth=dth,
        truth9=sub[NAV9].to_numpy(np.float64),
        truth_rates=sub[["p_i", "q_i", "r_i"]].to_numpy(np.float64),
        controls=sub[["de", "da", "dr", "throttle"]].to_numpy(np.float64),
        rho=sub["rho"].to_numpy(np.float64),
        tas=_on_grid(t, log.pitot_t, log.pitot_tas),
        alpha=_on_grid(t, log.vane_t, log.vane_alpha),
        beta=_on_grid(t, log.vane_t, log.vane_beta),
        h=_on_grid(t, log.baro_t, log.baro_h),
        mag=mag,
        gps=gps,
        wind=sub[["wn", "we", "wd"]].to_numpy(np.float64),
    )


# --------------------------------------------------------------------------- initial state


@dataclass
class Start:
    """Where INS alone and the MAN filter start: step index ``k0`` of the nav inputs, the 9-state
    ``x9``, the IMU bias estimates removed from the increments after it, and the source."""

    k0: int
    x9: np.ndarray
    bias_accel: np.ndarray
    bias_gyro: np.ndarray
    source: str  # "truth" | "gps/ins"
    P0: np.ndarray = field(default_factory=lambda: P0_TRUTH.copy())
    gpsins: object | None = None


def start_state(sc, inp: NavInputs, log, grade_name: str, sensors_cfg: dict) -> Start:
    """Initial conditions: the truth at t = 0 without outage; the GPS/INS solution at the
    outage otherwise (Groves 2013 §14.2 loosely-coupled EKF, :mod:`man_sim.nav.gpsins`)."""
    t_out = sc.gps.outage_start_s
    if t_out is None or t_out <= inp.t[0]:
        return Start(0, inp.truth9[0].copy(), np.zeros(3), np.zeros(3), "truth")
    from man_sim.nav.gpsins import GpsInsNoise, run_gpsins
    from man_sim.sensors import GpsConfig, resolve_grade

    k0 = int(np.searchsorted(inp.t, t_out - 1e-9))
    if k0 >= len(inp.t) - 1:
        raise ValueError(f"GPS outage at {t_out} s is after the end of the sortie")
    noise = GpsInsNoise.from_grade(
        resolve_grade(grade_name), GpsConfig(**sensors_cfg.get("gps", {}))
    )
    gpos = np.column_stack([log.gps_lat, log.gps_lon, log.gps_h])
    gvel = np.column_stack([log.gps_vn, log.gps_ve, log.gps_vd])
    res = run_gpsins(inp.t[: k0 + 1], inp.dv[: k0 + 1], inp.dth[: k0 + 1], log.gps_t, gpos, gvel,
                     log.gps_valid, inp.truth9[0], noise=noise)  # fmt: skip
    if res.status != "ok":
        raise RuntimeError(f"GPS/INS before the outage: {res.message}")
    return Start(k0, res.x[-1].copy(), res.bias_accel[-1].copy(), res.bias_gyro[-1].copy(),
                 "gps/ins", p0_from_gpsins(res.x[-1], res.P_diag[-1]), res)  # fmt: skip


def p0_from_gpsins(x9: np.ndarray, p15: np.ndarray) -> np.ndarray:
    """The MAN filter's 12-state initial variances from the GPS/INS error-state covariance:
    δr_N, δr_E (m) → lat, lon (rad) through R_N, R_E (Groves eq. 2.105-2.106); h, velocity and
    the small-angle attitude error as they are (≈ Euler-angle errors at small roll and pitch);
    rates from the gyro-bias variance. Floored by :data:`P0_FLOOR`."""
    from man_sim.earth import radii

    rn, re = radii(x9[0])
    p = np.empty(12)
    p[0] = p15[0] / (rn + x9[2]) ** 2
    p[1] = p15[1] / ((re + x9[2]) * np.cos(x9[0])) ** 2
    p[2:9] = p15[2:9]
    p[9:12] = p15[12:15]
    return np.maximum(p, P0_FLOOR)


# --------------------------------------------------------------------------- one run


@dataclass
class RunResult:
    """The tidy run row, the 1 Hz error series (sweep plots) and, on request, the full solution
    (``nav``: a DataFrame of the estimate, its σ and the errors at the filter rate)."""

    row: dict
    series: pd.DataFrame
    nav: pd.DataFrame | None = None


#: Extra row columns of a filter run (NaN for the references and for failed runs).
CONSISTENCY_COLUMNS: tuple[str, ...] = ("nees", "nees_diag", "in3s_vel", "in3s_att")


def _fail_row(row: dict, status: str, message: str) -> dict:
    from man_sim.study.metrics import METRICS

    row.update(status=status, message=message)
    for m in METRICS:
        for s in ("", "_rms", "_max"):
            row.setdefault(m + s, math.nan)
    for c in CONSISTENCY_COLUMNS:
        row.setdefault(c, math.nan)
    return row


@dataclass
class NavOut:
    """What a navigation run hands back to :func:`run_one`, from the outage (step ``k0``) on:
    ``est`` (N−k0, 9), ``p_diag`` (N−k0, ≥9) or None, ``P9`` (K, 9, 9) the navigation block of
    P at the steps ``p9_steps`` (absolute step indices) or None, status and message."""

    est: np.ndarray
    p_diag: np.ndarray | None
    status: str
    message: str
    P9: np.ndarray | None = None
    p9_steps: np.ndarray | None = None


def run_one(key: RunKey, settings: Settings = Settings(), keep_solution: bool = False) -> RunResult:
    """Fly (or reuse) the truth, synthesize the sensors, run INS alone, the floor or the MAN
    filter of ``key.architecture`` and reduce the errors to the run row. Never raises for a
    bad run."""
    wall0 = time.perf_counter()
    root = root_seed(settings.study_seed, key.scenario, key.seed)
    row: dict = {"run_id": key.run_id(), **asdict(key)}
    ref = key.architecture in REFERENCES
    arch = None if ref else registry.ARCHITECTURES.get(key.architecture)
    if ref:
        row["vdm_error"] = math.nan
    row.update(formulation=arch.formulation if arch else "",
               tuning=("derived" if arch.formulation == "strapdown" else settings.tuning)
               if arch else "",
               filter_told=settings.filter_told if arch and arch.formulation == "strapdown" else "",
               flight_seed=int_seed(root, "flight"),
               sensor_seed=str(child(root, "sensors").spawn_key),
               vdm_seed=str(child(root, "vdm").spawn_key) if not ref else "")  # fmt: skip
    if key.aircraft is None:
        row.pop("aircraft")
    if key.sample is None:
        row.pop("sample")
    empty = pd.DataFrame(columns=["run_id", "t", "vel_err", "alt_err", "hpos_err", "att_err", "nees"])
    try:
        pert = perturbation_of(key, settings)
        if pert is not None:
            row.update(pert.row())
        sc, truth, _ = truth_for(key, settings)
        if truth.meta.get("status", "ok") != "ok":
            row = _fail_row(row, "crashed", f"flight: {truth.meta.get('message', '')}")
            row["wall_s"] = time.perf_counter() - wall0
            return RunResult(row, empty)
        log = sensors_for(key, settings)
        inp = nav_inputs(truth, log)
        if pert is not None and pert.control_delay_s:
            from man_sim.study.design import delayed_controls

            d = truth.data
            late = delayed_controls(d["t"].to_numpy(), d[["de", "da", "dr", "throttle"]].to_numpy(),
                                    pert.control_delay_s)  # fmt: skip
            inp.controls = late[inp.rows]
        cfg = sensor_config(key, settings, sc.gps.outage_start_s)
        st = start_state(sc, inp, log, key.imu_grade, cfg)
        out = _navigate(key, settings, inp, st, root, sc, cfg, pert)
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # a failing run is a row, never a crash of the sweep
        tb = traceback.extract_tb(exc.__traceback__)[-1]
        msg = f"{type(exc).__name__}: {exc} ({Path(tb.filename).name}:{tb.lineno})"
        row = _fail_row(row, "error", msg)
        row["wall_s"] = time.perf_counter() - wall0
        return RunResult(row, empty)
    k0 = st.k0
    t = inp.t[k0:]
    est, p_diag = out.est, out.p_diag
    err = errors(t, est, inp.truth9[k0:])
    w0 = settings.window[0] if settings.window[0] is not None else float(t[0])
    w1 = settings.window[1]
    row.update(drift_metrics(err, w0, w1))
    row["start"] = st.source
    row["t_start"] = float(t[0])
    row["t_end"] = float(t[-1] if w1 is None else min(w1, t[-1]))
    nees_t = np.full(len(t), np.nan)
    for c in CONSISTENCY_COLUMNS:
        row[c] = math.nan
    if p_diag is not None:
        m = window_mask(t, w0, w1)
        e9 = state_errors(est, inp.truth9[k0:])
        ok = np.isfinite(e9[m]).all() and np.isfinite(p_diag[m, :9]).all() and m.any()
        if ok:
            nd = nees(e9[m], p_diag[m, :9])
            row["nees_diag"] = float(np.mean(nd) / 9.0)
            ins = within_3sigma(e9[m], p_diag[m, :9])
            row["in3s_vel"] = float(ins[3:6].min())
            row["in3s_att"] = float(ins[6:9].min())
            nees_t = nees(e9, p_diag[:, :9]) / 9.0
        if out.P9 is not None and ok:
            idx = out.p9_steps - k0
            keep = (idx >= 0) & m[np.clip(idx, 0, len(t) - 1)]
            nf = nees_full(e9[idx[keep]], out.P9[keep]) / 9.0
            row["nees"] = float(np.nanmean(nf)) if np.isfinite(nf).any() else math.nan
            nees_t = np.full(len(t), np.nan)
            nees_t[idx[idx >= 0]] = nees_full(e9[idx[idx >= 0]], out.P9[idx >= 0]) / 9.0
        elif ok:
            row["nees"] = row["nees_diag"]
    row["status"] = out.status
    row["message"] = out.message
    err = err.assign(nees=nees_t)
    ser = decimate(err[["t", "vel_err", "alt_err", "hpos_err", "att_err", "nees"]])
    ser.insert(0, "run_id", row["run_id"])
    nav = None
    if keep_solution:
        nav = _solution_frame(t, est, p_diag, err, inp.truth9[k0:])
    row["wall_s"] = time.perf_counter() - wall0
    return RunResult(row, ser, nav)


def _navigate(key: RunKey, settings: Settings, inp: NavInputs, st: Start, root, sc,
              cfg: dict, pert=None) -> NavOut:  # fmt: skip
    """The run's navigation from the outage step ``st.k0`` on (:class:`NavOut`)."""
    k0 = st.k0
    t = inp.t[k0:]
    dtv = np.diff(t, prepend=t[0])
    if key.architecture == "floor":
        est = air_data_floor(inp, k0)
        return NavOut(est, None, "ok", "")
    if key.architecture == "ins":
        from man_sim.nav.ins import run_ins

        dv = inp.dv[k0:] - st.bias_accel * dtv[:, None]
        dth = inp.dth[k0:] - st.bias_gyro * dtv[:, None]
        est = run_ins(st.x9, t, dv, dth)
        ok = np.isfinite(est).all()
        return NavOut(est, None, "ok" if ok else "diverged", "" if ok else "non-finite INS state")
    arch = registry.get(key.architecture)
    af = _airframe(key, settings, sc, root, pert)
    if arch.formulation == "strapdown":
        return _navigate_strapdown(key, settings, inp, st, sc, cfg, arch, af)
    from man_sim.nav.man import ManInputs, run_man, tuning

    dv = inp.dv[k0:] - st.bias_accel * dtv[:, None]
    dth = inp.dth[k0:] - st.bias_gyro * dtv[:, None]
    gyro = np.empty_like(dth)
    gyro[1:] = dth[1:] / dtv[1:, None]
    gyro[0] = gyro[1] if len(gyro) > 1 else 0.0
    mi = ManInputs(t, dv, gyro, inp.controls[k0:], inp.rho[k0:], inp.tas[k0:],
                   inp.alpha[k0:], inp.beta[k0:], inp.h[k0:])  # fmt: skip
    q, r = tuning(settings.tuning, float(np.median(np.diff(t))))
    r = r * key.r_scale
    x0 = np.concatenate([st.x9, gyro[1] if len(t) > 1 else np.zeros(3)])
    a, b, kp = settings.sigma
    res = run_man(mi, key.architecture, af, x0, st.P0, q=q, r=r, tune=settings.tuning,
                  alpha=a, beta=b, kappa=kp)  # fmt: skip
    return NavOut(res.x[:, :9], res.P_diag, res.status, res.message)


def _airframe(key: RunKey, settings: Settings, sc, root, pert=None):
    """The VDM's airframe of the run: the scenario's aircraft, perturbed by ``vdm_error`` and
    by a sample's ``coeff.``/``group.`` parameters."""
    from man_sim.airframe import load_airframe

    af = load_airframe(sc.aircraft_xml())
    if key.vdm_error > 0:
        af = af.perturbed(key.vdm_error, settings.vdm_mode, rng(root, "vdm"),
                          list(settings.vdm_subset) if settings.vdm_subset else None)  # fmt: skip
    if pert is not None:
        from man_sim.study.design import apply_airframe

        af = apply_airframe(af, pert)
    return af


def expectation_for(key: RunKey, settings: Settings, st: Start):
    """What the strapdown filter is told (:class:`man_sim.nav.tuning.Expectation`).

    VDM error: the run's (``matched``) or 0 (``mismatched``); in a sampled design that perturbs
    coefficients, ``matched`` tells the larger of the run's and the design's RMS relative error
    (:func:`man_sim.study.design.told`). Wind: the scenario as the run flies
    it (``scenario_for``): the steady wind at the commanded height through the MIL-F-8785C shear
    law, and the Dryden σ_u, σ_w and L_u/V, L_w/V at that height (:func:`man_sim.flight.wind.
    dryden_params`); calm for ``mismatched``."""
    from man_sim.flight.wind import W20_KT, dryden_params, shear_speed
    from man_sim.nav.tuning import Expectation
    from man_sim.units import KT

    gps_start = st.gpsins is not None
    if settings.filter_told == "mismatched":
        return Expectation(0.0, gps_start=gps_start)
    sc_run, _ = scenario_for(key, settings)
    w = sc_run.wind
    h = sc_run.autopilot.h_agl_m
    V = sc_run.autopilot.airspeed_mps
    steady = 0.0
    turb = (0.0, 0.0)
    tau = (10.0, 4.0)
    if w.enabled:
        steady = w.steady.speed_mps
        if w.shear.enabled and steady > 0:
            z0 = w.shear.z0_ft if w.shear.z0_ft is not None else (0.15 if w.shear.phase == "C" else 2.0)
            steady = float(shear_speed(h, steady, z0))
        tb = w.turbulence
        if tb.enabled:
            w20 = tb.w20_mps if tb.w20_mps is not None else W20_KT[tb.intensity] * KT
            d = dryden_params(h, w20)
            turb = (d["sig_u"], d["sig_w"])
            tau = (d["L_u"] / V, d["L_w"] / V)
    vdm = key.vdm_error
    if key.sample is not None and settings.design_json:
        from man_sim.study.design import told

        vdm = max(vdm, told(settings.design_json)[0])
    return Expectation(vdm, steady, turb, tau, gps_start)


def told_sensor_config(key: RunKey, settings: Settings, cfg: dict) -> dict:
    """The sensor configuration the strapdown *tuning* reads: ``cfg`` (the nominal one), or, for
    a ``matched`` run of a sampled design, ``cfg`` with each ``sensor.`` parameter at its
    range's RMS (:func:`man_sim.study.design.told`): the filter knows the error statistics the
    design draws from, never the draw itself."""
    if key.sample is None or not settings.design_json or settings.filter_told != "matched":
        return cfg
    from man_sim.study.design import apply_sensors, told

    return apply_sensors(cfg, told(settings.design_json)[1], f"{key.scenario}: sensors")


@dataclass
class StrapdownProblem:
    """Everything one strapdown run needs, as :func:`man_sim.nav.man.run_strapdown` takes it."""

    inputs: object  # man_sim.nav.man.StrapdownInputs
    arch: str
    airframe: object
    x0: np.ndarray
    P0: np.ndarray
    tuning: object  # man_sim.nav.tuning.Tuning
    sigma: tuple[float, float, float]
    t_consider: float

    def run(self):
        from man_sim.nav.man import run_strapdown

        return run_strapdown(self.inputs, self.arch, self.airframe, self.x0, self.P0,
                             self.tuning, self.sigma, t_consider=self.t_consider)  # fmt: skip


def strapdown_problem(key, settings, inp, st, cfg, arch, af) -> StrapdownProblem:
    """The strapdown run of ``key`` from t = 0: raw increments (the filter calibrates the IMU
    itself while GPS is up; consider blocks freeze at the outage), all sensor rows, the truth
    at t = 0 as x0 and the derived tuning (:func:`man_sim.nav.tuning.derive`)."""
    from man_sim.nav.man import StrapdownInputs
    from man_sim.nav.tuning import derive
    from man_sim.sensors import SensorConfig, resolve_grade

    grade = resolve_grade(key.imu_grade)
    scfg = SensorConfig.parse(told_sensor_config(key, settings, cfg), f"{key.scenario}: sensors")
    t = inp.t
    mn = float(np.linalg.norm(scfg.mag.field_ned)) or 1.0
    # a sortie without a GPS outage is GPS-denied from t = 0 for every filter (the scenario
    # contract, :class:`man_sim.flight.scenario.Gps`; the thesis' set-up, as for INS alone and
    # the thesis filters): the GPS rows see no sample. (They used to see the whole sortie's,
    # which made the strapdown rows of no-outage studies GPS/INS results: 0.12 m/s, 0.16 m
    # after 300 s with a consumer IMU, next to INS alone's 244 m/s.)
    gps = inp.gps if st.gpsins is not None else np.full_like(inp.gps, np.nan)
    si = StrapdownInputs(t, inp.dv, inp.dth, inp.controls, inp.rho, inp.tas, inp.alpha, inp.beta,
                         inp.h, inp.mag / mn, gps)  # fmt: skip
    expect = expectation_for(key, settings, st)
    dt = float(np.median(np.diff(t)))
    x0 = np.zeros(arch.n)
    x0[:9] = inp.truth9[0]
    tun = derive(arch, grade, scfg, expect, dt, float(x0[0]), float(x0[2]))
    t_cons = float(t[st.k0]) if st.gpsins is not None else -math.inf
    return StrapdownProblem(si, key.architecture, af, x0, tun.p0**2, tun, settings.sigma, t_cons)


def _navigate_strapdown(key, settings, inp, st, sc, cfg, arch, af) -> NavOut:
    """A strapdown filter from t = 0 (GPS rows while valid, consider blocks frozen from the
    outage), evaluated from ``st.k0``."""
    res_ = strapdown_problem(key, settings, inp, st, cfg, arch, af).run()
    k0 = st.k0
    N = len(inp.t)
    every = int(res_.meta["p9_every"])
    steps = np.arange(0, N, every)
    keep = steps >= k0
    return NavOut(res_.x[k0:, :9], res_.P_diag[k0:], res_.status, res_.message,
                  res_.P9[keep], steps[keep])  # fmt: skip


def air_data_floor(inp: NavInputs, k0: int) -> np.ndarray:
    """The air-data dead-reckoning floor from step ``k0``: perfect attitude, airspeed and vanes,
    and the wind taken as the mean of the truth wind over the GPS phase (steps < k0; zero
    without one). vⁿ = C_bⁿ(true) v_air^b(true V, α, β) + w̄, position integrated by the
    trapezoid rule from the true position at ``k0``; attitude the truth. (N−k0, 9)."""
    from man_sim.earth import radii

    d = inp.truth9[k0:]
    wbar = inp.wind[:k0].mean(axis=0) if k0 > 0 else np.zeros(3)
    # C_bⁿ v_air^b with the true attitude and air data is the true air-relative velocity
    vn = d[:, 3:6] - inp.wind[k0:] + wbar
    est = d.copy()
    est[:, 3:6] = vn
    t = inp.t[k0:]
    dt = np.diff(t)
    lat, lon, h = np.empty(len(t)), np.empty(len(t)), np.empty(len(t))
    lat[0], lon[0], h[0] = d[0, 0], d[0, 1], d[0, 2]
    for k in range(1, len(t)):
        h[k] = h[k - 1] - 0.5 * dt[k - 1] * (vn[k - 1, 2] + vn[k, 2])
        rn, re = radii(lat[k - 1])
        lat[k] = lat[k - 1] + 0.5 * dt[k - 1] * (vn[k - 1, 0] + vn[k, 0]) / (rn + h[k - 1])
        lon[k] = lon[k - 1] + 0.5 * dt[k - 1] * (vn[k - 1, 1] + vn[k, 1]) / (
            (re + h[k - 1]) * np.cos(lat[k - 1]))  # fmt: skip
    est[:, 0], est[:, 1], est[:, 2] = lat, lon, h
    return est


def _solution_frame(t, est, p_diag, err, truth9) -> pd.DataFrame:
    """nav.parquet content: t, truth, estimate, σ (if a filter) and the errors."""
    d = {"t": t}
    for i, n in enumerate(NAV9):
        d[f"true_{n}"] = truth9[:, i]
        d[f"est_{n}"] = est[:, i]
        if p_diag is not None:
            d[f"sigma_{n}"] = np.sqrt(p_diag[:, i])
    f = pd.DataFrame(d)
    return pd.concat([f, err.drop(columns=["t"])], axis=1)
