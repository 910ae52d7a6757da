"""The wheel's ``stride`` command against the Rust binary: same .sol, same exit codes."""

from __future__ import annotations

import os
import subprocess

import stride


def run(cmd, cwd, env=None):
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env, timeout=300)


def test_executable_is_the_installed_command():
    path = stride.executable()
    assert os.path.isabs(path) and os.access(path, os.X_OK)
    out = subprocess.run([path, "-v"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0
    assert out.stdout.startswith(f"stride {stride.__version__} (AMPL solver interface)")


def test_ampl_sol_file_equals_the_rust_binarys(tmp_path, nl_copy, rust_binary):
    for name in ["hs071", "hs035max", "rosenbrock100"]:
        ours = nl_copy(name, tmp_path / "wheel")
        theirs = nl_copy(name, tmp_path / "rust")
        a = run([stride.executable(), ours.stem, "-AMPL", "print_level=0"], ours.parent)
        b = run([rust_binary, theirs.stem, "-AMPL", "print_level=0"], theirs.parent)
        assert a.returncode == b.returncode == 0, (a.stderr, b.stderr)
        assert a.stdout == b.stdout
        sol_a = ours.with_suffix(".sol").read_text()
        sol_b = theirs.with_suffix(".sol").read_text()
        assert sol_a == sol_b, name


def test_exit_codes_match_the_rust_binary(tmp_path, nl_copy, rust_binary):
    nl = nl_copy("hs071")
    cases = [
        [nl.stem, "-AMPL", "max_iter=abc"],  # bad option: a .sol with solve_result_num, exit 0
        ["missing", "-AMPL"],  # unreadable .nl: exit 2, no .sol
        ["solve", "--starts", "0"],  # bad usage: exit 2
        ["no-such-subcommand"],
        ["-="],  # the option list
    ]
    for args in cases:
        a = run([stride.executable(), *args], nl.parent)
        sol_a = nl.with_suffix(".sol").read_text() if nl.with_suffix(".sol").exists() else None
        b = run([rust_binary, *args], nl.parent)
        sol_b = nl.with_suffix(".sol").read_text() if nl.with_suffix(".sol").exists() else None
        assert a.returncode == b.returncode, (args, a.stderr, b.stderr)
        assert a.stdout == b.stdout, args
        assert a.stderr == b.stderr, args
        assert sol_a == sol_b, args
    bad = run([stride.executable(), nl.stem, "-AMPL", "max_iter=abc"], nl.parent)
    assert bad.returncode == 0 and "max_iter" in bad.stderr
    missing = run([stride.executable(), "missing", "-AMPL"], nl.parent)
    assert missing.returncode == 2 and not (nl.parent / "missing.sol").exists()


def test_stride_options_environment_reaches_the_command(tmp_path, nl_copy):
    nl = nl_copy("hs071")
    env = dict(os.environ, stride_options="max_iter=1 print_level=0")
    out = run([stride.executable(), nl.stem, "-AMPL"], nl.parent, env=env)
    assert out.returncode == 0
    text = nl.with_suffix(".sol").read_text()
    assert "objno 0 400" in text  # IPOPT's solve_result_num of the iteration limit
