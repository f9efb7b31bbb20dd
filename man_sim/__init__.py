"""man-sim: model-aided navigation research suite for fixed-wing UAVs in GPS denial.

Pipeline (data flows one way): scenario YAML + aircraft XML -> ``flight`` (JSBSim truth) ->
``sensors`` (SensorLog) -> ``nav`` (INS, VDM, MAN UKF, GPS/INS) -> ``study`` (metrics, tables).
SI units and radians everywhere inside; JSBSim's feet are converted once, in ``flight/``.
"""

import hashlib
import os
import sys
from pathlib import Path

__version__ = "0.1.0"

#: Repository root (where ``aircraft/``, ``scenarios/`` and ``studies/`` live).
ROOT = Path(__file__).resolve().parent.parent
AIRCRAFT_DIR = ROOT / "aircraft"
SCENARIO_DIR = ROOT / "scenarios"


def _numba_cache_dir() -> str:
    """Point numba's on-disk kernel cache at a folder keyed by a hash of this package's sources.

    numba invalidates a cached kernel only when the kernel's *own* file changes, but the MAN
    kernel (``nav/man.py``) compiles in the INS, VDM, UKF and trig code of other files: an edit
    to the VDM would otherwise leave a stale compiled filter in use. With the folder keyed on
    every ``man_sim/**/*.py``, any edit compiles afresh. An explicit ``NUMBA_CACHE_DIR`` is
    kept; the default folder is ``$MAN_SIM_NUMBA_CACHE`` or ``<repo>/.cache/numba``.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return os.environ["NUMBA_CACHE_DIR"]
    pkg = Path(__file__).resolve().parent
    h = hashlib.sha1()
    for p in sorted(pkg.rglob("*.py")):
        h.update(p.relative_to(pkg).as_posix().encode())
        h.update(p.read_bytes())
    base = Path(os.environ.get("MAN_SIM_NUMBA_CACHE", ROOT / ".cache" / "numba"))
    try:
        base.mkdir(parents=True, exist_ok=True)
    except OSError:
        base = Path.home() / ".cache" / "man-sim" / "numba"
    d = str(base / h.hexdigest()[:16])
    os.environ["NUMBA_CACHE_DIR"] = d  # read by numba at import, inherited by sweep workers
    if "numba" in sys.modules:  # imported before man_sim: set its live config too
        sys.modules["numba"].config.CACHE_DIR = d
    return d


NUMBA_CACHE_DIR = _numba_cache_dir()
