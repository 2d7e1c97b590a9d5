"""The rotational-weight sweep of issue 21 (cueing.bench.axis_tradeoff)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from cueing.bench.axis_tradeoff import (COMBINED_TARGET, scaled_weights, tradeoff_rows,
                                        worse_axes)
from cueing.bench.washout_table import washout_row
from cueing.platform import Platform
from cueing.washout import washout_params


def test_scaled_weights_multiply_only_the_named_axes():
    base = washout_params("mpc", {})
    w = scaled_weights(("q",), 30.0)
    assert w["weight_w"] == [base.weight_w[0], 30.0 * base.weight_w[1], base.weight_w[2]]
    assert w["weight_cue_w"] == [base.weight_cue_w[0], 30.0 * base.weight_cue_w[1],
                                 base.weight_cue_w[2]]
    one = scaled_weights(("p", "q", "r"), 1.0, {"horizon": 3.0})
    assert one["horizon"] == 3.0
    assert washout_params("mpc", one) == washout_params("mpc", {"horizon": 3.0})


@pytest.mark.parametrize("axes, scale, match", [(("x",), 1.0, r"found \['x'\]"),
                                                (("q",), 0.0, "found 0.0; expected")])
def test_bad_axes_or_scale_are_named(axes, scale, match):
    with pytest.raises(ValueError, match=match):
        scaled_weights(axes, scale)


def test_worse_axes_counts_only_beyond_the_tolerance():
    ref = np.array([1.0, 0.0, 2.0, 0.3, 0.4, 0.0])
    assert worse_axes(ref + 0.004, ref) == []
    assert worse_axes(ref + np.array([0, 0, 0.1, 0, 0.02, 0]), ref) == ["fz", "q"]


def test_the_sweep_on_the_pitch_doublet():
    """Scale 1 is the shipped MPC, row for row; a 30x pitch-rate weight lowers the pitch-rate
    score (the key reaches the solver); the verdict follows the two targets."""
    rows = tradeoff_rows(["pitch_doublet"], ("q",), (1.0, 30.0))
    ref, one, thirty = rows
    assert ref["washout"] == "classical_tuned" and ref["ratio"] == 1.0
    shipped = washout_row(Platform.langley(), "mpc", "mpc", None, "pitch_doublet")
    assert one["score"] == shipped["score"] and one["combined"] == shipped["combined"]
    assert thirty["score"][4] < 0.8 * one["score"][4]
    for r in (one, thirty):
        assert r["ratio"] == pytest.approx(r["combined"] / ref["combined"], rel=1e-12)
        assert r["worse"] == worse_axes(r["score"], ref["score"])
        assert r["meets"] == (not r["worse"] and r["ratio"] <= COMBINED_TARGET)


@pytest.mark.parametrize("module, argv, match", [
    ("axis_tradeoff", ["--profiles", "takeoff,nope"], "found \\['nope'\\]"),
    ("axis_tradeoff", ["--axes", "x"], "found \\['x'\\]"),
    ("washout_table", ["--profiles", "nope"], "found \\['nope'\\]"),
    ("washout_table", ["--washouts", "mpc,foo"], "found \\['foo'\\]"),
    ("score_floor", ["--profiles", ""], "profiles: found \\[''\\]")])
def test_the_bench_commands_refuse_bad_names_before_running(module, argv, match, capsys):
    """A bad name is an argparse error naming it and what is allowed, not a traceback
    after the first profiles have run."""
    import importlib
    mod = importlib.import_module(f"cueing.bench.{module}")
    with pytest.raises(SystemExit) as exit_info:
        mod.main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert re.search(match, err) and "expected" in err
