"""Where the ledger's values come from, and the reader that records every read as evidence.

:class:`Sources` holds one ledger run's inputs: the figure outputs under ``--out`` (read with
their digests checked, or computed into ``--out`` first when missing), the figures the ledger
computes itself for the model their outputs were not made with (:data:`OTHER_MODEL`, in memory;
their tables and sidecar records become the ledger's own outputs), and the targeted
computations of :mod:`replicate.studies` (memoised). :class:`Reader` is what a reading sees: it
reads for one model and writes down where each value came from (the ``evidence`` column).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import pandas as pd

from .. import output, studies
from ..figures import fig7
from ..foldcurve import FoldCurve
from ..model import ModelVariant, ParameterError
from ..output import InvalidOutput, MissingOutput, OutputError
from ..pipeline import FigureData, FigureError, FigureSpec, RunConfig, load, run_figure
from ..registry import specs
from ..solver import SolveError
from .evidence import Missing, csv_evidence, resolve

if TYPE_CHECKING:
    from ..solver import SolverSettings

#: Outputs that hold both models whatever model they were run with.
BOTH_MODELS = frozenset({"models"})
#: Figures whose compute the ledger runs itself for the other model (in memory, seconds each);
#: fig7 is stood in for by :func:`replicate.studies.fig7_curves` (traced curves, no sweeps).
OTHER_MODEL = frozenset({"fig6", "figS1"})
#: Outputs read when present and never recomputed (not made by ``replicate all``).
OPTIONAL = frozenset({"crosscheck", "accuracy", "thermal"})


def spec_of(name: str) -> FigureSpec:
    """The spec named ``name``."""
    for s in specs():
        if s.name == name:
            return s
    raise Missing(f"no command writes data/{name}.json")


@dataclass
class Sources:
    """The inputs of one ledger run.

    Attributes:
        cfg: the claims run's configuration (``out``, ``quick``, solver settings).
        read: per output read, its settings (quick, tol, model) and the digests of its files.
        recomputed: outputs that were missing and were computed into ``cfg.out``.
        computed: JSON records of what the ledger computed (sidecar ``computed``).
        tables: tables of what the ledger computed (``data/claims_<key>.csv``).
        seconds: wall time of each computation.
    """

    cfg: RunConfig
    read: dict[str, dict] = field(default_factory=dict)
    recomputed: list[str] = field(default_factory=list)
    computed: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    _outputs: dict[str, FigureData | None] = field(default_factory=dict)
    _memo: dict[str, Any] = field(default_factory=dict)

    @property
    def settings(self) -> SolverSettings:
        return self.cfg.settings

    def output(self, name: str) -> FigureData:
        """The outputs ``data/<name>.*`` under ``cfg.out``, read back with their checks (the
        sidecar's schema, every file's digest). Missing: computed there first with the spec's
        default model, the run's quick flag and solver settings and the spec's default options
        (Missing for :data:`OPTIONAL` outputs, which are never computed). Present but failing
        its check: refused (:class:`~replicate.output.InvalidOutput`, one line naming the
        file; the ledger never overwrites what it did not make) unless the run has
        ``recompute`` (then computed as if missing; an optional one is then not read)."""
        if name not in self._outputs:
            spec = spec_of(name)
            try:
                data = load(spec, self.cfg.out, name)
            except OutputError as exc:
                invalid = not isinstance(exc, MissingOutput)
                if invalid and not self.cfg.options.get("recompute"):
                    raise InvalidOutput(f"{exc}; the ledger does not overwrite it: remove "
                                        "the set or rerun with --recompute") from None
                if name in OPTIONAL:
                    raise Missing(f"{'an invalid' if invalid else 'no'} data/{name}.json (run "
                                  f"`replicate {name}`; the ledger does not make it)") from None
                cfg = RunConfig(model=spec.default_model, quick=self.cfg.quick,
                                settings=self.settings, progress=self.cfg.progress,
                                options={o.name: o.default for o in spec.options})
                run_figure(spec, cfg, self.cfg.out, command=f"replicate claims (missing {name})")
                data = load(spec, self.cfg.out)
                self.recomputed.append(name)
            conf = data.meta.get("config", {})
            self.read[name] = {"quick": conf.get("quick"),
                               "tol": conf.get("solver", {}).get("tol"),
                               "model": conf.get("model"),
                               "digests": data.meta.get("digests")}
            self._outputs[name] = data
        return self._outputs[name]

    def memo(self, key: str, compute: Callable[[], Any]) -> Any:
        """``compute()`` once per run (timed into ``seconds``); a failed solve makes every
        reading that needs it :class:`Missing`, with the reason."""
        if key not in self._memo:
            t0 = time.perf_counter()
            try:
                self._memo[key] = compute()
            except (SolveError, ParameterError, FigureError) as exc:
                self._memo[key] = Missing(f"computation {key!r} failed: "
                                          f"{getattr(exc, 'reason', exc)}")
            self.seconds[key] = time.perf_counter() - t0
        got = self._memo[key]
        if isinstance(got, Missing):
            raise got
        return got

    def other_model(self, name: str, model: ModelVariant) -> FigureData:
        """Figure ``name`` for ``model`` (not the model of its outputs), computed here: the
        figure's own compute for :data:`OTHER_MODEL`, :func:`replicate.studies.fig7_curves`
        for fig7. Its table goes to ``data/claims_<name>_<model>.csv``, its record to the
        sidecar's ``computed/<name>_<model>``."""
        key = f"{name}_{model}"

        def compute() -> FigureData:
            if name == "fig7":
                table, meta = studies.fig7_curves(
                    self.settings, self.fold_curves()["lambda0_d0"],
                    fig7.QUICK_KAPPAS if self.cfg.quick else fig7.KAPPAS,
                    fig7.QUICK_D0S if self.cfg.quick else fig7.D0S)
                data = FigureData(table, meta)
            elif name in OTHER_MODEL:
                spec = spec_of(name)
                data = spec.compute(RunConfig(
                    model=model, quick=self.cfg.quick, settings=self.settings,
                    progress=self.cfg.progress, out=self.cfg.out,
                    options={o.name: o.default for o in spec.options}))
            else:
                raise Missing(f"data/{name}.json holds one model; the ledger does not compute "
                              f"it for {model}")
            meta = output._jsonable(data.meta)
            self.tables[key] = data.table
            self.computed[key] = meta
            return FigureData(data.table, meta)

        return self.memo(key, compute)

    # ------------------------------------------------------------ targeted computations

    def variational_grid(self) -> pd.DataFrame:
        """:func:`replicate.studies.variational_grid` (``data/claims_variational.csv``)."""

        def compute() -> pd.DataFrame:
            table, summary = studies.variational_grid(self.settings)
            self.tables["variational"], self.computed["variational_grid"] = table, summary
            return table

        return self.memo("variational_grid", compute)

    def fold_curves(self) -> dict[str, FoldCurve]:
        """:func:`replicate.studies.fold_curves` (``data/claims_foldcurves.csv``)."""

        def compute() -> dict[str, FoldCurve]:
            curves = studies.fold_curves(self.settings)
            self.tables["foldcurves"] = pd.concat(
                [fc.table.assign(curve=name, model="variational") for name, fc in
                 curves.items()], ignore_index=True)
            self.computed["fold_curves"] = {
                name: {**fc.summary(), "model": "variational", "base": fc.base.as_dict()}
                for name, fc in curves.items()}
            return curves

        return self.memo("fold_curves", compute)

    def published_cusp(self) -> dict[str, Any]:
        """:func:`replicate.studies.published_cusp` (sidecar ``computed/cusp_published``)."""

        def compute() -> dict[str, Any]:
            self.computed["cusp_published"] = cusp = studies.published_cusp(self.settings)
            return cusp

        return self.memo("cusp_published", compute)

    def domain(self) -> pd.DataFrame:
        """:func:`replicate.studies.domain_study` (``data/claims_domain.csv``)."""

        def compute() -> pd.DataFrame:
            self.tables["domain"] = table = studies.domain_study(self.settings)
            return table

        return self.memo("domain", compute)

    def record(self, key: str, value: Any) -> Any:
        """Keep ``value`` as the sidecar's ``computed/<key>`` (a value a reading computes
        without solving anything) and return it."""
        self.computed.setdefault(key, output._jsonable(value))
        return self.computed[key]

    # ------------------------------------------------------------ computed elsewhere

    def export(self) -> dict[str, Any]:
        """What this run computed (memoised results, tables, records, times), picklable, for
        :meth:`adopt` in another process: ``replicate all`` runs the ledger's computations on
        a worker beside the figures (:mod:`replicate.batch`). Fold curves travel without their
        fold points (the readings use their tables and cusps)."""
        memo = {k: ({name: replace(fc, points=()) for name, fc in v.items()}
                    if k == "fold_curves" and isinstance(v, dict) else v)
                for k, v in self._memo.items()}
        return {"memo": memo, "tables": dict(self.tables), "computed": dict(self.computed),
                "seconds": dict(self.seconds)}

    def adopt(self, exported: dict[str, Any]) -> None:
        """Take over the results of :meth:`export` (of Sources of the same configuration):
        those computations are not run again here."""
        self._memo.update(exported["memo"])
        self.tables.update(exported["tables"])
        self.computed.update(exported["computed"])
        self.seconds.update(exported["seconds"])


#: The ledger's own computations by memo key, each the accessor that runs it (in the order
#: they depend on one another: Fig 7's variational curves read the fold curves).
STUDIES: dict[str, Callable[[Sources], Any]] = {
    "fold_curves": Sources.fold_curves,
    "fig7_variational": lambda s: s.other_model("fig7", "variational"),
    "variational_grid": Sources.variational_grid,
    "fig6_variational": lambda s: s.other_model("fig6", "variational"),
    "figS1_variational": lambda s: s.other_model("figS1", "variational"),
    "domain": Sources.domain,
    "cusp_published": Sources.published_cusp,
}


def run_studies(cfg: RunConfig, keys: Sequence[str]) -> dict[str, Any]:
    """The ledger computations ``keys`` (of :data:`STUDIES`, in that order) for a claims run of
    configuration ``cfg``, exported (:meth:`Sources.export`); a failed one is exported as the
    reason it failed, as it would be in the claims run itself."""
    src = Sources(cfg)
    for key in keys:
        try:
            STUDIES[key](src)
        except Missing:
            pass
    return src.export()


def flag(col: pd.Series) -> pd.Series:
    """The True cells of a column of booleans (typed when read,
    :func:`replicate.output.read_csv_text`, or made in memory); a missing cell counts as
    False."""
    return col.fillna(False).astype(bool)


@dataclass
class Reader:
    """Reads for one reading of one model, recording the evidence of every read."""

    src: Sources
    model: ModelVariant
    evidence: list[str] = field(default_factory=list)

    def _where(self, name: str) -> tuple[FigureData, str, str]:
        """The outputs of ``name`` for this reader's model, the prefix of its JSON evidence
        and its CSV file (for table key '')."""
        data = self.src.output(name) if name in OPTIONAL else None
        if data is None:
            default = spec_of(name).default_model
            if name in BOTH_MODELS or self.model == default:
                data = self.src.output(name)
                made = data.meta.get("config", {}).get("model")
                if made != default and name not in BOTH_MODELS:
                    raise Missing(f"data/{name}.json holds the {made} model; the ledger reads "
                                  f"it as the {default} one")
            else:
                data = self.src.other_model(name, self.model)
                key = f"{name}_{self.model}"
                return data, f"data/claims.json: computed/{key}/", f"data/claims_{key}"
        return data, f"data/{name}.json: ", f"data/{name}"

    def json(self, name: str, path: str, many: bool = False) -> Any:
        """The value (``many``: the list of values) at ``path`` in the record of ``name``."""
        data, prefix, _ = self._where(name)
        found = resolve(data.meta, path)
        self._note(prefix + path)
        return found if many else found[0]

    def csv(self, name: str, key: str, columns: Sequence[str], rows: str = "") -> pd.DataFrame:
        """Table ``<name>[_<key>]`` (``columns`` must exist; ``rows`` says which rows the
        reading uses)."""
        data, _, stem = self._where(name)
        table = data.table if not key else data.extra.get(key)
        file = f"{stem}{'_' + key if key else ''}.csv"
        if table is None:
            raise Missing(f"no {file}")
        missing = [c for c in columns if c not in table.columns]
        if missing:
            raise Missing(f"{file} has no column {', '.join(missing)}")
        self._note(csv_evidence(file, columns, rows))
        return table

    def computed(self, path: str) -> Any:
        """A value of this run's computations (sidecar ``computed/<path>``)."""
        value = resolve(self.src.computed, path)[0]
        self._note(f"data/claims.json: computed/{path}")
        return value

    def table(self, key: str, columns: Sequence[str], rows: str = "") -> pd.DataFrame:
        """A table of this run's computations, ``data/claims_<key>.csv``."""
        self._note(csv_evidence(f"data/claims_{key}.csv", columns, rows))
        return self.src.tables[key]

    @property
    def published(self) -> bool:
        return self.model == "published"

    def as_published(self) -> Reader:
        """A reader of the published outputs that records into this reading's evidence (for
        a variational reading that takes the published figure's grid or parameter set)."""
        return Reader(self.src, "published", self.evidence)

    def _note(self, entry: str) -> None:
        if entry not in self.evidence:
            self.evidence.append(entry)


__all__ = ["BOTH_MODELS", "OTHER_MODEL", "OPTIONAL", "STUDIES", "spec_of", "Sources", "Reader",
           "run_studies"]
