"""``stride.bench``, ``stride.gradcheck`` and ``stride.paper`` in-process."""

from __future__ import annotations

import json

import pytest

import stride


def test_bench_records_are_checked_dicts():
    records = stride.bench(suite="hs", variants=["ipm", "sqp"], only=["hs071", "hs035"])
    assert len(records) == 4
    assert {(r["problem"], r["variant"]) for r in records} == {
        (p, v) for p in ("hs071", "hs035") for v in ("ipm", "sqp")
    }
    for r in records:
        assert r["solved"] and r["claimed"]
    hs071 = [r for r in records if r["problem"] == "hs071"]
    for r in hs071:
        assert r["objective"] == pytest.approx(17.0140173, abs=1e-6)


def test_bench_errors_name_the_argument():
    with pytest.raises(stride.OptionError, match="suite"):
        stride.bench(suite="nope", variants=["ipm"])
    with pytest.raises(stride.OptionError, match="variants"):
        stride.bench(suite="hs", variants=["ipm:max_itr=3"])
    with pytest.raises(stride.OptionError, match="only"):
        stride.bench(suite="hs", variants=["ipm"], only=["hs999"])


def test_gradcheck_passes_on_exact_derivatives(data):
    report = stride.gradcheck("hs071", sweep=False)
    assert report["flagged"] == 0 and len(report["entries"]) > 0
    nl = stride.gradcheck(data / "hs071.nl", second_order=True, sweep=False)
    assert nl["flagged"] == 0
    assert nl["max_rel_error"] < 1e-6


def test_gradcheck_errors():
    with pytest.raises(stride.OptionError, match="model"):
        stride.gradcheck("no-such-model")
    with pytest.raises(stride.OptionError, match="tol"):
        stride.gradcheck("hs071", tol=5.0)


def test_paper_quick_writes_the_study(tmp_path):
    out = tmp_path / "paper"
    ran = stride.paper(out=out, quick=True)
    assert ran["solves"] > 0 and len(ran["cases"]) > 0
    saved = json.loads((out / "results" / "results.json").read_text())
    assert saved == ran["cases"]
    assert (out / "README.md").is_file()
