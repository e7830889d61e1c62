"""The replication ledger (`replicate claims`): every claim has a verdict per model and
evidence that exists; three verdicts of different kinds re-derived from the figure outputs
without the ledger's code; the rules on small cases; the README's findings are the ledger's."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from replicate import ledger as claims
from replicate import output
from replicate.claims_catalog import CLAIMS
from replicate.commands.claims import write_readme
from replicate.output import read_csv_text
from replicate.pipeline import RunConfig, holding
from replicate.solver import SolverSettings

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def ledger(quick_all) -> pd.DataFrame:
    return quick_all.csv("claims")


def test_one_row_per_claim_with_a_verdict_per_model(ledger):
    assert list(ledger["claim_id"]) == [c.claim_id for c in CLAIMS]
    assert list(ledger.columns) == list(claims.COLUMNS)
    for m in claims.MODELS:
        assert set(ledger[f"verdict_{m}"]) <= set(claims.VERDICTS), m
    # the catalogue's untestable claims stay so; the rest have a reason in the note either way
    for c, row in zip(CLAIMS, ledger.itertuples(), strict=True):
        if c.kind == "not_testable":
            assert row.verdict_published == row.verdict_variational == claims.NOT_TESTABLE
        assert "published: " in row.note and " | variational: " in row.note


def _exists(out: Path, entry: str) -> str:
    """Independent of the ledger's checker: the file exists; for a CSV every named column is in
    its header, for a JSON sidecar the key path resolves."""
    path, _, where = entry.partition(": ")
    file = out / path
    if not file.is_file():
        return f"missing file {path}"
    if path.endswith(".csv"):
        header = set(pd.read_csv(file, nrows=0).columns)
        cols = [c.strip() for c in where.split(" (rows: ")[0].split(",")]
        bad = [c for c in cols if c not in header]
        return f"{path}: no column {bad}" if bad else ""
    try:
        claims.resolve(json.loads(file.read_text()), where)
    except claims.Missing as exc:
        return f"{path}: {exc}"
    return ""


def test_every_testable_row_has_evidence_that_exists(ledger, quick_all):
    for row in ledger.itertuples():
        if claims.NOT_TESTABLE == row.verdict_published == row.verdict_variational:
            continue
        entries = [e.strip() for e in str(row.evidence).split(" ; ")]
        assert entries and entries != ["-"], row.claim_id
        for e in entries:
            assert e.startswith("data/"), (row.claim_id, e)
            assert _exists(quick_all.out, e) == "", (row.claim_id, e)
            assert claims.evidence_exists(quick_all.out, e) == "", (row.claim_id, e)


def _verdict(ledger, claim_id: str, model: str) -> str:
    return ledger.set_index("claim_id").loc[claim_id, f"verdict_{model}"]


def test_bracket_verdict_rederived(ledger, quick_all):
    """fig6-lambda0-bracket: the transition at kappa 168 lies in [0.017, 0.023] pN/nm."""
    fig6, models = quick_all.sidecar("fig6"), quick_all.sidecar("models")
    for model, value in (
            ("published", fig6["transition_lambda0_at_kappa_168"]["transition"]["value"]),
            ("variational",
             models["models"]["variational"]["transition_lambda0_at_kappa_168"]["value"])):
        want = "reproduced" if 0.017 <= value <= 0.023 else "contradicted"
        assert _verdict(ledger, "fig6-lambda0-bracket", model) == want


def test_trend_verdict_rederived(ledger, quick_all):
    """fig3-length-vs-tension (published): l falls as lambda0 rises, in every panel."""
    s = quick_all.csv("fig3_summary")
    s = s[s["converged"]]
    mono = [bool(np.all(np.diff(g.sort_values("lambda0_pN_per_nm")["length_nm"]) < 0))
            for _, g in s.groupby("panel")]
    want = "reproduced" if all(mono) else "partly" if 2 * sum(mono) >= len(mono) else \
        "contradicted"
    assert _verdict(ledger, "fig3-length-vs-tension", "published") == want


def test_fold_verdict_rederived(ledger, quick_all):
    """fig7-d0-snapthrough (published): the traced l(D0) curve at kappa 42 has a fold pair."""
    t = quick_all.csv("fig7")
    folds = t[(t["panel"] == "bc") & (t["kind"] == "fold") & (t["kappa_pN_nm"] == 42.0)]
    want = "reproduced" if len(folds) >= 2 else "contradicted"
    assert _verdict(ledger, "fig7-d0-snapthrough", "published") == want
    # and fig6-lambda0-snapthrough (variational) from data/models.json
    rec = quick_all.sidecar("models")["models"]["variational"]["transition_lambda0_at_kappa_168"]
    want = "reproduced" if rec["kind"] == "fold" and len(rec["folds"]) >= 2 else "contradicted"
    assert _verdict(ledger, "fig6-lambda0-snapthrough", "variational") == want


def test_barrier_verdict_rederived(ledger, quick_all):
    """disc-hysteresis-barrier (variational) from data/landscape_barriers.csv: barriers at
    every sampled lambda0, dome barrier rising and tube barrier falling with lambda0 (each
    vanishing at its fold), and whether any reaches 10 kBT; published has no landscape."""
    b = quick_all.csv("landscape_barriers")
    dome, tube = "barrier_dome_saddle_kBT", "barrier_tube_saddle_kBT"
    lines = [g.sort_values("lambda0_pN_per_nm") for _, g in b.groupby("kappa_pN_nm")]
    met = [bool((b[dome] > 0).all() and (b[tube] > 0).all()),
           all(g[dome].is_monotonic_increasing and g[tube].is_monotonic_decreasing
               for g in lines),
           bool(b[[dome, tube]].to_numpy().max() >= 10.0)]
    want = "reproduced" if all(met) else "partly" if 2 * sum(met) >= len(met) else \
        "contradicted"
    assert _verdict(ledger, "disc-hysteresis-barrier", "variational") == want
    assert _verdict(ledger, "disc-hysteresis-barrier", "published") == "not_testable"


def test_sidecar_counts_and_sources(quick_all, ledger):
    side = quick_all.sidecar("claims")
    assert side["counts"] == claims.counts(ledger)
    assert side["sources"]["recomputed"] == []  # `replicate all` ran every figure before
    assert {"fig6", "fig7", "figS1", "models"} <= set(side["sources"]["read"])
    run = output.load_run("claims", quick_all.out)  # run times: in the untracked run record
    assert set(run["measured"]["/computation_seconds"]) >= {"fold_curves", "domain",
                                                            "variational_grid"}
    assert "computation_seconds" not in side


def test_readme_findings_are_the_ledger():
    """README.md's findings section is the one generated from the committed data/claims.csv
    (regenerate with `replicate claims --readme`)."""
    table = read_csv_text((ROOT / "data" / "claims.csv").read_text())
    block = claims.readme_block((ROOT / "README.md").read_text())
    assert block, "README.md has no claims markers"
    assert block == claims.readme_section(table)


def test_readme_option_rewrites_only_the_section(tmp_path, ledger):
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\nbefore\n\n{claims.README_START}\nold\n{claims.README_END}\nafter\n")
    write_readme(readme, ledger.to_csv(index=False))
    text = readme.read_text()
    assert text.startswith("# x\n\nbefore\n\n") and text.endswith("\nafter\n")
    assert claims.readme_block(text) == claims.readme_section(ledger)


def test_missing_output_is_recomputed_into_out(tmp_path):
    """A figure output the ledger needs and does not find is computed into --out (with the
    run's settings), while the ledger's own run holds the folder."""
    cfg = RunConfig(quick=True, settings=SolverSettings(tol=1e-3), out=tmp_path)
    src = claims.Sources(cfg)
    with holding(tmp_path):
        data = src.output("fig2")
    assert src.recomputed == ["fig2"]
    assert (tmp_path / "data" / "fig2.csv").is_file()
    assert src.read["fig2"]["quick"] is True and data.meta["config"]["model"] == "published"


# ---------------------------------------------------------------- the rules


def test_share_and_kinds():
    assert claims.share(3, 3, "x").verdict == "reproduced"
    assert claims.share(2, 4, "x").verdict == "partly"
    assert claims.share(1, 3, "x").verdict == "contradicted"
    assert claims.share(0, 0, "x").verdict == "not_testable"
    assert claims.bracket(0.02, 0.017, 0.023).verdict == "reproduced"
    assert claims.bracket(0.0439, 0.017, 0.023).verdict == "contradicted"
    assert claims.number([0.0, 2e-4], 0.0, 1e-3, "x").verdict == "reproduced"
    assert claims.fold([True, False, True], "x").verdict == "partly"
    assert claims.continuous([True, True], "x").verdict == "contradicted"
    assert claims.collapse([0.01, 0.2], 0.1, "x").verdict == "partly"
    assert claims.checks([("a", True), ("b", False), ("c", False)]).verdict == "contradicted"


def test_trend_rule():
    x = np.array([1.0, 2.0, 3.0])
    up, down = claims.Curve(x, x * 10), claims.Curve(x, 40 - x * 10)
    assert claims.trend([up, up], "increasing").verdict == "reproduced"
    assert claims.trend([down, down], "increasing").verdict == "contradicted"
    assert claims.trend([up, down], "increasing").verdict == "partly"
    flat = claims.Curve(x, np.array([10.0, 10.0, 10.0]))
    assert claims.trend([flat], "decreasing").verdict == "contradicted"
    weak = claims.Curve(x, np.array([10.0, 9.99, 9.9]), min_change=0.5)
    j = claims.trend([weak], "decreasing")
    assert j.verdict == "contradicted" and "too weakly" in j.why


def test_overhang_and_crossings():
    assert not claims.overhang(np.array([0.0, 10.0, 20.0, 30.0]))
    assert claims.overhang(np.array([0.0, 30.0, 27.0, 30.0, 60.0]))
    t = pd.DataFrame({"fold": ["lower"] * 3, "x": [1.0, 2.0, 4.0], "y": [0.0, 1.0, 3.0]})
    assert claims.crossings(t, "lower", "x", 3.0, "y") == [2.0]
    assert claims.crossings(t, "lower", "x", 4.0 * (1 + 1e-12), "y") == pytest.approx([3.0])
    assert claims.crossings(t, "lower", "x", 5.0, "y") == []
