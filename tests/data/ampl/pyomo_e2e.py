"""End to end with a real AMPL client: Pyomo solves models with stride as its AMPL solver.

    .venv/bin/python tests/data/ampl/pyomo_e2e.py target/release/stride

Checks the objective, the primal values and duals Pyomo reads back from the .sol file, the
termination condition Pyomo derives from solve_result_num, and that the stride_options
variable Pyomo sets reaches the solver (max_iter=1 gives the iteration-limit status, and the
solver echoes the variable in its log). Exits non-zero on the first failed check.
"""

import math
import os
import re
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from make_fixtures import (  # noqa: E402
    column, distillation, fixed_in_constraint, held_rosenbrock, hs035, hs071, hs071_with_bound,
    rosenbrock,
)

from pyomo.environ import SolverFactory, Suffix, TerminationCondition, value  # noqa: E402

EXE = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "target/release/stride")
checks = 0


def check(cond, what):
    global checks
    if not cond:
        print(f"FAILED: {what}")
        sys.exit(1)
    checks += 1


def solver():
    opt = SolverFactory("asl:stride", executable=EXE)
    check(opt.available(exception_flag=False), f"stride available at {EXE}")
    return opt


def main():
    # HS071: objective, solution and duals read back.
    m = hs071()
    m.dual = Suffix(direction=Suffix.IMPORT)
    res = solver().solve(m)
    check(res.solver.termination_condition == TerminationCondition.optimal, f"hs071 optimal: {res.solver}")
    check(abs(value(m.f) - 17.0140172891) < 1e-6, f"hs071 f = {value(m.f)}")
    for i, r in enumerate([1.0, 4.74299963, 3.82114998, 1.37940829]):
        check(abs(m.x[i].value - r) < 1e-6, f"hs071 x[{i}] = {m.x[i].value}")
    check(abs(m.dual[m.product] - 0.55229366) < 1e-6, f"hs071 dual(product) = {m.dual[m.product]}")
    check(abs(m.dual[m.sphere] + 0.16146856) < 1e-6, f"hs071 dual(sphere) = {m.dual[m.sphere]}")

    # Minimise and maximise: the duals change sign (AMPL's convention, like IPOPT's driver).
    duals = []
    for sense, f_star in [(1, 1 / 9), (-1, -1 / 9)]:
        m = hs035(sense)
        m.dual = Suffix(direction=Suffix.IMPORT)
        res = solver().solve(m)
        check(res.solver.termination_condition == TerminationCondition.optimal, "hs035 optimal")
        check(abs(value(m.f) - f_star) < 1e-7, f"hs035 sense {sense}: f = {value(m.f)}")
        duals.append(m.dual[m.c])
    check(duals[0] > 0 and abs(duals[0] + duals[1]) < 1e-7, f"hs035 duals {duals}")

    # A scalable problem: from the alternating start, with IPOPT's default gradient-based
    # scaling, stride reaches the global minimum f = 0 at x = 1, as IPOPT 3.14 does (casadi
    # 3.6.7, tol 1e-8: f = 2.93e-20). Without scaling both land in the extended Rosenbrock's
    # local minimum f = 3.98662385430 with x[0] near -1.
    m = rosenbrock(500)
    res = solver().solve(m)
    check(res.solver.termination_condition == TerminationCondition.optimal, "rosenbrock500 optimal")
    check(value(m.f) < 1e-15, f"rosenbrock500 f = {value(m.f)}")
    check(all(abs(m.x[i].value - 1) < 1e-6 for i in range(500)), "rosenbrock500 x = 1")
    m = rosenbrock(500)
    opt = solver()
    opt.options["nlp_scaling_method"] = "none"
    res = opt.solve(m)
    check(res.solver.termination_condition == TerminationCondition.optimal, "rosenbrock500 unscaled")
    check(abs(value(m.f) - 3.986623854300932) < 1e-8, f"rosenbrock500 unscaled f = {value(m.f)}")
    check(abs(m.x[0].value + 0.99326) < 1e-4, f"rosenbrock500 unscaled x[0] = {m.x[0].value}")

    # stride_options reaches the solver: Pyomo sets it (and key=value arguments) from the
    # solver options; max_iter=1 must stop at the iteration limit (solve_result_num 400).
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "stride.log"
        m = hs071()
        opt = solver()
        opt.options["max_iter"] = 1
        res = opt.solve(m, load_solutions=False, logfile=str(log))
        check(res.solver.termination_condition == TerminationCondition.maxIterations,
              f"max_iter=1 gives maxIterations: {res.solver.termination_condition}")
        check(res.solver.id == 400, f"solve_result_num {res.solver.id}")
        text = log.read_text()
        check("stride_options: max_iter=1" in text, f"stride_options echoed in the log:\n{text}")

    # A bad option is a status, as with IPOPT: Pyomo reports a termination condition.
    m = hs071()
    opt = solver()
    opt.options["bogus_option"] = 1
    res = opt.solve(m, load_solutions=False)
    check(res.solver.termination_condition == TerminationCondition.internalSolverError,
          f"a bad option: {res.solver.termination_condition}")
    check(res.solver.id == 552, f"bad option solve_result_num {res.solver.id}")

    # IPOPT's options, as a script written for IPOPT sets them, are accepted.
    m = hs071()
    opt = solver()
    for k, v in [("linear_solver", "ma57"), ("mu_oracle", "quality-function"), ("sb", "yes"),
                 ("print_user_options", "yes"), ("max_cpu_time", 100),
                 ("honor_original_bounds", "yes"), ("print_frequency_iter", 2)]:
        opt.options[k] = v
    res = opt.solve(m)
    check(res.solver.termination_condition == TerminationCondition.optimal, "IPOPT options")
    check(m.x[0].value == 1.0, f"honor_original_bounds: x[0] = {m.x[0].value!r}")

    # Warm start from the optimum: primal point, duals and bound multipliers from suffixes.
    m = hs071()
    m.dual = Suffix(direction=Suffix.IMPORT_EXPORT)
    m.ipopt_zL_out = Suffix(direction=Suffix.IMPORT)
    m.ipopt_zU_out = Suffix(direction=Suffix.IMPORT)
    m.ipopt_zL_in = Suffix(direction=Suffix.EXPORT)
    m.ipopt_zU_in = Suffix(direction=Suffix.EXPORT)
    solver().solve(m)
    m.ipopt_zL_in.update(m.ipopt_zL_out)
    m.ipopt_zU_in.update(m.ipopt_zU_out)
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "warm.log"
        opt = solver()
        opt.options["warm_start_init_point"] = "yes"
        res = opt.solve(m, logfile=str(log))
        its = int(re.search(r"(\d+) iterations", res.solver.message).group(1))
        check(res.solver.termination_condition == TerminationCondition.optimal, "warm optimal")
        check(its <= 3, f"warm start from the optimum: {its} iterations")
        resto = [l for l in log.read_text().splitlines() if re.match(r"^\s*\d+r ", l)]
        check(not resto, f"warm start entered restoration: {resto}")

    # An objective held in a named Expression (a defined variable in the .nl).
    m = held_rosenbrock(1000)
    res = solver().solve(m)
    check(res.solver.termination_condition == TerminationCondition.optimal, "held objective")
    check(abs(value(m.f) - 3.986623854300932) < 1e-8, f"held objective f = {value(m.f)}")

    # A variable with equal bounds (not fixed by the modeller) is taken out of the problem
    # (fixed_variable_treatment=make_parameter): exactly at its value, with its bound
    # multiplier from stationarity, z_L = ∂f/∂x3 + λ = 0.5.
    m = fixed_in_constraint()
    m.ipopt_zL_out = Suffix(direction=Suffix.IMPORT)
    res = solver().solve(m)
    check(res.solver.termination_condition == TerminationCondition.optimal, "equal bounds")
    check(m.x3.value == 0.5, f"equal bounds: x3 = {m.x3.value!r}")
    check(abs(m.x1.value - 0.25) < 1e-8, f"equal bounds: x1 = {m.x1.value}")
    check(abs(m.ipopt_zL_out[m.x3] - 0.5) < 1e-8, f"equal bounds: z_L = {m.ipopt_zL_out[m.x3]}")

    # A dynamic distillation column from pyomo.dae (n = 15 219): IPOPT 3.11.9 takes 19
    # iterations to f = 101.85497935766 (on stride's own .nl evaluator).
    m = distillation(50)
    res = solver().solve(m)
    its = int(re.search(r"(\d+) iterations", res.solver.message).group(1))
    check(res.solver.termination_condition == TerminationCondition.optimal, "distillation")
    check(its <= 25, f"distillation: {its} iterations")
    check(abs(value(m.obj) - 101.85497935766) < 1e-7, f"distillation f = {value(m.obj)}")

    # A column with too few trays for its purity: IPOPT ends it as locally infeasible, and
    # Pyomo reads stride's solve_result_num 200 as the same termination condition.
    m = column(4)
    res = solver().solve(m, load_solutions=False)
    check(res.solver.termination_condition == TerminationCondition.infeasible,
          f"4-tray column: {res.solver.termination_condition}")

    sensitivity_toolbox()
    print(f"pyomo e2e: {checks} checks passed")


def sensitivity_toolbox():
    """Pyomo's sensitivity toolbox, sensitivity_calculation(method='sipopt'), with stride as
    its ipopt_sens executable (the same binary under sIPOPT's name): the first-order estimate
    of the solution at p + dp agrees with a re-solve at p + dp to O(dp²), halving dp quarters
    the error, and it is far closer than the unperturbed solution."""
    from pyomo.contrib.sensitivity_toolbox.sens import sensitivity_calculation

    with tempfile.TemporaryDirectory() as bin_dir:
        os.symlink(EXE, os.path.join(bin_dir, "ipopt_sens"))
        path = os.environ["PATH"]
        os.environ["PATH"] = bin_dir + os.pathsep + path
        try:
            errors = []
            for dp in (0.2, 0.1):
                m = hs071_with_bound(25.0)
                estimated = sensitivity_calculation("sipopt", m, [m.p], [25.0 + dp])
                est = [value(estimated.sens_sol_state_1[estimated.x[i]]) for i in range(4)]
                at_p = [value(estimated.x[i]) for i in range(4)]
                exact = hs071_with_bound(25.0 + dp)
                res = solver().solve(exact)
                check(res.solver.termination_condition == TerminationCondition.optimal,
                      f"hs071 at p = {25 + dp}")
                ref = [exact.x[i].value for i in range(4)]
                error = max(abs(a - b) for a, b in zip(est, ref))
                moved = max(abs(a - b) for a, b in zip(at_p, ref))
                check(error < 0.1 * moved, f"sIPOPT estimate at dp = {dp}: error {error}, moved {moved}")
                errors.append(error)
            ratio = errors[0] / errors[1]
            check(3.0 < ratio < 5.0, f"sIPOPT estimate error is second order: ratio {ratio}")
        finally:
            os.environ["PATH"] = path


if __name__ == "__main__":
    main()
