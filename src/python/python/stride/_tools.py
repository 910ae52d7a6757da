"""The study (:func:`paper`), the benchmark runner (:func:`bench`) and the derivative checker
(:func:`gradcheck`): the commands ``stride paper``, ``stride bench`` and ``stride gradcheck``
in-process, their results as Python objects."""

from __future__ import annotations

import json
import os
from typing import Any, Iterable, Sequence

from . import _native


def paper(
    out: str | os.PathLike = "paper",
    quick: bool = False,
    speeds: Sequence[float] | None = None,
    nodes: int | None = None,
    starts: int | None = None,
    transcription: str | None = None,
    threads: int | None = None,
    method: str | None = None,
) -> dict:
    """Recomputes the paper's study as ``stride paper`` does and writes its figures,
    ``results/`` and the report ``README.md`` into ``out``.

    ``quick`` is the coarse study CI runs (seconds); ``speeds``, ``nodes``, ``starts``,
    ``transcription`` (``multiple``/``single``), ``threads`` and ``method`` (``ipm``/``sqp``)
    override the study's. Returns ``{"cases": [...], "seconds", "solves", "files"}``, the cases
    being the content of ``results/results.json``. Ctrl-C stops every running solve, removes
    the folders the run created and raises ``KeyboardInterrupt``.
    """
    args = [f"out={os.fspath(out)}"] + (["quick"] if quick else [])
    text = _native.paper(
        os.fspath(out),
        bool(quick),
        None if speeds is None else [float(v) for v in speeds],
        nodes,
        starts,
        transcription,
        threads,
        method,
        f"stride.paper({', '.join(args)})",
    )
    return json.loads(text)


def bench(
    suite: str = "hs",
    variants: Iterable[str] | str = ("ipm", "sqp"),
    only: Iterable[str] | None = None,
    repeat: int = 1,
    time_limit: float = 60.0,
    threads: int | None = None,
) -> list[dict]:
    """Runs ``stride bench``'s benchmark: every problem of ``suite`` (``hs``, ``scalable``,
    ``cops``, ``cops-large``, ``gait``, ``nl:DIR``) with every variant (presets such as
    ``ipm``, ``ipm-lbfgs``, ``sqp``, ``sqp-bfgs``, or ``"name:key=value,..."`` with IPOPT's
    option names), each claimed success re-checked at the returned point.

    ``only`` restricts the suite to the named problems. Returns one dict per run (problem,
    variant, status, solved, iterations, evaluations, seconds, objective, check, ...), ready
    for ``pandas.DataFrame``; every field but the times is the same whatever ``threads``.
    """
    if isinstance(variants, str):
        variants = [v for v in variants.split(",") if v]
    text = _native.bench(
        str(suite),
        [str(v) for v in variants],
        None if only is None else [str(p) for p in only],
        int(repeat),
        float(time_limit),
        threads,
    )
    return json.loads(text)


def gradcheck(
    path_or_model: str | os.PathLike,
    n: int = 8,
    scheme: str = "central",
    step: float | None = None,
    tol: float = 1e-4,
    at_start: bool = False,
    radius: float = 0.1,
    seed: int = 42,
    second_order: bool = False,
    sweep: bool = True,
) -> dict:
    """Checks a problem's exact derivatives against finite differences of its own values, as
    ``stride gradcheck`` does: an ``.nl`` file, or a built-in model (``rosenbrock``,
    ``hs071``, ``brachistochrone``, ``minimal-surface``, ``elliptic-control``,
    ``torsion-3d``, ``hanging-chain``, ``ode-chain``, ``gait``, ``gait-single``) of size ``n``.

    The point is the start perturbed by ``radius`` (seeded by ``seed``), or the start itself
    with ``at_start``; ``scheme`` is ``central`` or ``forward``, ``step`` the relative FD step
    (the scheme's best by default), ``tol`` the relative error above which an entry is flagged;
    ``second_order`` also checks the Hessians, ``sweep`` runs the FD step sweep. Returns the
    report: ``entries`` worst first, ``flagged``, ``x``, the sweep, ...
    """
    text = _native.gradcheck(
        os.fspath(path_or_model),
        int(n),
        str(scheme),
        step,
        float(tol),
        bool(at_start),
        float(radius),
        int(seed),
        bool(second_order),
        bool(sweep),
    )
    return json.loads(text)
