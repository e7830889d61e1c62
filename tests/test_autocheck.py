"""AUTO-07p cross-check of the project's folds (replicate/autocheck.py).

The AUTO cases are skipped, with the reason, where AUTO-07p or gfortran is missing
(``apt-get install -y auto-07p gfortran``); the file-format tests always run.
"""

import numpy as np
import pytest

from replicate import autocheck
from replicate.model import Params
from replicate.solver import solve

UNAVAILABLE = autocheck.auto_unavailable()
needs_auto = pytest.mark.skipif(UNAVAILABLE is not None, reason=f"AUTO: {UNAVAILABLE}")

BRANCH = """\
   0   NDIM=   7   IPS =   4   IRS =   0   ILP =   1
   0    PT  TY  LAB    PAR(1)             L2-NORM            MAX U(1)           PAR(9)
   1     1   9    1  9.5238095238E-001  1.2656225965E+001  2.8199292748E+001 -9.9463189428E-001
   1    -2   0    0  9.4567150959E-001  1.2655728764E+001  2.8199184848E+001 -1.0004638555E+000
   1    30   5    2  1.0451377757E-001  1.2736925983E+001  2.7986600000E+001 -5.9241400000E+000
"""


def test_unavailable_names_the_missing_tool(monkeypatch):
    monkeypatch.setattr(autocheck.shutil, "which", lambda name: None)
    assert "gfortran" in autocheck.auto_unavailable()
    monkeypatch.setattr(autocheck.shutil, "which", lambda name: "/usr/bin/" + name)
    monkeypatch.setattr(autocheck, "auto_dir", lambda: None)
    assert "auto-07p" in autocheck.auto_unavailable()


def test_fortran_literals_round_trip():
    for v in (0.1, 1e-4, 397.88735772973837, 1.0 / 3.0):
        text = autocheck.fortran_real(v)
        assert "D" in text and float(text.replace("D", "e")) == v


def test_branch_file_reader(tmp_path):
    path = tmp_path / "fort.7"
    path.write_text(BRANCH)
    rows = autocheck.read_branch(path)
    assert [(r.pt, r.ty, r.lab) for r in rows] == [(1, 9, 1), (2, 0, 0), (30, 5, 2)]
    assert rows[2].lam == pytest.approx(0.10451377757) and rows[2].z0 == pytest.approx(-5.92414)
    path.write_text(BRANCH.replace("PAR(9)", "U(7)   "))
    with pytest.raises(ValueError, match="columns"):
        autocheck.read_branch(path)


def test_constants_file_has_the_known_good_settings():
    text = autocheck.constants_text(0.05, 1.0, -15.0)
    for key in ("NTST = 400", "NCOL = 4", "IAD = 3", "ILP = 1", "JAC = 1", "EPSL = 1e-08",
                "EPSU = 1e-08", "EPSS = 1e-06", "NDIM = 7", "NBC = 7", "ICP = [1, 9]"):
        assert key in text


@needs_auto
@pytest.mark.parametrize("variant", ["variational", "published"])
def test_fortran_rhs_matches_model(variant):
    """The generated Fortran FUNC (right-hand side in t and its analytic Jacobian) equals
    model.rhs / model.rhs_jac at every node of a converged tube; the t-column against a
    central difference of model.rhs."""
    sol = solve(Params(kappa=42.0, lambda0=0.011, d0=0.015, model=variant))
    f, jac = autocheck.fortran_rhs(sol)
    f_py, jac_py = autocheck.python_rhs(sol)
    assert np.max(np.abs(f - f_py) / np.maximum(np.abs(f_py), 1.0)) < 1e-10
    block = np.abs(jac[:, :6] - jac_py[:, :6]) / np.maximum(np.abs(jac_py[:, :6]), 1.0)
    assert np.max(block) < 1e-10
    col_scale = np.maximum(np.abs(jac_py[:, 6]).max(axis=1, keepdims=True), 1.0)
    assert np.max(np.abs(jac[:, 6] - jac_py[:, 6]) / col_scale) < 1e-6


@pytest.mark.slow
@needs_auto
@pytest.mark.parametrize("case", autocheck.CASES, ids=[c.name for c in autocheck.CASES])
def test_auto_limit_points_match_project_folds(case):
    check = autocheck.cross_check(case.base, case.lo, case.hi)
    print(check.summary())
    assert len(check.project) == case.n_folds
    assert len(check.auto) == case.n_folds  # no AUTO limit point where the project has no fold
    assert check.agrees(1e-7), check.summary()  # the project's folds are solved tight
    for p, a in zip(check.project, check.auto, strict=True):
        assert abs(a.length_nm - p.length_nm) < 1e-3
    assert check.auto_range_nm[1] > 200.0  # AUTO's branch reached a long tube
    assert check.auto_cpu_seconds > 0 and check.project_cpu_seconds > 0


def test_crosscheck_command_without_auto(monkeypatch, tmp_path):
    """Where AUTO-07p is missing: one line naming what is missing, exit status 1, nothing
    written."""
    from click.testing import CliRunner

    from replicate.cli import cli
    from replicate.commands import crosscheck

    monkeypatch.setattr(crosscheck, "auto_unavailable", lambda: "gfortran not found")
    res = CliRunner().invoke(cli, ["crosscheck", "--out", str(tmp_path)])
    assert res.exit_code == 1
    assert res.output.strip().splitlines() == [
        "Error: AUTO cross-check unavailable: gfortran not found"]
    assert not (tmp_path / "data" / "crosscheck.csv").exists()


@needs_auto
def test_crosscheck_command_one_case(tmp_path):
    """``replicate crosscheck`` at given parameters (published kappa 168 / D0 0.015, below the
    cusp): table, sidecar and figure; no fold and no AUTO limit point."""
    import json

    import pandas as pd
    from click.testing import CliRunner

    from replicate import output
    from replicate.cli import cli

    res = CliRunner().invoke(cli, ["crosscheck", "--kappa", "168", "--d0", "0.015", "--json",
                                   "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    record = json.loads(res.output)
    assert record["agree"] is True and len(record["cases"]) == 1
    assert record["cases"][0]["project_folds"] == record["cases"][0]["auto_limit_points"] == 0
    table = pd.read_csv(tmp_path / "data" / "crosscheck.csv")
    assert list(table["fold"]) == ["none"] and table["rel_diff"].isna().all()
    for col in ("case", "model", "kappa_pN_nm", "d0_per_nm", "project_lambda0_pN_per_nm",
                "auto_lambda0_pN_per_nm", "rel_diff", "project_length_nm", "auto_length_nm"):
        assert col in table
    # the run times are measurements of the run: in the untracked run record, not the CSV
    timed = output.load("crosscheck", tmp_path, run=True).tables[""]
    assert "project_seconds" not in table and {"project_seconds", "auto_seconds"} <= set(timed)
    assert (tmp_path / "figures" / "crosscheck.png").exists()
