"""Type stubs of the extension module ``stride._native`` (the Rust side of the package).

The public API is in the pure-Python modules (``stride``, ``stride.gait``), which call these
functions; results cross as JSON text next to lists of floats.
"""

from typing import Callable, Optional, Sequence, Tuple

__version__: str

_Arrays = Tuple[list[float], list[float], list[float], list[float], list[float]]

def run_cli(argv: Sequence[str]) -> int:
    """Runs stride's command line ``argv`` (program name first) in this process and returns
    its exit status (installs the command's own Ctrl-C handler)."""

def solve_nl(path: str, options: Sequence[Tuple[str, str]]) -> Tuple[str, _Arrays]:
    """Solves an ``.nl`` file; returns the summary (JSON) and x, g(x), duals, z_L, z_U in
    the ``.sol`` file's signs."""

def minimize(
    x0: Sequence[float],
    xl: Sequence[float],
    xu: Sequence[float],
    cl: Sequence[float],
    cu: Sequence[float],
    fun: Callable[[list[float]], float],
    grad: Optional[Callable[[list[float]], Sequence[float]]],
    cons: Optional[Callable[[list[float]], Sequence[float]]],
    jac: Optional[Callable[[list[float]], Sequence[float]]],
    hess: Optional[Callable[[list[float], float, list[float]], Sequence[float]]],
    fd: str,
    method: str,
    options: Sequence[Tuple[str, str]],
    print_level: int,
    callback: Optional[Callable[[list[float], float], bool]],
) -> Tuple[str, _Arrays]:
    """Solves min f s.t. cl <= g(x) <= cu, xl <= x <= xu with Python callables (dense
    derivatives, row-major); returns the summary (JSON) and x, g(x), λ, z_L, z_U."""

def gait_solve(
    leg: str,
    ratio: float,
    speed: float,
    step: float,
    cost: str,
    nodes: int,
    lmin: float,
    transcription: str,
    starts: int,
    method: str,
    options: Sequence[Tuple[str, str]],
    print_level: int,
    samples: int,
    sensitivity: str,
) -> str:
    """One gait solve: the result, node trajectory and sampled profile as JSON, with the
    sensitivities of a comma-separated list of step parameters (empty: none)."""

def gait_design(
    leg: str,
    ratio: float,
    speed: float,
    step: float,
    cost: str,
    nodes: int,
    lmin: float,
    transcription: str,
    starts: int,
    method: str,
    options: Sequence[Tuple[str, str]],
    print_level: int,
    ratio_min: Optional[float],
    ratio_max: Optional[float],
    tolerance: float,
) -> str:
    """The ratio r* minimising the optimal cost (``stride design --json``'s fields, the
    optimum at r* under ``result``) as JSON."""

def paper(
    out: str,
    quick: bool,
    speeds: Optional[Sequence[float]],
    nodes: Optional[int],
    starts: Optional[int],
    transcription: Optional[str],
    threads: Optional[int],
    method: Optional[str],
    command: str,
) -> str:
    """The paper's study into ``out``; the cases, time, solves and files as JSON."""

def bench(
    suite: str,
    variants: Sequence[str],
    only: Optional[Sequence[str]],
    repeat: int,
    time_limit: float,
    threads: Optional[int],
) -> str:
    """The benchmark's run records as a JSON list."""

def gradcheck(
    model: str,
    n: int,
    scheme: str,
    step: Optional[float],
    tol: float,
    at_start: bool,
    radius: float,
    seed: int,
    second_order: bool,
    sweep: bool,
) -> str:
    """The derivative check report as JSON."""
