"""``stride.minimize`` with scipy's interface: Rosenbrock, HS071 in NumPy, bounds,
constraints of every kind, finite differences, quasi-Newton, errors."""

from __future__ import annotations

import numpy as np
import pytest

import stride


def rosen(x):
    return float(np.sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1 - x[:-1]) ** 2))


def rosen_der(x):
    g = np.zeros_like(x)
    g[:-1] = -400 * x[:-1] * (x[1:] - x[:-1] ** 2) - 2 * (1 - x[:-1])
    g[1:] += 200 * (x[1:] - x[:-1] ** 2)
    return g


def rosen_hess(x):
    n = x.size
    H = np.zeros((n, n))
    for i in range(n - 1):
        H[i, i] += 1200 * x[i] ** 2 - 400 * x[i + 1] + 2
        H[i, i + 1] -= 400 * x[i]
        H[i + 1, i] -= 400 * x[i]
        H[i + 1, i + 1] += 200
    return H


@pytest.mark.parametrize("method", ["ipm", "sqp"])
@pytest.mark.parametrize(
    "jac, hess",
    [(rosen_der, rosen_hess), (rosen_der, None), (None, None), ("3-point", None)],
)
def test_rosenbrock_minimum_is_all_ones(method, jac, hess):
    x0 = np.array([-1.2, 1.0, -1.2, 1.0])
    res = stride.minimize(rosen, x0, method=method, jac=jac, hess=hess)
    if jac is None:
        # Forward differences (error ~1e-8 in the gradient) limit the accuracy of x: the
        # solve may end on a step too small to change it, next to the minimum.
        assert res.success or res.status == "tiny_step", res.message
        np.testing.assert_allclose(res.x, np.ones(4), atol=1e-4)
    else:
        assert res.success, res.message
        np.testing.assert_allclose(res.x, np.ones(4), atol=1e-6)
    assert res.fun == pytest.approx(0.0, abs=1e-8)
    assert res.nit > 0 and res.nfev > 0
    assert res.hessian_approximation == ("exact" if hess else ("bfgs" if method == "sqp" else "limited-memory"))


def test_jac_true_returns_value_and_gradient():
    res = stride.minimize(lambda x: (rosen(x), rosen_der(x)), [-1.2, 1.0], jac=True, hess=rosen_hess)
    assert res.success
    np.testing.assert_allclose(res.x, [1.0, 1.0], atol=1e-8)


def test_args_are_passed():
    f = lambda x, a, b: (x[0] - a) ** 2 + (x[1] - b) ** 2  # noqa: E731
    res = stride.minimize(f, [0.0, 0.0], args=(3.0, -1.0))
    np.testing.assert_allclose(res.x, [3.0, -1.0], atol=1e-6)


def hs071_problem():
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
    return f, grad, cons


@pytest.mark.parametrize("method", ["ipm", "sqp"])
def test_hs071_in_numpy_reaches_the_published_optimum(method):
    f, grad, cons = hs071_problem()
    res = stride.minimize(f, [1.0, 5.0, 5.0, 1.0], method=method, jac=grad,
                          bounds=[(1, 5)] * 4, constraints=cons)
    assert res.success, res.message
    assert res.fun == pytest.approx(17.0140173, abs=1e-6)
    np.testing.assert_allclose(res.x, [1.0, 4.74299963, 3.82114998, 1.37940829], atol=1e-5)
    assert res.constr_violation < 1e-7
    # stride's (IPOPT's) signs: ∇f + Jᵀλ − z_L + z_U = 0 at the solution.
    x = res.x
    J = np.vstack([cons[0]["jac"](x), cons[1]["jac"](x)])
    stationarity = grad(x) + J.T @ res.mult_g - res.mult_x_L + res.mult_x_U
    assert np.max(np.abs(stationarity)) < 1e-5
    assert res.mult_x_L[0] > 0.5  # x0 sits at its lower bound


def test_hs071_with_finite_differences_and_scipy_constraint_objects():
    opt = pytest.importorskip("scipy.optimize")
    f, _, _ = hs071_problem()
    nonlinear = opt.NonlinearConstraint(lambda x: [np.prod(x), np.sum(x**2)], [25.0, 40.0], [np.inf, 40.0])
    res = stride.minimize(f, [1.0, 5.0, 5.0, 1.0], jac="3-point",
                          bounds=opt.Bounds([1] * 4, [5] * 4), constraints=[nonlinear])
    assert res.success, res.message
    assert res.fun == pytest.approx(17.0140173, abs=1e-5)


def test_same_optimum_as_scipy_trust_constr():
    opt = pytest.importorskip("scipy.optimize")
    f, grad, cons = hs071_problem()
    x0 = [1.0, 5.0, 5.0, 1.0]
    ours = stride.minimize(f, x0, jac=grad, bounds=[(1, 5)] * 4, constraints=cons)
    theirs = opt.minimize(f, x0, jac=grad, bounds=[(1, 5)] * 4, constraints=cons,
                          method="trust-constr", options={"gtol": 1e-10, "xtol": 1e-12, "maxiter": 5000})
    np.testing.assert_allclose(ours.x, theirs.x, atol=1e-4)
    assert ours.fun == pytest.approx(theirs.fun, abs=1e-5)
    r = opt.minimize(rosen, [-1.2, 1.0], jac=rosen_der, hess=rosen_hess, method="trust-constr")
    o = stride.minimize(rosen, [-1.2, 1.0], jac=rosen_der, hess=rosen_hess)
    np.testing.assert_allclose(o.x, r.x, atol=1e-5)


def test_exact_lagrangian_hessian_with_linear_and_nonlinear_constraints():
    opt = pytest.importorskip("scipy.optimize")
    # min x² + y² s.t. x + y = 1 (linear) and x·y ≥ 0.1 (nonlinear, Hessian [[0,1],[1,0]]·v).
    lin = opt.LinearConstraint([[1.0, 1.0]], 1.0, 1.0)
    non = opt.NonlinearConstraint(lambda x: x[0] * x[1], 0.1, np.inf,
                                  jac=lambda x: [[x[1], x[0]]],
                                  hess=lambda x, v: v[0] * np.array([[0.0, 1.0], [1.0, 0.0]]))
    res = stride.minimize(lambda x: x @ x, [0.9, 0.1], jac=lambda x: 2 * x,
                          hess=lambda x: 2 * np.eye(2), constraints=[lin, non])
    assert res.success and res.hessian_approximation == "exact"
    np.testing.assert_allclose(res.x, [0.5, 0.5], atol=1e-7)


def test_bounds_hold_the_minimiser():
    res = stride.minimize(lambda x: (x[0] - 3) ** 2 + (x[1] + 1) ** 2, [0.0, 0.0],
                          bounds=[(None, 2.0), (0.0, None)])
    np.testing.assert_allclose(res.x, [2.0, 0.0], atol=1e-6)
    assert res.mult_x_U[0] == pytest.approx(2.0, abs=1e-5)  # ∂f/∂x0 = -2 at x0 = 2
    assert res.mult_x_L[1] == pytest.approx(2.0, abs=1e-5)


def test_callback_sees_iterates_and_can_stop():
    seen = []

    def watch(intermediate_result):
        seen.append(intermediate_result.fun)
        return len(seen) >= 3

    res = stride.minimize(rosen, [-1.2, 1.0], jac=rosen_der, callback=watch)
    assert len(seen) == 3 and res.status == "user_stop" and not res.success
    assert seen[0] == pytest.approx(rosen(np.array([-1.2, 1.0])))
    xs = []

    def old_style(xk):
        xs.append(xk.copy())
        if len(xs) == 4:
            raise StopIteration

    res = stride.minimize(rosen, [-1.2, 1.0], jac=rosen_der, callback=old_style)
    assert len(xs) == 4 and isinstance(xs[0], np.ndarray) and res.status == "user_stop"


def test_objective_hessian_with_constraints_lacking_hessians_warns():
    f, grad, cons = hs071_problem()
    with pytest.warns(UserWarning, match="quasi-Newton"):
        res = stride.minimize(f, [1.0, 5.0, 5.0, 1.0], jac=grad, hess=lambda x: np.eye(4),
                              bounds=[(1, 5)] * 4, constraints=cons)
    assert res.success and res.hessian_approximation == "limited-memory"


def test_options_and_tol():
    res = stride.minimize(rosen, [-1.2, 1.0], jac=rosen_der, options={"maxiter": 3})
    assert res.status == "max_iterations" and res.nit == 3
    with pytest.raises(stride.OptionError, match="max_itr"):
        stride.minimize(rosen, [-1.2, 1.0], options={"max_itr": 3})
    with pytest.raises(stride.OptionError, match="tol"):
        stride.minimize(rosen, [-1.2, 1.0], tol=-1.0)


def test_exception_in_the_objective_propagates():
    class Boom(Exception):
        pass

    calls = []

    def f(x):
        calls.append(1)
        if len(calls) > 5:
            raise Boom("from the objective")
        return rosen(x)

    with pytest.raises(Boom, match="from the objective"):
        stride.minimize(f, [-1.2, 1.0], jac=rosen_der)


def test_gradient_of_the_wrong_size_raises_model_error():
    with pytest.raises(stride.ModelError, match="expected 2"):
        stride.minimize(rosen, [-1.2, 1.0], jac=lambda x: [1.0, 2.0, 3.0])


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="method"):
        stride.minimize(rosen, [0.0, 0.0], method="nelder-mead")
    with pytest.raises(ValueError, match="bounds"):
        stride.minimize(rosen, [0.0, 0.0], bounds=[(0, 1)])
    with pytest.raises(ValueError, match="type"):
        stride.minimize(rosen, [0.0, 0.0], constraints={"type": "less", "fun": lambda x: x[0]})
    with pytest.raises(stride.ModelError):
        stride.minimize(rosen, [0.0, 0.0], bounds=[(1, 0), (0, 1)])


def test_result_is_an_optimize_result():
    res = stride.minimize(rosen, [-1.2, 1.0], jac=rosen_der)
    assert isinstance(res, dict) and res["x"] is res.x
    assert {"x", "fun", "success", "status", "message", "nit", "report"} <= set(res)
