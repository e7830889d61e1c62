"""The `replicate` process: a command by its name imports its own module only, and a successful
run that ends without the interpreter's teardown has still written and flushed everything (and
keeps the normal exit under a profiler, whose data is written at exit)."""

from __future__ import annotations

import json
import subprocess
import sys

from cli_helpers import ENV, cli_script

from replicate.registry import spec_named, specs


def test_a_name_finds_its_spec_and_an_alias_none():
    by_name = {s.name: s for s in specs()}
    for name, spec in by_name.items():
        assert spec_named(name) is spec
    assert spec_named("scaling") is None and spec_named("nope") is None


def test_one_command_imports_its_module_and_not_the_others(tmp_path):
    code = ("import sys\nfrom replicate.cli import cli\n"
            "cli.get_command(None, 'fig2')\n"
            "print(sorted(m for m in sys.modules if m.startswith('replicate.')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=ENV,
                         check=True).stdout
    loaded = set(eval(out))  # noqa: S307 (our own printed list)
    assert "replicate.figures.fig2" in loaded
    assert not loaded & {"replicate.figures.fig8", "replicate.commands.claims",
                         "replicate.ledger", "replicate.commands.crosscheck"}


def test_a_successful_run_has_written_and_flushed_everything(tmp_path):
    proc = subprocess.run([*cli_script(), "solve", "--tol", "1e-3", "--out", str(tmp_path),
                           "--json"], capture_output=True, text=True, env=ENV, timeout=120)
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)  # the whole JSON object reached the pipe
    assert record["length_nm"] > 0
    for name in ("data/solve.csv", "data/solve.json", "figures/solve.png"):
        assert (tmp_path / name).stat().st_size > 0, name


def test_a_profiled_run_still_writes_its_profile(tmp_path):
    prof = tmp_path / "run.prof"
    script = tmp_path / "replicate_main.py"
    script.write_text(cli_script()[2])
    proc = subprocess.run([sys.executable, "-m", "cProfile", "-o", str(prof), str(script),
                           "fig2", "--help"], capture_output=True, text=True, env=ENV,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert prof.stat().st_size > 0
