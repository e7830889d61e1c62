"""``replicate claims``: the replication ledger, one row per statement of the paper.

Every claim of :mod:`replicate.ledger.catalog` (each cited by its lines of the paper's source) is
judged for the ``published`` and the ``variational`` model by its reading
(:mod:`replicate.ledger`). Published values come from the figure outputs under ``--out`` (each
read back with its digests and its sidecar's schema checked; a missing one is computed into
``--out`` first with the same settings, one that fails its check is refused in one line unless
``--recompute``, and the sidecar says which were read and which recomputed); variational ones from
``data/models.*``, from Figs 6 and S1 computed here for that model, and from the computations of
:mod:`replicate.studies` (fold curves, a lambda0 grid on Fig 3's panels, Fig 7's curves, the
domain-size study), written beside the ledger.

Outputs: ``data/claims.csv`` (:data:`replicate.ledger.COLUMNS`), ``data/claims_<key>.csv``
(what the ledger computed: ``variational`` grid, ``foldcurves``, ``domain``, ``fig6_variational``,
``fig7_variational``, ``figS1_variational``), the sidecar (counts per verdict and model, what was
read or recomputed, the computations' results and times, the rules' thresholds) and a figure
(verdict counts per model and figure). Members of the set too, from the tables as written:
``data/findings.csv`` (the project's own findings, :mod:`replicate.ledger.findings`) and
``data/claims.md`` (both tables in Markdown). ``--readme`` also rewrites the findings section of
``README.md`` in ``--out`` and ``docs/paper_claims.md`` (from the catalogue) in the same commit
(a Ctrl-C leaves both sides as they were); they are not files of the set, but the sidecar
records the digests they must have (``generated``) with or without ``--readme``, so it is the
same either way.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import drawing, ledger, output
from ..pipeline import FigureData, FigureSpec, Option, RunConfig
from ..schemas import INTEGER, mapping, obj

COLORS = {"reproduced": "#4daf4a", "partly": "#ffcc33", "contradicted": "#e41a1c",
          "not_testable": "#bbbbbb"}
FINDINGS_CSV, CLAIMS_MD, DOCS_MD = "data/findings.csv", "data/claims.md", "docs/paper_claims.md"
README = "README.md"


def compute(cfg: RunConfig, studies: dict | None = None) -> FigureData:
    """The ledger; ``studies``: its own computations already made elsewhere
    (:meth:`replicate.ledger.Sources.export`, as ``replicate all`` makes them beside the
    figures), which are then not run again."""
    src = ledger.Sources(cfg)
    if studies:
        src.adopt(studies)
    table = ledger.judge_all(src, ledger.CLAIMS)
    findings = ledger.find_all(src)
    claims_csv, findings_csv = output.csv_text(table), output.csv_text(findings)
    claims_read, findings_read = (output.read_csv_text(t) for t in (claims_csv, findings_csv))
    # the README's section and the catalogue's docs page: their digests are always recorded,
    # so the sidecar is the same whether or not --readme writes them
    section, docs = ledger.readme_section(claims_read, findings_read), ledger.docs_markdown()
    companions = {}
    if cfg.options.get("readme"):
        companions = {README: readme_with(Path(cfg.out) / README, section), DOCS_MD: docs}
    meta = {
        "counts": ledger.counts(table),
        "headline": list(ledger.HEADLINE),
        "findings": {"rows": len(findings), "csv": FINDINGS_CSV},
        "generated": {"readme_section_sha256": output.sha256(section.encode()),
                      DOCS_MD: output.sha256(docs.encode())},
        "sources": {"read": src.read, "recomputed": src.recomputed,
                    "computed_here": sorted(src.seconds)},
        "computation_seconds": src.seconds,
        # by key: in `replicate all` the computations finish in any order (replicate.batch)
        "computed": dict(sorted(src.computed.items())),
        "rules": {"aggregation": "every item agrees: reproduced; at least half: partly; "
                                 "fewer: contradicted; nothing readable: not_testable",
                  "thresholds": {k: {"value": v, "why": why}
                                 for k, (v, why) in ledger.THRESHOLDS.items()},
                  "trend_noise": ledger.TREND_NOISE},
    }
    files = {"csv_findings": (FINDINGS_CSV, findings_csv),
             "markdown": (CLAIMS_MD, ledger.claims_markdown(claims_read, findings_read))}
    return FigureData(table, meta, dict(sorted(src.tables.items())), files, companions)


def check(cfg: RunConfig) -> None:
    """Before any work: with --readme, README.md in --out is a regular file with the findings
    section's markers, and docs/paper_claims.md is a regular file or absent (OutputError)."""
    if not cfg.options.get("readme"):
        return
    path = Path(cfg.out) / README
    readme_with(path, "")
    output.replaceable(path)
    output.replaceable(Path(cfg.out) / DOCS_MD)


def readme_with(path: Path, section: str) -> str:
    """The text of the README at ``path`` with its findings section replaced by ``section``;
    OutputError in one line if there is no README there, it is not a regular file of text, or
    it has no section markers."""
    try:
        text = output.read_regular(path, output.MAX_RECORD_BYTES, follow=False).decode()
    except FileNotFoundError:
        raise output.OutputError(f"--readme: no {path} (the README whose findings section "
                                 "it rewrites)") from None
    except UnicodeDecodeError:
        raise output.OutputError(f"--readme: {path} is not text") from None
    except output.InvalidOutput as exc:
        raise output.OutputError(f"--readme: {exc}") from None
    try:
        return ledger.with_readme_section(text, section)
    except ValueError as exc:
        raise output.OutputError(f"--readme: {path}: {exc}") from None


def write_readme(path: Path, claims_csv: str, findings_csv: str) -> None:
    """Replace the findings section of the README at ``path`` by the one generated from the
    ledger's and the findings' CSV text (outside a claims run, which commits it with its
    set)."""
    section = ledger.readme_section(output.read_csv_text(claims_csv),
                                    output.read_csv_text(findings_csv))
    output.atomic_write_text(path, readme_with(path, section))


def plot(data: FigureData):
    """Verdict counts per figure of the paper, one panel per model (stacked bars)."""
    t = data.table
    groups = [f for f in ledger.FIGURES if f in set(t["figure"])]
    fig, axes = drawing.figure(1, 2, (10.0, 0.32 * len(groups) + 1.6))
    y = np.arange(len(groups))[::-1]
    for i, (ax, model) in enumerate(zip(axes[0], ledger.MODELS, strict=True)):
        left = np.zeros(len(groups))
        for v in ledger.VERDICTS:
            n = np.array([int(((t["figure"] == g) & (t[f"verdict_{model}"] == v)).sum())
                          for g in groups])
            ax.barh(y, n, left=left, color=COLORS[v], label=v.replace("_", " "), height=0.7)
            left += n
        total = {v: int((t[f"verdict_{model}"] == v).sum()) for v in ledger.VERDICTS}
        ax.set_title(f"({'ab'[i]}) {model}\n" + ", ".join(
            f"{n} {v.replace('_', ' ')}" for v, n in total.items()), loc="left", fontsize=9)
        ax.set_yticks(y, groups, fontsize=8)
        ax.set_xlabel("claims of the paper")
        ax.set_xlim(0, left.max() + 1)
        ax.xaxis.get_major_locator().set_params(integer=True)
    axes[0, 1].set_yticklabels([])
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=8,
               frameon=False)
    fig.suptitle(f"The paper's {len(t)} claims judged per model (data/claims.csv, "
                 "data/claims.md)", fontsize=10)
    return fig


def report(record: dict) -> str:
    """The final line: the counts per verdict and model, and where the ledger went."""
    c = record["counts"]
    per = "; ".join(f"{m}: " + ", ".join(f"{c[m][v]} {v}" for v in ledger.VERDICTS if c[m][v])
                    for m in ledger.MODELS)
    return (f"claims: {per}; {record['findings']['rows']} findings ({record['seconds']:.1f} s) "
            f"-> {record['outputs']['csv']}")


SPEC = FigureSpec(
    name="claims",
    alias="ledger",
    summary="The replication ledger: every statement of the paper, cited by its lines, judged "
            "for the published and the variational model from the figure outputs (recomputing "
            "missing ones) and targeted computations; the project's own findings apart.",
    compute=compute,
    plot=plot,
    accuracy="Verdicts are rule outputs on the figure data; variational D0 and coat-area folds "
             "are interpolated along fold curves traced by continuation (points ~1e-4 1/nm "
             "apart); the rest as in the figures read.",
    options=(Option("readme", "flag", False, "Rewrite the findings section of README.md and "
                    "docs/paper_claims.md in --out from the ledger and the catalogue, in the "
                    "same commit as the ledger's files.", recorded=False),
             Option("recompute", "flag", False, "Recompute a figure whose outputs under --out "
                    "fail their check (edited, of another run, incomplete) instead of "
                    "refusing them; missing ones are always computed.", recorded=False)),
    report=report,
    check=check,
    record={"counts": mapping(mapping(INTEGER)), "findings": obj(rows=INTEGER)},
)

__all__ = ["SPEC", "compute", "plot", "write_readme"]
