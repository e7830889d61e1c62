"""What the tests of the command line share: the `replicate` command in this process
(:func:`run_cli`) or as a subprocess with a fault-injecting prelude (:func:`cli_script`), the
checks of one error line and of an output folder's files, and waiting for a subprocess to
reach a point (:func:`wait_for`)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

from click.testing import CliRunner

from replicate.cli import cli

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


def wait_for(marker: Path, proc: subprocess.Popen, timeout: float = 60.0) -> None:
    """Wait until ``proc`` has made the file ``marker`` (a point its injected prelude reaches);
    fails if it ends first or takes longer than ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not marker.exists():
        assert proc.poll() is None and time.monotonic() < deadline, \
            proc.stderr.read() if proc.stderr else proc.returncode
        time.sleep(0.05)
