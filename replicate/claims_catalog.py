"""The paper's checkable claims, as data (no verdict logic).

One :class:`Claim` per number, bracket, trend or qualitative statement of A. Mahapatra &
P. Rangamani, "Formation of protein-mediated tubes is governed by a snapthrough transition"
(arXiv 2206.03652), with the project output that holds the evidence. ``docs/paper_claims.md``
is the same catalogue in prose, with the paper's per-figure parameters. The rules that turn a
claim and the data into a verdict live elsewhere (``replicate claims``); this module only says
what is claimed and where to look.

Kinds (:data:`KINDS`) and the form of ``paper_value`` each takes:

``bracket``
    ``paper_value = (lo, hi)``: the project's value of ``quantity`` should lie in [lo, hi].
``number``
    ``paper_value`` a float: the project's value should equal it within a tolerance; the
    ``note`` gives the paper's wording ("close to", "independent of") the tolerance rests on.
``trend``
    ``paper_value`` ``"increasing"`` or ``"decreasing"``: ``quantity`` is written ``"Y vs X"``
    (CSV column names where they exist); Y should be monotone in X along each curve named in
    ``evidence`` (at the other parameters fixed).
``fold``
    ``paper_value = "fold"``: the curve has a fold pair (a discontinuity of a natural sweep;
    with hysteresis where the claim says so), i.e. the continuation reports ``kind == "fold"``
    / ``behaviour == "snapthrough"``.
``continuous``
    ``paper_value = "continuous"``: the curve does not fold (a smooth change, possibly steep).
``collapse``
    ``paper_value = "one curve"``: curves for different parameters fall on one curve of the
    stated scaling variable.
``qualitative``
    ``paper_value`` a short statement that a stated rule can check on the data (e.g. dome vs
    tube by an overhang of the meridian); the rule is in ``note``.
``not_testable``
    the project cannot judge it (``note`` says why); ``evidence`` may be empty.

Evidence strings: ``"data/<file>: <where>"``. For JSON sidecars ``<where>`` is a dotted key
path (``transition_lambda0_at_kappa_168.transition.value``); ``name[field='value']`` picks
the element of list ``name`` whose ``field`` equals ``value``; ``name[*]`` means every element.
For CSVs ``<where>`` names the columns and a row filter. Paths are relative to the output
root (``--out``); files not yet produced are marked "(planned)".

Sources (``source``): where the claim reached the project. The paper's body text was not
retrievable in the session that wrote this catalogue (only its title, abstract and the
opening of the significance statement), so many claims come from ``shared/MODEL.md`` (the
model and figure list as the project received it) or from the project's referee review in
issue 15, which paraphrase the paper; ``quote`` is verbatim only where the text was read
and is empty otherwise. Quotes and numbers marked so should be checked against the PDF.
"""

from __future__ import annotations

from dataclasses import dataclass

#: The kinds of check a claim asks for (see the module docstring).
KINDS: tuple[str, ...] = (
    "bracket",
    "number",
    "trend",
    "fold",
    "continuous",
    "collapse",
    "qualitative",
    "not_testable",
)

#: The values ``paper_value`` may take for the kinds that have a fixed vocabulary.
TREND_VALUES: tuple[str, ...] = ("increasing", "decreasing")

PaperValue = float | tuple[float, float] | str


@dataclass(frozen=True)
class Claim:
    """One checkable statement of the paper.

    Attributes:
        claim_id: stable identifier, ``<figure>-<what>`` (e.g. ``fig6-lambda0-bracket``).
        figure: where in the paper: ``"Fig 2"`` ... ``"Fig 8"``, ``"Fig S1"``, ``"Title"``,
            ``"Abstract"``, ``"Significance"``, ``"Scaling theory"``, ``"Methods"``,
            ``"Discussion"``.
        claim: short paraphrase with the paper's numbers and units.
        quantity: the physical quantity judged (``"Y vs X"`` for trends), CSV names where
            they exist.
        paper_value: the paper's value: a float, a ``(lo, hi)`` bracket or a string (see
            :data:`KINDS`).
        kind: one of :data:`KINDS`.
        evidence: project outputs holding the evidence (see the module docstring).
        note: what the committed data show, caveats, and the rule a qualitative claim needs.
        quote: verbatim words of the paper (<= 25 words) with their place, or ``""`` when
            the text was not retrieved.
        source: where the claim reached the project (paper section, MODEL.md, issue).
    """

    claim_id: str
    figure: str
    claim: str
    quantity: str
    paper_value: PaperValue
    kind: str
    evidence: tuple[str, ...]
    note: str = ""
    quote: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"{self.claim_id}: kind {self.kind!r} not in {KINDS}")
        v = self.paper_value
        ok = {
            "bracket": isinstance(v, tuple) and len(v) == 2 and v[0] <= v[1],
            "number": isinstance(v, float),
            "trend": v in TREND_VALUES,
            "fold": v == "fold",
            "continuous": v == "continuous",
            "collapse": v == "one curve",
            "qualitative": isinstance(v, str) and bool(v),
            "not_testable": isinstance(v, str),
        }[self.kind]
        if not ok:
            raise ValueError(f"{self.claim_id}: paper_value {v!r} does not fit kind {self.kind!r}")
        if self.kind != "not_testable" and not self.evidence:
            raise ValueError(f"{self.claim_id}: a testable claim needs evidence")
        if len(self.quote.split()) > 40:  # 25 words of text plus the place in brackets
            raise ValueError(f"{self.claim_id}: quote longer than 25 words")


_ABSTRACT = "Abstract (ar5iv 2206.03652, verbatim)"
_MODEL_FIG = "shared/MODEL.md, 'Figures to reproduce' (paraphrase of the paper)"
_MODEL_KEY = "shared/MODEL.md, 'Key numbers' (paraphrase of the paper)"
_ISSUE15 = "issue 15, the project's referee review (paraphrase of the paper)"
_ISSUE14 = "issue 14 (the paper's 'energy landscape' and hysteresis; paraphrase of the paper)"

CLAIMS: tuple[Claim, ...] = (
    # ------------------------------------------------------------------ Fig 2
    Claim(
        "fig2-coat-profile", "Fig 2",
        "Coat input (coat 37,700 nm^2, D0 0.015 1/nm): on the cap C0 = C = 2 D0 and D0 = 0; "
        "on the rest of the coat C0 = D0 = C/2; bare membrane outside.",
        "C0_per_nm, D0_per_nm vs arclength_nm",
        "cap C0 = 2 D0, D0 = 0; coat C0 = D0; outside 0", "qualitative",
        ("data/fig2.csv: C0_per_nm, D0_per_nm vs arclength_nm, panel b (solved shape)",
         "data/fig2.json: coat_values, cap_area_nm2, solved_cap_edge_arclength_nm"),
        note="Model input, not a result. Rule: the profile values on the three zones equal "
             "the stated ones to the tanh smoothing. The cap is a hemisphere of radius 1/C "
             "(area 6,981 nm^2 at D0 0.015; cap edge at s = 50.1 nm, coat edge at 130.8 nm "
             "on the solved shape): check this cap extent against the paper's Fig 2.",
        source=_MODEL_FIG + "; 'Protein coat'",
    ),
    # ------------------------------------------------------------------ Fig 3
    Claim(
        "fig3-length-vs-tension", "Fig 3",
        "Lower tension gives longer protrusions: at kappa 42 pN nm the tip height grows as "
        "lambda0 falls from 0.1 to 0.01 to 0.001 pN/nm, in every panel (a-f).",
        "length_nm vs lambda0_pN_per_nm", "decreasing", "trend",
        ("data/fig3_summary.csv: length_nm vs lambda0_pN_per_nm per panel",),
        note="Data (published): monotone in all six panels, e.g. (b) D0 0.015: 32.0, 110.5, "
             "286.3 nm at 0.1, 0.01, 0.001 pN/nm.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig3-dome-to-tube-tension", "Fig 3",
        "Shapes change from a shallow dome at lambda0 = 0.1 pN/nm to a cylindrical tube at "
        "0.001 pN/nm (kappa 42 pN nm).",
        "shape class (dome / tube) vs lambda0_pN_per_nm", "dome at 0.1, tube at 0.001",
        "qualitative",
        ("data/fig3.csv: r_nm, z_nm per panel and lambda0_pN_per_nm",
         "data/fig3_summary.csv: overhang (planned, issue 15), length_nm, radius_nm"),
        note="Rule: the paper's tube criterion, an overhang (some r with several z). At D0 0.010 "
             "even lambda0 0.001 gives l = 138 nm with R = 62 nm (l/R = 2.2): probably no tube "
             "there; the rule decides. Ledger: overhang from the meridians of data/fig3.csv until "
             "the summary has the column.",
        source=_MODEL_FIG + "; tube criterion from " + _ISSUE15,
    ),
    Claim(
        "fig3-length-vs-d0", "Fig 3",
        "More protein-induced curvature gives longer protrusions: at fixed lambda0 the length "
        "grows with D0 = 0.010, 0.015, 0.017 1/nm (panels a-c, coat 37,700 nm^2).",
        "length_nm vs d0_per_nm", "increasing", "trend",
        ("data/fig3_summary.csv: length_nm vs d0_per_nm, panels a-c, per lambda0_pN_per_nm",),
        note="Data (published): monotone at every lambda0, e.g. 75.6, 110.5, 213.3 nm at "
             "lambda0 0.01.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig3-length-vs-coat", "Fig 3",
        "Larger coats give longer protrusions: at fixed lambda0 the length grows with coat "
        "area 25,312, 37,700, 62,832 nm^2 (panels d-f, D0 0.015 1/nm).",
        "length_nm vs coat_area_nm2", "increasing", "trend",
        ("data/fig3_summary.csv: length_nm vs coat_area_nm2, panels d-f, per "
         "lambda0_pN_per_nm",),
        note="Data (published): monotone at every lambda0, e.g. 84.8, 110.5, 286.1 nm at "
             "lambda0 0.01. Coat 62,832 nm^2 is above Table 2's 5e4 nm^2 but is the paper's.",
        source=_MODEL_FIG,
    ),
    # ------------------------------------------------------------------ Fig 4
    Claim(
        "fig4-length-vs-kappa", "Fig 4",
        "Stiffer membranes give longer protrusions: at lambda0 0.01 pN/nm the length grows "
        "with kappa = 21, 42, 168 pN nm in every panel (a-f).",
        "length_nm vs kappa_pN_nm", "increasing", "trend",
        ("data/fig4_summary.csv: length_nm vs kappa_pN_nm per panel",),
        note="Data (published): monotone in all panels, e.g. (b) 80.4, 110.5, 255.6 nm. "
             "By the lambda-tilde scaling this is Fig 3's tension trend again (l depends on "
             "lambda0/kappa only).",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig4-dome-to-tube-rigidity", "Fig 4",
        "Raising the bending rigidity from 21 to 168 pN nm turns domes into tubes "
        "(lambda0 0.01 pN/nm).",
        "shape class (dome / tube) vs kappa_pN_nm", "dome at 21, tube at 168", "qualitative",
        ("data/fig4.csv: r_nm, z_nm per panel and kappa_pN_nm",
         "data/fig4_summary.csv: overhang (planned), length_nm, radius_nm"),
        note="Rule: overhang of the meridian. At D0 0.010, kappa 168 gives l = 118 nm, R = 63 nm: "
             "probably still a dome. Ledger: as fig3-dome-to-tube-tension; the variational kappa "
             "values are mapped onto lambda0 at kappa 42 (same lambda-tilde).",
        source=_MODEL_FIG,
    ),
    # ------------------------------------------------------------------ Fig 5 / scaling
    Claim(
        "fig5a-radius-theory", "Fig 5",
        "The radius of long tubes is close to the ideal-cylinder value sqrt(kappa / "
        "(2 lambda_eff)), lambda_eff = lambda0 + 2 kappa D0^2 (two kappa, many lambda0, D0).",
        "R_rel_dev_boundary = radius_nm / R_theory_boundary_nm - 1 (tubes)", 0.0, "number",
        ("data/fig5.csv: R_rel_dev_boundary where tube == True (panel a)",
         "data/fig5.json: radius_deviation.boundary.mean, .min, .max"),
        note="Paper's wording 'close to' (no number): the rule needs a stated tolerance, e.g. 10 %."
             " Data (published, 67 tubes l >= 6R): mean -1.3 %, range -9.3 % ... +17.3 %, drifting "
             "with lambda0 (within-curve std 0.048). Ledger rule: every tube within 10 %.",
        source=_MODEL_KEY,
    ),
    Claim(
        "fig5a-radius-deviation-cause", "Scaling theory",
        "The deviation of the radius from sqrt(kappa/(2 lambda_eff)) is due to the cap and the "
        "edges of the coat, which the ideal cylinder ignores.",
        "R_rel_dev_boundary vs R_rel_dev_tube (tubes)", "deviation from cap and edges",
        "qualitative",
        ("data/fig5.json: radius_explained_best_by, radius_deviation.boundary.within_curve_std,"
         " radius_deviation.tube.within_curve_std",
         "data/fig5.csv: lambda_tube_pN_per_nm, R_rel_dev_tube"),
        note="Rule: if the cap/edges caused it, the deviation would not depend on lambda0 once the "
             "tension inside the tube is used. Data: lambda is not constant (it jumps at the coat "
             "edge; inside the tube -0.006 ... +0.001 pN/nm); with lambda_eff from the tube tension"
             " the deviation is a constant -4.5 ... -11 % per D0 (within-curve std 0.0027 vs "
             "0.048): the drift is the tension, the constant part may be the cap. Ledger rule: two "
             "conditions, the deviation with lambda0's and with the tube's lambda_eff each constant"
             " along every curve (within-curve std <= 0.01).",
        source=_MODEL_KEY,
    ),
    Claim(
        "theory-radius-vs-tension", "Scaling theory",
        "Through lambda_eff = lambda0 + 2 kappa D0^2, a tube's radius shrinks as the boundary "
        "tension rises (fixed kappa, D0).",
        "radius_nm vs lambda0_pN_per_nm (tubes, fixed kappa_pN_nm and d0_per_nm)",
        "decreasing", "trend",
        ("data/fig5.csv: radius_nm vs lambda0_pN_per_nm where tube == True, per kappa_pN_nm, "
         "d0_per_nm",),
        note="Implied by the paper's formula, not a sentence of it. Data (published): R is nearly "
             "flat, e.g. 23.5-23.8 nm over lambda0 0.001-0.075 at D0 0.02; the formula predicts a "
             "clear fall. Ledger rule: per curve R must fall by at least half the formula's fall "
             "over the same lambda0 span.",
        source=_MODEL_KEY + " (formula)",
    ),
    Claim(
        "theory-radius-vs-d0", "Scaling theory",
        "Through lambda_eff, the tube radius shrinks as the protein-induced curvature D0 grows.",
        "radius_nm vs d0_per_nm (tubes, fixed kappa_pN_nm and lambda0_pN_per_nm)",
        "decreasing", "trend",
        ("data/fig5.csv: radius_nm vs d0_per_nm where tube == True",
         "data/fig3_summary.csv: radius_nm vs d0_per_nm, panels a-c"),
        note="Data (published): strong fall, e.g. Fig 3 at lambda0 0.001: 61.9, 30.0, 27.0 nm "
             "for D0 0.010, 0.015, 0.017 (the first is a dome).",
        source=_MODEL_KEY + " (formula)",
    ),
    Claim(
        "fig5b-collapse-tension", "Fig 5",
        "Tube length against lambda0/(kappa D0^2) collapses onto one curve for the different "
        "D0 and kappa (coat 37,700 nm^2).",
        "length_nm vs lambda0_over_kappa_d0sq", "one curve", "collapse",
        ("data/fig5.csv: length_nm vs lambda0_over_kappa_d0sq, panel b, by d0_per_nm and "
         "kappa_pN_nm",),
        note="The paper says 'collapse to a line'. x = lambda0/(kappa D0^2) is dimensionless. Data "
             "(published): the curves meet only for x >~ 3; at x = 0.1-1 the length spans ~110-350 "
             "nm across D0. Ledger rule: max/min - 1 of l at 8 log-spaced x in the curves' common "
             "range, each <= 10 %.",
        source=_ISSUE15,
    ),
    Claim(
        "fig5b-collapse-kappa", "Fig 5",
        "The curves for the two kappa coincide when plotted against lambda0/(kappa D0^2).",
        "length_nm vs lambda0_over_kappa_d0sq, kappa 42 vs 168", "one curve", "collapse",
        ("data/fig5.csv: panel b, kappa_pN_nm 42 vs 168 at equal d0_per_nm",
         "data/fig6.json: lambda_tilde_of_transitions.relative_spread",
         "data/models.json: models.*.transition_lambda0_at_kappa_168.lambda_tilde, "
         "models.*.transition_kappa_at_lambda0_0.01.lambda_tilde"),
        note="Exact by construction: the dimensionless problem depends on kappa and lambda0 only "
             "through lambda0 R0^2/kappa, so this tests units, nothing physical (transition "
             "lambda-tilde spread 1.6e-4 across kappa). Ledger rule: the lambda-tilde of the "
             "transitions of l(lambda0) at kappa 168 and l(kappa) at lambda0 0.01 "
             "(data/models.json) agree to 1e-3.",
        source=_ISSUE15,
    ),
    Claim(
        "fig5c-collapse-coat", "Fig 5",
        "Tube length against sqrt(a_coat) D0 collapses onto one curve for the different coat "
        "areas (kappa 42 pN nm, lambda0 0.01 pN/nm).",
        "length_nm vs sqrt_coat_area_times_d0", "one curve", "collapse",
        ("data/fig5.csv: length_nm vs sqrt_coat_area_times_d0, panel c, by coat_area_nm2",
         "data/fig5.json: regime_change_c.x_mid_range, regime_change_c.per_curve[*].x_mid"),
        note="Data (published): the steep rise sits at x = 3.04 ... 3.70 depending on the coat "
             "(25,000 -> 62,832 nm^2), so the curves do not collapse through the transition. "
             "Project coats 25,000/37,700/50,000/62,832 nm^2; the paper's not retrieved (25,312 "
             "elsewhere). Ledger rule: the transitions' x spread (max - min) / mean <= 5 % "
             "(variational: the dome-side D0 folds at Fig 5 (c)'s coats, on the coat-D0 fold "
             "curve).",
        source=_ISSUE15,
    ),
    Claim(
        "fig5-regime-change-length", "Fig 5",
        "There is a change of regime (dome-like to tube-like growth) near a tube length of "
        "150-200 nm.",
        "length_nm at the regime change", (150.0, 200.0), "bracket",
        ("data/fig5.json: regime_change_c.l_mid_mean_nm, regime_change_c.per_curve[*].y_mid",
         "data/fig8_folds.csv: length_nm",
         "data/fig6.json: series[*].transition.length_nm"),
        note="Data (published): regime change at l = 183 nm (mean; 149-225 per coat); steepest "
             "points of the lambda0 and kappa curves at l = 176.5 nm; dome-side folds at 132-178 "
             "nm. Ledger, variational: the mean mid length of the D0 fold pairs at Fig 5 (c)'s "
             "coats (coat-D0 fold curve, data/claims_foldcurves.csv).",
        source=_MODEL_FIG,
    ),
    # ------------------------------------------------------------------ Fig 6
    Claim(
        "fig6-lambda0-bracket", "Fig 6",
        "On decreasing lambda0 (kappa 168 pN nm, D0 0.015 1/nm, coat 37,700 nm^2) the "
        "dome-to-tube transition lies between 0.017 and 0.023 pN/nm.",
        "transition lambda0_pN_per_nm at kappa 168", (0.017, 0.023), "bracket",
        ("data/fig6.json: transition_lambda0_at_kappa_168.transition.value",
         "data/models.json: models.published.transition_lambda0_at_kappa_168.value",
         "data/models.json: models.variational.transition_lambda0_at_kappa_168.value"),
        note="Data: published 0.02006 (steepest point) inside; variational 0.04390 (fold; "
             "second fold 0.04874, Maxwell 0.04605) outside, at ~2.2x the tension.",
        source=_MODEL_KEY,
    ),
    Claim(
        "fig6-lambda0-snapthrough", "Fig 6",
        "That transition in lambda0 is a snapthrough: the length jumps discontinuously.",
        "behaviour of l(lambda0) at kappa 168", "fold", "fold",
        ("data/fig6.json: transition_lambda0_at_kappa_168.behaviour, .transition.kind",
         "data/models.json: models.variational.transition_lambda0_at_kappa_168.behaviour"),
        note="Data: published 'continuous' (no fold; steep change at 0.02006, just below the "
             "cusp D0 ~ 0.0155); variational 'snapthrough'. A natural sweep with 17 log-spaced "
             "points shows a 70 nm step there either way: sampling cannot tell.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig6-kappa-bracket", "Fig 6",
        "On increasing kappa (lambda0 0.01 pN/nm, D0 0.015 1/nm, coat 37,700 nm^2) the "
        "transition lies between 77.7 and 88.2 pN nm.",
        "transition kappa_pN_nm at lambda0 0.01", (77.7, 88.2), "bracket",
        ("data/fig6.json: transition_kappa_at_lambda0_0.01.transition.value",
         "data/models.json: models.variational.transition_kappa_at_lambda0_0.01.value"),
        note="Data: published 83.76 (steepest) inside; variational 38.27 (fold; 34.47) "
             "outside. Same transition as fig6-lambda0-bracket by the lambda-tilde scaling.",
        source=_ISSUE15,
    ),
    Claim(
        "fig6-kappa-snapthrough", "Fig 6",
        "That transition in kappa is a snapthrough (discontinuous length).",
        "behaviour of l(kappa) at lambda0 0.01", "fold", "fold",
        ("data/fig6.json: transition_kappa_at_lambda0_0.01.behaviour",
         "data/models.json: models.variational.transition_kappa_at_lambda0_0.01.behaviour"),
        note="Data: published 'continuous'; variational 'snapthrough'.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig6-transition-tension-vs-kappa", "Fig 6",
        "Stiffer membranes make the dome-to-tube transition at higher tension (panel b, "
        "several kappa including 168 pN nm).",
        "transition lambda0_pN_per_nm vs kappa_pN_nm", "increasing", "trend",
        ("data/fig6.json: series[panel='bc'].transition.value",),
        note="Data (published): 0.00501, 0.01003, 0.02006, 0.04012 pN/nm at kappa 42, 84, "
             "168, 336: exactly proportional (lambda-tilde = 0.0478), by scaling.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig6-kappa-three-behaviours", "Fig 6",
        "Against kappa (panel e) three behaviours: long tubes throughout at low lambda0, domes "
        "throughout at high lambda0, a snapthrough in between.",
        "behaviour of l(kappa) per lambda0", "tubes / snapthrough / domes", "qualitative",
        ("data/fig6.json: series[panel='ef'].behaviour",),
        note="Rule: 'tubes throughout', 'snapthrough', 'domes throughout' as the continuation "
             "labels them. Data (published): lambda0 0.001 tubes throughout, 0.01 and 0.02 "
             "continuous (no snapthrough), 0.1 domes throughout. The paper's lambda0 values "
             "were not retrieved (project: 0.001, 0.01, 0.02, 0.1).",
        source="issue 7 ('the three behaviours the paper describes')",
    ),
    Claim(
        "fig6-shapes-before-after", "Fig 6",
        "Shapes just before (dome) and after (tube) the jump, at the ends of the paper's "
        "brackets: lambda0 0.023 / 0.017 pN/nm (a) and kappa 77.7 / 88.2 pN nm (d).",
        "shape class before / after", "dome before, tube after", "qualitative",
        ("data/fig6.json: transition_lambda0_at_kappa_168.shapes[*].value, .length_nm",
         "data/fig6.json: transition_kappa_at_lambda0_0.01.shapes[*].value, .length_nm",
         "data/fig6_shapes.csv: r_nm, z_nm by panel and role"),
        note="Rule: overhang. The project draws them a factor 1.15 either side of the steepest "
             "point: lambda0 "
             "0.02307 / 0.01744, kappa 72.84 / 96.33 (l 144.6 / 215.2 nm), outside the "
             "paper's kappa bracket; redraw at the paper's values.",
        source=_ISSUE15,
    ),
    # ------------------------------------------------------------------ Fig 7
    Claim(
        "fig7-d0-snapthrough", "Fig 7",
        "Increasing D0 (kappa 42 pN nm, lambda0 0.01 pN/nm, coat 37,700 nm^2) the length "
        "jumps from a dome to a tube.",
        "behaviour of l(D0) at kappa 42", "fold", "fold",
        ("data/fig7.json: transition_d0_at_kappa_42.behaviour, .transition.value",
         "data/fig7.json: series[series='kappa = 42 pN nm'].folds"),
        note="Data (published): folds 0.016712 / 0.016663 1/nm (window 4.9e-5). Variational 0.01463"
             " / 0.01419 on the lambda0-D0 fold curve (data/claims_foldcurves.csv).",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig7-d0-every-kappa", "Fig 7",
        "Every kappa curve of panels (b, c) (four kappa) shows the discontinuity in D0.",
        "behaviour of l(D0) per kappa", "fold", "fold",
        ("data/fig7.json: series[panel='bc'].behaviour, series[panel='bc'].folds",),
        note="The paper has four kappa curves, the project three (21, 42, 84 pN nm); the "
             "paper's values were not retrieved. Data (published): kappa 21 fold "
             "0.019888/0.019645, 42 fold, 84 continuous (steepest 0.014995).",
        source=_ISSUE15,
    ),
    Claim(
        "fig7-d0-transition-vs-kappa", "Fig 7",
        "Stiffer membranes need less protein-induced curvature to form a tube (transition D0 "
        "falls as kappa rises).",
        "transition d0_per_nm vs kappa_pN_nm", "decreasing", "trend",
        ("data/fig7.json: series[panel='bc'].transition.value",),
        note="Inferred from the figure (MODEL.md) and the paper's story ('favoured by high "
             "rigidity'); quote not retrieved. Data (published): 0.01989, 0.01671, 0.01500 "
             "1/nm at kappa 21, 42, 84.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig7e-coat-fold-d0-017", "Fig 7",
        "Increasing the coat area at D0 = 0.017 1/nm (kappa 42, lambda0 0.01) the length "
        "jumps (panels d-f).",
        "behaviour of l(coat area) at D0 0.017", "fold", "fold",
        ("data/fig7.json: coat_area_behaviour_per_d0.d0=0.017",
         "data/fig7.json: series[series='D0 = 0.017 1/nm'].folds"),
        note="Data (published): folds 35,625 / 35,355 nm^2.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig7e-coat-continuous-other-d0", "Fig 7",
        "Only D0 = 0.017 1/nm shows a discontinuity in coat area; the other D0 curves change "
        "smoothly.",
        "behaviour of l(coat area) for D0 != 0.017", "continuous", "continuous",
        ("data/fig7.json: coat_area_behaviour_per_d0",
         "data/fig7.json: series[series='D0 = 0.015 1/nm'].folds"),
        note="Data (published): D0 0.015 also folds, at 54,605 / 56,271 nm^2; D0 0.010 and "
             "0.0125 are domes throughout. Both D0 0.015 folds lie above Table 2's coat "
             "maximum 5e4 nm^2: if the paper's axis stops there, no contradiction inside its "
             "range. Check the paper's axis and its D0 values (not retrieved).",
        source=_ISSUE15,
    ),
    Claim(
        "fig7-length-vs-coat", "Fig 7",
        "Larger coats give longer protrusions (panel e, at each D0).",
        "length_nm vs coat_area_nm2 (stable branches)", "increasing", "trend",
        ("data/fig7.csv: length_nm vs coat_area_nm2 where panel == 'ef' and kind == 'curve' "
         "and branch in ('dome', 'tube'), by series",),
        note="Monotone along each stable branch; across a fold the sweep jumps upward.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig7d-shapes-d0-017", "Fig 7",
        "Panel (d) shows the shapes before and after the coat-area jump at D0 = 0.017 1/nm "
        "(dome before, tube after).",
        "shape class before / after the coat-area jump", "dome before, tube after at D0 0.017",
        "qualitative",
        ("data/fig7.json: transition_coat_area_at_d0_0.015.shapes (project: D0 0.015)",
         "data/fig7_shapes.csv: r_nm, z_nm where panel == 'd'"),
        note="Parameter mismatch: the project draws D0 0.015 (at 56,271 nm^2); the paper's "
             "case is D0 0.017 (project fold at 35,625 nm^2).",
        source=_ISSUE15,
    ),
    # ------------------------------------------------------------------ Fig 8
    Claim(
        "fig8a-energy-vs-tension", "Fig 8",
        "Higher tension lowers the bending energy E (lambda0-kappa plane, coat 37,700 nm^2, "
        "D0 0.015 1/nm).",
        "energy_pN_nm vs lambda0_pN_per_nm at fixed kappa_pN_nm", "decreasing", "trend",
        ("data/fig8.csv: energy_pN_nm vs lambda0_pN_per_nm where plane == 'lambda0_kappa', "
         "per kappa_pN_nm",),
        note="Data (published): the opposite overall, E(0.1)/E(0.001) = 2.1-4.2 for all 24 "
             "kappa; E falls weakly (<= 4 %) with lambda0 only on the tube branch below "
             "lambda0/kappa ~ 4e-5 1/nm^2 (22 of 24 lines). Check which energy the paper "
             "plots (E or E/kappa).",
        source=_ISSUE15,
    ),
    Claim(
        "fig8b-lambda0-kappa-smooth-linear", "Fig 8",
        "In the lambda0-kappa plane the transition is smooth and linear.",
        "behaviour and shape of the transition line in the lambda0-kappa plane", "continuous",
        "continuous",
        ("data/fig8.json: planes.lambda0_kappa.lines_with_bistable_window",
         "data/fig8.json: planes.lambda0_kappa.transition_lambda0_over_kappa_per_nm2",
         "data/fig8_folds.csv: rows where plane == 'lambda0_kappa' (kind)"),
        note="Data (published): no fold on any of 24 lines; the steepest points lie on "
             "lambda0/kappa = 1.194e-4 1/nm^2 (spread 2e-4): smooth and linear, the line exact by "
             "scaling. Variational: folds on every line (the models.json folds, by the lambda-tilde"
             " scaling).",
        source=_ISSUE15,
    ),
    Claim(
        "fig6-vs-fig8b-consistency", "Fig 8",
        "The paper calls the same transition (kappa 168, D0 0.015, coat 37,700) a snapthrough "
        "in Fig 6 and smooth in Fig 8 (b): both cannot hold.",
        "behaviour of l(lambda0) at kappa 168", "same behaviour in Fig 6 and Fig 8 (b)",
        "qualitative",
        ("data/fig6.json: transition_lambda0_at_kappa_168.behaviour",
         "data/fig8.json: planes.lambda0_kappa.lines_with_bistable_window"),
        note="An internal inconsistency of the paper, not a number. Published sides with Fig 8 (b) "
             "(continuous), variational with Fig 6 (fold). Ledger rule: the two statements as two "
             "conditions; a model meets at most one (partly).",
        source=_ISSUE15,
    ),
    Claim(
        "fig8-coat-d0-transition", "Fig 8",
        "The coat area-D0 plane (kappa 42, lambda0 0.01) has a transition line between domes "
        "(small coat, low D0) and tubes, a snapthrough across it.",
        "folds of l(coat area) per D0", "fold", "fold",
        ("data/fig8_folds.csv: kind fold_max / fold_min where plane == 'coat_area_d0'",
         "data/fig8.json: planes.coat_area_d0.bistable_windows"),
        note="Data (published): bistable for D0 0.0148-0.0187 (10 of 24 lines); critical coat falls"
             " from 59,849 to 26,600 nm^2 as D0 rises, window width 2,034 -> 25 nm^2. Project range"
             " coat 25,000-63,000 nm^2 (Table 2: 2.5e4-5e4). Ledger rule: of the lines with a "
             "transition in range (fold or steepest point), the share that fold; variational: the "
             "fold curve's crossings of the published grid lines.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig8-lambda0-d0-transition", "Fig 8",
        "The lambda0-D0 plane (kappa 42, coat 37,700) has a transition line between domes "
        "(high tension, low D0) and tubes, a snapthrough across it.",
        "folds of l(lambda0) per D0", "fold", "fold",
        ("data/fig8_folds.csv: kind where plane == 'lambda0_d0'",
         "data/fig8.json: planes.lambda0_d0.bistable_windows, "
         "planes.lambda0_d0.lines_with_steepest_transition"),
        note="Data (published): folds for D0 >= 0.01565 (11 lines, transition lambda0 0.0069 -> "
             "0.0213 pN/nm), continuous below (4 lines): the cusp is at D0 ~ 0.0155. Ledger rule: "
             "as fig8-coat-d0-transition.",
        source=_MODEL_FIG,
    ),
    Claim(
        "fig8-tube-region", "Fig 8",
        "Over the phase diagrams, tubes (long, narrow) occupy low tension, high rigidity, "
        "high D0 and large coats.",
        "length_nm over each plane", "tubes at low lambda0, high kappa, high D0, large coat",
        "qualitative",
        ("data/fig8.csv: length_nm per plane, along each grid line",),
        note="Rule: along every grid line l decreases with lambda0 and increases with kappa, "
             "D0 and coat area. The project's one-line summary of the paper's story (README); "
             "quote not retrieved.",
        source="README, the project's summary of the paper's qualitative story",
    ),
    # ------------------------------------------------------------------ Fig S1
    Claim(
        "figS1-hysteresis-37700", "Fig S1",
        "At D0 0.017 1/nm, kappa 168 pN nm, forward (increasing lambda0) and backward sweeps "
        "jump at different tensions: hysteresis (first coat area).",
        "forward and backward jump lambda0_pN_per_nm", "fold", "fold",
        ("data/figS1.json: coats[coat_area_nm2=37700.0].fold_pair, .forward_jump, "
         ".backward_jump, .hysteresis_window, .forward_above_backward",),
        note="Data (published): folds 0.043432 / 0.044245; forward jump 0.0442 -> 0.0443, "
             "backward 0.0435 -> 0.0434: both inside, forward above backward. The paper's "
             "coat areas for Fig S1 were not retrieved ('two coat areas').",
        source=_MODEL_FIG,
    ),
    Claim(
        "figS1-hysteresis-second-coat", "Fig S1",
        "The second coat area of Fig S1 also shows the hysteresis loop.",
        "forward and backward jump lambda0_pN_per_nm", "fold", "fold",
        ("data/figS1.json: coats[coat_area_nm2=62832.0].fold_pair, .hysteresis_window",),
        note="Project uses 62,832 nm^2 (folds 0.065225 / 0.068916). At 25,312 nm^2 the curve "
             "does not fold (closing note of issue 7; no committed output).",
        source=_MODEL_FIG,
    ),
    Claim(
        "figS1-energy-jump", "Fig S1",
        "The energy jumps together with the length along both sweep directions.",
        "energy_pN_nm along forward / backward sweeps", "fold", "fold",
        ("data/figS1.csv: energy_pN_nm vs lambda0_pN_per_nm where kind == 'sweep', by panel "
         "and direction",),
        note="Data (published): jumps of ~354 pN nm (37,700 nm^2) and 1,050-1,220 pN nm (62,832 "
             "nm^2) at the length jumps, against ~6 pN nm between neighbouring points. Ledger rule:"
             " per sweep, |dE| at the length jump >= 10x the median |dE| of the other steps; "
             "variational not_testable (no sweeps run).",
        source=_MODEL_FIG,
    ),
    # ------------------------------------------------------------------ Title / Abstract
    Claim(
        "title-snapthrough-governs", "Title",
        "Tube formation is governed by a snapthrough transition, including at the paper's "
        "headline parameters (kappa 168, D0 0.015, coat 37,700).",
        "behaviour of l(lambda0) at the headline parameters", "fold", "fold",
        ("data/models.json: models.published.transition_lambda0_at_kappa_168.behaviour",
         "data/models.json: models.variational.transition_lambda0_at_kappa_168.behaviour",
         "data/fig8.json: planes.lambda0_d0.bistable_windows"),
        note="Data: published continuous there (it lies below the cusp D0 ~ 0.0155; folds for D0 >~"
             " 0.0157, e.g. Fig S1's 0.017); variational snaps through. The cusp (D0 0.015456) is "
             "computed by replicate claims (data/claims.json: computed/cusp_published).",
        quote="\"Formation of protein-mediated tubes is governed by a snapthrough transition\" "
              "[title]",
        source="title (verbatim)",
    ),
    Claim(
        "abs-radius-effective-tension", "Abstract",
        "The tube radius is set by an effective tension combining the bare tension and the "
        "protein-induced curvature (lambda_eff = lambda0 + 2 kappa D0^2).",
        "radius_nm vs lambda_eff_boundary_pN_per_nm (tubes)", "R set by lambda_eff",
        "qualitative",
        ("data/fig5.csv: radius_nm, lambda_eff_boundary_pN_per_nm, lambda_eff_tube_pN_per_nm "
         "where tube == True",),
        note="Rule: R is a single function of lambda_eff across kappa, lambda0, D0. Data: partly; R"
             " follows D0 but barely lambda0 (see theory-radius-vs-tension); it is explained by "
             "lambda_eff built from the tension inside the tube. Ledger rule: theory-radius-vs-d0 "
             "and theory-radius-vs-tension both reproduced.",
        quote="\"the tube radius depends on an effective tension that includes contributions "
              "from the bare membrane tension and the protein-induced curvature\" [Abstract]",
        source=_ABSTRACT,
    ),
    Claim(
        "abs-abrupt-dome-to-tube", "Abstract",
        "The tube length changes abruptly from a short dome to a long cylinder.",
        "behaviour of l along the paper's sweeps", "fold", "fold",
        ("data/fig6.json: transition_lambda0_at_kappa_168.behaviour, "
         "transition_kappa_at_lambda0_0.01.behaviour",
         "data/fig7.json: series[*].behaviour",
         "data/figS1.json: coats[*].fold_pair"),
        note="Data (published): abrupt (fold) in D0 (kappa 21, 42) and coat area (D0 0.015, "
             "0.017) and in lambda0 at D0 0.017; continuous in lambda0 and kappa at D0 0.015.",
        quote="\"the length of the tube undergoes an abrupt transition from a short, "
              "dome-shaped membrane to a long cylinder\" [Abstract]",
        source=_ABSTRACT,
    ),
    Claim(
        "abs-snapthrough-instability", "Abstract",
        "The abrupt transition is a snapthrough instability: a fold pair, an unstable middle "
        "branch and hysteresis.",
        "fold pair, stability of the middle branch, hysteresis", "fold", "fold",
        ("data/figS1.json: coats[*].fold_pair, .hysteresis_window",
         "data/fig7.csv: branch == 'unstable' rows",
         "data/models.csv: stable (variational rows)"),
        note="Stability is by the fold rule in the CSVs; the second variation confirms it only for "
             "variational (its smallest eigenvalue flips at the folds; for published it does not: "
             "its states are not energy extrema). The paper computed no stability. Ledger rule: a "
             "fold pair with hysteresis, and states that are equilibria of the energy (first "
             "variation <= 1e-3) so that stability has a meaning.",
        quote="\"this transition is characteristic of a snapthrough instability\" [Abstract]",
        source=_ABSTRACT,
    ),
    Claim(
        "abs-depends-on-parameters", "Abstract",
        "The snapthrough depends on coat area, bending modulus and protein-induced curvature: "
        "each can drive it.",
        "behaviour of l(coat area), l(kappa), l(D0)", "fold", "fold",
        ("data/fig7.json: transition_coat_area_at_d0_0.015.behaviour, "
         "transition_d0_at_kappa_42.behaviour",
         "data/fig6.json: transition_kappa_at_lambda0_0.01.behaviour",
         "data/models.json: models.variational.transition_kappa_at_lambda0_0.01.behaviour"),
        note="Data (published): coat area yes, D0 yes, kappa no (continuous at lambda0 0.01 "
             "and 0.02, D0 0.015); variational: kappa yes (38.27 / 34.47 pN nm).",
        quote="\"the snapthrough instability depends on the different parameters including "
              "coat area, bending modulus, and extent of protein-induced curvature\" [Abstract]",
        source=_ABSTRACT,
    ),
    # ------------------------------------------------------------------ Significance / Methods
    Claim(
        "disc-hysteresis-barrier", "Discussion",
        "The snapthrough crosses an energy landscape: inside the bistable window an energy "
        "barrier separates dome and tube, which makes the transition hysteretic (kappa 168 and "
        "42 pN nm, D0 0.015 1/nm, coat 37,700 nm^2).",
        "barrier_dome_saddle_kBT, barrier_tube_saddle_kBT across the bistable window",
        "a barrier separates dome and tube", "qualitative",
        ("data/landscape_barriers.csv: barrier_dome_saddle_kBT, barrier_tube_saddle_kBT per "
         "kappa_pN_nm and lambda0_pN_per_nm",),
        note="The paper computes equilibria only; the barrier is the project's (replicate "
             "landscape, variational: published states are not equilibria of the energy, so it "
             "has no landscape). Rule: a barrier > 0 at every sampled lambda0, each barrier "
             "vanishing towards its fold, and a barrier >= 10 kBT somewhere (ledger threshold "
             "observable_barrier_kBT: what a hysteresis that thermal fluctuations do not wash "
             "out needs).",
        source=_ISSUE14,
    ),
    Claim(
        "sig-energy-minimising-shapes", "Significance",
        "The computed shapes are those that minimise the bending energy (the shape equations "
        "are its Euler-Lagrange equations).",
        "relative first variation |dF| / (int |dW| + |dT|) along smooth bumps", 0.0, "number",
        ("data/models.json: models.published.first_variation_max_relative",
         "data/models.json: models.variational.first_variation_max_relative",
         "data/models.csv: first_variation_max_relative",
         "tests/test_energy.py"),
        note="Tolerance: a few times the solver tolerance (1e-3 at tol 1e-4). Data: published "
             "0.050-0.329 (median 0.22), independent of tolerance and mesh: its states are not "
             "equilibria of the energy; variational <= 9.7e-5. The single most consequential "
             "finding: the paper's figures come from a model that does not minimise its energy.",
        quote="\"The answer relies on minimizing the bending energy of the membrane to "
              "accommodate two different principal curvatures\" [Significance Statement]",
        source="Significance statement (verbatim opening)",
    ),
    Claim(
        "methods-printed-equations", "Methods",
        "The printed shape equations (f_L = 1 in the L' equation) are the ones whose solutions "
        "the figures show.",
        "which f_L reproduces the paper's numbers", "f_L = 1 reproduces the figures",
        "qualitative",
        ("data/models.json: published_in_paper_bracket",
         "data/models.json: models.variational.transition_lambda0_at_kappa_168.value",
         "data/fig6.json: transition_kappa_at_lambda0_0.01.transition.value"),
        note="Rule: the paper's brackets (fig6-lambda0-bracket, fig6-kappa-bracket) are met by "
             "f_L = 1. Data: they are met by f_L = 1/2 (the authors' code, divided by "
             "kappa + kappa_d = 2) and missed by f_L = 1 (~2.2x off).",
        source="shared/MODEL.md, 'The factor f_L'",
    ),
    Claim(
        "methods-domain-size", "Methods",
        "The 1e6 nm^2 membrane patch is large enough that the results do not depend on it "
        "(implicit in the choice of domain).",
        "relchange_length_nm per doubling of domain_area", 0.0, "number",
        ("data/stress_independence.csv: relchange_length_nm, relchange_energy_pN_nm where "
         "check == 'domain_area'",
         "data/claims_domain.csv: model, state, relchange_length_per_doubling"),
        note="Implicit assumption, no quote. Data (published, data/stress_independence.csv): "
             "dome -1.3 % per doubling, tube +7-8 %, stiff low-tension tube +15.6 % then +23.6 % "
             "(541 -> 626 -> 774 nm). Both "
             "models: data/claims_domain.csv (replicate claims, 1e6 -> 2e6 nm^2); variational: dome"
             " 0, tube +0.4 %, stiff tube +1.6 %. Ledger rule: |change| <= 1 % per doubling for "
             "every state.",
        source="shared/MODEL.md (domain 1e6 nm^2); implicit",
    ),
    # ------------------------------------------------------------------ Discussion
    Claim(
        "disc-stability-not-computed", "Discussion",
        "The paper brackets each jump between two sampled parameter values and leaves a "
        "stability analysis out of reach.",
        "", "", "not_testable", (),
        note="A statement about the paper's method, not about the membrane. The project goes "
             "past it (folds to 2e-6, unstable branch, second variation, Maxwell point, cusp).",
        source="issue 3 (paraphrase of the paper)",
    ),
    Claim(
        "disc-biological-implications", "Discussion",
        "The findings bear on BAR-domain tube formation in endocytosis, t-tubule formation in "
        "myocytes and cristae formation in mitochondria.",
        "", "", "not_testable", (),
        note="Biological interpretation; nothing the model outputs can confirm or refute.",
        quote="\"implications for tube formation due to BAR-domain proteins in processes such "
              "as endocytosis, t-tubule formation in myocytes, and cristae formation\" "
              "[Abstract]",
        source=_ABSTRACT,
    ),
    Claim(
        "sig-force-free-tubes", "Significance",
        "Curvature-inducing proteins alone, with no pulling force, can form cylindrical tubes.",
        "existence of long tubes with L(0) = 0", "tubes form without force", "qualitative",
        ("data/fig3_summary.csv: length_nm, radius_nm, overhang (planned)",
         "data/fig5.csv: tube"),
        note="Rule: some state with the pole force L(0) = 0 (a boundary condition of every solve) "
             "has an overhang / l >= 6R. Data: 67 tubes with l >= 6R in fig5.csv. Ledger: some Fig "
             "3 state overhangs.",
        quote="\"how do curvature-inducing proteins, in the absence of forces, form cylindrical "
              "tubes on lipid bilayers?\" [Significance Statement]",
        source="Significance statement (verbatim opening)",
    ),
)


def by_id(claim_id: str) -> Claim:
    """The claim with this id (KeyError if there is none)."""
    for c in CLAIMS:
        if c.claim_id == claim_id:
            return c
    raise KeyError(claim_id)


def by_figure() -> dict[str, tuple[Claim, ...]]:
    """The claims grouped by ``figure``, in catalogue order."""
    groups: dict[str, list[Claim]] = {}
    for c in CLAIMS:
        groups.setdefault(c.figure, []).append(c)
    return {k: tuple(v) for k, v in groups.items()}


def _check_unique() -> None:
    ids = [c.claim_id for c in CLAIMS]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ValueError(f"duplicate claim ids: {dup}")


_check_unique()
