"""stride.minimize beside scipy.optimize.minimize(method="trust-constr") on the Rosenbrock
function and on HS071 written in NumPy: the optimum, iterations, function calls and time.

    python src/python/examples/compare_scipy.py
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import minimize as scipy_minimize
from scipy.optimize import rosen, rosen_der, rosen_hess

import stride


def hs071():
    f = lambda x: x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]  # noqa: E731

    def grad(x):
        return np.array([
            x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1, x[0] * (x[0] + x[1] + x[2])
        ])

    cons = [
        {"type": "ineq", "fun": lambda x: np.prod(x) - 25.0,
         "jac": lambda x: np.array([np.prod(x) / v for v in x])},
        {"type": "eq", "fun": lambda x: np.sum(x**2) - 40.0, "jac": lambda x: 2 * x},
    ]
    return dict(fun=f, x0=[1.0, 5.0, 5.0, 1.0], jac=grad, bounds=[(1, 5)] * 4, constraints=cons)


PROBLEMS = {
    "rosenbrock n=2 (exact Hessian)": dict(fun=rosen, x0=[-1.2, 1.0], jac=rosen_der, hess=rosen_hess),
    "rosenbrock n=10 (quasi-Newton)": dict(fun=rosen, x0=np.tile([-1.2, 1.0], 5), jac=rosen_der),
    "hs071 (quasi-Newton)": hs071(),
}


def timed(run, repeat=5):
    best, res = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        res = run()
        best = min(best, time.perf_counter() - t)
    return res, best


def main():
    print(f"{'problem':32} {'solver':22} {'f*':>14} {'|x-x_ref|':>10} {'iter':>5} {'nfev':>5} {'ms':>8}")
    for name, p in PROBLEMS.items():
        rows = []
        for label, run in [
            ("stride ipm", lambda: stride.minimize(**p)),
            ("stride sqp", lambda: stride.minimize(method="sqp", **p)),
            ("scipy trust-constr", lambda: scipy_minimize(method="trust-constr", **p,
                                                          options={"gtol": 1e-8, "xtol": 1e-12, "maxiter": 5000})),
        ]:
            res, seconds = timed(run)
            rows.append((label, res, seconds))
        ref = rows[0][1].x
        for label, res, seconds in rows:
            dx = float(np.max(np.abs(res.x - ref)))
            print(f"{name:32} {label:22} {res.fun:14.9f} {dx:10.1e} {res.nit:5d} {res.nfev:5d} {1e3 * seconds:8.2f}")


if __name__ == "__main__":
    main()
