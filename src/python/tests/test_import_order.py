"""Registration with Pyomo whichever is imported first (fresh interpreters)."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytest.importorskip("pyomo")

SOLVE = (
    "m = pe.ConcreteModel(); m.x = pe.Var(initialize=3.0); "
    "m.o = pe.Objective(expr=(m.x - 2) ** 2); "
    "r = pe.SolverFactory('stride').solve(m); "
    "assert abs(pe.value(m.x) - 2) < 1e-8, pe.value(m.x); print('ok')"
)


@pytest.mark.parametrize(
    "imports",
    ["import stride, pyomo.environ as pe", "import pyomo.environ as pe, stride"],
)
def test_solver_factory_after_either_import_order(imports):
    out = subprocess.run(
        [sys.executable, "-c", f"{imports}; {SOLVE}"], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("ok")


def test_importing_stride_does_not_import_pyomo_or_numpy():
    code = "import sys, stride; print('pyomo' in sys.modules, 'numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["False", "False"]
