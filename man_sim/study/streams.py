"""The truth flight and the sensor log of a run, each made once and shared.

:func:`truth_for` flies a run's scenario once per process (and once per machine: the flight
cache, :mod:`man_sim.flight.cache`); :func:`sensors_for` synthesizes its sensors once for every
architecture, VDM error and VDM source that shares them. Both read only the resolved
:class:`~man_sim.study.runspec.RunSpec`.
"""

from __future__ import annotations

import dataclasses
import functools
from collections import OrderedDict

from man_sim.core.errors import ConfigError
from man_sim.flight.cache import cached_fly
from man_sim.flight.sortie import fly
from man_sim.nav import registry
from man_sim.sensors import synthesize
from man_sim.study.in_loop import InLoop
from man_sim.study.keys import RunKey, Settings
from man_sim.study.runspec import (
    RunSpec,
    flight_seed,
    flight_xml,
    resolve,
    scenario_for,
    sensor_seed,
)


@functools.lru_cache(maxsize=4)
def _truth_cached(flight: RunKey, settings: Settings):
    sc, path = scenario_for(flight, settings)
    fseed = flight_seed(flight, settings)
    truth, _ = cached_fly(sc, fseed, flight_xml(flight, sc, path), scenario_path=str(path))
    return sc, truth, fseed


def truth_for(key: RunKey, settings: Settings):
    """(Scenario, Truth, flight seed) of the run, flown once per process and disk-cached; a
    scenario flown on a filter's estimate (``guidance: {source: nav}``) is flown per filter
    (:func:`guided_key`), kept per process and never disk-cached."""
    sc, _ = scenario_for(key.flight(), settings)
    if sc.guidance.source == "nav":
        return _truth_in_loop(guided_key(key, sc), settings)
    return _truth_cached(key.flight(), settings)


def guided_key(key: RunKey, sc) -> RunKey:
    """The run whose filter flies a ``guidance: {source: nav}`` sortie: ``key`` with the
    scenario's ``guidance.arch`` (default: the run's own architecture), with what the filter
    is told and the sensors it reads; the flight then depends on all of that."""
    from_arch = sc.guidance.arch
    if from_arch is None:
        return key
    try:
        arch = registry.get(from_arch)
    except ValueError as exc:
        raise ConfigError(key.scenario, "guidance.arch", str(exc)) from None
    return dataclasses.replace(key, architecture=arch)


@functools.lru_cache(maxsize=4)
def _truth_in_loop(key: RunKey, settings: Settings):
    spec = resolve(key, settings)
    xml = flight_xml(key.flight(), spec.scenario, spec.scenario_path)
    truth = fly(
        spec.scenario,
        spec.flight_seed,
        xml,
        scenario_path=str(spec.scenario_path),
        navigator=InLoop(spec),
    )
    truth.meta["guidance"] = {"source": "nav", "arch": key.architecture.name}
    return spec.scenario, truth, spec.flight_seed


_SENSOR_CACHE: OrderedDict = OrderedDict()
_SENSOR_CACHE_SIZE = 4


def sensors_for(spec: RunSpec | RunKey, settings: Settings | None = None):
    """The SensorLog of the run (a RunSpec, or a RunKey under ``settings``, default
    ``Settings()``): shared by every architecture and VDM error of the same grade, and by every
    sample whose parameters leave the sensors alone (kept for the last few sensor
    configurations of this process)."""
    if isinstance(spec, RunKey):  # the sensors do not depend on where the VDM comes from
        key = dataclasses.replace(spec, vdm_source="file")
        spec = resolve(key, settings if settings is not None else Settings())
    # a sortie flown on a filter's estimate has a truth per filter, and so a log per filter
    sc = spec.scenario
    flown_by = guided_key(spec.key, sc).architecture.name if sc.guidance.source == "nav" else ""
    k = (spec.key.sensors(), spec.sensor_sample, spec.settings, flown_by)
    log = _SENSOR_CACHE.get(k)
    if log is None:
        _, truth, _ = truth_for(spec.key, spec.settings)
        log = synthesize(
            truth,
            spec.sensors,
            sensor_seed(spec),
            source=f"{spec.key.scenario}: sensors",
            grade=spec.grade,
        )
        _SENSOR_CACHE[k] = log
        while len(_SENSOR_CACHE) > _SENSOR_CACHE_SIZE:
            _SENSOR_CACHE.popitem(last=False)
    else:
        _SENSOR_CACHE.move_to_end(k)
    return log
