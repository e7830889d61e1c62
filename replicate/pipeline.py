"""What every command that writes outputs shares: its run configuration, its spec, its typed
options, and the one pipeline that runs it.

A module defines ``compute(cfg) -> FigureData`` and ``plot(data) -> Figure`` and exposes them as
a :class:`FigureSpec`; :func:`run_figure` does the rest: it computes, writes the tables, plots
*from the tables as written* (so the figure is exactly what ``--replot`` redraws from the CSV
and sidecar, :func:`replot`), and commits CSV(s), PNG and sidecar as one set
(:class:`replicate.output.OutputSet`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pandas as pd

from . import output, progress, schemas
from .model import F_L, ModelVariant, ParameterError, Params
from .parameters import NAMES, parameter
from .solver import OPTIONAL_DERIVED, SolverSettings

#: Looser tolerance of ``--quick`` runs (fewer points as well; each figure says which).
QUICK_TOL = 1e-3

#: Longest line of a command in ``replicate --help`` (with its alias): the list fits 80 columns.
TITLE_WIDTH = 64


class FigureError(RuntimeError):
    """A figure could not be made as asked (one line for the user, exit status 1)."""


@dataclass(frozen=True)
class Option:
    """A command-specific option (the CLI turns it into a click option).

    Attributes:
        name: keyword in ``RunConfig.options`` (``--name`` with dashes on the command line).
        kind: ``int``, ``float``, ``str``, ``choice``, ``flag`` or ``path``.
        default: value when not given (``None``: the figure's own default, said in ``help``).
        help: one line, with the unit.
        choices: allowed values of a ``choice``; bounds: (low, high) of an ``int``/``float``
            (closed; ``None``: unbounded), checked on the command line with finiteness (no
            NaN or +-inf) by :class:`replicate.click_types.Number`.
        cli_name: the command-line spelling when it is not ``--name`` (e.g. ``--dask``).
        recorded: whether its value goes into the sidecar's ``config`` (False for an option
            that changes what is done beside the set, not the set: ``claims --readme``).
    """

    name: str
    kind: str
    default: Any
    help: str
    choices: tuple[str, ...] = ()
    bounds: tuple[float | None, float | None] | None = None
    cli_name: str = ""
    recorded: bool = True


@dataclass(frozen=True)
class RunConfig:
    """How a figure is computed.

    Attributes:
        model: model variant (``published`` reproduces the paper).
        quick: reduced version for CI (fewer points, tolerance ``QUICK_TOL``).
        settings: solver settings.
        progress: show progress on the terminal.
        options: command-specific options (e.g. ``resolution`` for fig8).
        out: output root (set by :func:`run_figure`; fig8 keeps its line cache under it).
    """

    model: ModelVariant = "published"
    quick: bool = False
    settings: SolverSettings = field(default_factory=SolverSettings)
    progress: bool = False
    options: dict[str, Any] = field(default_factory=dict)
    out: Path = Path(".")

    def as_dict(self) -> dict[str, Any]:
        return {"model": self.model, "quick": self.quick, "solver": self.settings.as_dict(),
                **self.options}


@dataclass
class FigureData:
    """The numbers of one figure.

    Attributes:
        table: the tidy long-format table written to ``data/<name>.csv``.
        meta: parameters and findings for the sidecar (JSON-serialisable); read back, the whole
            sidecar record.
        extra: further tables, written to ``data/<name>_<key>.csv``.
        files: further files of the set, key -> (path relative to the output root, text)
            (:meth:`replicate.output.OutputSet.member`).
        companions: files outside the set replaced in its commit, path relative to the root ->
            text (:meth:`replicate.output.OutputSet.companion`: the README).
    """

    table: pd.DataFrame
    meta: dict[str, Any] = field(default_factory=dict)
    extra: dict[str, pd.DataFrame] = field(default_factory=dict)
    files: dict[str, tuple[str, str]] = field(default_factory=dict)
    companions: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class FigureSpec:
    """A command that computes numbers and draws them.

    Attributes:
        name: output name and command (``fig5``); alias: descriptive alias ('' for none).
        summary: what it computes and writes (the command's ``--help``); accuracy: a statement
            of its numerical accuracy.
        title: the line ``replicate --help`` lists it with, at most :data:`TITLE_WIDTH`
            characters with its alias (default: ``summary`` up to its first colon).
        compute, plot: see the module docstring.
        options: its own options (values arrive in ``RunConfig.options``).
        in_all: whether ``replicate all`` runs it.
        output_name: the output name for a configuration, when it depends on the options
            (``continue_lambda0``); default: ``name``.
        sparse: columns that apply to some rows only (missing elsewhere, see
            :func:`replicate.output.csv_text`).
        default_model: the model variant when ``--model`` is not given.
        report: the command's final line from its sidecar record (default: what was written
            where and how long it took).
        json_result: the sidecar key that ``--json`` prints (commands without it have no
            ``--json``).
        models: the model variants it can be run with (``replicate all --model`` skips it for
            the others); models_why: why not the others (for the message).
        check: the check of its options as a whole (ranges, files, addresses) run before any
            work, before the output folder is even touched: ParameterError or OutputError
            with one line (exit status 2); what it returns is ignored. The options one by one
            are checked on the command line (:class:`Option` bounds).
        record: the shape of its own sidecar fields that its plot and final line read
            (:func:`replicate.schemas.sidecar`), checked before a sidecar read back is used.
        failure: what makes a finished result fail, from its record ("" if it does not): the
            set is written, the command then says why in one line, exit status 1.
    """

    name: str
    alias: str
    summary: str
    compute: Callable[[RunConfig], FigureData]
    plot: Callable[[FigureData], Any]
    accuracy: str = ""
    options: tuple[Option, ...] = ()
    in_all: bool = True
    #: the model variant when --model is not given: the paper's figures use ``published`` (they
    #: reproduce the paper); beyond-the-paper physics that needs an energy (landscape, pull)
    #: uses ``variational``
    default_model: str = "published"
    output_name: Callable[[RunConfig], str] | None = None
    sparse: Collection[str] = ()
    report: Callable[[dict[str, Any]], str] | None = None
    json_result: str | None = None
    title: str = ""
    models: tuple[str, ...] = tuple(sorted(F_L))
    models_why: str = ""
    check: Callable[[RunConfig], Any] | None = None
    record: Mapping[str, Any] = field(default_factory=dict)
    failure: Callable[[dict[str, Any]], str] | None = None

    def __post_init__(self) -> None:
        if not self.models or not set(self.models) <= set(F_L) or \
                self.default_model not in self.models:
            raise ValueError(f"{self.name}: models {self.models} must be variants of "
                             f"{sorted(F_L)} and hold its default {self.default_model}")
        if len(self.listing) > TITLE_WIDTH:
            raise ValueError(f"the title of {self.name} is longer than {TITLE_WIDTH} characters "
                             f"in the command list: {self.listing!r}")

    @property
    def listing(self) -> str:
        """Its line in ``replicate --help``: the title and the alias (``(alias: tension)``)."""
        title = self.title or self.summary.split(":")[0].rstrip(".")
        return title + (f" (alias: {self.alias})" if self.alias else "")

    def refuses(self, model: str) -> str:
        """Why it cannot run with ``model`` ("" if it can)."""
        if model in self.models:
            return ""
        return (f"{self.name} runs with --model {' or '.join(self.models)} only"
                + (f": {self.models_why}" if self.models_why else ""))

    def config_of(self, cfg: RunConfig) -> dict[str, Any]:
        """The sidecar's ``config``: the run's configuration without the options that are
        not :attr:`Option.recorded`."""
        hidden = {o.name for o in self.options if not o.recorded}
        return {k: v for k, v in cfg.as_dict().items() if k not in hidden}

    def name_for(self, cfg: RunConfig) -> str:
        return self.output_name(cfg) if self.output_name else self.name

    @property
    def sparse_columns(self) -> tuple[str, ...]:
        """The columns the writer may leave empty in a converged row: the spec's ``sparse``
        ones and the derived quantities a solution may lack (the radius of a flat shape,
        :data:`replicate.solver.OPTIONAL_DERIVED`)."""
        return (*self.sparse, *OPTIONAL_DERIVED)


def validate(spec: FigureSpec, cfg: RunConfig) -> None:
    """Check a run's configuration as a whole before any work: the model is one the spec runs
    with and its options pass the spec's :attr:`FigureSpec.check` (ParameterError or
    OutputError with one line)."""
    why = spec.refuses(cfg.model)
    if why:
        raise ParameterError(why)
    if spec.check is not None:
        spec.check(cfg)


def run_figure(spec: FigureSpec, cfg: RunConfig, out: str | Path = ".",
               command: str | None = None) -> dict[str, Any]:
    """Compute, write the tables, plot from them and commit the set; returns the record as
    the run made it (the sidecar's, with the run's measurements and facts: ``seconds``,
    ``compute_seconds``, ``command``, ``created_utc``; see :mod:`replicate.output`). The
    configuration is checked first (:func:`validate`), then the output folder is checked and
    held (:func:`replicate.output.folder_lock`, re-entrant) before anything is computed."""
    t0 = time.perf_counter()
    cfg = replace(cfg, out=Path(out))
    name = spec.name_for(cfg)
    validate(spec, cfg)
    with output.folder_lock(out):
        for final in output.paths(out, name).values():
            output.replaceable(final)  # a link or folder in the way: refused before the work
        run = output.run_facts(command or f"replicate {spec.name}")
        with progress.stage(name, count=False):
            data = spec.compute(cfg)
        run["compute_seconds"] = time.perf_counter() - t0
        staged = output.OutputSet(Path(out), name)
        try:
            written = {"": staged.table(data.table, sparse=spec.sparse_columns)}
            for key, table in data.extra.items():
                written[key] = staged.table(table, key, sparse=spec.sparse_columns)
            for key, (rel, text) in data.files.items():
                staged.member(key, rel, text)
            for rel, text in data.companions.items():
                staged.companion(rel, text)
            record = {
                **output.provenance(),
                "figure": name, "alias": spec.alias, "description": spec.summary,
                "accuracy": spec.accuracy, "config": spec.config_of(cfg), **data.meta,
            }
            # plot from what a reader of the files sees (the figure --replot redraws)
            seen = FigureData(output.read_csv_text(written.pop("")),
                              output.split_measured(record)[0],
                              {k: output.read_csv_text(v) for k, v in written.items()})
            staged.figure(spec.plot(seen))
            run["seconds"] = time.perf_counter() - t0
            return staged.commit(record, run)
        except BaseException:
            staged.discard()
            raise


def failed(spec: FigureSpec, record: dict[str, Any]) -> str:
    """Why a finished run of ``spec`` failed ("" if it did not; :attr:`FigureSpec.failure`)."""
    return spec.failure(record) if spec.failure is not None else ""


def load(spec: FigureSpec, out: str | Path = ".", name: str | None = None,
         without: Collection[str] = ()) -> FigureData:
    """A figure's outputs read back from ``out``: the sidecar checked against the spec's
    schema (:func:`replicate.schemas.sidecar`), every file against its digest
    (:func:`replicate.output.load`), as its plot takes them."""
    loaded = output.load(name or spec.name, out, schema=schemas.sidecar(spec.record),
                         without=without)
    tables = dict(loaded.tables)
    return FigureData(tables.pop("", pd.DataFrame()), loaded.record, tables)


def replot(spec: FigureSpec, out: str | Path = ".", name: str | None = None) -> dict[str, Any]:
    """Redraw a figure from its CSV(s) and sidecar under ``out`` without solving anything; the
    PNG (which need not be there: it is what a replot makes) and the sidecar's record of it are
    replaced as one set, and the run record gains ``replotted_utc``. Returns the record as
    :func:`run_figure` does."""
    name = name or spec.name
    with output.folder_lock(out):
        data = load(spec, out, name, without=("png",))
        staged = output.OutputSet(Path(out), name)
        try:
            staged.figure(_drawn(spec, data, output.paths(out, name)["json"]))
            record = dict(data.meta)
            digests = dict(record.pop("digests", {}))
            outputs = dict(record.pop("outputs", {}))
            staged.adopt({k: (output.file_of(out, name, k, rel), digests.get(k, ""))
                          for k, rel in outputs.items() if k not in ("png", "json")})
            run = {**(output.load_run(name, out) or {}), "replotted_utc": output.utc_now()}
            return staged.commit(record, run)
        except BaseException:
            staged.discard()
            raise


def _drawn(spec: FigureSpec, data: FigureData, sidecar: Path):
    """``spec.plot(data)`` for a set read back; a record that passed its schema but still
    lacks what the plot reads (a table or value of the wrong shape) is the set's fault, not a
    bug of the plot: :class:`replicate.output.InvalidOutput` naming the sidecar."""
    try:
        return spec.plot(data)
    except (KeyError, IndexError, TypeError, ValueError, AttributeError) as exc:
        raise output.InvalidOutput(f"{sidecar} and its tables do not hold what {spec.name} "
                                   f"draws ({type(exc).__name__}: {exc})"[:300]) from None


def physics_options() -> tuple[Option, ...]:
    """--kappa, --lambda0, --d0, --coat-area with the paper's values as defaults (units in the
    help, from the parameter registry)."""
    defaults = Params()
    return tuple(Option(k, "float", getattr(defaults, k), parameter(k).description)
                 for k in NAMES)


def physics_params(cfg: RunConfig) -> Params:
    """The :class:`~replicate.model.Params` of a command with :func:`physics_options`."""
    return Params(model=cfg.model, **{k: cfg.options[k] for k in NAMES})


def check_physics(cfg: RunConfig) -> None:
    """The :attr:`FigureSpec.check` of a command whose options are :func:`physics_options`:
    they make valid parameters together (coat area below the domain's, ...)."""
    physics_params(cfg)
