"""Writes the .nl fixtures of tests/ampl_*.rs from Pyomo models (text format, Pyomo's default).

    python3 -m venv .venv && .venv/bin/pip install pyomo==6.8.0
    .venv/bin/python tests/data/ampl/make_fixtures.py [OUTDIR]

Every model is written with symbolic labels, so each X.nl comes with X.col / X.row (names in
.nl order). The HS models are transcriptions of the problem statements (Hock & Schittkowski
1981), independent of the Rust twins in src/models/. `features.nl` uses every operator Pyomo
can write; `features.json` holds its objective and constraint values computed by Pyomo at a
few points (constraints as body minus the finite bound), the reference for the evaluator.
"""

import json
import math
import sys
from pathlib import Path

from pyomo.dae import ContinuousSet, DerivativeVar, Integral
from pyomo.environ import (
    ConcreteModel, Constraint, Expr_if, Expression, Objective, Param, RangeSet, TransformationFactory,
    Var,
    acos, acosh, asin, asinh, atan, atanh, cos, cosh, exp, log, log10, maximize, sin, sinh, sqrt, tan,
    tanh, value,
)

OUT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent


def write(m, name):
    m.write(str(OUT / f"{name}.nl"), io_options={"symbolic_solver_labels": True})


def hs001():
    m = ConcreteModel()
    m.x1 = Var(initialize=-2.0)
    m.x2 = Var(initialize=1.0, bounds=(-1.5, None))
    m.f = Objective(expr=100 * (m.x2 - m.x1**2) ** 2 + (1 - m.x1) ** 2)
    return m


def hs005():
    m = ConcreteModel()
    m.x1 = Var(initialize=0.0, bounds=(-1.5, 4))
    m.x2 = Var(initialize=0.0, bounds=(-3, 3))
    m.f = Objective(expr=sin(m.x1 + m.x2) + (m.x1 - m.x2) ** 2 - 1.5 * m.x1 + 2.5 * m.x2 + 1)
    return m


def hs006():
    m = ConcreteModel()
    m.x1 = Var(initialize=-1.2)
    m.x2 = Var(initialize=1.0)
    m.f = Objective(expr=(1 - m.x1) ** 2)
    m.c = Constraint(expr=10 * (m.x2 - m.x1**2) == 0)
    return m


def hs035(sense=1):
    m = ConcreteModel()
    m.x = Var(range(3), initialize=0.5, bounds=(0, None))
    x = m.x
    f = (9 - 8 * x[0] - 6 * x[1] - 4 * x[2] + 2 * x[0] ** 2 + 2 * x[1] ** 2 + x[2] ** 2
         + 2 * x[0] * x[1] + 2 * x[0] * x[2])
    if sense == 1:
        m.f = Objective(expr=f)
    else:
        m.f = Objective(expr=-f, sense=maximize)
    m.c = Constraint(expr=3 - x[0] - x[1] - 2 * x[2] >= 0)
    return m


def hs046():
    m = ConcreteModel()
    start = [0.5 * math.sqrt(2), 1.75, 0.5, 2.0, 2.0]
    m.x = Var(range(5), initialize=lambda m, i: start[i])
    x = m.x
    m.f = Objective(expr=(x[0] - x[1]) ** 2 + (x[2] - 1) ** 2 + (x[3] - 1) ** 4 + (x[4] - 1) ** 6)
    m.c1 = Constraint(expr=x[0] ** 2 * x[3] + sin(x[3] - x[4]) == 1)
    m.c2 = Constraint(expr=x[1] + x[2] ** 4 * x[3] ** 2 == 2)
    return m


def hs071():
    m = ConcreteModel()
    start = [1.0, 5.0, 5.0, 1.0]
    m.x = Var(range(4), bounds=(1, 5), initialize=lambda m, i: start[i])
    x = m.x
    m.f = Objective(expr=x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    m.product = Constraint(expr=x[0] * x[1] * x[2] * x[3] >= 25)
    m.sphere = Constraint(expr=sum(x[i] ** 2 for i in range(4)) == 40)
    return m


def hs076():
    m = ConcreteModel()
    m.x = Var(range(4), initialize=0.5, bounds=(0, None))
    x = m.x
    m.f = Objective(expr=x[0] ** 2 + 0.5 * x[1] ** 2 + x[2] ** 2 + 0.5 * x[3] ** 2 - x[0] * x[2]
                    + x[2] * x[3] - x[0] - 3 * x[1] + x[2] - x[3])
    m.c1 = Constraint(expr=5 - x[0] - 2 * x[1] - x[2] - x[3] >= 0)
    m.c2 = Constraint(expr=4 - 3 * x[0] - x[1] - 2 * x[2] + x[3] >= 0)
    m.c3 = Constraint(expr=x[1] + 4 * x[2] - 1.5 >= 0)
    return m


def hs080():
    m = ConcreteModel()
    start = [-2.0, 2.0, 2.0, -1.0, -1.0]
    lo = [-2.3, -2.3, -3.2, -3.2, -3.2]
    m.x = Var(range(5), initialize=lambda m, i: start[i], bounds=lambda m, i: (lo[i], -lo[i]))
    x = m.x
    m.f = Objective(expr=exp(x[0] * x[1] * x[2] * x[3] * x[4]))
    m.c1 = Constraint(expr=sum(x[i] ** 2 for i in range(5)) == 10)
    m.c2 = Constraint(expr=x[1] * x[2] - 5 * x[3] * x[4] == 0)
    m.c3 = Constraint(expr=x[0] ** 3 + x[1] ** 3 == -1)
    return m


def rosenbrock(n):
    """The chained Rosenbrock of src/models/rosenbrock.rs: sum of 100 (x[i+1] - x[i]^2)^2 +
    (1 - x[i])^2 with smooth_abs(x[i] - x[i+2], 0.1) <= 4, smooth_abs(u, e) = u (2/pi) atan(u/e)."""
    m = ConcreteModel()
    m.x = Var(range(n), initialize=lambda m, i: -1.2 if i % 2 == 0 else 1.0)
    x = m.x
    m.f = Objective(expr=sum(100 * (x[i + 1] - x[i] ** 2) ** 2 + (1 - x[i]) ** 2 for i in range(n - 1)))
    m.link = Constraint(
        range(n - 2),
        rule=lambda m, i: (x[i] - x[i + 2]) * (2 / math.pi) * atan((x[i] - x[i + 2]) / 0.1) <= 4,
    )
    return m


def held_rosenbrock(n, held=True):
    """The chained Rosenbrock objective without constraints, held in a named Expression (Pyomo
    writes it as one defined variable, the objective a reference to it) or written inline."""
    m = ConcreteModel()
    m.x = Var(range(n), initialize=lambda m, i: -1.2 if i % 2 == 0 else 1.0)
    x = m.x
    f = sum(100 * (x[i + 1] - x[i] ** 2) ** 2 + (1 - x[i]) ** 2 for i in range(n - 1))
    if held:
        m.e = Expression(expr=f)
        m.f = Objective(expr=m.e)
    else:
        m.f = Objective(expr=f)
    return m


def vdp_integral(nfe, integral=True):
    """Van der Pol optimal control on [0, 5] by pyomo.dae (Radau collocation, 3 points per
    element): min ∫ x1² + x2² + u² dt, x1' = (1 − x2²) x1 − x2 + u, x2' = x1, −0.3 ≤ u ≤ 1,
    x(0) = (0, 1). The cost is a dae `Integral` (a defined variable holding Pyomo's trapezoid
    sum over the collocation points) or that same trapezoid sum written inline."""
    m = ConcreteModel()
    m.t = ContinuousSet(bounds=(0, 5))
    m.x1 = Var(m.t, initialize=0.0)
    m.x2 = Var(m.t, initialize=1.0)
    m.u = Var(m.t, bounds=(-0.3, 1.0), initialize=0.0)
    m.dx1 = DerivativeVar(m.x1)
    m.dx2 = DerivativeVar(m.x2)
    m.ode1 = Constraint(m.t, rule=lambda m, t: m.dx1[t] == (1 - m.x2[t] ** 2) * m.x1[t] - m.x2[t]
                        + m.u[t] if t > 0 else Constraint.Skip)
    m.ode2 = Constraint(m.t, rule=lambda m, t: m.dx2[t] == m.x1[t] if t > 0 else Constraint.Skip)
    m.x1[0].fix(0.0)
    m.x2[0].fix(1.0)
    running = lambda m, t: m.x1[t] ** 2 + m.x2[t] ** 2 + m.u[t] ** 2
    if integral:
        m.cost = Integral(m.t, wrt=m.t, rule=running)
        m.obj = Objective(expr=m.cost)
    TransformationFactory("dae.collocation").apply_to(m, nfe=nfe, ncp=3, scheme="LAGRANGE-RADAU")
    if not integral:
        ts = sorted(m.t)
        m.obj = Objective(expr=sum(0.5 * (b - a) * (running(m, a) + running(m, b))
                                   for a, b in zip(ts, ts[1:])))
    return m


def goddard(nfe):
    """Goddard's rocket in the COPS scaling (Dolan, Moré & Munson 2004, problem 10): maximise
    the final altitude h(T) over the thrust 0 ≤ u ≤ 3.5 and the free final time T, with drag
    D = ½ v_c v² e^{−h_c (h − 1)} and gravity (1/h)²; time scaled to τ ∈ [0, 1], Radau
    collocation with 3 points per element, h(0) = 1, v(0) = 0, m(0) = 1, m(1) ≥ 0.6."""
    m = ConcreteModel()
    m.tau = ContinuousSet(bounds=(0, 1))
    hc, vc, mc, tc = 500.0, 620.0, 0.6, 3.5
    c = 0.5
    m.T = Var(bounds=(0.01, 1.0), initialize=0.2)
    m.h = Var(m.tau, bounds=(1.0, None), initialize=1.0)
    m.v = Var(m.tau, bounds=(0, None), initialize=lambda m, t: t * (1 - t))
    m.mass = Var(m.tau, bounds=(mc, 1.0), initialize=lambda m, t: 1.0 + (mc - 1.0) * t)
    m.u = Var(m.tau, bounds=(0, tc), initialize=tc / 2)
    m.dh = DerivativeVar(m.h, wrt=m.tau)
    m.dv = DerivativeVar(m.v, wrt=m.tau)
    m.dm = DerivativeVar(m.mass, wrt=m.tau)
    drag = lambda m, t: 0.5 * vc * m.v[t] ** 2 * exp(-hc * (m.h[t] - 1.0))
    m.eh = Constraint(m.tau, rule=lambda m, t: m.dh[t] == m.T * m.v[t])
    m.ev = Constraint(m.tau, rule=lambda m, t: m.dv[t] * m.mass[t]
                      == m.T * (m.u[t] - drag(m, t) - m.mass[t] / m.h[t] ** 2))
    m.em = Constraint(m.tau, rule=lambda m, t: m.dm[t] == -m.T * m.u[t] / c)
    TransformationFactory("dae.collocation").apply_to(m, nfe=nfe, ncp=3, scheme="LAGRANGE-RADAU")
    m.h[0].fix(1.0)
    m.v[0].fix(0.0)
    m.mass[0].fix(1.0)
    m.obj = Objective(expr=m.h[1], sense=maximize)
    return m


def distillation(nfe):
    """Dynamic binary distillation (32 stages: condenser 1, trays 2..31 with the feed at 17,
    reboiler 32; relative volatility 1.6) on t ∈ [1, 52] by pyomo.dae (Radau collocation, 3
    points per element), driven by the reflux ratio u ∈ [1, 5] to a distillate purity target:
    min ∫ 1000 (y₁ − 0.895814)² + (u − 2)² dt from an S-shaped initial composition profile.
    Stage holdups 0.5 (condenser), 0.25 (trays), 1.0 (reboiler); feed 0.4 at x = 0.5."""
    stages, feed_stage, volatility = 32, 17, 1.6
    feed, x_feed = 24.0 / 60.0, 0.5
    distillate = x_feed * feed
    holdup = {1: 0.5, stages: 1.0}
    x0 = {n: 0.064 + 0.871 / (1 + math.exp((n - feed_stage) / 3.5)) for n in range(1, stages + 1)}
    m = ConcreteModel()
    m.S = RangeSet(1, stages)
    m.t = ContinuousSet(bounds=(1, 52))
    m.x = Var(m.S, m.t, initialize=lambda m, n, t: x0[n], bounds=(0, 1))
    m.y = Var(m.S, m.t, initialize=0.5)
    m.dx = DerivativeVar(m.x, wrt=m.t)
    m.u = Var(m.t, initialize=3.0, bounds=(1, 5))
    m.L = Var(m.t, initialize=0.6)
    m.V = Var(m.t, initialize=0.75)
    m.FL = Var(m.t, initialize=1.0)

    def balance(m, n, t):
        if t == m.t.first():
            return Constraint.Skip
        L, V, FL, x, y = m.L[t], m.V[t], m.FL[t], m.x, m.y
        if n == 1:
            flow = V * (y[2, t] - x[1, t])
        elif n == stages:
            flow = FL * x[n - 1, t] - (feed - distillate) * x[n, t] - V * y[n, t]
        else:
            inflow = (FL if n > feed_stage else L) * x[n - 1, t]
            if n == feed_stage:
                inflow += feed * x_feed
            outflow = (FL if n >= feed_stage else L) * x[n, t]
            flow = inflow - outflow - V * (y[n, t] - y[n + 1, t])
        return m.dx[n, t] == flow / holdup.get(n, 0.25)

    m.balance = Constraint(m.S, m.t, rule=balance)
    m.start = Constraint(m.S, rule=lambda m, n: m.x[n, 1] == x0[n])
    m.reflux = Constraint(m.t, rule=lambda m, t: m.L[t] == m.u[t] * distillate)
    m.vapour = Constraint(m.t, rule=lambda m, t: m.V[t] == m.L[t] + distillate)
    m.liquid = Constraint(m.t, rule=lambda m, t: m.FL[t] == feed + m.L[t])
    m.equilibrium = Constraint(m.S, m.t, rule=lambda m, n, t: m.y[n, t] * (
        1 + (volatility - 1) * m.x[n, t]) == volatility * m.x[n, t])
    m.cost = Integral(m.t, wrt=m.t,
                      rule=lambda m, t: 1000 * (m.y[1, t] - 0.895814) ** 2 + (m.u[t] - 2) ** 2)
    m.obj = Objective(expr=m.cost)
    TransformationFactory("dae.collocation").apply_to(m, nfe=nfe, ncp=3, scheme="LAGRANGE-RADAU")
    return m


def column(trays, purity=0.95, max_vapour=400.0):
    """Steady-state benzene/toluene column: `trays` trays, a total condenser (stage 1) and a
    reboiler, the saturated-liquid feed (100 mol/s at x = 0.5) at mid-column; MESH equations
    with Antoine K-values at 760 mmHg (Antoine constants in mmHg and °C) and linear
    enthalpies; min reboiler duty Q s.t. distillate x₁ ≥ purity and bottoms x ≤ 1 − purity,
    vapour flows at most `max_vapour`. Too few trays, or too little vapour, for the purity is
    infeasible: the least-infeasible point has a singular Jacobian (pinched trays)."""
    stages = trays + 2
    feed_stage = 1 + max(1, round(trays / 2))
    feed, z = 100.0, 0.5
    antoine = {1: (6.90565, 1211.033, 220.79), 2: (6.95464, 1344.8, 219.482)}
    m = ConcreteModel()
    m.S = RangeSet(1, stages)
    m.x = Var(m.S, bounds=(0, 1), initialize=lambda m, j: 0.95 - 0.9 * (j - 1) / (stages - 1))
    m.y = Var(m.S, bounds=(0, 1), initialize=lambda m, j: 0.97 - 0.9 * (j - 1) / (stages - 1))
    m.T = Var(m.S, bounds=(60, 130), initialize=lambda m, j: 82 + 28 * (j - 1) / (stages - 1))
    m.L = Var(m.S, bounds=(0, None), initialize=150.0)
    m.V = Var(m.S, bounds=(0, max_vapour), initialize=min(200.0, max_vapour))
    m.D = Var(bounds=(0, feed), initialize=50.0)
    m.B = Var(bounds=(0, feed), initialize=50.0)
    m.Q = Var(bounds=(0, None), initialize=6000.0)
    m.V[1].fix(0.0)

    def k(c, t):
        a, b, c0 = antoine[c]
        return 10 ** (a - b / (t + c0)) / 760.0

    def h_liquid(t):
        return 0.15 * (t - 25)

    def h_vapour(t):
        return h_liquid(t) + 31.0

    m.bubble = Constraint(m.S, rule=lambda m, j: k(1, m.T[j]) * m.x[j]
                          + k(2, m.T[j]) * (1 - m.x[j]) == 1)
    m.equilibrium = Constraint(m.S, rule=lambda m, j: m.y[j] == k(1, m.T[j]) * m.x[j])

    def component(m, j):
        if j == 1:
            return m.V[2] * m.y[2] == (m.L[1] + m.D) * m.x[1]
        if j == stages:
            return m.L[j - 1] * m.x[j - 1] == m.B * m.x[j] + m.V[j] * m.y[j]
        fed = feed * z if j == feed_stage else 0
        return (m.L[j - 1] * m.x[j - 1] + m.V[j + 1] * m.y[j + 1] + fed
                == m.L[j] * m.x[j] + m.V[j] * m.y[j])

    def total(m, j):
        if j == 1:
            return m.V[2] == m.L[1] + m.D
        if j == stages:
            return m.L[j - 1] == m.B + m.V[j]
        fed = feed if j == feed_stage else 0
        return m.L[j - 1] + m.V[j + 1] + fed == m.L[j] + m.V[j]

    def energy(m, j):
        if j == 1:
            return Constraint.Skip
        if j == stages:
            return (m.L[j - 1] * h_liquid(m.T[j - 1]) + m.Q
                    == m.B * h_liquid(m.T[j]) + m.V[j] * h_vapour(m.T[j]))
        fed = feed * h_liquid(m.T[j]) if j == feed_stage else 0
        return (m.L[j - 1] * h_liquid(m.T[j - 1]) + m.V[j + 1] * h_vapour(m.T[j + 1]) + fed
                == m.L[j] * h_liquid(m.T[j]) + m.V[j] * h_vapour(m.T[j]))

    m.components = Constraint(m.S, rule=component)
    m.total = Constraint(m.S, rule=total)
    m.energy = Constraint(m.S, rule=energy)
    m.balance = Constraint(expr=m.D + m.B == feed)
    m.top = Constraint(expr=m.x[1] >= purity)
    m.bottom = Constraint(expr=m.x[stages] <= 1 - purity)
    m.obj = Objective(expr=m.Q)
    return m


def fixed_in_constraint():
    """min x1² + x2² + x3 s.t. x1 + x2 + x3 = 1 with 0.5 ≤ x3 ≤ 0.5 (equal bounds, not
    fixed, so the .nl holds x3 as a variable): x* = (0.25, 0.25, 0.5), and x3's bound
    multiplier z_L = ∂f/∂x3 + λ = 1 − 0.5 = 0.5."""
    m = ConcreteModel()
    m.x1 = Var(initialize=2.0)
    m.x2 = Var(initialize=-1.0)
    m.x3 = Var(initialize=0.5, bounds=(0.5, 0.5))
    m.sum = Constraint(expr=m.x1 + m.x2 + m.x3 == 1)
    m.f = Objective(expr=m.x1 ** 2 + m.x2 ** 2 + m.x3)
    return m


def features():
    """Every operator Pyomo writes, a defined variable (a named Expression used twice), a
    maximised objective and range, equality and one-sided constraints."""
    m = ConcreteModel()
    m.x = Var(range(4), bounds=(0.1, 0.9), initialize=lambda m, i: 0.2 + 0.15 * i)
    x = m.x
    m.e = Expression(expr=x[0] * x[1] + sin(x[2]))
    m.f = Objective(
        expr=m.e ** 2 + tanh(x[0]) + tan(x[1]) + sqrt(x[2]) + sinh(x[3]) + log10(x[0] + 1)
        + log(x[1] + 1) + exp(x[2]) / 10 + cosh(x[3]) + cos(x[0]) + atanh(x[1] - 0.5)
        + atan(x[2]) + asinh(x[3]) + asin(x[0] - 0.5) + acos(x[1] - 0.5) + acosh(x[2] + 1.5)
        + abs(x[3] - 0.5) + x[0] ** x[1] + 2 ** x[2] + x[3] / (1 + x[0]) + 3 * x[1]
        + Expr_if(IF=x[0] >= 0.5, THEN=x[0] ** 2, ELSE=-x[0]),
        sense=maximize,
    )
    m.c1 = Constraint(expr=(0.1, m.e * x[3] - x[0] ** 3 + 2 * x[1], 2.0))
    m.c2 = Constraint(expr=exp(x[0] - x[1]) + m.e == 1.5)
    m.c3 = Constraint(expr=x[0] + 2 * x[1] - x[2] <= 3)
    m.c4 = Constraint(expr=x[2] * x[3] / (x[0] + x[1]) ** 0.5 >= -1)
    return m


def feature_reference(m):
    pts = []
    for shift in [0.0, 0.13, 0.37]:
        for i in range(4):
            m.x[i].value = 0.15 + (0.17 * i + shift) % 0.7
        g = {}
        for c in m.component_objects(Constraint):
            body = value(c.body)
            if c.has_lb():
                g[c.name] = body - value(c.lower)
            else:
                g[c.name] = body - value(c.upper)
        pts.append({"x": {m.x[i].name: m.x[i].value for i in range(4)}, "f": value(m.f), "g": g})
    return pts


def hs071_with_bound(p):
    """HS071 with its product bound a mutable parameter p (25 is HS071 itself)."""
    m = ConcreteModel()
    m.p = Param(initialize=p, mutable=True)
    start = [1.0, 5.0, 5.0, 1.0]
    m.x = Var(range(4), bounds=(1, 5), initialize=lambda m, i: start[i])
    x = m.x
    m.f = Objective(expr=x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    m.product = Constraint(expr=x[0] * x[1] * x[2] * x[3] >= m.p)
    m.sphere = Constraint(expr=sum(x[i] ** 2 for i in range(4)) == 40)
    return m


def hs071_sens():
    """HS071 with its product bound p = 25 set up by Pyomo's sensitivity toolbox for sIPOPT
    (`sens_state_0`, `sens_init_constr` on the row holding p, and `sens_state_value_1` =
    25.5), as `sensitivity_calculation(method='sipopt')` sends it."""
    from pyomo.contrib.sensitivity_toolbox.sens import SensitivityInterface

    m = hs071_with_bound(25.0)
    sens = SensitivityInterface(m, clone_model=True)
    sens.setup_sensitivity([m.p])
    sens.perturb_parameters([25.5])
    return sens.model_instance


def cops_fixtures():
    """The two COPS 3.0 fixtures, built by benches/cops/cops_pyomo.py (the suite's Pyomo
    models): bearing 50 x 50 without labels (with them the .nl exceeds 1 MB) and camshape
    n = 1000 with labels."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "benches" / "cops"))
    import cops_pyomo

    cops_pyomo.write_nl(cops_pyomo.bearing(50, 50), OUT / "cops_bearing50.nl", labels=False)
    cops_pyomo.write_nl(cops_pyomo.camshape(1000), OUT / "cops_camshape1000.nl", labels=True)


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    for name, model in [("hs001", hs001()), ("hs005", hs005()), ("hs006", hs006()),
                        ("hs035", hs035()), ("hs035max", hs035(-1)), ("hs046", hs046()),
                        ("hs071", hs071()), ("hs076", hs076()), ("hs080", hs080()),
                        ("rosenbrock100", rosenbrock(100))]:
        write(model, name)
    # Large fixtures without symbolic labels (no comments, no .col/.row): a third the size.
    for name, model in [("held_rosenbrock1000", held_rosenbrock(1000)),
                        ("inline_rosenbrock1000", held_rosenbrock(1000, held=False)),
                        ("vdp_integral60", vdp_integral(60)),
                        ("vdp_inline60", vdp_integral(60, integral=False)),
                        ("goddard50", goddard(50)),
                        ("column4", column(4)), ("column8_purity99", column(8, purity=0.99)),
                        ("column10_purity995", column(10, purity=0.995)),
                        ("column20_vapour60", column(20, max_vapour=60.0)),
                        ("column30", column(30))]:
        model.write(str(OUT / f"{name}.nl"))
    write(hs071_sens(), "hs071_sens")
    m = features()
    write(m, "features")
    (OUT / "features.json").write_text(json.dumps(feature_reference(m), indent=1) + "\n")
    cops_fixtures()
    if len(sys.argv) > 2:
        n = int(sys.argv[2])
        write(rosenbrock(n), f"rosenbrock{n}")
