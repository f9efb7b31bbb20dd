"""The architecture registry: what each MAN filter estimates and what it measures.

An **architecture** is a named, ordered tuple of **state blocks** plus the **measurement rows**
it fuses, in one of two **formulations**:

* ``strapdown`` (the default, :mod:`man_sim.nav.strapdown`): the INS integrates the IMU's own
  (bias- and scale-corrected) increments, so the attitude is the strapdown attitude; the VDM
  enters as a *measurement model of the specific force*, f~ = F_VDM(x)/m + b_a; wind, bias and
  scale-factor states are ordinary blocks; GPS rows are fused while GPS is up, so every block is
  initialised by the filter itself before the outage. Tuning is derived from the IMU grade, the
  sensors and what the filter is told to expect (:mod:`man_sim.nav.tuning`).
* ``thesis`` (:mod:`man_sim.nav.thesis`): the thesis' eq. 2.35-2.41 as published — rate states
  drive the attitude, the VDM and the INS propagate the same prior sigma points and their
  one-step differences are pseudo-measurements. Kept bit for bit for reproduction.

The filter size is derived from the blocks (:attr:`Architecture.n`), and the layout
(:meth:`Architecture.layout`) gives each block's offset once; kernels receive those offsets as
the slot vector of :mod:`man_sim.nav.layout`. The VDM knows nothing of either.

**Adding an architecture** is one entry in :data:`ARCHITECTURES` (blocks and rows from those
below). A new *kind* of row needs a measurement function in the strapdown kernel (its predicted
value per sigma point), its slot in :data:`man_sim.nav.layout.ROW_KINDS`, and its noise in
:func:`man_sim.nav.tuning.derive`; a new kind of block needs its process model in the kernel's
propagation loop, a slot in :data:`man_sim.nav.layout.BLOCK_SLOTS` and its P0/Q in the tuning.
``docs/ARCHITECTURE.md`` walks through both.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from man_sim.nav import layout as L


@dataclass(frozen=True)
class Block:
    """A state block: ``size`` states named ``labels`` (units in ``units``), the slot of
    :data:`man_sim.nav.layout.BLOCK_SLOTS` the kernels find it by (None for ``nav``), and
    whether it is *dynamic* under the strapdown filter's process model (its propagated sigma
    points are not its prior ones: the navigation block, and the wind, which turns with the
    heading frame) or *static* (a random walk or a constant, which the predict's linear
    substructure carries exactly, :func:`man_sim.nav.ukf.predict_static_nb`)."""

    name: str
    labels: tuple[str, ...]
    units: tuple[str, ...]
    description: str
    slot: int | None = None
    dynamic: bool = False

    @property
    def size(self) -> int:
        return len(self.labels)


def _xyz(prefix: str) -> tuple[str, ...]:
    return tuple(f"{prefix}_{a}" for a in "xyz")


# fmt: off
#: Every state block a filter may have.
BLOCKS: dict[str, Block] = {
    b.name: b
    for b in (
        Block("nav", L.NAV_NAMES, ("rad", "rad", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad"),
              "position (geodetic), NED ground velocity, Euler 3-2-1 attitude (thesis §2.4.2)",
              dynamic=True),
        Block("rates", ("p", "q", "r"), ("rad/s",) * 3,
              "inertial body rates, a random walk that drives the attitude (thesis eq. 2.35)",
              L.B_RATES, dynamic=True),
        Block("gyro_bias", _xyz("bg"), ("rad/s",) * 3,
              "gyro bias b_g (random walk; ω = ω~ − b_g)", L.B_GYRO_BIAS),
        Block("accel_bias", _xyz("ba"), ("m/s^2",) * 3,
              "accelerometer bias b_a (random walk; f = f~ − b_a)", L.B_ACCEL_BIAS),
        Block("gyro_scale", tuple(f"mg_{i}{j}" for i in "xyz" for j in "xyz"), ("-",) * 9,
              "gyro scale-factor (diagonal) and misalignment matrix M_g, row-major "
              "(Δθ = Δθ~ − M_g Δθ~; random constant)", L.B_GYRO_SCALE),
        Block("accel_scale", ("ma_xz", "ma_yz", "ma_zz"), ("-",) * 3,
              "lift-axis column of the accelerometer scale-factor/misalignment matrix M_a "
              "(f~ = (I + M_a) f + b_a; a wing's specific force lies along body z, so "
              "Δv = Δv~ − M_a[:, z] Δv~_z; random constant, always a consider block)",
              L.B_ACCEL_SCALE),
        Block("wind", ("wn", "we", "wd"), ("m/s",) * 3,
              "wind NED, w = m + d: the mean m (``wind_mean``) plus a Gauss-Markov turbulence d "
              "of Dryden's σ and τ = L/V; a random constant when the filter is told calm air",
              L.B_WIND, dynamic=True),
        Block("baro_bias", ("bb",), ("m",), "altimeter bias (random walk of its drift)",
              L.B_BARO_BIAS),
        Block("airspeed_scale", ("sf_tas",), ("-",),
              "pitot scale factor s (V~ = (1 + s) V; random constant)", L.B_AIRSPEED_SCALE),
        Block("mag_bias", _xyz("bm"), ("-",) * 3,
              "magnetometer bias in units of the Earth field, m~/‖mⁿ‖ = C_n^b mⁿ/‖mⁿ‖ + b_m "
              "(hard-iron residual; random constant with a slow drift)", L.B_MAG_BIAS),
        Block("model_force", _xyz("df"), ("m/s^2",) * 3,
              "the VDM's structural specific-force residual, body axes: f~ = F_VDM/m + δf + b_a "
              "(first-order Gauss-Markov of the told structural σ and τ; carried by every "
              "VDM filter told that its linear model is not the aircraft's, "
              ":func:`man_sim.nav.tuning.carried`)", L.B_MODEL_FORCE),
        Block("airspeed_bias", ("b_tas",), ("m/s",),
              "pitot bias b (V~ = (1 + s) V + b; random constant); not carried by default: at "
              "one airspeed it is the scale factor's s·V (:func:`man_sim.nav.tuning.carried`)",
              L.B_AIRSPEED_BIAS),
        Block("vane_bias", ("b_alpha", "b_beta"), ("rad", "rad"),
              "vane biases (α~ = α + b_α, β~ = β + b_β: bias and misalignment; random "
              "constants), carried by a filter told of a vane bias residual", L.B_VANE_BIAS),
        Block("mag_declination", ("dD",), ("rad",),
              "error of the told Earth field's declination (the WMM's): the compass sees "
              "C_n^b R_z(δD) mⁿ (random constant), carried by a filter told of a WMM "
              "declination uncertainty that fuses the magnetometer", L.B_MAG_DECLINATION),
        Block("wind_mean", ("wm_n", "wm_e"), ("m/s", "m/s"),
              "mean horizontal wind m, NED, about which the turbulence of the ``wind`` block "
              "is a Gauss-Markov process (random constant with a slow walk), carried by a wind "
              "filter told of turbulence", L.B_WIND_MEAN),
        # <recipe: a new block>
    )
}
# fmt: on

#: The IMU error blocks every strapdown filter carries (estimated or as consider states).
IMU_BLOCKS: tuple[str, ...] = ("gyro_bias", "accel_bias", "gyro_scale", "accel_scale")
#: IMU error blocks that are consider states from t = 0 unless an architecture lists them: the
#: accelerometer scale/misalignment, which the force row cannot tell from the accelerometer
#: bias in level flight and which, estimated, latches on the filter's own lag in turbulence
#: (measured). As a consider block the filter still knows it coherently: the GPS phase leaves
#: b_a correlated with M_a g, and a turn's load factor moves the error by M_a Δf.
ALWAYS_CONSIDER: tuple[str, ...] = ("accel_scale",)

#: Measurement-row kinds and their row count, per formulation.
ROWS: dict[str, dict[str, int]] = {
    "reference": {},
    "strapdown": dict(L.ROW_KINDS),
    "thesis": {"pseudo": 6, "gyro": 3, "uvw": 3, "h": 1},
}


#: The formulations: references (not filters), the default strapdown filters, the thesis'.
FORMULATIONS: tuple[str, ...] = tuple(ROWS)


@dataclass(frozen=True)
class Layout:
    """Offsets of the blocks of one architecture (computed once by :meth:`Architecture.layout`)."""

    blocks: tuple[str, ...]
    offsets: dict[str, int]
    n: int
    labels: tuple[str, ...]
    consider: tuple[str, ...] = ()
    #: the dynamic states, first in the vector (the predict transforms only these)
    n_dynamic: int = 0

    def consider_times(self, t_outage: float) -> tuple[np.ndarray, np.ndarray]:
        """The kernels' consider vectors: state indices (nc,) int64 of the consider blocks and
        the time (s) from which each is frozen — ``t_outage`` (the GPS outage; −inf for a filter
        that never has GPS), or −inf for :data:`ALWAYS_CONSIDER` blocks."""
        idx, tc = [], []
        for b in self.consider:
            s = self.block(b)
            idx += range(s.start, s.stop)
            tc += [-np.inf if b in ALWAYS_CONSIDER else float(t_outage)] * (s.stop - s.start)
        return np.array(idx, dtype=np.int64), np.array(tc, dtype=np.float64)

    def consider_mask(self) -> np.ndarray:
        """(n,) int64, 1 for the states of consider blocks (:attr:`Architecture.consider`)."""
        m = np.zeros(self.n, dtype=np.int64)
        for b in self.consider:
            m[self.block(b)] = 1
        return m

    def slots(self) -> np.ndarray:
        """The kernels' slot vector: offset of each :data:`~man_sim.nav.layout.BLOCK_SLOTS`
        block, -1 where absent (int64)."""
        lay = np.full(L.N_SLOTS, -1, dtype=np.int64)
        for b in self.blocks:
            s = BLOCKS[b].slot
            if s is not None:
                lay[s] = self.offsets[b]
        return lay

    def index(self, label: str) -> int:
        """State index of a label (e.g. ``"bg_z"``)."""
        return self.labels.index(label)

    def block(self, name: str) -> slice:
        """The slice of a block (KeyError if absent)."""
        o = self.offsets[name]
        return slice(o, o + BLOCKS[name].size)


@dataclass(frozen=True)
class Style:
    """How an entry is drawn: a matplotlib colour and line style (bars hatch a dashed one)."""

    color: str
    linestyle: str = "-"


@dataclass(frozen=True)
class Architecture:
    """An entry of the registry: a MAN filter (``blocks``, ``nav`` first, and ``rows`` of its
    ``formulation``) or a *reference* that is not a filter (formulation ``reference``: INS
    alone, the air-data floor; no blocks, no rows). ``label`` is the table/plot label, ``tex``
    the LaTeX column head (raw LaTeX), ``style`` the plot style."""

    name: str
    formulation: str
    blocks: tuple[str, ...]
    rows: tuple[str, ...]
    label: str
    description: str
    tex: str
    style: Style

    def __post_init__(self):
        if self.formulation not in FORMULATIONS:
            raise ValueError(f"{self.name}: unknown formulation {self.formulation!r}")
        if self.is_reference:
            if self.blocks or self.rows:
                raise ValueError(f"{self.name}: a reference has no blocks and no rows")
            return
        if not self.blocks or self.blocks[0] != "nav":
            raise ValueError(f"{self.name}: the first block must be 'nav'")
        for b in self.blocks:
            if b not in BLOCKS:
                raise ValueError(f"{self.name}: unknown block {b!r}")
        for r in self.rows:
            if r not in ROWS[self.formulation]:
                raise ValueError(f"{self.name}: unknown {self.formulation} row {r!r}")

    def __str__(self) -> str:
        return self.name

    @property
    def is_reference(self) -> bool:
        """INS alone or the air-data floor: no VDM, no tuning, no covariance."""
        return self.formulation == "reference"

    @property
    def consider(self) -> tuple[str, ...]:
        """Blocks the filter carries without estimating them in GPS denial: the IMU error blocks
        (gyro and accelerometer bias, gyro scale/misalignment, accelerometer lift-axis
        scale/misalignment) a strapdown architecture does not list. They are estimated while
        GPS is fused (as the GPS/INS EKF calibrates INS alone) and become Schmidt *consider*
        states at the outage: propagated, correlated with the estimate, never updated (Schmidt
        1966; Simon 2006 §7.5), so the filter knows what the calibration left without
        estimating it. :data:`ALWAYS_CONSIDER` blocks are consider states from t = 0."""
        if self.formulation != "strapdown":
            return ()
        return tuple(b for b in IMU_BLOCKS if b not in self.blocks)

    @property
    def filter_blocks(self) -> tuple[str, ...]:
        """Every block in the state vector, in its order: the dynamic blocks (``nav`` first),
        then the static estimated ones, then the consider ones — so that the predict's
        static-substructure saving covers every static state (:attr:`Layout.n_dynamic`)."""
        dyn = tuple(b for b in self.blocks if BLOCKS[b].dynamic)
        return dyn + tuple(b for b in self.blocks if b not in dyn) + self.consider

    @cached_property
    def _layout(self) -> Layout:
        offsets, labels, n = {}, [], 0
        for b in self.filter_blocks:
            offsets[b] = n
            labels += BLOCKS[b].labels
            n += BLOCKS[b].size
        nd = sum(BLOCKS[b].size for b in self.filter_blocks if BLOCKS[b].dynamic)
        return Layout(self.filter_blocks, offsets, n, tuple(labels), self.consider, nd)

    def layout(self) -> Layout:
        return self._layout

    @property
    def n(self) -> int:
        """Filter size (states)."""
        return self._layout.n

    @property
    def m_max(self) -> int:
        """Largest measurement count per step (all rows present)."""
        return sum(ROWS[self.formulation][r] for r in self.rows)

    def has(self, block: str) -> bool:
        """The block is in the state vector (estimated or consider)."""
        return block in self.filter_blocks

    def estimates(self, block: str) -> bool:
        """The block is estimated in GPS denial (not a consider block)."""
        return block in self.blocks

    def uses(self, row: str) -> bool:
        return row in self.rows

    @property
    def uses_vdm(self) -> bool:
        """The filter runs the VDM: a thesis filter, or a strapdown one with the force rows."""
        return self.formulation == "thesis" or self.uses("force") or self.uses("moment")

    def with_blocks(self, *names: str) -> Architecture:
        """This filter with the estimated blocks ``names`` added (those it lacks), the same name
        and rows: what it runs as when it is told of the errors they model
        (:func:`man_sim.nav.tuning.carried`). Returned as it is when it lacks none."""
        new = tuple(b for b in names if b not in self.blocks)
        for b in new:
            if b not in BLOCKS:
                raise ValueError(f"{self.name}: unknown block {b!r}")
        return replace(self, blocks=self.blocks + new) if new else self


_NAV, _BIAS = ("nav",), ("gyro_bias", "accel_bias")
_TH = ("nav", "rates")


def _entry(
    name, formulation, blocks, rows, label, description, tex=None, color="C0", linestyle="-"
) -> Architecture:
    return Architecture(
        name,
        formulation,
        blocks,
        rows,
        label,
        description,
        label if tex is None else tex,
        Style(color, linestyle),
    )


#: The registry, in table order: the references, then the filters. ``full`` is a fixed name
#: that studies rely on. The thesis filters are drawn dashed in the colour of their strapdown
#: namesake.
# fmt: off
ARCHITECTURES: dict[str, Architecture] = {
    a.name: a
    for a in (
        _entry("ins", "reference", (), (), "INS alone",
               "INS alone from the GPS/INS EKF at the outage (its bias estimates removed)",
               r"\shortstack{INS\\alone}", "black"),
        _entry("floor", "reference", (), (), "Air-data floor",
               "air-data dead reckoning: true attitude, airspeed and vanes, the wind as the mean "
               "of the GPS phase (:func:`man_sim.nav.floor.air_data_floor`)",
               r"\shortstack{Air-data\\floor}", "0.5", ":"),
        _entry("thesis_baseline", "thesis", _TH, ("pseudo", "gyro"), "Baseline (thesis)",
               "thesis eq. 2.35-2.37: 6 pseudo-measurements + gyro", color="C0", linestyle="--"),
        _entry("thesis_airspeed", "thesis", _TH, ("pseudo", "gyro", "uvw"),
               "+ Airspeed (thesis)", "thesis baseline + u, v, w (eq. 2.38-2.40)", color="C1",
               linestyle="--"),
        _entry("thesis_altimeter", "thesis", _TH, ("pseudo", "gyro", "h"),
               "+ Altimeter (thesis)", "thesis baseline + altimeter (eq. 2.41)", color="C2",
               linestyle="--"),
        _entry("thesis_airspeed_altimeter", "thesis", _TH, ("pseudo", "gyro", "uvw", "h"),
               "+ Airspeed + Alt. (thesis)", "thesis baseline + u, v, w and altimeter",
               r"\shortstack{+ Airspeed + Alt.\\(thesis)}", "C3", "--"),
        _entry("baseline", "strapdown", _NAV, ("force", "gps"), "Baseline",
               "INS + VDM specific force", color="C0"),
        _entry("airspeed", "strapdown", _NAV, ("force", "air", "gps"), "+ Airspeed",
               "baseline + pitot and vanes", color="C1"),
        _entry("altimeter", "strapdown", _NAV + ("baro_bias",), ("force", "baro", "gps"),
               "+ Altimeter", "baseline + barometric altimeter", color="C2"),
        _entry("airspeed_altimeter", "strapdown", _NAV + ("baro_bias",),
               ("force", "air", "baro", "gps"), "+ Airspeed + Alt.",
               "baseline + pitot, vanes and altimeter", r"\shortstack{+ Airspeed\\+ Alt.}", "C3"),
        _entry("bias", "strapdown", _NAV + _BIAS, ("force", "gps"), "+ Bias",
               "baseline + gyro and accelerometer bias states", color="C4"),
        _entry("wind", "strapdown", _NAV + ("wind",), ("force", "gps"), "+ Wind",
               "baseline + NED wind states", color="C5"),
        _entry("mag", "strapdown", _NAV, ("force", "mag", "gps"), "+ Mag",
               "baseline + magnetometer", color="C6"),
        _entry("full", "strapdown",
               _NAV + _BIAS + ("gyro_scale", "wind", "baro_bias", "airspeed_scale"),
               ("force", "air", "baro", "mag", "gps"), "Full",
               "airspeed + altimeter + bias + wind + mag, with gyro scale/misalignment "
               "and pitot scale-factor states", color="C7"),
        _entry("mag_learn", "strapdown", _NAV + ("mag_bias",), ("force", "mag", "gps"),
               "+ Mag, bias learned", "mag + the magnetometer bias, learned while GPS is fused "
               "(PX4 EKF2, ArduPilot EKF3)", r"\shortstack{+ Mag\\bias learned}", "C8"),
        _entry("full_learn", "strapdown",
               _NAV + _BIAS + ("gyro_scale", "wind", "baro_bias", "airspeed_scale", "mag_bias"),
               ("force", "air", "baro", "mag", "gps"), "Full, mag bias learned",
               "full + the magnetometer bias, learned while GPS is fused",
               r"\shortstack{Full\\mag bias learned}", "C9"),
        _entry("airdata_ekf", "strapdown",
               _NAV + _BIAS + ("wind", "baro_bias", "airspeed_scale", "mag_bias"),
               ("pitot", "beta0", "baro", "mag", "gps"), "Air-data EKF",
               "the autopilot's reference, no VDM: INS, IMU biases, wind, magnetometer bias; "
               "airspeed, synthetic sideslip (β = 0), altimeter, magnetometer, GPS "
               "(PX4 EKF2, ArduPilot EKF3 dead reckoning)", r"\shortstack{Air-data\\EKF}",
               "tab:brown", "-."),
        _entry("full_moments", "strapdown",
               _NAV + _BIAS + ("gyro_scale", "wind", "baro_bias", "airspeed_scale"),
               ("force", "moment", "air", "baro", "mag", "gps"), "Full + moments",
               "full + the VDM's angular acceleration against the gyros' differenced rates "
               "(issue 21: the moment derivatives put to use; experimental, measured by the "
               "``moments`` study)",
               r"\shortstack{Full\\+ moments}", "tab:olive", ":"),
        # <recipe: a new architecture>
    )
}
# fmt: on


def get(name: str) -> Architecture:
    """The registered architecture ``name`` (ValueError listing the registry otherwise)."""
    try:
        return ARCHITECTURES[name]
    except KeyError:
        raise ValueError(
            f"unknown architecture {name!r}; expected one of {', '.join(ARCHITECTURES)}"
        ) from None


def names(formulation: str | None = None) -> tuple[str, ...]:
    """Registered names (of one formulation — ``reference``, ``strapdown``, ``thesis`` — or all,
    the references first), in table order: what a study's architecture axis may list."""
    return tuple(a for a, v in ARCHITECTURES.items() if formulation in (None, v.formulation))


def filters() -> tuple[str, ...]:
    """The registered filters (every entry but the references), in table order."""
    return tuple(a for a, v in ARCHITECTURES.items() if not v.is_reference)


def contains(small: str | Architecture, big: str | Architecture) -> bool:
    """Whether filter ``big`` holds everything ``small`` has: its estimated blocks and its
    measurement rows (both strapdown filters, and not the same one). "A sensor or a state never
    hurts" is checked over these pairs (:mod:`man_sim.study.never_hurts`)."""
    a, b = get(str(small)), get(str(big))
    if a.name == b.name or a.formulation != "strapdown" or b.formulation != "strapdown":
        return False
    return set(a.blocks) <= set(b.blocks) and set(a.rows) <= set(b.rows)


def containment_pairs(names_: tuple[str, ...] | list[str]) -> list[tuple[str, str]]:
    """Every (A, B) of ``names_`` with A ⊂ B (:func:`contains`), in the order given."""
    return [(a, b) for a in names_ for b in names_ if contains(a, b)]


def label(name: str) -> str:
    """Table/plot label of an entry (the name itself if it is not registered)."""
    a = ARCHITECTURES.get(name)
    return a.label if a else name


def markdown_table() -> str:
    """The registry as a Markdown table (``docs/ARCHITECTURE.md`` embeds it; a test keeps the
    page in step with the code)."""
    head = ["architecture", "formulation", "n", "estimated blocks", "consider blocks", "rows"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for a in ARCHITECTURES.values():
        if a.is_reference:
            continue
        lines.append(
            f"| `{a.name}` | {a.formulation} | {a.n} | {', '.join(a.blocks)} | "
            f"{', '.join(a.consider) or '–'} | {', '.join(a.rows)} |"
        )
    return "\n".join(lines) + "\n"


def blocks_table() -> str:
    """The state blocks as a Markdown table (labels, units, meaning)."""
    lines = ["| block | states | units | meaning |", "|---|---|---|---|"]
    for b in BLOCKS.values():
        lines.append(
            f"| `{b.name}` | {', '.join(b.labels)} | {', '.join(sorted(set(b.units)))} "
            f"| {b.description} |"
        )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # python -m man_sim.nav.registry: the tables of docs/ARCHITECTURE.md
    print(markdown_table())
    print(blocks_table())
