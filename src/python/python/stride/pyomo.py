"""stride as a Pyomo solver: ``SolverFactory("stride")`` with no executable path.

Importing :mod:`stride` registers the solver as soon as Pyomo's solver plugins are loaded
(``import pyomo.environ``), whichever of the two is imported first; :func:`register` does it
by hand. The solver is Pyomo's AMPL interface (``asl``) pointed at the wheel's ``stride``
command, so everything ``SolverFactory("asl:stride")`` offers works the same: options
(IPOPT's names) through ``solver.options``, ``dual``/``ipopt_zL_out``/``ipopt_zU_out``
suffixes, warm starts, ``tee=True``. ``SolverFactory("asl:stride")`` finds the same command
when none is on the ``PATH``.
"""

from __future__ import annotations

import importlib.abc
import importlib.util
import sys

from ._executable import executable

_registered = False


def register() -> None:
    """Registers ``"stride"`` with Pyomo's ``SolverFactory`` (idempotent).

    Raises ``ImportError`` when Pyomo is not installed.
    """
    global _registered
    if _registered:
        return
    from pyomo.common import Executable
    from pyomo.opt import SolverFactory
    from pyomo.solvers.plugins.solvers.ASL import ASL

    class StrideSolver(ASL):
        """stride (interior-point or SQP, IPOPT's options) through the AMPL interface."""

        def __init__(self, **kwds):
            kwds.setdefault("type", "stride")
            super().__init__(**kwds)
            self.options.solver = "stride"

        def _default_executable(self):
            try:
                return executable()
            except FileNotFoundError:
                return None

    SolverFactory.register(
        "stride",
        doc="stride: gradient-exact interior-point and SQP solver (AMPL interface)",
    )(StrideSolver)
    try:
        if not Executable("stride"):
            Executable("stride").set_path(executable())
    except FileNotFoundError:
        pass
    _registered = True


class _AfterPyomoEnviron(importlib.abc.MetaPathFinder):
    """Registers stride once ``pyomo.environ`` has finished importing."""

    def find_spec(self, name, path=None, target=None):
        if name != "pyomo.environ":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        loader = spec.loader
        run = loader.exec_module

        def exec_module(module):
            run(module)
            try:
                register()
            except Exception:  # never break the user's Pyomo import
                pass

        loader.exec_module = exec_module
        return spec


def _install_hook() -> None:
    """Registers now if Pyomo is loaded, else once it is (nothing when it is absent)."""
    if "pyomo.environ" in sys.modules:
        try:
            register()
        except Exception:
            pass
        return
    if importlib.util.find_spec("pyomo") is None:
        return
    if not any(isinstance(f, _AfterPyomoEnviron) for f in sys.meta_path):
        sys.meta_path.insert(0, _AfterPyomoEnviron())


__all__ = ["register", "executable"]
