"""The replication ledger (`replicate claims`): every claim cites lines of the paper that hold
its terms and has one reading; every row has a verdict per model and evidence that exists;
three verdicts of new rows re-derived from the figure outputs without the ledger's code; the
project's findings apart; the README, data/claims.md and docs/paper_claims.md generated."""

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from replicate import ledger, output
from replicate.commands.claims import write_readme
from replicate.ledger import findings as findings_module
from replicate.ledger.claim import Claim, line_ranges
from replicate.ledger.readings import reading
from replicate.ledger.source import cited, paper_lines, paper_path
from replicate.output import read_csv_text
from replicate.pipeline import RunConfig
from replicate.solver import SolverSettings
from replicate.studies import crossings, fold_pair

ROOT = Path(__file__).resolve().parents[1]
PAPER = paper_path(ROOT)
needs_paper = pytest.mark.skipif(
    PAPER is None, reason="the paper's source (../shared/paper/paper.tex or $REPLICATE_PAPER_TEX) "
                          "is not here: the citations cannot be checked")


@pytest.fixture(scope="module")
def table(quick_all) -> pd.DataFrame:
    return quick_all.csv("claims")


# ---------------------------------------------------------------- the catalogue against the paper


@needs_paper
def test_paper_lines_exist_and_hold_the_claims_terms():
    """Every cited range exists in paper.tex and contains one of the claim's terms."""
    lines = paper_lines(PAPER)
    for c in ledger.CLAIMS:
        for (a, b), text in zip(c.lines, cited(lines, c.paper_lines), strict=True):
            assert b < len(lines), (c.claim_id, a, b)
            assert any(t.lower() in text.lower() for t in c.terms), (c.claim_id, a, b, c.terms)


@needs_paper
def test_every_line_of_the_text_is_accounted_for():
    """From the abstract to the bibliography, each line holding text is cited by a claim,
    listed as a typo, or listed as holding no checkable statement (with why)."""
    lines = paper_lines(PAPER)
    covered = set()
    for ranges in ([c.paper_lines for c in ledger.CLAIMS] + [u.lines for u in ledger.UNCLAIMED]
                   + [t.lines for t in ledger.TYPOS]):
        for a, b in line_ranges(ranges):
            covered |= set(range(a, b + 1))
    start = next(i for i, t in enumerate(lines) if "\\begin{abstract}" in t)
    end = next(i for i, t in enumerate(lines) if "\\printbibliography" in t)
    markup = re.compile(r"^\s*(\}|\\(begin|end|centering|includegraphics|label|section|"
                        r"subsection|hline|caption\{(Notation|List)|clearpage|appendix|"
                        r"renewcommand|setcounter|keywords)|\{\\LARGE|%|$)")
    text = [i for i in range(start, end) if not markup.match(lines[i])]
    assert len(text) > 300
    assert [i for i in text if i not in covered] == []


def test_claims_are_checked_when_made():
    good = dict(claim_id="x", figure="Fig 6", paper_lines="376", claim="c",
                paper_value=(0.017, 0.023), kind="bracket", terms=("0.023",))
    Claim(**good)
    for bad in ({"paper_lines": "376-370"}, {"paper_lines": "800"}, {"paper_lines": "37a"},
                {"kind": "trend"}, {"figure": "Fig 9"}, {"terms": ()},
                {"kind": "not_testable", "paper_value": ""},
                {"kind": "inconsistency", "paper_value": "one statement"}):
        with pytest.raises(ValueError):
            Claim(**{**good, **bad})


# ---------------------------------------------------------------- one registry


def test_every_judged_claim_has_exactly_one_reading():
    judged = {c.claim_id for c in ledger.CLAIMS if c.judged}
    assert set(ledger.READINGS) == judged
    assert all(c.kind != "not_testable" or not c.judged for c in ledger.CLAIMS)
    ledger.check_registry(ledger.CLAIMS, ledger.READINGS)


def test_the_registry_check_fails_on_a_mismatch():
    readings = dict(ledger.READINGS)
    missing = readings.pop("fig6-lambda0-bracket")
    with pytest.raises(ledger.RegistryError, match="fig6-lambda0-bracket"):
        ledger.check_registry(ledger.CLAIMS, readings)
    with pytest.raises(ledger.RegistryError, match="no-such-claim"):
        ledger.check_registry(ledger.CLAIMS, {**readings, "fig6-lambda0-bracket": missing,
                                              "no-such-claim": missing})
    with pytest.raises(ledger.RegistryError, match="disc-biological"):
        ledger.check_registry(ledger.CLAIMS, {**ledger.READINGS,
                                              "disc-biological-implications": missing})
    with pytest.raises(ValueError, match="two readings"):
        reading("fig6-lambda0-bracket")(missing)


# ---------------------------------------------------------------- the ledger of a quick run


def test_one_row_per_claim_with_a_verdict_per_model(table):
    assert list(table["claim_id"]) == [c.claim_id for c in ledger.CLAIMS]
    assert list(table.columns) == list(ledger.COLUMNS)
    for m in ledger.MODELS:
        assert set(table[f"verdict_{m}"]) <= set(ledger.VERDICTS), m
    for c, row in zip(ledger.CLAIMS, table.itertuples(), strict=True):
        assert row.paper_lines == c.paper_lines
        if not c.judged:
            assert row.verdict_published == row.verdict_variational == "not_testable"
            assert row.note.startswith(c.untestable)
        else:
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
        ledger.resolve(json.loads(file.read_text()), where)
    except ledger.Missing as exc:
        return f"{path}: {exc}"
    return ""


def test_every_judged_row_has_evidence_that_exists(table, quick_all):
    judged = 0
    for row in table.itertuples():
        if "not_testable" == row.verdict_published == row.verdict_variational:
            continue
        judged += 1
        entries = [e.strip() for e in str(row.evidence).split(" ; ")]
        assert entries and entries != ["-"], row.claim_id
        for e in entries:
            assert e.startswith("data/"), (row.claim_id, e)
            assert _exists(quick_all.out, e) == "", (row.claim_id, e)
            assert ledger.evidence_exists(quick_all.out, e) == "", (row.claim_id, e)
    assert judged >= 60


def _verdict(table, claim_id: str, model: str) -> str:
    return table.set_index("claim_id").loc[claim_id, f"verdict_{model}"]


def _share(ok: int, n: int) -> str:
    return "reproduced" if ok == n else "partly" if 2 * ok >= n else "contradicted"


def test_energy_drop_rederived(table, quick_all):
    """fig6c-energy-drop (published): on each Fig 6 (b, c) curve (no fold at D0 0.015) the
    natural decreasing-lambda0 sweep's largest length step lowers E."""
    t = quick_all.csv("fig6")
    bc = t[t["panel"] == "bc"]
    assert not (bc["kind"] == "fold").any()  # published: no fold at D0 0.015, a sweep step
    drops = []
    for _, g in bc[bc["kind"] == "sweep"].groupby("series", sort=False):
        g = g[g["converged"]]
        k = int(np.argmax(np.abs(np.diff(g["length_nm"].to_numpy()))))
        drops.append(g["energy_pN_nm"].iloc[k + 1] < g["energy_pN_nm"].iloc[k])
    assert len(drops) >= 2
    assert _verdict(table, "fig6c-energy-drop", "published") == _share(sum(drops), len(drops))


def test_fig8_radius_trend_rederived(table, quick_all):
    """fig8c-radius-vs-tension (published): along each kappa line of the lambda0-kappa plane
    the radius rises with lambda0 (steps of less than 1e-3 of the largest R count as flat)."""
    t = quick_all.csv("fig8")
    t = t[t["plane"] == "lambda0_kappa"].dropna(subset=["radius_nm"])
    ok = n = 0
    for _, g in t.groupby("kappa_pN_nm"):
        rad = g.sort_values("lambda0_pN_per_nm")["radius_nm"].to_numpy()
        if rad.size < 2:
            continue
        noise = 1e-3 * np.abs(rad).max()
        n += 1
        ok += bool(np.all(np.diff(rad) >= -noise) and rad[-1] - rad[0] > noise)
    assert n >= 3
    assert _verdict(table, "fig8c-radius-vs-tension", "published") == _share(ok, n)


def test_inconsistency_rederived(table, quick_all):
    """inconsistency-fig6-vs-fig8b (published): Fig 6 (b)'s curves fold (379) and Fig 8 (b)'s
    lines do not (414), each holding where at least half its items do; both: reproduced, one:
    partly, none: contradicted."""
    series = [s for s in quick_all.sidecar("fig6")["series"] if s["panel"] == "bc"]
    six = sum(s["behaviour"] == "snapthrough" for s in series)
    folds = quick_all.csv("fig8_folds")
    kinds = folds[folds["plane"] == "lambda0_kappa"].groupby("line")["kind"]
    eight = sum(not g.str.startswith("fold").any() for _, g in kinds)
    held = (2 * six >= len(series)) + (2 * eight >= kinds.ngroups)
    want = {2: "reproduced", 1: "partly", 0: "contradicted"}[held]
    assert _verdict(table, "inconsistency-fig6-vs-fig8b", "published") == want
    assert table.set_index("claim_id").loc["inconsistency-fig6-vs-fig8b", "kind"] == \
        "inconsistency"


def test_sidecar_counts_and_sources(quick_all, table):
    side = quick_all.sidecar("claims")
    assert side["counts"] == ledger.counts(table)
    assert side["sources"]["recomputed"] == []  # `replicate all` ran every figure before
    assert {"fig6", "fig7", "figS1", "models"} <= set(side["sources"]["read"])
    run = output.load_run("claims", quick_all.out)  # run times: in the untracked run record
    assert set(run["measured"]["/computation_seconds"]) >= {
        "fold_curves", "domain", "variational_grid", "fig6_variational", "fig7_variational"}
    assert "computation_seconds" not in side


def test_findings_are_apart_from_the_claims(quick_all, table):
    found = quick_all.csv("findings")
    assert list(found.columns) == list(findings_module.COLUMNS)
    assert not set(found["finding_id"]) & set(table["claim_id"])
    assert {"first-variation", "barrier-kbt", "cusp", "domain-size"} <= set(found["finding_id"])
    md = (quick_all.out / "data" / "claims.md").read_text()
    assert md == ledger.claims_markdown(table, found)


def test_a_thermal_record_becomes_findings(tmp_path):
    """When data/thermal.json exists its ``verdict`` numbers are findings rows; without it the
    rows say so."""
    verdict = {f"kappa{k}_{key}": v for k in (168, 42) for key, v in (
        ("width_10_90_pN_per_nm", 0.00123), ("width_10_90_over_window", 0.46),
        ("window_width_pN_per_nm", 0.0048))}
    # a set of the shape replicate thermal writes (a sidecar of another shape is refused)
    conditions = {"kappa_pN_nm": [168.0, 42.0], "temperature_K": 310.0, "coat_area_nm2": 37700.0,
                  "d0_per_nm": 0.015, "model": "variational", "edge": "natural"}
    thermal = output.OutputSet(tmp_path, "thermal")
    thermal.table(pd.DataFrame({"x_nm": [1.0]}))
    thermal.commit({"config": {"model": "variational", "quick": False, "solver": {"tol": 1e-4}},
                    "verdict": verdict, "conditions": conditions,
                    "maxwell_free_states": {"saddle": {"length_nm": 150.0}}})
    fn = next(fn for fid, _, fn in ledger.FINDINGS if fid == "thermal-width")
    (row,) = fn(ledger.Sources(RunConfig(out=tmp_path)))
    assert "0.00123 pN/nm" in row.value and "0.46 x" in row.value
    assert "data/thermal.json: verdict/kappa168_width_10_90_pN_per_nm" in row.evidence
    (missing,) = fn(ledger.Sources(RunConfig(out=tmp_path / "none")))
    assert missing.value.startswith("not available")


# ---------------------------------------------------------------- generated Markdown


def _committed(name: str) -> pd.DataFrame:
    return read_csv_text((ROOT / "data" / f"{name}.csv").read_text())


def test_readme_section_is_the_ledger():
    """README.md's findings section is generated from the committed data/claims.csv and
    data/findings.csv (regenerate with `replicate claims --readme`)."""
    block = ledger.readme_block((ROOT / "README.md").read_text())
    assert block, "README.md has no claims markers"
    assert block == ledger.readme_section(_committed("claims"), _committed("findings"))


def test_claims_md_is_the_ledger():
    assert (ROOT / "data" / "claims.md").read_text() == \
        ledger.claims_markdown(_committed("claims"), _committed("findings"))


def test_docs_paper_claims_is_generated_from_the_catalogue():
    """docs/paper_claims.md is the catalogue's (regenerate with `replicate claims --readme`)."""
    assert (ROOT / "docs" / "paper_claims.md").read_text() == ledger.docs_markdown()


def test_readme_counts_only_the_papers_claims():
    claims = _committed("claims")
    section = ledger.readme_section(claims, _committed("findings"))
    counts = [line for line in section.splitlines() if line.startswith("| `published` |")]
    assert len(counts) == 1
    assert sum(int(x) for x in counts[0].strip("|").split("|")[1:]) == len(claims)


def test_readme_option_rewrites_only_the_section(tmp_path, table, quick_all):
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\nbefore\n\n{ledger.README_START}\nold\n{ledger.README_END}\n"
                      "after\n")
    found = quick_all.csv("findings")
    write_readme(readme, table.to_csv(index=False), found.to_csv(index=False))
    text = readme.read_text()
    assert text.startswith("# x\n\nbefore\n\n") and text.endswith("\nafter\n")
    assert ledger.readme_block(text) == ledger.readme_section(table, found)


def test_missing_output_is_recomputed_into_out(tmp_path):
    """A figure output the ledger needs and does not find is computed into --out (with the
    run's settings), while the ledger's own run holds the folder."""
    cfg = RunConfig(quick=True, settings=SolverSettings(tol=1e-3), out=tmp_path)
    src = ledger.Sources(cfg)
    with output.folder_lock(tmp_path):
        data = src.output("fig2")
    assert src.recomputed == ["fig2"]
    assert (tmp_path / "data" / "fig2.csv").is_file()
    assert src.read["fig2"]["quick"] is True and data.meta["config"]["model"] == "published"


# ---------------------------------------------------------------- the rules


def test_share_and_kinds():
    r = ledger.rules
    assert r.share(3, 3, "x").verdict == "reproduced"
    assert r.share(2, 4, "x").verdict == "partly"
    assert r.share(1, 3, "x").verdict == "contradicted"
    assert r.share(0, 0, "x").verdict == "not_testable"
    assert r.bracket(0.02, 0.017, 0.023).verdict == "reproduced"
    assert r.bracket(0.0439, 0.017, 0.023).verdict == "contradicted"
    assert r.number([0.0, 2e-4], 0.0, 1e-3, "x").verdict == "reproduced"
    assert r.number([10.2], 10.0, 0.1, "x", relative=True).verdict == "reproduced"
    assert r.number([11.5], 10.0, 0.1, "x", relative=True).verdict == "contradicted"
    assert r.fold([True, False, True], "x").verdict == "partly"
    assert r.continuous([True, True], "x").verdict == "contradicted"
    assert r.collapse([0.01, 0.2], 0.1, "x").verdict == "partly"
    assert r.checks([("a", True), ("b", False), ("c", False)]).verdict == "contradicted"
    one = r.sides([("413", False), ("380", True)])
    assert one.verdict == "partly" and "side of: 380" in one.why
    assert r.sides([("a", True), ("b", True)]).verdict == "reproduced"


def test_trend_rule():
    r = ledger.rules
    x = np.array([1.0, 2.0, 3.0])
    up, down = r.Curve(x, x * 10), r.Curve(x, 40 - x * 10)
    assert r.trend([up, up], "increasing").verdict == "reproduced"
    assert r.trend([down, down], "increasing").verdict == "contradicted"
    assert r.trend([up, down], "increasing").verdict == "partly"
    flat = r.Curve(x, np.array([10.0, 10.0, 10.0]))
    assert r.trend([flat], "decreasing").verdict == "contradicted"
    weak = r.Curve(x, np.array([10.0, 9.99, 9.9]), min_change=0.5)
    j = r.trend([weak], "decreasing")
    assert j.verdict == "contradicted" and "too weakly" in j.why


def test_crossings_of_a_fold_curve_table():
    t = pd.DataFrame({"fold": ["lower"] * 3 + ["upper"] * 2, "x": [1.0, 2.0, 4.0, 1.0, 4.0],
                      "y": [0.0, 1.0, 3.0, 10.0, 40.0]})
    assert crossings(t, "lower", "x", 3.0, "y") == [2.0]
    assert crossings(t, "lower", "x", 4.0 * (1 + 1e-12), "y") == pytest.approx([3.0])
    assert crossings(t, "lower", "x", 5.0, "y") == []
    assert fold_pair(t, "x", 3.0, "y") == [2.0, 30.0]
    assert fold_pair(t, "x", 0.5, "y") == []


def test_the_cylinder_minimum_is_the_formula():
    """The paper's radius (347-348) minimises its cylinder energy (334): the ledger's numerical
    minimiser against the closed form at one case, and a wrong formula is told apart."""
    from replicate.ledger.readings.scaling import cylinder_radius

    k, lam, d0 = 42.0, 0.01, 0.015
    assert cylinder_radius(k, lam, d0) == pytest.approx((k / (2 * (lam + 2 * k * d0**2)))**0.5,
                                                        rel=1e-8)
    assert cylinder_radius(k, lam, d0) != pytest.approx((k / (2 * lam))**0.5, rel=1e-2)
