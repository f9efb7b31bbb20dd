"""The kernels' shape (issue 19: a kernel in named stages; issue 22: one code path for the batch
and the online run): the strapdown kernel's entry points take grouped arguments, its stages stay
short, and each filter's time loop is written once — the steps function a batch run calls over
all steps and an online run over one."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

from man_sim.nav import ins, strapdown, thesis

NAV = Path(strapdown.__file__).parent
#: The longest function the strapdown kernel's module may hold (lines, docstring included):
#: a stage should fit on a screen and a half. Today's longest is ``propagate_points``.
STAGE_LINES = 90


def _functions(path: Path) -> dict[str, ast.FunctionDef]:
    tree = ast.parse(path.read_text())
    return {n.name: n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)}


def test_the_strapdown_kernel_takes_grouped_arguments_and_its_stages_are_short():
    fs = _functions(NAV / "strapdown.py")
    # start: the Config, x0, P0 and the step count; steps: the step range, the three named
    # tuples (Inputs, Model, Config), the state, its covariance, the Work structref, 4 outputs
    assert [a.arg for a in fs["strapdown_start"].args.args] == ["cfg", "x0", "P0", "N"]
    steps = "k0 k1 inp model cfg x P w X Pd P9 INN".split()
    assert [a.arg for a in fs["strapdown_steps"].args.args] == steps
    lengths = {n: f.end_lineno - f.lineno + 1 for n, f in fs.items()}
    longest = max(lengths, key=lengths.get)
    assert lengths[longest] <= STAGE_LINES, (longest, lengths[longest])


def test_each_filter_has_one_time_loop():
    """The step interval t[k] − t[k−1] is taken in the steps function only, inside its loop over
    k0 .. k1 − 1: no whole-run kernel keeps a copy of the loop."""
    for mod, steps in ((strapdown, "strapdown_steps"), (thesis, "man_steps"), (ins, "ins_steps")):
        hits = [
            n
            for n, f in _functions(Path(mod.__file__)).items()
            if "t[k] - t[k - 1]" in ast.unparse(f)
        ]
        assert hits == [steps], (mod.__name__, hits)
        src = inspect.getsource(getattr(mod, steps).py_func)
        assert "for k in range(k0, k1):" in src, steps
    for gone in ("strapdown_kernel", "man_kernel", "_run_ins_kernel"):
        assert not any(hasattr(m, gone) for m in (strapdown, thesis, ins)), gone
