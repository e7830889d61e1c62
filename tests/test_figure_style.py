"""What a reader sees, on every figure the project draws: nothing covers data (legends,
insets, figure legends), a legend lists only styles that are drawn, no text is under 7 pt, the
panels are lettered (a), (b), ... in order, every label is mathtext from the registry (no code
names such as ``lambda0`` or ``nm^2``), the title names the model, and laying a figure out and
saving it costs one layout pass.

The figures are redrawn from written outputs: those of the one ``replicate all --quick`` run
(as ``replicate all --replot`` draws them, conftest.replotted), the committed ``data/`` of the
studies ``replicate all`` does not run (fold curves, AUTO-07p cross-check, accuracy, stress),
and a quick run of the single-case commands.
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib.text
import pytest
from click.testing import CliRunner

from replicate import drawing
from replicate.cli import cli
from replicate.drawing.labels import tex
from replicate.parameters import label
from replicate.pipeline import load
from replicate.registry import registry, specs

ROOT = Path(__file__).resolve().parents[1]

#: (spec, output name) of the studies redrawn from the committed data/.
COMMITTED = [("folds", "folds_lambda0_d0"), ("crosscheck", None), ("accuracy", None),
             ("stress", None)]
#: (spec, output name, command line) of the single-case commands, run quick here.
SINGLE = [("solve", None, ["solve", "--quick"]), ("pull", None, ["pull", "--quick"]),
          ("continue", "continue_lambda0",
           ["continue", "--quick", "--from", "0.004", "--to", "0.007"])]
#: Figures whose title need not name a model: both models, or each case its own.
NO_MODEL = {"accuracy", "claims", "crosscheck"}

#: Code names a figure must not show outside mathtext.
CODE = re.compile(r"lambda|kappa|\bD0\b|\^2|sqrt|kBT|\bf_L\b|\bR0\b|_eff|_tube")


def _spec(name: str):
    return next(s for s in specs() if s.name == name)


def _texts(fig) -> list[matplotlib.text.Text]:
    return [t for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text()]


def _check(name: str, fig) -> None:
    """Every check of this file on one figure (see the module docstring); closes it."""
    import matplotlib.pyplot as plt

    try:
        _checks(name, fig)
    finally:
        plt.close(fig)


def _checks(name: str, fig) -> None:
    assert drawing.covered(fig) == [], name
    assert drawing.unused_entries(fig) == [], name
    small = {(t.get_text(), t.get_fontsize()) for t in _texts(fig)
             if t.get_fontsize() < drawing.MIN_FONT_PT}
    assert small == set(), name
    plain = {t.get_text() for t in _texts(fig)
             if CODE.search(re.sub(r"\$[^$]*\$", "", t.get_text()))}
    assert plain == set(), name
    letters = [ax.get_title(loc="left").split(" ")[0] for ax in fig.axes
               if ax.get_title(loc="left").startswith("(")]
    assert letters == [f"({chr(ord('a') + i)})" for i in range(len(letters))], name
    assert letters, name
    if name not in NO_MODEL:
        titles = [fig.get_suptitle(), *(ax.get_title(loc="left") for ax in fig.axes)]
        assert any("model" in t for t in titles), name


@pytest.mark.parametrize("name", [s.name for s in registry()])
def test_every_figure_of_replicate_all_reads_at_a_glance(replotted, name):
    """The figure as `replicate all --replot` drew it from the quick run and saved it."""
    _check(name, replotted.figures[name])


@pytest.mark.parametrize("name,output", COMMITTED)
def test_every_study_figure_reads_at_a_glance(name, output):
    spec = _spec(name)
    _check(name, spec.plot(load(spec, ROOT, output)))


@pytest.fixture(scope="module")
def single_runs(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("single")
    for _, _, args in SINGLE:
        res = CliRunner().invoke(cli, [*args, "--out", str(out)])
        assert res.exit_code == 0, res.output
    return out


@pytest.mark.parametrize("name,output", [(n, o) for n, o, _ in SINGLE])
def test_every_single_case_figure_reads_at_a_glance(single_runs, name, output):
    spec = _spec(name)
    _check(name, spec.plot(load(spec, single_runs, output)))


# ---------------------------------------------------------------- the pieces


def test_labels_come_from_the_registry():
    assert label("lambda0") == r"$\lambda_0$ (pN/nm)"
    assert label("coat_area_nm2") == r"$a_\mathrm{coat}$ (nm$^2$)"
    assert label("length_nm") == "tube length $l$ (nm)"
    assert label("energy_over_kappa") == r"$E/\kappa$"
    assert drawing.value("kappa", 42.0) == r"$\kappa$ = 42 pN nm"
    with pytest.raises(KeyError):
        label("no_such_column")


def test_series_names_of_the_tables_become_mathtext():
    """The CSVs keep plain series names (``kappa = 42 pN nm``); the figures show them in
    mathtext, leaving words that contain a symbol and text already in mathtext alone."""
    assert tex("kappa = 42 pN nm") == r"$\kappa$ = 42 pN nm"
    assert tex("D0 = 0.017 1/nm, coat = 35,625 nm^2") == \
        r"$D_0$ = 0.017 1/nm, $a_\mathrm{coat}$ = 35,625 nm$^2$"
    assert tex("lambda0 decreasing, the coat edge") == r"$\lambda_0$ decreasing, the coat edge"
    assert tex(r"$\lambda_0$ and kappa") == r"$\lambda_0$ and $\kappa$"
    assert tex("D0s and kappas") == "D0s and kappas"


def test_the_checks_find_what_they_look_for():
    """covered names a figure legend over data and a legend that sticks out over an axis,
    unused_entries a legend entry of a style nothing is drawn with (stress's legend listed
    statuses that did not occur)."""
    from matplotlib.patches import Patch

    fig, axes = drawing.figure(1, 1, (3.0, 2.0))
    ax = axes[0, 0]
    ax.plot([0, 1], [0, 1], "-", label="drawn")
    ax.legend(handles=[*ax.get_legend_handles_labels()[0], Patch(color="red", label="failed")])
    fig.legend(*ax.get_legend_handles_labels(), loc="center")  # over the line
    assert drawing.unused_entries(fig) == ["legend entry 'failed': no ('area', (1.0, 0.0, 0.0)) "
                                           "drawn"]
    assert any("figure legend over" in c for c in drawing.covered(fig))

    fig, axes = drawing.figure(1, 1, (3.0, 2.0))
    axes[0, 0].plot([0, 1], [0, 1], "-", label="a curve")
    axes[0, 0].legend(loc="center left", bbox_to_anchor=(-0.3, 0.5))
    assert any("out of its axes" in c for c in drawing.covered(fig))


def test_a_figure_is_laid_out_once(monkeypatch, quick_all):
    """Placing the legends lays the figure out once, without pixels, and saving it does not
    lay it out again: one constrained-layout pass per figure (legend placement re-drew the
    whole figure to measure it, about a second a figure). Fig 2: the cheapest figure whose
    legends are placed (three panels)."""
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    from replicate.output import png_bytes

    passes = []
    execute = ConstrainedLayoutEngine.execute
    monkeypatch.setattr(ConstrainedLayoutEngine, "execute",
                        lambda self, fig: passes.append(1) or execute(self, fig))
    spec = _spec("fig2")
    png_bytes(spec.plot(load(spec, quick_all.out)))
    assert len(passes) == 1
