"""`replicate compare`: rows matched on identifiers and inputs (interpolated along a curve),
per column the largest difference against the tolerance, units checked, findings compared as
values; exit 0 agree / 1 differ / 2 cannot compare. And a regeneration: the same figures made
twice are byte-identical and compare equal, a number moved beyond the tolerance is named."""

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from replicate import compare, output
from replicate.cli import cli

RTOL = 1e-6


def _curve(x: np.ndarray, branch: str = "dome") -> pd.DataFrame:
    return pd.DataFrame({"panel": "a", "branch": branch, "kappa_pN_nm": 42.0,
                         "lambda0_pN_per_nm": x, "length_nm": 100 + 50 * np.sin(30 * x),
                         "converged": True})


def test_units_are_parsed_from_the_column_names():
    assert compare.split_unit("lambda0_pN_per_nm") == ("lambda0", "pN_per_nm")
    assert compare.split_unit("energy_pN_nm") == ("energy", "pN_nm")
    assert compare.split_unit("coat_area_nm2") == ("coat_area", "nm2")
    assert compare.split_unit("energy_over_kappa") == ("energy_over_kappa", "")


def test_a_table_agrees_with_itself_and_a_moved_number_is_named():
    a = _curve(np.linspace(0.01, 0.05, 20))
    assert compare.compare_tables(a, a.copy(), RTOL).verdict == "agree"
    b = a.copy()
    b.loc[7, "length_nm"] *= 1 + 10 * RTOL
    res = compare.compare_tables(a, b, RTOL)
    assert res.verdict == "differ"
    bad = [c for c in res.columns if not c.agrees]
    assert [c.column for c in bad] == ["length_nm"] and bad[0].unit == "nm"
    magnitude = b["length_nm"].abs().max()  # relative to the curve's size
    assert bad[0].max_rel == pytest.approx(10 * RTOL * a.loc[7, "length_nm"] / magnitude)
    assert "lambda0_pN_per_nm=" in bad[0].where


def test_a_curve_sampled_at_other_points_is_interpolated():
    x = np.linspace(0.01, 0.05, 400)
    a, b = _curve(x[5:-5:7]), _curve(x)  # A's points lie between B's
    res = compare.compare_tables(a, b, RTOL, partial=True)
    length = next(c for c in res.columns if c.column == "length_nm")
    assert res.verdict == "agree" and length.interpolated == len(a)
    b.loc[b["lambda0_pN_per_nm"] > 0.03, "length_nm"] *= 1 + 1e-5  # one end of the curve moved
    res = compare.compare_tables(a, b, RTOL, partial=True)
    assert res.verdict == "differ"
    assert [c.column for c in res.columns if not c.agrees] == ["length_nm"]


def test_rows_without_a_partner_are_a_difference():
    a = _curve(np.linspace(0.01, 0.05, 20))
    b = pd.concat([a, _curve(np.linspace(0.01, 0.05, 20), "tube")], ignore_index=True)
    res = compare.compare_tables(a, b, RTOL)
    assert res.verdict == "differ" and res.unmatched_b == 20
    assert compare.compare_tables(a, b, RTOL, partial=True).verdict == "agree"
    res = compare.compare_tables(b, a, RTOL)
    assert res.unmatched_a == 20 and "branch=tube" in res.unmatched_where[0]


def test_a_users_table_without_our_curve_labels_is_matched_to_the_curve_it_follows():
    """B labels two curves per branch by `kind` (a sweep and a traced curve); A, a user's
    table, has no `kind`: each of A's curves is compared with the one of B it matches."""
    x = np.linspace(0.01, 0.05, 60)
    sweep = _curve(x[::6]).assign(kind="sweep", length_nm=lambda d: d["length_nm"] + 5)
    b = pd.concat([_curve(x).assign(kind="curve"), sweep], ignore_index=True)
    a = _curve(x[2:-2:4])
    res = compare.compare_tables(a, b, RTOL, partial=True)
    assert res.verdict == "agree" and res.unmatched_a == 0
    assert "kind=curve" in next(c for c in res.columns if c.column == "length_nm").where
    a["length_nm"] += 5  # now it follows the sweep rows
    res = compare.compare_tables(a, b, RTOL, partial=True)
    assert res.verdict == "agree"
    assert "kind=sweep" in next(c for c in res.columns if c.column == "length_nm").where
    a["length_nm"] -= 2  # and now neither
    assert compare.compare_tables(a, b, RTOL, partial=True).verdict == "differ"


def test_blocks_of_rows_at_one_parameter_value_are_matched_on_it():
    """Shapes: a block of rows per lambda0, matched on it, along arclength within a block."""
    s = np.linspace(0, 500, 50)
    a = pd.concat([pd.DataFrame({"panel": "a", "lambda0_pN_per_nm": lam, "arclength_nm": s,
                                 "r_nm": s / (1 + 10 * lam), "z_nm": -s * lam})
                   for lam in (0.1, 0.01, 0.001)], ignore_index=True)
    b = a.iloc[::-1].reset_index(drop=True)  # the same rows in another order
    b = b.sort_values("lambda0_pN_per_nm", kind="stable").reset_index(drop=True)
    assert compare.compare_tables(a, b, RTOL).verdict == "agree"
    b.loc[b["lambda0_pN_per_nm"] == 0.01, "z_nm"] *= 1.01
    res = compare.compare_tables(a, b, RTOL)
    bad = [c for c in res.columns if not c.agrees]
    assert [c.column for c in bad] == ["z_nm"] and "lambda0_pN_per_nm=0.01" in bad[0].where


def test_units_that_differ_and_missing_columns_cannot_be_compared():
    a = _curve(np.linspace(0.01, 0.05, 20))
    b = a.rename(columns={"length_nm": "length_um"}).assign(length_um=a["length_nm"] / 1e3)
    res = compare.compare_tables(a, b, RTOL)
    assert res.verdict == "cannot compare"
    assert res.problems == ["units differ: length_nm (nm) in A, length_um (um) in B"]
    res = compare.compare_tables(a, a.drop(columns=["length_nm"]), RTOL)
    assert res.problems == ["column length_nm of A is missing in B"]
    res = compare.compare_tables(a, a.rename(columns={"length_nm": "length"}), RTOL)
    assert "units differ: length_nm (nm) in A, length (no unit) in B" in res.problems


def test_numerics_and_measurements_are_not_judged():
    a = _curve(np.linspace(0.01, 0.05, 20)).assign(n_nodes=400, max_residual=1e-5,
                                                   seconds=1.0)
    b = a.assign(n_nodes=420, max_residual=3e-5, seconds=2.0)
    res = compare.compare_tables(a, b, RTOL)
    assert res.verdict == "agree"
    assert {c.column: c.judged for c in res.columns}["n_nodes"] is False
    assert "seconds" not in {c.column for c in res.columns}


def test_findings_are_compared_as_values():
    a = {"config": {"solver": {"tol": 1e-4}}, "series": [
        {"folds": [{"value": 0.0434, "length_nm": 148.5}, {"value": 0.0442}],
         "behaviour": "snapthrough", "seconds": 3.0, "n_points": 40}]}
    assert compare.compare_records(a, a, RTOL).verdict == "agree"
    moved = json.loads(json.dumps(a))
    moved["series"][0]["folds"][1]["value"] = 0.0443
    moved["series"][0]["seconds"] = 9.0  # a measurement: never compared
    moved["series"][0]["n_points"] = 41  # numerics: reported, not judged
    res = compare.compare_records(a, moved, RTOL)
    assert res.verdict == "differ" and res.worst().where == "/series/0/folds/1/value"
    one_fold = json.loads(json.dumps(a))
    del one_fold["series"][0]["folds"][1]
    res = compare.compare_records(a, one_fold, RTOL)
    assert res.verdict == "differ"
    assert next(c for c in res.columns if c.mismatched).where == "/series/0/folds/#"


def test_the_default_tolerance_is_the_accuracy_studys_bound():
    study = pd.DataFrame({"state": ["dome", "tube", "dome", "tube"],
                          "tol": [1e-3, 1e-3, 1e-4, 1e-4], "n_initial": 400,
                          "converged": True, "relerr_length_nm": [2e-4, 1e-4, 3e-6, 1e-6],
                          "relerr_radius_nm": [5e-5, 9e-5, 2e-6, 4e-6]})
    assert compare.accuracy_bound(study, 1e-4) == 4e-6
    assert compare.accuracy_bound(study, 3e-4) == 2e-4  # the study's next looser tolerance
    side = {"config": {"solver": {"tol": 1e-4, "n_initial": 400}}}
    quick = {"config": {"solver": {"tol": 1e-3, "n_initial": 400}}}
    assert compare.set_tolerance(side, quick, study, None).rtol == pytest.approx(2.04e-4)
    assert compare.set_tolerance(side, None, study, None).rtol == pytest.approx(8e-6)
    assert compare.set_tolerance(None, None, study, 1e-3).rtol == 1e-3
    with pytest.raises(compare.CompareError, match="give --rtol"):
        compare.set_tolerance(None, None, study, None)


def _files(tmp_path, a: pd.DataFrame, b: pd.DataFrame):
    pa, pb = tmp_path / "a.csv", tmp_path / "b.csv"
    pa.write_text(output.csv_text(a))
    pb.write_text(output.csv_text(b))
    return [str(pa), str(pb)]


def test_command_exit_status_and_json(tmp_path):
    a = _curve(np.linspace(0.01, 0.05, 20))
    runner = CliRunner()
    args = ["--rtol", "1e-6", "--out", str(tmp_path / "cmp")]
    res = runner.invoke(cli, ["compare", *_files(tmp_path, a, a), *args])
    assert res.exit_code == 0, res.output
    assert "AGREE" in res.output and (tmp_path / "cmp" / "figures" / "compare_a.png").exists()
    b = a.assign(length_nm=a["length_nm"] * (1 + 1e-5))
    res = runner.invoke(cli, ["compare", *_files(tmp_path, a, b), *args, "--json"])
    assert res.exit_code == 1
    record = json.loads(res.output)  # exactly one JSON object
    assert record["verdict"] == "differ"
    assert [c["column"] for c in record["tables"][0]["columns"] if not c["agrees"]] == \
        ["length_nm"]
    b = a.rename(columns={"length_nm": "length_um"})
    res = runner.invoke(cli, ["compare", *_files(tmp_path, a, b), *args])
    assert res.exit_code == 2 and "units differ: length_nm (nm) in A, length_um (um) in B" \
        in res.output
    res = runner.invoke(cli, ["compare", *_files(tmp_path, a, a), "--no-plots"])
    assert res.exit_code == 2 and "give --rtol" in res.output  # no sidecar, no tolerance
    res = runner.invoke(cli, ["compare", str(tmp_path / "nope"), str(tmp_path)])
    assert res.exit_code == 2 and res.output.count("\n") == 1


QUICK_FIGURES = ("fig2", "fig3", "fig4")
ACCURACY = Path(__file__).resolve().parents[1] / "data" / "accuracy.csv"


def _tracked(root):
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*")
            if p.is_file() and not p.name.endswith(output.RUN_SUFFIX) and p.name != ".lock"}


def _copy_set(src: Path, dst: Path, name: str) -> None:
    """The files of ``name``'s set under ``src`` (its sidecar, what it lists, its run record)
    copied to the same places under ``dst``."""
    side = output.paths(src, name)["json"]
    rels = [*json.loads(side.read_text())["outputs"].values(),
            *(p.relative_to(src).as_posix() for p in (side, output.paths(src, name)["run"]))]
    for rel in rels:
        (dst / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src / rel, dst / rel)


def test_regenerated_figures_are_identical_and_a_moved_number_is_named(quick_all, tmp_path):
    """Quick figures made twice into two folders, once by their commands one after another and
    once as replicate all makes them, on two worker processes at once (the session's
    `replicate all --quick` run, conftest.quick_all, its sets of these figures copied):
    byte-identical tracked files (the run records aside) and `compare` exit 0; one number moved
    beyond the tolerance: exit 1 naming the column."""
    runner = CliRunner()
    for fig in QUICK_FIGURES:
        res = runner.invoke(cli, [fig, "--quick", "--out", str(tmp_path / "one")])
        assert res.exit_code == 0, res.output
        _copy_set(quick_all.out, tmp_path / "two", fig)
    one, two = _tracked(tmp_path / "one"), _tracked(tmp_path / "two")
    assert set(one) == set(two) and len(one) >= 3 * len(QUICK_FIGURES)
    assert [k for k in one if one[k] != two[k]] == []
    assert (tmp_path / "one" / "data" / "fig2.run.json").exists()
    # the default tolerance: the committed accuracy study's bound at the sets' settings
    args = ["compare", str(tmp_path / "one"), str(tmp_path / "two"), "--no-plots",
            "--accuracy", str(ACCURACY)]
    res = runner.invoke(cli, args)
    assert res.exit_code == 0, res.output
    # move one tip height of fig3 by 1e-3 (relative; the bound at the quick tol 1e-3 is ~1.7e-4)
    # in the second set, as another run would
    # (the sidecar names the new file's digest)
    path = output.table_path(tmp_path / "two", "fig3", "summary")
    lines = path.read_text().splitlines()
    column = lines[0].split(",").index("length_nm")
    cells = lines[3].split(",")
    cells[column] = f"{float(cells[column]) * (1 + 1e-3):.10g}"
    lines[3] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    side = output.paths(tmp_path / "two", "fig3")["json"]
    record = json.loads(side.read_text())
    record["digests"]["csv_summary"] = output.sha256(path.read_bytes())
    side.write_text(output.json_text(record))
    res = runner.invoke(cli, [*args, "--json"])
    assert res.exit_code == 1, res.output
    tables = {t["name"]: t for t in json.loads(res.output)["tables"]}
    assert [t for t, v in tables.items() if v["verdict"] != "agree"] == ["fig3_summary.csv"]
    assert [c["column"] for c in tables["fig3_summary.csv"]["columns"] if not c["agrees"]] \
        == ["length_nm"]
    shutil.rmtree(tmp_path / "two")
    res = runner.invoke(cli, args)
    assert res.exit_code == 2 and "does not exist" in res.output
