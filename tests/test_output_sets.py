"""One command's outputs are one consistent set (issue 11, items 1 and 9): read where they are,
one run at a time in a folder, whole after SIGINT, SIGKILL, a full disk or a failed move, and
an unusable --out refused before anything is computed.
"""

from __future__ import annotations

import errno
import os
import subprocess
import time

import pytest
from cli_helpers import (
    ENV,
    QUICK,
    cli_script,
    hidden_leftovers,
    one_error_line,
    run_cli,
    snapshot,
    wait_for,
)

from replicate import output
from replicate.registry import specs

# ---------------------------------------------------------------- 1. one consistent set


def test_a_moved_set_is_read_where_it_is(previous):
    loaded = output.load("solve", previous)
    assert loaded.record["parameters"]["kappa"] == 42
    (previous / "data" / "solve.csv").write_text("edited\n")
    with pytest.raises(output.OutputError, match="does not match its sidecar"):
        output.load("solve", previous)


def test_a_second_run_into_the_same_out_fails_at_once_with_one_line(tmp_path):
    """Two `replicate solve` runs (kappa 42 and 42.5) into one --out: the second fails in one
    line, at once, while the first holds the folder (it waits for the second to end, however
    loaded the machine); the first's set is whole."""
    marker, release = tmp_path / "solving", tmp_path / "release"
    # the first run holds the folder until the second has finished (at most 60 s)
    slow = ("import os, time\nimport replicate.commands.solve as s\n_eq = s.equilibrium\n"
            f"def eq(*a, **k):\n    open({str(marker)!r}, 'w').close()\n"
            "    t0 = time.monotonic()\n"
            f"    while not os.path.exists({str(release)!r}) and time.monotonic() - t0 < 60:\n"
            "        time.sleep(0.05)\n"
            "    return _eq(*a, **k)\ns.equilibrium = eq\n")
    out = tmp_path / "out"
    first = subprocess.Popen([*cli_script(slow), "solve", *QUICK, "--out", str(out)], env=ENV,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(marker, first, 30)
        t0 = time.perf_counter()
        second = subprocess.run([*cli_script(), "solve", *QUICK, "--kappa", "42.5", "--out",
                                 str(out)], env=ENV, capture_output=True, text=True, timeout=60)
        waited = time.perf_counter() - t0
    finally:
        release.touch()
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
    # Python's Ctrl-C handler even where the suite runs as a background job (SIGINT ignored)
    inject = ("import os, signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
              "_replace = os.replace\n"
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
    real = output.write_new  # every file the project makes is written by this one function

    def full_disk(path, data):
        if path.name.startswith(".solve.png."):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(path, data)

    monkeypatch.setattr(output, "write_new", full_disk)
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
    inject = ("import time\nfrom replicate import output\n_write = output.write_new\n"
              "def slow(path, data):\n    if path.name.startswith('.solve.png.'):\n"
              "        _write(path, data[:len(data) // 2])\n"
              f"        open({str(marker)!r}, 'w').close()\n        time.sleep(60)\n"
              "    return _write(path, data)\noutput.write_new = slow\n")
    proc = subprocess.Popen([*cli_script(inject), "solve", *QUICK, "--kappa", "42.5", "--out",
                             str(previous)], env=ENV, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(marker, proc, 60)
    finally:
        proc.kill()
        proc.wait()
    assert png.read_bytes() == old_png  # never 0 bytes, never half a PNG
    assert output.load("solve", previous).record["parameters"]["kappa"] == 42
    assert hidden_leftovers(previous)  # the half-written temporary file ...
    assert run_cli(["solve", *QUICK, "--out", str(previous)]).code == 0
    assert not hidden_leftovers(previous)  # ... is removed by the next run in the folder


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
