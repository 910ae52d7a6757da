#!/usr/bin/env python3
"""Solve stride's Hock-Schittkowski problems with IPOPT (through casadi) for reference.

The problems are transcribed here, independently of the Rust models in src/models/hs/, from
W. Hock and K. Schittkowski, "Test Examples for Nonlinear Programming Codes", Lecture Notes in
Economics and Mathematical Systems 187, Springer 1981 (same statements, same start points).
Each problem is solved with IPOPT's defaults except print_level 0 and tol 1e-8; the results are
written to ipopt_reference.json next to this script (see README.md).

    pip install casadi==3.6.7
    python3 benches/ipopt_hs/hs_ipopt.py [--only hs071,hs072] [--out FILE] [--option NAME=VALUE ...]

--option passes further IPOPT options (e.g. mu_strategy=adaptive,
hessian_approximation=limited-memory); values that parse as numbers are passed as numbers.
"""

import argparse
import json
import math
import os
import sys

import casadi as ca

INF = math.inf
S2 = math.sqrt(2.0)
S3 = math.sqrt(3.0)
PI = math.pi

PROBLEMS = {}


def problem(name, kind, f_star):
    """Registers a builder: it gets the symbol vector x and returns a dict with f, g, bounds, x0."""

    def register(build):
        PROBLEMS[name] = (kind, f_star, build)
        return build

    return register


def rosen(a, b):
    return 100 * (b - a**2) ** 2 + (1 - a) ** 2


def ge(*gs):
    """Constraints g >= 0."""
    return [(g, 0.0, INF) for g in gs]


def eq(*hs):
    """Constraints h = 0."""
    return [(h, 0.0, 0.0) for h in hs]


# ---------------------------------------------------------------- HS001-HS010
@problem("hs001", "bounds", 0.0)
def _(x):
    return dict(n=2, f=rosen(x[0], x[1]), lbx=[-INF, -1.5], x0=[-2, 1])


@problem("hs002", "bounds", 0.0504261879)
def _(x):
    return dict(n=2, f=rosen(x[0], x[1]), lbx=[-INF, 1.5], x0=[-2, 1])


@problem("hs003", "bounds", 0.0)
def _(x):
    return dict(n=2, f=x[1] + 1e-5 * (x[1] - x[0]) ** 2, lbx=[-INF, 0], x0=[10, 1])


@problem("hs004", "bounds", 8 / 3)
def _(x):
    return dict(n=2, f=(x[0] + 1) ** 3 / 3 + x[1], lbx=[1, 0], x0=[1.125, 0.125])


@problem("hs005", "bounds", -S3 / 2 - PI / 3)
def _(x):
    f = ca.sin(x[0] + x[1]) + (x[0] - x[1]) ** 2 - 1.5 * x[0] + 2.5 * x[1] + 1
    return dict(n=2, f=f, lbx=[-1.5, -3], ubx=[4, 3], x0=[0, 0])


@problem("hs006", "equality", 0.0)
def _(x):
    return dict(n=2, f=(1 - x[0]) ** 2, g=eq(10 * (x[1] - x[0] ** 2)), x0=[-1.2, 1])


@problem("hs007", "equality", -S3)
def _(x):
    f = ca.log(1 + x[0] ** 2) - x[1]
    return dict(n=2, f=f, g=eq((1 + x[0] ** 2) ** 2 + x[1] ** 2 - 4), x0=[2, 2])


@problem("hs008", "equality", -1.0)
def _(x):
    g = eq(x[0] ** 2 + x[1] ** 2 - 25, x[0] * x[1] - 9)
    return dict(n=2, f=-1 + 0 * x[0], g=g, x0=[2, 1])


@problem("hs009", "equality", -0.5)
def _(x):
    f = ca.sin(PI * x[0] / 12) * ca.cos(PI * x[1] / 16)
    return dict(n=2, f=f, g=eq(4 * x[0] - 3 * x[1]), x0=[0, 0])


@problem("hs010", "inequality", -1.0)
def _(x):
    g = ge(-3 * x[0] ** 2 + 2 * x[0] * x[1] - x[1] ** 2 + 1)
    return dict(n=2, f=x[0] - x[1], g=g, x0=[-10, 10])


# ---------------------------------------------------------------- HS011-HS020
@problem("hs011", "inequality", -8.498464223)
def _(x):
    return dict(n=2, f=(x[0] - 5) ** 2 + x[1] ** 2 - 25, g=ge(x[1] - x[0] ** 2), x0=[4.9, 0.1])


@problem("hs012", "inequality", -30.0)
def _(x):
    f = 0.5 * x[0] ** 2 + x[1] ** 2 - x[0] * x[1] - 7 * x[0] - 7 * x[1]
    return dict(n=2, f=f, g=ge(25 - 4 * x[0] ** 2 - x[1] ** 2), x0=[0, 0])


@problem("hs013", "inequality", 1.0)
def _(x):
    f = (x[0] - 2) ** 2 + x[1] ** 2
    return dict(n=2, f=f, g=ge((1 - x[0]) ** 3 - x[1]), lbx=[0, 0], x0=[-2, -2])


@problem("hs014", "mixed", 9 - 2.875 * math.sqrt(7))
def _(x):
    f = (x[0] - 2) ** 2 + (x[1] - 1) ** 2
    g = ge(1 - x[0] ** 2 / 4 - x[1] ** 2) + eq(x[0] - 2 * x[1] + 1)
    return dict(n=2, f=f, g=g, x0=[2, 2])


@problem("hs015", "inequality", 306.5)
def _(x):
    g = ge(x[0] * x[1] - 1, x[0] + x[1] ** 2)
    return dict(n=2, f=rosen(x[0], x[1]), g=g, ubx=[0.5, INF], x0=[-2, 1])


@problem("hs016", "inequality", 0.25)
def _(x):
    g = ge(x[0] + x[1] ** 2, x[0] ** 2 + x[1])
    return dict(n=2, f=rosen(x[0], x[1]), g=g, lbx=[-2, -INF], ubx=[0.5, 1], x0=[-2, 1])


@problem("hs017", "inequality", 1.0)
def _(x):
    g = ge(x[1] ** 2 - x[0], x[0] ** 2 - x[1])
    return dict(n=2, f=rosen(x[0], x[1]), g=g, lbx=[-0.5, -INF], ubx=[0.5, 1], x0=[-2, 1])


@problem("hs018", "inequality", 5.0)
def _(x):
    g = ge(x[0] * x[1] - 25, x[0] ** 2 + x[1] ** 2 - 25)
    f = 0.01 * x[0] ** 2 + x[1] ** 2
    return dict(n=2, f=f, g=g, lbx=[2, 0], ubx=[50, 50], x0=[2, 2])


@problem("hs019", "inequality", -6961.81381)
def _(x):
    f = (x[0] - 10) ** 3 + (x[1] - 20) ** 3
    g = ge((x[0] - 5) ** 2 + (x[1] - 5) ** 2 - 100, 82.81 - (x[1] - 5) ** 2 - (x[0] - 6) ** 2)
    return dict(n=2, f=f, g=g, lbx=[13, 0], ubx=[100, 100], x0=[20.1, 5.84])


@problem("hs020", "inequality", 81.5 - 25 * S3)
def _(x):
    g = ge(x[1] + x[0] ** 2, x[0] + x[1] ** 2, x[0] ** 2 + x[1] ** 2 - 1)
    return dict(n=2, f=rosen(x[0], x[1]), g=g, lbx=[-0.5, -INF], ubx=[0.5, INF], x0=[-2, 1])


# ---------------------------------------------------------------- HS021-HS030
@problem("hs021", "inequality", -99.96)
def _(x):
    f = 0.01 * x[0] ** 2 + x[1] ** 2 - 100
    return dict(n=2, f=f, g=ge(10 * x[0] - x[1] - 10), lbx=[2, -50], ubx=[50, 50], x0=[-1, -1])


@problem("hs022", "inequality", 1.0)
def _(x):
    f = (x[0] - 2) ** 2 + (x[1] - 1) ** 2
    return dict(n=2, f=f, g=ge(2 - x[0] - x[1], x[1] - x[0] ** 2), x0=[2, 2])


@problem("hs023", "inequality", 2.0)
def _(x):
    a, b = x[0], x[1]
    g = ge(a + b - 1, a**2 + b**2 - 1, 9 * a**2 + b**2 - 9, a**2 - b, b**2 - a)
    return dict(n=2, f=a**2 + b**2, g=g, lbx=[-50, -50], ubx=[50, 50], x0=[3, 1])


@problem("hs024", "inequality", -1.0)
def _(x):
    f = ((x[0] - 3) ** 2 - 9) * x[1] ** 3 / (27 * S3)
    g = ge(x[0] / S3 - x[1], x[0] + S3 * x[1], 6 - x[0] - S3 * x[1])
    return dict(n=2, f=f, g=g, lbx=[0, 0], x0=[1, 0.5])


@problem("hs026", "equality", 0.0)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[1] - x[2]) ** 4
    return dict(n=3, f=f, g=eq((1 + x[1] ** 2) * x[0] + x[2] ** 4 - 3), x0=[-2.6, 2, 2])


@problem("hs027", "equality", 0.04)
def _(x):
    f = 0.01 * (x[0] - 1) ** 2 + (x[1] - x[0] ** 2) ** 2
    return dict(n=3, f=f, g=eq(x[0] + x[2] ** 2 + 1), x0=[2, 2, 2])


@problem("hs028", "equality", 0.0)
def _(x):
    f = (x[0] + x[1]) ** 2 + (x[1] + x[2]) ** 2
    return dict(n=3, f=f, g=eq(x[0] + 2 * x[1] + 3 * x[2] - 1), x0=[-4, 1, 1])


@problem("hs029", "inequality", -16 * S2)
def _(x):
    g = ge(48 - x[0] ** 2 - 2 * x[1] ** 2 - 4 * x[2] ** 2)
    return dict(n=3, f=-x[0] * x[1] * x[2], g=g, x0=[1, 1, 1])


@problem("hs030", "inequality", 1.0)
def _(x):
    f = x[0] ** 2 + x[1] ** 2 + x[2] ** 2
    g = ge(x[0] ** 2 + x[1] ** 2 - 1)
    return dict(n=3, f=f, g=g, lbx=[1, -10, -10], ubx=[10, 10, 10], x0=[1, 1, 1])


# ---------------------------------------------------------------- HS031-HS040
@problem("hs031", "inequality", 6.0)
def _(x):
    f = 9 * x[0] ** 2 + x[1] ** 2 + 9 * x[2] ** 2
    g = ge(x[0] * x[1] - 1)
    return dict(n=3, f=f, g=g, lbx=[-10, 1, -10], ubx=[10, 10, 1], x0=[1, 1, 1])


@problem("hs032", "mixed", 1.0)
def _(x):
    f = (x[0] + 3 * x[1] + x[2]) ** 2 + 4 * (x[0] - x[1]) ** 2
    g = ge(6 * x[1] + 4 * x[2] - x[0] ** 3 - 3) + eq(1 - x[0] - x[1] - x[2])
    return dict(n=3, f=f, g=g, lbx=[0, 0, 0], x0=[0.1, 0.7, 0.2])


@problem("hs033", "inequality", S2 - 6)
def _(x):
    f = (x[0] - 1) * (x[0] - 2) * (x[0] - 3) + x[2]
    g = ge(x[2] ** 2 - x[0] ** 2 - x[1] ** 2, x[0] ** 2 + x[1] ** 2 + x[2] ** 2 - 4)
    return dict(n=3, f=f, g=g, lbx=[0, 0, 0], ubx=[INF, INF, 5], x0=[0, 0, 3])


@problem("hs034", "inequality", -math.log(math.log(10)))
def _(x):
    g = ge(x[1] - ca.exp(x[0]), x[2] - ca.exp(x[1]))
    return dict(n=3, f=-x[0], g=g, lbx=[0, 0, 0], ubx=[100, 100, 10], x0=[0, 1.05, 2.9])


@problem("hs035", "inequality", 1 / 9)
def _(x):
    a, b, c = x[0], x[1], x[2]
    f = 9 - 8 * a - 6 * b - 4 * c + 2 * a**2 + 2 * b**2 + c**2 + 2 * a * b + 2 * a * c
    return dict(n=3, f=f, g=ge(3 - a - b - 2 * c), lbx=[0, 0, 0], x0=[0.5, 0.5, 0.5])


@problem("hs036", "inequality", -3300.0)
def _(x):
    g = ge(72 - x[0] - 2 * x[1] - 2 * x[2])
    return dict(n=3, f=-x[0] * x[1] * x[2], g=g, lbx=[0, 0, 0], ubx=[20, 11, 42], x0=[10, 10, 10])


@problem("hs037", "inequality", -3456.0)
def _(x):
    s = x[0] + 2 * x[1] + 2 * x[2]
    g = ge(72 - s, s)
    return dict(n=3, f=-x[0] * x[1] * x[2], g=g, lbx=[0, 0, 0], ubx=[42, 42, 42], x0=[10, 10, 10])


@problem("hs038", "bounds", 0.0)
def _(x):
    a, b, c, d = x[0], x[1], x[2], x[3]
    f = (
        100 * (b - a**2) ** 2
        + (1 - a) ** 2
        + 90 * (d - c**2) ** 2
        + (1 - c) ** 2
        + 10.1 * ((b - 1) ** 2 + (d - 1) ** 2)
        + 19.8 * (b - 1) * (d - 1)
    )
    return dict(n=4, f=f, lbx=[-10] * 4, ubx=[10] * 4, x0=[-3, -1, -3, -1])


@problem("hs039", "equality", -1.0)
def _(x):
    g = eq(x[1] - x[0] ** 3 - x[2] ** 2, x[0] ** 2 - x[1] - x[3] ** 2)
    return dict(n=4, f=-x[0], g=g, x0=[2, 2, 2, 2])


@problem("hs040", "equality", -0.25)
def _(x):
    g = eq(x[0] ** 3 + x[1] ** 2 - 1, x[0] ** 2 * x[3] - x[2], x[3] ** 2 - x[1])
    return dict(n=4, f=-x[0] * x[1] * x[2] * x[3], g=g, x0=[0.8] * 4)


# ---------------------------------------------------------------- HS041-HS050
@problem("hs041", "equality", 52 / 27)
def _(x):
    g = eq(x[0] + 2 * x[1] + 2 * x[2] - x[3])
    f = 2 - x[0] * x[1] * x[2]
    return dict(n=4, f=f, g=g, lbx=[0] * 4, ubx=[1, 1, 1, 2], x0=[2] * 4)


@problem("hs042", "equality", 28 - 10 * S2)
def _(x):
    f = sum((x[i] - (i + 1)) ** 2 for i in range(4))
    return dict(n=4, f=f, g=eq(x[0] - 2, x[2] ** 2 + x[3] ** 2 - 2), x0=[1] * 4)


@problem("hs043", "inequality", -44.0)
def _(x):
    a, b, c, d = x[0], x[1], x[2], x[3]
    f = a**2 + b**2 + 2 * c**2 + d**2 - 5 * a - 5 * b - 21 * c + 7 * d
    g = ge(
        8 - a**2 - b**2 - c**2 - d**2 - a + b - c + d,
        10 - a**2 - 2 * b**2 - c**2 - 2 * d**2 + a + d,
        5 - 2 * a**2 - b**2 - c**2 - 2 * a + b + d,
    )
    return dict(n=4, f=f, g=g, x0=[0] * 4)


@problem("hs044", "inequality", -15.0)
def _(x):
    a, b, c, d = x[0], x[1], x[2], x[3]
    f = a - b - c - a * c + a * d + b * c - b * d
    g = ge(8 - a - 2 * b, 12 - 4 * a - b, 12 - 3 * a - 4 * b, 8 - 2 * c - d, 8 - c - 2 * d, 5 - c - d)
    return dict(n=4, f=f, g=g, lbx=[0] * 4, x0=[0] * 4)


@problem("hs045", "bounds", 1.0)
def _(x):
    f = 2 - x[0] * x[1] * x[2] * x[3] * x[4] / 120
    return dict(n=5, f=f, lbx=[0] * 5, ubx=[1, 2, 3, 4, 5], x0=[2] * 5)


@problem("hs046", "equality", 0.0)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[2] - 1) ** 2 + (x[3] - 1) ** 4 + (x[4] - 1) ** 6
    g = eq(x[0] ** 2 * x[3] + ca.sin(x[3] - x[4]) - 1, x[1] + x[2] ** 4 * x[3] ** 2 - 2)
    return dict(n=5, f=f, g=g, x0=[0.5 * S2, 1.75, 0.5, 2, 2])


@problem("hs047", "equality", 0.0)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[1] - x[2]) ** 3 + (x[2] - x[3]) ** 4 + (x[3] - x[4]) ** 4
    g = eq(x[0] + x[1] ** 2 + x[2] ** 3 - 3, x[1] - x[2] ** 2 + x[3] - 1, x[0] * x[4] - 1)
    return dict(n=5, f=f, g=g, x0=[2, S2, -1, 2 - S2, 0.5])


@problem("hs048", "equality", 0.0)
def _(x):
    f = (x[0] - 1) ** 2 + (x[1] - x[2]) ** 2 + (x[3] - x[4]) ** 2
    g = eq(sum(x[i] for i in range(5)) - 5, x[2] - 2 * (x[3] + x[4]) + 3)
    return dict(n=5, f=f, g=g, x0=[3, 5, -3, 2, -2])


@problem("hs049", "equality", 0.0)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[2] - 1) ** 2 + (x[3] - 1) ** 4 + (x[4] - 1) ** 6
    g = eq(x[0] + x[1] + x[2] + 4 * x[3] - 7, x[2] + 5 * x[4] - 6)
    return dict(n=5, f=f, g=g, x0=[10, 7, 2, -3, 0.8])


@problem("hs050", "equality", 0.0)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[1] - x[2]) ** 2 + (x[2] - x[3]) ** 4 + (x[3] - x[4]) ** 2
    g = eq(*[x[i] + 2 * x[i + 1] + 3 * x[i + 2] - 6 for i in range(3)])
    return dict(n=5, f=f, g=g, x0=[35, -31, 11, 5, -5])


# ---------------------------------------------------------------- HS051-HS066
@problem("hs051", "equality", 0.0)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[1] + x[2] - 2) ** 2 + (x[3] - 1) ** 2 + (x[4] - 1) ** 2
    g = eq(x[0] + 3 * x[1] - 4, x[2] + x[3] - 2 * x[4], x[1] - x[4])
    return dict(n=5, f=f, g=g, x0=[2.5, 0.5, 2, -1, 0.5])


def hs052_053(x, hs053):
    """HS052: (4 x1 - x2)^2 + ...; HS053: HS051's objective with HS052's constraints and a box."""
    first = (x[0] - x[1]) if hs053 else (4 * x[0] - x[1])
    f = first**2 + (x[1] + x[2] - 2) ** 2 + (x[3] - 1) ** 2 + (x[4] - 1) ** 2
    g = eq(x[0] + 3 * x[1], x[2] + x[3] - 2 * x[4], x[1] - x[4])
    d = dict(n=5, f=f, g=g, x0=[2] * 5)
    if hs053:
        d.update(lbx=[-10] * 5, ubx=[10] * 5)
    return d


problem("hs052", "equality", 1859 / 349)(lambda x: hs052_053(x, False))
problem("hs053", "equality", 176 / 43)(lambda x: hs052_053(x, True))


@problem("hs055", "equality", 19 / 3)
def _(x):
    f = x[0] + 2 * x[1] + 4 * x[4] + ca.exp(x[0] * x[3])
    g = eq(
        x[0] + 2 * x[1] + 5 * x[4] - 6,
        x[0] + x[1] + x[2] - 3,
        x[3] + x[4] + x[5] - 2,
        x[0] + x[3] - 1,
        x[1] + x[4] - 2,
        x[2] + x[5] - 2,
    )
    return dict(n=6, f=f, g=g, lbx=[0] * 6, ubx=[1, INF, INF, 1, INF, INF], x0=[1, 2, 0, 0, 0, 2])


@problem("hs056", "equality", -3.456)
def _(x):
    s2 = lambda v: ca.sin(v) ** 2
    g = eq(
        x[0] - 4.2 * s2(x[3]),
        x[1] - 4.2 * s2(x[4]),
        x[2] - 4.2 * s2(x[5]),
        x[0] + 2 * x[1] + 2 * x[2] - 7.2 * s2(x[6]),
    )
    a = math.asin(math.sqrt(1 / 4.2))
    b = math.asin(math.sqrt(5 / 7.2))
    return dict(n=7, f=-x[0] * x[1] * x[2], g=g, x0=[1, 1, 1, a, a, a, b])


HS057_DATA = [
    (8, 0.49), (8, 0.49), (10, 0.48), (10, 0.47), (10, 0.48), (10, 0.47), (12, 0.46),
    (12, 0.46), (12, 0.45), (12, 0.43), (14, 0.45), (14, 0.43), (14, 0.43), (16, 0.44),
    (16, 0.43), (16, 0.43), (18, 0.46), (18, 0.45), (20, 0.42), (20, 0.42), (20, 0.43),
    (22, 0.41), (22, 0.41), (22, 0.40), (24, 0.42), (24, 0.40), (24, 0.40), (26, 0.41),
    (26, 0.40), (26, 0.41), (28, 0.41), (28, 0.40), (30, 0.40), (30, 0.40), (30, 0.38),
    (32, 0.41), (32, 0.40), (34, 0.40), (36, 0.41), (36, 0.38), (38, 0.40), (38, 0.40),
    (40, 0.39), (42, 0.39),
]


@problem("hs057", "inequality", 0.02845966972)
def _(x):
    f = sum((b - x[0] - (0.49 - x[0]) * ca.exp(-x[1] * (a - 8))) ** 2 for a, b in HS057_DATA)
    g = ge(0.49 * x[1] - x[0] * x[1] - 0.09)
    return dict(n=2, f=f, g=g, lbx=[0.4, -4], x0=[0.42, 5])


@problem("hs060", "equality", 0.0325682002)
def _(x):
    f = (x[0] - 1) ** 2 + (x[0] - x[1]) ** 2 + (x[1] - x[2]) ** 4
    g = eq(x[0] * (1 + x[1] ** 2) + x[2] ** 4 - 4 - 3 * S2)
    return dict(n=3, f=f, g=g, lbx=[-10] * 3, ubx=[10] * 3, x0=[2, 2, 2])


@problem("hs061", "equality", -143.6461422)
def _(x):
    f = 4 * x[0] ** 2 + 2 * x[1] ** 2 + 2 * x[2] ** 2 - 33 * x[0] + 16 * x[1] - 24 * x[2]
    g = eq(3 * x[0] - 2 * x[1] ** 2 - 7, 4 * x[0] - x[2] ** 2 - 11)
    return dict(n=3, f=f, g=g, x0=[0, 0, 0])


@problem("hs062", "equality", -26272.51448)
def _(x):
    a, b, c = x[0], x[1], x[2]
    f = -32.174 * (
        255 * ca.log((a + b + c + 0.03) / (0.09 * a + b + c + 0.03))
        + 280 * ca.log((b + c + 0.03) / (0.07 * b + c + 0.03))
        + 290 * ca.log((c + 0.03) / (0.13 * c + 0.03))
    )
    return dict(n=3, f=f, g=eq(a + b + c - 1), lbx=[0] * 3, ubx=[1] * 3, x0=[0.7, 0.2, 0.1])


@problem("hs063", "equality", 961.7151721)
def _(x):
    a, b, c = x[0], x[1], x[2]
    f = 1000 - a**2 - 2 * b**2 - c**2 - a * b - a * c
    g = eq(8 * a + 14 * b + 7 * c - 56, a**2 + b**2 + c**2 - 25)
    return dict(n=3, f=f, g=g, lbx=[0] * 3, x0=[2, 2, 2])


@problem("hs064", "inequality", 6299.842428)
def _(x):
    a, b, c = x[0], x[1], x[2]
    f = 5 * a + 50000 / a + 20 * b + 72000 / b + 10 * c + 144000 / c
    g = ge(1 - 4 / a - 32 / b - 120 / c)
    return dict(n=3, f=f, g=g, lbx=[1e-5] * 3, x0=[1, 1, 1])


@problem("hs065", "inequality", 0.9535288567)
def _(x):
    f = (x[0] - x[1]) ** 2 + (x[0] + x[1] - 10) ** 2 / 9 + (x[2] - 5) ** 2
    g = ge(48 - x[0] ** 2 - x[1] ** 2 - x[2] ** 2)
    return dict(n=3, f=f, g=g, lbx=[-4.5, -4.5, -5], ubx=[4.5, 4.5, 5], x0=[-5, 5, 0])


@problem("hs066", "inequality", 0.5181632741)
def _(x):
    g = ge(x[1] - ca.exp(x[0]), x[2] - ca.exp(x[1]))
    f = 0.2 * x[2] - 0.8 * x[0]
    return dict(n=3, f=f, g=g, lbx=[0] * 3, ubx=[100, 100, 10], x0=[0, 1.05, 2.9])


# ---------------------------------------------------------------- HS071-HS080
@problem("hs071", "mixed", 17.0140173)
def _(x):
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]
    g = [(x[0] * x[1] * x[2] * x[3], 25, INF)] + [(sum(x[i] ** 2 for i in range(4)), 40, 40)]
    return dict(n=4, f=f, g=g, lbx=[1] * 4, ubx=[5] * 4, x0=[1, 5, 5, 1])


@problem("hs072", "inequality", 727.67937)
def _(x):
    g = ge(
        0.0401 - 4 / x[0] - 2.25 / x[1] - 1 / x[2] - 0.25 / x[3],
        0.010085 - 0.16 / x[0] - 0.36 / x[1] - 0.64 / x[2] - 0.64 / x[3],
    )
    f = 1 + x[0] + x[1] + x[2] + x[3]
    return dict(n=4, f=f, g=g, lbx=[0.001] * 4, ubx=[(5 - i) * 1e5 for i in range(1, 5)], x0=[1] * 4)


@problem("hs073", "mixed", 29.894378)
def _(x):
    a, b, c, d = x[0], x[1], x[2], x[3]
    f = 24.55 * a + 26.75 * b + 39 * c + 40.5 * d
    q = 0.28 * a**2 + 0.19 * b**2 + 20.5 * c**2 + 0.62 * d**2
    g = ge(2.3 * a + 5.6 * b + 11.1 * c + 1.3 * d - 5, 12 * a + 11.9 * b + 41.8 * c + 52.1 * d - 21 - 1.645 * ca.sqrt(q))
    g += eq(a + b + c + d - 1)
    return dict(n=4, f=f, g=g, lbx=[0] * 4, x0=[1] * 4)


@problem("hs074", "mixed", 5126.4981)
def _(x):
    f = 3 * x[0] + 1e-6 * x[0] ** 3 + 2 * x[1] + 2e-6 / 3 * x[1] ** 3
    g = ge(x[3] - x[2] + 0.55, x[2] - x[3] + 0.55) + eq(
        1000 * ca.sin(-x[2] - 0.25) + 1000 * ca.sin(-x[3] - 0.25) + 894.8 - x[0],
        1000 * ca.sin(x[2] - 0.25) + 1000 * ca.sin(x[2] - x[3] - 0.25) + 894.8 - x[1],
        1000 * ca.sin(x[3] - 0.25) + 1000 * ca.sin(x[3] - x[2] - 0.25) + 1294.8,
    )
    return dict(n=4, f=f, g=g, lbx=[0, 0, -0.55, -0.55], ubx=[1200, 1200, 0.55, 0.55], x0=[0] * 4)


@problem("hs076", "inequality", -103 / 22)
def _(x):
    a, b, c, d = x[0], x[1], x[2], x[3]
    f = a**2 + 0.5 * b**2 + c**2 + 0.5 * d**2 - a * c + c * d - a - 3 * b + c - d
    g = ge(5 - a - 2 * b - c - d, 4 - 3 * a - b - 2 * c + d, b + 4 * c - 1.5)
    return dict(n=4, f=f, g=g, lbx=[0] * 4, x0=[0.5] * 4)


@problem("hs077", "equality", 0.24150513)
def _(x):
    f = (x[0] - 1) ** 2 + (x[0] - x[1]) ** 2 + (x[2] - 1) ** 2 + (x[3] - 1) ** 4 + (x[4] - 1) ** 6
    g = eq(x[0] ** 2 * x[3] + ca.sin(x[3] - x[4]) - 2 * S2, x[1] + x[2] ** 4 * x[3] ** 2 - 8 - S2)
    return dict(n=5, f=f, g=g, x0=[2] * 5)


def hs078_constraints(x):
    return eq(
        sum(x[i] ** 2 for i in range(5)) - 10,
        x[1] * x[2] - 5 * x[3] * x[4],
        x[0] ** 3 + x[1] ** 3 + 1,
    )


@problem("hs078", "equality", -2.91970041)
def _(x):
    f = x[0] * x[1] * x[2] * x[3] * x[4]
    return dict(n=5, f=f, g=hs078_constraints(x), x0=[-2, 1.5, 2, -1, -1])


@problem("hs079", "equality", 0.0787768209)
def _(x):
    f = (x[0] - 1) ** 2 + (x[0] - x[1]) ** 2 + (x[1] - x[2]) ** 2 + (x[2] - x[3]) ** 4 + (x[3] - x[4]) ** 4
    g = eq(
        x[0] + x[1] ** 2 + x[2] ** 3 - 2 - 3 * S2,
        x[1] - x[2] ** 2 + x[3] + 2 - 2 * S2,
        x[0] * x[4] - 2,
    )
    return dict(n=5, f=f, g=g, x0=[2] * 5)


HS080_BOX = dict(lbx=[-2.3, -2.3, -3.2, -3.2, -3.2], ubx=[2.3, 2.3, 3.2, 3.2, 3.2])


@problem("hs080", "equality", 0.0539498478)
def _(x):
    f = ca.exp(x[0] * x[1] * x[2] * x[3] * x[4])
    return dict(n=5, f=f, g=hs078_constraints(x), x0=[-2, 2, 2, -1, -1], **HS080_BOX)


# ---------------------------------------------------------------- HS081-HS118
@problem("hs081", "equality", 0.0539498478)
def _(x):
    f = ca.exp(x[0] * x[1] * x[2] * x[3] * x[4]) - 0.5 * (x[0] ** 3 + x[1] ** 3 + 1) ** 2
    return dict(n=5, f=f, g=hs078_constraints(x), x0=[-2, 2, 2, -1, -1], **HS080_BOX)


@problem("hs083", "inequality", -30665.53867)
def _(x):
    x1, x2, x3, x4, x5 = (x[i] for i in range(5))
    f = 5.3578547 * x3**2 + 0.8356891 * x1 * x5 + 37.293239 * x1 - 40792.141
    g = [
        (85.334407 + 0.0056858 * x2 * x5 + 0.0006262 * x1 * x4 - 0.0022053 * x3 * x5, 0, 92),
        (80.51249 + 0.0071317 * x2 * x5 + 0.0029955 * x1 * x2 + 0.0021813 * x3**2, 90, 110),
        (9.300961 + 0.0047026 * x3 * x5 + 0.0012547 * x1 * x3 + 0.0019085 * x3 * x4, 20, 25),
    ]
    return dict(n=5, f=f, g=g, lbx=[78, 33, 27, 27, 27], ubx=[102, 45, 45, 45, 45], x0=[78, 33, 27, 27, 27])


@problem("hs093", "inequality", 135.075961)
def _(x):
    x1, x2, x3, x4, x5, x6 = (x[i] for i in range(6))
    s, t = x1 + x2 + x3, x1 + 1.57 * x2 + x4
    f = 0.0204 * x1 * x4 * s + 0.0187 * x2 * x3 * t + 0.0607 * x1 * x4 * x5**2 * s + 0.0437 * x2 * x3 * x6**2 * t
    g = ge(0.001 * x1 * x2 * x3 * x4 * x5 * x6 - 2.07, 1 - 0.00062 * x1 * x4 * x5**2 * s - 0.00058 * x2 * x3 * x6**2 * t)
    return dict(n=6, f=f, g=g, lbx=[0] * 6, x0=[5.54, 4.4, 12.02, 11.82, 0.702, 0.852])


@problem("hs100", "inequality", 680.6300573)
def _(x):
    x1, x2, x3, x4, x5, x6, x7 = (x[i] for i in range(7))
    f = (x1 - 10) ** 2 + 5 * (x2 - 12) ** 2 + x3**4 + 3 * (x4 - 11) ** 2 + 10 * x5**6 + 7 * x6**2 + x7**4 - 4 * x6 * x7 - 10 * x6 - 8 * x7
    g = ge(
        127 - 2 * x1**2 - 3 * x2**4 - x3 - 4 * x4**2 - 5 * x5,
        282 - 7 * x1 - 3 * x2 - 10 * x3**2 - x4 + x5,
        196 - 23 * x1 - x2**2 - 6 * x6**2 + 8 * x7,
        -4 * x1**2 - x2**2 + 3 * x1 * x2 - 2 * x3**2 - 5 * x6 + 11 * x7,
    )
    return dict(n=7, f=f, g=g, x0=[1, 2, 0, 4, 0, 1, 1])


@problem("hs104", "inequality", 3.9511634396)
def _(x):
    x1, x2, x3, x4, x5, x6, x7, x8 = (x[i] for i in range(8))
    f = 0.4 * x1**0.67 * x7**-0.67 + 0.4 * x2**0.67 * x8**-0.67 + 10 - x1 - x2
    g = ge(
        1 - 0.0588 * x5 * x7 - 0.1 * x1,
        1 - 0.0588 * x6 * x8 - 0.1 * x1 - 0.1 * x2,
        1 - 4 * x3 / x5 - 2 * x3**-0.71 / x5 - 0.0588 * x3**-1.3 * x7,
        1 - 4 * x4 / x6 - 2 * x4**-0.71 / x6 - 0.0588 * x4**-1.3 * x8,
    ) + [(f, 1, 4.2)]
    return dict(n=8, f=f, g=g, lbx=[0.1] * 8, ubx=[10] * 8, x0=[6, 3, 0.4, 0.2, 6, 6, 1, 0.5])


@problem("hs108", "inequality", -S3 / 2)
def _(x):
    x1, x2, x3, x4, x5, x6, x7, x8, x9 = (x[i] for i in range(9))
    f = -0.5 * (x1 * x4 - x2 * x3 + x3 * x9 - x5 * x9 + x5 * x8 - x6 * x7)
    g = ge(
        1 - x3**2 - x4**2,
        1 - x9**2,
        1 - x5**2 - x6**2,
        1 - x1**2 - (x2 - x9) ** 2,
        1 - (x1 - x5) ** 2 - (x2 - x6) ** 2,
        1 - (x1 - x7) ** 2 - (x2 - x8) ** 2,
        1 - (x3 - x5) ** 2 - (x4 - x6) ** 2,
        1 - (x3 - x7) ** 2 - (x4 - x8) ** 2,
        1 - x7**2 - (x8 - x9) ** 2,
        x1 * x4 - x2 * x3,
        x3 * x9,
        -x5 * x9,
        x5 * x8 - x6 * x7,
    )
    return dict(n=9, f=f, g=g, lbx=[-INF] * 8 + [0], x0=[1] * 9)


@problem("hs110", "bounds", -45.77846971)
def _(x):
    prod = 1
    for i in range(10):
        prod = prod * x[i]
    f = sum(ca.log(x[i] - 2) ** 2 + ca.log(10 - x[i]) ** 2 for i in range(10)) - prod**0.2
    return dict(n=10, f=f, lbx=[2.001] * 10, ubx=[9.999] * 10, x0=[9] * 10)


HS112_C = [-6.089, -17.164, -34.054, -5.914, -24.721, -14.986, -24.100, -10.708, -26.662, -22.179]


@problem("hs112", "equality", -47.76109026)
def _(x):
    s = sum(x[j] for j in range(10))
    f = sum(x[j] * (HS112_C[j] + ca.log(x[j] / s)) for j in range(10))
    g = eq(
        x[0] + 2 * x[1] + 2 * x[2] + x[5] + x[9] - 2,
        x[3] + 2 * x[4] + x[5] + x[6] - 1,
        x[2] + x[6] + x[7] + 2 * x[8] + x[9] - 1,
    )
    return dict(n=10, f=f, g=g, lbx=[1e-6] * 10, x0=[0.1] * 10)


@problem("hs113", "inequality", 24.3062091)
def _(x):
    x1, x2, x3, x4, x5, x6, x7, x8, x9, x10 = (x[i] for i in range(10))
    f = (
        x1**2 + x2**2 + x1 * x2 - 14 * x1 - 16 * x2 + (x3 - 10) ** 2 + 4 * (x4 - 5) ** 2 + (x5 - 3) ** 2
        + 2 * (x6 - 1) ** 2 + 5 * x7**2 + 7 * (x8 - 11) ** 2 + 2 * (x9 - 10) ** 2 + (x10 - 7) ** 2 + 45
    )
    g = ge(
        105 - 4 * x1 - 5 * x2 + 3 * x7 - 9 * x8,
        -10 * x1 + 8 * x2 + 17 * x7 - 2 * x8,
        8 * x1 - 2 * x2 - 5 * x9 + 2 * x10 + 12,
        -3 * (x1 - 2) ** 2 - 4 * (x2 - 3) ** 2 - 2 * x3**2 + 7 * x4 + 120,
        -5 * x1**2 - 8 * x2 - (x3 - 6) ** 2 + 2 * x4 + 40,
        -0.5 * (x1 - 8) ** 2 - 2 * (x2 - 4) ** 2 - 3 * x5**2 + x6 + 30,
        -(x1**2) - 2 * (x2 - 2) ** 2 + 2 * x1 * x2 - 14 * x5 + 6 * x6,
        3 * x1 - 6 * x2 - 12 * (x9 - 8) ** 2 + 7 * x10,
    )
    return dict(n=10, f=f, g=g, x0=[2, 3, 5, 5, 1, 2, 7, 3, 6, 10])


@problem("hs114", "mixed", -1768.80696)
def _(x):
    x1, x2, x3, x4, x5, x6, x7, x8, x9, x10 = (x[i] for i in range(10))
    a, b = 0.99, 0.9
    f = 5.04 * x1 + 0.035 * x2 + 10 * x3 + 3.36 * x5 - 0.063 * x4 * x7
    r = 1.12 * x1 + 0.13167 * x1 * x8 - 0.00667 * x1 * x8**2
    o = 57.425 + 1.098 * x8 - 0.038 * x8**2 + 0.325 * x6
    g = ge(
        35.82 - 0.222 * x10 - b * x9,
        -133 + 3 * x7 - a * x10,
        -35.82 + 0.222 * x10 + x9 / b,
        133 - 3 * x7 + x10 / a,
        r - a * x4,
        o - a * x7,
        -r + x4 / a,
        -o + x7 / a,
    ) + eq(1.22 * x4 - x1 - x5, 98000 * x3 / (x4 * x9 + 1000 * x3) - x6, (x2 + x5) / x1 - x8)
    lbx = [1e-5] * 5 + [85, 90, 3, 1.2, 145]
    ubx = [2000, 16000, 120, 5000, 2000, 93, 95, 12, 4, 162]
    return dict(n=10, f=f, g=g, lbx=lbx, ubx=ubx, x0=[1745, 12000, 110, 3048, 1974, 89.2, 92.8, 8, 3.6, 145])


@problem("hs118", "inequality", 664.82045)
def _(x):
    f = 0
    for k in range(5):
        p, q, r = x[3 * k], x[3 * k + 1], x[3 * k + 2]
        f = f + 2.3 * p + 0.0001 * p**2 + 1.7 * q + 0.0001 * q**2 + 2.2 * r + 0.00015 * r**2
    g = []
    for j in range(1, 5):
        for i, top in enumerate((13, 14, 13)):
            g.append((x[3 * j + i] - x[3 * (j - 1) + i] + 7, 0, top))
    for k, demand in enumerate((60, 50, 70, 85, 100)):
        g.append((x[3 * k] + x[3 * k + 1] + x[3 * k + 2], demand, INF))
    lbx = [8, 43, 3] + [0] * 12
    ubx = [21, 57, 16] + [90, 120, 60] * 4
    return dict(n=15, f=f, g=g, lbx=lbx, ubx=ubx, x0=[20, 55, 15] + [20, 60, 20] * 4)


# ---------------------------------------------------------------- driver
def option_value(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def solve(name, extra=()):
    kind, f_star, build = PROBLEMS[name]
    x = ca.SX.sym("x", 64)  # more than any problem needs; trimmed to n below
    spec = build(x)
    n = spec["n"]
    xs = x[:n]
    f = spec["f"]
    rows = spec.get("g", [])
    g = ca.vertcat(*[r[0] for r in rows]) if rows else ca.SX(0, 1)
    nlp = {"x": xs, "f": f, "g": g}
    opts = {"ipopt.print_level": 0, "ipopt.tol": 1e-8, "print_time": False, "ipopt.sb": "yes"}
    for key, value in extra:
        opts["ipopt." + key] = option_value(value)
    solver = ca.nlpsol("solver", "ipopt", nlp, opts)
    lbx = spec.get("lbx", [-INF] * n)
    ubx = spec.get("ubx", [INF] * n)
    args = dict(x0=spec["x0"], lbx=lbx, ubx=ubx)
    if rows:
        args.update(lbg=[r[1] for r in rows], ubg=[r[2] for r in rows])
    f0 = float(ca.Function("f0", [xs], [f])(spec["x0"]))
    sol = solver(**args)
    stats = solver.stats()
    f_final = float(sol["f"])
    x_final = [float(v) for v in sol["x"].full().ravel()]
    viol = 0.0
    for i in range(n):
        viol = max(viol, lbx[i] - x_final[i], x_final[i] - ubx[i])
    if rows:
        gv = sol["g"].full().ravel()
        for (_, lo, hi), v in zip(rows, gv):
            viol = max(viol, lo - v, v - hi)
    if f_star == 0.0:
        matches = abs(f_final) <= 1e-8
    else:
        matches = abs(f_final - f_star) <= 1e-6 * abs(f_star)
    return {
        "kind": kind,
        "n": n,
        "m": len(rows),
        "f_start": f0,
        "f_star": f_star,
        "status": stats["return_status"],
        "success": bool(stats["success"]),
        "iterations": int(stats["iter_count"]),
        "f_final": f_final,
        "x_final": x_final,
        "violation": max(viol, 0.0),
        "matches_f_star": bool(matches),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", help="comma-separated problem names")
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--out", default=os.path.join(here, "ipopt_reference.json"))
    parser.add_argument("--option", action="append", default=[], metavar="NAME=VALUE")
    args = parser.parse_args()
    extra = [tuple(o.split("=", 1)) for o in args.option]
    names = sorted(PROBLEMS) if not args.only else args.only.split(",")
    results = {}
    for name in names:
        r = solve(name, extra)
        results[name] = r
        flag = "ok " if r["matches_f_star"] else "MISMATCH"
        print(f"{name:6} {r['kind']:10} {r['status']:28} it {r['iterations']:4}  f {r['f_final']:.10g}  f* {r['f_star']:.10g}  {flag}")
    meta = {
        "solver": "IPOPT via casadi " + ca.__version__ + " (MUMPS), defaults except print_level 0, tol 1e-8"
        + "".join(f", {k} {v}" for k, v in extra),
        "source": "Hock & Schittkowski 1981, transcribed independently of src/models/hs",
        "match_rule": "|f - f*| <= 1e-6 |f*| (1e-8 absolute when f* = 0)",
    }
    if args.only:
        json.dump({"meta": meta, "problems": results}, sys.stdout, indent=1)
        return
    with open(args.out, "w") as fh:
        json.dump({"meta": meta, "problems": results}, fh, indent=1, sort_keys=True)
        fh.write("\n")
    bad = [k for k, v in results.items() if not v["matches_f_star"]]
    print(f"{len(results) - len(bad)}/{len(results)} match f*; mismatches: {', '.join(bad) or 'none'}")


if __name__ == "__main__":
    main()
