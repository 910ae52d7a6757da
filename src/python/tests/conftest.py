"""Shared fixtures: the repository's AMPL fixtures and the Rust binary to compare against."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
DATA = REPO / "tests" / "data" / "ampl"


@pytest.fixture(scope="session")
def data() -> Path:
    """tests/data/ampl of the repository."""
    assert DATA.is_dir(), DATA
    return DATA


@pytest.fixture(scope="session")
def rust_binary() -> str:
    """The Rust ``stride`` binary (``STRIDE_BINARY``, else ``target/release/stride``): the
    independent run the wheel's command and ``solve_nl`` are compared with. CI sets
    ``STRIDE_BINARY``; a missing binary it names is a failure, not a skip."""
    named = os.environ.get("STRIDE_BINARY")
    if named:
        assert os.access(named, os.X_OK), f"STRIDE_BINARY={named} is not an executable"
        return os.path.abspath(named)
    default = REPO / "target" / "release" / "stride"
    if default.is_file():
        return str(default)
    pytest.skip("no Rust stride binary (set STRIDE_BINARY or build target/release/stride)")


@pytest.fixture
def nl_copy(tmp_path, data):
    """Copies a fixture (with its .col/.row) into a temporary folder; returns the .nl path."""

    def copy(name: str, folder: Path | None = None) -> Path:
        folder = folder or tmp_path
        folder.mkdir(parents=True, exist_ok=True)
        for ext in (".nl", ".col", ".row"):
            src = data / f"{name}{ext}"
            if src.exists():
                shutil.copy(src, folder / src.name)
        return folder / f"{name}.nl"

    return copy


def read_sol(path: Path, n: int, m: int) -> tuple[list[float], list[float], int]:
    """(primals, duals, solve_result_num) of an AMPL .sol file written by stride."""
    lines = path.read_text().splitlines()
    at = lines.index("Options")
    objno = next(i for i in range(at, len(lines)) if lines[i].startswith("objno"))
    values = [float(v) for v in lines[objno - (n + m) : objno]]
    return values[m:], values[:m], int(lines[objno].split()[2])
