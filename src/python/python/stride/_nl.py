"""``stride.solve_nl``: an AMPL ``.nl`` file solved in-process."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any

from . import _native
from ._options import pairs


@dataclass
class NlResult:
    """The outcome of :func:`solve_nl`.

    The values are those of the ``.sol`` file ``stride stub -AMPL`` writes for the same file
    and options: ``duals`` in AMPL's sign convention (what Pyomo's ``dual`` suffix holds),
    ``z_lower``/``z_upper`` as the ``ipopt_zL_out``/``ipopt_zU_out`` suffixes, ``objective`` in
    the model's sense (a maximisation reports its maximum).
    """

    status: str
    """stride's status: ``optimal``, ``acceptable``, ``max_iterations``, ``infeasible``, ..."""
    success: bool
    """Whether the status is optimal or acceptable."""
    message: str
    """The status as AMPL's ``solve_message`` says it."""
    solve_result_num: int
    """IPOPT's AMPL ``solve_result_num`` for the status."""
    objective: float
    """The objective at ``x``, in the model's sense."""
    iterations: int
    """Iterations (restoration included)."""
    x: Any
    """The variables (NumPy array, in the ``.nl`` file's order)."""
    constraints: Any
    """The constraint bodies g(x) (NumPy array)."""
    duals: Any
    """Constraint multipliers, AMPL's/Pyomo's sign convention (NumPy array)."""
    z_lower: Any
    """Multipliers of the lower variable bounds (as ``ipopt_zL_out``)."""
    z_upper: Any
    """Multipliers of the upper variable bounds (as ``ipopt_zU_out``)."""
    variable_names: list = field(default_factory=list)
    """Names from the ``.col`` file next to the ``.nl`` file (empty without it)."""
    constraint_names: list = field(default_factory=list)
    """Names from the ``.row`` file."""
    report: dict = field(default_factory=dict)
    """stride's ``SolveReport``: iterations, final errors, evaluation counts, timings, ..."""

    def __repr__(self) -> str:
        return (
            f"NlResult(status={self.status!r}, objective={self.objective!r}, "
            f"iterations={self.iterations}, n={len(self.x)}, m={len(self.duals)})"
        )


def _array(values):
    import numpy as np

    return np.asarray(values, dtype=float)


def solve_nl(path: str | os.PathLike, **options: Any) -> NlResult:
    """Solves an AMPL ``.nl`` file (text or binary, as AMPL, Pyomo or JuMP write it) in this
    process, with the GIL released; Ctrl-C stops the solve at the next iteration and raises
    ``KeyboardInterrupt``.

    ``path`` is the ``.nl`` file or its stub. ``options`` are solver options by IPOPT's names
    (``max_iter=100``, ``tol=1e-10``, ``mu_strategy="adaptive"``, ``algorithm="sqp"``,
    ``print_level=0`` for no log; the log goes to ``sys.stdout``). Raises
    :class:`stride.OptionError` naming a bad option, :class:`stride.ModelError` naming the file
    and line of a malformed ``.nl``.
    """
    summary, (x, g, duals, zl, zu) = _native.solve_nl(os.fspath(path), pairs(options))
    s = json.loads(summary)
    return NlResult(
        status=s["status"],
        success=s["success"],
        message=s["message"],
        solve_result_num=s["solve_result_num"],
        objective=float("nan") if s["objective"] is None else s["objective"],
        iterations=s["iterations"],
        x=_array(x),
        constraints=_array(g),
        duals=_array(duals),
        z_lower=_array(zl),
        z_upper=_array(zu),
        variable_names=s["variable_names"],
        constraint_names=s["constraint_names"],
        report=s["report"],
    )
