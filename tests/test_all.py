"""`replicate all --quick`: every figure's CSV, PNG and sidecar appear as one consistent set, no
cell holds NaN or infinity, and every figure redraws from its CSV + sidecar (--replot)."""

import csv
import json
import math

import pytest
from click.testing import CliRunner

from replicate import output, solver
from replicate.cli import cli
from replicate.registry import registry


def test_every_figure_writes_csv_png_and_sidecar(quick_all):
    for spec in registry():
        assert (quick_all.out / "data" / f"{spec.name}.csv").stat().st_size > 0, spec.name
        assert (quick_all.out / "figures" / f"{spec.name}.png").stat().st_size > 0, spec.name
        side = quick_all.sidecar(spec.name)
        assert side["config"]["quick"] is True and side["replicate_version"]
        assert spec.name in quick_all.text  # the final table of run times
    assert "total" in quick_all.text


def test_every_set_is_consistent(quick_all):
    """Each sidecar names the digest of every file of its set, and the files match."""
    for spec in registry():
        loaded = output.load(spec.name, quick_all.out)  # raises if a digest does not match
        assert set(loaded.record["digests"]) >= {"csv", "png"}
        assert "" in loaded.tables


def test_no_csv_holds_nan_or_infinity(quick_all):
    """Empty cells only in rows that did not converge or in a spec's sparse columns."""
    csvs = sorted((quick_all.out / "data").glob("*.csv"))
    assert len(csvs) >= len(registry())
    sparse = {c for spec in registry() for c in spec.sparse_columns}
    for path in csvs:
        with path.open() as fh:
            rows = list(csv.DictReader(fh))
        for row in rows:
            failed = row.get("converged", "True") == "False"
            for name, cell in row.items():
                if cell == "":
                    assert failed or name in sparse or not _numeric_column(rows, name), \
                        f"{path.name}: empty {name} in a converged row"
                    continue
                try:
                    value = float(cell)
                except ValueError:
                    continue
                assert math.isfinite(value), f"{path.name}: {name} = {cell}"


def _numeric_column(rows, name) -> bool:
    for row in rows:
        try:
            float(row[name])
            return True
        except ValueError:
            continue
    return False


#: Each figure's own `--replot` runs the code every figure's command shares (cli.make_command,
#: pipeline.replot); fig2's, the cheapest, in the default suite, the others with -m slow.
SINGLE_REPLOT = [name if name == "fig2" else pytest.param(name, marks=pytest.mark.slow(
    reason="repeats test_replicate_all_replot_redraws_every_figure_without_solving (each "
           "figure redrawn by pipeline.replot, byte for byte, nothing solved) through the "
           "figure's own command: another redraw of every figure"))
    for name in (s.name for s in registry())]


@pytest.mark.parametrize("name", SINGLE_REPLOT)
def test_replot_redraws_the_same_figure_without_solving(quick_all, name, monkeypatch):
    png = quick_all.out / "figures" / f"{name}.png"
    before = png.read_bytes()

    def no_solving(*args, **kwargs):
        raise AssertionError("--replot must not solve")

    monkeypatch.setattr(solver, "solve_bvp", no_solving)
    res = CliRunner().invoke(cli, [name, "--replot", "--out", str(quick_all.out)])
    assert res.exit_code == 0, res.output
    assert "replotted" in res.output
    assert png.read_bytes() == before  # the figure is drawn from the CSV in both runs
    assert output.load_run(name, quick_all.out)["replotted_utc"]  # in the untracked run record
    assert "replotted_utc" not in quick_all.sidecar(name)


def test_replicate_all_replot_redraws_every_figure_without_solving(quick_all, replotted):
    """`replicate all --replot` on a copy of the quick run (conftest.replotted, with the
    solver replaced by a failure): every figure redrawn from its CSV and sidecar, byte for byte
    the PNG it was computed with, nothing solved, the replot in the run record and not in the
    sidecar, each named in the table of times."""
    out = replotted.out
    for spec in registry():
        png = f"figures/{spec.name}.png"
        assert spec.name in replotted.figures
        assert (out / png).read_bytes() == (quick_all.out / png).read_bytes(), spec.name
        assert output.load_run(spec.name, out)["replotted_utc"]
        assert "replotted_utc" not in json.loads((out / "data" / f"{spec.name}.json")
                                                 .read_text())
        assert any(line.split()[:1] == [spec.name] for line in replotted.text.splitlines())
