"""stride: gradient-exact optimisation from Python.

* :func:`solve_nl` — an AMPL ``.nl`` file solved in-process, arrays back;
* :func:`minimize` — ``scipy.optimize.minimize``'s interface on stride's IPM and SQP;
* :mod:`stride.gait` — the paper's walking study (:func:`stride.gait.solve`, ``sweep``);
* :func:`paper`, :func:`bench`, :func:`gradcheck` — the study, the benchmark runner and the
  derivative checker;
* :func:`executable` — the wheel's ``stride`` command; importing ``stride`` registers it with
  Pyomo, so ``SolverFactory("stride")`` needs no path.

Solves run with the GIL released; Ctrl-C stops them at the next iteration
(``KeyboardInterrupt``). Errors are :class:`StrideError` subclasses carrying stride's
messages.
"""

from __future__ import annotations

from . import gait
from ._executable import executable
from ._minimize import minimize
from ._native import __version__
from ._nl import NlResult, solve_nl
from ._tools import bench, gradcheck, paper
from .errors import ModelError, OptionError, SolveError, StrideError
from .pyomo import _install_hook

_install_hook()


def __getattr__(name):
    # scipy (through OptimizeResult) is imported when first needed, so that `import stride`
    # stays quick for the `stride` command.
    if name == "OptimizeResult":
        from ._result import OptimizeResult

        return OptimizeResult
    raise AttributeError(f"module 'stride' has no attribute {name!r}")

__all__ = [
    "__version__",
    "executable",
    "solve_nl",
    "NlResult",
    "minimize",
    "OptimizeResult",
    "gait",
    "paper",
    "bench",
    "gradcheck",
    "StrideError",
    "OptionError",
    "ModelError",
    "SolveError",
]
