"""Issue 11: one command's outputs are one consistent set, nothing silently wrong, every failure
one clear line. The tests follow the issue's numbered items; signals, locks and killed workers
are exercised on real subprocesses, cheap stand-in tasks and a real dask LocalCluster.
"""

from __future__ import annotations

import errno
import json
import math
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from replicate import Params, SolverSettings, output, solve
from replicate.cli import cli
from replicate.commands import solve as solve_fig
from replicate.figures import fig8
from replicate.model import ParameterError
from replicate.parallel import (
    ParallelError,
    Task,
    cache_path,
    check_dask_address,
    load_cached,
    result_digest,
    run_tasks,
    store,
)
from replicate.registry import specs

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
QUICK = ["--tol", "1e-3"]


def cli_script(prelude: str = "") -> list[str]:
    """The `replicate` command as a subprocess, with ``prelude`` run first (fault injection);
    its own arguments follow."""
    return [sys.executable, "-c", prelude + "\nimport sys\nfrom replicate.cli import main\n"
            "sys.argv[0] = 'replicate'\nmain()\n"]


def run_cli(args: list[str]) -> SimpleNamespace:
    """Run the CLI in this process: exit code, stdout and the non-empty stderr lines."""
    res = CliRunner().invoke(cli, args)
    if res.exception and not isinstance(res.exception, SystemExit):
        raise res.exception
    return SimpleNamespace(code=res.exit_code, out=res.stdout,
                           err=[ln for ln in res.stderr.splitlines() if ln.strip()])


def one_error_line(res: SimpleNamespace, code: int, *words: str) -> None:
    assert res.code == code, (res.out, res.err)
    assert len(res.err) == 1 and res.err[0].startswith("Error:"), res.err
    for w in words:
        assert w in res.err[0], res.err


def snapshot(out: Path) -> dict[str, bytes]:
    """Every file under ``out`` (hidden ones included) with its bytes."""
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != ".lock"}


def hidden_leftovers(out: Path) -> list[Path]:
    return [p for sub in ("data", "figures") for p in (out / sub).glob(".*")]


@pytest.fixture(scope="module")
def solved(tmp_path_factory) -> Path:
    """A `replicate solve --tol 1e-3` output set (kappa 42), computed once; copy it."""
    out = tmp_path_factory.mktemp("solved")
    assert run_cli(["solve", *QUICK, "--out", str(out)]).code == 0
    return out


@pytest.fixture
def previous(solved, tmp_path) -> Path:
    """A fresh copy of the solved set (its sidecar's recorded paths point elsewhere: load()
    reads a set where it is)."""
    out = tmp_path / "out"
    shutil.copytree(solved, out)
    return out


# ---------------------------------------------------------------- 1. one consistent set


def test_a_moved_set_is_read_where_it_is(previous):
    loaded = output.load("solve", previous)
    assert loaded.record["parameters"]["kappa"] == 42
    (previous / "data" / "solve.csv").write_text("edited\n")
    with pytest.raises(output.OutputError, match="does not match its sidecar"):
        output.load("solve", previous)


def test_a_second_run_into_the_same_out_fails_at_once_with_one_line(tmp_path):
    """Two `replicate solve` runs (kappa 42 and 42.5) into one --out: the second fails in one
    line, at once, while the first holds the folder; the first's set is whole."""
    marker = tmp_path / "solving"
    slow = ("import time\nimport replicate.commands.solve as s\n_eq = s.equilibrium\n"
            f"def eq(*a, **k):\n    open({str(marker)!r}, 'w').close()\n    time.sleep(2)\n"
            "    return _eq(*a, **k)\ns.equilibrium = eq\n")
    out = tmp_path / "out"
    first = subprocess.Popen([*cli_script(slow), "solve", *QUICK, "--out", str(out)], env=ENV,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 30
        while not marker.exists():
            assert first.poll() is None and time.monotonic() < deadline, first.stderr.read()
            time.sleep(0.05)
        t0 = time.perf_counter()
        second = subprocess.run([*cli_script(), "solve", *QUICK, "--kappa", "42.5", "--out",
                                 str(out)], env=ENV, capture_output=True, text=True, timeout=60)
        waited = time.perf_counter() - t0
    finally:
        first.wait(timeout=60)
    lines = [ln for ln in second.stderr.splitlines() if ln.strip()]
    assert second.returncode == 2 and len(lines) == 1, second.stderr
    assert "in use by another replicate run" in lines[0] and f"pid {first.pid}" in lines[0]
    assert waited < 10  # it failed at once (a cold start of python + scipy is a few seconds)
    assert first.returncode == 0, first.stderr.read()
    assert output.load("solve", out).record["parameters"]["kappa"] == 42


def test_sigint_just_after_the_csv_is_replaced_leaves_one_whole_set(previous):
    """SIGINT arrives the moment the new CSV is in place: it waits until the sidecar is
    written, so the folder holds the new set, whole (exit 130)."""
    inject = ("import os, signal\n_replace = os.replace\n"
              "def replace(src, dst):\n    _replace(src, dst)\n"
              "    if str(dst).endswith('solve.csv'):\n"
              "        os.kill(os.getpid(), signal.SIGINT)\nos.replace = replace\n")
    res = subprocess.run([*cli_script(inject), "solve", *QUICK, "--kappa", "42.5", "--out",
                          str(previous)], env=ENV, capture_output=True, text=True, timeout=120)
    assert res.returncode == 130 and res.stderr.strip() == "Aborted.", res.stderr
    loaded = output.load("solve", previous)  # digests match: one run's files
    assert loaded.record["parameters"]["kappa"] == 42.5
    assert not hidden_leftovers(previous)


def test_a_png_that_cannot_be_written_keeps_the_previous_set(previous, monkeypatch):
    before = snapshot(previous)
    real = pathlib.Path.write_bytes

    def full_disk(self, data):
        if self.name.startswith(".solve.png."):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(self, data)

    monkeypatch.setattr(pathlib.Path, "write_bytes", full_disk)
    res = run_cli(["solve", *QUICK, "--kappa", "42.5", "--out", str(previous)])
    one_error_line(res, 2, "cannot write", "solve.png", "No space left")
    assert snapshot(previous) == before and not hidden_leftovers(previous)


def test_a_failed_move_during_the_commit_puts_the_previous_set_back(previous, monkeypatch):
    before = snapshot(previous)
    real = os.replace

    def refuse_png(src, dst):
        if str(dst).endswith("solve.png") and ".tmp" in str(src):
            raise OSError(errno.EACCES, "Permission denied")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", refuse_png)
    res = run_cli(["solve", *QUICK, "--kappa", "42.5", "--out", str(previous)])
    one_error_line(res, 2, "previous ones are kept")
    assert snapshot(previous) == before and not hidden_leftovers(previous)
    assert output.load("solve", previous).record["parameters"]["kappa"] == 42


def test_sigkill_while_saving_the_png_leaves_no_empty_png(previous):
    marker = previous.parent / "saving"
    png = previous / "figures" / "solve.png"
    old_png = png.read_bytes()
    inject = ("import pathlib, time\n_write = pathlib.Path.write_bytes\n"
              "def slow(self, data):\n    if self.name.startswith('.solve.png.'):\n"
              "        _write(self, data[:len(data) // 2])\n"
              f"        open({str(marker)!r}, 'w').close()\n        time.sleep(60)\n"
              "    return _write(self, data)\npathlib.Path.write_bytes = slow\n")
    proc = subprocess.Popen([*cli_script(inject), "solve", *QUICK, "--kappa", "42.5", "--out",
                             str(previous)], env=ENV, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not marker.exists():
            assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
            time.sleep(0.05)
    finally:
        proc.kill()
        proc.wait()
    assert png.read_bytes() == old_png  # never 0 bytes, never half a PNG
    assert output.load("solve", previous).record["parameters"]["kappa"] == 42
    assert hidden_leftovers(previous)  # the half-written temporary file ...
    assert run_cli(["solve", *QUICK, "--out", str(previous)]).code == 0
    assert not hidden_leftovers(previous)  # ... is removed by the next run in the folder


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
    assert "-0" not in res.out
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


# ---------------------------------------------------------------- 4-5. the fig8 line cache

sys.path.insert(0, str(Path(__file__).parent))
import reliability_helpers as helpers  # noqa: E402


def one_line() -> tuple[fig8.Line, Task]:
    (line,) = fig8.lines_of(fig8.planes()[0], 3, SolverSettings(tol=1e-3))[:1]
    return line, fig8.tasks_of([line])[0]


def _with_digest(record: dict) -> str:
    return json.dumps({**record, "digest": result_digest(record["result"])})


def _edited(record: dict, length: float, redigest: bool) -> str:
    result = json.loads(json.dumps(record["result"]))
    result["points"][1]["length_nm"] = length
    edited = {**record, "result": result}
    return _with_digest(edited) if redigest else json.dumps(edited)


CORRUPTIONS = {
    "binary": lambda rec: b"\x89PNG\r\n\x1a\n\x00\xff\xfe" * 30,
    "list": lambda rec: "[]",
    "null": lambda rec: "null",
    "empty result": lambda rec: '{"result": {}}',
    "empty result, right key": lambda rec: _with_digest({"key": rec["key"], "result": {}}),
    "NaN": lambda rec: json.dumps(rec).replace("40.0", "NaN", 1),
    "truncated": lambda rec: json.dumps(rec)[: len(json.dumps(rec)) // 2],
    "edited number": lambda rec: _edited(rec, -12345.0, redigest=False),
    "edited number, digest redone": lambda rec: _edited(rec, -12345.0, redigest=True),
    "a point missing, digest redone": lambda rec: _with_digest(
        {**rec, "result": {**rec["result"], "points": rec["result"]["points"][:2]}}),
}


@pytest.mark.parametrize("kind", CORRUPTIONS)
def test_a_corrupt_cached_line_is_recomputed_never_trusted_nor_a_traceback(kind, tmp_path):
    line, task = one_line()
    good = helpers.synthetic_line(line)
    store(tmp_path, task, good)
    assert load_cached(tmp_path, task, fig8.line_problem) == good  # a good file is used
    record = json.loads(cache_path(tmp_path, task.name).read_text())
    data = CORRUPTIONS[kind](record)
    path = cache_path(tmp_path, task.name)
    path.write_bytes(data) if isinstance(data, bytes) else path.write_text(data)
    assert load_cached(tmp_path, task, fig8.line_problem) is None
    calls = []
    report = run_tasks(lambda ln: calls.append(ln) or good, [task], tmp_path, workers=1,
                       validate=fig8.line_problem)
    assert calls == [line] and report.invalid == [task.name]
    assert load_cached(tmp_path, task, fig8.line_problem) == good  # and the file is good again


def test_the_cache_key_covers_the_numerical_modules_and_resolutions_do_not_collide():
    names = {f.relative_to(ROOT / "replicate").as_posix() for f in fig8.core_files()}
    for module in ("energy.py", "solver.py", "model.py", "membrane.py", "parameters.py",
                   "continuation/trace.py", "continuation/sweep.py", "figures/common.py",
                   "figures/fig8.py"):
        assert module in names
    from replicate.pipeline import RunConfig

    def folder(**kw) -> Path:
        opts = {"resolution": kw.pop("n", 5)}
        return fig8._cache_dir(RunConfig(options=opts, **kw))

    assert len({folder(n=2), folder(n=3), folder(model="variational"),
                folder(settings=SolverSettings(tol=1e-3))}) == 4


def _fill_cache(out: Path, n: int) -> None:
    """Cache the boundary and every line of the three planes at resolution ``n`` (tol 1e-3)
    with stand-ins."""
    from replicate.pipeline import RunConfig

    settings = SolverSettings(tol=1e-3)
    cache = fig8._cache_dir(RunConfig(options={"resolution": n}, out=out, settings=settings))
    for p, task in zip(fig8.planes(), fig8.boundary_tasks(fig8.planes(), n, settings),
                       strict=True):
        boundary = helpers.synthetic_boundary(task.args[1])
        store(cache, task, boundary)
        lines = fig8.lines_of(p, n, settings, boundary)
        for ln, line_task in zip(lines, fig8.tasks_of(lines), strict=True):
            store(cache, line_task, helpers.synthetic_line(ln))


def test_planes_keeps_the_cached_lines_of_the_other_planes(tmp_path):
    _fill_cache(tmp_path, 2)
    res = run_cli(["fig8", "--quick", "--resolution", "2", "--planes", "lambda0_kappa",
                   "--out", str(tmp_path)])
    assert res.code == 0, res.err
    loaded = output.load("fig8", tmp_path, run=True)
    table = loaded.tables[""]
    assert sorted(table.plane.unique()) == sorted(p.name for p in fig8.planes())
    assert len(table) == 3 * 2 * 2  # every plane's rows, none computed
    par = loaded.record["parallel"]
    assert par["lines_computed"] == 0 and par["lines_kept_from_other_planes"] == 4
    assert par["boundaries_computed"] == []
    assert set(loaded.record["planes"]) == {p.name for p in fig8.planes()}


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


# ---------------------------------------------------------------- 7. interruptions


def _children(pid: int) -> list[int]:
    return [int(c) for t in Path(f"/proc/{pid}/task").iterdir()
            for c in (t / "children").read_text().split()]


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


_STAND_IN = (f"import sys\nsys.path.insert(0, {str(Path(__file__).parent)!r})\n"
             "import reliability_helpers\nfrom replicate.figures import fig8\n"
             "fig8.compute_line = reliability_helpers.slow_line\n")


def _line_files(cache: Path) -> list[str]:
    """The cached grid lines (the planes' boundaries left out)."""
    return sorted(p.name for p in cache.glob("*.json") if not p.stem.endswith("_boundary"))


def _stand_in_fig8(tmp_path: Path) -> tuple[subprocess.Popen, Path, Path]:
    """`replicate fig8` on one plane at 3 x 3 with stand-in lines (helpers.slow_line) on 2
    workers: the process, its --out and the folder where the lines leave their pids."""
    pids = tmp_path / "pids"
    pids.mkdir()
    out = tmp_path / "out"
    proc = subprocess.Popen([*cli_script(_STAND_IN), "fig8", "--quick", "--resolution", "3",
                             "--planes", "lambda0_kappa", "--workers", "2", "--out", str(out)],
                            env={**ENV, "RELIABILITY_PIDS": str(pids)}, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    return proc, out, pids


def _wait_for_running_lines(proc: subprocess.Popen, out: Path, pids: Path) -> Path:
    """Wait until stand-in line 0 is cached and lines 1 and 2 are running; the cache folder."""
    lines = out / "data" / "fig8_lines" / "n3_published_tol0.001"
    deadline = time.monotonic() + 60
    while not ((lines / "lambda0_kappa_00.json").exists()
               and all((pids / f"lambda0_kappa_0{i}").exists() for i in (1, 2))):
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
        time.sleep(0.05)
    time.sleep(0.2)
    return lines


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                       (signal.SIGKILL, -9)])
def test_fig8_stops_at_once_keeps_finished_lines_and_leaves_no_worker(sig, code, tmp_path):
    """fig8 with stand-in lines (line 0 takes 0.5 s, lines 1 and 2 far longer) on 2 workers:
    signalled once line 0 is cached and the others are running, it stops within 2 s, line 0
    stays cached, and no worker outlives it."""
    proc, out, pids = _stand_in_fig8(tmp_path)
    lines = _wait_for_running_lines(proc, out, pids)
    workers = [int((pids / f"lambda0_kappa_0{i}").read_text()) for i in (1, 2)]
    assert set(workers) <= set(_children(proc.pid))
    t0 = time.perf_counter()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    stopped = time.perf_counter() - t0
    assert proc.returncode == code and stopped < 2.0, (stopped, err)
    if code > 0:
        assert err.strip() == ("Aborted." if code == 130 else "Terminated.")
    deadline = time.monotonic() + 2.0  # a worker whose parent was SIGKILLed exits by itself
    while any(_alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(_alive(w) for w in workers)
    assert _line_files(lines) == ["lambda0_kappa_00.json"]
    assert not (out / "data" / "fig8.json").exists()


@pytest.mark.slow
def test_a_killed_local_worker_is_one_line_and_keeps_the_finished_lines(tmp_path):
    proc, out, pids = _stand_in_fig8(tmp_path)
    lines = _wait_for_running_lines(proc, out, pids)
    os.kill(int((pids / "lambda0_kappa_01").read_text()), signal.SIGKILL)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 1 and err.count("\n") == 1, err
    assert err.startswith("Error: a worker process died") and "rerun to resume" in err
    assert _line_files(lines) == ["lambda0_kappa_00.json"]


# ---------------------------------------------------------------- 8. dask


@pytest.mark.parametrize("address, expected", [
    ("tcp://127.0.0.1:8786", "tcp://127.0.0.1:8786"), ("localhost:8786", "tcp://localhost:8786"),
    ("tls://[::1]:99", "tls://[::1]:99"), ("inproc://10.0.0.1/123/1", "inproc://10.0.0.1/123/1"),
])
def test_dask_addresses_are_normalised(address, expected):
    assert check_dask_address(address) == expected


@pytest.mark.parametrize("address", ["notanaddress", "tcp://host", "http://h:1", "h:0",
                                     "h:99999", "tcp://h:1/x", ""])
def test_malformed_dask_addresses_are_one_line_exit_2(address, tmp_path):
    with pytest.raises(ValueError, match="not a scheduler address"):
        check_dask_address(address)
    one_error_line(run_cli(["fig8", "--quick", "--dask", address, "--out", str(tmp_path)]), 2,
                   "--dask", "HOST:PORT")


@pytest.fixture
def mute_server():
    """A TCP server that accepts connections and never says anything (or, with
    ``.garbage = True``, answers with bytes that are not dask's)."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    state = SimpleNamespace(port=srv.getsockname()[1], garbage=False, conns=[])

    def accept():
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            state.conns.append(conn)
            if state.garbage:
                conn.sendall(b"HTTP/1.0 400 Bad Request\r\n\r\n" * 64)

    threading.Thread(target=accept, daemon=True).start()
    yield state
    srv.close()
    for c in state.conns:
        c.close()


@pytest.mark.parametrize("garbage", [False, True], ids=["silent", "not dask"])
def test_a_scheduler_that_does_not_answer_is_one_line_within_the_timeout(mute_server, garbage,
                                                                          tmp_path):
    mute_server.garbage = garbage
    t0 = time.perf_counter()
    res = run_cli(["fig8", "--quick", "--resolution", "2", "--planes", "lambda0_kappa",
                   "--dask", f"tcp://127.0.0.1:{mute_server.port}", "--dask-timeout", "1",
                   "--out", str(tmp_path)])
    one_error_line(res, 1, f"127.0.0.1:{mute_server.port}")
    assert time.perf_counter() - t0 < 5.0
    assert not list((tmp_path / "data" / "fig8_lines").rglob("*.json"))


def _worker_pids(address: str) -> list[int]:
    from distributed import Client

    with Client(address, set_as_default=False) as c:
        return list(c.run(os.getpid).values())


def test_local_workers_run_one_blas_thread(tmp_path):
    """Each local worker limits its BLAS pool to one thread (extra threads only spin on the
    solver's small blocks and compete with the other workers), whatever the parent has."""
    from threadpoolctl import threadpool_limits

    tasks = [Task(f"t{i}", (i,), f"k{i}") for i in range(2)]
    with threadpool_limits(limits=2, user_api="blas"):
        report = run_tasks(helpers.blas_threads, tasks, tmp_path, workers=2)
    assert [report.results[t.name]["threads"] for t in tasks] == [1, 1]


@pytest.mark.slow
def test_a_killed_dask_worker_costs_nothing(tmp_path):
    """A real LocalCluster (2 worker processes); one worker is SIGKILLed mid-run: its tasks are
    resubmitted and every result arrives."""
    distributed = pytest.importorskip("distributed")
    import cloudpickle

    cloudpickle.register_pickle_by_value(helpers)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        victim = _worker_pids(cluster.scheduler_address)[0]
        threading.Timer(1.0, os.kill, (victim, signal.SIGKILL)).start()
        tasks = [Task(f"t{i}", (i, 0.8), f"k{i}") for i in range(6)]
        report = run_tasks(helpers.sleeper, tasks, tmp_path,
                           dask_address=cluster.scheduler_address)
    assert sorted(report.computed) == [t.name for t in tasks]
    assert all(load_cached(tmp_path, t) == report.results[t.name] for t in tasks)


def test_a_task_lost_with_its_worker_too_often_is_one_line_naming_it(tmp_path):
    distributed = pytest.importorskip("distributed")
    import cloudpickle
    import dask

    cloudpickle.register_pickle_by_value(helpers)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster:
        victim = _worker_pids(cluster.scheduler_address)[0]
        threading.Timer(1.0, os.kill, (victim, signal.SIGKILL)).start()
        with pytest.raises(ParallelError, match="long-line was lost with its dask worker"):
            run_tasks(helpers.sleeper, [Task("long-line", (0, 30.0), "k")], tmp_path,
                      dask_address=cluster.scheduler_address)


# ---------------------------------------------------------------- 9. unusable --out


def _output_commands() -> list[list[str]]:
    cmds = [[s.name] for s in specs()] + [["all"], ["solve", "--replot"]]
    return [c + (["--param", "lambda0"] if c[0] == "continue" else []) for c in cmds]


@pytest.mark.parametrize("where", ["under a file", "missing parent"])
def test_every_command_refuses_an_unusable_out_at_once(tmp_path, where):
    (tmp_path / "file").write_text("")
    out = tmp_path / "file" / "out" if where == "under a file" else tmp_path / "no" / "out"
    for cmd in _output_commands():
        t0 = time.perf_counter()
        res = run_cli([*cmd, "--quick", "--out", str(out)])
        one_error_line(res, 2, "--out")
        assert time.perf_counter() - t0 < 1.0, cmd  # before any computation


@pytest.mark.skipif(os.geteuid() != 0, reason="runs the CLI as 'nobody' (needs root)")
def test_a_read_only_out_is_refused_for_a_non_root_user(tmp_path):
    out = tmp_path / "ro"
    out.mkdir()
    os.chmod(tmp_path, 0o755)
    try:
        res = subprocess.run([*cli_script(), "solve", "--out", str(out)], env=ENV, user=65534,
                             capture_output=True, text=True, timeout=60)
    except PermissionError:
        pytest.skip("cannot switch to user nobody here")
    if "Permission denied" in res.stderr and "Error:" not in res.stderr:
        pytest.skip("user nobody cannot run this interpreter")
    assert res.returncode == 2 and res.stderr.count("\n") == 1, res.stderr
    assert "cannot write" in res.stderr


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
