"""Package-level set-up: the numba kernel cache is keyed on the sources."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

import man_sim


def test_numba_cache_dir_is_keyed_on_all_sources():
    """numba re-checks only a kernel's own file; the MAN kernel compiles in code from several,
    so the cache folder must change with any man_sim source (man_sim/__init__.py)."""
    pkg = Path(man_sim.__file__).resolve().parent
    h = hashlib.sha1()
    for p in sorted(pkg.rglob("*.py")):
        h.update(p.relative_to(pkg).as_posix().encode())
        h.update(p.read_bytes())
    d = Path(man_sim.NUMBA_CACHE_DIR)
    if d.parent.name != "numba":
        pytest.skip(f"NUMBA_CACHE_DIR set explicitly to {d}")
    assert d.name == h.hexdigest()[:16]
    import numba

    assert numba.config.CACHE_DIR == str(d)
