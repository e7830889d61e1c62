"""What a person at a terminal sees: live progress on stderr in a terminal only, nothing of it
without one or with --quiet, --json exactly one JSON object, a final line for every command."""

import fcntl
import json
import os
import pty
import select
import struct
import subprocess
import termios
import time

import pytest
from cli_helpers import cli_script


def _terminal() -> tuple[int, int]:
    """A pseudo-terminal (master, slave) of 120 x 40 characters (a new pty has size 0 x 0, on
    which tqdm draws nothing)."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 40, 120, 0, 0))
    return master, slave


def run(args: list[str], stdout_tty: bool = False, stderr_tty: bool = True, prelude: str = ""):
    """``replicate ARGS`` (``prelude`` run first) with stdout / stderr on pseudo-terminals or
    pipes; returns exit status, stdout text, stderr text and the time (s after start) of the
    first stderr bytes and of the exit."""
    cmd = [*cli_script(prelude), *args]
    ptys = {}
    kw = {}
    for name, tty in (("stdout", stdout_tty), ("stderr", stderr_tty)):
        if tty:
            ptys[name] = _terminal()
            kw[name] = ptys[name][1]
        else:
            kw[name] = subprocess.PIPE
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, close_fds=True, **kw)
    for _, slave in ptys.values():
        os.close(slave)
    bufs = {"stdout": b"", "stderr": b""}
    first_err = None
    fds = {m: name for name, (m, _) in ptys.items()}
    fds.update({getattr(proc, n).fileno(): n for n in ("stdout", "stderr") if n not in ptys})
    while fds:
        ready, _, _ = select.select(list(fds), [], [], 1.0)
        for fd in ready:
            try:
                data = os.read(fd, 65536)
            except OSError:
                data = b""
            if not data:
                del fds[fd]
                continue
            if fds[fd] == "stderr" and first_err is None:
                first_err = time.perf_counter() - t0
            bufs[fds[fd]] += data
    code = proc.wait()
    done = time.perf_counter() - t0
    return (code, bufs["stdout"].decode(errors="replace"),
            bufs["stderr"].decode(errors="replace"), first_err, done)


#: Every BVP solve made to take 30 ms longer, without CPU: Fig S1's hundred solves last over
#: three seconds however fast the machine (on an idle one its work takes about 2.3 s).
SLOW_SOLVES = ("import time\nfrom replicate import solver\n_solve = solver.solve_bvp\n"
               "def solve_bvp(*a, **k):\n    time.sleep(0.03)\n    return _solve(*a, **k)\n"
               "solver.solve_bvp = solve_bvp\n")


def test_progress_is_live_on_a_terminal(tmp_path):
    """Fig S1 (the cheapest figure with both a trace and a sweep in lambda0), its solves
    slowed (SLOW_SOLVES): the progress appears while the work goes on, not at its end."""
    code, out, err, first, done = run(["figS1", "--quick", "--out", str(tmp_path)],
                                      prelude=SLOW_SOLVES)
    assert code == 0, err
    frames = [f for f in err.replace("\r", "\n").split("\n") if f.strip()]
    assert any("trace in lambda0" in f for f in frames)  # the curve level, with its value
    assert any("sweep in" in f and "pt" in f for f in frames)  # the points level
    assert any("pN/nm" in f for f in frames)  # the current parameter value is shown
    assert first is not None and first < done - 2.0  # shown while the work goes on
    assert out.strip().splitlines()[-1].startswith("figS1: ")  # the final line, on stdout


@pytest.mark.parametrize("name, extra, stderr_tty", [("figS1", [], False),
                                                     ("fig2", ["--quiet"], True)])
def test_no_progress_without_a_terminal_or_with_quiet(tmp_path, name, extra, stderr_tty):
    """Exactly the final line (Fig S1's sweeps restart and have failed warm steps, which
    --verbose reports, test_verbose_...: not reported without it)."""
    code, out, err, _, _ = run([name, "--quick", "--out", str(tmp_path), *extra],
                               stderr_tty=stderr_tty)
    assert code == 0
    assert err.strip() == ""
    lines = out.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{name}: ")
    assert f"figures/{name}.png" in lines[0]


def test_json_is_one_object_whatever_the_terminal(tmp_path):
    code, out, err, _, _ = run(["solve", "--tol", "1e-3", "--json", "--out", str(tmp_path)],
                               stdout_tty=True, stderr_tty=True)
    assert code == 0, err
    assert err.strip() == ""  # no progress with --json
    record = json.loads(out)  # exactly one JSON object
    assert record["converged"] is True


def test_verbose_reports_failed_solves_and_restarts_one_line_each(tmp_path):
    """Fig S1's sweeps jump at both folds (restarts) and their warm steps fail past them."""
    code, out, err, _, _ = run(["figS1", "--quick", "--out", str(tmp_path), "--verbose"],
                               stderr_tty=False)
    assert code == 0
    notes = err.strip().splitlines()
    assert sum("restarted" in n for n in notes) >= 2  # forward and backward jumps
    assert all(n.startswith(("sweep point", "warm step", "tip-height step")) for n in notes)
    assert out.strip().splitlines()[-1].startswith("figS1: ")
