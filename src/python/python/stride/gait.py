"""The paper's walking study from Python: one step optimised by multi-start
(:func:`solve`, ``stride solve``), design sweeps (:func:`sweep`, ``stride sweep``), and the
link ratio that minimises the optimal cost (:func:`design`, ``stride design``).

The defaults are the paper's headline case: serial leg, r = 2, V = 0.7, D = 0.5, TCOT, N = 40,
L_min = 0.8, multiple shooting, 4 starts, the IPM with the gait's settings (adaptive barrier).
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping

from . import _native
from ._options import pairs


@dataclass
class GaitSolution:
    """A solved step: the fields of ``stride solve --json`` and the trajectories as NumPy
    arrays (non-dimensional, as in the paper)."""

    cost: float
    """The optimal cost of transport (the same bits as ``stride solve --json``'s ``cost``)."""
    status: str
    """Solver status of the best start."""
    iterations: int
    """Iterations of the best start."""
    times: Any
    """Node times 0 … T = D/V, shape (N + 1,)."""
    states: Any
    """Node states (X, Y, Ẋ, Ẏ), shape (N + 1, 4)."""
    forces: Any
    """Leg force F at the nodes (body weights), shape (N + 1,)."""
    torques: Any
    """Joint torques Γ₁, Γ₂ sampled in time, shape (2, K), at ``profile["time"]``."""
    profile: dict = field(default_factory=dict)
    """The step sampled inside every interval: ``time``, ``x``, ``y``, ``force``, ``length``,
    ``leg_power``, ``torques`` (2, K), ``joint_power`` (2, K), as arrays."""
    result: dict = field(default_factory=dict)
    """Every field of ``stride solve --json`` (leg, ratio, speed, step, cost_kind, nodes, lmin,
    peak_torque, max_violation, starts, starts_agreed, best_start, x with names, ...)."""
    report: dict = field(default_factory=dict)
    """The best start's ``SolveReport``."""
    sensitivity: dict = field(default_factory=dict)
    """dJ*/dp of the optimal cost for the parameters asked for (``ratio``: dJ*/dr, ``speed``:
    dJ*/dV, ``step``: dJ*/dD), exact, by the parametric sensitivity of the optimum; empty unless
    asked for."""

    @property
    def success(self) -> bool:
        """Whether the best start is optimal or acceptable."""
        return self.status in ("optimal", "acceptable")

    def __repr__(self) -> str:
        r = self.result
        return (
            f"GaitSolution({r.get('leg')} r={r.get('ratio')} V={r.get('speed')} "
            f"D={r.get('step')} {r.get('cost_kind')} N={r.get('nodes')}: cost={self.cost!r}, "
            f"status={self.status!r}, starts_agreed={r.get('starts_agreed')}/{r.get('starts')})"
        )


def solve(
    leg: str = "serial",
    ratio: float = 2.0,
    speed: float = 0.7,
    step: float = 0.5,
    cost: str = "tcot",
    nodes: int = 40,
    starts: int = 4,
    lmin: float = 0.8,
    transcription: str = "multiple",
    method: str = "ipm",
    options: Mapping[str, Any] | None = None,
    samples: int = 8,
    verbose: bool = False,
    sensitivity: Iterable[str] | str = (),
) -> GaitSolution:
    """Optimises one walking step as ``stride solve`` does and returns the best of ``starts``
    starts with its trajectories.

    ``leg``: ``serial``, ``parallel``, ``parallel-as-printed`` or ``symmetric``; ``cost``:
    ``tcot``, ``mcot`` or ``mcot-leg``; ``transcription``: ``multiple`` or ``single``;
    ``method``: ``ipm`` or ``sqp``; ``options``: solver options by IPOPT's name on top of the
    gait's settings (as ``stride solve --option``); ``samples``: profile points per interval;
    ``verbose``: print the solver log of every start; ``sensitivity``: any of ``"ratio"``,
    ``"speed"`` and ``"step"``, the derivatives of the optimal cost returned in ``sensitivity`` (as ``stride
    solve --sensitivity``). The GIL is released during the solve and
    Ctrl-C stops it (``KeyboardInterrupt``). Bad arguments raise :class:`stride.OptionError`
    or :class:`stride.ModelError` naming the argument.
    """
    import numpy as np

    text = _native.gait_solve(
        *_problem(
            leg, ratio, speed, step, cost, nodes, lmin, transcription, starts, method, options,
            verbose,
        ),
        int(samples),
        ",".join(str(p) for p in _values(sensitivity)) if sensitivity else "",
    )
    s = json.loads(text)
    profile = {
        k: np.asarray(v, dtype=float) for k, v in s["profile"].items()
    }
    r = s["result"]
    return GaitSolution(
        cost=r["cost"],
        status=r["status"],
        iterations=r["iterations"],
        times=np.asarray(s["times"], dtype=float),
        states=np.asarray(s["states"], dtype=float).reshape(-1, 4),
        forces=np.asarray(s["forces"], dtype=float),
        torques=profile["torques"],
        profile=profile,
        result=r,
        report=s["report"],
        sensitivity=s.get("sensitivity", {}),
    )


@dataclass
class GaitDesign:
    """The link ratio r* that minimises the optimal cost J*(r) of a leg kind and cost: the
    fields of ``stride design --json``."""

    ratio: float
    """r*."""
    cost: float
    """J*(r*)."""
    dcost_dratio: float
    """dJ*/dr at r*: zero to the tolerance inside the interval, pointing out at an end."""
    d2cost_dratio2: float | None
    """d²J*/dr² at r*; ``None`` where the full sensitivity is refused (a weakly active bound,
    dependent active gradients)."""
    boundary: str | None
    """``"lower"`` or ``"upper"`` if r* is an end of the interval, else ``None``."""
    limit: str | None
    """Why the search could not go further, if r* lies against a ratio whose optimum could not
    be solved or differentiated."""
    interval: tuple
    """The interval of r searched."""
    solves: int
    """Inner solves: one per evaluation, and the multi-start checks for a lower branch of
    optima at r*."""
    seconds: float
    """Wall time of the search."""
    history: list = field(default_factory=list)
    """Every evaluation in order: ``ratio``, ``cost``, ``dcost_dratio``, ``d2cost_dratio2``,
    ``iterations``."""
    result: dict = field(default_factory=dict)
    """The step's optimum at r*: the fields of ``stride solve --json``."""

    def __repr__(self) -> str:
        r = self.result
        where = f", on the {self.boundary} end" if self.boundary else ""
        return (
            f"GaitDesign({r.get('leg')} {r.get('cost_kind')} V={r.get('speed')}: "
            f"ratio={self.ratio!r}{where}, cost={self.cost!r}, solves={self.solves})"
        )


def design(
    leg: str = "serial",
    cost: str = "tcot",
    speed: float = 0.7,
    step: float = 0.5,
    ratio: float = 2.0,
    ratio_min: float | None = None,
    ratio_max: float | None = None,
    tolerance: float = 1e-6,
    nodes: int = 40,
    starts: int = 4,
    lmin: float = 0.8,
    transcription: str = "multiple",
    method: str = "ipm",
    options: Mapping[str, Any] | None = None,
    verbose: bool = False,
) -> GaitDesign:
    """Finds the ratio r* that minimises the optimal cost J*(r) over ``[ratio_min,
    ratio_max]`` as ``stride design`` does: safeguarded Newton on dJ*/dr with the exact
    d²J*/dr² of the parametric sensitivity, starting at ``ratio``, each solve warm-started
    from the last, and r* checked by a multi-start solve (a lower optimum there continues the
    search on its branch). The interval defaults to the ratios whose leg folds to ``lmin``, 2 % inside;
    an optimum on an end is reported with ``boundary``. The other arguments are those of
    :func:`solve`. The GIL is released during the search and Ctrl-C stops it
    (``KeyboardInterrupt``); bad arguments raise :class:`stride.OptionError` naming them.
    """
    text = _native.gait_design(
        *_problem(
            leg, ratio, speed, step, cost, nodes, lmin, transcription, starts, method, options,
            verbose,
        ),
        None if ratio_min is None else float(ratio_min),
        None if ratio_max is None else float(ratio_max),
        float(tolerance),
    )
    d = json.loads(text)
    return GaitDesign(
        ratio=d["ratio"],
        cost=d["cost"],
        dcost_dratio=d["dcost_dratio"],
        d2cost_dratio2=d["d2cost_dratio2"],
        boundary=d["boundary"],
        limit=d["limit"],
        interval=tuple(d["interval"]),
        solves=d["solves"],
        seconds=d["seconds"],
        history=d["history"],
        result=d["result"],
    )


def _problem(
    leg, ratio, speed, step, cost, nodes, lmin, transcription, starts, method, options, verbose
) -> tuple:
    """The leading arguments of the native gait calls, which describe the step problem and its
    solver, converted to the types the extension takes."""
    return (
        str(leg),
        float(ratio),
        float(speed),
        float(step),
        str(cost),
        int(nodes),
        float(lmin),
        str(transcription),
        int(starts),
        str(method),
        pairs(options),
        5 if verbose else 0,
    )


def _values(v) -> list:
    if isinstance(v, (str, bytes)) or not isinstance(v, Iterable):
        return [v]
    return list(v)


def sweep(
    legs: Iterable[str] | str = ("serial",),
    ratios: Iterable[float] | float = (2.0,),
    speeds: Iterable[float] | float = (0.7,),
    steps: Iterable[float] | float = (0.5,),
    costs: Iterable[str] | str = ("tcot",),
    **kwargs: Any,
) -> list[GaitSolution]:
    """Solves every combination of ``legs`` × ``ratios`` × ``speeds`` × ``steps`` × ``costs``
    (each a value or a list; a case listed twice is solved once), in that order, with the
    remaining keyword arguments of :func:`solve`; returns the solutions in case order.

    A case that cannot be solved (e.g. an invalid ratio) raises, naming the case. For
    resumable, sharded studies into JSON lines, use the ``stride sweep`` command.
    """
    seen = set()
    out = []
    for leg, ratio, speed, step, cost in itertools.product(
        _values(legs), _values(ratios), _values(speeds), _values(steps), _values(costs)
    ):
        case = (leg, float(ratio), float(speed), float(step), cost)
        if case in seen:
            continue
        seen.add(case)
        try:
            out.append(solve(leg=leg, ratio=ratio, speed=speed, step=step, cost=cost, **kwargs))
        except Exception as e:
            note = f"(case leg={leg}, ratio={ratio}, speed={speed}, step={step}, cost={cost})"
            if hasattr(e, "add_note"):
                e.add_note(note)
                raise
            raise type(e)(f"{e} {note}") from e
    return out


__all__ = ["GaitDesign", "GaitSolution", "design", "solve", "sweep"]
