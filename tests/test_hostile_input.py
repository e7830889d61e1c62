"""No input reaches a traceback (issue 23, items 2, 5, 6 and 7): every file read back is a
regular file read with a bound and checked against its schema, every option is checked as a
whole before any work, filesystem errors on --out and --cache are one line (exit 2) before the
computation, and exit statuses mean one thing; property-based tests for sidecar shapes and for
every number option of every command.
"""

from __future__ import annotations

import errno
import json
import math
import os
import resource
import shutil
import subprocess
import time
from pathlib import Path

import pytest
from cli_helpers import (
    ENV,
    QUICK,
    cli_script,
    one_error_line,
    run_cli,
    snapshot,
)
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from replicate import output, parallel, phase_grid, pipeline, schemas
from replicate.commands.solve import SPEC as solve_spec
from replicate.model import RANGES
from replicate.registry import specs
from replicate.solver import SolverSettings


def _sidecar(out: Path) -> Path:
    return out / "data" / "solve.json"


# ---------------------------------------------------------------- 2. files read back


@pytest.mark.parametrize("edit, words", [
    (lambda r: {**r, "outputs": []}, ("$.outputs", "list, not object")),
    (lambda r: {k: v for k, v in r.items() if k != "parameters"}, ("no key 'parameters'",)),
    (lambda r: {**r, "result": {**r["result"], "length_nm": "long"}},
     ("$.result.length_nm", "str, not number")),
    (lambda r: {**r, "config": {**r["config"], "solver": 3}}, ("$.config.solver",)),
    (lambda r: {**r, "outputs": {**r["outputs"], "csv": "../../etc/passwd"}},
     ("$.outputs.csv", "not an allowed value")),
    (lambda r: {**r, "digests": {"csv": 42}}, ("$.digests.csv",)),
])
def test_a_sidecar_of_the_wrong_shape_is_one_line_exit_2(previous, edit, words):
    """Valid JSON of the wrong shape was a KeyError/TypeError ("unexpected ..., a bug") on
    main; now the sidecar is checked against its schema before any field is used."""
    side = _sidecar(previous)
    side.write_text(json.dumps(edit(json.loads(side.read_text()))))
    one_error_line(run_cli(["solve", "--replot", "--out", str(previous)]), 2, "solve.json",
                   *words)
    with pytest.raises(output.InvalidOutput, match="solve.json"):
        pipeline.load(solve_spec, previous)
    # compare reads every sidecar's common fields (and none of solve's own): no traceback
    res = run_cli(["compare", str(previous), str(previous), "--no-plots"])
    assert res.code in (0, 2) and not any("unexpected" in e for e in res.err), res.err


def _limited(memory_bytes: int):
    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    return limit


def _fig8_entry(out: Path) -> Path:
    """The cache file of fig8's first boundary at --quick --resolution 2 under ``out``."""
    from replicate.figures import fig8
    from replicate.pipeline import RunConfig

    cfg = RunConfig(options={"resolution": 2}, out=out, settings=SolverSettings(tol=1e-3),
                    quick=True)
    task = phase_grid.boundary_tasks(phase_grid.planes()[:1], 2, cfg.settings)[0]
    return parallel.cache_path(fig8._cache_dir(cfg), task.name)


def test_a_cache_entry_linked_to_dev_zero_is_refused_not_read(tmp_path):
    """On main it was read whole (the process grew to 24 GB); here under a 3 GB address-space
    limit, so main fails with a MemoryError instead of taking the machine down."""
    entry = _fig8_entry(tmp_path)
    entry.parent.mkdir(parents=True)
    entry.symlink_to("/dev/zero")
    t0 = time.perf_counter()
    res = subprocess.run([*cli_script(), "fig8", "--quick", "--resolution", "2", "--out",
                          str(tmp_path)], env=ENV, capture_output=True, text=True, timeout=120,
                         preexec_fn=_limited(3 << 30))
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert res.returncode == 2 and len(lines) == 1, res.stderr
    assert entry.name in lines[0] and "symbolic link" in lines[0]
    assert time.perf_counter() - t0 < 60
    assert entry.is_symlink()  # refused, not replaced


@pytest.mark.parametrize("kind", ["folder", "named pipe"])
def test_a_cache_entry_that_is_not_a_file_is_one_line_exit_2(tmp_path, kind):
    entry = _fig8_entry(tmp_path)
    entry.parent.mkdir(parents=True)
    entry.mkdir() if kind == "folder" else os.mkfifo(entry)
    t0 = time.perf_counter()
    one_error_line(run_cli(["fig8", "--quick", "--resolution", "2", "--out", str(tmp_path)]), 2,
                   "--cache", entry.name)
    assert time.perf_counter() - t0 < 5.0  # before any line is computed


def test_a_cache_record_that_is_too_large_is_not_read_whole(tmp_path):
    """A regular cache file larger than any record is treated as corrupt (recomputed) without
    reading it: a sparse 100 GB file costs nothing here."""
    from replicate.parallel import Task, cached_result

    task = Task("t", (), "k")
    with open(parallel.cache_path(tmp_path, "t"), "wb") as f:
        f.truncate(100 << 30)
    result, why = cached_result(tmp_path, task)
    assert result is None and "larger" in why


def test_a_sidecar_linked_to_dev_zero_is_refused(previous):
    side = _sidecar(previous)
    side.unlink()
    side.symlink_to("/dev/zero")
    one_error_line(run_cli(["solve", "--replot", "--out", str(previous)]), 2, "solve.json",
                   "symbolic link")


# ---------------------------------------------------------------- 5. options and filesystems


def test_a_too_long_or_looping_out_is_one_line_exit_2(tmp_path):
    """ENAMETOOLONG and ELOOP were tracebacks on main ("unexpected OSError")."""
    one_error_line(run_cli(["solve", *QUICK, "--out", str(tmp_path / ("x" * 300))]), 2,
                   "--out", "too long")
    loop = tmp_path / "loop"
    loop.symlink_to(loop)
    one_error_line(run_cli(["solve", *QUICK, "--out", str(loop / "out")]), 2, "--out")


@pytest.mark.parametrize("err", [errno.ENOSPC, errno.EROFS, errno.EDQUOT])
def test_a_full_or_read_only_out_is_one_line_before_the_computation(tmp_path, monkeypatch,
                                                                   err):
    """The probe writes and syncs a small file: a disk that cannot take one fails here (on
    main a full disk passed the check and the run failed after its computation)."""
    real = os.fsync

    def refuse(fd):
        raise OSError(err, os.strerror(err))

    monkeypatch.setattr(os, "fsync", refuse)
    solves = []
    monkeypatch.setattr("replicate.commands.solve.equilibrium",
                        lambda *a, **k: solves.append(1))
    one_error_line(run_cli(["solve", *QUICK, "--out", str(tmp_path)]), 2, "--out",
                   os.strerror(err))
    assert not solves
    monkeypatch.setattr(os, "fsync", real)


@pytest.mark.parametrize("err", [errno.ENOSPC, errno.EROFS])
def test_a_full_or_read_only_cache_is_one_line_before_the_computation(tmp_path, monkeypatch,
                                                                     err):
    cache = tmp_path / "cache"
    real = os.fsync

    def refuse_in_cache(fd):  # only the cache's probe fails; --out is fine
        if os.readlink(f"/proc/self/fd/{fd}").startswith(str(cache)):
            raise OSError(err, os.strerror(err))
        return real(fd)

    monkeypatch.setattr(os, "fsync", refuse_in_cache)
    t0 = time.perf_counter()
    one_error_line(run_cli(["fig8", "--quick", "--resolution", "2", "--cache", str(cache),
                            "--out", str(tmp_path / "out")]), 2, "--cache", os.strerror(err))
    assert time.perf_counter() - t0 < 2.0


def test_a_cache_that_is_a_file_is_one_line_exit_2(tmp_path):
    (tmp_path / "file").write_text("")
    one_error_line(run_cli(["fig8", "--quick", "--cache", str(tmp_path / "file"), "--out",
                            str(tmp_path / "out")]), 2, "--cache")


def test_pull_refuses_a_tip_height_beyond_the_patch_before_solving(tmp_path):
    """`pull --l-max 1e9` ran unbounded on main (here: a 60 s limit it would not meet); the
    patch's reach at the defaults is 3,473 nm (a tube at lambda0 holding the whole patch)."""
    t0 = time.perf_counter()
    res = subprocess.run([*cli_script(), "pull", "--l-max", "1e9", "--out", str(tmp_path)],
                         env=ENV, capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and res.stderr.count("\n") == 1, res.stderr
    assert "l_max = 1000000000.0 nm" in res.stderr and "3473.05 nm" in res.stderr
    assert time.perf_counter() - t0 < 30
    for args in (["--l-min", "-5000"], ["--lambda0", "0"]):
        one_error_line(run_cli(["pull", *args, "--out", str(tmp_path)]), 2, "l_m")


@pytest.mark.parametrize("address", ["tls://127.0.0.1:8786", "wss://h:1", "inproc://x",
                                     "inproc://10.0.0.1/123/1"])
def test_dask_addresses_of_schemes_that_cannot_work_are_refused_before_any_work(address,
                                                                              tmp_path):
    """On main tls:// and inproc:// passed the address check and failed obscurely later."""
    t0 = time.perf_counter()
    one_error_line(run_cli(["fig8", "--quick", "--dask", address, "--out", str(tmp_path)]), 2,
                   "--dask", "tcp://")
    assert time.perf_counter() - t0 < 1.0
    assert parallel.check_dask_address("ws://127.0.0.1:1") == "ws://127.0.0.1:1"


# ---------------------------------------------------------------- 6. exit statuses


def _fake_check(agree: bool):
    from replicate.autocheck import CrossCheck, Fold
    from replicate.model import Params

    def cross_check(base, lo, hi, settings=None):
        folds = (Fold(0.02, 100.0),)
        auto = (Fold(0.02 * (1 + (1e-9 if agree else 4e-5)), 100.0),)  # judged at 1e-7
        rel = (abs(auto[0].lambda0 - 0.02) / 0.02,)
        return CrossCheck(Params(), lo, hi, folds, auto, rel, (0.0,), 0.1, 0.1, (50.0, 150.0))

    return cross_check


@pytest.mark.parametrize("agree, code", [(True, 0), (False, 1)])
def test_crosscheck_exits_1_on_disagreement_after_writing_the_set(tmp_path, monkeypatch,
                                                                  agree, code):
    """On main `crosscheck --quick` printed DISAGREE and exited 0."""
    monkeypatch.setattr("replicate.commands.crosscheck.auto_unavailable", lambda: None)
    monkeypatch.setattr("replicate.commands.crosscheck.cross_check", _fake_check(agree))
    res = run_cli(["crosscheck", "--quick", "--out", str(tmp_path)])
    assert res.code == code, res.err
    loaded = output.load("crosscheck", tmp_path)  # the set is written either way
    assert loaded.record["result"]["agree"] is agree
    if not agree:
        one_error_line(res, 1, "DISAGREE", "crosscheck.csv")


def test_a_failing_compiler_is_one_line_exit_1(tmp_path, monkeypatch):
    """A failing gfortran raised RuntimeError on main: "unexpected ..., a bug"."""
    from replicate import autocheck

    with pytest.raises(autocheck.AutoError, match="exit status 1"):
        autocheck._run(["false"], tmp_path)
    with pytest.raises(autocheck.AutoError, match="could not be run"):
        autocheck._run(["/nonexistent/gfortran"], tmp_path)

    def fail(*a, **k):
        raise autocheck.AutoError("gfortran -c failed (exit status 1): Error: bad")

    monkeypatch.setattr("replicate.commands.crosscheck.auto_unavailable", lambda: None)
    monkeypatch.setattr("replicate.commands.crosscheck.cross_check", fail)
    one_error_line(run_cli(["crosscheck", "--quick", "--out", str(tmp_path)]), 1,
                   "AUTO cross-check", "gfortran")


# ---------------------------------------------------------------- 7. properties: sidecar shapes

JSON = st.recursive(st.none() | st.booleans() | st.integers(-10**6, 10**6)
                    | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=8),
                    lambda inner: st.lists(inner, max_size=3)
                    | st.dictionaries(st.text(max_size=6), inner, max_size=3), max_leaves=8)
PROPERTY = settings(max_examples=40, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])


def _paths(value, prefix=()):
    """Every key path of a JSON value (dict keys and list indices)."""
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _paths(v, (*prefix, i))


def _mutated(record, path, new, delete):
    record = json.loads(json.dumps(record))
    if not path:
        return new
    node = record
    for p in path[:-1]:
        node = node[p]
    if delete and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = new
    return record


@PROPERTY
@given(data=st.data())
def test_any_sidecar_shape_is_read_or_refused_in_one_line(solved, tmp_path_factory, data):
    """A sidecar with any one value replaced by any JSON value (or a key deleted): `--replot`,
    `compare` and `load` either work or refuse in one line (exit 2), never a traceback."""
    out = tmp_path_factory.mktemp("shape")
    shutil.rmtree(out)
    shutil.copytree(solved, out)
    side = _sidecar(out)
    record = json.loads(side.read_text())
    path = data.draw(st.sampled_from(sorted(_paths(record), key=str)))
    new = data.draw(JSON)
    side.write_text(json.dumps(_mutated(record, path, new, data.draw(st.booleans()))))
    res = run_cli(["solve", "--replot", "--out", str(out)])
    assert res.code in (0, 2), res.err
    assert res.code == 0 or (len(res.err) == 1 and res.err[0].startswith("Error:")), res.err
    assert not any("unexpected" in e for e in res.err)
    res = run_cli(["compare", str(out), str(out), "--no-plots"])
    assert res.code in (0, 1, 2) and not any("unexpected" in e for e in res.err), res.err
    try:
        output.load("solve", out, run=True)
    except output.OutputError:
        pass


@PROPERTY
@given(record=JSON | st.fixed_dictionaries(
    {"schema": st.sampled_from([output.RUN_SCHEMA, "x"]), "name": JSON,
     "sidecar_sha256": JSON, "measured": JSON, "columns": JSON}))
def test_any_run_record_shape_is_used_or_ignored(solved, tmp_path_factory, record):
    out = tmp_path_factory.mktemp("run")
    shutil.rmtree(out)
    shutil.copytree(solved, out)
    if isinstance(record, dict) and "sidecar_sha256" in record:
        record["sidecar_sha256"] = output.sha256(_sidecar(out).read_bytes())
    output.paths(out, "solve")["run"].write_text(json.dumps(record))
    got = output.load_run("solve", out)
    assert got is None or schemas.problem(got, schemas.RUN_RECORD) == ""
    output.load("solve", out, run=True)  # a bad run record never spoils the set


@PROPERTY
@given(record=JSON | st.fixed_dictionaries({"key": JSON, "name": JSON, "digest": JSON,
                                            "result": JSON}))
def test_any_cache_record_shape_is_recomputed_never_a_traceback(tmp_path_factory, record):
    from replicate.parallel import Task, cached_result, result_digest

    folder = tmp_path_factory.mktemp("cache")
    task = Task("line", (), "k")
    if isinstance(record, dict) and isinstance(record.get("result"), dict):
        record = {**record, "key": "k", "digest": result_digest(record["result"])}
    parallel.cache_path(folder, "line").write_text(json.dumps(record))
    result, why = cached_result(folder, task)
    assert result is None or (isinstance(result, dict) and why == "")


# ---------------------------------------------------------------- 7. properties: every option

#: Commands that write no outputs: their work is replaced by a stand-in that exits 99.
NO_OUT = {"bench": "replicate.bench.run", "cusp": "replicate.foldcurve.find_cusp",
          "compare": "replicate.compare.compare_paths"}


def _flag(opt) -> str:
    return opt.cli_name or f"--{opt.name.replace('_', '-')}"


def _number_options() -> list[tuple[str, str, tuple, bool]]:
    """(command, flag, (low, high) declared, integer) for every number of every command."""
    from replicate.cli import TOL_RANGE

    rows = []
    for spec in specs():
        for o in spec.options:
            if o.kind in ("float", "int"):
                lo, hi = o.bounds or (None, None)
                if o.name in RANGES:  # a physical parameter: the model's range
                    lo, hi = RANGES[o.name].low, RANGES[o.name].high
                rows.append((spec.name, _flag(o), (lo, hi), o.kind == "int"))
        rows.append((spec.name, "--tol", TOL_RANGE, False))
    rows += [("all", "--tol", TOL_RANGE, False), ("bench", "--tol", TOL_RANGE, False),
             ("bench", "--repeat", (1, 1000), True), ("cusp", "--from", (None, None), False),
             ("cusp", "--to", (None, None), False), ("cusp", "--second-from", (None, None), False),
             ("cusp", "--second-to", (None, None), False), ("cusp", "--kappa", (0.1, 1e5), False),
             ("cusp", "--lambda0", (0.0, 100.0), False), ("cusp", "--d0", (0.0, 1.0), False),
             ("cusp", "--coat-area", (0.0, None), False), ("cusp", "--tol", TOL_RANGE, False),
             ("compare", "--rtol", (0.0, 1.0), False)]
    return rows


OPTIONS = _number_options()
VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**12, 10**12).map(str),
    st.floats(-1e3, 1e3).map(repr),
    st.sampled_from(["nan", "inf", "-inf", "1e400", "-0", "0", "1e-320", "abc", "", "1,5",
                     "0x10", "1e5", "2", "400", "401", "1_000"]))


def _reached_work(*args, **kwargs):
    raise SystemExit(99)


def _declared_valid(value: str, bounds: tuple, integer: bool) -> bool:
    try:
        v = float(value)
    except ValueError:
        return False
    lo, hi = bounds
    return (math.isfinite(v) and (not integer or v.is_integer())
            and (lo is None or v >= lo) and (hi is None or v <= hi))


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@example(case=("pull", "--l-max", (0.0, None), False), value="1e9")
@example(case=("fig8", "--resolution", (2, 400), True), value="2.5")
@example(case=("fig8", "--dask-timeout", (0.1, 3600.0), False), value="nan")
@given(case=st.sampled_from(OPTIONS), value=VALUES)
def test_every_number_option_is_checked_before_any_work(tmp_path_factory, monkeypatch, case,
                                                        value):
    """Any value of any number option of any command: with --out unusable (under a file), the
    run ends at once in one line, exit 2 — naming the option if the value is outside what the
    option declares (not a finite number, not an integer, out of its range) — and never
    reaches any work. A value the option layer takes may still be refused by the command's
    check of its options as a whole (naming what is wrong), before --out is even looked at."""
    command, flag, bounds, integer = case
    base = tmp_path_factory.mktemp("opt")
    (base / "file").write_text("")
    for target in NO_OUT.values():
        monkeypatch.setattr(target, _reached_work)
    extra = {"cusp": ["--second-from", "0.015", "--second-to", "0.017"],
             "compare": [str(base), str(base)]}.get(command, [])
    out = [] if command in NO_OUT else ["--out", str(base / "file" / "out")]
    before = snapshot(base)
    t0 = time.perf_counter()
    res = run_cli([command, *extra, flag, value, *out])
    assert time.perf_counter() - t0 < 3.0
    assert snapshot(base) == before
    if res.code == 99:  # a command without --out reached its work: only with a valid value
        assert _declared_valid(value, bounds, integer), (command, flag, value)
        return
    assert res.code == 2 and len(res.err) == 1 and res.err[0].startswith("Error:"), res.err
    named = flag in res.err[0] or flag.lstrip("-").replace("-", "_") in res.err[0]
    if not _declared_valid(value, bounds, integer):
        assert named, (command, flag, value, res.err)
    else:  # the --out error (every check passed), or a check of the options as a whole
        assert "--out" in res.err[0] or "allowed" in res.err[0] or "must" in res.err[0], \
            res.err
