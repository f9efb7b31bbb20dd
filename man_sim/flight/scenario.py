"""Scenario files (``scenarios/*.yaml``): a five-minute sortie as validated, frozen data.

All angles in the YAML are degrees (keys end in ``_deg``), distances metres, speeds m/s; the
flight code converts to radians once. Unknown keys, wrong types and missing fields are
:class:`~man_sim.core.errors.ConfigError` naming the file and the key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from man_sim.core import paths
from man_sim.core.config import Strict, load

Pos = Annotated[float, Field(gt=0)]
NonNeg = Annotated[float, Field(ge=0)]


class Site(Strict):
    """The field. Default: Louis Bennett Field (FAA LID WV23), Lewis County, West Virginia,
    309 m above mean sea level (thesis ch. 3.2). The coordinates are approximate (near Jane
    Lew, WV); only the elevation enters the physics. Heights are taken above the WGS84
    ellipsoid (geoid separation ignored)."""

    name: str = "Louis Bennett Field (WV23)"
    lat_deg: Annotated[float, Field(ge=-89, le=89)] = 39.0995
    lon_deg: Annotated[float, Field(ge=-180, le=180)] = -80.4140
    elevation_m: float = 309.0


class Initial(Strict):
    """Initial condition: trimmed wings-level cruise at the given point (local NE metres
    from the site origin), height above ground, airspeed and heading."""

    north_m: float = 0.0
    east_m: float = 0.0
    h_agl_m: Pos = 100.0
    airspeed_mps: Annotated[float, Field(gt=10, lt=60)] = 25.0
    heading_deg: float = 180.0  # thesis: take-off usually towards the south


class AutopilotCfg(Strict):
    """Hold set-points and guidance limits (inner loops live in aircraft/.../autopilot.xml)."""

    airspeed_mps: Annotated[float, Field(gt=10, lt=60)] = 25.0
    h_agl_m: Pos = 100.0
    max_bank_deg: Annotated[float, Field(gt=0, le=60)] = 35.0
    course_gain: Pos = 1.2  # bank command per course error (rad/rad)
    guidance_hz: Pos = 20.0
    path_gain: Pos = 0.02  # straight-line vector field k (1/m), Beard & McLain eq. 10.8
    orbit_gain: Pos = 2.0  # orbit vector field k (-), Beard & McLain eq. 10.13
    chi_inf_deg: Annotated[float, Field(gt=0, le=90)] = 60.0


class GroundPath(Strict):
    """Ground path. Geometry in metres in the local NE frame of the site.

    types: ``racetrack`` (two straight legs of ``length_m`` joined by semicircles of
    ``radius_m``, first leg along ``heading_deg``), ``figure8`` (two circles of ``radius_m`` tangent at
    the centre, crossed on course ``heading_deg``), ``lawnmower`` (``legs`` parallel
    legs of ``length_m`` along ``heading_deg`` spaced ``spacing_m``, joined by U-turns),
    ``orbit`` (circle of ``radius_m`` about the centre), ``waypoints`` (straight legs through
    ``points`` as [north, east] pairs, looped if ``loop``), ``heading`` (hold ``heading_deg``).
    ``direction``: ``cw`` (right turns) or ``ccw``.
    """

    type: Literal["racetrack", "figure8", "lawnmower", "orbit", "waypoints", "heading"]
    center_north_m: float = 0.0
    center_east_m: float = 0.0
    heading_deg: float = 180.0
    length_m: Pos = 600.0
    radius_m: Annotated[float, Field(ge=40)] = 150.0
    spacing_m: Pos = 120.0
    legs: Annotated[int, Field(ge=2)] = 6
    direction: Literal["cw", "ccw"] = "cw"
    points: list[tuple[float, float]] = Field(default_factory=list)
    loop: bool = True

    @model_validator(mode="after")
    def _points(self):
        if self.type == "waypoints" and len(self.points) < 2:
            raise ValueError("waypoints path needs at least 2 points")
        return self


class PilotCmd(Strict):
    """One time-tagged pilot command (the thesis' "script containing the pilot commands").

    cmd: ``bank`` (hold ``deg`` of bank for ``duration`` s, then back to guidance),
    ``pitch`` (hold ``deg`` of pitch for ``duration`` s, altitude hold off meanwhile),
    ``pitch_doublet`` / ``aileron_doublet`` / ``rudder_doublet`` (surface offset of ``deg``
    for ``period``/2 s then −``deg`` for ``period``/2 s), ``pitch_3211`` / ``aileron_3211`` /
    ``rudder_3211`` (the 3-2-1-1 input of Klein & Morelli 2006 §9.2: +``deg``, −``deg``,
    +``deg``, −``deg`` for 3, 2, 1 and 1 steps of ``period``/7 s), ``throttle_step`` (add ``delta``
    for ``duration`` s; 0 = until the end), ``altitude`` (new hold ``value`` m AGL),
    ``airspeed`` (new hold ``value`` m/s), ``heading`` (hold ``deg`` course for ``duration``),
    ``rtl`` (return to launch: leave the scenario path for good and orbit home, the site origin
    north 0, east 0, clockwise at ``radius_m`` m for the rest of the sortie; the orbit's vector
    field flies the aircraft there from wherever it is, ArduPlane's RTL with its loiter).
    """

    t: NonNeg
    cmd: Literal[
        "bank",
        "pitch",
        "pitch_doublet",
        "aileron_doublet",
        "rudder_doublet",
        "pitch_3211",
        "aileron_3211",
        "rudder_3211",
        "throttle_step",
        "altitude",
        "airspeed",
        "heading",
        "rtl",
    ]
    deg: float = 0.0
    duration: NonNeg = 0.0
    period: Pos = 2.0
    delta: float = 0.0
    value: float = 0.0
    radius_m: Annotated[float, Field(ge=40)] = 150.0


class Steady(Strict):
    """Steady wind at 20 ft AGL: speed and the direction it blows *from* (meteorological)."""

    speed_mps: NonNeg = 0.0
    from_deg: float = 180.0


class Turbulence(Strict):
    """Dryden turbulence per MIL-F-8785C low-altitude law (h AGL < 1000 ft).

    ``w20_mps``: wind speed at 20 ft that sets the intensity (σ_w = 0.1·W20); if absent,
    ``intensity`` light/moderate/severe gives W20 = 15/30/45 kt (MIL-F-8785C 3.7.2.1).
    ``form``: ``dryden`` (exact rational spectra, man-sim's default) — the forming filters
    are discretised exactly and driven by the run's seeded stream.
    """

    enabled: bool = True
    intensity: Literal["light", "moderate", "severe"] = "light"
    w20_mps: NonNeg | None = None
    form: Literal["dryden"] = "dryden"


class Gust(Strict):
    """Discrete gust per MIL-F-8785C 3.7.5: v = v_m/2 (1 − cos(π x/d_m)) over the distance
    flown x in [0, d_m], then held at v_m for ``hold_m`` metres; ``shape: full`` then decays
    by the mirrored 1−cos over d_m, ``shape: rise`` holds to the end (the spec's shape).
    Amplitudes (m/s) and lengths d_m (m) per body axis (x forward, y right, z down)."""

    start_s: NonNeg
    amplitude_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    length_m: tuple[Pos, Pos, Pos] = (60.0, 60.0, 60.0)
    hold_m: NonNeg = 0.0
    shape: Literal["full", "rise"] = "full"


class Shear(Strict):
    """Wind shear per MIL-F-8785C 3.7.3.2: W(h) = W20·ln(h/z0)/ln(20/z0), h in ft AGL;
    z0 = 0.15 ft for Category C flight phases (terminal), 2.0 ft otherwise."""

    enabled: bool = True
    phase: Literal["C", "other"] = "other"
    z0_ft: Pos | None = None


class Wind(Strict):
    """All wind inputs, with one master switch (the thesis' "variable to consider or not
    windy conditions")."""

    enabled: bool = False
    steady: Steady = Steady()
    turbulence: Turbulence = Turbulence(enabled=False)
    gusts: list[Gust] = Field(default_factory=list)
    shear: Shear = Shear(enabled=False)


class Gps(Strict):
    """GPS availability (used by the navigation stage): outage start (s). None = no outage
    in the sortie (GPS denied from t = 0 for the MAN filter)."""

    outage_start_s: NonNeg | None = None


class GuidanceSource(Strict):
    """What the guidance and the altitude hold fly on: ``truth`` (JSBSim's state, the default)
    or ``nav``, the estimate of the registry filter ``arch`` (a strapdown-formulation name; none:
    the run's own architecture), made online from the sensors as the sortie is flown
    (:mod:`man_sim.study.in_loop`). The inner loops (attitude, airspeed) fly on the truth."""

    source: Literal["truth", "nav"] = "truth"
    arch: str | None = None


class Scenario(Strict):
    name: str
    description: str = ""
    duration_s: Annotated[float, Field(gt=0, le=3600)] = 300.0
    aircraft: str = "aerosonde"
    sim_rate_hz: Annotated[int, Field(ge=50, le=2000)] = 200
    log_rate_hz: Annotated[int, Field(ge=10, le=1000)] = 100
    site: Site = Site()
    initial: Initial = Initial()
    autopilot: AutopilotCfg = AutopilotCfg()
    path: GroundPath
    pilot: list[PilotCmd] = Field(default_factory=list)
    wind: Wind = Wind()
    gps: Gps = Gps()
    guidance: GuidanceSource = GuidanceSource()

    @model_validator(mode="after")
    def _rates(self):
        if self.sim_rate_hz % self.log_rate_hz:
            raise ValueError("sim_rate_hz must be a multiple of log_rate_hz")
        return self

    def aircraft_xml(self, source: str | Path = "<scenario>") -> Path:
        """Resolve ``aircraft`` (a name, or a path to an XML) to the XML file, in the search
        order of :func:`man_sim.core.paths.find_aircraft` (``./aircraft``, ``$MAN_SIM_PATH``,
        shipped); a miss is a ConfigError on ``source``'s ``aircraft`` key."""
        return paths.find_aircraft(self.aircraft, source)


def find_scenario(path: str | Path) -> Path:
    """A scenario path as given, else ``NAME`` or ``NAME.yaml`` in ``./scenarios``, each
    ``$MAN_SIM_PATH`` folder's ``scenarios/`` and the shipped scenarios (:mod:`man_sim.core.paths`)."""
    return paths.find("scenarios", path, "scenario")


def load_scenario(path: str | Path) -> tuple[Scenario, Path]:
    """Read and validate a scenario; returns (scenario, resolved path). Checks the aircraft."""
    p = find_scenario(path)
    sc = load(Scenario, p)
    sc.aircraft_xml(p)
    return sc, p
