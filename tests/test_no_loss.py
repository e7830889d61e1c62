"""Nothing a user owns is overwritten (issue 23, items 1, 3 and 4): links are never followed
for files the project makes, only the names it generated are removed, a set that fails its
check is refused by its readers, a command's side effects are part of its commit and
``replicate all`` holds its folder for its whole run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pandas as pd
import pytest
from cli_helpers import (
    ENV,
    QUICK,
    cli_script,
    one_error_line,
    run_cli,
    wait_for,
)

from replicate import output
from replicate.pipeline import RunConfig
from replicate.solver import SolverSettings

# ---------------------------------------------------------------- 1. links and removal


def test_a_symlinked_lock_is_refused_and_the_users_file_is_untouched(previous, tmp_path):
    """On main `ln -sf ~/notes.txt OUT/.lock` made the lock write `pid N` into the notes."""
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n")
    (previous / ".lock").unlink(missing_ok=True)
    (previous / ".lock").symlink_to(notes)
    one_error_line(run_cli(["solve", *QUICK, "--out", str(previous)]), 2, ".lock",
                   "symbolic link")
    assert notes.read_text() == "my notes\n"


@pytest.mark.parametrize("kind", ["folder", "dangling link"])
def test_a_lock_that_is_a_folder_or_a_dangling_link_is_one_line_exit_2(previous, kind):
    """On main both were an "unexpected ... a bug" error, exit 1."""
    lock = previous / ".lock"
    lock.unlink(missing_ok=True)
    if kind == "folder":
        lock.mkdir()
    else:
        lock.symlink_to(previous / "nowhere")
    one_error_line(run_cli(["solve", *QUICK, "--out", str(previous)]), 2, ".lock")
    assert not (previous / "nowhere").exists()  # the link was not followed to create it


def test_clean_up_removes_only_what_a_killed_run_left(previous):
    """On main every `.*.tmp` / `.*.bak` in data/ and figures/ was deleted, a user's own too;
    now only the names the lock's journal lists (what a run made) go."""
    mine = [previous / "data" / ".notes.tmp", previous / "figures" / ".solve.png.bak",
            previous / "data" / ".solve.csv.0123abcd.tmp"]
    for f in mine:
        f.write_text("mine\n")
    assert run_cli(["solve", *QUICK, "--kappa", "42.5", "--out", str(previous)]).code == 0
    assert all(f.read_text() == "mine\n" for f in mine)


def test_a_killed_runs_temporary_file_is_removed_by_the_next_run(previous):
    """The journal works: a run killed after making its temporary file (journalled before it
    was made) leaves it; the next holder of the folder removes exactly that file."""
    marker = previous.parent / "staged"
    inject = ("import os, time\nfrom replicate import output\n_write = output.write_new\n"
              "def stop(path, data):\n    _write(path, data)\n"
              "    if path.name.startswith('.solve.csv.'):\n"
              f"        open({str(marker)!r}, 'w').close()\n        time.sleep(60)\n"
              "output.write_new = stop\n")
    proc = subprocess.Popen([*cli_script(inject), "solve", *QUICK, "--out", str(previous)],
                            env=ENV, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(marker, proc, 60)
    finally:
        proc.kill()
        proc.wait()
    left = list((previous / "data").glob(".solve.csv.*.tmp"))
    assert len(left) == 1
    user = previous / "data" / ".solve.csv.fedcba98.tmp"  # our pattern, but not journalled
    user.write_text("mine\n")
    assert run_cli(["solve", *QUICK, "--out", str(previous)]).code == 0
    assert not left[0].exists() and user.read_text() == "mine\n"


def test_a_link_at_an_output_name_is_refused_before_the_work(previous, tmp_path):
    """A set's file that is a link (here to a user's file) is never written through or
    replaced: one line, exit 2, before anything is solved."""
    target = tmp_path / "mine.csv"
    target.write_text("my table\n")
    csv = previous / "data" / "solve.csv"
    csv.unlink()
    csv.symlink_to(target)
    t0 = time.perf_counter()
    one_error_line(run_cli(["solve", *QUICK, "--out", str(previous)]), 2, "solve.csv",
                   "symbolic link")
    assert time.perf_counter() - t0 < 1.0
    assert target.read_text() == "my table\n" and csv.is_symlink()


def test_every_new_file_is_made_exclusively(tmp_path):
    """output.write_new never opens an existing name (file or link)."""
    victim = tmp_path / "victim"
    victim.write_text("keep\n")
    (tmp_path / "link").symlink_to(victim)
    for name in ("victim", "link"):
        with pytest.raises(FileExistsError):
            output.write_new(tmp_path / name, b"x")
    assert victim.read_text() == "keep\n"


# ---------------------------------------------------------------- 3. a failing set is refused


def test_the_ledger_refuses_an_edited_figure_set_unless_recompute(tmp_path):
    """On main `replicate claims` recomputed an edited data/fig2.csv and wrote over it, exit 0,
    nothing said: a missing set and one failing its digests were treated alike."""
    from replicate import ledger

    assert run_cli(["fig2", "--quick", "--out", str(tmp_path)]).code == 0
    csv = tmp_path / "data" / "fig2.csv"
    csv.write_text(csv.read_text().replace("0.", "9.", 1))
    edited = csv.read_bytes()
    cfg = RunConfig(quick=True, settings=SolverSettings(tol=1e-3), out=tmp_path)
    with pytest.raises(output.InvalidOutput, match="fig2.csv .*--recompute"):
        ledger.Sources(cfg).output("fig2")
    assert csv.read_bytes() == edited
    src = ledger.Sources(RunConfig(quick=True, settings=cfg.settings, out=tmp_path,
                                   options={"recompute": True}))
    src.output("fig2")
    assert src.recomputed == ["fig2"] and csv.read_bytes() != edited
    output.load("fig2", tmp_path)  # whole again
    # a missing set is still computed without asking
    for f in (tmp_path / "data").glob("fig2*"):
        f.unlink()
    src = ledger.Sources(cfg)
    src.output("fig2")
    assert src.recomputed == ["fig2"]


def test_replot_makes_a_deleted_png(previous):
    """On main `--replot` refused a set whose PNG was deleted (the PNG is what it makes)."""
    png = previous / "figures" / "solve.png"
    png.unlink()
    res = run_cli(["solve", "--replot", "--out", str(previous)])
    assert res.code == 0, res.err
    assert png.is_file()
    output.load("solve", previous)


# ---------------------------------------------------------------- 4. side effects in the commit


def test_a_companion_is_replaced_in_the_commit_and_put_back_if_it_fails(tmp_path, monkeypatch):
    """The README the ledger rewrites is staged with its set: nothing changes before the
    commit, and a failed commit leaves the README as it was."""
    readme = tmp_path / "README.md"
    readme.write_text("old\n")
    s = output.OutputSet(tmp_path, "demo")
    s.table(pd.DataFrame({"a_nm": [1.0]}))
    s.companion("README.md", "new\n")
    assert readme.read_text() == "old\n"  # not during the computation
    real = os.replace

    def refuse_csv(src, dst):
        if str(dst).endswith("demo.csv") and ".tmp" in str(src):
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", refuse_csv)
    with pytest.raises(output.OutputError, match="previous ones are kept"):
        s.commit({"x": 1})
    assert readme.read_text() == "old\n"
    monkeypatch.setattr(os, "replace", real)
    s = output.OutputSet(tmp_path, "demo")
    s.table(pd.DataFrame({"a_nm": [1.0]}))
    s.companion("README.md", "new\n")
    record = s.commit({"x": 1})
    assert readme.read_text() == "new\n" and "README.md" not in str(record["outputs"])
    assert not list(tmp_path.rglob(".*.tmp"))


def test_claims_readme_without_a_readme_fails_before_any_work(tmp_path):
    """On main it failed after about 20 s of computing."""
    t0 = time.perf_counter()
    one_error_line(run_cli(["claims", "--quick", "--readme", "--out", str(tmp_path)]), 2,
                   "--readme", "README.md")
    assert time.perf_counter() - t0 < 2.0
    assert not list((tmp_path / "data").glob("*.csv"))


def test_claims_records_neither_readme_nor_recompute_in_its_sidecar():
    """The tracked claims.json is the same with or without --readme (and --recompute)."""
    from replicate.commands.claims import SPEC

    base = RunConfig(quick=True, options={"readme": False, "recompute": False})
    both = RunConfig(quick=True, options={"readme": True, "recompute": True})
    assert SPEC.config_of(base) == SPEC.config_of(both)
    assert "readme" not in SPEC.config_of(both)


def test_the_ledgers_files_are_members_of_its_set(quick_all):
    """data/findings.csv and data/claims.md are files of the claims set (digested, compared by
    `replicate compare`); on main they were written beside it."""
    loaded = output.load("claims", quick_all.out)
    outputs = loaded.record["outputs"]
    assert outputs["csv_findings"] == "data/findings.csv"
    assert outputs["markdown"] == "data/claims.md"
    assert {"csv_findings", "markdown"} <= set(loaded.record["digests"])
    assert "findings" in loaded.tables and len(loaded.tables["findings"]) == \
        loaded.record["findings"]["rows"]
    assert "beside" not in loaded.record and "readme" not in loaded.record["config"]
    (quick_all.out / "data" / "claims.md").read_text()  # in place


def test_all_holds_its_folder_for_its_whole_run(tmp_path, monkeypatch):
    """Between two figures another process cannot take the folder (on main `all` took the
    lock per figure, so another run could slip in between)."""
    from replicate import cli as cli_module
    from replicate import registry
    from replicate.commands import solve

    probe = ("import sys\nfrom replicate import output\n"
             "try:\n    with output.folder_lock(sys.argv[1]):\n        print('took it')\n"
             "except output.OutputError as exc:\n    print('refused:', exc)\n")
    seen = []

    def replot(spec, out, name):
        seen.append(subprocess.run([sys.executable, "-c", probe, str(out)], env=ENV,
                                   capture_output=True, text=True, timeout=60).stdout)

    monkeypatch.setattr(registry, "registry", lambda: [solve.SPEC, solve.SPEC])
    monkeypatch.setattr(cli_module, "replot", replot)
    res = run_cli(["all", "--replot", "--out", str(tmp_path)])
    assert res.code == 0, res.err
    assert len(seen) == 2 and all(s.startswith("refused:") and "in use" in s for s in seen), seen


def test_all_with_a_model_a_command_cannot_take_skips_it_before_any_work(tmp_path,
                                                                         monkeypatch):
    """`all --model published` ran two minutes, then stopped at thermal (exit 2); now thermal
    is skipped, said on stderr before the first figure, and the rest runs."""
    from replicate import batch, registry
    from replicate.commands import solve, thermal

    ran = []

    def run_figure(spec, cfg, out, command=None):
        ran.append((spec.name, cfg.model))
        return {"seconds": 0.0, "warnings": [], "outputs": {}}

    monkeypatch.setattr(registry, "registry", lambda: [solve.SPEC, thermal.SPEC])
    monkeypatch.setattr(batch, "run_figure", run_figure)  # all runs figures through batch
    res = run_cli(["all", "--model", "published", "--workers", "1", "--out", str(tmp_path)])
    assert res.code == 0, res.err
    assert ran == [("solve", "published")]
    assert len(res.err) == 1 and res.err[0].startswith("Warning: skipping thermal")
    assert "--model variational" in res.err[0]
    monkeypatch.undo()
    t0 = time.perf_counter()  # on its own, the command refuses the model before any work
    one_error_line(run_cli(["thermal", "--model", "published", "--out", str(tmp_path)]), 2,
                   "--model variational")
    assert time.perf_counter() - t0 < 1.0


def test_a_worker_journals_into_the_holders_lock(tmp_path):
    """`replicate all`'s workers take no lock: a worker process joins the holder's
    (output.join_held), so the temporary files it makes are in the journal the next holder
    reads; a worker never joins through a link."""
    out = tmp_path / "out"
    worker = ("import sys\nfrom pathlib import Path\nfrom replicate import output\n"
              "output.join_held(sys.argv[1])\n"
              "output._journal(Path(sys.argv[1]) / 'data' / '.fig2.csv.0123abcd.tmp')\n")
    with output.folder_lock(out):
        (out / "data").mkdir(exist_ok=True)
        subprocess.run([sys.executable, "-c", worker, str(out)], env=ENV, check=True, timeout=60)
        output._journal(out / "data" / ".fig3.csv.89abcdef.tmp")  # the holder's, after it
        journal = (out / output.LOCK_NAME).read_text().splitlines()
    assert journal[0] == f"pid {os.getpid()}"
    assert journal[1:] == ["data/.fig2.csv.0123abcd.tmp", "data/.fig3.csv.89abcdef.tmp"]
    linked = tmp_path / "linked"
    linked.mkdir()
    (linked / output.LOCK_NAME).symlink_to(tmp_path / "notes.txt")
    with pytest.raises(output.OutputError, match="symbolic link"):
        output.join_held(linked)
    assert not (tmp_path / "notes.txt").exists()
