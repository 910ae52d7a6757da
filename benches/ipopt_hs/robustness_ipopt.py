#!/usr/bin/env python3
"""IPOPT (through casadi 3.6.7) on the small problems of tests/ipm_robustness.rs, for the iteration
counts and end points quoted there: infeasible, unbounded and out-of-domain cases.

    pip install casadi==3.6.7
    python3 benches/ipopt_hs/robustness_ipopt.py
"""
import casadi as ca
def run(name, n, f, g, x0, lbx=None, ubx=None, lbg=None, ubg=None):
    x = ca.SX.sym("x", n)
    nlp = {"x": x, "f": f(x)}
    if g: nlp["g"] = ca.vertcat(*g(x))
    S = ca.nlpsol("s", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": 0})
    args = {"x0": x0}
    for k, v in [("lbx", lbx), ("ubx", ubx), ("lbg", lbg), ("ubg", ubg)]:
        if v is not None: args[k] = v
    r = S(**args)
    st = S.stats()
    print(f"{name:12} {st['return_status']:35} iters {st['iter_count']:4}  x = {[round(float(v), 6) for v in r['x'].full().ravel()]}")
inf = ca.inf
run("sq+1", 1, lambda x: x[0]**2, lambda x: [x[0]**2 + 1], [3.0], lbg=0, ubg=0)
run("contra-ineq", 2, lambda x: x[0]**2 + x[1]**2, lambda x: [x[0]+x[1], x[0]+x[1]], [0.5, -0.5], lbg=[3, -inf], ubg=[inf, 1])
run("contra-eq", 2, lambda x: x[0]**2 + x[1]**2, lambda x: [x[0]+x[1], x[0]+x[1]], [0.5, -0.5], lbg=[3, 1], ubg=[3, 1])
run("discs", 2, lambda x: x[0]+x[1], lambda x: [x[0]**2+x[1]**2, (x[0]-3)**2+x[1]**2], [0.3, 2.0], lbg=-inf, ubg=1)
run("wb", 3, lambda x: x[0], lambda x: [x[0]**2 - x[1] - 1, x[0] - x[2] - 0.5], [-2, 1, 1], lbx=[-inf, 0, 0], ubx=[inf]*3, lbg=0, ubg=0)
run("unbounded", 1, lambda x: -x[0], None, [1.0], lbx=[0], ubx=[inf])
run("neg-square", 1, lambda x: -x[0]**2, None, [1.0])
run("xlogx", 1, lambda x: x[0]*ca.log(x[0]) - x[0], None, [5.0])
run("sqrt", 1, lambda x: x[0] - 2*ca.sqrt(x[0]), None, [4.0])
