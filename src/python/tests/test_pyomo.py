"""Pyomo end to end through ``SolverFactory("stride")``, with no executable path."""

from __future__ import annotations

import pytest

pe = pytest.importorskip("pyomo.environ")

import stride  # noqa: E402  (registers the solver)


def hs071():
    """HS071 (Hock & Schittkowski 1981): f* = 17.0140173 at (1, 4.743, 3.821, 1.379)."""
    m = pe.ConcreteModel()
    m.x = pe.Var(range(4), bounds=(1, 5), initialize={0: 1, 1: 5, 2: 5, 3: 1})
    m.f = pe.Objective(expr=m.x[0] * m.x[3] * (m.x[0] + m.x[1] + m.x[2]) + m.x[2])
    m.product = pe.Constraint(expr=m.x[0] * m.x[1] * m.x[2] * m.x[3] >= 25)
    m.sphere = pe.Constraint(expr=sum(m.x[i] ** 2 for i in range(4)) == 40)
    m.dual = pe.Suffix(direction=pe.Suffix.IMPORT)
    m.ipopt_zL_out = pe.Suffix(direction=pe.Suffix.IMPORT)
    return m


def test_solver_factory_finds_stride_without_a_path():
    opt = pe.SolverFactory("stride")
    assert opt.available(exception_flag=False)
    assert opt.executable() == stride.executable()
    assert opt.version() is not None


def test_hs071_published_optimum():
    m = hs071()
    res = pe.SolverFactory("stride").solve(m)
    assert res.solver.termination_condition == pe.TerminationCondition.optimal
    assert pe.value(m.f) == pytest.approx(17.0140173, abs=1e-7)
    for i, ref in enumerate([1.0, 4.74299963, 3.82114998, 1.37940829]):
        assert m.x[i].value == pytest.approx(ref, abs=1e-7)


def test_multiplier_signs_as_pyomo_dual_suffix_expects():
    m = hs071()
    pe.SolverFactory("stride").solve(m)
    # Minimisation: an active >= row has a non-negative dual, the equality's sign is IPOPT's.
    assert m.dual[m.product] == pytest.approx(0.55229366, abs=1e-7)
    assert m.dual[m.sphere] == pytest.approx(-0.16146856, abs=1e-7)
    assert m.ipopt_zL_out[m.x[0]] == pytest.approx(1.08787121, abs=1e-6)
    # Maximising -f flips every dual, as with IPOPT's driver.
    m2 = hs071()
    m2.f.deactivate()
    m2.g = pe.Objective(expr=-m2.f.expr, sense=pe.maximize)
    pe.SolverFactory("stride").solve(m2)
    assert m2.dual[m2.product] == pytest.approx(-0.55229366, abs=1e-7)
    assert m2.dual[m2.sphere] == pytest.approx(0.16146856, abs=1e-7)


def test_options_reach_the_solver():
    m = hs071()
    opt = pe.SolverFactory("stride")
    opt.options["max_iter"] = 1
    res = opt.solve(m, load_solutions=False)
    assert res.solver.termination_condition == pe.TerminationCondition.maxIterations
    opt = pe.SolverFactory("stride", options={"algorithm": "sqp"})
    m = hs071()
    assert opt.solve(m).solver.termination_condition == pe.TerminationCondition.optimal
    assert pe.value(m.f) == pytest.approx(17.0140173, abs=1e-6)


def test_asl_stride_keeps_working():
    m = hs071()
    res = pe.SolverFactory("asl:stride").solve(m)
    assert res.solver.termination_condition == pe.TerminationCondition.optimal
    assert pe.value(m.f) == pytest.approx(17.0140173, abs=1e-7)


def test_solve_nl_agrees_with_pyomo(tmp_path):
    m = hs071()
    path = tmp_path / "hs071.nl"
    m.write(str(path), io_options={"symbolic_solver_labels": True})
    r = stride.solve_nl(path, print_level=0)
    pe.SolverFactory("stride").solve(m)
    assert r.objective == pytest.approx(pe.value(m.f), rel=1e-14)
    duals = dict(zip(r.constraint_names, r.duals))
    assert duals["product"] == pytest.approx(m.dual[m.product], rel=1e-12)


def test_sensitivity_toolbox_runs_with_stride_as_ipopt_sens(monkeypatch):
    """Pyomo's sensitivity_calculation(method='sipopt') finds the wheel's ``ipopt_sens``
    (installed beside ``stride``) and reads back its first-order estimate of the solution at
    the perturbed parameter: HS071 with its product bound 25 -> 25.2, within 10 % of the way
    the solution moves (the error is second order in the perturbation)."""
    import os
    import shutil
    import sys
    from pathlib import Path

    from pyomo.contrib.sensitivity_toolbox.sens import sensitivity_calculation

    bin_dir = Path(sys.executable).parent
    assert (bin_dir / "ipopt_sens").exists(), "ipopt_sens is installed beside stride"
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    assert shutil.which("ipopt_sens") is not None

    def model(p):
        m = hs071()
        m.p = pe.Param(initialize=p, mutable=True)
        m.product.deactivate()
        m.bound = pe.Constraint(expr=m.x[0] * m.x[1] * m.x[2] * m.x[3] >= m.p)
        return m

    m = model(25.0)
    estimated = sensitivity_calculation("sipopt", m, [m.p], [25.2])
    exact = model(25.2)
    res = pe.SolverFactory("stride").solve(exact)
    assert res.solver.termination_condition == pe.TerminationCondition.optimal
    for i in range(4):
        est = pe.value(estimated.sens_sol_state_1[estimated.x[i]])
        moved = abs(pe.value(estimated.x[i]) - exact.x[i].value)
        assert abs(est - exact.x[i].value) <= 0.1 * max(moved, 1e-6), (i, est, exact.x[i].value)
