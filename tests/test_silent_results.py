"""Nothing silently wrong (issue 11, items 2 and 3): a trace that stops short is an error unless
kept on purpose, and a shape too flat for a radius has none (an empty cell where the spec
allows one, never NaN or -0).
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pandas as pd
import pytest
from cli_helpers import (
    QUICK,
    one_error_line,
    run_cli,
)

from replicate import Params, SolverSettings, output, solve
from replicate.commands import solve as solve_fig

# ---------------------------------------------------------------- 2. incomplete traces


@pytest.fixture(scope="module")
def stopped_curve():
    """A real traced curve (lambda0 0.05-0.1) relabelled as stopped short of its range."""
    from dataclasses import replace

    from replicate import membrane

    an = membrane.curve(Params(), "lambda0", 0.05, 0.1, SolverSettings(tol=1e-3))
    return replace(an, branch=replace(an.branch, complete=False,
                                      stop_reason="test: the point cap was reached"))


def test_continue_that_stops_short_fails_unless_allow_partial(stopped_curve, tmp_path,
                                                              monkeypatch):
    monkeypatch.setattr("replicate.commands.continue_.membrane.curve",
                        lambda *a, **k: stopped_curve)
    args = ["continue", "--from", "0.05", "--to", "0.1", "--no-stability", *QUICK,
            "--out", str(tmp_path)]
    res = run_cli(args)
    one_error_line(res, 1, "stopped short", "point cap", "--allow-partial")
    assert not list((tmp_path / "data").glob("continue*"))
    res = run_cli([*args, "--allow-partial", "--json"])
    assert res.code == 0, res.err
    result = json.loads(res.out)
    assert result["complete"] is False and result["reason"].startswith("test:")
    assert result["stopped_at"] == pytest.approx(stopped_curve.branch.points[-1].value)
    assert len(res.err) == 1 and res.err[0].startswith("Warning:") and "stopped" in res.err[0]
    record = output.load("continue_lambda0", tmp_path).record
    assert record["result"]["complete"] is False and record["warnings"]


# ---------------------------------------------------------------- 3. no radius without a band


def test_a_flat_membrane_has_no_radius_and_no_negative_zero(tmp_path):
    flat = solve(Params(d0=0.0), settings=SolverSettings(tol=1e-3))
    assert math.isnan(flat.radius_nm) and math.copysign(1.0, flat.length_nm) == 1.0
    res = run_cli(["solve", "--d0", "0", *QUICK, "--out", str(tmp_path), "--json"])
    assert res.code == 0, res.err
    result = json.loads(res.out)
    assert result["radius_nm"] is None and result["length_nm"] == 0.0
    numbers = [v for v in result.values() if isinstance(v, float)]
    assert not [v for v in numbers if v == 0.0 and math.copysign(1.0, v) < 0]  # no -0.0
    assert not re.search(r"(?<![\de.])-0(\.0*)?(?![\d.e])", res.out)
    loaded = output.load("solve", tmp_path)
    assert loaded.record["result"]["radius_nm"] is None
    text = run_cli(["solve", "--d0", "0", *QUICK, "--out", str(tmp_path)]).out
    assert "l = 0.00 nm" in text and "R = none" in text and "-0.00" not in text


def test_the_shallowest_paper_domes_keep_their_radius():
    """The flattest states of the paper's ranges (lambda0 0.1 pN/nm with D0 0.01 1/nm, or with
    kappa 21) are well above the threshold: the figures' radii are unchanged."""
    from replicate.solver import RADIUS_MIN_STEEPNESS

    for p in (Params(lambda0=0.1, d0=0.01), Params(lambda0=0.1, kappa=21.0)):
        sol = solve(p, settings=SolverSettings(tol=1e-3))
        assert sol.max_steepness > 3 * RADIUS_MIN_STEEPNESS
        assert 40 < sol.radius_nm < 75


def test_the_writer_leaves_a_radius_empty_only_where_the_spec_allows_it():
    df = pd.DataFrame({"length_nm": [0.0, 12.0], "radius_nm": [np.nan, 40.0],
                       "converged": [True, True]})
    with pytest.raises(ValueError, match="radius_nm"):
        output.csv_text(df)
    text = output.csv_text(df, sparse=solve_fig.SPEC.sparse_columns)
    assert text.splitlines()[1] == "0,,True"
    with pytest.raises(ValueError, match="length_nm"):
        output.csv_text(df.assign(length_nm=[np.nan, 1.0]), sparse=solve_fig.SPEC.sparse_columns)
    assert output.csv_text(pd.DataFrame({"x": [-0.0]})).splitlines()[1] == "0"
    assert output.number_text(-1e-17) == "0.00" and output.number_text(None) == "none"
