"""Input is checked before anything is solved (issue 11, items 6 and 10-12): the library's
parameters and settings at construction, every command's options on the command line; each
failure is one line, exit status 2 (bad input) or 1 (a failed result), never a traceback;
random and hostile option values give a whole output set or one line.
"""

from __future__ import annotations

import json
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import (
    ENV,
    QUICK,
    cli_script,
    hidden_leftovers,
    one_error_line,
    run_cli,
    snapshot,
)

from replicate import Params, SolverSettings, output, solve
from replicate.commands import solve as solve_fig
from replicate.model import ParameterError
from replicate.registry import specs

# ---------------------------------------------------------------- 6. the library checks its input


@pytest.mark.parametrize("changes, words", [
    (dict(kappa="42"), ("kappa", "not a number")),
    (dict(kappa=True), ("kappa", "not a number")),
    (dict(kappa=None), ("kappa", "not a number")),
    (dict(lambda0=float("nan")), ("lambda0", "not finite")),
    (dict(r0=1e200), ("r0", "out of range")),
    (dict(r0=1e-3), ("r0", "5 <= r0 <= 1000")),
    (dict(pole_offset=1e-2), ("pole_offset", "0.02 nm")),
    (dict(pole_offset=1e-13), ("pole_offset", "out of range")),
    (dict(r0=100.0, pole_offset=1e-3), ("pole_offset", "0.0002")),
    (dict(model=["published"]), ("model", "unknown")),
])
def test_params_are_checked_at_construction(changes, words):
    with pytest.raises(ParameterError) as err:
        Params(**changes)
    for w in words:
        assert w in str(err.value)


@pytest.mark.parametrize("changes, words", [
    (dict(bc_tol=10), ("bc_tol", "0 < bc_tol < 1")),
    (dict(n_initial=10.5), ("n_initial", "integer")),
    (dict(n_initial=True), ("n_initial", "not a number")),
    (dict(max_nodes=50), ("max_nodes", ">= 400")),
    (dict(tol="1e-3"), ("tol", "not a number")),
    (dict(verify=1), ("verify", "bool")),
    (dict(max_seconds=0), ("max_seconds", "> 0")),
])
def test_solver_settings_are_checked_at_construction(changes, words):
    with pytest.raises(ParameterError) as err:
        SolverSettings(**changes)
    for w in words:
        assert w in str(err.value)


def test_numbers_of_any_real_type_are_accepted_as_floats():
    p = Params(kappa=np.float32(42.0), lambda0=np.int64(0), d0=0)
    assert type(p.kappa) is float and p.lambda0 == 0.0
    assert SolverSettings(n_initial=np.int64(400), max_nodes=1000.0).max_nodes == 1000


def test_results_do_not_depend_on_r0_or_the_pole_offset_inside_the_allowed_ranges():
    """The measured claim behind the ranges (tol 1e-5, dome): at the ends of the allowed r0
    range (same physical coat-edge width and pole radius) and of the pole offset, l, R and E
    agree with the defaults to 1e-6."""
    s = SolverSettings(tol=1e-5)
    ref = solve(Params(lambda0=0.05), settings=s)
    variants = [Params(lambda0=0.05, r0=r0, sharpness=20 * (r0 / 20) ** 2,
                       pole_offset=1e-4 * 20 / r0) for r0 in (5.0, 1000.0)]
    variants += [Params(lambda0=0.05, pole_offset=po) for po in (1e-12, 1e-3)]
    for p in variants:
        sol = solve(p, settings=s)
        for q in ("length_nm", "radius_nm", "energy_pN_nm"):
            assert getattr(sol, q) == pytest.approx(getattr(ref, q), rel=1e-6), (p, q)


# ---------------------------------------------------------------- 10-12. one line, no traceback


@pytest.mark.parametrize("args, code, words", [
    (["bench", "--repeat", "0"], 2, ("--repeat",)),
    (["solve", "--tol", "1e-20"], 2, ("--tol",)),
    (["solve", "--tol", "0.5"], 2, ("--tol",)),
    (["solve", "--lambda0", "1e308"], 2, ("lambda0 = 1e+308", "out of range")),
    (["solve", "--r0", "1"], 2, ("No such option",)),
    (["cusp", "--from", "0.1", "--to", "0.001", "--second-from", "0.01", "--second-to", "0.02"],
     2, ("--from/--to",)),
    (["cusp", "--param", "coat_area", "--to", "2e6", "--second-from", "0.01",
      "--second-to", "0.02"], 2, ("coat_area", "domain_area")),
    (["continue", "--from", "-1"], 2, ("--from",)),
    (["continue", "--from", "0.1", "--to", "0.01"], 2, ("below",)),
    (["continue", "--param", "coat_area", "--to", "2e6"], 2, ("--to", "domain_area")),
    (["fig8", "--dask-timeout", "0"], 2, ("--dask-timeout",)),
])
def test_bad_input_is_one_line_before_any_solve(args, code, words, tmp_path):
    t0 = time.perf_counter()
    one_error_line(run_cli([*args, "--out", str(tmp_path)] if args[0] not in ("bench", "cusp")
                           else args), code, *words)
    assert time.perf_counter() - t0 < 1.0
    assert not list(tmp_path.rglob("*.csv"))


def _number_options() -> list[tuple[str, str]]:
    """(command, option) for every number a command takes: the specs' options, the common
    --tol and the commands the CLI defines itself."""
    out = [(spec.name, o.cli_name or f"--{o.name.replace('_', '-')}") for spec in specs()
           for o in spec.options if o.kind in ("float", "int")]
    out += [(spec.name, "--tol") for spec in specs()]
    out += [("all", "--tol"), ("bench", "--tol"), ("bench", "--repeat"), ("cusp", "--from"),
            ("cusp", "--second-from"), ("cusp", "--kappa"), ("compare", "--rtol")]
    return out


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_every_number_option_refuses_nan_and_infinity(value, tmp_path):
    """No NaN or infinity reaches a computation through any option (click's FloatRange lets
    NaN through): one line naming the option, exit status 2, nothing written."""
    for command, flag in _number_options():
        extra = {"cusp": ["--second-from", "0.01", "--second-to", "0.02"],
                 "compare": [str(tmp_path), str(tmp_path)]}.get(command, [])
        out = [] if command in ("bench", "cusp", "compare") else ["--out", str(tmp_path)]
        res = run_cli([command, *extra, flag, value, *out])  # the last value counts
        one_error_line(res, 2, flag)
    assert not list(tmp_path.rglob("*.csv"))


def test_a_tiny_d0_solves_without_a_zero_division(tmp_path):
    res = run_cli(["solve", "--d0", "1e-300", *QUICK, "--out", str(tmp_path), "--json"])
    assert res.code == 0, res.err
    assert json.loads(res.out)["radius_nm"] is None


def test_an_unexpected_exception_is_one_line_too(tmp_path, monkeypatch):
    def bug(*a, **k):
        raise KeyError("oops")

    monkeypatch.setattr(solve_fig, "equilibrium", bug)
    one_error_line(run_cli(["solve", "--out", str(tmp_path)]), 1, "unexpected KeyError",
                   "REPLICATE_TRACEBACK")


def test_the_bare_command_shows_the_help():
    res = subprocess.run(cli_script(), env=ENV, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and res.stdout.startswith("Usage: replicate")
    assert "Commands:" in res.stdout and not res.stderr


# ---------------------------------------------------------------- property: random options

from hypothesis import HealthCheck, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

HOSTILE = ["-1", "nan", "inf", "-inf", "1e308", "1e400", "abc", "", "1,5"]


def _value(lo: float, hi: float, extra: tuple[str, ...] = (), optional: bool = True
           ) -> st.SearchStrategy[str | None]:
    """An option value: absent (if ``optional``), a number in [lo, hi] (cheap to solve; twice
    as likely) or a hostile string."""
    number = st.floats(lo, hi).map(repr)
    values = [number, number, st.sampled_from(HOSTILE + [*extra])]
    return st.one_of(st.none(), *values) if optional else st.one_of(*values)


PHYSICS = {"--kappa": _value(20.0, 400.0), "--lambda0": _value(0.02, 0.2),
           "--d0": _value(0.0, 0.02, ("1e-300",)), "--coat-area": _value(2e4, 6e4)}
PROPERTY = settings(max_examples=12, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def _check_run(command: str, out: Path, options: dict[str, str | None], name: str) -> None:
    """Run ``command`` with ``options`` into ``out``: exit 0 with a whole set describing these
    options, or exit 1/2 with one stderr line and the folder unchanged."""
    args = [a for k, v in options.items() if v is not None for a in (k, v)]
    before = snapshot(out)
    res = run_cli([command, *QUICK, "--out", str(out), *args])
    if res.code == 0:
        loaded = output.load(name, out)
        params = loaded.record["parameters"]
        for flag, value in options.items():
            key = flag.lstrip("-").replace("-", "_")
            if value is not None and key in params:
                assert params[key] == pytest.approx(float(value)), (flag, value)
        assert loaded.record["result"].get("complete", True) is True
        assert not hidden_leftovers(out)
    else:
        assert res.code in (1, 2), (res.code, res.err)
        assert len(res.err) == 1 and res.err[0].startswith("Error:"), res.err
        assert snapshot(out) == before


@pytest.fixture(scope="module")
def property_out(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("property")
    for cmd in (["solve"], ["continue", "--from", "0.05", "--to", "0.1", "--no-stability"]):
        assert run_cli([*cmd, *QUICK, "--out", str(out)]).code == 0
    return out


@PROPERTY
@given(options=st.fixed_dictionaries(PHYSICS))
@example(options={"--d0": "1e-300"})  # the probes, always tried
@example(options={"--d0": "0", "--lambda0": "0.2"})
@example(options={"--lambda0": "1e308", "--kappa": "0.05"})
def test_random_solve_options_give_a_whole_set_or_one_line(property_out, options):
    _check_run("solve", property_out, options, "solve")


@PROPERTY
@example(options={"--from": "-1", "--to": "0.1"})
@example(options={"--from": "0.1", "--to": "0.001"})
@given(options=st.fixed_dictionaries({
    "--from": _value(0.03, 0.06, optional=False), "--to": _value(0.07, 0.1, optional=False),
    "--kappa": _value(20.0, 100.0)}))
def test_random_continue_options_give_a_whole_set_or_one_line(property_out, options):
    _check_run("continue", property_out, {"--no-stability": None, **options},
               "continue_lambda0")
