"""The replication ledger: one verdict per claim of the paper and per model, by rules in code.

A claim of :mod:`replicate.claims_catalog` is judged twice, for the ``published`` model (from the
figure outputs under ``--out``, which run it by default) and for the ``variational`` one (from
``data/models.*`` and from targeted computations made here: fold curves, a lambda0 grid, a few
traced curves, the domain-size study). Three layers:

* **rules** (:func:`bracket`, :func:`number`, :func:`trend`, :func:`fold`, :func:`continuous`,
  :func:`collapse`, :func:`checks`): one per kind of check, each turning extracted values into a
  verdict (:data:`VERDICTS`) and a one-line account. Several items (curves, lines, panels) are
  aggregated by one rule, :func:`share`: every item agrees -> ``reproduced``, at least half ->
  ``partly``, fewer -> ``contradicted`` (a trend that runs the other way on every curve agrees
  on none). A value that cannot be read is ``not_testable`` with the reason.
* **accessors** (:class:`Reader` and the small functions after it): every figure output is read
  through one named function, so that a renamed key or column is a one-line fix; each read
  records its evidence (``data/<file>.json: a/b[field=value]/c`` or ``data/<file>.csv: col, col
  (rows: ...)``), which :func:`evidence_exists` checks.
* **readings** (:data:`READINGS`): per claim, a function that extracts the values for one model
  and calls one rule. No judgement lives there.

Provisional rules (outputs still changing) are marked ``PROVISIONAL`` in a comment.
"""

from __future__ import annotations

import json
import math
import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from . import membrane
from .claims_catalog import CLAIMS, Claim, by_id
from .commands.stress import INDEPENDENCE_STATES
from .continuation import SweepPoint
from .figures import fig5, fig6, figs1
from .figures.common import behaviour, jump_states, meridian, nearest
from .figures.shapes import SHAPE_PANELS
from .foldcurve import FoldCurve, find_cusp, fold_curve
from .membrane import equilibrium
from .model import LAM, ModelVariant, ParameterError, Params, R, coat_profiles
from .output import OutputError
from .parameters import columns
from .pipeline import FigureData, FigureSpec, RunConfig, load, run_figure
from .registry import specs
from .solver import Guess, Solution, SolveError, solve

if TYPE_CHECKING:
    from .continuation import CurveAnalysis
    from .solver import SolverSettings

REPRODUCED, PARTLY, CONTRADICTED, NOT_TESTABLE = (
    "reproduced", "partly", "contradicted", "not_testable")
VERDICTS: tuple[str, ...] = (REPRODUCED, PARTLY, CONTRADICTED, NOT_TESTABLE)
MODELS: tuple[ModelVariant, ...] = ("published", "variational")

#: The ledger's columns (data/claims.csv), in order.
COLUMNS = ("claim_id", "figure", "kind", "claim", "quantity", "paper_value", "published_value",
           "variational_value", "verdict_published", "verdict_variational", "evidence", "note")

#: A meridian overhangs (the paper's tube criterion: some r at several z) when r falls back
#: by more than this below its running maximum along the arclength (nm). Domes: 0; tubes of
#: Figs 3/4: 2.5-5 nm (their neck).
OVERHANG_TOL_NM = 0.01
#: Steps of a trend smaller than this fraction of max |y| count as flat (solver noise).
TREND_NOISE = 1e-3
#: The thresholds the rules are given, with why (the sidecar lists them).
THRESHOLDS: dict[str, tuple[float, str]] = {
    "radius_theory": (0.10, "|R/R_theory - 1| <= 10 %: the paper's 'close to' has no number"),
    "radius_constant": (0.01, "within-curve std of R/R_theory - 1 <= 0.01: constant along a "
                              "tube curve (what cap and edge effects would give)"),
    "radius_fall": (0.5, "a tube's radius must fall by at least half the fall of "
                         "sqrt(kappa / 2 lambda_eff) over the same lambda0 span"),
    "collapse_curves": (0.10, "l at equal x differs by <= 10 % (max/min - 1) across curves"),
    "collapse_exact": (1e-3, "the transition's lambda-tilde differs by <= 1e-3 between the "
                             "curves (an exact scaling; steepest points are good to ~1e-3)"),
    "collapse_transition": (0.05, "the transitions' x spread (max - min) / mean <= 5 %"),
    "first_variation": (1e-3, "relative first variation <= 1e-3 (10x the default solver "
                              "tolerance): an equilibrium of the energy"),
    "domain_size": (0.01, "tube length changes by <= 1 % per doubling of the domain"),
    "energy_jump": (10.0, "|dE| at the length jump >= 10x the median |dE| between neighbours"),
    "profile": (1e-3, "coat profile within 1e-3 of the stated value (relative to D0)"),
    "observable_barrier_kBT": (10.0, "a metastable shape outlives thermal fluctuations on "
                                     "experimental times only behind a barrier of >= ~10 kBT "
                                     "(Kramers: escape rate ~ exp(-barrier / kBT)); a rule of "
                                     "thumb, not the paper's"),
}
#: lambda0 (pN/nm) of the variational grid: Fig 3's 0.1 / 0.01 / 0.001 and, at kappa 42, the
#: lambda0 equivalent to Fig 4's kappa 21 / 42 / 168 at lambda0 0.01 (0.02 / 0.01 / 0.0025).
GRID_LAMBDA0 = (0.1, 0.04, 0.02, 0.01, 0.005, 0.0025, 0.001)
GRID_KAPPA = 42.0
#: kappa (pN nm) of Fig 7 (b, c) per issue 15 (the paper's four curves); fig7 has 21, 42, 84.
PAPER_FIG7_KAPPAS = (21.0, 42.0, 84.0, 168.0)
#: The claims whose verdicts most change the paper's conclusions, in order (README, sidecar).
HEADLINE = ("sig-energy-minimising-shapes", "title-snapthrough-governs", "fig6-lambda0-bracket",
            "theory-radius-vs-tension", "methods-domain-size")


#: Outputs that hold both models whatever model they were run with.
BOTH_MODELS = frozenset({"models"})


class Missing(LookupError):
    """A value a reading needs is not in the outputs: that reading is ``not_testable``, with
    this as the reason."""


# ================================================================ rules


@dataclass(frozen=True)
class Judgement:
    """A rule's verdict and its one-line account."""

    verdict: str
    why: str


def share(ok: int, n: int, what: str) -> Judgement:
    """``ok`` of ``n`` items agree: all -> reproduced, at least half -> partly, fewer ->
    contradicted; no item -> not_testable."""
    if n == 0:
        return Judgement(NOT_TESTABLE, f"no {what} to judge")
    verdict = REPRODUCED if ok == n else PARTLY if 2 * ok >= n else CONTRADICTED
    return Judgement(verdict, f"{ok} of {n} {what}")


def bracket(value: float, lo: float, hi: float) -> Judgement:
    """The value lies in [lo, hi] or not."""
    if lo <= value <= hi:
        return Judgement(REPRODUCED, f"{value:.4g} in [{lo:g}, {hi:g}]")
    off = value / hi if value > hi else lo / value
    return Judgement(CONTRADICTED, f"{value:.4g} outside [{lo:g}, {hi:g}] (x{off:.2f} off)")


def number(values: Sequence[float], target: float, tol: float, what: str) -> Judgement:
    """Each value equals ``target`` within ``tol``; aggregated by :func:`share`."""
    ok = sum(abs(v - target) <= tol for v in values)
    worst = max((abs(v - target) for v in values), default=math.nan)
    j = share(ok, len(values), f"{what} within {tol:g} of {target:g}")
    return Judgement(j.verdict, f"{j.why} (largest deviation {worst:.3g})")


@dataclass(frozen=True)
class Curve:
    """Y against X along one curve; ``min_change``: the relative change |y_end - y_start| /
    mean|y| the trend must reach (0: any change beyond noise)."""

    x: np.ndarray
    y: np.ndarray
    label: str = ""
    min_change: float = 0.0


def _monotone(c: Curve, sign: int) -> str:
    """``agrees`` (monotone in ``sign``, changing by at least min_change), ``weak`` (monotone
    but less), ``opposite`` (monotone the other way) or ``mixed``."""
    order = np.argsort(c.x)
    y = np.asarray(c.y, float)[order]
    if y.size < 2:
        return "mixed"
    noise = TREND_NOISE * float(np.max(np.abs(y)))
    dy = np.diff(y)
    change = float(y[-1] - y[0])
    rel = abs(change) / max(float(np.mean(np.abs(y))), 1e-300)
    if np.all(sign * dy >= -noise) and sign * change > noise:
        return "agrees" if rel >= c.min_change else "weak"
    if np.all(-sign * dy >= -noise) and -sign * change > noise:
        return "opposite"
    return "mixed"


def trend(curves: Sequence[Curve], direction: str) -> Judgement:
    """Y is monotone in X in ``direction`` (``increasing`` / ``decreasing``) along each curve;
    aggregated by :func:`share`."""
    sign = 1 if direction == "increasing" else -1
    kinds = [_monotone(c, sign) for c in curves]
    j = share(kinds.count("agrees"), len(kinds), f"curves {direction}")
    rest = {k: kinds.count(k) for k in ("weak", "opposite", "mixed") if kinds.count(k)}
    words = {"weak": "too weakly", "opposite": "the other way", "mixed": "not monotone"}
    tail = "; ".join(f"{n} {words[k]}" for k, n in rest.items())
    return Judgement(j.verdict, j.why + (f" ({tail})" if tail else ""))


def fold(has_fold: Sequence[bool], what: str) -> Judgement:
    """Each curve has a fold pair (a discontinuity of a natural sweep)."""
    return share(sum(map(bool, has_fold)), len(has_fold), f"{what} fold")


def continuous(has_fold: Sequence[bool], what: str) -> Judgement:
    """No curve folds (a smooth change, possibly steep)."""
    return share(sum(not f for f in has_fold), len(has_fold), f"{what} without a fold")


def collapse(spreads: Sequence[float], threshold: float, what: str) -> Judgement:
    """The spread across curves is at most ``threshold`` at each compared point."""
    ok = sum(s <= threshold for s in spreads)
    worst = max(spreads, default=math.nan)
    j = share(ok, len(spreads), f"{what} with spread <= {threshold:g}")
    return Judgement(j.verdict, f"{j.why} (largest {worst:.3g})")


def checks(named: Sequence[tuple[str, bool]]) -> Judgement:
    """The explicit conditions of a qualitative claim, each met or not."""
    failed = [name for name, ok in named if not ok]
    j = share(len(named) - len(failed), len(named), "conditions met")
    return Judgement(j.verdict, j.why + (f"; not: {', '.join(failed)}" if failed else ""))


# ================================================================ evidence paths

_SELECTOR = re.compile(r"^(?P<key>[^\[]*)(?:\[(?P<sel>[^\]]*)\])?$")


def resolve(record: Any, path: str) -> list[Any]:
    """The values at ``path`` in a JSON record: keys separated by ``/``; ``name[field=value]``
    keeps the elements of list ``name`` whose ``field`` equals ``value`` (as text or number),
    ``name[*]`` every element. Missing if nothing matches."""
    found = [record]
    for part in path.split("/"):
        m = _SELECTOR.match(part)
        key, sel = m["key"], m["sel"]
        nxt = []
        for item in found:
            if key:
                if not isinstance(item, dict) or key not in item:
                    continue
                item = item[key]
            if sel is None:
                nxt.append(item)
                continue
            if not isinstance(item, list):
                continue
            if sel == "*":
                nxt += item
                continue
            fld, _, want = sel.partition("=")
            nxt += [e for e in item if isinstance(e, dict) and fld in e and _same(e[fld], want)]
        found = nxt
        if not found:
            raise Missing(f"no {path!r}")
    return found


def _same(value: Any, text: str) -> bool:
    if str(value) == text:
        return True
    try:
        return math.isclose(float(value), float(text), rel_tol=1e-9)
    except (TypeError, ValueError):
        return False


def csv_evidence(path: str, columns: Sequence[str], rows: str = "") -> str:
    """``data/<file>.csv: col, col (rows: ...)``."""
    return f"{path}: {', '.join(columns)}" + (f" (rows: {rows})" if rows else "")


def evidence_exists(out: str | Path, entry: str) -> str:
    """'' if the evidence entry resolves under ``out`` (the file exists and so does the key
    path or every named column), else what is missing."""
    path, _, where = entry.partition(": ")
    file = Path(out) / path
    if not file.exists():
        return f"{path} does not exist"
    if path.endswith(".json"):
        try:
            resolve(json.loads(file.read_text()), where)
        except Missing as exc:
            return f"{path}: {exc}"
        return ""
    cols, _, rows = where.partition(" (rows: ")
    header = set(pd.read_csv(file, nrows=0).columns)
    named = [c.strip() for c in cols.split(",")]
    named += re.findall(r"(\w+) (?:==|!=|>=|<=|in) ", rows)
    missing = [c for c in named if c not in header]
    return f"{path}: no column {', '.join(missing)}" if missing else ""


# ================================================================ sources and accessors


def _spec(name: str) -> FigureSpec:
    """The figure spec named ``name``: its outputs are read as made with its default model."""
    return next(s for s in specs() if s.name == name)


@dataclass
class Sources:
    """The figure outputs under ``cfg.out`` (read, or recomputed into it when missing) and the
    targeted computations of one ledger run (memoised).

    Attributes:
        cfg: the claims run's configuration (``out``, ``quick``, solver settings).
        read: per figure output read, its settings (quick, tol, model) and the digests of
            its files (which numbers were read).
        recomputed: figure outputs that were missing and were computed into ``cfg.out``.
        computed: JSON summaries of the targeted computations (sidecar ``computed``).
        tables: tables of the targeted computations (``data/claims_<key>.csv``).
        seconds: wall time of each targeted computation.
    """

    cfg: RunConfig
    read: dict[str, dict] = field(default_factory=dict)
    recomputed: list[str] = field(default_factory=list)
    computed: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    _outputs: dict[str, Any] = field(default_factory=dict)
    _memo: dict[str, Any] = field(default_factory=dict)

    @property
    def settings(self) -> SolverSettings:
        return self.cfg.settings

    def output(self, name: str) -> FigureData:
        """The outputs of figure ``name`` (:class:`replicate.pipeline.FigureData`): read
        from ``cfg.out``; if missing, computed there first with the figure's default model
        (published, variational for the landscape), the run's quick flag and solver settings,
        and the figure's default options."""
        if name in self._outputs:
            return self._outputs[name]
        spec = _spec(name)
        try:
            data = load(spec, self.cfg.out)
        except OutputError:
            cfg = RunConfig(model=spec.default_model, quick=self.cfg.quick,
                            settings=self.settings,
                            progress=self.cfg.progress,
                            options={o.name: o.default for o in spec.options})
            run_figure(spec, cfg, self.cfg.out, command=f"replicate claims (missing {name})")
            data = load(spec, self.cfg.out)
            self.recomputed.append(name)
        conf = data.meta.get("config", {})
        self.read[name] = {"quick": conf.get("quick"), "tol": conf.get("solver", {}).get("tol"),
                           "model": conf.get("model"), "digests": data.meta.get("digests")}
        self._outputs[name] = data
        return data

    def memo(self, key: str, compute: Callable[[], Any]) -> Any:
        """``compute()`` once per run (timed into ``seconds``); a failed solve makes every
        reading that needs it :class:`Missing`, with the reason."""
        if key not in self._memo:
            t0 = time.perf_counter()
            try:
                self._memo[key] = compute()
            except (SolveError, ParameterError) as exc:
                self._memo[key] = Missing(f"computation {key!r} failed: "
                                          f"{getattr(exc, 'reason', exc)}")
            self.seconds[key] = time.perf_counter() - t0
        got = self._memo[key]
        if isinstance(got, Missing):
            raise got
        return got


@dataclass
class Reader:
    """Reads for one reading of one model, recording the evidence of every read."""

    src: Sources
    model: ModelVariant
    evidence: list[str] = field(default_factory=list)

    def _figure(self, name: str) -> FigureData:
        data = self.src.output(name)
        made = data.meta.get("config", {}).get("model")
        wanted = _spec(name).default_model  # landscape: variational; paper figures: published
        if made != wanted and name not in BOTH_MODELS:
            raise Missing(f"data/{name}.json holds the {made} model; these readings need "
                          f"the {wanted} outputs")
        return data

    def json(self, name: str, path: str, many: bool = False) -> Any:
        """The value (``many``: the list of values) at ``path`` in ``data/<name>.json``."""
        found = resolve(self._figure(name).meta, path)
        self._note(f"data/{name}.json: {path}")
        return found if many else found[0]

    def csv(self, name: str, key: str, columns: Sequence[str], rows: str = "") -> pd.DataFrame:
        """Table ``data/<name>[_<key>].csv`` (``columns`` must exist; ``rows`` says which rows
        the reading uses)."""
        data = self._figure(name)
        table = data.table if not key else data.extra.get(key)
        file = f"data/{name}{'_' + key if key else ''}.csv"
        if table is None:
            raise Missing(f"no {file}")
        missing = [c for c in columns if c not in table.columns]
        if missing:
            raise Missing(f"{file} has no column {', '.join(missing)}")
        self._note(csv_evidence(file, columns, rows))
        return table

    def computed(self, path: str) -> Any:
        """A value of this run's targeted computations (sidecar ``computed/<path>``)."""
        value = resolve(self.src.computed, path)[0]
        self._note(f"data/claims.json: computed/{path}")
        return value

    def table(self, key: str, columns: Sequence[str], rows: str = "") -> pd.DataFrame:
        """A table of this run's targeted computations, ``data/claims_<key>.csv``."""
        self._note(csv_evidence(f"data/claims_{key}.csv", columns, rows))
        return self.src.tables[key]

    def published(self) -> Reader:
        """A reader of the published outputs that records into this reading's evidence (for
        a variational reading that takes the published figure's grid or parameter set)."""
        return Reader(self.src, "published", self.evidence)

    def _note(self, entry: str) -> None:
        if entry not in self.evidence:
            self.evidence.append(entry)


def _flag(col: pd.Series) -> pd.Series:
    return col.astype(str).str.lower().eq("true")


def overhang(r_nm: np.ndarray) -> bool:
    """The paper's tube criterion on a meridian ordered from the pole: r falls back below its
    running maximum (some r is met at several heights)."""
    r = np.asarray(r_nm, float)
    return bool(np.max(np.maximum.accumulate(r) - r) > OVERHANG_TOL_NM)


def shape_summary(r: Reader, name: str, param: str) -> pd.DataFrame:
    """Summary of a shape figure (fig3, fig4): one converged row per (panel, value) with
    length, radius and ``overhang``. PROVISIONAL: the ``overhang`` column of the summary is
    planned (issue 15); until it exists it is derived here from the meridians of
    ``data/<name>.csv`` (:func:`overhang`)."""
    col = f"{param}"
    summ = r.csv(name, "summary", ["panel", col, "length_nm", "radius_nm", "converged"])
    summ = summ[_flag(summ["converged"])].copy()
    if "overhang" in summ.columns:
        summ["overhang"] = _flag(summ["overhang"])
        return summ
    shapes = r.csv(name, "", ["panel", col, "arclength_nm", "r_nm"])
    over = {k: overhang(g.sort_values("arclength_nm")["r_nm"].to_numpy())
            for k, g in shapes.groupby(["panel", col])}
    summ["overhang"] = [over.get((p, v), False) for p, v in zip(summ["panel"], summ[col],
                                                               strict=True)]
    return summ


def fig5_rows(r: Reader, panel: str, columns: Sequence[str]) -> pd.DataFrame:
    """Converged rows of panel ``panel`` of data/fig5.csv."""
    t = r.csv("fig5", "", ["panel", "converged", *columns], f"panel == '{panel}'")
    return t[(t["panel"] == panel) & _flag(t["converged"])]


def series_meta(r: Reader, name: str, panel: str, fixed: str) -> list[dict]:
    """The series records of fig6 / fig7 in ``panel`` with the value of the ``fixed``
    parameter of each (read from the CSV rows of that series)."""
    recs = r.json(name, f"series[panel={panel}]", many=True)
    t = r.csv(name, "", ["series", fixed], f"panel == '{panel}'")
    value = t[t["panel"] == panel].groupby("series")[fixed].first().to_dict()
    return [{**s, "fixed": float(value[s["series"]])} for s in recs]


def fig6_reading(r: Reader, which: str) -> dict:
    """The transition reading of fig6: ``lambda0`` (kappa 168) or ``kappa`` (lambda0 0.01)."""
    key = {"lambda0": "transition_lambda0_at_kappa_168",
           "kappa": "transition_kappa_at_lambda0_0.01"}[which]
    return r.json("fig6", key)


def models_reading(r: Reader, which: str) -> dict:
    """The transition reading of data/models.json for the reader's model."""
    key = {"lambda0": "transition_lambda0_at_kappa_168",
           "kappa": "transition_kappa_at_lambda0_0.01"}[which]
    return r.json("models", f"models/{r.model}/{key}")


def fig8_folds(r: Reader, plane: str) -> pd.DataFrame:
    """Per line of a Fig 8 plane its folds / steepest point (data/fig8_folds.csv).
    PROVISIONAL: the lead reworks Fig 8 (fold continuation; data/fig8_foldcurves.csv); the
    per-line folds stay in fig8_folds.csv."""
    t = r.csv("fig8", "folds", ["plane", "line", "kind"], f"plane == '{plane}'")
    return t[t["plane"] == plane]


def fig8_points(r: Reader, plane: str, columns: Sequence[str]) -> pd.DataFrame:
    """The converged grid points of a Fig 8 plane (data/fig8.csv)."""
    t = r.csv("fig8", "", ["plane", "line", *columns], f"plane == '{plane}'")
    return t[t["plane"] == plane]


def figs1_coat(r: Reader, coat: float | None) -> list[dict]:
    """The Fig S1 records of coat ``coat`` (nm^2), or of every coat but the first (None)."""
    if coat is not None:
        return r.json("figS1", f"coats[coat_area_nm2={coat:.1f}]", many=True)
    recs = r.json("figS1", "coats[*]", many=True)
    if len(recs) < 2:
        raise Missing("data/figS1.json has one coat area (--quick runs one)")
    return recs[1:]


# ================================================================ targeted computations


def protocol_state(an: CurveAnalysis, value: float, settings: SolverSettings) -> Solution:
    """The state a natural sweep from the dome side reaches at ``value`` on the traced curve
    ``an``: the stable segment nearest the dome end whose values cover ``value``, solved warm
    from its traced point nearest in value."""
    seg = np.asarray(an.segment)
    vals = np.array([p.value for p in an.branch.points])
    for s in sorted(set(seg.tolist())):
        on = seg == s
        if not an.stable[np.argmax(on)]:
            continue
        lo, hi = vals[on].min(), vals[on].max()
        if lo * (1 - 1e-9) <= value <= hi * (1 + 1e-9):
            return equilibrium(an.problem.at(value), nearest(an, value, int(s)), settings)
    raise SolveError(an.problem.at(value), "value outside the traced curve")


def variational_grid(src: Sources) -> pd.DataFrame:
    """The variational model on Fig 3's six panels (kappa 42): per (D0, coat) one traced
    lambda0 curve (0.001-0.1 pN/nm) and the protocol's state at each of :data:`GRID_LAMBDA0`,
    as rows of Fig 5's table (:func:`replicate.figures.fig5.table_row`) plus ``overhang``."""

    def compute() -> pd.DataFrame:
        rows, summary = [], {}
        for d0, coat in dict.fromkeys((d, c) for _, d, c in SHAPE_PANELS):
            base = Params(kappa=GRID_KAPPA, d0=d0, coat_area=coat, model="variational")
            an = membrane.curve(base, "lambda0", min(GRID_LAMBDA0), max(GRID_LAMBDA0),
                                src.settings)
            summary[f"d0={d0:g},coat={coat:g}"] = {
                "behaviour": behaviour(an), "folds": [f.value for f in an.folds]}
            for v in GRID_LAMBDA0:
                sol = protocol_state(an, v, src.settings)
                row = fig5.table_row("grid", "lambda0", SweepPoint(v, -1, sol),
                                     base.with_(lambda0=v))
                rows.append({**row, "overhang": overhang(meridian(sol)["r_nm"].to_numpy())})
        src.computed["variational_grid"] = summary
        table = pd.DataFrame(rows)
        src.tables["variational"] = table
        return table

    return src.memo("variational_grid", compute)


def fold_curves(src: Sources) -> dict[str, FoldCurve]:
    """The variational fold curves of the Fig 8 planes with D0 (lambda0 folds at kappa 42,
    coat 37,700; coat-area folds at kappa 42, lambda0 0.01; D0 0.01-0.02) and the published
    cusp of the lambda0 folds in D0 at kappa 168 (the headline parameters)."""

    def compute() -> dict[str, FoldCurve]:
        var = Params(kappa=42.0, lambda0=0.01, d0=0.015, coat_area=37700.0, model="variational")
        curves = {"lambda0_d0": fold_curve(var, "lambda0", "d0", (0.01, 0.02), src.settings),
                  "coat_area_d0": fold_curve(var, "coat_area", "d0", (0.01, 0.02),
                                             src.settings)}
        frames = [fc.table.assign(curve=name, model="variational") for name, fc in
                  curves.items()]
        src.tables["foldcurves"] = pd.concat(frames, ignore_index=True)
        src.computed["fold_curves"] = {name: {**fc.summary(), "model": "variational",
                                              "base": fc.base.as_dict()}
                                       for name, fc in curves.items()}
        pub = Params(kappa=168.0, d0=0.015, coat_area=37700.0, model="published")
        cusp = find_cusp(pub, "lambda0", "d0", (0.015, 0.017), src.settings)
        src.computed["cusp_published"] = {**cusp.summary(), "base": pub.as_dict()}
        return curves

    return src.memo("fold_curves", compute)


def crossings(table: pd.DataFrame, fold: str, x: str, x0: float, y: str) -> list[float]:
    """Where fold ``fold`` of a fold-curve table crosses ``x = x0``: ``y`` there, linearly
    interpolated between the two traced points around each crossing (empty if none)."""
    t = table[table["fold"] == fold]
    xs, ys = t[x].to_numpy(float), t[y].to_numpy(float)
    d = xs - x0
    d[np.abs(d) <= 1e-9 * abs(x0)] = 0.0  # a curve clipped at x0 ends exactly there
    out = []
    for i in range(len(xs) - 1):
        if d[i] * d[i + 1] <= 0 and xs[i] != xs[i + 1]:
            w = (x0 - xs[i]) / (xs[i + 1] - xs[i])
            out.append(float(ys[i] + w * (ys[i + 1] - ys[i])))
    return out


def kappa_curves(src: Sources) -> dict[str, Any]:
    """The variational model along Fig 6's curves: l(kappa) at Fig 6's lambda0 values (their
    behaviours) and the states either side of the transition of panel (d)."""

    def compute() -> dict[str, Any]:
        base = Params(coat_area=fig6.COAT, d0=fig6.D0, model="variational")
        lams = fig6.QUICK_LAMBDAS if src.cfg.quick else fig6.LAMBDAS
        out: dict[str, Any] = {"behaviour": {}, "shapes": {}}
        ans = {}
        for lam in lams:
            ans[lam] = membrane.curve(base.with_(lambda0=lam), "kappa", *fig6.KAPPA_RANGE,
                                      src.settings)
            out["behaviour"][f"lambda0={lam:g}"] = behaviour(ans[lam])
        # panel (d): either side of the kappa transition at lambda0 0.01; panel (a) (lambda0
        # at kappa 168) shows the same shapes, by the lambda-tilde scaling
        out["shapes"]["d"] = [{"role": role, "value": v, "length_nm": s.length_nm,
                               "overhang": overhang(meridian(s)["r_nm"].to_numpy())}
                              for role, v, s in jump_states(ans[fig6.SHAPE_LAMBDA],
                                                            src.settings)]
        src.computed["kappa_curves_variational"] = out
        return out

    return src.memo("kappa_curves", compute)


def figs1_variational(src: Sources) -> dict[str, Any]:
    """The variational lambda0 curves of Fig S1 (kappa 168, D0 0.017) at its coat areas."""

    def compute() -> dict[str, Any]:
        out = {}
        for coat in figs1.COATS:
            base = Params(kappa=figs1.KAPPA, d0=figs1.D0, coat_area=coat, model="variational")
            an = membrane.curve(base, "lambda0", *figs1.LAMBDA_RANGE, src.settings)
            out[f"{coat:.1f}"] = {"coat_area_nm2": coat, "fold_pair":
                                  list(an.bistable) if an.bistable else None,
                                  "folds": [{"value": f.value, "length_nm": f.height}
                                            for f in an.folds]}
        src.computed["figS1_variational"] = out
        return out

    return src.memo("figs1_variational", compute)


def larger_domain_guess(sol: Solution, domain_area: float) -> Guess:
    """``sol`` as a warm start on a larger domain (nm^2): its state on its own mesh, then the
    flat membrane from its edge out to the new one (r^2 grows by 2 da, the rest 0, the
    tension of its edge)."""
    new = sol.params.with_(domain_area=domain_area)
    a_old, a_new = sol.params.dimensionless().a_total, new.dimensionless().a_total
    a = np.linspace(a_old, a_new, 60)[1:]
    y = np.zeros((sol.y.shape[0], a.size))
    y[R] = np.sqrt(sol.y[R, -1] ** 2 + 2.0 * (a - a_old))
    y[LAM] = sol.y[LAM, -1]
    return Guess(new, np.concatenate([sol.a, a]), np.concatenate([sol.y, y], axis=1))


def domain_study(src: Sources) -> pd.DataFrame:
    """Tube length against the domain size for both models: the states of the stress
    command's independence check (:data:`replicate.commands.stress.INDEPENDENCE_STATES`: a dome,
    a tube, a stiff low-tension tube) at their domain (1e6 nm^2) and twice it. Published: a
    cold solve; variational: warm from the published state (these states are unique, far from
    either model's folds); the doubled domain warm from the state on the smaller one
    (:func:`larger_domain_guess`)."""
    def compute() -> pd.DataFrame:
        rows = []
        for name, p in INDEPENDENCE_STATES.items():
            pub = equilibrium(p.with_(model="published"), settings=src.settings)
            for model in MODELS:
                q = p.with_(model=model)
                ref = pub if model == "published" else solve(q, pub, src.settings)
                big = solve(q.with_(domain_area=2 * q.domain_area),
                            larger_domain_guess(ref, 2 * q.domain_area), src.settings)
                rows.append({"model": model, "state": name, **columns(q),
                             "domain_area_nm2": q.domain_area, "length_nm": ref.length_nm,
                             "length_2x_domain_nm": big.length_nm,
                             "relchange_length_per_doubling": big.length_nm / ref.length_nm - 1})
        src.tables["domain"] = pd.DataFrame(rows)
        return src.tables["domain"]

    return src.memo("domain", compute)


# ================================================================ readings


@dataclass(frozen=True)
class Reading:
    """One model's reading of a claim: the value (short text, units), the verdict and its
    account, and the evidence it was read from."""

    value: str
    verdict: str
    why: str
    evidence: tuple[str, ...] = ()


ReadingFn = Callable[[Reader], tuple[str, Judgement]]
READINGS: dict[str, ReadingFn] = {}


def reading(*claim_ids: str) -> Callable[[ReadingFn], ReadingFn]:
    """Register the reading function of one or more claims."""

    def register(fn: ReadingFn) -> ReadingFn:
        for cid in claim_ids:
            READINGS[cid] = fn
        return fn

    return register


def judge(claim: Claim, src: Sources, model: ModelVariant) -> Reading:
    """The reading of ``claim`` for ``model`` (``not_testable`` with the reason when a value is
    missing or the catalogue says the claim cannot be judged)."""
    if claim.kind == "not_testable":
        return Reading("-", NOT_TESTABLE, claim.note)
    fn = READINGS.get(claim.claim_id)
    if fn is None:
        return Reading("-", NOT_TESTABLE, "no reading defined")
    r = Reader(src, model)
    try:
        value, j = fn(r)
    except Missing as exc:
        return Reading("-", NOT_TESTABLE, str(exc), tuple(r.evidence))
    return Reading(value, j.verdict, j.why, tuple(r.evidence))


def _g(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}"


def _pub(r: Reader) -> bool:
    return r.model == "published"


# ---------------------------------------------------------------- Fig 2


def coat_profile_at_zones(p: Params) -> dict[str, list[float]]:
    """C0 and D0 (1/nm) of the coat input at the middle of the cap, of the rest of the coat and
    of the bare membrane (model.coat_profiles, the same for either model)."""
    d = p.dimensionless()
    a = np.array([0.5 * d.a_cap, 0.5 * (d.a_cap + d.a_coat), 0.5 * (d.a_coat + d.a_total)])
    c0, d0, _, _ = coat_profiles(a, d)
    return {z: [float(c0[i] / p.r0), float(d0[i] / p.r0)] for i, z in
            enumerate(("cap", "coat", "bare"))}


def _profile_checks(values: dict[str, Sequence[float]], d0: float) -> Judgement:
    want = {"cap": (2 * d0, 0.0), "coat": (d0, d0), "bare": (0.0, 0.0)}
    tol = THRESHOLDS["profile"][0] * d0
    return checks([(f"{z} C0, D0 = {w[0]:g}, {w[1]:g}",
                    abs(values[z][0] - w[0]) <= tol and abs(values[z][1] - w[1]) <= tol)
                   for z, w in want.items()])


@reading("fig2-coat-profile")
def _fig2_profile(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        d0 = r.json("fig2", "parameters/d0")
        cap = r.json("fig2", "cap_area_nm2")
        coat = r.json("fig2", "parameters/coat_area")
        domain = r.json("fig2", "parameters/domain_area")
        t = r.csv("fig2", "", ["state", "area_nm2", "C0_per_nm", "D0_per_nm"],
                  "state == 'solved'")
        t = t[t["state"] == "solved"]
        values = {}
        for z, a in (("cap", cap / 2), ("coat", (cap + coat) / 2), ("bare", (coat + domain) / 2)):
            row = t.iloc[int(np.argmin(np.abs(t["area_nm2"].to_numpy() - a)))]
            values[z] = [float(row["C0_per_nm"]), float(row["D0_per_nm"])]
    else:
        p = Params(model="variational")
        r.src.computed.setdefault("coat_profile_variational", coat_profile_at_zones(p))
        values, d0 = r.computed("coat_profile_variational"), p.d0
    text = "; ".join(f"{z} {v[0]:.4g}, {v[1]:.4g}" for z, v in values.items())
    return f"C0, D0 (1/nm): {text}", _profile_checks(values, d0)


# ---------------------------------------------------------------- Figs 3 and 4


def _shape_states(r: Reader, name: str, param: str) -> pd.DataFrame:
    """Per panel and value of ``param`` (fig3: lambda0, fig4: kappa): length, radius, overhang,
    D0, coat; the published figure's states or the variational grid's (Fig 4's kappa mapped
    onto lambda0 at kappa 42 by the lambda-tilde scaling)."""
    col = {"lambda0": "lambda0_pN_per_nm", "kappa": "kappa_pN_nm"}[param]
    if _pub(r):
        return shape_summary(r, name, col)

    grid = variational_grid(r.src)
    r.table("variational", ["d0_per_nm", "coat_area_nm2", "lambda0_pN_per_nm", "length_nm",
                            "radius_nm", "overhang"])
    values = _figure_values(r, name, col)
    rows = []
    for panel, d0, coat in SHAPE_PANELS:
        for v in values:
            lam = v if param == "lambda0" else 0.01 * GRID_KAPPA / v
            hit = grid[np.isclose(grid["d0_per_nm"], d0) & np.isclose(grid["coat_area_nm2"], coat)
                       & np.isclose(grid["lambda0_pN_per_nm"], lam)]
            if hit.empty:
                raise Missing(f"the variational grid has no state at {col} = {v:g}")
            rows.append({**hit.iloc[0].to_dict(), "panel": panel, col: v})
    return pd.DataFrame(rows)


def _figure_values(r: Reader, name: str, col: str) -> list[float]:
    """The values of the swept parameter the published figure shows (its summary)."""
    summ = r.csv(name, "summary", ["panel", col])
    return sorted(float(v) for v in summ[col].unique())


def _per_panel_curves(t: pd.DataFrame, x: str, panels: str, by: str) -> list[Curve]:
    sub = t[t["panel"].isin(list(panels))]
    return [Curve(g[x].to_numpy(float), g["length_nm"].to_numpy(float), f"{by} {k}")
            for k, g in sub.groupby(by)]


def _length_trend(name: str, param: str, direction: str) -> ReadingFn:
    col = {"lambda0": "lambda0_pN_per_nm", "kappa": "kappa_pN_nm"}[param]

    def fn(r: Reader) -> tuple[str, Judgement]:
        t = _shape_states(r, name, param)
        curves = _per_panel_curves(t, col, "abcdef", "panel")
        ex = t[t["panel"] == "b"].sort_values(col)
        text = ", ".join(f"{_g(v, 3)}: {length:.0f} nm"
                         for v, length in zip(ex[col], ex["length_nm"], strict=True))
        return f"panel b: {text}", trend(curves, direction)

    return fn


READINGS["fig3-length-vs-tension"] = _length_trend("fig3", "lambda0", "decreasing")
READINGS["fig4-length-vs-kappa"] = _length_trend("fig4", "kappa", "increasing")


def _dome_to_tube(name: str, param: str) -> ReadingFn:
    col = {"lambda0": "lambda0_pN_per_nm", "kappa": "kappa_pN_nm"}[param]
    # fig3: dome at high tension, tube at low; fig4: dome at low rigidity, tube at high
    dome_high = param == "lambda0"

    def fn(r: Reader) -> tuple[str, Judgement]:
        t = _shape_states(r, name, param)
        named, tubes = [], []
        for panel, g in t.groupby("panel"):
            g = g.sort_values(col)
            dome, tube = (g.iloc[-1], g.iloc[0]) if dome_high else (g.iloc[0], g.iloc[-1])
            named.append((f"({panel}) dome at {_g(dome[col], 3)}", not bool(dome["overhang"])))
            named.append((f"({panel}) tube at {_g(tube[col], 3)}", bool(tube["overhang"])))
            tubes.append(f"{panel}{'+' if tube['overhang'] else '-'}")
        return f"overhang at the tube end: {' '.join(tubes)}", checks(named)

    return fn


READINGS["fig3-dome-to-tube-tension"] = _dome_to_tube("fig3", "lambda0")
READINGS["fig4-dome-to-tube-rigidity"] = _dome_to_tube("fig4", "kappa")


def _shape_param_trend(x: str, panels: str) -> ReadingFn:
    """Length against D0 (panels a-c) or coat area (d-f) at each lambda0 of Fig 3."""

    def fn(r: Reader) -> tuple[str, Judgement]:
        t = _shape_states(r, "fig3", "lambda0")
        curves = _per_panel_curves(t, x, panels, "lambda0_pN_per_nm")
        ex = t[t["panel"].isin(list(panels)) & np.isclose(t["lambda0_pN_per_nm"], 0.01)]
        ex = ex.sort_values(x)
        text = ", ".join(f"{length:.0f}" for length in ex["length_nm"])
        return f"l at lambda0 0.01: {text} nm", trend(curves, "increasing")

    return fn


READINGS["fig3-length-vs-d0"] = _shape_param_trend("d0_per_nm", "abc")
READINGS["fig3-length-vs-coat"] = _shape_param_trend("coat_area_nm2", "def")


@reading("sig-force-free-tubes")
def _force_free(r: Reader) -> tuple[str, Judgement]:
    t = _shape_states(r, "fig3", "lambda0")
    n = int(t["overhang"].sum())
    return f"{n} of {len(t)} Fig 3 states overhang", checks(
        [("a state with L(0) = 0 (every solve) overhangs", n > 0)])


# ---------------------------------------------------------------- Fig 5 and the radius


def _tubes(r: Reader, columns: Sequence[str]) -> pd.DataFrame:
    """Long tubes (l >= 6 R, Fig 5's criterion): published Fig 5 (a); variational: the grid's
    tubes at coat 37,700 nm^2 (kappa 42; kappa 168 is the same by the lambda-tilde scaling)."""
    if _pub(r):
        return fig5_rows(r, "a", columns)
    grid = variational_grid(r.src)
    r.table("variational", ["tube", "coat_area_nm2", *columns], "tube == True")
    return grid[_flag(grid["tube"]) & np.isclose(grid["coat_area_nm2"], 37700.0)]


@reading("fig5a-radius-theory")
def _radius_theory(r: Reader) -> tuple[str, Judgement]:
    t = _tubes(r, ["R_rel_dev_boundary"])
    dev = t["R_rel_dev_boundary"].to_numpy(float)
    if dev.size == 0:
        raise Missing("no long tubes")
    tol = THRESHOLDS["radius_theory"][0]
    return (f"R/R_theory - 1: {dev.min():+.1%} ... {dev.max():+.1%} ({dev.size} tubes)",
            number(list(dev), 0.0, tol, "tubes"))


@reading("fig5a-radius-deviation-cause")
def _radius_cause(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        std = {k: r.json("fig5", f"radius_deviation/{k}/within_curve_std")
               for k in ("boundary", "tube")}
    else:

        stats = fig5.deviation_stats(_tubes(r, ["R_rel_dev_boundary", "R_rel_dev_tube",
                                            "kappa_pN_nm", "d0_per_nm"]))
        std = {k: stats[k].get("within_curve_std") for k in ("boundary", "tube")}
    if any(v is None for v in std.values()):
        raise Missing("fewer than two tubes per curve")
    thr = THRESHOLDS["radius_constant"][0]
    return (f"within-curve std: {std['boundary']:.3g} (lambda_eff from lambda0), "
            f"{std['tube']:.3g} (from the tension in the tube)",
            checks([("deviation from lambda0's lambda_eff constant along each curve",
                     std["boundary"] <= thr),
                    ("deviation with the tube's tension constant", std["tube"] <= thr)]))


@reading("theory-radius-vs-tension")
def _radius_vs_tension(r: Reader) -> tuple[str, Judgement]:
    t = _tubes(r, ["radius_nm", "lambda0_pN_per_nm", "R_theory_boundary_nm", "kappa_pN_nm",
                   "d0_per_nm"])
    curves, spans = [], []
    fall = THRESHOLDS["radius_fall"][0]
    for (k, d), g in t.groupby(["kappa_pN_nm", "d0_per_nm"]):
        if len(g) < 2:
            continue
        g = g.sort_values("lambda0_pN_per_nm")
        th = g["R_theory_boundary_nm"].to_numpy(float)
        want = abs(th[-1] - th[0]) / float(np.mean(np.abs(g["radius_nm"])))
        curves.append(Curve(g["lambda0_pN_per_nm"].to_numpy(float),
                            g["radius_nm"].to_numpy(float), f"kappa {k:g}, D0 {d:g}",
                            fall * want))
        rad = g["radius_nm"].to_numpy(float)
        spans.append(f"D0 {d:g}: R {rad.max():.1f}->{rad.min():.1f} nm vs theory "
                     f"{th[0]:.1f}->{th[-1]:.1f}")
    return "; ".join(spans[:2]), trend(curves, "decreasing")


@reading("theory-radius-vs-d0")
def _radius_vs_d0(r: Reader) -> tuple[str, Judgement]:
    t = _tubes(r, ["radius_nm", "lambda0_pN_per_nm", "kappa_pN_nm", "d0_per_nm"])
    curves = [Curve(g["d0_per_nm"].to_numpy(float), g["radius_nm"].to_numpy(float),
                    f"kappa {k:g}, lambda0 {lam:g}")
              for (k, lam), g in t.groupby(["kappa_pN_nm", "lambda0_pN_per_nm"]) if len(g) > 1]
    mean = t.groupby("d0_per_nm")["radius_nm"].mean()
    if mean.empty:
        raise Missing("no long tubes")
    return (f"mean R {mean.iloc[0]:.1f} nm (D0 {mean.index[0]:g}) -> {mean.iloc[-1]:.1f} nm "
            f"(D0 {mean.index[-1]:g})", trend(curves, "decreasing"))


@reading("abs-radius-effective-tension")
def _radius_lambda_eff(r: Reader) -> tuple[str, Judgement]:
    parts = []
    for cid, what in (("theory-radius-vs-d0", "R falls with D0"),
                      ("theory-radius-vs-tension", "R falls with lambda0 as lambda_eff says")):
        _, j = READINGS[cid](r)
        parts.append((what, j.verdict == REPRODUCED))
    return "from theory-radius-vs-d0 and -vs-tension", checks(parts)


def spread_at_common_x(curves: Sequence[Curve], n: int = 8) -> list[float]:
    """max/min - 1 of y across the curves at ``n`` log-spaced x in their common range (each
    curve interpolated in log x - log y)."""
    lo = max(float(np.min(c.x)) for c in curves)
    hi = min(float(np.max(c.x)) for c in curves)
    if not lo < hi:
        return []
    xs = np.geomspace(lo, hi, n)
    ys = []
    for c in curves:
        o = np.argsort(c.x)
        ys.append(np.exp(np.interp(np.log(xs), np.log(np.asarray(c.x)[o]),
                                   np.log(np.asarray(c.y)[o]))))
    ys = np.array(ys)
    return list(ys.max(axis=0) / ys.min(axis=0) - 1)


@reading("fig5b-collapse-tension")
def _collapse_tension(r: Reader) -> tuple[str, Judgement]:
    cols = ["lambda0_over_kappa_d0sq", "length_nm", "kappa_pN_nm", "d0_per_nm"]
    if _pub(r):
        t = fig5_rows(r, "b", cols)
    else:
        grid = variational_grid(r.src)
        r.table("variational", [*cols, "coat_area_nm2"], "coat_area_nm2 == 37700")
        t = grid[np.isclose(grid["coat_area_nm2"], 37700.0)]
    curves = [Curve(g[cols[0]].to_numpy(float), g["length_nm"].to_numpy(float))
              for _, g in t.groupby(["kappa_pN_nm", "d0_per_nm"])]
    s = spread_at_common_x(curves)
    return (f"{len(curves)} curves, l spread {min(s, default=0):.0%} ... {max(s, default=0):.0%}",
            collapse(s, THRESHOLDS["collapse_curves"][0], "x points"))


@reading("fig5b-collapse-kappa")
def _collapse_kappa(r: Reader) -> tuple[str, Judgement]:
    lt = [float(models_reading(r, w)["lambda_tilde"]) for w in ("lambda0", "kappa")]
    spread = abs(lt[0] - lt[1]) / float(np.mean(lt))
    return (f"transition lambda-tilde {lt[0]:.6g} (l(lambda0), kappa 168) vs {lt[1]:.6g} "
            f"(l(kappa), lambda0 0.01)", collapse([spread], THRESHOLDS["collapse_exact"][0],
                                                  "curve pairs"))


@reading("fig5c-collapse-coat")
def _collapse_coat(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        xs = [float(x) for x in r.json("fig5", "regime_change_c/per_curve[*]/x_mid", many=True)]
    else:
        coats = _fig5c_coats(r)
        fc = fold_curves(r.src)["coat_area_d0"]
        r.table("foldcurves", ["curve", "fold", "coat_area_nm2", "d0_per_nm"],
                "curve == 'coat_area_d0'")
        xs = []
        for coat in coats:
            d = crossings(fc.table, "lower", "coat_area_nm2", coat, "d0_per_nm")
            if d:
                xs.append(math.sqrt(coat) * d[0])
    if len(xs) < 2:
        raise Missing("fewer than two transitions")
    spread = (max(xs) - min(xs)) / float(np.mean(xs))
    return (f"transition x = sqrt(a_coat) D0: {min(xs):.2f} ... {max(xs):.2f}",
            collapse([spread], THRESHOLDS["collapse_transition"][0], "coat sets"))


def _fig5c_coats(r: Reader) -> list[float]:
    """The coat areas of Fig 5 (c) (its sidecar)."""
    return [float(c) for c in r.json("fig5", "sweeps/c/coat_area_nm2")]


@reading("fig5-regime-change-length")
def _regime_length(r: Reader) -> tuple[str, Judgement]:
    lo, hi = by_id_value("fig5-regime-change-length")
    if _pub(r):
        value = float(r.json("fig5", "regime_change_c/l_mid_mean_nm"))
        text = f"{value:.0f} nm (mean of the steepest rises of l(D0))"
    else:
        fc = fold_curves(r.src)["coat_area_d0"]
        r.table("foldcurves", ["curve", "fold", "coat_area_nm2", "length_nm"],
                "curve == 'coat_area_d0'")
        mids = []
        for coat in _fig5c_coats(r):
            ls = [crossings(fc.table, f, "coat_area_nm2", coat, "length_nm") for f in
                  ("lower", "upper")]
            if all(ls):
                mids.append(0.5 * (ls[0][0] + ls[1][0]))
        if not mids:
            raise Missing("no variational D0 folds at Fig 5 (c)'s coats")
        value = float(np.mean(mids))
        text = f"{value:.0f} nm (mean of the D0 fold pairs' mid lengths)"
    return text, bracket(value, lo, hi)


def by_id_value(claim_id: str) -> Any:
    """The paper value of a catalogue claim."""
    return by_id(claim_id).paper_value


# ---------------------------------------------------------------- Fig 6


def _transition(r: Reader, which: str) -> dict:
    """The reading of the lambda0 (kappa 168) or kappa (lambda0 0.01) transition: published
    from fig6, variational from models (the same curves)."""
    if _pub(r):
        rec = fig6_reading(r, which)
        return {**rec["transition"], "behaviour": rec["behaviour"]}
    return models_reading(r, which)


def _transition_text(t: dict, unit: str) -> str:
    kind = "fold" if t["kind"] == "fold" else "steepest, no fold"
    return f"{t['value']:.5g} {unit} ({kind})"


def _bracket_reading(which: str, claim_id: str, unit: str) -> ReadingFn:
    def fn(r: Reader) -> tuple[str, Judgement]:
        t = _transition(r, which)
        lo, hi = by_id_value(claim_id)
        return _transition_text(t, unit), bracket(float(t["value"]), lo, hi)

    return fn


def _snap_reading(which: str, unit: str) -> ReadingFn:
    def fn(r: Reader) -> tuple[str, Judgement]:
        t = _transition(r, which)
        return (f"{t['behaviour']} at {t['value']:.5g} {unit}",
                fold([t["behaviour"] == "snapthrough"], "curves"))

    return fn


READINGS["fig6-lambda0-bracket"] = _bracket_reading("lambda0", "fig6-lambda0-bracket", "pN/nm")
READINGS["fig6-kappa-bracket"] = _bracket_reading("kappa", "fig6-kappa-bracket", "pN nm")
READINGS["fig6-lambda0-snapthrough"] = _snap_reading("lambda0", "pN/nm")
READINGS["fig6-kappa-snapthrough"] = _snap_reading("kappa", "pN nm")


@reading("title-snapthrough-governs")
def _title(r: Reader) -> tuple[str, Judgement]:
    text, j = _snap_reading("lambda0", "pN/nm")(r)
    if _pub(r):  # where the published model starts to fold: the cusp of the lambda0 folds
        fold_curves(r.src)
        cusp = r.computed("cusp_published/cusps")
        if cusp:
            text += f"; lambda0 folds only for D0 > the cusp {cusp[0]['d0_per_nm']:.6g} 1/nm"
    return text, j


@reading("fig6-transition-tension-vs-kappa")
def _transition_vs_kappa(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        recs = [s for s in series_meta(r, "fig6", "bc", "kappa_pN_nm") if s["transition"]]
        pts = sorted((s["fixed"], float(s["transition"]["value"])) for s in recs)
    else:  # exact by the lambda-tilde scaling: lambda0_t = lambda-tilde_t kappa / R0^2
        lt = float(models_reading(r, "lambda0")["lambda_tilde"])
        kappas = sorted(s["fixed"] for s in series_meta(r.published(), "fig6",
                                                        "bc", "kappa_pN_nm"))
        r0 = Params().r0
        pts = [(k, lt * k / r0**2) for k in kappas]
    x, y = (np.array(v) for v in zip(*pts, strict=True))
    text = ", ".join(f"{v:.4g}" for v in y) + " pN/nm at kappa " + ", ".join(f"{k:g}" for k in x)
    return text, trend([Curve(x, y)], "increasing")


def _kappa_behaviours(r: Reader) -> list[tuple[float, str]]:
    """(lambda0, behaviour of l(kappa)) of Fig 6 (e), in increasing lambda0."""
    if _pub(r):
        return sorted((s["fixed"], s["behaviour"])
                      for s in series_meta(r, "fig6", "ef", "lambda0_pN_per_nm"))
    kappa_curves(r.src)
    rec = r.computed("kappa_curves_variational/behaviour")
    return sorted((float(k.split("=")[1]), v) for k, v in rec.items())


@reading("fig6-kappa-three-behaviours")
def _three_behaviours(r: Reader) -> tuple[str, Judgement]:
    b = _kappa_behaviours(r)
    if len(b) < 3:
        raise Missing("fewer than three lambda0 curves")
    text = "; ".join(f"{lam:g}: {v}" for lam, v in b)
    return text, checks([(f"tubes throughout at lambda0 {b[0][0]:g}", b[0][1] ==
                          "tubes throughout"),
                         (f"domes throughout at lambda0 {b[-1][0]:g}", b[-1][1] ==
                          "domes throughout"),
                         ("a snapthrough in between", any(v == "snapthrough" for _, v in b[1:-1]))])


@reading("fig6-shapes-before-after")
def _shapes_before_after(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):  # PROVISIONAL: overhang from the meridians until the shapes table has it
        t = r.csv("fig6", "shapes", ["panel", "role", "arclength_nm", "r_nm"])
        states = {(p, role): overhang(g.sort_values("arclength_nm")["r_nm"].to_numpy())
                  for (p, role), g in t.groupby(["panel", "role"])}
    else:
        kappa_curves(r.src)
        rec = r.computed("kappa_curves_variational/shapes")
        states = {(p, s["role"]): bool(s["overhang"]) for p, ss in rec.items() for s in ss}
    named = []
    for panel in sorted({p for p, _ in states}):
        named.append((f"({panel}) no overhang before", not states.get((panel, "before"), True)))
        named.append((f"({panel}) overhang after", states.get((panel, "after"), False)))
    text = ", ".join(f"({p}) {role}: {'tube' if o else 'dome'}" for (p, role), o in
                     sorted(states.items()))
    return text, checks(named)


# ---------------------------------------------------------------- Fig 7 and the D0 folds


def _var_d0_folds(r: Reader, kappa: float) -> list[float]:
    """The variational D0 folds (1/nm) at kappa, lambda0 0.01, coat 37,700: on the lambda0-D0
    fold curve at kappa 42 where lambda0 = 0.01 * 42 / kappa (the same lambda-tilde),
    interpolated; dome-side (lower) fold first."""
    fc = fold_curves(r.src)["lambda0_d0"]
    r.table("foldcurves", ["curve", "fold", "lambda0_pN_per_nm", "d0_per_nm"],
            "curve == 'lambda0_d0'")
    lam = 0.01 * 42.0 / kappa
    return [d for f in ("lower", "upper")
            for d in crossings(fc.table, f, "lambda0_pN_per_nm", lam, "d0_per_nm")[:1]]


def _var_coat_folds(r: Reader, d0: float) -> list[float]:
    """The variational coat-area folds (nm^2) at D0 (kappa 42, lambda0 0.01), interpolated on
    the coat-D0 fold curve; dome-side fold first; empty if none in Fig 8's coat range."""
    fc = fold_curves(r.src)["coat_area_d0"]
    r.table("foldcurves", ["curve", "fold", "coat_area_nm2", "d0_per_nm"],
            "curve == 'coat_area_d0'")
    return [c for f in ("lower", "upper")
            for c in crossings(fc.table, f, "d0_per_nm", d0, "coat_area_nm2")[:1]]


def _d0_series(r: Reader) -> list[tuple[float, bool, float | None]]:
    """(kappa, folds?, transition D0) of the curves l(D0) of Fig 7 (b, c). PROVISIONAL: fig7
    will have the paper's four kappa (21, 42, 84, 168); the published side reads whatever
    fig7 has, the variational side uses :data:`PAPER_FIG7_KAPPAS`."""
    if _pub(r):
        return sorted((s["fixed"], s["behaviour"] == "snapthrough",
                       s["transition"]["value"] if s["transition"] else None)
                      for s in series_meta(r, "fig7", "bc", "kappa_pN_nm"))
    out = []
    for k in PAPER_FIG7_KAPPAS:
        d = _var_d0_folds(r, k)
        out.append((k, len(d) == 2, d[0] if d else None))
    return out


@reading("fig7-d0-snapthrough")
def _d0_snap(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        rec = r.json("fig7", "transition_d0_at_kappa_42")
        folds = [f["value"] for f in r.json("fig7", "series[series=kappa = 42 pN nm]/folds")]
        has = rec["behaviour"] == "snapthrough"
    else:
        folds = _var_d0_folds(r, 42.0)
        has = len(folds) == 2
    text = "folds " + " / ".join(f"{d:.5g}" for d in folds) + " 1/nm" if folds else "no fold"
    return text, fold([has], "curves")


@reading("fig7-d0-every-kappa")
def _d0_every(r: Reader) -> tuple[str, Judgement]:
    s = _d0_series(r)
    text = ", ".join(f"kappa {k:g}: {'fold' if f else 'no fold'}" for k, f, _ in s)
    return text, fold([f for _, f, _ in s], "kappa curves")


@reading("fig7-d0-transition-vs-kappa")
def _d0_vs_kappa(r: Reader) -> tuple[str, Judgement]:
    s = [(k, d) for k, _, d in _d0_series(r) if d is not None]
    if len(s) < 2:
        raise Missing("fewer than two transitions")
    x, y = (np.array(v) for v in zip(*s, strict=True))
    text = ", ".join(f"{d:.5g}" for d in y) + " 1/nm at kappa " + ", ".join(f"{k:g}" for k in x)
    return text, trend([Curve(x, y)], "decreasing")


def _coat_behaviours(r: Reader) -> dict[float, tuple[bool, list[float]]]:
    """Per D0 of Fig 7 (e, f): (folds in the coat range?, the fold values)."""
    series = series_meta(r.published(), "fig7", "ef", "d0_per_nm")
    if _pub(r):
        r.evidence += [e for e in ("data/fig7.json: series[panel=ef]",) if e not in r.evidence]
        return {s["fixed"]: (s["behaviour"] == "snapthrough", [f["value"] for f in s["folds"]])
                for s in series}
    return {s["fixed"]: (len(c) == 2, c) for s in series
            for c in [_var_coat_folds(r, s["fixed"])]}


@reading("fig7e-coat-fold-d0-017")
def _coat_017(r: Reader) -> tuple[str, Judgement]:
    b = _coat_behaviours(r)
    if _pub(r) and 0.017 not in b:
        raise Missing("data/fig7.json has no D0 = 0.017 coat-area curve (--quick runs 0.010 "
                      "and 0.015)")
    has, folds = b.get(0.017) or (False, [])
    if not _pub(r) and 0.017 not in b:
        has, folds = (lambda c: (len(c) == 2, c))(_var_coat_folds(r, 0.017))
    text = ("folds " + " / ".join(f"{c:,.0f}" for c in folds) + " nm^2") if folds else \
        "no fold in coat 25,000-62,832 nm^2"
    return text, fold([has], "curves")


@reading("fig7e-coat-continuous-other-d0")
def _coat_others(r: Reader) -> tuple[str, Judgement]:
    b = {d: v for d, v in _coat_behaviours(r).items() if not math.isclose(d, 0.017)}
    text = ", ".join(f"D0 {d:g}: " + ("folds " + "/".join(f"{c:,.0f}" for c in f) if h
                                       else "no fold") for d, (h, f) in sorted(b.items()))
    return text, continuous([h for h, _ in b.values()], "D0 != 0.017 curves")


@reading("fig7-length-vs-coat")
def _length_vs_coat(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        t = r.csv("fig7", "", ["panel", "kind", "series", "branch", "coat_area_nm2",
                               "length_nm"],
                  "panel == 'ef' and kind == 'curve' and branch in ('dome', 'tube')")
        t = t[(t["panel"] == "ef") & (t["kind"] == "curve") & t["branch"].isin(["dome", "tube"])]
        curves = [Curve(g["coat_area_nm2"].to_numpy(float), g["length_nm"].to_numpy(float),
                        f"{s} {b}") for (s, b), g in t.groupby(["series", "branch"]) if len(g) > 1]
        text = f"{len(curves)} stable branches"
    else:  # Fig 7's kappa 42, lambda0 0.01: the grid's D0 0.015 states at three coats
        t = _shape_states(r, "fig3", "lambda0")
        t = t[t["panel"].isin(list("def")) & np.isclose(t["lambda0_pN_per_nm"], 0.01)]
        curves = [Curve(t["coat_area_nm2"].to_numpy(float), t["length_nm"].to_numpy(float))]
        text = "l " + ", ".join(f"{v:.0f}" for v in t.sort_values("coat_area_nm2")["length_nm"])
        text += " nm at coat 25,312 / 37,700 / 62,832 (D0 0.015)"
    return text, trend(curves, "increasing")


@reading("fig7d-shapes-d0-017")
def _shapes_017(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):  # PROVISIONAL: fig7 (d) will show D0 0.017 (issue 15; today D0 0.015) and
        # the shapes table an overhang column (derived from the meridians until then)
        t = r.csv("fig7", "shapes", ["panel", "role", "d0_per_nm", "arclength_nm", "r_nm"],
                  "panel == 'd'")
        t = t[t["panel"] == "d"]
        if t.empty:
            raise Missing("data/fig7_shapes.csv has no panel (d)")
        o = {role: overhang(g.sort_values("arclength_nm")["r_nm"].to_numpy())
             for role, g in t.groupby("role")}
        d0 = float(t["d0_per_nm"].iloc[0])
        return (f"panel (d) at D0 {d0:g}: before {'tube' if o.get('before') else 'dome'}, "
                f"after {'tube' if o.get('after') else 'dome'}",
                checks([("drawn at D0 0.017", math.isclose(d0, 0.017)),
                        ("dome before", not o.get("before", True)),
                        ("tube after", o.get("after", False))]))
    folds = _var_coat_folds(r, 0.017)
    return ("no coat-area jump at D0 0.017 in 25,000-62,832 nm^2" if not folds else
            f"jump at {folds[0]:,.0f} nm^2"), checks([("a coat-area jump at D0 0.017",
                                                        len(folds) == 2)])


# ---------------------------------------------------------------- Fig 8


@reading("fig8a-energy-vs-tension")
def _energy_vs_tension(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        t = fig8_points(r, "lambda0_kappa", ["kappa_pN_nm", "lambda0_pN_per_nm",
                                             "energy_pN_nm"])
        curves = [Curve(g["lambda0_pN_per_nm"].to_numpy(float),
                        g["energy_pN_nm"].to_numpy(float), f"kappa {k:g}")
                  for k, g in t.groupby("kappa_pN_nm")]
    else:  # one curve: E = kappa (E/kappa)(lambda-tilde) on every line of the plane
        t = r.csv("models", "", ["panel", "kind", "series", "lambda0_pN_per_nm",
                                 "energy_pN_nm", "converged"],
                  "panel == 'abc' and kind == 'sweep' and series == 'variational'")
        t = t[(t["panel"] == "abc") & (t["kind"] == "sweep") & (t["series"] == "variational")
              & _flag(t["converged"])]
        curves = [Curve(t["lambda0_pN_per_nm"].to_numpy(float), t["energy_pN_nm"].to_numpy(
            float), "kappa 168")]
    ratio = [float(np.asarray(c.y)[np.argmax(c.x)] / np.asarray(c.y)[np.argmin(c.x)])
             for c in curves]
    return (f"E(lambda0 max) / E(lambda0 min) = {min(ratio):.2f} ... {max(ratio):.2f}",
            trend(curves, "decreasing"))


def _lines_fold(r: Reader, plane: str) -> list[bool]:
    """Per line of a Fig 8 plane that has a transition in range: whether it folds (a
    ``fold_*`` row) or changes continuously (a ``steepest`` row only). PROVISIONAL: this
    vocabulary of data/fig8_folds.csv's ``kind`` is kept by the Fig 8 rework."""
    t = fig8_folds(r, plane)
    return [bool(g["kind"].str.startswith("fold").any()) for _, g in t.groupby("line")]


def _var_lines_fold(r: Reader, plane: str) -> list[bool]:
    """The variational version on the published plane's grid lines (its y values): a line
    folds where the fold curve crosses it; a line it does not cross has a continuous
    transition if it lies beyond a cusp inside the plane, else no transition in range."""
    fc = fold_curves(r.src)[plane]
    ycol, xcol = "d0_per_nm", {"lambda0_d0": "lambda0_pN_per_nm",
                               "coat_area_d0": "coat_area_nm2"}[plane]
    r.table("foldcurves", ["curve", "fold", xcol, ycol], f"curve == '{plane}'")
    cusps = r.computed(f"fold_curves/{plane}/cusps")
    ys = sorted(fig8_points(r.published(), plane, [ycol])[ycol].unique())
    out = []
    for y in ys:
        if crossings(fc.table, "lower", ycol, y, xcol):
            out.append(True)
        elif cusps:
            out.append(False)
    return out


def _plane_fold(plane: str) -> ReadingFn:
    def fn(r: Reader) -> tuple[str, Judgement]:
        lines = _lines_fold(r, plane) if _pub(r) else _var_lines_fold(r, plane)
        return (f"{sum(lines)} of {len(lines)} lines with a transition fold",
                fold(lines, "lines"))

    return fn


READINGS["fig8-coat-d0-transition"] = _plane_fold("coat_area_d0")
READINGS["fig8-lambda0-d0-transition"] = _plane_fold("lambda0_d0")


def _lambda0_kappa_lines(r: Reader) -> tuple[list[bool], str]:
    if _pub(r):
        spread = r.json("fig8", "planes/lambda0_kappa/transition_lambda0_over_kappa_per_nm2/"
                                "rel_spread")
        return _lines_fold(r, "lambda0_kappa"), f"transition line lambda0/kappa spread " \
                                                f"{spread:.1g}"
    folds = models_reading(r, "lambda0")["folds"]
    t = fig8_points(r.published(), "lambda0_kappa", ["kappa_pN_nm",
                                                                 "lambda0_pN_per_nm"])
    lo, hi = t["lambda0_pN_per_nm"].min(), t["lambda0_pN_per_nm"].max()
    # lambda-tilde scaling: the folds at kappa 168 are lines lambda0 = value * kappa / 168
    lines = [len(folds) >= 2 and all(lo <= f["value"] * k / 168.0 <= hi for f in folds)
             for k in sorted(t["kappa_pN_nm"].unique())]
    return lines, "folds on lines lambda0/kappa = const (scaling)"


@reading("fig8b-lambda0-kappa-smooth-linear")
def _lambda0_kappa_smooth(r: Reader) -> tuple[str, Judgement]:
    lines, text = _lambda0_kappa_lines(r)
    return f"{sum(lines)} of {len(lines)} lines fold; {text}", continuous(lines, "lines")


@reading("fig6-vs-fig8b-consistency")
def _fig6_vs_fig8b(r: Reader) -> tuple[str, Judgement]:
    t = _transition(r, "lambda0")
    lines, _ = _lambda0_kappa_lines(r)
    six, eight = t["behaviour"] == "snapthrough", not any(lines)
    return (f"Fig 6 (snapthrough) {'holds' if six else 'fails'}, Fig 8 (b) (smooth) "
            f"{'holds' if eight else 'fails'}",
            checks([("Fig 6: the lambda0 transition folds", six),
                    ("Fig 8 (b): no line of the lambda0-kappa plane folds", eight)]))


@reading("fig8-tube-region")
def _tube_region(r: Reader) -> tuple[str, Judgement]:
    curves: dict[str, list[Curve]] = {"decreasing": [], "increasing": []}
    if _pub(r):
        for plane, x, y in (("lambda0_kappa", "lambda0_pN_per_nm", "kappa_pN_nm"),
                            ("coat_area_d0", "coat_area_nm2", "d0_per_nm"),
                            ("lambda0_d0", "lambda0_pN_per_nm", "d0_per_nm")):
            t = fig8_points(r, plane, [x, y, "length_nm"])
            for along, other in ((x, y), (y, x)):
                way = "decreasing" if along.startswith("lambda0") else "increasing"
                curves[way] += [Curve(g[along].to_numpy(float), g["length_nm"].to_numpy(float))
                                for _, g in t.groupby(other) if len(g) > 1]
    else:
        t = variational_grid(r.src)
        r.table("variational", ["lambda0_pN_per_nm", "d0_per_nm", "coat_area_nm2",
                                "length_nm"])
        for _, g in t.groupby(["d0_per_nm", "coat_area_nm2"]):
            curves["decreasing"].append(Curve(g["lambda0_pN_per_nm"].to_numpy(float),
                                              g["length_nm"].to_numpy(float)))
        for along, fixed in (("d0_per_nm", 37700.0), ("coat_area_nm2", None)):
            sub = t[np.isclose(t["coat_area_nm2"], fixed)] if fixed else \
                t[np.isclose(t["d0_per_nm"], 0.015)]
            curves["increasing"] += [Curve(g[along].to_numpy(float),
                                           g["length_nm"].to_numpy(float))
                                     for _, g in sub.groupby("lambda0_pN_per_nm") if len(g) > 1]
    per = {w: trend(c, w) for w, c in curves.items()}
    ok = sum(_monotone(c, 1 if w == "increasing" else -1) == "agrees" for w, cs in
             curves.items() for c in cs)
    n = sum(len(c) for c in curves.values())
    return ("; ".join(f"l {w}: {j.why}" for w, j in per.items()),
            share(ok, n, "grid lines with l falling in lambda0 and rising in kappa, D0, coat"))


# ---------------------------------------------------------------- Fig S1


@reading("figS1-hysteresis-37700")
def _hyst_37700(r: Reader) -> tuple[str, Judgement]:
    return _hysteresis(r, 37700.0)


@reading("figS1-hysteresis-second-coat")
def _hyst_second(r: Reader) -> tuple[str, Judgement]:
    return _hysteresis(r, None)


def _hysteresis(r: Reader, coat: float | None) -> tuple[str, Judgement]:
    if _pub(r):
        recs = figs1_coat(r, coat)
        named, text = [], []
        for c in recs:
            pair = c.get("fold_pair")
            named += [(f"coat {c['coat_area_nm2']:,.0f}: fold pair", pair is not None),
                      (f"coat {c['coat_area_nm2']:,.0f}: jumps inside it, forward above "
                       "backward", bool(c.get("consistent")))]
            text.append(f"coat {c['coat_area_nm2']:,.0f}: folds " + (
                " / ".join(f"{v:.5g}" for v in pair) if pair else "none") + " pN/nm")
        return "; ".join(text), checks(named)

    figs1_variational(r.src)
    coats = [coat] if coat is not None else list(figs1.COATS[1:])
    named, text = [], []
    for c in coats:
        rec = r.computed(f"figS1_variational/{c:.1f}")
        pair = rec["fold_pair"]
        named.append((f"coat {c:,.0f}: fold pair (hysteresis follows; no sweeps run)",
                      pair is not None))
        text.append(f"coat {c:,.0f}: folds " + (" / ".join(f"{v:.5g}" for v in pair)
                                                  if pair else "none") + " pN/nm")
    return "; ".join(text), checks(named)


@reading("figS1-energy-jump")
def _energy_jump(r: Reader) -> tuple[str, Judgement]:
    if not _pub(r):
        raise Missing("no variational natural sweeps are run (the fold pairs are in "
                      "figS1-hysteresis-*)")
    t = r.csv("figS1", "", ["panel", "kind", "series", "lambda0_pN_per_nm", "length_nm",
                            "energy_pN_nm", "converged"], "kind == 'sweep'")
    t = t[(t["kind"] == "sweep") & _flag(t["converged"])]
    ratios = []
    for _, g in t.groupby(["panel", "series"], sort=False):
        dl = np.abs(np.diff(g["length_nm"].to_numpy(float)))
        de = np.abs(np.diff(g["energy_pN_nm"].to_numpy(float)))
        k = int(np.argmax(dl))
        rest = np.delete(de, k)
        ratios.append(float(de[k] / max(np.median(rest), 1e-300)))
    thr = THRESHOLDS["energy_jump"][0]
    return (f"|dE| at the jump / median |dE|: {', '.join(f'{x:.0f}' for x in ratios)}",
            fold([x >= thr for x in ratios], "sweeps (energy)"))


# ---------------------------------------------------------------- abstract


@reading("abs-abrupt-dome-to-tube")
def _abrupt(r: Reader) -> tuple[str, Judgement]:
    items = _drivers(r)
    return (", ".join(f"{k}: {'fold' if v else 'no fold'}" for k, v in items),
            fold([v for _, v in items], "of the paper's transitions"))


def _drivers(r: Reader) -> list[tuple[str, bool]]:
    """Whether each of the paper's transitions folds: lambda0 (kappa 168) and kappa (lambda0
    0.01) at D0 0.015, D0 (kappa 42), coat area (D0 0.015), lambda0 at D0 0.017 (Fig S1)."""
    lam, kap = (_transition(r, w)["behaviour"] == "snapthrough" for w in ("lambda0", "kappa"))
    if _pub(r):
        d0 = r.json("fig7", "transition_d0_at_kappa_42/behaviour") == "snapthrough"
        coat = r.json("fig7", "transition_coat_area_at_d0_0.015/behaviour") == "snapthrough"
        s1 = figs1_coat(r, 37700.0)[0]["fold_pair"] is not None
    else:
        d0 = len(_var_d0_folds(r, 42.0)) == 2
        coat = len(_var_coat_folds(r, 0.015)) == 2
        figs1_variational(r.src)
        s1 = r.computed("figS1_variational/37700.0/fold_pair") is not None
    return [("lambda0", lam), ("kappa", kap), ("D0", d0), ("coat", coat), ("lambda0 at D0 "
                                                                             "0.017", s1)]


@reading("abs-depends-on-parameters")
def _depends(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        coat = any(b for b, _ in _coat_behaviours(r).values())
        kap = any(v == "snapthrough" for _, v in _kappa_behaviours(r))
        d0 = any(f for _, f, _ in _d0_series(r))
    else:
        coat = len(_var_coat_folds(r, 0.015)) == 2
        kap = models_reading(r, "kappa")["behaviour"] == "snapthrough"
        d0 = len(_var_d0_folds(r, 42.0)) == 2
    items = [("coat area", coat), ("kappa", kap), ("D0", d0)]
    return (", ".join(f"{k}: {'folds' if v else 'no fold'}" for k, v in items),
            fold([v for _, v in items], "parameters whose curves"))


@reading("abs-snapthrough-instability")
def _instability(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        pair = any(c.get("consistent") for c in r.json("figS1", "coats[*]", many=True))
    else:
        pair = models_reading(r, "lambda0")["bistable"] is not None
    fv = float(r.json("models", f"models/{r.model}/first_variation_max_relative/max"))
    thr = THRESHOLDS["first_variation"][0]
    return (f"fold pair: {'yes' if pair else 'no'}; first variation <= {fv:.2g}",
            checks([("a fold pair with hysteresis", pair),
                    ("states are equilibria of the energy, so stability has a meaning",
                     fv <= thr)]))


@reading("disc-hysteresis-barrier")
def _barrier(r: Reader) -> tuple[str, Judgement]:
    if _pub(r):
        raise Missing("published states are not equilibria of the energy (first variation "
                      "0.05-0.33): the model has no energy landscape to read barriers from")
    cols = ["kappa_pN_nm", "lambda0_pN_per_nm", "barrier_dome_saddle_kBT",
            "barrier_tube_saddle_kBT"]
    b = r.csv("landscape", "barriers", cols, rows="every sampled lambda0, per kappa")
    positive = bool(((b["barrier_dome_saddle_kBT"] > 0)
                     & (b["barrier_tube_saddle_kBT"] > 0)).all())
    towards_folds = True  # the dome barrier grows away from the low fold, the tube one shrinks
    largest = {}
    for kappa, g in b.groupby("kappa_pN_nm"):
        g = g.sort_values("lambda0_pN_per_nm")
        towards_folds &= bool((np.diff(g["barrier_dome_saddle_kBT"]) > 0).all()
                              and (np.diff(g["barrier_tube_saddle_kBT"]) < 0).all())
        largest[float(kappa)] = float(g[cols[2:]].to_numpy().max())
    thr = THRESHOLDS["observable_barrier_kBT"][0]
    value = "largest barrier " + ", ".join(f"{v:.2g} kBT at kappa {k:g}" for k, v in
                                          sorted(largest.items(), reverse=True))
    return value, checks([
        ("dome and tube separated by a barrier at every sampled lambda0", positive),
        ("each barrier vanishes towards its fold", towards_folds),
        (f"a barrier >= {thr:g} kBT (hysteresis not washed out by thermal fluctuations)",
         max(largest.values(), default=0.0) >= thr)])


# ---------------------------------------------------------------- significance, methods


@reading("sig-energy-minimising-shapes")
def _energy_minimising(r: Reader) -> tuple[str, Judgement]:
    fv = r.json("models", f"models/{r.model}/first_variation_max_relative")
    return (f"relative first variation {fv['min']:.2g} ... {fv['max']:.2g}",
            number([float(fv["max"])], 0.0, THRESHOLDS["first_variation"][0], "models"))


@reading("methods-printed-equations")
def _printed(r: Reader) -> tuple[str, Judgement]:
    f_l = float(r.json("models", f"models/{r.model}/f_L"))
    named = []
    for which, cid in (("lambda0", "fig6-lambda0-bracket"), ("kappa", "fig6-kappa-bracket")):
        lo, hi = by_id_value(cid)
        meets = lo <= float(models_reading(r, which)["value"]) <= hi
        # the claim holds if the f_L = 1 model meets the brackets and f_L != 1 misses them
        expect = f_l == 1.0
        named.append((f"f_L = {f_l:g} {'meets' if expect else 'misses'} the {which} bracket",
                      meets == expect))
    return f"f_L = {f_l:g}", checks(named)


@reading("methods-domain-size")
def _domain(r: Reader) -> tuple[str, Judgement]:
    t = domain_study(r.src)
    r.table("domain", ["model", "state", "relchange_length_per_doubling"],
            f"model == '{r.model}'")
    t = t[t["model"] == r.model]
    ch = dict(zip(t["state"], t["relchange_length_per_doubling"], strict=True))
    return (", ".join(f"{s} {v:+.2%}" for s, v in ch.items()) + " per doubling",
            number(list(ch.values()), 0.0, THRESHOLDS["domain_size"][0], "states"))


# ================================================================ the ledger


def _paper_value(c: Claim) -> str:
    v = c.paper_value
    if isinstance(v, tuple):
        return f"[{v[0]:g}, {v[1]:g}]"
    return f"{v:g}" if isinstance(v, float) else str(v) or "-"


def judge_all(src: Sources) -> pd.DataFrame:
    """One row per claim of the catalogue (:data:`COLUMNS`)."""
    rows = []
    for c in CLAIMS:
        got = {m: judge(c, src, m) for m in MODELS}
        evidence = list(dict.fromkeys(e for m in MODELS for e in got[m].evidence))
        rows.append({
            "claim_id": c.claim_id, "figure": c.figure, "kind": c.kind, "claim": c.claim,
            "quantity": c.quantity or "-", "paper_value": _paper_value(c),
            "published_value": got["published"].value,
            "variational_value": got["variational"].value,
            "verdict_published": got["published"].verdict,
            "verdict_variational": got["variational"].verdict,
            "evidence": " ; ".join(evidence) or "-",
            "note": (f"published: {got['published'].why} | variational: "
                     f"{got['variational'].why}"),
        })
    return pd.DataFrame(rows, columns=list(COLUMNS))


def counts(table: pd.DataFrame) -> dict[str, dict[str, int]]:
    """Per model, the number of claims with each verdict."""
    return {m: {v: int((table[f"verdict_{m}"] == v).sum()) for v in VERDICTS} for m in MODELS}


# ================================================================ the README section

README_START, README_END = "<!-- claims:start -->", "<!-- claims:end -->"


def _cell(text: str) -> str:
    return str(text).replace("|", "/").replace("\n", " ")


def readme_section(table: pd.DataFrame) -> str:
    """The README's findings, from the ledger table (data/claims.csv as read back): counts per
    verdict and model, the headline claims, and every claim's row. Between the markers."""
    n = counts(table)
    lines = [README_START,
             "<!-- generated by `replicate claims --readme` from data/claims.csv; "
             "do not edit by hand -->", "",
             f"The ledger (`replicate claims`, `data/claims.csv`) judges the {len(table)} claims "
             "of `replicate/claims_catalog.py` for each model, by one rule per kind "
             "(`replicate/ledger.py`).", "",
             "| model | " + " | ".join(VERDICTS) + " |", "|---|" + "---|" * len(VERDICTS)]
    lines += [f"| `{m}` | " + " | ".join(str(n[m][v]) for v in VERDICTS) + " |" for m in MODELS]
    lines += ["", "Headline findings (the claims whose verdicts most change the paper's "
                  "conclusions):", "",
              "| claim | paper | published | variational |", "|---|---|---|---|"]
    by = table.set_index("claim_id")
    for cid in HEADLINE:
        row = by.loc[cid]
        lines.append(f"| `{cid}` | {_cell(row.paper_value)} | {_cell(row.published_value)} "
                     f"(**{row.verdict_published}**) | {_cell(row.variational_value)} "
                     f"(**{row.verdict_variational}**) |")
    lines += ["", "<details><summary>Every claim</summary>", "",
              "| claim | figure | kind | paper | published | variational |",
              "|---|---|---|---|---|---|"]
    for row in table.itertuples():
        lines.append(f"| `{row.claim_id}` | {row.figure} | {row.kind} | "
                     f"{_cell(row.paper_value)} | {_cell(row.published_value)} "
                     f"(**{row.verdict_published}**) | {_cell(row.variational_value)} "
                     f"(**{row.verdict_variational}**) |")
    lines += ["", "</details>", README_END]
    return "\n".join(lines)


def with_readme_section(readme: str, section: str) -> str:
    """``readme`` with the text between the markers replaced by ``section``."""
    start, end = readme.find(README_START), readme.find(README_END)
    if start < 0 or end < start:
        raise ValueError(f"README has no {README_START} ... {README_END} markers")
    return readme[:start] + section + readme[end + len(README_END):]


def readme_block(readme: str) -> str:
    """The findings section of a README, markers included ('' if it has none)."""
    start, end = readme.find(README_START), readme.find(README_END)
    return readme[start:end + len(README_END)] if 0 <= start < end else ""


__all__ = ["VERDICTS", "MODELS", "COLUMNS", "THRESHOLDS", "HEADLINE", "Missing", "Judgement",
           "Curve", "share", "bracket", "number", "trend", "fold", "continuous", "collapse",
           "checks", "resolve", "evidence_exists", "Sources", "Reader", "Reading", "READINGS",
           "judge", "judge_all", "counts", "readme_section", "with_readme_section",
           "readme_block", "overhang"]
