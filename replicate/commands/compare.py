"""``replicate compare A B``: two output sets (folders) or two tables (CSV files) against each
other, within what the numbers are good to (:mod:`replicate.compare`).

Prints one line per compared table (rows, unmatched rows, the judged column furthest from its
tolerance, the verdict) and the columns that differ; ``--json``: exactly one JSON object with
every column. Draws one overlay per compared figure, ``OUT/figures/compare_<set>.png``: the
columns of its main table furthest from agreeing, A and B over each other and their relative
difference against the tolerance band. Exit status 0 (agree), 1 (differ), 2 (cannot compare).
"""

from __future__ import annotations

import json
from pathlib import Path

import click

from ..click_types import Number


@click.command("compare", short_help="Compare two output sets or tables, column by column")
@click.argument("a", type=click.Path(path_type=Path))
@click.argument("b", type=click.Path(path_type=Path))
@click.option("--rtol", type=Number(0.0, 1.0, low_open=True), default=None,
              help="Relative tolerance of every column [default: the accuracy study's error "
                   "bound at each set's solver settings, summed over A and B].")
@click.option("--accuracy", "accuracy", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="The accuracy study's table [default: accuracy.csv beside A "
                                 "or B].")
@click.option("--partial", is_flag=True,
              help="A is checked against B: B may hold more tables, rows and columns.")
@click.option("--all-columns", is_flag=True, help="List every column, not only those that "
                                                  "differ.")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path),
              default=Path("."), show_default=True,
              help="Output root of the overlays: DIR/figures/compare_<set>.png.")
@click.option("--no-plots", is_flag=True, help="Draw no overlays.")
@click.option("--json", "as_json", is_flag=True, help="Print exactly one JSON object.")
def compare_cmd(a: Path, b: Path, rtol: float | None, accuracy: Path | None, partial: bool,
                all_columns: bool, out: Path, no_plots: bool, as_json: bool) -> None:
    """Compare output sets A and B (each an output folder or its data/ folder) or two tables
    (CSV files, e.g. data/fig6.csv and your own): rows matched on identifier and parameter
    columns (interpolated along a curve where the points differ), per column the largest
    absolute and relative difference against a tolerance. Units are read from the column
    names and must be the same on both sides. Exit status 0: agree, 1: differ, 2: cannot
    compare."""
    from .. import output
    from ..compare import compare_paths

    if not no_plots:
        output.prepare(out)  # an unusable --out is one line before the comparison
    result = compare_paths(a, b, rtol, partial, accuracy)
    written = [] if no_plots else overlays(result, out)
    if as_json:
        click.echo(json.dumps(output._jsonable({**result.as_dict(),
                                                "overlays": [str(p) for p in written]})))
    else:
        click.echo(report(result, all_columns))
        if written:
            click.echo(f"overlays: {len(written)} -> {Path(written[0]).parent}/compare_*.png")
    raise click.exceptions.Exit(result.exit_code)


def _number(value: float) -> str:
    return "inf" if value == float("inf") else f"{value:.2g}"


def report(result, all_columns: bool = False) -> str:
    """The comparison as text: one line per table, the columns that differ under it."""
    lines = [f"compare {result.a} (A) with {result.b} (B): {result.verdict.upper()}"]
    sources = {t.source for t in result.tolerances.values()}
    if len(sources) == 1:
        lines.append(f"tolerance (relative): {next(iter(result.tolerances.values())).rtol:.2g}"
                     f" from {next(iter(sources))}")
    else:
        lines.append("tolerance (relative): per set, the accuracy study's bound at its "
                     "settings (--json: each)")
    if result.settings_differ:
        lines.append("settings differ between A and B for: " + ", ".join(result.settings_differ))
    lines += [f"cannot compare: {p}" for p in result.problems]
    for side, names in (("A", result.only_in_a), ("B", result.only_in_b)):
        if names:
            lines.append(f"not compared, only in {side}: " + ", ".join(names))
    head = (f"{'table':<26} {'rows A/B':>11} {'unmatched':>9}  {'worst column':<28} "
            f"{'max rel':>8} {'tol':>8}  verdict")
    lines += [head, "-" * len(head)]
    for t in result.tables:
        w = t.worst()
        if w is None or (not w.mismatched and w.max_rel == 0):
            worst = ("(identical)" if w else "", "0" if w else "")
        else:
            worst = (w.column, f"{w.mismatched} diff" if w.mismatched else _number(w.max_rel))
        lines.append(f"{t.name:<26} {f'{t.rows_a}/{t.rows_b}':>11} "
                     f"{f'{t.unmatched_a}/{t.unmatched_b}':>9}  {worst[0][:28]:<28} "
                     f"{worst[1]:>8} {t.tolerance:>8.2g}  {t.verdict}")
        lines += [f"    cannot compare: {p}" for p in t.problems]
        lines += [f"    unmatched: {w}" for w in t.unmatched_where[:3]]
        for c in t.columns:
            if all_columns or (c.judged and not c.agrees):
                unit = f" {c.unit}" if c.unit else ""
                what = (f"{c.mismatched} of {c.n} differ" if c.mismatched or not c.numeric
                        else f"max |B-A| {c.max_abs:.3g}{unit}, max rel {_number(c.max_rel)}")
                flag = "" if c.judged else " (not judged)"
                interp = (f" ({c.interpolated} interpolated, interpolation error allowed "
                          f"<= {_number(c.max_allowance)})" if c.interpolated else "")
                lines.append(f"    {c.column}{flag}: {what}{interp}"
                             + (f" at {c.where}" if c.where else ""))
    return "\n".join(lines)


#: Columns drawn per overlay (the judged ones furthest from agreeing).
OVERLAY_COLUMNS = 4


def overlays(result, out: Path) -> list[Path]:
    """One overlay per compared set (its main table): written under ``out/figures``."""
    from .. import output

    root = output.prepare(out)
    written = []
    for t in result.tables:
        if not t.name.endswith(".csv") or t.name != f"{t.set}.csv":
            continue
        fig = overlay(t)
        if fig is None:
            continue
        path = root / "figures" / f"compare_{t.set}.png"
        output.atomic_write_bytes(path, output.png_bytes(fig))
        written.append(path)
    return written


def overlay(table):
    """A over B for the judged numeric columns of one table furthest from agreeing (top row)
    and their relative difference with the tolerance band (bottom row); None if it has none."""
    import numpy as np

    from .. import drawing

    cols = sorted((c for c in table.columns if c.judged and c.numeric and c.column in table.pairs
                   and table.pairs[c.column].a),
                  key=lambda c: -(c.max_rel + (c.mismatched > 0)))[:OVERLAY_COLUMNS]
    if not cols:
        return None
    fig, axes = drawing.figure(2, len(cols), (3.2 * len(cols), 5.0))
    for j, c in enumerate(cols):
        p = table.pairs[c.column]
        x = np.asarray(p.x if p.x_column else p.row, dtype=float)
        a, b, scale, allowed = (np.asarray(v, dtype=float)
                                for v in (p.a, p.b, p.scale, p.allowance))
        top, bottom = axes[0, j], axes[1, j]
        top.plot(x, a, "o", ms=2.5, color="tab:blue", label="A")
        top.plot(x, b, "o", ms=4.5, mfc="none", mew=0.7, color="tab:orange", label="B")
        top.set_ylabel(c.column)
        top.set_title(f"{c.column}: {'agrees' if c.agrees else 'DIFFERS'}", fontsize=7)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.where(scale > 0, (b - a) / scale, 0.0)
            allowed = np.where(scale > 0, allowed / scale, 0.0)
        # grey bars: the interpolation error allowed where B was interpolated
        bottom.errorbar(x, rel, yerr=allowed, fmt=".", ms=2.5, color="k", ecolor="0.7",
                        elinewidth=0.8)
        for sign in (-1, 1):
            bottom.axhline(sign * table.tolerance, color="tab:red", lw=0.8, ls="--")
        bottom.set_ylabel("(B - A) / magnitude")
        for ax in (top, bottom):
            ax.set_xlabel(p.x_column or "row of A")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=2)
    fig.suptitle(f"{table.name}: {table.verdict} (tolerance {table.tolerance:.2g}: dashed; "
                 "grey bars: the interpolation error allowed)", fontsize=8)
    return fig
