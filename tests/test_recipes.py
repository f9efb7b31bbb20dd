"""The recipes of ``docs/ARCHITECTURE.md`` are complete: a toy row kind and a toy state block
are added to a copy of the package by following the recipes' steps alone, and the copy's filter
uses them.

* the toy row ``laser``: a laser altimeter, z = h + noise (one row, σ = 0.1 m);
* the toy block ``pitot_bias``: a constant pitot bias b_V (m/s) that enters the air row,
  V~ = (1 + s) V + b_V (a toy: the real filters have ``airspeed_bias``, which a study adds
  when it is told of the residual).

Each edit below is one step of the recipes, keyed by the step's id in the page ("R1" …, "B1"
…); the page's steps and these edits must be the same set, so the page cannot gain or lose a
step without this test noticing. The copy is imported in a child process with its own numba
cache (a cold compile of the strapdown kernel: slow).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import textwrap

import pytest

from man_sim.core.paths import PKG

DOC = PKG.parent / "docs" / "ARCHITECTURE.md"

#: step id → (file under man_sim/, the text to find, the text that replaces it)
EDITS: dict[str, tuple[str, str, str]] = {
    # --- Add a row kind
    "R1": (
        "nav/layout.py",
        '    ("moment", 3),  # differenced gyro rates ω̇~ vs the VDM\'s J⁻¹(M − ω × Jω)\n)',
        '    ("moment", 3),  # differenced gyro rates ω̇~ vs the VDM\'s J⁻¹(M − ω × Jω)\n'
        '    ("laser", 1),  # laser altimeter vs h\n)',
    ),
    "R2": (
        "nav/layout.py",
        '    "wdot_p", "wdot_q", "wdot_r",\n)',
        '    "wdot_p", "wdot_q", "wdot_r", "h_laser",\n)',
    ),
    "R3": (
        "nav/layout.py",
        "M_BETA0, M_MOMENT = (sum(n for _, n in ROW_KINDS[:i]) for i in range(8))",
        "M_BETA0, M_MOMENT, M_LASER = (sum(n for _, n in ROW_KINDS[:i]) for i in range(9))",
    ),
    "R4": (
        "nav/layout.py",
        "F_GPS, F_PITOT, F_BETA0, F_MOMENT = range(8)",
        "F_GPS, F_PITOT, F_BETA0, F_MOMENT, F_LASER = range(9)",
    ),
    "R5": (
        "nav/layout.py",
        '    "mom_turb_p", "mom_turb_q", "mom_turb_r",  # unknown turbulence rates² ((rad/s)², moment rows)\n)',
        '    "mom_turb_p", "mom_turb_q", "mom_turb_r",  # unknown turbulence rates² ((rad/s)², moment rows)\n    "r_laser",  # laser altimeter (m²)\n)',
    ),
    "R6": (
        "nav/layout.py",
        " T_MOM_TURB_R) = range(N_TUNE)",
        " T_MOM_TURB_R, T_R_LASER) = range(N_TUNE)",
    ),
    "R7": (
        "nav/strapdown.py",
        "# <recipe: the h_<kind> function of a new row kind>\n",
        "# <recipe: the h_<kind> function of a new row kind>\n"
        "@inlined\ndef h_laser(Sf, s, lay):\n    return Sf[s, L.H]\n\n\n",
    ),
    "R8": (
        "nav/strapdown.py",
        "        # <recipe: the h of a new row kind>\n",
        "        # <recipe: the h of a new row kind>\n"
        "        if use[L.F_LASER]:\n            Hz[s, j] = h_laser(Sf, s, lay)\n            j += 1\n",
    ),
    "R9": (
        "nav/strapdown.py",
        "# <recipe: the zr_<kind> function of a new row kind>\n",
        "# <recipe: the zr_<kind> function of a new row kind>\n"
        "@inner\ndef zr_laser(m, k, z, tune, w):\n    w.z[m] = z[k, L.M_LASER]\n"
        "    w.rows[m] = L.M_LASER\n    w.Rm[m] = tune[L.T_R_LASER]\n    return m + 1\n\n\n",
    ),
    "R10": (
        "nav/strapdown.py",
        "    # <recipe: the z and R of a new row kind>\n",
        "    # <recipe: the z and R of a new row kind>\n"
        "    if w.use[L.F_LASER]:\n        m = zr_laser(m, k, z, tune, w)\n",
    ),
    "R11": (
        "nav/man.py",
        "    # <recipe: the input of a new row kind>\n",
        "    # <recipe: the input of a new row kind>\n    laser: np.ndarray | None = None\n",
    ),
    "R12": (
        "nav/man.py",
        "    # <recipe: the measurement column of a new row kind>\n",
        "    # <recipe: the measurement column of a new row kind>\n"
        "    z[:, L.M_LASER] = _arr(inputs.laser, N)\n",
    ),
    "R13": (
        "nav/tuning.py",
        "    # <recipe: the noise of a new row kind>\n",
        "    # <recipe: the noise of a new row kind>\n    t[L.T_R_LASER] = 0.1**2\n",
    ),
    # --- Add a state block
    "B1": (
        "nav/layout.py",
        '"gyro_bias", "accel_bias", "gyro_scale", "wind", "baro_bias", "airspeed_scale", "rates",\n    "accel_scale", "mag_bias", "model_force", "airspeed_bias", "vane_bias", "mag_declination",\n    "wind_mean",\n)',
        '"gyro_bias", "accel_bias", "gyro_scale", "wind", "baro_bias", "airspeed_scale", "rates",\n    "accel_scale", "mag_bias", "model_force", "airspeed_bias", "vane_bias", "mag_declination",\n    "wind_mean", "pitot_bias",\n)',
    ),
    "B2": (
        "nav/layout.py",
        " B_MAG_DECLINATION, B_WIND_MEAN) = range(N_SLOTS)",
        " B_MAG_DECLINATION, B_WIND_MEAN, B_PITOT_BIAS) = range(N_SLOTS)",
    ),
    "B3": (
        "nav/registry.py",
        "        # <recipe: a new block>\n",
        "        # <recipe: a new block>\n"
        '        Block("pitot_bias", ("b_tas",), ("m/s",), "pitot bias (random constant)",\n'
        "              L.B_PITOT_BIAS),\n",
    ),
    "B4": (
        "nav/strapdown.py",
        "    return h_pitot(V, Sf, s, lay), al, be\n",
        "    ib = lay[L.B_PITOT_BIAS]\n"
        "    return h_pitot(V, Sf, s, lay) + (Sf[s, ib] if ib >= 0 else 0.0), al, be\n",
    ),
    "B5": (
        "nav/tuning.py",
        "    # <recipe: the P0 and Q of a new block>\n",
        "    # <recipe: the P0 and Q of a new block>\n"
        '    if arch.has("pitot_bias"):\n        p0[lay.block("pitot_bias")] = 3.0\n',
    ),
    # --- Add an architecture (both toys in one)
    "A1": (
        "nav/registry.py",
        "        # <recipe: a new architecture>\n",
        "        # <recipe: a new architecture>\n"
        '        _entry("toy", "strapdown", _NAV + ("pitot_bias",), ("force", "air", "gps", "laser"),\n'
        '               "Toy", "a laser altimeter and a pitot bias", color="C8"),\n',
    ),
}

DRIVER = r"""
import json, sys
import numpy as np
from man_sim.core.airframe import default_xml, load_airframe
from man_sim.nav import layout as L, registry
from man_sim.nav.man import StrapdownInputs, run_strapdown
from man_sim.nav.tuning import Expectation, derive
from man_sim.sensors import SensorConfig, resolve_grade
from man_sim.study.inputs import nav_inputs
from man_sim.study.keys import RunKey, Settings
from man_sim.study.pipeline import sensors_for, truth_for

gps_on, bias = sys.argv[1] == "gps", float(sys.argv[2])
key = RunKey("racetrack", 0, "ins", "industrial", 0.0, "calm")
st = Settings(duration_s=60.0)
_, truth, _ = truth_for(key, st)
inp = nav_inputs(truth, sensors_for(key, st))
g = np.random.default_rng(7)
laser = np.where(np.isfinite(inp.h), inp.truth9[:, L.H] + 0.1 * g.standard_normal(len(inp.t)), np.nan)
si = StrapdownInputs(inp.t, inp.dv, inp.dth, inp.controls, inp.rho, inp.tas + bias, inp.alpha,
                     inp.beta, None, None, inp.gps if gps_on else None, laser=laser)
a = registry.get("toy")
tun = derive(a, resolve_grade("industrial"), SensorConfig(), Expectation(gps_start=gps_on), 0.01,
             inp.truth9[0, 0], inp.truth9[0, 2])
x0 = np.zeros(a.n)
x0[: L.NAV] = inp.truth9[0]
res = run_strapdown(si, "toy", load_airframe(default_xml()), x0, tun.p0**2, tun)
ib = a.layout().index("b_tas")
innov = res.innov[:, list(res.meas_names).index("h_laser")]
ok = np.isfinite(innov)
print(json.dumps({
    "status": res.status, "n": a.n, "labels": list(res.labels),
    "laser_samples": int(ok.sum()), "laser_samples_expected": int(np.isfinite(laser[1:]).sum()),
    "alt_err": float(abs(res.x[-1, L.H] - inp.truth9[-1, L.H])),
    "laser_innov_rms": float(np.sqrt(np.mean(innov[ok] ** 2))),
    "b_tas": float(res.x[-1, ib]), "b_tas_sigma": float(np.sqrt(res.P_diag[-1, ib])),
}))
"""


def _recipe_steps() -> dict[str, str]:
    """Step id → file, from the recipe tables of the page (``| R1 | man_sim/nav/layout.py |``)."""
    rows = re.findall(r"^\| *([RBA]\d+) *\| *`man_sim/([^`]+)` *\|", DOC.read_text(), flags=re.M)
    return dict(rows)


def test_the_recipes_list_exactly_the_edits():
    """The page's steps are these edits, file for file; every anchor exists in the code once."""
    assert _recipe_steps() == {k: v[0] for k, v in EDITS.items()}
    for f, old, _ in EDITS.values():
        assert (PKG / f).read_text().count(old) == 1, (f, old)


@pytest.mark.slow
def test_a_toy_row_and_block_added_by_the_recipes_work(tmp_path):
    """Follow the steps on a copy; the toy filter fuses the laser rows (altitude held to ~0.1 m
    with GPS denied from t = 0, innovations at every laser sample) and, with GPS, estimates a
    +1.5 m/s pitot bias in its new state."""
    src = tmp_path / "src"
    shutil.copytree(
        PKG, src / "man_sim", ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc")
    )
    for f, old, new in EDITS.values():
        p = src / "man_sim" / f
        p.write_text(p.read_text().replace(old, new, 1))
    env = dict(os.environ, PYTHONPATH=str(src), MAN_SIM_NUMBA_CACHE=str(tmp_path / "nb"))
    env["MAN_SIM_PATH"] = str(
        PKG.parent
    )  # the scenarios of this checkout; the copy holds code only
    env.pop("NUMBA_CACHE_DIR", None)
    out = {}
    for mode, bias in (("denied", 0.0), ("gps", 1.5)):
        r = subprocess.run(
            [sys.executable, "-c", textwrap.dedent(DRIVER), mode, str(bias)],
            env=env,
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=1800,
        )
        assert r.returncode == 0, r.stderr[-3000:]
        out[mode] = json.loads(r.stdout.strip().splitlines()[-1])
    d, gp = out["denied"], out["gps"]
    assert d["status"] == gp["status"] == "ok"
    assert "b_tas" in d["labels"] and d["n"] == 9 + 1 + 18  # nav, the toy block, the IMU blocks
    assert d["laser_samples"] == d["laser_samples_expected"] > 1000
    assert d["alt_err"] < 0.3 and 0.05 < d["laser_innov_rms"] < 0.3
    assert abs(gp["b_tas"] - 1.5) < 0.3 and gp["b_tas_sigma"] < 0.5  # prior σ 3 m/s
