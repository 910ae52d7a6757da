"""``stride.solve_nl`` against the .sol file of the Rust binary, and its errors."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import stride
from conftest import read_sol


@pytest.mark.parametrize("name", ["hs071", "hs035max", "hs076", "rosenbrock100"])
def test_values_equal_the_rust_binarys_sol_file(name, nl_copy, rust_binary):
    nl = nl_copy(name)
    done = subprocess.run(
        [rust_binary, nl.stem, "-AMPL", "print_level=0"],
        cwd=nl.parent, capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 0, done.stderr
    r = stride.solve_nl(nl, print_level=0)
    x, duals, code = read_sol(nl.with_suffix(".sol"), len(r.x), len(r.duals))
    assert r.success and r.status == "optimal"
    assert r.solve_result_num == code == 0
    # The .sol file prints 17 significant digits: equal values to that precision.
    np.testing.assert_allclose(r.x, x, rtol=1e-15, atol=1e-300)
    np.testing.assert_allclose(r.duals, duals, rtol=1e-15, atol=1e-300)


def test_hs071_published_optimum_and_multipliers(data):
    r = stride.solve_nl(data / "hs071.nl", print_level=0)
    assert r.objective == pytest.approx(17.0140173, abs=1e-7)
    np.testing.assert_allclose(r.x, [1.0, 4.74299963, 3.82114998, 1.37940829], atol=1e-7)
    names = dict(zip(r.constraint_names, r.duals))
    # IPOPT's HS071 multipliers in AMPL's convention (what Pyomo's dual suffix holds).
    assert names["product"] == pytest.approx(0.55229366, abs=1e-7)
    assert names["sphere"] == pytest.approx(-0.16146856, abs=1e-7)
    assert r.variable_names == ["x[0]", "x[1]", "x[2]", "x[3]"] or len(r.variable_names) == 4
    assert r.z_lower[0] > 0.5 and np.all(r.z_lower[1:] < 1e-6)  # x0 at its lower bound 1
    assert r.report["iterations"] == r.iterations > 0
    assert set(r.report) >= {"status", "iterations", "errors", "timings"}
    np.testing.assert_allclose(r.constraints, [25.0, 40.0], rtol=1e-8)


def test_maximisation_reports_the_maximum_and_flips_duals(data):
    lo = stride.solve_nl(data / "hs035.nl", print_level=0)
    hi = stride.solve_nl(data / "hs035max.nl", print_level=0)
    assert lo.objective == pytest.approx(1 / 9, abs=1e-7)
    assert hi.objective == pytest.approx(-1 / 9, abs=1e-7)
    np.testing.assert_allclose(hi.duals, -lo.duals, atol=1e-7)


def test_options_reach_the_solver(data):
    r = stride.solve_nl(data / "hs071.nl", max_iter=2, print_level=0)
    assert r.status == "max_iterations" and not r.success and r.iterations == 2
    sqp = stride.solve_nl(data / "hs071.nl", algorithm="sqp", print_level=0)
    assert sqp.success and sqp.objective == pytest.approx(17.0140173, abs=1e-6)


def test_log_goes_to_python_stdout(data, capsys):
    stride.solve_nl(data / "hs071.nl")
    out = capsys.readouterr().out
    assert "iter" in out and "objective" in out and "EXIT" in out


def test_unknown_option_names_the_option(data):
    with pytest.raises(stride.OptionError, match="max_itr"):
        stride.solve_nl(data / "hs071.nl", max_itr=5)


def test_bad_value_names_the_option(data):
    with pytest.raises(stride.OptionError, match="tol") as e:
        stride.solve_nl(data / "hs071.nl", tol=-1.0)
    assert isinstance(e.value, ValueError)
    with pytest.raises(stride.OptionError, match="mu_strategy"):
        stride.solve_nl(data / "hs071.nl", mu_strategy="sometimes")


def test_malformed_nl_names_the_file_and_line(tmp_path, data):
    lines = (data / "hs071.nl").read_text().splitlines()
    # Corrupt a line of the body: an operator code that does not exist.
    k = next(i for i, line in enumerate(lines) if line.startswith("o"))
    lines[k] = "o9999"
    bad = tmp_path / "broken.nl"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(stride.ModelError) as e:
        stride.solve_nl(bad)
    message = str(e.value)
    assert "broken.nl" in message and f"line {k + 1}" in message


def test_missing_file_raises(tmp_path):
    with pytest.raises(stride.ModelError, match="nothing-here"):
        stride.solve_nl(tmp_path / "nothing-here.nl")
