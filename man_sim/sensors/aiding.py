"""Aiding-sensor worlds: the presets of the study axis ``aiding`` (``aiding.yaml``).

A preset is a :class:`~man_sim.sensors.SensorConfig` override — the σ of each per-run
calibration-residual draw (magnetometer hard iron, soft iron and throttle interference; pitot
bias and scale factor; vane bias and upwash), with the source of every number in the file. A run
of preset P has its sensors built from P's draws (streams ``*/calibration``, so the noise draws
never change), and its filter is told P's σ, never the draw (:mod:`man_sim.nav.tuning`).

``ideal`` is the empty override: today's sensors, bit for bit. A study's own ``sensors:`` block
is merged over the preset, key by key (the study wins), so a study can pin one residual inside a
preset world.
"""

from __future__ import annotations

import copy
import functools
from pathlib import Path

import yaml

from man_sim.core.errors import ConfigError

PRESETS_FILE = Path(__file__).with_name("aiding.yaml")
#: The preset with no calibration residual (the thesis' world): a run key's default, which its
#: run id leaves unnamed. A study that names no preset runs ``calibrated``
#: (:data:`man_sim.study.spec.DEFAULT_WORLD`).
DEFAULT = "ideal"


@functools.lru_cache(maxsize=1)
def _load() -> dict[str, dict]:
    raw = yaml.safe_load(PRESETS_FILE.read_text()) or {}
    return {str(k): (v or {}) for k, v in raw.items()}


def names() -> tuple[str, ...]:
    """The preset names, in file order."""
    return tuple(_load())


def preset(name: str, source: str = "<inline>", key: str = "aiding") -> dict:
    """Preset ``name``'s SensorConfig override (a fresh dict); a ConfigError naming ``source``
    and ``key`` for an unknown name."""
    presets = _load()
    if name not in presets:
        raise ConfigError(
            source, key, f"unknown aiding preset {name!r} (known: {', '.join(presets)})"
        )
    return copy.deepcopy(presets[name])
