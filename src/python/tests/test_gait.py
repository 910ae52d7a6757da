"""``stride.gait``: the same optimum as ``stride solve --json``, trajectories as arrays."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import stride

CASES = [
    dict(leg="serial", ratio=2.0, speed=0.7, step=0.5, cost="tcot", nodes=20, starts=2),
    dict(leg="symmetric", ratio=4.0, speed=0.5, step=0.5, cost="mcot", nodes=16, starts=1),
]


def cli_args(case):
    return [
        "solve", "--json", "--leg", case["leg"], "--ratio", str(case["ratio"]),
        "--speed", str(case["speed"]), "--step", str(case["step"]), "--cost", case["cost"],
        "--nodes", str(case["nodes"]), "--starts", str(case["starts"]),
    ]


@pytest.mark.parametrize("case", CASES)
def test_cost_equals_stride_solve_json(case, rust_binary):
    out = subprocess.run([rust_binary, *cli_args(case)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    reference = json.loads(out.stdout)
    sol = stride.gait.solve(**case)
    assert sol.success
    assert abs(sol.cost - reference["cost"]) <= 1e-12 * abs(reference["cost"])
    assert sol.result["x"]["values"] == pytest.approx(reference["x"]["values"], rel=1e-12, abs=1e-14)
    assert sol.result["starts_agreed"] == reference["starts_agreed"]
    assert sol.iterations == reference["iterations"]


def test_trajectories_are_arrays_consistent_with_the_problem():
    sol = stride.gait.solve(nodes=20, starts=1)
    n = 21
    assert sol.times.shape == (n,) and sol.states.shape == (n, 4) and sol.forces.shape == (n,)
    assert sol.times[0] == 0.0 and sol.times[-1] == pytest.approx(0.5 / 0.7, rel=1e-14)
    # Periodicity of the step: X(T) = X0 + D and the other states return (eq. 2's constraints).
    np.testing.assert_allclose(sol.states[-1] - sol.states[0], [0.5, 0, 0, 0], atol=1e-7)
    assert np.all(sol.forces >= -1e-8) and np.all(sol.forces <= 3 + 1e-8)
    leg = np.hypot(sol.states[:, 0], sol.states[:, 1])
    assert np.all(leg >= 0.8 - 1e-7) and np.all(leg <= 1 + 1e-7)
    assert sol.torques.shape[0] == 2 and sol.torques.shape[1] == sol.profile["time"].size
    peak = np.max(np.abs(sol.torques), axis=1)
    np.testing.assert_allclose(peak, sol.result["peak_torque"], rtol=1e-12)
    # TCOT = (1/D) ∫ ΓᵀΓ dt: the sampled torques integrate to the cost (trapezoid, 8 per interval).
    t = sol.profile["time"]
    integrand = np.sum(sol.torques**2, axis=0)
    tcot = np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(t)) / 0.5
    assert tcot == pytest.approx(sol.cost, rel=2e-2)


def test_sqp_reaches_the_same_optimum():
    ipm = stride.gait.solve(nodes=12, starts=1)
    sqp = stride.gait.solve(nodes=12, starts=1, method="sqp")
    assert sqp.success and sqp.cost == pytest.approx(ipm.cost, rel=1e-6)


def test_sweep_solves_each_case_once_in_order():
    sols = stride.gait.sweep(legs="serial", ratios=[1.0, 2.0, 1.0], speeds=0.7, nodes=10, starts=1)
    assert [s.result["ratio"] for s in sols] == [1.0, 2.0]
    single = stride.gait.solve(ratio=2.0, nodes=10, starts=1)
    assert sols[1].cost == single.cost


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(leg="tripod"), "leg"),
        (dict(cost="fast"), "cost"),
        (dict(transcription="triple"), "transcription"),
        (dict(starts=0), "starts"),
        (dict(method="newton"), "method"),
        (dict(options={"max_itr": 3}), "max_itr"),
    ],
)
def test_bad_arguments_name_the_argument(kwargs, name):
    with pytest.raises(stride.OptionError, match=name):
        stride.gait.solve(nodes=10, **kwargs)


def test_invalid_problem_raises_model_error():
    with pytest.raises(stride.StrideError):
        stride.gait.solve(speed=-1.0, nodes=10)


def test_sensitivity_equals_stride_solve_and_names_its_parameters(rust_binary):
    """``sensitivity=("ratio", "speed", "step")`` gives the numbers of ``stride solve
    --sensitivity`` (checked against re-solved central differences in the Rust tests); an
    unknown name is an OptionError naming the argument."""
    case = CASES[0]
    args = [*cli_args(case), "--sensitivity", "ratio,speed,step"]
    out = subprocess.run([rust_binary, *args], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    reference = json.loads(out.stdout)["sensitivity"]
    sol = stride.gait.solve(**case, sensitivity=("ratio", "speed", "step"))
    assert set(sol.sensitivity) == {"ratio", "speed", "step"}
    for name in ("ratio", "speed", "step"):
        assert sol.sensitivity[name] == pytest.approx(reference[name], rel=1e-9)
    assert stride.gait.solve(**case).sensitivity == {}
    with pytest.raises(stride.OptionError, match="sensitivity"):
        stride.gait.solve(**case, sensitivity="mass")


def test_design_equals_stride_design_and_its_optimum_is_a_minimum(rust_binary):
    """``stride.gait.design`` finds the ratio of ``stride design --json`` (the same bits); the
    parallel leg's MCOT is symmetric under swapping its links, J*(r) = J*(1/r), so r* = 1 is an
    independent reference, and the re-solves at r*(1 ± 1%) are higher."""
    case = dict(leg="parallel", cost="mcot", speed=0.7, step=0.5, nodes=12, starts=1)
    args = ["design", "--json", "--leg", "parallel", "--cost", "mcot", "--speed", "0.7",
            "--step", "0.5", "--nodes", "12", "--starts", "1"]
    out = subprocess.run([rust_binary, *args], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    reference = json.loads(out.stdout)
    found = stride.gait.design(**case)
    assert found.ratio == reference["ratio"] and found.cost == reference["cost"]
    assert found.solves == reference["solves"] and found.boundary is None
    assert found.ratio == pytest.approx(1.0, abs=1e-5)
    assert found.result["ratio"] == found.ratio and found.result["cost"] == found.cost
    for r in (0.99 * found.ratio, 1.01 * found.ratio):
        assert stride.gait.solve(ratio=r, **case).cost > found.cost
    with pytest.raises(stride.OptionError, match="ratio_min"):
        stride.gait.design(**case, ratio_min=3.0, ratio_max=2.0)
    with pytest.raises(stride.OptionError, match="tolerance"):
        stride.gait.design(**case, tolerance=0.0)
