"""``replicate claims``: the replication ledger, one row per claim of the paper.

Every claim of :mod:`replicate.claims_catalog` is judged for the ``published`` and the
``variational`` model by the rules of :mod:`replicate.ledger` (one rule per kind of check).
Published values come from the figure outputs under ``--out`` (each read back with its digests;
a missing one is computed into ``--out`` first with the same settings, and the sidecar says
which were read and which recomputed); variational values from ``data/models.*`` and from
targeted computations made here (fold curves by two-parameter continuation, a lambda0 grid on
Fig 3's panels, Fig 6's kappa curves and Fig S1's lambda0 curves, the domain-size study of both
models), written beside the ledger.

Tables: ``data/claims.csv`` (the ledger: claim_id, figure, kind, claim, quantity, paper_value,
published_value, variational_value, verdict_published, verdict_variational, evidence, note),
``data/claims_variational.csv`` (the grid's states, Fig 5's columns plus ``overhang``),
``data/claims_foldcurves.csv`` (the variational fold curves), ``data/claims_domain.csv`` (the
domain-size study). Sidecar: the counts per verdict and model, what was read or recomputed,
the targeted computations' results and times, the rules' thresholds. Figure: the verdicts on
one page. ``--readme`` rewrites the findings section of ``README.md`` in ``--out`` from the
ledger as written (:func:`replicate.ledger.readme_section`).
"""

from __future__ import annotations

from pathlib import Path

from .. import ledger, output
from ..pipeline import FigureData, FigureError, FigureSpec, Option, RunConfig

COLORS = {ledger.REPRODUCED: "#4daf4a", ledger.PARTLY: "#ffcc33",
          ledger.CONTRADICTED: "#e41a1c", ledger.NOT_TESTABLE: "#bbbbbb"}


def compute(cfg: RunConfig) -> FigureData:
    src = ledger.Sources(cfg)
    table = ledger.judge_all(src)
    meta = {
        "counts": ledger.counts(table),
        "headline": list(ledger.HEADLINE),
        "sources": {"read": src.read, "recomputed": src.recomputed,
                    "computed_here": sorted(src.seconds)},
        "computation_seconds": src.seconds,
        "computed": src.computed,
        "rules": {"aggregation": "every item agrees: reproduced; at least half: partly; "
                                 "fewer: contradicted; nothing readable: not_testable",
                  "thresholds": {k: {"value": v, "why": why}
                                 for k, (v, why) in ledger.THRESHOLDS.items()},
                  "overhang_tol_nm": ledger.OVERHANG_TOL_NM,
                  "trend_noise": ledger.TREND_NOISE},
    }
    if cfg.options.get("readme"):
        write_readme(Path(cfg.out) / "README.md", output.csv_text(table))
    return FigureData(table, meta, dict(src.tables))


def write_readme(path: Path, claims_csv: str) -> None:
    """Replace the findings section of the README at ``path`` by the one generated from the
    ledger's CSV text."""
    if not path.exists():
        raise FigureError(f"--readme: no {path}")
    section = ledger.readme_section(output.read_csv_text(claims_csv))
    try:
        text = ledger.with_readme_section(path.read_text(), section)
    except ValueError as exc:
        raise FigureError(f"--readme: {path}: {exc}") from None
    output.atomic_write_text(path, text)


#: Left edge and width of the two verdict columns (axes fraction) and the text they hold.
X0, WIDTH, CHARS = 0.365, 0.315, 62


def plot(data: FigureData):
    """The verdicts on one page: a row per claim, a coloured cell per model."""
    t = data.table
    n = len(t)
    fig, axes = output.figure(1, 1, (8.3, 0.17 * n + 1.8))
    ax = axes[0, 0]
    for i, row in enumerate(t.itertuples()):
        y = n - 1 - i
        ax.text(0.0, y, f"{row.claim_id}", fontsize=5.5, va="center", family="monospace")
        ax.text(0.285, y, str(row.figure), fontsize=5.5, va="center")
        for j, m in enumerate(ledger.MODELS):
            v = getattr(row, f"verdict_{m}")
            x = X0 + (WIDTH + 0.005) * j
            ax.add_patch(_cell(x, y, COLORS.get(v, "white")))
            value = str(getattr(row, f"{m}_value"))
            value = value if len(value) <= CHARS else value[:CHARS - 3] + "..."
            ax.text(x + 0.004, y, f"{v}: {value}", fontsize=4.5, va="center")
    counts = data.meta.get("counts", {})
    for j, m in enumerate(ledger.MODELS):
        c = counts.get(m, {})
        x = X0 + (WIDTH + 0.005) * j
        ax.text(x, n + 1.1, m, fontsize=6.5, fontweight="bold")
        ax.text(x, n + 0.2, ", ".join(f"{c.get(v, 0)} {v}" for v in ledger.VERDICTS),
                fontsize=5.5)
    ax.set_xlim(0, 1.0)
    ax.set_ylim(-1, n + 1.8)
    ax.axis("off")
    ax.set_title("Replication ledger: each claim of the paper, judged per model "
                 "(data/claims.csv)", loc="left", fontsize=8, fontweight="bold")
    return fig


def _cell(x: float, y: float, color: str):
    from matplotlib.patches import Rectangle

    return Rectangle((x, y - 0.42), WIDTH, 0.84, color=color, alpha=0.55, lw=0)


def report(record: dict) -> str:
    """The final line: the counts per verdict and model, and where the ledger went."""
    c = record["counts"]
    per = "; ".join(f"{m}: " + ", ".join(f"{c[m][v]} {v}" for v in ledger.VERDICTS if c[m][v])
                    for m in ledger.MODELS)
    return f"claims: {per} ({record['seconds']:.1f} s) -> {record['outputs']['csv']}"


SPEC = FigureSpec(
    name="claims",
    alias="ledger",
    summary="The replication ledger: every claim of the paper judged for the published and "
            "the variational model from the figure outputs (recomputing missing ones) and "
            "targeted computations, by one rule per kind of check.",
    compute=compute,
    plot=plot,
    accuracy="Verdicts are rule outputs on the figure data; variational D0 and coat-area folds "
             "are interpolated along fold curves traced by continuation (points ~1e-4 1/nm "
             "apart); the rest as in the figures read.",
    options=(Option("readme", "flag", False, "Rewrite the findings section of README.md in "
                    "--out from the ledger."),),
    report=report,
)

__all__ = ["SPEC", "compute", "plot", "write_readme"]
