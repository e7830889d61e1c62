import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from replicate import Params, SolverSettings, equilibrium
from replicate.parallel import single_threaded_blas


@pytest.fixture(scope="session")
def dome():
    """A shallow dome at the paper's parameters (kappa 42, lambda0 0.05)."""
    return equilibrium(Params(lambda0=0.05))


@pytest.fixture(scope="session")
def tube():
    """A long tube: kappa 42, lambda0 0.002, D0 0.015, coat 37,700 nm^2 (l ~ 265 nm >> R)."""
    return equilibrium(Params(lambda0=0.002))


@pytest.fixture(scope="session")
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def tight():
    return SolverSettings(tol=1e-5)


@dataclass(frozen=True)
class QuickRun:
    """The outputs of one ``replicate all --quick`` run (computed once per test session)."""

    out: Path
    text: str

    def csv(self, name: str) -> pd.DataFrame:
        return pd.read_csv(self.out / "data" / f"{name}.csv")

    def sidecar(self, name: str) -> dict:
        """The sidecar of ``name``, its ``outputs`` (relative to the output root in the file)
        as paths under ``out``, as :func:`replicate.pipeline.run_figure` returns them."""
        record = json.loads((self.out / "data" / f"{name}.json").read_text())
        return {**record, "outputs": {k: str(self.out / v) for k, v in record["outputs"].items()}}


@pytest.fixture(scope="session")
def quick_all(tmp_path_factory) -> QuickRun:
    """`replicate all --quick` into a temporary folder, once: the figure tests read its
    outputs instead of computing the figures again."""
    from replicate.cli import cli

    out = tmp_path_factory.mktemp("all")
    res = CliRunner().invoke(cli, ["all", "--quick", "--out", str(out)])
    assert res.exit_code == 0, res.output
    return QuickRun(out, res.output)


@dataclass(frozen=True)
class Replotted:
    """``replicate all --replot`` on a copy of the quick run: its folder, what it printed, and
    every figure it drew (by name, as saved to its PNG), with nothing solved."""

    out: Path
    text: str
    figures: dict


@pytest.fixture(scope="session")
def replotted(quick_all, tmp_path_factory) -> Replotted:
    """`replicate all --replot` on a copy of the quick run, once, with the solver replaced by
    a failure (a replot must not solve): test_all checks the redrawn set, test_figure_style
    the figures it drew (drawing every figure of the run once more for the style checks alone
    cost about 10 CPU-s)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from replicate import output, solver
    from replicate.cli import cli

    def no_solving(*args, **kwargs):
        raise AssertionError("--replot must not solve")

    out = tmp_path_factory.mktemp("replotted") / "all"
    shutil.copytree(quick_all.out, out)
    figures = {}
    stage = output.OutputSet.figure

    def keep(staged, fig):  # every PNG a replot writes is staged here
        stage(staged, fig)  # saves and closes it: closing takes its canvas, given back here
        FigureCanvasAgg(fig)
        figures[staged.name] = fig

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(solver, "solve_bvp", no_solving)
        mp.setattr(output.OutputSet, "figure", keep)
        res = CliRunner().invoke(cli, ["all", "--replot", "--out", str(out)])
    assert res.exit_code == 0, res.output
    return Replotted(out, res.output, figures)


def pytest_configure(config) -> None:
    """The suite's processes use one BLAS thread, as the `replicate` command does."""
    single_threaded_blas()


def pytest_collection_modifyitems(items) -> None:
    """Under pytest-xdist (``--dist loadgroup``) every test that reads the quick run goes to
    one worker, which computes it once while the other worker runs the rest."""
    for item in items:
        if "quick_all" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("quick_all"))


# ---------------------------------------------------------------- a solved set to copy


@pytest.fixture(scope="session")
def solved(tmp_path_factory) -> Path:
    """A `replicate solve --tol 1e-3` output set (kappa 42), computed once per test process;
    copy it (:func:`previous`), never change it."""
    from cli_helpers import QUICK, run_cli

    out = tmp_path_factory.mktemp("solved")
    assert run_cli(["solve", *QUICK, "--out", str(out)]).code == 0
    return out


@pytest.fixture
def previous(solved, tmp_path) -> Path:
    """A fresh copy of the solved set (its sidecar's recorded paths are relative: load() reads
    a set where it is)."""
    out = tmp_path / "out"
    shutil.copytree(solved, out)
    return out
