"""Package-level behaviour: importing touches no file, the numba cache folder is keyed on the
sources and really used, inputs are found in the documented order, the package installs."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from man_sim.core import jit, paths, provenance
from man_sim.core.errors import ConfigError
from tests import reference as ref

REPO = paths.PKG.parent
#: Environment variables that move man-sim's or numba's caches (removed for a clean child).
CACHE_VARS = (
    "MAN_SIM_CACHE",
    "MAN_SIM_NUMBA_CACHE",
    "NUMBA_CACHE_DIR",
    "XDG_CACHE_HOME",
    "MAN_SIM_PATH",
    "NUMBA_DEBUG_CACHE",
)


def _clean_env(tmp: Path, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in CACHE_VARS}
    env.update(
        HOME=str(tmp / "home"),
        PYTHONDONTWRITEBYTECODE="1",
        MPLCONFIGDIR=str(tmp / "home" / "mpl"),
        **extra,
    )
    return env


def _py(code: str, cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess:
    r = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    return r


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def _listing(root: Path) -> dict[str, tuple[int, int]]:
    """Every file under ``root``: relative path -> (size, mtime_ns)."""
    out = {}
    for p in root.rglob("*"):
        if p.is_file():
            st = p.stat()
            out[str(p.relative_to(root))] = (st.st_size, st.st_mtime_ns)
    return out


def _copy_package(dst: Path) -> Path:
    """A copy of the man_sim sources (no bytecode, no shipped data) importable from ``dst``."""
    shutil.copytree(
        paths.PKG,
        dst / "man_sim",
        ignore=shutil.ignore_patterns("__pycache__", "_shipped", "*.nbi", "*.nbc"),
    )
    return dst / "man_sim"


# --------------------------------------------------------------------------- import


def test_import_creates_nothing_on_disk(tmp_path):
    """``import man_sim`` (and even importing the kernel modules, which decorates every
    cached kernel) writes no file: not in HOME, the cache folders, the working directory or
    the package. numba is not imported by ``import man_sim``."""
    (tmp_path / "home").mkdir()
    (tmp_path / "cwd").mkdir()
    env = _clean_env(tmp_path)
    before = _listing(paths.PKG)
    r = _py(
        """
        import sys
        import man_sim
        assert "numba" not in sys.modules and "man_sim.app.api" not in sys.modules
        print(man_sim.core.jit.numba_cache_dir())
        import man_sim.nav.ins, man_sim.nav.strapdown, man_sim.core.earth  # decorate the kernels
        print("ok")
    """,
        tmp_path / "cwd",
        env,
    )
    assert r.stdout.strip().endswith("ok")
    assert Path(r.stdout.splitlines()[0]).is_relative_to(tmp_path / "home" / ".cache" / "man-sim")
    assert _tree(tmp_path) == ["cwd", "home"], _tree(tmp_path)
    after = _listing(paths.PKG)
    assert after == before, sorted(set(after.items()) ^ set(before.items()))


# --------------------------------------------------------------------------- numba cache


def test_numba_cache_folder_follows_the_kernel_sources(tmp_path):
    """numba re-checks a cached kernel only against its own file, but the MAN kernels compile
    in code from several files: the cache folder must change when any module the kernels compile
    in does (here nav/vdm.py, which the strapdown filter compiles in, and a new module a kernel
    module imports), and stay when a module no kernel reaches does (study/report.py)."""
    pkg = _copy_package(tmp_path / "src")
    env = _clean_env(
        tmp_path, PYTHONPATH=str(tmp_path / "src"), MAN_SIM_NUMBA_CACHE=str(tmp_path / "nb")
    )
    (tmp_path / "home").mkdir()
    code = "import man_sim; print(man_sim.__file__); print(man_sim.core.jit.numba_cache_dir())"
    f0, d0 = _py(code, tmp_path, env).stdout.split()
    assert Path(f0).parent == pkg  # the copy is what ran
    assert Path(d0).parent == tmp_path / "nb"
    assert Path(d0).name == provenance.kernel_hash(pkg)
    kernels = {p.relative_to(pkg).as_posix() for p in provenance.kernel_sources(pkg)}
    assert {"nav/strapdown.py", "nav/vdm.py", "nav/layout.py", "core/trig.py"} <= kernels
    assert not kernels & {"study/report.py", "app/api.py", "nav/registry.py"}
    with (pkg / "study" / "report.py").open("a") as f:
        f.write("\n# an edit no kernel sees\n")
    assert _py(code, tmp_path, env).stdout.split()[1] == d0
    with (pkg / "nav" / "vdm.py").open("a") as f:
        f.write("\n# an edit\n")
    d1 = _py(code, tmp_path, env).stdout.split()[1]
    (pkg / "nav" / "extra.py").write_text("X = 1\n")
    with (pkg / "nav" / "ukf.py").open("a") as f:
        f.write("\nfrom man_sim.nav import extra  # noqa\n")
    d2 = _py(code, tmp_path, env).stdout.split()[1]
    assert len({d0, d1, d2}) == 3
    assert Path(d1).parent == Path(d2).parent == tmp_path / "nb"


def test_numba_cache_is_written_there_and_reused(tmp_path):
    """A kernel compiled in one process is stored under :func:`numba_cache_dir` (never in the
    package) and loaded, not recompiled, by the next process."""
    (tmp_path / "home").mkdir()
    env = _clean_env(tmp_path, MAN_SIM_NUMBA_CACHE=str(tmp_path / "nb"), NUMBA_DEBUG_CACHE="1")
    code = """
        import man_sim, man_sim.core.earth as e
        print(e.radii_nb(0.7))
        print("cache", man_sim.core.jit.numba_cache_dir())
    """
    first = _py(code, tmp_path, env)
    d = Path(first.stdout.split("cache ")[1].split()[0])
    assert d.parent == tmp_path / "nb" and len(d.name) == 16  # <MAN_SIM_NUMBA_CACHE>/<hash>
    assert "data saved to" in first.stdout and str(d) in first.stdout
    assert list(d.rglob("earth.radii_nb-*.nbi")), _tree(tmp_path / "nb")
    second = _py(code, tmp_path, env)
    assert "data loaded from" in second.stdout and "data saved to" not in second.stdout
    assert not any(p.suffix in (".nbi", ".nbc") for p in paths.PKG.rglob("*radii_nb*"))


def test_explicit_numba_cache_dir_wins(tmp_path):
    (tmp_path / "home").mkdir()
    env = _clean_env(tmp_path, NUMBA_CACHE_DIR=str(tmp_path / "explicit"))
    _py("import man_sim, man_sim.core.earth as e; e.radii_nb(0.5)", tmp_path, env)
    assert list((tmp_path / "explicit").rglob("earth.radii_nb-*.nbi"))
    assert not (tmp_path / "home" / ".cache").exists()


# --------------------------------------------------------------------------- search order


def _scenario(folder: Path, name: str, duration: float) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    text = (paths.shipped_dir("scenarios") / "racetrack.yaml").read_text()
    p = folder / f"{name}.yaml"
    p.write_text(text.replace("duration_s: 300", f"duration_s: {duration}"))
    return p


def test_search_order_cwd_then_env_path_then_shipped(tmp_path, monkeypatch):
    from man_sim.flight.scenario import load_scenario

    cwd, a, b = tmp_path / "cwd", tmp_path / "a", tmp_path / "b"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    monkeypatch.setenv("MAN_SIM_PATH", os.pathsep.join([str(a), str(b)]))
    assert load_scenario("racetrack")[0].duration_s == 300  # shipped
    _scenario(b / "scenarios", "racetrack", 11)
    assert load_scenario("racetrack")[0].duration_s == 11
    _scenario(a / "scenarios", "racetrack", 12)
    assert load_scenario("racetrack")[0].duration_s == 12  # first $MAN_SIM_PATH entry first
    _scenario(cwd / "scenarios", "racetrack", 13)
    sc, p = load_scenario("racetrack.yaml")
    assert sc.duration_s == 13 and p == cwd / "scenarios" / "racetrack.yaml"
    explicit = _scenario(tmp_path / "elsewhere", "racetrack", 14)
    assert load_scenario(str(explicit))[0].duration_s == 14  # a path as given beats all
    assert ref.available("scenarios")["racetrack"] == cwd / "scenarios" / "racetrack.yaml"
    assert "figure8" in ref.available("scenarios") and "aerosonde" in ref.available("aircraft")
    labels = [lab for lab, _ in paths.search_dirs("scenarios")]
    assert labels == ["./scenarios", "$MAN_SIM_PATH", "$MAN_SIM_PATH", "shipped"]


def test_user_aircraft_and_study_found_first(tmp_path, monkeypatch):
    from man_sim.flight.scenario import load_scenario
    from man_sim.study.spec import load_study

    monkeypatch.chdir(tmp_path)
    shutil.copytree(
        paths.shipped_dir("aircraft") / "aerosonde",
        tmp_path / "aircraft" / "mine",
        ignore=lambda d, names: [n for n in names if n == "aerosonde.xml"],
    )
    shutil.copy(
        paths.shipped_dir("aircraft") / "aerosonde" / "aerosonde.xml",
        tmp_path / "aircraft" / "mine" / "mine.xml",
    )
    p = _scenario(tmp_path / "scenarios", "mytrack", 20)
    p.write_text(p.read_text() + "\naircraft: mine\n")
    sc, _ = load_scenario("mytrack")
    assert sc.aircraft_xml() == (tmp_path / "aircraft" / "mine" / "mine.xml").resolve()
    (tmp_path / "studies").mkdir()
    (tmp_path / "studies" / "smoke.yaml").write_text(
        "name: mine\nscenarios: [mytrack]\ngrid: {architecture: [ins]}\n"
    )
    st, path = load_study("smoke")
    assert st.name == "mine" and st.scenarios == ["mytrack"]


def test_miss_is_one_line_listing_where_it_looked(tmp_path, monkeypatch):
    from man_sim.flight.scenario import load_scenario

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MAN_SIM_PATH", str(tmp_path / "extra"))
    with pytest.raises(ConfigError) as e:
        load_scenario("nope")
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith("nope: no such scenario file (looked as given")
    assert "./scenarios" in msg and str(tmp_path / "extra" / "scenarios") in msg
    assert str(paths.shipped_dir("scenarios")) in msg
    with pytest.raises(ConfigError) as e:
        paths.find_aircraft("concorde9", "x.yaml")
    assert str(e.value).startswith(
        "x.yaml: aircraft: unknown aircraft 'concorde9' (looked in ./aircraft"
    )


def test_paths_command_prints_search_path_and_caches(capsys):
    from man_sim.__main__ import main

    assert main(["paths"]) == 0
    out = capsys.readouterr().out
    for kind in paths.KINDS:
        assert f"{kind}:" in out and str(paths.shipped_dir(kind)) in out
    assert f"numba cache:       {jit.numba_cache_dir()}" in out


# --------------------------------------------------------------------------- packaging


def test_every_subpackage_is_listed_in_pyproject():
    """pyproject lists the packages explicitly (the shipped data are mapped packages); a new
    man_sim sub-package must be added there or a wheel would miss it."""
    tomllib = pytest.importorskip("tomllib")
    cfg = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(cfg["packages"])
    found = {
        ".".join(p.parent.relative_to(REPO).parts)
        for p in paths.PKG.rglob("__init__.py")
        if "_shipped" not in p.parts
    }
    assert found <= listed, f"not in pyproject [tool.setuptools] packages: {sorted(found - listed)}"
    for kind in paths.KINDS:
        assert paths.shipped_dir(kind).is_dir()
    assert cfg["package-dir"] == {
        "man_sim._shipped.aircraft": "aircraft",
        "man_sim._shipped.scenarios": "scenarios",
    }


@pytest.mark.slow
def test_wheel_runs_from_an_empty_directory(tmp_path):
    """Build the wheel, install it (no deps: this environment has them) into a folder put first
    on the path, and from an empty directory fly the racetrack and plan a shipped study."""
    src = tmp_path / "src"
    shutil.copytree(
        REPO,
        src,
        ignore=shutil.ignore_patterns(
            ".git",
            ".cache",
            "results",
            "build",
            "*.egg-info",
            "__pycache__",
            ".ruff_cache",
            ".pytest_cache",
            "*.parquet",
        ),
    )
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "-q",
            "-w",
            str(tmp_path / "dist"),
            str(src),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    if r.returncode != 0:
        pytest.skip(f"cannot build a wheel here: {r.stderr.strip().splitlines()[-1:]}")
    (whl,) = (tmp_path / "dist").glob("man_sim-*.whl")
    import zipfile

    names = set(zipfile.ZipFile(whl).namelist())
    for n in (
        "man_sim/_shipped/aircraft/aerosonde/aerosonde.xml",
        "man_sim/_shipped/aircraft/aerosonde/Systems/autopilot.xml",
        "man_sim/_shipped/scenarios/racetrack.yaml",
        "studies/smoke.yaml",
        "studies/sweep.py",
        "man_sim/sensors/grades.yaml",
    ):
        assert n in names, n
    site = tmp_path / "site"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "-q",
            "--target",
            str(site),
            str(whl),
        ],
        check=True,
        capture_output=True,
        timeout=600,
    )
    empty, home = tmp_path / "empty", tmp_path / "home"
    empty.mkdir()
    home.mkdir()
    env = _clean_env(tmp_path, PYTHONPATH=str(site))
    run = dict(cwd=empty, env=env, capture_output=True, text=True, timeout=600)
    r = subprocess.run([sys.executable, "-c", "import man_sim; print(man_sim.__file__)"], **run)
    assert Path(r.stdout.strip()).is_relative_to(site), r.stdout + r.stderr
    r = subprocess.run([sys.executable, "-m", "man_sim", "fly", "racetrack"], **run)
    assert r.returncode == 0, r.stderr
    assert {"truth.parquet", "manifest.json", "overview.png"} <= {p.name for p in empty.iterdir()}
    assert list((home / ".cache" / "man-sim" / "truth").glob("racetrack_*.parquet"))
    r = subprocess.run(
        [sys.executable, "-m", "studies.sweep", "imu_grades.yaml", "--dry-run"], **run
    )
    assert r.returncode == 0 and "study imu_grades: 280 runs" in r.stdout, r.stdout + r.stderr
    r = subprocess.run([sys.executable, "-m", "studies.sweep", "nope.yaml"], **run)
    assert r.returncode == 2 and str(site / "studies") in r.stderr, r.stderr
    written = {
        p.relative_to(site) for p in site.rglob("*") if p.suffix in (".nbi", ".nbc", ".parquet")
    }
    assert not written, written


def test_a_compiled_only_helper_refuses_a_python_call_and_runs_in_a_kernel():
    """``core.jit.inner``: numba builds no CPython entry for it, so a Python call is a clear
    TypeError (numba alone would crash the interpreter), while a kernel calls it as usual."""
    from numba import njit

    from man_sim.nav.strapdown import _rz

    with pytest.raises(TypeError, match="compiled-only"):
        _rz(1.0, 0.0, 0.0, 1.0)

    @njit
    def call(x, y, c, s):
        return _rz(x, y, c, s)

    assert call(1.0, 0.0, 0.0, 1.0) == pytest.approx((0.0, 1.0))
