"""``stride.minimize``: ``scipy.optimize.minimize``'s interface on stride's IPM and SQP.

The user's functions are called from the solver (the GIL is taken for each call and released
between them); arguments follow scipy: ``jac`` a callable, ``True`` (``fun`` returns
``(f, g)``), ``"2-point"``/``None`` (forward differences) or ``"3-point"`` (central); ``hess``
a callable giving ∇²f, anything else a quasi-Newton Hessian (L-BFGS in the IPM, BFGS in the
SQP); ``bounds`` a sequence of ``(lo, hi)`` (``None`` for none) or ``scipy.optimize.Bounds``;
``constraints`` dicts (``{"type": "eq"|"ineq", "fun", "jac", "args"}``, ``ineq`` meaning
``fun(x) >= 0``), ``NonlinearConstraint`` or ``LinearConstraint`` objects.
"""

from __future__ import annotations

import inspect
import json
import warnings
from typing import TYPE_CHECKING, Any, Callable, Sequence

from . import _native
from ._options import pairs

if TYPE_CHECKING:
    from ._result import OptimizeResult

_SCIPY_NAMES = {"maxiter": "max_iter", "gtol": "tol", "maxtime": "max_wall_time"}


def _np():
    import numpy as np

    return np


class _Objective:
    """f, ∇f and ∇²f of the user's ``fun``/``jac``/``hess`` as list-in, float-out callables."""

    def __init__(self, fun, args, jac, hess, n):
        np = _np()
        self.np, self.fun, self.args, self.n = np, fun, tuple(args), n
        self.with_gradient = jac is True
        self._last = None
        if self.with_gradient:
            self.gradient = self._gradient_from_fun
        elif callable(jac):
            self._jac = jac
            self.gradient = self._gradient
        elif jac is None or jac in ("2-point", "3-point"):
            self.gradient = None
        else:
            raise ValueError(f"jac={jac!r}: give a callable, True, '2-point' or '3-point'")
        self.hess = hess if callable(hess) else None

    def _both(self, x):
        if self._last is None or self._last[0] != x:
            f, g = self.fun(self.np.asarray(x, dtype=float), *self.args)
            self._last = (list(x), float(f), self.np.asarray(g, dtype=float).ravel().tolist())
        return self._last

    def value(self, x):
        if self.with_gradient:
            return self._both(x)[1]
        return float(self.fun(self.np.asarray(x, dtype=float), *self.args))

    def _gradient_from_fun(self, x):
        return self._both(x)[2]

    def _gradient(self, x):
        return self.np.asarray(self._jac(self.np.asarray(x, dtype=float), *self.args), dtype=float).ravel().tolist()

    def hessian(self, x):
        h = self.hess(self.np.asarray(x, dtype=float), *self.args)
        if hasattr(h, "toarray"):
            h = h.toarray()
        return self.np.asarray(h, dtype=float).reshape(self.n, self.n)


class _Block:
    """One constraint as rows lb ≤ c(x) ≤ ub with optional Jacobian and Hessian."""

    def __init__(self, fun, jac, hess, lb, ub, linear=False):
        self.fun, self.jac, self.hess, self.lb, self.ub, self.linear = fun, jac, hess, lb, ub, linear


def _blocks(constraints, x0) -> list[_Block]:
    np = _np()
    if constraints is None:
        return []
    if isinstance(constraints, dict) or not isinstance(constraints, (list, tuple)):
        constraints = [constraints]
    blocks = []
    for k, c in enumerate(constraints):
        if isinstance(c, dict):
            kind = c.get("type")
            if kind not in ("eq", "ineq"):
                raise ValueError(f"constraints[{k}]: type must be 'eq' or 'ineq', not {kind!r}")
            if "fun" not in c:
                raise ValueError(f"constraints[{k}]: no 'fun'")
            args = tuple(c.get("args", ()))
            fun, jac = c["fun"], c.get("jac")

            def value(x, fun=fun, args=args):
                return np.atleast_1d(np.asarray(fun(x, *args), dtype=float))

            jacobian = None
            if callable(jac):

                def jacobian(x, jac=jac, args=args):
                    return np.atleast_2d(np.asarray(jac(x, *args), dtype=float))

            m = value(np.asarray(x0, dtype=float)).size
            lb = np.zeros(m)
            ub = np.zeros(m) if kind == "eq" else np.full(m, np.inf)
            blocks.append(_Block(value, jacobian, None, lb, ub))
        elif hasattr(c, "A") and hasattr(c, "lb"):  # LinearConstraint
            A = c.A.toarray() if hasattr(c.A, "toarray") else np.atleast_2d(np.asarray(c.A, dtype=float))
            m = A.shape[0]
            blocks.append(
                _Block(
                    lambda x, A=A: A @ x,
                    lambda x, A=A: A,
                    lambda x, v, n=A.shape[1]: np.zeros((n, n)),
                    np.broadcast_to(np.asarray(c.lb, dtype=float), (m,)).copy(),
                    np.broadcast_to(np.asarray(c.ub, dtype=float), (m,)).copy(),
                    linear=True,
                )
            )
        elif hasattr(c, "fun") and hasattr(c, "lb"):  # NonlinearConstraint
            fun = c.fun

            def value(x, fun=fun):
                return np.atleast_1d(np.asarray(fun(x), dtype=float))

            jacobian = None
            if callable(getattr(c, "jac", None)):

                def jacobian(x, jac=c.jac):
                    J = jac(x)
                    J = J.toarray() if hasattr(J, "toarray") else J
                    return np.atleast_2d(np.asarray(J, dtype=float))

            hess = None
            if callable(getattr(c, "hess", None)):

                def hess(x, v, h=c.hess):
                    H = h(x, v)
                    H = H.toarray() if hasattr(H, "toarray") else H
                    return np.asarray(H, dtype=float)

            m = value(np.asarray(x0, dtype=float)).size
            blocks.append(
                _Block(
                    value,
                    jacobian,
                    hess,
                    np.broadcast_to(np.asarray(c.lb, dtype=float), (m,)).copy(),
                    np.broadcast_to(np.asarray(c.ub, dtype=float), (m,)).copy(),
                )
            )
        else:
            raise ValueError(
                f"constraints[{k}]: expected a dict, a NonlinearConstraint or a LinearConstraint"
            )
    return blocks


def _bounds(bounds, n):
    np = _np()
    lo, hi = np.full(n, -np.inf), np.full(n, np.inf)
    if bounds is None:
        return lo, hi
    if hasattr(bounds, "lb") and hasattr(bounds, "ub"):  # scipy.optimize.Bounds
        lo = np.broadcast_to(np.asarray(bounds.lb, dtype=float), (n,)).copy()
        hi = np.broadcast_to(np.asarray(bounds.ub, dtype=float), (n,)).copy()
        return lo, hi
    bounds = list(bounds)
    if len(bounds) != n:
        raise ValueError(f"bounds: {len(bounds)} pairs for {n} variables")
    for i, pair in enumerate(bounds):
        a, b = pair
        lo[i] = -np.inf if a is None else float(a)
        hi[i] = np.inf if b is None else float(b)
    return lo, hi


def minimize(
    fun: Callable[..., Any],
    x0: Sequence[float],
    args: tuple = (),
    method: str = "ipm",
    jac: Any = None,
    hess: Any = None,
    hessp: Any = None,
    bounds: Any = None,
    constraints: Any = (),
    tol: float | None = None,
    callback: Callable[..., Any] | None = None,
    options: dict | None = None,
) -> "OptimizeResult":
    """Minimises ``fun(x, *args)`` with stride, with ``scipy.optimize.minimize``'s signature.

    ``method`` is ``"ipm"`` (the interior-point method, default) or ``"sqp"``. ``options``
    takes scipy's ``maxiter`` and ``disp`` and any stride option by IPOPT's name
    (``{"mu_strategy": "adaptive", "print_level": 5}``); ``tol`` is stride's ``tol``.
    ``callback`` is called at each iterate, as scipy calls it: with an ``OptimizeResult``
    holding ``x`` and ``fun`` when its one parameter is named ``intermediate_result``, else
    with ``x``; returning ``True`` or raising ``StopIteration`` stops the solve. ``hess`` is
    used when every constraint has a Hessian too (else a quasi-Newton one, with a warning).

    Returns an ``OptimizeResult`` with ``x``, ``fun``, ``success``, ``status`` (stride's
    status name), ``message``, ``nit``, ``nfev``, ``njev``, ``nhev``, ``constr`` (the stacked
    constraint values), ``constr_violation``, the multipliers ``mult_g``, ``mult_x_L``,
    ``mult_x_U`` (stride's and IPOPT's signs: ∇f + Jᵀλ − z_L + z_U = 0) and ``report``
    (stride's ``SolveReport``). The solve runs with the GIL released between calls of your
    functions; Ctrl-C stops it at the next iteration and raises ``KeyboardInterrupt``.
    """
    np = _np()
    from ._result import OptimizeResult

    if method is None:
        method = "ipm"
    method = str(method).lower()
    if method not in ("ipm", "sqp"):
        raise ValueError(f"method={method!r}: stride.minimize runs 'ipm' or 'sqp'")
    if hessp is not None:
        raise NotImplementedError("hessp is not supported: give hess, or none for quasi-Newton")
    x0 = np.atleast_1d(np.asarray(x0, dtype=float)).ravel()
    n = x0.size
    objective = _Objective(fun, args, jac, hess, n)
    blocks = _blocks(constraints, x0)
    xl, xu = _bounds(bounds, n)
    cl = np.concatenate([b.lb for b in blocks]) if blocks else np.zeros(0)
    cu = np.concatenate([b.ub for b in blocks]) if blocks else np.zeros(0)
    sizes = [b.lb.size for b in blocks]
    m = int(sum(sizes))

    cons = cjac = lag_hess = None
    if m:

        def cons(x):
            x = np.asarray(x, dtype=float)
            return np.concatenate([b.fun(x) for b in blocks]).tolist()

        if all(b.jac is not None for b in blocks):

            def cjac(x):
                x = np.asarray(x, dtype=float)
                return np.vstack([np.asarray(b.jac(x)).reshape(s, n) for b, s in zip(blocks, sizes)]).ravel().tolist()

    exact_hessian = objective.hess is not None and all(b.hess is not None for b in blocks)
    if objective.hess is not None and not exact_hessian:
        warnings.warn(
            "stride.minimize: hess is used only when every constraint has a Hessian "
            "(NonlinearConstraint(hess=...) or LinearConstraint); solving with a "
            "quasi-Newton Hessian",
            stacklevel=2,
        )
    if exact_hessian:

        def lag_hess(x, sigma, lam):
            x = np.asarray(x, dtype=float)
            H = sigma * objective.hessian(x)
            at = 0
            for b, s in zip(blocks, sizes):
                if not b.linear:
                    H = H + np.asarray(b.hess(x, np.asarray(lam[at : at + s]))).reshape(n, n)
                at += s
            return H.ravel().tolist()

    user = dict(options or {})
    disp = bool(user.pop("disp", False))
    scheme = "central" if jac == "3-point" else "forward"
    stride_options = []
    for k, v in user.items():
        stride_options.append((_SCIPY_NAMES.get(k, k), v))
    if tol is not None:
        stride_options.append(("tol", tol))
    print_level = 5 if disp else 0

    watcher = None
    if callback is not None:
        # As scipy: a callback whose one parameter is named `intermediate_result` gets an
        # OptimizeResult, any other gets x.
        try:
            params = list(inspect.signature(callback).parameters)
        except (TypeError, ValueError):
            params = []
        wants_result = params == ["intermediate_result"]

        def watcher(x, f):
            x = np.asarray(x, dtype=float)
            try:
                stop = callback(OptimizeResult(x=x, fun=f) if wants_result else x)
            except StopIteration:
                return True
            return bool(stop)

    summary, (x, g, lam, zl, zu) = _native.minimize(
        x0.tolist(),
        xl.tolist(),
        xu.tolist(),
        cl.tolist(),
        cu.tolist(),
        objective.value,
        objective.gradient,
        cons,
        cjac,
        lag_hess,
        scheme,
        method,
        pairs(stride_options),
        print_level,
        watcher,
    )
    s = json.loads(summary)
    g = np.asarray(g, dtype=float)
    violation = 0.0
    if m:
        violation = float(np.max(np.maximum(np.maximum(cl - g, g - cu), 0.0), initial=0.0))
    fval = s["objective"]
    return OptimizeResult(
        x=np.asarray(x, dtype=float),
        fun=float("nan") if fval is None else fval,
        success=s["success"],
        status=s["status"],
        message=s["report"].get("message") or s["status"].replace("_", " "),
        nit=s["iterations"],
        nfev=s["nfev"],
        njev=s["njev"],
        nhev=s["nhev"],
        constr=g,
        constr_violation=violation,
        mult_g=np.asarray(lam, dtype=float),
        mult_x_L=np.asarray(zl, dtype=float),
        mult_x_U=np.asarray(zu, dtype=float),
        hessian_approximation=s["hessian_approximation"],
        method=method,
        report=s["report"],
    )
