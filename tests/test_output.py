"""The output pipeline: the writer's rules for missing numbers, one consistent set of files per
command, reading a set back, and the folder lock."""

import json
import math
import os
import subprocess
import sys

import pandas as pd
import pytest

from replicate import drawing, output


def test_writer_refuses_nan_in_a_converged_row_and_any_infinity():
    ok = pd.DataFrame({"x_nm": [1.0, math.nan], "converged": [True, False]})
    assert output.csv_text(ok).splitlines() == ["x_nm,converged", "1,True", ",False"]
    with pytest.raises(ValueError, match="NaN in converged rows: columns \\['x_nm'\\]"):
        output.csv_text(pd.DataFrame({"x_nm": [math.nan], "converged": [True]}))
    with pytest.raises(ValueError, match="NaN"):
        output.csv_text(pd.DataFrame({"x_nm": [1.0, math.nan]}))  # no converged column
    with pytest.raises(ValueError, match="infinite"):
        output.csv_text(pd.DataFrame({"x_nm": [math.inf], "converged": [False]}))
    # a column that applies to some rows only may be missing where it does not apply
    sparse = pd.DataFrame({"x_nm": [1.0, 2.0], "extra": [0.5, math.nan]})
    assert output.csv_text(sparse, sparse=("extra",)).splitlines()[2] == "2,"


def test_a_set_is_committed_whole_and_read_back_with_its_digests(tmp_path):
    s = output.OutputSet(tmp_path, "demo")
    s.table(pd.DataFrame({"a_nm": [1.0, 2.0]}))
    s.table(pd.DataFrame({"b_nm": [3.0]}), "extra")
    assert not (tmp_path / "data" / "demo.csv").exists()  # nothing in place before the commit
    record = s.commit({"answer": 42})
    loaded = output.load("demo", tmp_path)
    assert loaded.record["answer"] == 42 and set(loaded.tables) == {"", "extra"}
    assert list(loaded.tables["extra"]["b_nm"]) == [3.0]
    assert set(record["digests"]) == {"csv", "csv_extra"}
    assert not list(tmp_path.rglob("*.tmp"))  # no staged file left behind
    # a file of another run beside the sidecar is detected
    (tmp_path / "data" / "demo.csv").write_text("a_nm\n9\n")
    with pytest.raises(output.OutputError, match="does not match its sidecar"):
        output.load("demo", tmp_path)


def test_a_discarded_set_leaves_the_previous_one(tmp_path):
    first = output.OutputSet(tmp_path, "demo")
    first.table(pd.DataFrame({"a_nm": [1.0]}))
    first.commit({"run": 1})
    second = output.OutputSet(tmp_path, "demo")
    second.table(pd.DataFrame({"a_nm": [2.0]}))
    second.discard()
    loaded = output.load("demo", tmp_path)
    assert loaded.record["run"] == 1 and list(loaded.tables[""]["a_nm"]) == [1.0]
    assert not list(tmp_path.rglob("*.tmp"))


def test_missing_outputs_are_one_clear_error(tmp_path):
    with pytest.raises(output.OutputError, match="no outputs of fig5"):
        output.load("fig5", tmp_path)


def test_the_folder_lock_keeps_a_second_process_out(tmp_path):
    code = ("import sys, time; from replicate import output\n"
            "with output.folder_lock(sys.argv[1]):\n"
            "    print('locked', flush=True); time.sleep(30)\n")
    holder = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(output.OutputError, match=f"in use by another replicate run "
                                                      f"\\(pid {holder.pid}\\)"):
            with output.folder_lock(tmp_path):
                pass
    finally:
        holder.kill()
        holder.wait()
    with output.folder_lock(tmp_path):  # released with the process
        pass


def test_unusable_output_folders_are_refused_before_any_work(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    with pytest.raises(output.OutputError, match="not a folder"):
        output.prepare(blocker)
    with pytest.raises(output.OutputError, match="parent folder .* does not exist"):
        output.prepare(tmp_path / "missing" / "deeper")
    with pytest.raises(output.OutputError, match="parent folder .* is not a folder"):
        output.prepare(blocker / "under_a_file")
    if os.geteuid() != 0:  # root may write anywhere
        locked = tmp_path / "ro"
        locked.mkdir()
        locked.chmod(0o500)
        with pytest.raises(output.OutputError, match="cannot write"):
            output.prepare(locked)


def test_json_text_has_no_nan():
    assert json.loads(output.json_text({"x": math.nan, "y": [1.0, math.inf]})) == \
        {"x": None, "y": [1.0, None]}


def test_measurements_of_the_run_go_to_the_untracked_run_record(tmp_path):
    """Durations, time stamps and fig8's `parallel` leave the sidecar and the tables for
    data/<name>.run.json; the time limit max_seconds (a setting) stays; load(run=True) puts
    them back where they were."""
    record = {"answer": 42, "solver": {"max_seconds": 30.0},
              "series": [{"n": 1, "seconds": 0.5}, {"n": 2, "cpu_seconds": 0.7}],
              "parallel": {"workers": 2}, "cost_ms": {"dome": 3.0}, "odd/key~": {"seconds": 1}}
    s = output.OutputSet(tmp_path, "demo")
    s.table(pd.DataFrame({"a_nm": [1.0, 2.0], "seconds": [0.1, 0.2]}))
    made = s.commit(record, {"command": "test", "seconds": 9.0})
    side = json.loads((tmp_path / "data" / "demo.json").read_text())
    assert side["solver"] == {"max_seconds": 30.0} and side["series"] == [{"n": 1}, {"n": 2}]
    assert {"parallel", "cost_ms", "seconds", "command"}.isdisjoint(side)
    assert side["outputs"] == {"csv": "data/demo.csv", "json": "data/demo.json"}  # relative
    assert (tmp_path / "data" / "demo.csv").read_text() == "a_nm\n1\n2\n"
    run = output.load_run("demo", tmp_path)
    assert run["measured"]["/series/1/cpu_seconds"] == 0.7 and run["command"] == "test"
    assert run["measured"]["/odd~1key~0/seconds"] == 1  # RFC 6901 escapes
    assert run["columns"] == {"csv": {"seconds": [0.1, 0.2]}}
    full = output.load("demo", tmp_path, run=True)
    assert {k: full.record[k] for k in record} == record and full.record["seconds"] == 9.0
    assert list(full.tables[""]["seconds"]) == [0.1, 0.2]
    assert made["series"] == record["series"] and made["seconds"] == 9.0
    assert made["outputs"]["csv"] == str(tmp_path / "data" / "demo.csv")
    # a run record beside another sidecar is not this set's
    (tmp_path / "data" / "demo.json").write_text(json.dumps({**side, "answer": 43}))
    assert output.load_run("demo", tmp_path) is None
    assert "seconds" not in output.load("demo", tmp_path, run=True).record


def test_a_set_made_twice_is_byte_identical(tmp_path):
    """The same numbers make the same bytes: sidecar, CSV and PNG (no time stamps, no
    matplotlib version text), wherever the folder is."""
    def make(out):
        fig, axes = drawing.figure()
        axes[0, 0].plot([0, 1], [1, 0])
        s = output.OutputSet(out, "demo")
        s.table(pd.DataFrame({"a_nm": [0.1 + 0.2]}))
        s.figure(fig)
        s.commit({"x": 1, "created_utc": output.utc_now()}, output.run_facts(str(out)))
        return {p.relative_to(out): p.read_bytes() for p in out.rglob("*")
                if p.is_file() and not p.name.endswith(output.RUN_SUFFIX) and p.name != ".lock"}

    first, second = make(tmp_path / "a"), make(tmp_path / "b")
    assert first == second and len(first) == 3
    assert b"Software" not in first[output.paths(".", "demo")["png"]]
