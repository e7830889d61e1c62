"""Command-line interface: thin wrappers that parse, call the library and report.

Every command that writes outputs is a :class:`~replicate.pipeline.FigureSpec` turned into a
click command here. Errors are one line on stderr, and an exit status means one thing: 0 done
(or agreed), 2 bad input (an option, a file read back that is not what the project wrote, an
unusable output or cache folder: always before any work where it can be known then), 1 a result
that fails (a solve that does not converge, an incomplete computation, a cross-check that
disagrees, no cusp in the range; a failing result's outputs are written first); Ctrl-C exits
with 130 and SIGTERM with 143 after the same clean-up (workers stopped, nothing half-written). A
computation that succeeded with a caveat (e.g. a partial trace kept by ``--allow-partial``)
says so on stderr, one ``Warning:`` line each.
"""

from __future__ import annotations

import functools
import json
import os
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import click
import numpy as np

from . import __version__, output, progress
from .click_types import Number
from .model import F_L, ParameterError, Params
from .output import OutputError, _jsonable
from .parallel import single_threaded_blas
from .parameters import NAMES
from .pipeline import (
    QUICK_TOL,
    FigureError,
    FigureSpec,
    Option,
    RunConfig,
    failed,
    physics_options,
    replot,
    run_figure,
    validate,
)
from .solver import SolveError, SolverSettings

#: The tolerances the accuracy study covers (replicate accuracy): results outside mean nothing.
TOL_RANGE = (1e-8, 1e-2)


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that the same clean-up runs."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise _Terminated


class OneLineErrors(click.Group):
    """A click group whose errors are one line, without usage text or traceback.

    An exception nobody expected (a bug) is one line too, naming its type; set
    ``REPLICATE_TRACEBACK=1`` to see the traceback instead."""

    def invoke(self, ctx: click.Context):  # noqa: D102
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt as exc:  # before click's own handler prints an empty line
            raise click.exceptions.Abort() from exc

    def main(self, *args, **kwargs):  # noqa: D102
        kwargs["standalone_mode"] = False
        try:
            rv = super().main(*args, **kwargs)
        except click.exceptions.Exit as exc:
            sys.exit(exc.exit_code)
        except (click.exceptions.Abort, KeyboardInterrupt) as exc:
            # click turns KeyboardInterrupt (and so SIGTERM, see _on_sigterm) into Abort
            if isinstance(exc, _Terminated) or isinstance(exc.__cause__, _Terminated):
                click.echo("Terminated.", err=True)
                sys.exit(143)
            click.echo("Aborted.", err=True)
            sys.exit(130)
        except click.exceptions.NoArgsIsHelpError as exc:
            click.echo(exc.ctx.get_help())
            sys.exit(0)
        except click.ClickException as exc:
            click.echo(f"Error: {exc.format_message()}".replace("\n", " "), err=True)
            sys.exit(exc.exit_code)
        except (ParameterError, OutputError) as exc:
            click.echo(f"Error: {exc}", err=True)
            sys.exit(2)
        except (SolveError, FigureError) as exc:
            click.echo(f"Error: {exc}", err=True)
            sys.exit(1)
        except Exception as exc:
            if os.environ.get("REPLICATE_TRACEBACK"):
                raise
            text = f"{type(exc).__name__}: {exc}".replace("\n", " ")
            click.echo(f"Error: unexpected {text} (a bug: please report it; "
                       "REPLICATE_TRACEBACK=1 shows the traceback)", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


class SpecGroup(OneLineErrors):
    """Adds one command per output-writing spec (its name and its alias)."""

    def _spec_commands(self) -> dict[str, click.Command]:
        if not hasattr(self, "_commands_of_specs"):
            from .registry import specs

            cmds = {}
            for spec in specs():
                cmds[spec.name] = make_command(spec, spec.name)
                if spec.alias:
                    cmds[spec.alias] = make_command(spec, spec.alias)
            self._commands_of_specs = cmds
        return self._commands_of_specs

    def list_commands(self, ctx):
        """Every command once, under its name (an alias is said in its help line and still
        works as a command, :meth:`get_command`)."""
        from .registry import specs

        return sorted(set(super().list_commands(ctx)) | {spec.name for spec in specs()})

    def get_command(self, ctx, name):
        cmd = super().get_command(ctx, name)
        if cmd is None and not hasattr(self, "_commands_of_specs"):
            from .registry import spec_named

            spec = spec_named(name)  # one module, not all of them (~0.1 s a process)
            cmd = None if spec is None else make_command(spec, name)
        return cmd or self._spec_commands().get(name)


def stacked(opts: list[Callable]) -> Callable:
    """One decorator applying click option decorators in the order listed (as in --help)."""

    def decorate(f: Callable) -> Callable:
        for opt in reversed(opts):
            f = opt(f)
        return f

    return decorate


def click_option(opt: Option) -> Callable:
    """The click option of a typed :class:`Option`."""
    flag = opt.cli_name or f"--{opt.name.replace('_', '-')}"
    if opt.kind == "flag":
        if "/" in flag:
            return click.option(flag, opt.name, default=opt.default, show_default=True,
                                help=opt.help)
        return click.option(flag, opt.name, is_flag=True, default=bool(opt.default),
                            help=opt.help)
    lo, hi = opt.bounds or (None, None)
    kinds = {"int": Number(lo, hi, integer=True), "float": Number(lo, hi),
             "str": str, "choice": click.Choice(list(opt.choices)),
             "path": click.Path(file_okay=False, path_type=Path)}
    return click.option(flag, opt.name, type=kinds[opt.kind], default=opt.default,
                        show_default=opt.default is not None, help=opt.help)


def model_option(default: str | None = "published") -> Callable:
    shown = f" [default: {default}]" if default else \
        " [default: published for the paper's figures, variational for landscape and pull]"
    return click.option(
        "--model", type=click.Choice(sorted(F_L)), default=default,
        help="Model variant: 'published' (f_L = 1/2, the authors' code, reproduces the paper) "
             "or 'variational' (f_L = 1, the Euler-Lagrange equation of the energy)." + shown)


def tol_option(default: float | None = None, help_default: str | None = None) -> Callable:
    return click.option(
        "--tol", type=Number(*TOL_RANGE), default=default,
        show_default=default is not None,
        help="solve_bvp tolerance (relative collocation residual), within the range the "
             f"accuracy study covers ({TOL_RANGE[0]:g}..{TOL_RANGE[1]:g})"
             + (f" [default: {help_default}]." if help_default else "."))


def out_option() -> Callable:
    return click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path),
                        default=Path("."), show_default=True,
                        help="Output root: writes DIR/data/ and DIR/figures/.")


def common_options(f: Callable, model_default: str | None = "published") -> Callable:
    """Options every output-writing command shares (``--model`` defaulting to
    ``model_default``; None: each figure's own default, for ``replicate all``)."""
    return stacked([
        model_option(model_default),
        click.option("--quick", is_flag=True,
                     help=f"Reduced version for CI: fewer points, tol {QUICK_TOL:g}."),
        tol_option(help_default=f"{SolverSettings().tol:g}, or {QUICK_TOL:g} with --quick"),
        out_option(),
        click.option("--replot", "replot_only", is_flag=True,
                     help="Redraw the figure from its CSV and sidecar under --out, solving "
                          "nothing."),
        click.option("--quiet", "-q", is_flag=True,
                     help="No progress display (it is shown only when stderr is a terminal, "
                          "and never with --json); the final line stays."),
        click.option("--verbose", "-v", is_flag=True,
                     help="One line on stderr per failed solve and per restart of a sweep."),
    ])(f)


def show_progress(quiet: bool, verbose: bool, as_json: bool = False) -> bool:
    """Switch the live progress display on when stderr is a terminal and neither ``--quiet``
    nor ``--json`` was given (and the per-failure lines with ``--verbose``); returns whether
    it is on."""
    on = sys.stderr.isatty() and not quiet and not as_json
    progress.configure(on, verbose)
    return on


def run_config(model: str, quick: bool, tol: float | None, options: dict,
               shown: bool = False) -> RunConfig:
    tol = tol if tol is not None else (QUICK_TOL if quick else SolverSettings().tol)
    return RunConfig(model=model, quick=quick, settings=SolverSettings(tol=tol),
                     progress=shown, options=options)


def echo_warnings(record: dict) -> None:
    """The caveats of a finished computation (sidecar ``warnings``), one stderr line each."""
    for text in record.get("warnings") or ():
        click.echo(f"Warning: {text}", err=True)


def written_line(name: str, record: dict) -> str:
    """The final line of a command: what was written where and how long it took."""
    return f"{name}: {record['seconds']:.1f} s -> {record['outputs'].get('png', '')}"


def make_command(spec: FigureSpec, name: str) -> click.Command:
    """The click command of a spec (under its name or its alias)."""
    help_text = f"{spec.summary}" + (f"\n\nAccuracy: {spec.accuracy}" if spec.accuracy else "")
    if spec.output_name is None:
        help_text += (f"\n\nWrites data/{spec.name}.csv, data/{spec.name}.json and "
                      f"figures/{spec.name}.png.")

    def command(model, quick, tol, out, replot_only, quiet, verbose, as_json=False, **options):
        shown = show_progress(quiet, verbose, as_json)
        cfg = replace(run_config(model, quick, tol, options, shown), out=out)
        if replot_only:
            record = replot(spec, out, spec.name_for(cfg))
            click.echo(f"{spec.name_for(cfg)}: replotted -> {record['outputs']['png']}")
            return
        record = run_figure(spec, cfg, out, command=f"replicate {name}")
        echo_warnings(record)
        if as_json:
            click.echo(json.dumps(_jsonable({**record[spec.json_result],
                                             "seconds": record["seconds"]})))
        else:
            click.echo((spec.report or (lambda r: written_line(spec.name_for(cfg), r)))(record))
        why = failed(spec, record)
        if why:  # the set is written (it says what failed); the result fails: exit status 1
            raise FigureError(why)

    opts = [click_option(o) for o in spec.options]
    if spec.json_result:
        opts.append(click.option("--json", "as_json", is_flag=True,
                                 help="Print exactly one JSON object."))
    entry = common_options(stacked(opts)(command), spec.default_model)
    return click.command(name, help=help_text, short_help=spec.listing)(entry)


@click.group(cls=SpecGroup, context_settings={"help_option_names": ["-h", "--help"]},
             no_args_is_help=True)
@click.version_option(__version__, prog_name="replicate")
def cli() -> None:
    """Reproduce Mahapatra & Rangamani, 'Formation of protein-mediated tubes is governed by a
    snapthrough transition', from first principles.

    Each figure command writes data/<fig>.csv (units in the column names), data/<fig>.json
    (parameters, solver settings, version, run time) and figures/<fig>.png.
    """


@cli.command("cusp", short_help="The cusp of a fold pair in two parameters (nothing written)")
@click.option("--param", type=click.Choice(list(NAMES)), default="lambda0", show_default=True,
              help="Parameter of the folding curves.")
@click.option("--from", "lo", type=Number(), default=None,
              help="Low end of its range (its units) [default: the paper's range].")
@click.option("--to", "hi", type=Number(), default=None,
              help="High end of its range (its units) [default: the paper's range].")
@click.option("--second", type=click.Choice(list(NAMES)),
              default="d0", show_default=True, help="Parameter in which the fold pair is born.")
@click.option("--second-from", "s_lo", type=Number(), required=True,
              help="Low end of the search interval for --second (its units).")
@click.option("--second-to", "s_hi", type=Number(), required=True,
              help="High end of the search interval for --second (its units).")
@stacked([click_option(o) for o in physics_options()])
@model_option()
@tol_option(SolverSettings().tol)
@click.option("--json", "as_json", is_flag=True, help="Print exactly one JSON object.")
def cusp_cmd(param, lo, hi, second, s_lo, s_hi, kappa, lambda0, d0, coat_area, model, tol,
             as_json) -> None:
    """Locate the cusp: the value of --second at which the fold pair in --param is born, as the
    point of the two-parameter fold curve where --second is extremal (replicate.foldcurve)."""
    from .foldcurve import find_cusp
    from .parameters import parameter, value_range

    if param == second:
        raise ParameterError("--second must differ from --param")
    q, q2 = parameter(param), parameter(second)
    base = Params(kappa=kappa, lambda0=lambda0, d0=d0, coat_area=coat_area, model=model)
    lo, hi = value_range(param, lo, hi, base, ("--from", "--to"))
    s_lo, s_hi = value_range(second, s_lo, s_hi, base, ("--second-from", "--second-to"))
    found = find_cusp(base, param, second, (s_lo, s_hi), SolverSettings(tol=tol), (lo, hi))
    c = found.cusp
    if c is None:  # a result (the search ran and found none), not bad input: exit status 1
        raise FigureError(f"no cusp of the {param} folds for {second} in "
                          f"[{s_lo:g}, {s_hi:g}] {q2.unit}: {found.message}")
    record = {"param": param, "second": second, "cusp": c.value2, "unit": q2.unit,
              "value_param": c.value1, "length_nm": c.length_nm, "rel_error": c.rel_error,
              "n_solves": found.n_solves, "seconds": found.seconds, "model": base.model}
    if as_json:
        click.echo(json.dumps(_jsonable(record)))
    else:
        click.echo(f"cusp of the {param} folds at {second} = {c.value2:.7g} {q2.unit} "
                   f"({param} = {c.value1:.6g} {q.unit}, l = {c.length_nm:.1f} nm; "
                   f"{found.n_solves} solves, {found.seconds:.1f} s; nothing written)")


@cli.command("all", short_help="Every figure and the ledger, then a table of run times")
@functools.partial(common_options, model_default=None)
@click.option("--workers", type=Number(1, 64, integer=True), default=None,
              help="Processes the figures run on (default: the CPUs this process may use; 1: "
                   "one after another in this process).")
def all_cmd(model, quick, tol, out, replot_only, quiet, verbose, workers) -> None:
    """Every figure and the ledger (in a terminal: how many are done, and what is left), on
    every core: the figures and the ledger's own computations as independent jobs, the ledger
    last (replicate.batch); then a table of run times. With --model, a command that cannot run
    with that model is skipped (one Warning line each, before any work); the folder is held for
    the whole run."""
    from .batch import run_all
    from .parallel import default_workers
    from .registry import registry

    specs: list[FigureSpec] = []
    configs: dict[str, RunConfig] = {}
    skipped: list[str] = []
    for spec in registry():
        why = spec.refuses(model) if model and not replot_only else ""
        if why:
            skipped.append(why)
            continue
        specs.append(spec)
        if not replot_only:
            cfg = replace(run_config(model or spec.default_model, quick, tol,
                                     {o.name: o.default for o in spec.options}), out=Path(out))
            validate(spec, cfg)  # every configuration checked before the first computation
            configs[spec.name] = cfg
    times, failures = [], []
    t0 = time.perf_counter()
    with output.folder_lock(out):  # an unusable or busy --out fails here, before any work
        for why in skipped:
            click.echo(f"Warning: skipping {why}", err=True)
        shown = show_progress(quiet, verbose)
        with progress.stage("replicate all", total=len(specs), unit="figure") as line:
            if replot_only:
                for spec in specs:
                    line.show(spec.name)
                    started = time.perf_counter()
                    replot(spec, out, spec.name)
                    times.append((spec.name, time.perf_counter() - started))
                    line.advance(now=spec.name)
            else:
                configs = {n: replace(c, progress=shown) for n, c in configs.items()}
                by_name = {s.name: s for s in specs}

                def done(name: str, record: dict) -> None:
                    echo_warnings(record)
                    line.advance(now=name)

                for name, record in run_all(specs, configs, out,
                                            workers or default_workers(), done):
                    times.append((name, record["seconds"]))
                    if why := failed(by_name[name], record):
                        failures.append(why)
    width = max((len(n) for n, _ in times), default=6)
    click.echo(f"{'figure':<{width}}  seconds")
    for name, seconds in times:
        click.echo(f"{name:<{width}}  {seconds:7.1f}")
    click.echo(f"{'total':<{width}}  {time.perf_counter() - t0:7.1f}  -> {out}")
    if failures:
        raise FigureError("; ".join(failures))


@cli.command("bench", short_help="Solver speed: cold and warm solves, sweep steps")
@click.option("--repeat", type=Number(1, 1000, integer=True), default=7, show_default=True,
              help="Warm-started solves per median (cold: half as many).")
@click.option("--tol", "tols", type=Number(*TOL_RANGE), multiple=True,
              default=(1e-4, 1e-3), show_default=True, help="Tolerance(s) to benchmark.")
def bench_cmd(repeat, tols) -> None:
    """Solver speed: cold and warm-started solve times, analytic vs finite-difference Jacobian,
    and one sweep step in each of lambda0, coat area and D0."""
    from . import bench

    t0 = time.perf_counter()
    click.echo(bench.format_table(bench.run(tuple(tols), repeat)))
    for tol in tols:
        click.echo(f"\none sweep step from kappa 42, lambda0 0.01, D0 0.015, coat 37,700 "
                   f"(tol {tol:g}):")
        click.echo(bench.format_steps(bench.step_costs(tol, repeat)))
    click.echo(f"bench: {time.perf_counter() - t0:.1f} s (nothing written)")


from .commands.compare import compare_cmd  # noqa: E402  (a plain command, not a spec)

cli.add_command(compare_cmd)


def main() -> None:
    """Console-script entry point."""
    single_threaded_blas()
    np.seterr(all="ignore")
    signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        cli()
    except SystemExit as exc:
        if exc.code in (0, None):
            _exit_done()
        raise


def _exit_done() -> None:
    """End a successful run without the interpreter's teardown of numpy, scipy, pandas and
    matplotlib (~0.15 CPU-s a process, measured): every file was written and closed inside the
    command, so only the two streams are flushed. Taken only when nothing else runs (no other
    thread, no child process) and nothing watches the process (a profiler or coverage writes
    its data at exit); otherwise the normal exit does its work."""
    import multiprocessing
    import threading

    if threading.active_count() > 1 or multiprocessing.active_children() or _watched():
        return
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a closed pipe: the normal exit says so
            return
    os._exit(0)


def _watched() -> bool:
    """A profiler, tracer, coverage or sys.monitoring tool is attached to this process."""
    if sys.getprofile() is not None or sys.gettrace() is not None or "coverage" in sys.modules:
        return True
    monitoring = getattr(sys, "monitoring", None)
    return monitoring is not None and any(monitoring.get_tool(i) for i in range(6))
