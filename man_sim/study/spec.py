"""Study files (``studies/*.yaml``): schema, validation with file:key errors, grid expansion.

A study file::

    name: imu_grades                  # ./results/<name>/<date>/
    description: ...
    scenarios: [racetrack]            # names (searched as man_sim.core.paths says) or paths
    seeds: 5                          # a count (0..n-1) or a list of seeds
    study_seed: 2026                  # root of every random stream (man_sim.core.seeds)
    grid:                             # the axes; each a list
      architecture: [ins, floor, baseline, full, thesis_baseline]   # man_sim.nav.registry
      imu_grade: [automotive, industrial, tactical]
      vdm_error: [0, 10]              # percent, >= 0
      wind: [calm]                    # scenario | calm | light | moderate | severe | turbulence
      rate_hz: [100]                  # IMU = filter rate, must divide the truth log rate
      r_scale: [1.0]                  # multiplies the thesis filter's R
    vdm: {mode: random_sign, subset: null}
    tuning: man-sim                   # thesis-formulation preset: man-sim or thesis (Table 4.1)
    filter_told: matched              # strapdown filters told the run's VDM error and wind, or
                                      # "mismatched": told 0 % and calm air
    sigma: {alpha: 0.5, beta: 2, kappa: 0}   # Merwe sigma points
    duration_s: null                  # override the sorties' length (short CI sorties)
    window: {start_s: null, end_s: null}   # evaluation window (default outage/start → end)
    sensors: {}                       # SensorConfig overrides (pitot, vanes, baro, gps ...)
    outputs:
      tables: [imu_grade, vdm_error]
      plots: [drift_vs_time, drift_vs_vdm_error, bars_per_grade]

Architectures are the names of :mod:`man_sim.nav.registry` (``baseline`` … ``full`` in the
default strapdown formulation, ``thesis_*`` in the thesis' own) plus the references ``ins``
(INS alone) and ``floor`` (air-data dead reckoning). The references do not depend on
``vdm_error`` or ``r_scale`` and are run once per (scenario, seed, grade, wind, rate);
``r_scale`` applies to thesis-formulation filters only (the strapdown tuning is derived).
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field

from man_sim.core import paths
from man_sim.core.airframe import COEFF_NAMES
from man_sim.core.config import Strict, read_yaml, validate
from man_sim.core.errors import ConfigError
from man_sim.flight.scenario import load_scenario
from man_sim.flight.truth_model import TRUTHS
from man_sim.nav import registry
from man_sim.sensors import SensorConfig, aiding, load_grades
from man_sim.study import design
from man_sim.study.design import Design, Range
from man_sim.study.keys import TOLD, TUNINGS, VDM_MODES, VDM_SOURCES, WINDS, RunKey, Settings
from man_sim.study.metrics import ROW_METRICS

TABLES = ("imu_grade", "vdm_error")
PLOTS = ("drift_vs_time", "drift_vs_vdm_error", "bars_per_grade")

NonNeg = Annotated[float, Field(ge=0)]


def _known_architecture(name: str) -> str:
    if name not in registry.ARCHITECTURES:
        raise ValueError(
            f"unknown architecture {name!r}; expected one of {', '.join(registry.ARCHITECTURES)}"
        )
    return name


# The value types a study's grid and a single run share (one validation path for the study
# files, the Python API and the command line).
#: A registry name (:mod:`man_sim.nav.registry`): a filter or a reference.
ArchName = Annotated[str, AfterValidator(_known_architecture)]
#: A wind setting (:data:`man_sim.study.keys.WINDS`).
WindName = Literal[WINDS]  # type: ignore[valid-type]
#: An aiding-sensor world (:mod:`man_sim.sensors.aiding`).
AidingName = Literal[aiding.names()]  # type: ignore[valid-type]
#: A truth model (:mod:`man_sim.flight.truth_model`).
TruthName = Literal[TRUTHS]  # type: ignore[valid-type]
#: A VDM coefficient error, percent.
VdmError = NonNeg
#: An IMU / filter rate, Hz (it must divide the scenario's log rate: :func:`check_rate`).
Rate = Annotated[float, Field(gt=0)]
#: A sortie length override, s.
Duration = Annotated[float, Field(gt=0, le=3600)]


#: The world a study or a single run is in when it names none (issue 20, point 8): aiding
#: sensors after a good calibration (:mod:`man_sim.sensors.aiding`) and a truth richer than the
#: VDM (:mod:`man_sim.flight.truth_model`). The studies that reproduce the thesis pin
#: ``aiding: [ideal]`` and ``truth: [linear]`` (the thesis' assumptions); so does the low-level
#: :class:`~man_sim.study.keys.RunKey`, whose run id names a world only when it is not that one.
DEFAULT_WORLD: dict[str, str] = {"aiding": "calibrated", "truth": "nonlinear"}


class Grid(Strict):
    """The sweep axes (every value a list; the grid is their Cartesian product). With
    ``scenario``, ``seed`` and ``sample`` they are the fields of
    :class:`~man_sim.study.keys.RunKey` (a test keeps the two in step)."""

    architecture: list[ArchName] = Field(
        default_factory=lambda: ["ins", *registry.names("strapdown")], min_length=1
    )
    imu_grade: list[str] = Field(default_factory=lambda: ["industrial"], min_length=1)
    vdm_error: list[VdmError] = Field(default_factory=lambda: [0.0], min_length=1)
    wind: list[WindName] = Field(default_factory=lambda: ["scenario"], min_length=1)
    rate_hz: list[Rate] = Field(default_factory=lambda: [100.0], min_length=1)
    r_scale: list[Annotated[float, Field(gt=0)]] = Field(
        default_factory=lambda: [1.0], min_length=1
    )
    #: aircraft flown (and modelled by the VDM); ``null`` = each scenario's own
    aircraft: list[str | None] = Field(default_factory=lambda: [None], min_length=1)
    #: aiding-sensor worlds (calibration residuals of magnetometer, pitot, vanes)
    aiding: list[AidingName] = Field(
        default_factory=lambda: [DEFAULT_WORLD["aiding"]], min_length=1
    )
    #: the aircraft model JSBSim flies: ``linear`` (the VDM's own) or ``nonlinear``
    truth: list[TruthName] = Field(default_factory=lambda: [DEFAULT_WORLD["truth"]], min_length=1)
    #: where the VDM's coefficients come from: ``file`` (the aircraft XML) or ``identified``
    #: (from the study's ``sysid`` sortie, :mod:`man_sim.study.sysid`)
    vdm_source: list[Literal[VDM_SOURCES]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["file"], min_length=1
    )


class Sysid(Strict):
    """The identification sortie of ``vdm_source: identified``: its scenario and IMU grade
    (None: each run's own grade). It is flown with the run's seed, aiding world and truth, in
    calm air."""

    scenario: str = "sysid"
    imu_grade: str | None = None


class Vdm(Strict):
    """VDM coefficient-error draw: ``mode`` all_plus | all_minus | random_sign; ``subset`` of
    coefficient names (default all)."""

    mode: Literal[VDM_MODES] = "random_sign"  # type: ignore[valid-type]
    subset: list[str] | None = None


class Window(Strict):
    """Evaluation window (s from the start of the sortie); None = outage/start and end."""

    start_s: NonNeg | None = None
    end_s: NonNeg | None = None


class Outputs(Strict):
    """What the sweep writes: ``tables`` (kinds) of the ``metrics`` (run-row columns), and
    ``plots``. ``nees``, ``in3s_vel`` and ``in3s_att`` are the consistency columns of a filter
    run (references have none)."""

    tables: list[Literal["imu_grade", "vdm_error", "outage"]] = Field(
        default_factory=lambda: list(TABLES)
    )
    #: statistics of the grid tables: mean ± std, and/or the median / 90th percentile
    stats: list[Literal["mean", "p50", "p90"]] = Field(
        default_factory=lambda: ["mean"], min_length=1
    )
    #: horizontal-drift threshold (m) for the pass rate of the outage tables and plots (ArduPilot's
    #: dead-reckoning autotest uses 200 m); None: no pass rate
    threshold_m: Annotated[float, Field(gt=0)] | None = None
    metrics: list[Literal[ROW_METRICS]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["vel_drift", "alt_drift"], min_length=1
    )
    plots: list[
        Literal[
            "drift_vs_time",
            "drift_vs_vdm_error",
            "bars_per_grade",
            "nees_vs_time",
            "drift_vs_outage",
            "rtl_tracks",
        ]
    ] = Field(default_factory=lambda: list(PLOTS))


class Sigma(Strict):
    """Merwe scaled sigma-point parameters (filterpy's names); α = 0.5 by default, see
    :class:`man_sim.study.keys.Settings` for why not filterpy's 1e-3."""

    alpha: Annotated[float, Field(gt=0, le=1)] = 0.5
    beta: float = 2.0
    kappa: float = 0.0


class Study(Strict):
    name: Annotated[str, Field(pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    scenarios: list[str] = Field(min_length=1)
    seeds: Annotated[int, Field(ge=1, le=10000)] | list[Annotated[int, Field(ge=0)]] = 1
    study_seed: Annotated[int, Field(ge=0)] = 0
    grid: Grid = Grid()
    vdm: Vdm = Vdm()
    tuning: Literal[TUNINGS] = "man-sim"  # type: ignore[valid-type]
    filter_told: Literal[TOLD] = "matched"  # type: ignore[valid-type]
    sigma: Sigma = Sigma()
    duration_s: Duration | None = None
    window: Window = Window()
    sensors: dict = Field(default_factory=dict)
    outputs: Outputs = Outputs()
    design: Design = Design()
    parameters: dict[str, Range] = Field(default_factory=dict)
    sysid: Sysid = Sysid()

    def seed_list(self) -> list[int]:
        return list(range(self.seeds)) if isinstance(self.seeds, int) else list(self.seeds)

    def settings(self) -> Settings:
        return Settings(
            study_seed=self.study_seed,
            tuning=self.tuning,
            vdm_mode=self.vdm.mode,
            vdm_subset=tuple(self.vdm.subset) if self.vdm.subset else None,
            duration_s=self.duration_s,
            window=(self.window.start_s, self.window.end_s),
            sensors_json=json.dumps(self.sensors, sort_keys=True),
            sigma=(self.sigma.alpha, self.sigma.beta, self.sigma.kappa),
            filter_told=self.filter_told,
            design_json=self.design_json(),
            sysid_scenario=self.sysid.scenario,
            sysid_imu=self.sysid.imu_grade,
        )

    def design_json(self) -> str:
        """Canonical text of a sampled design ('' for a grid): what a worker needs to rebuild
        any sample's perturbation (:func:`man_sim.study.design.perturbation_for`)."""
        if self.design.method == "grid":
            return ""
        # the names are checked against the aircraft by load_study; here they only resolve
        params = design.check(
            self.design, self.parameters, "<study>", design.build_catalog(COEFF_NAMES, self.sensors)
        )
        return design.design_token(self.design, params)

    def n_samples(self) -> int:
        """Sample rows per grid cell (1 for a grid design)."""
        return design.count(self.design, len(self.parameters))

    def keys(self) -> list[RunKey]:
        """Every run of the grid (and, for a sampled design, of every sample in every cell), in
        a stable order: runs over one truth are consecutive, and within it the samples are
        outer so that the architectures of one sample share its sensor log."""
        g = self.grid
        out: list[RunKey] = []
        seen = set()
        samples = [None] if self.design.method == "grid" else range(self.n_samples())
        for ac, tru, sc, seed, wind, aid, grade, rate in itertools.product(
            g.aircraft,
            g.truth,
            self.scenarios,
            self.seed_list(),
            g.wind,
            g.aiding,
            g.imu_grade,
            g.rate_hz,
        ):
            for smp in samples:
                for name in g.architecture:
                    arch = registry.get(name)
                    errs = [0.0] if arch.is_reference else g.vdm_error
                    scales = g.r_scale if arch.formulation == "thesis" else [1.0]
                    sources = g.vdm_source if arch.uses_vdm else ["file"]
                    for src, err, rs in itertools.product(sources, errs, scales):
                        k = RunKey(
                            sc,
                            int(seed),
                            arch,
                            grade,
                            float(err),
                            wind,
                            float(rate),
                            float(rs),
                            ac,
                            smp,
                            aid,
                            tru,
                            src,
                        )
                        if k not in seen:
                            seen.add(k)
                            out.append(k)
        return out

    def axes(self) -> dict[str, list]:
        """The axes with more than one value (how the report describes the grid)."""
        d = {"scenario": self.scenarios, "seed": self.seed_list(), **self.grid.model_dump()}
        if self.design.method != "grid":
            d["sample"] = list(range(self.n_samples()))
        return {k: v for k, v in d.items() if len(v) > 1}


# --------------------------------------------------------------------------- checks


def grades_for(source: str | Path, sensors: dict, key: str = "sensors.imu.grades_file") -> dict:
    """Every IMU grade a run may name: the packaged ones plus the study's (or call's)
    ``sensors.imu.grades_file``, whose grades add to or replace them."""
    gfile = (sensors or {}).get("imu", {}).get("grades_file")
    if gfile is not None and not Path(gfile).is_file():
        raise ConfigError(source, key, f"no such grade file {gfile!r}")
    return load_grades(gfile)


def check_grade(grade: str, grades: dict, source: str | Path, key: str) -> str:
    """``grade`` names one of ``grades`` (:func:`grades_for`)."""
    if grade not in grades:
        raise ConfigError(
            source, key, f"unknown IMU grade {grade!r}; expected one of {', '.join(grades)}"
        )
    return grade


def check_rate(sc, rate_hz: float, source: str | Path, key: str) -> None:
    """``rate_hz`` divides the scenario's log rate (the IMU samples fall on truth rows)."""
    ratio = sc.log_rate_hz / rate_hz if rate_hz > 0 else 0.0
    if rate_hz <= 0 or not math.isfinite(ratio) or abs(ratio - round(ratio)) > 1e-9 or ratio < 1:
        raise ConfigError(
            source,
            key,
            f"{rate_hz:g} Hz does not divide scenario {sc.name!r}'s log rate {sc.log_rate_hz} Hz",
        )


def check_scenario(name: str, source: str | Path, key: str):
    """The scenario ``name`` loads (a miss or a bad file names ``source``'s ``key``)."""
    try:
        sc, _ = load_scenario(name)
    except ConfigError as err:
        raise ConfigError(source, key, f"scenario {name!r}: {err}") from None
    arch = sc.guidance.arch
    if arch is not None and (arch not in registry.ARCHITECTURES or arch == "floor"):
        raise ConfigError(
            source,
            key,
            f"scenario {name!r}: guidance.arch: {arch!r} cannot fly the aircraft (expected a "
            f"registry architecture other than 'floor': {', '.join(registry.ARCHITECTURES)})",
        )
    return sc


def find_study(path: str | Path) -> Path:
    """A study file as given, else ``NAME`` or ``NAME.yaml`` in ``./studies``, each
    ``$MAN_SIM_PATH`` folder's ``studies/`` and the shipped studies (:mod:`man_sim.core.paths`)."""
    return paths.find("studies", path, "study")


def load_study(path: str | Path) -> tuple[Study, Path]:
    """Read and validate a study file, including what pydantic cannot know: the IMU grades
    exist (with the study's ``sensors.imu.grades_file``), the scenarios exist and load, the VDM
    subset names coefficients, the sensor overrides validate, ``rate_hz`` divides every
    scenario's log rate, the aircraft exist, the window is ordered and a sampled design fits
    the aircraft and the grid."""
    p = find_study(path)
    data = read_yaml(p)
    if data is None:
        raise ConfigError(p, "", "empty file")
    if not isinstance(data, dict):
        raise ConfigError(p, "", "a study file must be a mapping of keys")
    st = validate(Study, data, p)
    SensorConfig.parse(st.sensors, str(p), "sensors")
    grades = grades_for(p, st.sensors)
    for i, g in enumerate(st.grid.imu_grade):
        check_grade(g, grades, p, f"grid.imu_grade.{i}")
    for i, s in enumerate(st.scenarios):
        sc = check_scenario(s, p, f"scenarios.{i}")
        for j, r in enumerate(st.grid.rate_hz):
            check_rate(sc, r, p, f"grid.rate_hz.{j}")
    for i, n in enumerate(st.vdm.subset or ()):
        if n not in COEFF_NAMES:
            raise ConfigError(p, f"vdm.subset.{i}", f"unknown coefficient {n!r}")
    w = st.window
    if w.start_s is not None and w.end_s is not None and not w.end_s > w.start_s:
        raise ConfigError(p, "window.end_s", "must be greater than window.start_s")
    for i, a in enumerate(st.grid.aircraft):
        if a is not None:
            paths.find_aircraft(a, f"{p}: grid.aircraft.{i}")
    if st.design.method != "grid" or st.parameters:
        _check_design(st, p, grades)
    return st, p


def _check_design(st: Study, p: Path, grades: dict) -> None:
    """The sampled design against every aircraft of the study (its coefficient names) and the
    grid (:func:`man_sim.study.design.check`)."""
    xmls = set()
    for a in st.grid.aircraft:
        for s in st.scenarios:
            sc, sp = load_scenario(s)
            xmls.add(str(paths.find_aircraft(a, str(p)) if a is not None else sc.aircraft_xml(sp)))
    for x in sorted(xmls):
        design.check(
            st.design,
            st.parameters,
            p,
            design.catalog_for_aircraft(x, st.sensors),
            grid=st.grid.model_dump(),
            grades=[grades[g] for g in st.grid.imu_grade],
        )


# --------------------------------------------------------------------------- one run


class RunRequest(Strict):
    """One run as the Python API and the command line ask for it: a study cell (the same value
    types as :class:`Grid`, the same checks as :func:`load_study`) plus the settings a study
    would hold fixed. :func:`request` validates one."""

    scenario: str
    seed: Annotated[int, Field(ge=0)] = 0
    architecture: ArchName = "full"
    imu_grade: str = "industrial"
    vdm_error: VdmError = 0.0
    wind: WindName = "scenario"
    rate_hz: Rate = 100.0
    aiding: AidingName = DEFAULT_WORLD["aiding"]
    truth: TruthName = DEFAULT_WORLD["truth"]
    study_seed: Annotated[int, Field(ge=0)] = 0
    duration_s: Duration | None = None
    tuning: Literal[TUNINGS] = "man-sim"  # type: ignore[valid-type]
    vdm_mode: Literal[VDM_MODES] = "random_sign"  # type: ignore[valid-type]
    filter_told: Literal[TOLD] = "matched"  # type: ignore[valid-type]
    sensors: dict = Field(default_factory=dict)

    def key(self, architecture: str | None = None) -> RunKey:
        """The run's key (or that of another ``architecture`` over the same cell)."""
        return RunKey(
            self.scenario,
            self.seed,
            architecture or self.architecture,
            self.imu_grade,
            0.0 if architecture == "ins" else self.vdm_error,
            self.wind,
            self.rate_hz,
            aiding=self.aiding,
            truth=self.truth,
        )

    def settings(self) -> Settings:
        return Settings(
            study_seed=self.study_seed,
            tuning=self.tuning,
            vdm_mode=self.vdm_mode,
            duration_s=self.duration_s,
            sensors_json=json.dumps(self.sensors, sort_keys=True),
            filter_told=self.filter_told,
        )


def request(source: str, names: dict[str, str] | None = None, **values: Any) -> RunRequest:
    """A validated :class:`RunRequest` from ``values`` (only the ones given; the rest take
    their defaults). A bad value is a :class:`~man_sim.core.errors.ConfigError` on ``source``
    naming the argument as the caller spells it (``names``: field → the caller's name, e.g.
    ``{"imu_grade": "--imu"}``)."""
    names = names or {}
    given = {k: v for k, v in values.items() if v is not None or k == "duration_s"}
    try:
        req = validate(RunRequest, given, source)
    except ConfigError as err:
        raise ConfigError(source, names.get(err.key.split(".")[0], err.key), err.message) from None
    if req.sensors:
        SensorConfig.parse(req.sensors, source, names.get("sensors", "sensors"))
    sc = check_scenario(req.scenario, source, names.get("scenario", "scenario"))
    check_grade(
        req.imu_grade, grades_for(source, req.sensors), source, names.get("imu_grade", "imu_grade")
    )
    check_rate(sc, req.rate_hz, source, names.get("rate_hz", "rate_hz"))
    return req
