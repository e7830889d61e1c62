"""The paper's statements, as data: every checkable claim, its self-contradictions, its typos.

Read line by line from the paper's LaTeX source (``paper.tex``; see ``docs/paper_claims.md``,
which is generated from this module): every claim cites its lines, paraphrases the statement
in the project's words, states the paper's value with its conditions and, where the paper
leaves a parameter unstated, the value the project chose and why. :data:`UNCLAIMED` lists the
lines that hold nothing checkable and why; :data:`TYPOS` the slips that change what the text
says; :data:`FIGURE_PARAMETERS` each figure's stated and chosen parameters.

Units in the text: kappa pN nm, lambda0 pN/nm, D0 1/nm, areas nm^2, lengths nm, E pN nm.
"""

from __future__ import annotations

from .claim import Claim, FigureParameters, Typo, Unclaimed

_K168 = ("kappa 168 pN nm: the paper does not state the kappa of this bracket (375-376); 168 is "
         "Fig S1's kappa (743) and the only one of Fig 6 (b)'s kappa for which this bracket and "
         "the kappa bracket at lambda0 0.01 (382, 324) are the same transition in lambda0 R0^2 / "
         "kappa (they overlap for kappa 132-203 pN nm)")
_FIG6_KAPPAS = "kappa 42, 84, 168, 336 pN nm (the paper's kappa values of (b, c) are not stated)"
_FIG6_LAMBDAS = ("lambda0 0.001, 0.01, 0.02, 0.1 pN/nm (the paper states 0.01, 324; the others "
                 "are not stated)")
_FIG7_KAPPAS = ("kappa 21, 42, 84, 168 pN nm for the four curves (their values are not stated; "
                "the caption also says kappa 42 fixed, see fig7-caption-kappa)")
_FIG7_D0S = ("D0 0.010, 0.0125, 0.015 besides 0.017 1/nm (the other D0 of (e, f) are not "
             "stated); coat 25,312-62,832 nm^2, the paper's lowest and highest (297)")
_FIGS1_COATS = "coat 37,700 and 62,832 nm^2 (the two coat areas are not stated, 743)"
_FIG8_GRID = ("24 x 24 grid over Table 2's ranges (411), coat 25,000-62,832 nm^2 (the paper's "
              "coat axis is not stated; Table 2 ends at 5e4, Figs 3/4 reach 62,832)")
_SHAPE_RULE = ("Rule: a tube is a meridian with an overhang (some r at several z, the paper's "
               "criterion, 270, 377: Solution.overhang)")
_DROP_RULE = ("Rule: E after minus E before the transition in the sweep direction is negative. "
              "At a fold: the tube-branch state at the dome-side fold's value against the fold "
              "state (the jump). Without a fold: the natural sweep's two points either side of "
              "its largest length step (what the paper's protocol shows).")
_NATURAL = ("Where a curve does not fold, the value says what a natural sweep shows: its "
            "largest length step between sampled points and the traced curve's steepest slope.")

CLAIMS: tuple[Claim, ...] = (
    # ------------------------------------------------------------------ title, abstract, ...
    Claim(
        "title-snapthrough-governs", "Title", "27;410;426;442",
        "Tube formation is governed by a snapthrough: across the systematic parameter survey "
        "(Fig 8) the dome-to-tube transition is a fold.",
        "fold", "fold", ("snapthrough",),
        conditions="every transition of the three Fig 8 planes (410-412)",
        chosen=_FIG8_GRID,
        quantity="per Fig 8 grid line with a transition in range: fold or not",
        note="Rule: share of the Fig 8 lines with a transition whose transition folds "
             "(data/fig8_folds.csv kind fold_* vs steepest_grid). " + _NATURAL),
    Claim(
        "abs-abrupt-dome-to-tube", "Abstract", "46;373;433",
        "The tube length changes abruptly, from a short dome to a long cylinder, at each "
        "transition the paper reports.",
        "fold", "fold", ("transition",),
        conditions="the transitions of Figs 6, 7, S1: lambda0 (Fig 6 b), kappa at lambda0 0.01 "
                   "(Fig 6 e, 324), D0 at kappa 42 (Fig 7 b, 359), coat area at D0 0.017 "
                   "(Fig 7 e, 405), lambda0 at D0 0.017, kappa 168 (Fig S1, 743)",
        chosen="kappa 168 for Fig 6 (b) (see fig6-lambda0-bracket); coat 37,700 nm^2 for "
               "Fig S1",
        quantity="behaviour of l along the five sweeps",
        note="Rule: share of the five transitions that fold. " + _NATURAL),
    Claim(
        "abs-snapthrough-instability", "Abstract", "46;394;397",
        "The transition is a snapthrough instability: saddle-node folds with a pair of stable "
        "equilibria between them.",
        "fold", "fold", ("saddle node", "snapthrough instability", "stable equilibrium"),
        conditions="Fig S1's parameters (D0 0.017, kappa 168, 743)",
        chosen=_FIGS1_COATS,
        quantity="fold pair with hysteresis; first variation of the states",
        note="Rule: two conditions, a fold pair whose two natural sweeps (Fig S1) are on "
             "different branches at some tension (hysteresis), and states that are equilibria "
             "of the paper's "
             "energy (relative first variation <= 1e-3), without which stability has no "
             "meaning. The second condition is the project's: the paper computes no stability "
             "(395)."),
    Claim(
        "abs-depends-on-parameters", "Abstract", "47;263;410",
        "Coat area, bending modulus and protein-induced curvature each drive (and tune) the "
        "snapthrough.",
        "fold", "fold", ("coat area", "area of induced curvature", "coat area"),
        conditions="coat area: Fig 7 (e); kappa: Fig 6 (e); D0: Fig 7 (b)",
        chosen=_FIG7_KAPPAS + "; " + _FIG6_LAMBDAS,
        quantity="behaviour of l(coat area), l(kappa), l(D0)",
        note="Rule: each of the three parameters has a curve among the paper's that folds."),
    Claim(
        "intro-tension-and-rigidity", "Introduction", "86;432;443",
        "The snapthrough depends on (is driven by) the membrane tension and the bending "
        "modulus.",
        "fold", "fold", ("tension",),
        conditions="tension: Fig 6 (b) and Fig S1; kappa: Fig 6 (e)",
        chosen=_FIG6_KAPPAS + "; " + _FIG6_LAMBDAS,
        quantity="behaviour of l(lambda0), l(kappa)",
        note="Rule: a lambda0 curve (Fig 6 b or Fig S1) folds and a kappa curve (Fig 6 e) "
             "folds."),
    Claim(
        "abs-radius-effective-tension", "Abstract", "45;312;444",
        "The tube radius is set by an effective tension lambda_eff = lambda0 + 2 kappa D0^2 "
        "combining the bare tension and the protein-induced curvature.",
        "R set by lambda_eff", "qualitative", ("effective tension",),
        conditions="Fig 5 (a): two kappa, several lambda0 and D0 (312)",
        chosen="Fig 5 (a): kappa 42, 168; D0 0.010-0.020; lambda0 0.001-0.1 (17 log values); "
               "long tubes l >= 6 R",
        quantity="radius_nm vs lambda0 and D0 (tubes)",
        note="Rule: both dependencies of lambda_eff hold: fig8f-radius-vs-d0 (R falls with D0) "
             "and radius-falls-with-tension (R falls with lambda0 as the formula says)."),
    Claim(
        "sig-energy-minimising-shapes", "Significance", "55;287",
        "The computed shapes are those that minimise the membrane's bending energy.",
        0.0, "number", ("minimiz",),
        conditions="every computed shape",
        quantity="relative first variation |dF| / (int |dW| + |dT|) along smooth bumps",
        note="Rule: the states are equilibria of the paper's energy (eq at 190): relative first "
             "variation <= 1e-3 (10x the default solver tolerance), data/models.json."),
    Claim(
        "sig-force-free-tubes", "Significance", "55;254-255;440",
        "Curvature-inducing proteins alone, with no force at the tip, form cylindrical tubes.",
        "tubes form without force", "qualitative", ("force", "cylindrical tube"),
        conditions="the pole carries no force: L(0) = 0 (254)",
        quantity="overhang of Fig 3's states (every solve has L(0) = 0)",
        note="Rule: some state with L(0) = 0 overhangs."),
    Claim(
        "intro-isotropic-no-tubes", "Introduction", "77;83",
        "The classical Helfrich energy with an isotropic spontaneous curvature has no "
        "cylindrical tube with a hemispherical cap among its solutions.",
        "", "not_testable", ("isotropic", "spontaneous curvature model"),
        untestable="no output solves a coat with isotropic spontaneous curvature only (D0 = 0); "
                   "the statement is about another model"),
    # ------------------------------------------------------------------ Table 2, Methods
    Claim(
        "table2-c0-vs-cap", "Table 2", "136;180",
        "Table 2 gives the spontaneous mean curvature as 0.01-0.02 1/nm, while the cap of "
        "every coat has C0 = C = 2 D0, 0.02-0.04 1/nm for the paper's D0.",
        "C0 0.01-0.02 (136) vs cap C0 = C = 2 D0 (180)", "inconsistency",
        ("0.01", "C_0=C"),
        chosen="the project's coat follows 180 (cap C0 = 2 D0, the authors' code): C0 = 0.03 "
               "1/nm on the cap at D0 0.015",
        untestable="a statement about the model's inputs, not a result: the outputs follow "
                   "whichever the model is given"),
    Claim(
        "table2-coat-range", "Table 2", "140;297;306;411",
        "Table 2 gives coat areas of 2.5e4-5e4 nm^2 and Fig 8 spans Table 2's ranges, while "
        "Figs 3 (f) and 4 (f) use 62,832 nm^2.",
        "coat 2.5e4-5e4 (140, 411) vs 62,832 in Figs 3, 4 (297, 306)", "inconsistency",
        ("coat", "table:parameters"),
        chosen="the project follows the figures: Figs 3, 4 at 62,832 nm^2; Figs 7 (e, f) and "
               "8 run to 62,832 too",
        untestable="a statement about the paper's inputs: the outputs use the values the "
                   "project chose"),
    Claim(
        "methods-domain-size", "Methods", "258",
        "The 1e6 nm^2 membrane patch is large enough to avoid boundary effects.",
        0.0, "number", ("boundary effects",),
        conditions="domain 1e6 nm^2",
        quantity="relchange_length_per_doubling of the domain area",
        note="Rule: |change of l| <= 1 % per doubling of the domain for a dome, a tube and a "
             "stiff low-tension tube (data/claims_domain.csv)."),
    Claim(
        "methods-printed-equations", "Methods", "248;726",
        "The printed dimensionless equations (S-equations, L' with factor 1) are those whose "
        "solutions the figures show.",
        "f_L = 1 reproduces the figures", "qualitative", ("equations", "tilde{L}"),
        quantity="which f_L reproduces the paper's brackets",
        note="Rule: the f_L = 1 model meets the lambda0 (376) and kappa (382) brackets and "
             "the other misses them."),
    Claim(
        "methods-solver-grid", "Methods", "256-257",
        "bvp4c on a nonuniform grid of 1,000-10,000 points, finer at the centre.",
        "", "not_testable", ("bvp4c", "grid"),
        untestable="a description of the authors' numerics; the project's solver and its "
                   "accuracy study are its own (data/findings.csv: accuracy)"),
    # ------------------------------------------------------------------ Fig 2
    Claim(
        "fig2-coat-profile", "Fig 2", "172;179-181",
        "The coat input: on the cap C0 = C and D0 = 0; on the rest of the coat C0 = D0 = C/2; "
        "bare membrane outside.",
        "cap C0 = 2 D0, D0 = 0; coat C0 = D0; outside 0", "qualitative",
        ("C_0", "spontaneous mean and deviatoric"),
        conditions="regions 1 and 2 of the coat (179-181); the caption gives no values",
        chosen="coat 37,700 nm^2, D0 0.015 1/nm (the paper's usual values); the cap's extent, "
               "a hemisphere of radius 1/C (not stated; the authors' code); the drawn shape at "
               "kappa 42, lambda0 0.01",
        quantity="C0_per_nm, D0_per_nm on the cap, the coat and the bare membrane",
        note="Rule: each zone's C0, D0 within 1e-3 D0 of the stated values."),
    # ------------------------------------------------------------------ Fig 3
    Claim(
        "fig3a-domes", "Fig 3", "269-270",
        "At D0 0.010 the membrane stays a dome, with no overhang, at every tension tested.",
        "domes at lambda0 0.001, 0.01, 0.1", "qualitative", ("0.010", "dome-shaped"),
        conditions="panel (a): D0 0.010, coat 37,700, kappa 42 (297)",
        quantity="overhang per lambda0, panel a", note=_SHAPE_RULE + "; none in (a)."),
    Claim(
        "fig3bc-tubes-low-tension", "Fig 3", "271-272",
        "At D0 0.015 and 0.017 lower tension gives cylindrical tubes.",
        "tube at 0.001, dome at 0.1 in (b, c)", "qualitative", ("tension",),
        conditions="panels (b, c): D0 0.015, 0.017, coat 37,700, kappa 42",
        quantity="overhang at the lowest and highest lambda0, panels b, c",
        note=_SHAPE_RULE + "; the lowest tension overhangs, the highest does not."),
    Claim(
        "fig3d-domes-small-coat", "Fig 3", "274",
        "The smallest coat stays a dome even at low tension.",
        "domes at every lambda0 in (d)", "qualitative", ("lower coat area",),
        conditions="panel (d): coat 25,312, D0 0.015, kappa 42",
        quantity="overhang per lambda0, panel d", note=_SHAPE_RULE + "; none in (d)."),
    Claim(
        "fig3ef-tubes-large-coat", "Fig 3", "274",
        "Larger coats form cylindrical tubes.",
        "tube at 0.001 in (e, f)", "qualitative", ("higher coat area",),
        conditions="panels (e, f): coat 37,700, 62,832, D0 0.015, kappa 42",
        quantity="overhang at the lowest lambda0, panels e, f",
        note=_SHAPE_RULE + "; the lowest tension overhangs in (e) and (f)."),
    Claim(
        "fig3-length-vs-tension", "Fig 3", "274;284",
        "The tube grows longer as the tension falls.",
        "decreasing", "trend", ("tension",),
        conditions="(e, f) at 274; 'decreasing membrane tension increased tubulation' in "
                   "general at 284: every panel",
        quantity="length_nm vs lambda0_pN_per_nm per panel"),
    Claim(
        "fig3-kappa-kbt", "Fig 3", "297",
        "kappa = 42 pN nm is roughly 10 k_BT.",
        10.0, "number", ("10 \\mathrm{~k_BT}",),
        conditions="Figs 3, 4 captions",
        quantity="42 pN nm / k_BT",
        note="Rule: 42 / k_BT within 10 % of 10 (k_BT = 4.114 pN nm at 298 K, "
             "replicate.pulling.KBT_PN_NM)."),
    # ------------------------------------------------------------------ Fig 4
    Claim(
        "fig4a-domes", "Fig 4", "279",
        "At D0 0.010 the membrane stays a dome for every bending rigidity.",
        "domes at kappa 21, 42, 168", "qualitative", ("0.010", "dome-shaped"),
        conditions="panel (a): D0 0.010, coat 37,700, lambda0 0.01 (304)",
        quantity="overhang per kappa, panel a", note=_SHAPE_RULE + "; none in (a)."),
    Claim(
        "fig4bc-tubes-high-kappa", "Fig 4", "280",
        "More protein-induced curvature gives cylindrical tubes at the higher rigidities.",
        "tube at 168, dome at 21 in (b, c)", "qualitative", ("higher values of bending",),
        conditions="panels (b, c): D0 0.015, 0.017",
        quantity="overhang at the lowest and highest kappa, panels b, c",
        note=_SHAPE_RULE + "; the highest kappa overhangs, the lowest does not."),
    Claim(
        "fig4-length-vs-d0", "Fig 4", "280",
        "More protein-induced curvature increases the deformation.",
        "increasing", "trend", ("increased the deformation",),
        conditions="panels (a-c), at each kappa",
        quantity="length_nm vs d0_per_nm per kappa (panels a-c)"),
    Claim(
        "fig4-length-vs-coat", "Fig 4", "281",
        "Larger coats increase the deformation in the same way.",
        "increasing", "trend", ("same trend",),
        conditions="panels (d-f), at each kappa",
        quantity="length_nm vs coat_area_nm2 per kappa (panels d-f)"),
    Claim(
        "fig4d-domes-small-coat", "Fig 4", "282",
        "The smallest coat keeps a dome at every rigidity.",
        "domes at every kappa in (d)", "qualitative", ("Smaller coat areas",),
        conditions="panel (d): coat 25,312",
        quantity="overhang per kappa, panel d", note=_SHAPE_RULE + "; none in (d)."),
    Claim(
        "fig4ef-tubes-high-kappa", "Fig 4", "282",
        "Larger coats form cylindrical tubes as the rigidity increases.",
        "tube at 168, dome at 21 in (e, f)", "qualitative", ("larger coat areas",),
        conditions="panels (e, f): coat 37,700, 62,832",
        quantity="overhang at the lowest and highest kappa, panels e, f",
        note=_SHAPE_RULE + "; the highest kappa overhangs, the lowest does not."),
    Claim(
        "fig4-length-vs-kappa", "Fig 4", "285;289-290",
        "A stiffer membrane promotes tubulation: the protrusion grows with kappa.",
        "increasing", "trend", ("modulus", "bending rigidity"),
        conditions="every panel of Fig 4",
        quantity="length_nm vs kappa_pN_nm per panel"),
    Claim(
        "results-rigidity-like-tension", "Results", "277",
        "With sqrt(kappa / lambda) as the length scale, changing the rigidity at fixed tension "
        "acts like changing the tension.",
        "one curve", "collapse", ("\\sqrt{\\kappa/\\lambda}",),
        conditions="Fig 3 against Fig 4",
        quantity="lambda0 R0^2 / kappa of the transitions of l(lambda0) and l(kappa)",
        note="Rule: the transitions of every l(lambda0) curve (several kappa) and l(kappa) curve "
             "(several lambda0) of Fig 6 sit at one lambda0 R0^2 / kappa, to 1e-3. Exact in the "
             "model (kappa and lambda0 enter only through this ratio): a test of units."),
    Claim(
        "results-tensionless-cylinder", "Results", "288",
        "A tensionless membrane with free boundaries would take the prescribed curvature as a "
        "cylinder.",
        "", "not_testable", ("tensionless",),
        untestable="no computed case is tensionless with free boundaries: every solve is "
                   "clamped at its edge with lambda0 > 0"),
    # ------------------------------------------------------------------ Fig 5, scaling theory
    Claim(
        "fig5a-radius-theory", "Fig 5", "312;353-354",
        "The simulated tube radii are very close to the ideal cylinder's sqrt(kappa / (2 "
        "lambda_eff)).",
        0.0, "number", ("theoretical",),
        conditions="two kappa, several lambda0 and D0 (312)",
        chosen="kappa 42, 168; D0 0.010-0.020; lambda0 0.001-0.1; long tubes l >= 6 R",
        quantity="R_rel_dev_boundary = radius_nm / R_theory_boundary_nm - 1 (tubes)",
        note="The paper's 'very close' has no number. Rule: every long tube within 10 %."),
    Claim(
        "fig5a-radius-deviation-cause", "Fig 5", "312;354",
        "The radius deviates from the ideal cylinder because of the edge conditions and the "
        "hemispherical cap.",
        "deviation from cap and edges", "qualitative", ("hemispherical cap",),
        quantity="R_rel_dev_boundary vs R_rel_dev_tube (tubes)",
        note="Rule: if cap and edges caused it, the deviation would be a constant along each "
             "curve, with lambda_eff from lambda0 and with lambda_eff from the tension inside the "
             "tube (within-curve std <= 0.01 each)."),
    Claim(
        "radius-falls-with-tension", "Scaling theory", "312;347-351",
        "Through lambda_eff = lambda0 + 2 kappa D0^2, a tube's radius shrinks as the tension "
        "rises, as sqrt(kappa / (2 lambda_eff)) says.",
        "decreasing", "trend", ("lambda_{eff}", "lambda_{\\mathrm{eff}}"),
        conditions="fixed kappa and D0, tubes",
        quantity="radius_nm vs lambda0_pN_per_nm (tubes, per kappa and D0)",
        note="Rule: per curve R falls by at least half the formula's fall over the same "
             "lambda0 span."),
    Claim(
        "scaling-cylinder-radius", "Scaling theory", "334;347-351",
        "Minimising the ideal cylinder's energy in R gives R = 1/sqrt(2 lambda0/kappa + 4 D0^2) "
        "= sqrt(kappa / (2 lambda_eff)).",
        0.0, "number", ("R", "E"),
        conditions="the cylinder energy E = 4 pi R l kappa (1/(2R) - D0)^2 + 2 pi R l lambda0",
        quantity="relative difference of the numerical minimiser of E(R) and the formula",
        note="Algebra, the same for both models: E(R) minimised numerically (scipy) over "
             "kappa 21-336, lambda0 0.001-0.1, D0 0.01-0.02; rule: within 1e-6. Line 340 as "
             "printed does not give 341 (docs/paper_claims.md, typos); 341-347 do."),
    Claim(
        "fig5b-collapse-tension", "Fig 5", "313;365-366",
        "Tube length against lambda0 / (kappa D0^2) collapses onto one line for the different "
        "lambda0, kappa and D0.",
        "one curve", "collapse", ("kappa D_0^2",),
        conditions="coat 37,700 (313)",
        chosen="kappa 42, 168; D0 0.010-0.020 step 0.0025; lambda0 0.1-0.001, 17 log values",
        quantity="length_nm vs lambda0_over_kappa_d0sq",
        note="Rule: max/min - 1 of l at 8 log-spaced x in the curves' common range, each <= 10 %."),
    Claim(
        "fig5c-collapse-coat", "Fig 5", "313;368-369",
        "Tube length against sqrt(a_coat) D0 collapses onto one line for the different coat "
        "areas.",
        "one curve", "collapse", ("sqrt{a_{\\mathrm{coat}}}D_0",),
        conditions="kappa 42, lambda0 0.01 (313)",
        chosen="coat 25,000, 37,700, 50,000, 62,832 nm^2 (not stated); D0 0.008-0.022",
        quantity="length_nm vs sqrt_coat_area_times_d0",
        note="Rule: the transitions' x spread (max - min) / mean <= 5 %."),
    Claim(
        "fig5b-regime-change-length", "Fig 5", "313;367",
        "The l(lambda0 / (kappa D0^2)) curves change nature around l = 200 nm (150-200 nm in "
        "the caption).",
        (150.0, 200.0), "bracket", ("200",),
        conditions="Fig 5 (b), coat 37,700",
        quantity="length_nm at the steepest rise of l along each curve that reaches long tubes",
        note="Rule: the mean over the curves of the mid length of their steepest sampled step "
             "(published) or of their fold pair (variational) lies in [150, 200] nm."),
    Claim(
        "fig5c-regime-change-length", "Fig 5", "313;370",
        "The l(sqrt(a_coat) D0) curves change nature around l = 150-200 nm, where the sampled "
        "points thin out.",
        (150.0, 200.0), "bracket", ("150",),
        conditions="Fig 5 (c), kappa 42, lambda0 0.01",
        quantity="length_nm at the steepest rise of l(D0) per coat",
        note="Rule: the mean mid length of the steepest steps (published) or of the D0 fold "
             "pairs (variational) lies in [150, 200] nm."),
    Claim(
        "scaling-no-force-law", "Scaling theory", "362",
        "There is no scaling of the tube length with a tip force, since the energy has no "
        "force term.",
        "", "not_testable", ("force",),
        untestable="a statement about the paper's energy; the project's pulled tubes "
                   "(replicate pull, landscape) are its own findings"),
    # ------------------------------------------------------------------ Fig 6
    Claim(
        "fig6-lambda0-bracket", "Fig 6", "375-376",
        "On decreasing tension the dome-to-cylinder transition lies between 0.017 and 0.023 "
        "pN/nm.",
        (0.017, 0.023), "bracket", ("0.023",),
        conditions="coat 37,700, D0 0.015 (322); kappa not stated",
        chosen=_K168,
        quantity="transition lambda0_pN_per_nm (fold, or steepest point without one)"),
    Claim(
        "fig6b-discontinuity-every-kappa", "Fig 6", "323;378-379",
        "For every bending rigidity investigated, l (and E) jumps at the tension transition: a "
        "snapthrough.",
        "fold", "fold", ("discontinuit",),
        conditions="Fig 6 (b, c), coat 37,700, D0 0.015, 'for all values of bending rigidities "
                   "investigated' (379)",
        chosen=_FIG6_KAPPAS,
        quantity="behaviour of l(lambda0) per kappa",
        note="Rule: every kappa curve folds. " + _NATURAL),
    Claim(
        "fig6c-energy-drop", "Fig 6", "380;434",
        "Decreasing the tension through the transition the bending energy jumps from a high to "
        "a low value (energy goes downhill).",
        "E falls across the transition", "qualitative", ("energy",),
        conditions="Fig 6 (c), every kappa",
        chosen=_FIG6_KAPPAS,
        quantity="energy_pN_nm after minus before the transition of l(lambda0)",
        note=_DROP_RULE),
    Claim(
        "fig6-kappa-bracket", "Fig 6", "382",
        "On increasing rigidity the transition lies between 77.7 and 88.2 pN nm.",
        (77.7, 88.2), "bracket", ("77.7",),
        conditions="coat 37,700, D0 0.015; lambda0 0.01, where the caption says the "
                   "snapthrough occurs (324)",
        quantity="transition kappa_pN_nm (fold, or steepest point without one)"),
    Claim(
        "fig6e-kappa-snapthrough", "Fig 6", "324;385",
        "At lambda0 0.01 the length jumps with increasing rigidity: a snapthrough.",
        "fold", "fold", ("snapthrough",),
        conditions="Fig 6 (e), lambda0 0.01 (324), coat 37,700, D0 0.015",
        quantity="behaviour of l(kappa) at lambda0 0.01",
        note="Rule: the curve folds. " + _NATURAL),
    Claim(
        "fig6f-energy-drop", "Fig 6", "385",
        "The rigidity-driven snapthrough comes with a drop in energy.",
        "E falls across the transition", "qualitative", ("drop in energy",),
        conditions="Fig 6 (f), lambda0 0.01",
        quantity="energy_pN_nm after minus before the transition of l(kappa)",
        note=_DROP_RULE),
    Claim(
        "fig6e-three-behaviours", "Fig 6", "383-384",
        "Against rigidity: long tubes, reached smoothly, at low tension; domes at high tension "
        "over a wide range of kappa; a snapthrough only at specific tensions.",
        "tubes smoothly / snapthrough / domes", "qualitative", ("tension",),
        conditions="Fig 6 (e)", chosen=_FIG6_LAMBDAS,
        quantity="behaviour of l(kappa) per lambda0",
        note="Rule: the lowest lambda0 does not fold and ends in a tube; the highest is "
             "'domes throughout'; some lambda0 in between folds."),
    Claim(
        "fig6-shapes-before-after", "Fig 6", "322;324;377",
        "Across the transition the shape goes from a dome to a cylinder with an overhang.",
        "dome before, tube after", "qualitative", ("dome", "before", "cylinder"),
        conditions="Fig 6 (a) lambda0, (d) kappa",
        chosen="without a fold, the states at the paper's bracket ends (lambda0 0.023 / 0.017 at "
               "kappa 168; kappa 77.7 / 88.2 at lambda0 0.01); with a fold, the dome at the fold "
               "and the tube at the same value",
        quantity="overhang of the shapes before / after",
        note=_SHAPE_RULE + "; before none, after one, in (a) and (d)."),
    Claim(
        "fig6-transition-tension-vs-kappa", "Fig 6", "285;289-290",
        "Stiffer membranes favour tubes, so the tension transition moves to higher tension as "
        "kappa rises.",
        "increasing", "trend", ("modulus", "bending rigidity"),
        conditions="Fig 6 (b): the paper's reason (289-290) read on its curves",
        chosen=_FIG6_KAPPAS,
        quantity="transition lambda0_pN_per_nm vs kappa_pN_nm"),
    # ------------------------------------------------------------------ Fig 7
    Claim(
        "fig7a-d0-snapthrough", "Fig 7", "359;402-403",
        "At fixed coat area, increasing D0 gives a snapthrough: the length rises sharply.",
        "fold", "fold", ("increasing",),
        conditions="Fig 7 (a-c), kappa 42, lambda0 0.01 (359)",
        chosen="coat 37,700 nm^2 (the coat area of (a-c) is not stated)",
        quantity="behaviour of l(D0) at kappa 42",
        note="Rule: the curve folds. " + _NATURAL),
    Claim(
        "fig7bc-every-kappa", "Fig 7", "359",
        "l and E jump with increasing D0 for each of the four rigidities shown.",
        "fold", "fold", ("4 different values of bending rigidity",),
        conditions="Fig 7 (b, c), four kappa, lambda0 0.01",
        chosen=_FIG7_KAPPAS,
        quantity="behaviour of l(D0) per kappa",
        note="Rule: every kappa curve folds. " + _NATURAL),
    Claim(
        "fig7c-energy-drop", "Fig 7", "403",
        "At the D0 transition the bending energy drops.",
        "E falls across the transition", "qualitative", ("bending energy drops",),
        conditions="Fig 7 (c), each kappa", chosen=_FIG7_KAPPAS,
        quantity="energy_pN_nm after minus before the transition of l(D0)",
        note=_DROP_RULE),
    Claim(
        "fig7a-shapes", "Fig 7", "359",
        "Across the D0 transition the shape changes from a dome to a cylinder.",
        "dome before, tube after", "qualitative", ("dome to cylinder",),
        conditions="Fig 7 (a), kappa 42",
        chosen="the dome at the fold and the tube at the same D0 (no fold: 1.03x either side "
               "of the steepest point)",
        quantity="overhang of the shapes before / after", note=_SHAPE_RULE),
    Claim(
        "fig7-d0-transition-vs-kappa", "Fig 7", "280;285",
        "Stiffer membranes form tubes at less protein-induced curvature: the D0 transition "
        "falls as kappa rises.",
        "decreasing", "trend", ("bending rigidity", "modulus"),
        conditions="Fig 7 (b): the paper's reading of Fig 4 (280, 285) on its curves",
        chosen=_FIG7_KAPPAS,
        quantity="transition d0_per_nm vs kappa_pN_nm"),
    Claim(
        "fig7e-coat-snapthrough-d0-017", "Fig 7", "404-405",
        "Increasing the coat area at D0 0.017 the length jumps.",
        "fold", "fold", ("coat area", "0.017"),
        conditions="Fig 7 (d-f), kappa 42, lambda0 0.01, D0 0.017",
        chosen="coat 25,312-62,832 nm^2 (the axis is not stated)",
        quantity="behaviour of l(coat area) at D0 0.017",
        note="Rule: the curve folds."),
    Claim(
        "fig7f-energy-drop", "Fig 7", "405",
        "At the coat-area jump the bending energy decreases sharply.",
        "E falls across the transition", "qualitative", ("sharp decrease",),
        conditions="Fig 7 (f), D0 0.017",
        quantity="energy_pN_nm after minus before the transition of l(coat area)",
        note=_DROP_RULE),
    Claim(
        "fig7e-other-d0-no-transition", "Fig 7", "406",
        "For the other D0 there is no transition: a cylinder stays a cylinder, a dome a dome, "
        "and the energies are monotonic.",
        "no transition, monotonic E", "qualitative", ("monotonic",),
        conditions="Fig 7 (e, f), D0 other than 0.017", chosen=_FIG7_D0S,
        quantity="behaviour of l(coat area) and monotonicity of E, per D0",
        note="Rule: per D0, two conditions: 'domes throughout' or 'tubes throughout' (no fold, "
             "no change of shape), and E monotone along the traced curve."),
    Claim(
        "fig7d-shapes-d0-017", "Fig 7", "359;404",
        "Across the coat-area jump at D0 0.017 the shape changes from a dome to a cylinder.",
        "dome before, tube after", "qualitative", ("dome to cylinder", "coat area"),
        conditions="Fig 7 (d), D0 0.017",
        quantity="overhang of the shapes before / after", note=_SHAPE_RULE),
    # ------------------------------------------------------------------ Fig S1
    Claim(
        "figS1-hysteresis", "Fig S1", "398-399;743",
        "Sweeping the tension up and down gives two different solutions and a lag in the tube "
        "length between the two directions (hysteresis).",
        "fold", "fold", ("backward", "increasing and decreasing"),
        conditions="D0 0.017, kappa 168, two coat areas (743)", chosen=_FIGS1_COATS,
        quantity="fold pair and the two sweeps' jumps, per coat",
        note="Rule: per coat, a fold pair, and the forward and backward sweeps at least 10 nm "
             "apart at some tension (on different branches: two solutions, the lag)."),
    Claim(
        "figS1-energy-lag", "Fig S1", "398;743",
        "The bending energy lags too: it jumps together with the length in each direction.",
        "fold", "fold", ("bending energy",),
        conditions="D0 0.017, kappa 168, two coat areas", chosen=_FIGS1_COATS,
        quantity="energy_pN_nm along the forward and backward sweeps",
        note="Rule: per sweep, |dE| at the length jump >= 10x the median |dE| of its other "
             "steps."),
    # ------------------------------------------------------------------ Fig 8
    Claim(
        "fig8-max-energy", "Fig 8", "389",
        "E reaches about 3000 pN nm (kappa 336) in the lambda0-kappa plane and about 1000 pN "
        "nm at most in the other two planes.",
        "max E 3000 (a), about 1000 (d, g) pN nm", "qualitative", ("3000",),
        conditions="Fig 8 (a, d, g), E = kappa x the plotted E/kappa",
        chosen=_FIG8_GRID,
        quantity="max energy_pN_nm per plane / the paper's number",
        note="Rule: per plane the largest E on the grid within 25 % of the paper's round "
             "number ('as high as', 'around')."),
    Claim(
        "fig8a-energy-vs-kappa", "Fig 8", "413",
        "In the tension-rigidity plane a higher rigidity has a higher bending energy.",
        "increasing", "trend", ("high bending rigidity has high bending energy",),
        conditions="Fig 8 (a), coat 37,700, D0 0.015; along each lambda0", chosen=_FIG8_GRID,
        quantity="energy_pN_nm at the highest vs the lowest kappa, per lambda0",
        note="Rule: along every lambda0 line E is higher at the highest kappa than at the "
             "lowest (the statement compares high and low rigidity). The panel shows E/kappa "
             "(389); the statement is about E."),
    Claim(
        "fig8a-energy-vs-tension", "Fig 8", "413",
        "Increasing the tension lowers the bending energy for every rigidity.",
        "decreasing", "trend", ("increasing tension lowers the bending energy",),
        conditions="Fig 8 (a), every kappa", chosen=_FIG8_GRID,
        quantity="energy_pN_nm vs lambda0_pN_per_nm per kappa"),
    Claim(
        "fig8b-smooth-linear", "Fig 8", "414",
        "In the tension-rigidity plane the length goes from short to long tubes smoothly, "
        "along a straight transition line.",
        "continuous", "continuous", ("smooth and linear",),
        conditions="Fig 8 (b), coat 37,700, D0 0.015", chosen=_FIG8_GRID,
        quantity="folds per line; the transition line lambda0 / kappa",
        note="Rule: no line of the plane folds (the line's straightness is exact by the "
             "lambda-tilde scaling)."),
    Claim(
        "fig8c-radius-vs-tension", "Fig 8", "415",
        "Thicker tubes form at higher tension.",
        "increasing", "trend", ("thicker tubes",),
        conditions="Fig 8 (c), every kappa; all states with a radius", chosen=_FIG8_GRID,
        quantity="radius_nm vs lambda0_pN_per_nm per kappa"),
    Claim(
        "fig8c-radius-vs-kappa", "Fig 8", "415",
        "Thinner tubes form at higher rigidity.",
        "decreasing", "trend", ("thinner tubes",),
        conditions="Fig 8 (c), every lambda0; all states with a radius", chosen=_FIG8_GRID,
        quantity="radius_nm vs kappa_pN_nm per lambda0"),
    Claim(
        "fig8-radius-transition", "Fig 8", "389-390",
        "The radius changes across the length transition, but much less dramatically than "
        "the length.",
        "R changes less than l", "qualitative", ("not as dramatic",),
        conditions="Fig 8 (c, f, i)", chosen=_FIG8_GRID,
        quantity="relative change of R and of l across each line's transition",
        note="Rule: per line with a transition, across the grid step where l changes most, "
             "R changes (by > 1 %) and by less than l, relatively."),
    Claim(
        "fig8d-energy-vs-coat", "Fig 8", "417",
        "In the coat area-D0 plane the bending energy increases with coat area.",
        "increasing", "trend", ("increases as coat area increases",),
        conditions="Fig 8 (d), kappa 42, lambda0 0.01; along each D0", chosen=_FIG8_GRID,
        quantity="energy_pN_nm vs coat_area_nm2 per D0"),
    Claim(
        "fig8e-length-vs-coat-and-d0", "Fig 8", "418",
        "Higher induced curvature and larger coats give longer tubes.",
        "increasing", "trend", ("longer tubes",),
        conditions="Fig 8 (e): l along each coat line (in D0) and each D0 line (in coat)",
        chosen=_FIG8_GRID,
        quantity="length_nm vs d0_per_nm per coat and vs coat_area_nm2 per D0"),
    Claim(
        "fig8e-nonlinear", "Fig 8", "418",
        "The transition from short to long tubes in the coat area-D0 plane is nonlinear.",
        "", "not_testable", ("nonlinear",),
        untestable="the statement does not say what is nonlinear in what (the transition line, "
                   "or l along it); the fold curve is in data/fig8_foldcurves.csv"),
    Claim(
        "fig8f-radius-vs-coat", "Fig 8", "419",
        "The tube radius hardly depends on the coat area.",
        "R nearly independent of coat area", "qualitative", ("little to no dependence",),
        conditions="Fig 8 (f), tubes", chosen=_FIG8_GRID,
        quantity="spread of radius_nm along each D0 line among its tubes",
        note="Rule: along every D0 line, the tubes' radius spread (max / min - 1) is at most "
             "10 %, less than the spread of the tubes' radius over D0 at a fixed coat."),
    Claim(
        "fig8f-radius-vs-d0", "Fig 8", "419",
        "Smaller induced curvature gives larger tube radii.",
        "decreasing", "trend", ("larger tube radii",),
        conditions="Fig 8 (f), along each coat line", chosen=_FIG8_GRID,
        quantity="radius_nm vs d0_per_nm per coat area"),
    Claim(
        "fig8h-long-tubes-low-tension", "Fig 8", "420;422",
        "In the tension-D0 plane tubes stay short for most tensions; only low tension gives "
        "long tubes.",
        "long tubes only at low lambda0", "qualitative", ("tube length remains small", "low"),
        conditions="Fig 8 (h), coat 37,700, kappa 42", chosen=_FIG8_GRID,
        quantity="branch (dome / tube) and length_nm along each D0 line",
        note="Rule: along every D0 line the tubes (branch 'tube') lie at the low-tension end "
             "and cover less than half of the lambda0 grid."),
    Claim(
        "fig8g-energy-vs-d0", "Fig 8", "421",
        "The bending energy stays low for most tensions and D0 and increases at high D0.",
        "increasing", "trend", ("increasing for high values of induced curvature",),
        conditions="Fig 8 (g) (the text cites (i)), along each lambda0", chosen=_FIG8_GRID,
        quantity="energy_pN_nm at the highest vs the lowest D0, per lambda0",
        note="Rule: along every lambda0 line E is higher at the highest D0 than at the "
             "lowest (the statement is about high D0, not about monotonicity)."),
    Claim(
        "fig8i-radius-weak-tension", "Fig 8", "423-424",
        "The radius depends weakly on tension at low and at high D0, nonlinearly on both at "
        "intermediate D0.",
        "weak at low and high D0, strong between", "qualitative", ("weak dependence",),
        conditions="Fig 8 (i)", chosen=_FIG8_GRID,
        quantity="spread of radius_nm along each D0 line",
        note="Rule: the radius spread (max / min - 1) along the lowest and the highest D0 "
             "line is below the largest spread of the lines between them."),
    Claim(
        "fig8-coat-d0-transition", "Fig 8", "389;410",
        "The coat area-D0 plane has a transition line between domes and tubes, crossed by a "
        "snapthrough.",
        "fold", "fold", ("dome to cylinder transition", "snapthrough"),
        conditions="Fig 8 (d-f), kappa 42, lambda0 0.01", chosen=_FIG8_GRID,
        quantity="folds of l(coat area) per D0",
        note="Rule: of the lines with a transition in range, the share that fold. " + _NATURAL),
    Claim(
        "fig8-lambda0-d0-transition", "Fig 8", "389;410",
        "The tension-D0 plane has a transition line between domes and tubes, crossed by a "
        "snapthrough.",
        "fold", "fold", ("dome to cylinder transition", "snapthrough"),
        conditions="Fig 8 (g-i), kappa 42, coat 37,700", chosen=_FIG8_GRID,
        quantity="folds of l(lambda0) per D0",
        note="Rule: of the lines with a transition in range, the share that fold. " + _NATURAL),
    # ------------------------------------------------------------------ the paper against itself
    Claim(
        "inconsistency-energy-vs-tension", "Fig 8", "413;380;385;403;405;434",
        "Fig 8 (a): increasing tension lowers E for every kappa; but at each transition, which "
        "lower tension brings about, E drops from the dome to the tube.",
        "E falls as lambda0 rises (413) vs E falls from dome to tube, i.e. as lambda0 falls "
        "(380, 385, 403, 405, 434)", "inconsistency", ("energy",),
        quantity="E along the Fig 8 (a) lines; E across the Fig 6 (c) transitions",
        note="Rule: the two statements as two conditions, each holding where its own claim's "
             "reading finds it on most of its items (reproduced or partly): E falling with "
             "lambda0 on the Fig 8 (a) lines (fig8a-energy-vs-tension), E dropping across the "
             "Fig 6 (c) transitions (fig6c-energy-drop). The value names the side the data "
             "take."),
    Claim(
        "inconsistency-fig6-vs-fig8b", "Fig 8", "323;379;414",
        "The same transition (coat 37,700, D0 0.015) is a discontinuity for every kappa in "
        "Fig 6 (b) and smooth and linear in Fig 8 (b).",
        "a discontinuity for all kappa (323, 379) vs smooth and linear (414)", "inconsistency",
        ("discontinuit", "smooth"),
        quantity="folds of l(lambda0) at coat 37,700, D0 0.015",
        note="Rule: two conditions, as inconsistency-energy-vs-tension: the Fig 6 (b) curves "
             "fold (fig6b-discontinuity-every-kappa); the Fig 8 (b) lines do not "
             "(fig8b-smooth-linear)."),
    Claim(
        "inconsistency-radius-trends", "Fig 8", "415;347-351;424",
        "Fig 8 (c): thicker tubes at higher tension and thinner at higher rigidity; but the "
        "paper's R = sqrt(kappa / (2 lambda_eff)), which it says the radii follow, falls with "
        "tension and grows with rigidity.",
        "R up with lambda0, down with kappa (415) vs R = sqrt(kappa / 2 lambda_eff) (347-351, "
        "424)", "inconsistency", ("tension",),
        quantity="radius_nm along the Fig 8 (c) lines; radius_nm of tubes against the formula",
        note="Rule: two conditions, as inconsistency-energy-vs-tension: 415 on Fig 8 (c) "
             "(fig8c-radius-vs-tension and -vs-kappa), and the formula's direction on the long "
             "tubes of Fig 5 (a) (R falls with lambda0 along the tube curves, by any amount). "
             "Both can hold if the plane's trends come from the domes."),
    Claim(
        "fig4-caption-coat", "Fig 4", "306",
        "The caption of Fig 4 (d-f) lists three coat areas and then says the coat area was "
        "fixed at 37,700 nm^2.",
        "coat 25,312 / 37,700 / 62,832 vs coat fixed at 37,700 (both 306)", "inconsistency",
        ("25312", "fixed at $37700"),
        chosen="the project follows the panel list (d-f: 25,312 / 37,700 / 62,832)",
        untestable="which coat the authors used in (d-f) is a fact about their inputs"),
    Claim(
        "fig7-caption-kappa", "Fig 7", "359",
        "The caption of Fig 7 fixes kappa = kappa_d = 42 for (a-c) and shows (b, c) for four "
        "values of kappa.",
        "kappa fixed at 42 vs four kappa (both 359)", "inconsistency",
        ("\\kappa=\\kappa_d=42", "4 different values"),
        chosen="(a) at kappa 42; (b, c) at kappa 21, 42, 84, 168",
        untestable="which kappa the authors used is a fact about their inputs"),
    Claim(
        "fig7-caption-ef", "Fig 7", "359;404-405",
        "The caption of Fig 7 (e, f) speaks of rigidity for different tensions and of a "
        "discontinuity at lambda0 0.01; the text of coat area for different D0 and of a "
        "discontinuity at D0 0.017 only.",
        "(e, f) vs kappa for several lambda0 (359) vs vs coat area for several D0 (404-405)",
        "inconsistency", ("coat area",),
        chosen="the project follows the text: l and E against coat area for several D0, at "
               "kappa 42, lambda0 0.01",
        untestable="what the panels show is a fact about the authors' figure"),
    # ------------------------------------------------------------------ discussion
    Claim(
        "disc-biological-implications", "Discussion", "48;446-449",
        "The findings bear on BAR-domain tubes in endocytosis, t-tubules and cristae.",
        "", "not_testable", ("t-tubule",),
        untestable="biological interpretation; nothing the model outputs can confirm or refute"),
    Claim(
        "disc-stability-analysis", "Results", "395-396",
        "The nonlinear problem precludes a stability analysis, as no closed-form solution "
        "exists.",
        "", "not_testable", ("stability analysis",),
        untestable="a statement about the method; the project analyses stability numerically "
                   "(the second variation, data/findings.csv)"),
    Claim(
        "disc-no-bc-approximation", "Discussion", "430",
        "The tubes are simulated without approximations to the boundary conditions.",
        "", "not_testable", ("boundary conditions",),
        untestable="a statement about the method (the clamped edge, L(0) = 0: docs/model.md)"),
)


#: Lines read that hold no checkable statement, and why (with CLAIMS and TYPOS they account
#: for the text from the abstract to the supplement).
UNCLAIMED: tuple[Unclaimed, ...] = (
    Unclaimed("41-44", "abstract: background and what the model is", "context"),
    Unclaimed("52-55", "keywords; significance: the question and its importance",
              "context, apart from the claims citing 55"),
    Unclaimed("59-82", "introduction: tubes in cells, force- and protein-mediated tubulation, "
              "earlier models", "literature"),
    Unclaimed("84-88", "introduction: what the paper does", "a summary of later claims"),
    Unclaimed("93", "Fig 1 caption: schematic of tube formation and BAR-domain proteins",
              "a schematic, no result"),
    Unclaimed("98-144", "Tables 1 (notation) and 2 (parameters)",
              "definitions; Table 2's ranges enter table2-c0-vs-cap and table2-coat-range"),
    Unclaimed("146-168", "model: H, D, C0, D0 and the protein orientation",
              "model definition (docs/model.md)"),
    Unclaimed("172", "Fig 2 caption: domain, input curvatures, the region shown",
              "definition; the input profile is fig2-coat-profile"),
    Unclaimed("175-184", "assumptions and the two coat regions",
              "model definition; the regions are fig2-coat-profile"),
    Unclaimed("187-245", "free energy, force balance, shape equation, L",
              "model definition (docs/model.md); typos in docs/paper_claims.md"),
    Unclaimed("248-258", "numerical method: domain, boundary conditions, bvp4c, grid, domain "
              "size", "method; checkable parts are claims (248, 254-258)"),
    Unclaimed("262-268;273", "results: outline and the questions of Fig 3", "a summary of "
              "later claims"),
    Unclaimed("276-278", "the question of Fig 4", "context, apart from results-rigidity-like-"
              "tension (277)"),
    Unclaimed("284-290", "why rigidity promotes tubes", "explanation; its checkable parts are "
              "claims (285, 288, 289-290)"),
    Unclaimed("295-306", "captions of Figs 3 and 4", "parameters (docs table), apart from "
              "fig3-kappa-kbt and fig4-caption-coat"),
    Unclaimed("312-313", "caption of Fig 5", "cited by the Fig 5 claims"),
    Unclaimed("321-324", "caption of Fig 6", "cited by the Fig 6 claims"),
    Unclaimed("329-354", "scaling theory: the cylinder energy and its minimum",
              "derivation; claims cite 334, 347-354; typo at 340"),
    Unclaimed("359", "caption of Fig 7", "cited by the Fig 7 claims"),
    Unclaimed("362-370", "length scalings by dimensional analysis", "cited by the Fig 5 claims"),
    Unclaimed("373-385", "the snapthrough section", "cited by the Figs 6 claims"),
    Unclaimed("389-390", "caption of Fig 8", "cited by the Fig 8 claims"),
    Unclaimed("394-399", "the numerical demonstration of the snapthrough",
              "cited by abs-snapthrough-instability and figS1-hysteresis"),
    Unclaimed("401-406", "Fig 7's text", "cited by the Fig 7 claims"),
    Unclaimed("410-426", "the phase diagrams", "cited by the Fig 8 claims"),
    Unclaimed("430-444", "discussion: summary of the results and earlier work",
              "literature, and claims citing 430-434, 440-444"),
    Unclaimed("446-457", "implications and limitations", "biology and outlook "
              "(disc-biological-implications)"),
    Unclaimed("460-462", "acknowledgments", "no statement"),
    Unclaimed("472-503", "supplement: surface geometry", "model definition; typo at 497"),
    Unclaimed("507-562", "supplement: orientation vectors and balance relations",
              "model definition; typo at 535"),
    Unclaimed("564-680", "supplement: the axisymmetric shape equation and its derivation",
              "derivation (docs/model.md)"),
    Unclaimed("682-709", "supplement: the area parametrisation", "derivation; typo at 708"),
    Unclaimed("711-734", "supplement: the non-dimensionalisation", "derivation; typos at 722, "
              "733; methods-printed-equations cites 726"),
    Unclaimed("743", "Fig S1 caption", "cited by the Fig S1 claims"),
)


#: Slips that change what the text says. ``meant`` follows from the context given in the note.
TYPOS: tuple[Typo, ...] = (
    Typo("322;324", "D0 = 0.015 nm^2", "D0 = 0.015 1/nm",
         "unit: D0 is a curvature (Table 2, 137)"),
    Typo("359", "kappa = kappa_d = 42 pN/nm; lambda0 = 0.01 pN/nm^2 (twice each)",
         "42 pN nm; 0.01 pN/nm", "units: a bending modulus and a tension (Table 2)"),
    Typo("389", "the first column (a, d, f)", "(a, d, g)",
         "panel letters: the first column of a 3 x 3 grid; (f) is a radius panel (390, 419)"),
    Typo("389", "k = 336 pN nm; pn nm", "kappa = 336 pN nm", "symbol and unit"),
    Typo("421", "bending energy ... (Fig 8 i)", "(Fig 8 g)",
         "panel letter: (i) is the radius panel (423)"),
    Typo("340", "dE/dR = 4 pi R l {4 kappa (1/2R - D0)(-1/2R^2)} + 2 pi lambda0 l",
         "4 pi kappa l (1/2R - D0)^2 - 4 pi kappa l (1/2R - D0)/R + 2 pi lambda0 l",
         "equation: the product-rule term (1/2R - D0)^2 is missing and the factor 4 should be "
         "2; as printed the line does not equal 341, which, with 342 and the result 347, is "
         "right (scaling-cylinder-radius)"),
    Typo("708", "L / r = pi r d/da {kappa (H - C0) - kappa_d (D - D0)} - ...",
         "2 pi r d/da {...}", "equation factor: d/ds = 2 pi r d/da (687); 242 and 674 agree "
         "with 2 pi r"),
    Typo("733", "L~/r~ = r~^2 d/da~ {...} - 2 kappa~_d (D - D0) cos psi / r",
         "r~ d/da~ {...}, all symbols dimensionless",
         "equation power: with a~ = a / (2 pi R0^2) and L~ = R0 L / kappa, 708 (with 2 pi r) "
         "gives r~; the project's H' equation follows from r~ (docs/model.md)"),
    Typo("722", "kappa~_d = kappa_d / kappa represents the dimensionless deviatoric curvature",
         "the dimensionless deviatoric modulus", "meaning: a ratio of moduli, not a curvature"),
    Typo("233", "the normal force balance in Eq. (tang_force_bal)",
         "the normal force balance (its own equation)",
         "cross-reference: the label is the tangential balance's"),
    Typo("531;535", "zeta^{beta alpha} in N (531), sigma^{beta alpha} defined (535)",
         "sigma^{beta alpha} in both", "symbol: zeta is the proteins' orientation vector"),
    Typo("497", "the inverse of the metric tension", "the inverse of the metric tensor", "word"),
    Typo("164;182", "BDPs orient circumstantially", "circumferentially",
         "word: the orientation along the circumference (C2 = 0)"),
    Typo("305", "a stray clause 'compared with three different values of bending rigidities'",
         "(delete)", "copy-paste in the caption of Fig 4"),
    Typo("306", "(d-f) ... coat fixed at 37,700 nm^2", "(d-f) coat areas as listed",
         "copy of the (a-c) sentence; a row of the ledger (fig4-caption-coat)"),
    Typo("359", "(e, f) shown with bending rigidity for different values of membrane tension",
         "with coat area for different D0",
         "copy of Fig 6's caption; a row of the ledger (fig7-caption-ef)"),
    Typo("93", "BBPs", "BDPs", "abbreviation"),
    Typo("418", "the transition ... in nonlinear", "is nonlinear", "word"),
)


#: Per figure: the parameters the paper states (with lines) and those the project chose.
FIGURE_PARAMETERS: tuple[FigureParameters, ...] = (
    FigureParameters(
        "Table 2", "C0, D0 0.01-0.02 1/nm; kappa = kappa_d 21-336 pN nm; lambda0 0.001-0.1 "
        "pN/nm; coat 2.5e4-5e4 nm^2 (136-140); domain 1e6 nm^2 (258)",
        "R0 = 20 nm (the length scale of the non-dimensionalisation, 713, is not given a value; "
        "the authors' code); coat axes to 62,832 nm^2 as Figs 3/4 (f)"),
    FigureParameters(
        "Fig 2", "cap C0 = C, D0 = 0; coat C0 = D0 = C/2 (180-181)",
        "coat 37,700 nm^2, D0 0.015 1/nm (the paper's usual values); the cap a hemisphere of "
        "radius 1/C (its extent is not stated); shape at kappa 42, lambda0 0.01"),
    FigureParameters(
        "Fig 3", "kappa 42; lambda0 0.001, 0.01, 0.1; (a-c) D0 0.010 / 0.015 / 0.017 at coat "
        "37,700; (d-f) coat 25,312 / 37,700 / 62,832 at D0 0.015 (295-297)",
        "the shapes reached by a decreasing-lambda0 warm-started sweep from 0.1 (13 values)"),
    FigureParameters(
        "Fig 4", "lambda0 0.01; kappa 21, 42, 168; (a-c) D0 0.010 / 0.015 / 0.017 at coat "
        "37,700; (d-f) coat 25,312 / 37,700 / 62,832 (303-306)",
        "(d-f) at D0 0.015 (not stated for Fig 4; Fig 3's); coat per the panel list, not the "
        "caption's 'fixed at 37,700' (fig4-caption-coat); increasing-kappa sweep (10 values)"),
    FigureParameters(
        "Fig 5", "(a) two kappa, several lambda0 and D0 (312); (b) coat 37,700 (313); (c) kappa "
        "42, lambda0 0.01 (313)",
        "(a, b) kappa 42, 168; D0 0.010-0.020 step 0.0025; lambda0 0.1 -> 0.001, 17 log "
        "values; (c) coats 25,000 / 37,700 / 50,000 / 62,832, D0 0.008-0.022 step 0.0005; "
        "long tubes l >= 6 R"),
    FigureParameters(
        "Fig 6", "coat 37,700, D0 0.015 (322, 324); lambda0 bracket 0.017-0.023 (376); kappa "
        "bracket 77.7-88.2 (382); snapthrough at lambda0 0.01 (324)",
        "(b, c) kappa 42, 84, 168, 336; (e, f) lambda0 0.001, 0.01, 0.02, 0.1; the lambda0 "
        "bracket at kappa 168: " + _K168 + "; 17 log-spaced sweep values"),
    FigureParameters(
        "Fig 7", "(a-c) kappa 42, lambda0 0.01, four kappa curves (359); (d-f) kappa 42, "
        "lambda0 0.01, a discontinuity at D0 0.017 (359, 405)",
        "(a-c) coat 37,700 (not stated), kappa 21, 42, 84, 168 (not stated), D0 0.010-0.020; "
        "(d-f) D0 0.010, 0.0125, 0.015, 0.017, coat 25,312-62,832 (not stated)"),
    FigureParameters(
        "Fig 8", "(a-c) coat 37,700, D0 0.015; (d-f) kappa 42, lambda0 0.01; (g-i) coat 37,700, "
        "kappa 42 (389); Table 2's ranges (411)",
        "24 x 24 grid; lambda0 0.001-0.1 and kappa 21-336 (log); D0 0.01-0.02; coat "
        "25,000-62,832 (Table 2 ends at 5e4)"),
    FigureParameters(
        "Fig S1", "D0 0.017, kappa 168, two coat areas (743)",
        "coats 37,700 and 62,832 (25,312 does not fold); a fine step of 1e-4 pN/nm across the "
        "fold pair"),
)


def by_id(claim_id: str) -> Claim:
    """The claim with this id (KeyError if there is none)."""
    for c in CLAIMS:
        if c.claim_id == claim_id:
            return c
    raise KeyError(claim_id)


def _check_unique() -> None:
    ids = [c.claim_id for c in CLAIMS]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise ValueError(f"duplicate claim ids: {dup}")


_check_unique()

__all__ = ["CLAIMS", "UNCLAIMED", "TYPOS", "FIGURE_PARAMETERS", "by_id"]
