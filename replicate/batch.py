"""``replicate all`` on every core: the figures as independent jobs on worker processes, the
claims ledger's own computations beside them, the ledger last.

Every figure of ``replicate all`` is computed from its configuration alone and writes its own
output set, so the figures can run in any order and at once; only the ledger reads the others'
outputs. Its own computations (the variational Figs 6, 7, S1, fold curves, a grid, the domain
study, the cusp: :data:`replicate.ledger.sources.STUDIES`) need none of them and run as jobs
too; the ledger then judges in this process with those results adopted
(:meth:`replicate.ledger.Sources.adopt`). The jobs are submitted longest first
(:data:`PLAN`, measured run times) so that the two cores finish together.

Each output is what the serial run makes: a figure's numbers do not depend on the process
that computed them. Run facts (times, the command) go to each figure's run record as before.
Worker processes take no lock of their own: this process holds ``--out`` for the whole run
(:func:`replicate.output.folder_lock`) and each worker joins it
(:func:`replicate.output.join_held`: the files it makes are journaled into the holder's lock
file, so a killed run's leftovers are removed by the next holder). Ctrl-C or SIGTERM
terminates the workers at once; a figure that fails stops the run with its error, as in the
serial run.
"""

from __future__ import annotations

import os
import resource
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from . import output, progress
from .parallel import _exit_with_parent, _terminate_pool
from .pipeline import FigureSpec, RunConfig, run_figure
from .solver import COUNTS

#: The ledger's spec name: it runs last, in this process, reading every other output.
LEDGER = "claims"


@dataclass(frozen=True)
class Job:
    """One unit of a batch: figures run in this order in one process (``specs``) or ledger
    computations (``studies``, keys of :data:`replicate.ledger.sources.STUDIES`)."""

    specs: tuple[str, ...] = ()
    studies: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return "+".join(self.specs + self.studies)


#: The jobs of ``replicate all``, longest first (seconds on an idle 2-core machine, main as of
#: issue 26: landscape and thermal about 39 (landscape 0.63x and thermal 0.87x the CPU of the
#: 48 and 11 before, paired runs under load), fig8 31 on two workers, fold curves and Fig 7
#: variational 25, fig7 22, grid 17, fig5 14, fig6 8, fig6 variational 8, models 7, figS1 6,
#: figS1 variational 6, fig4 5, fig3 4, domain 3, cusp 2, fig2 1). Jobs that trace the same
#: curves share a process (:func:`replicate.membrane.traced`): landscape and thermal, Fig 6 and
#: models, the grid and Fig 6 variational. A figure not named here runs as a job of its own
#: after these.
PLAN: tuple[Job, ...] = (
    Job(("landscape", "thermal")), Job(("fig8",)),
    Job(studies=("fold_curves", "fig7_variational")),
    Job(("fig7",)), Job(studies=("variational_grid", "fig6_variational")), Job(("fig6", "models")),
    Job(("fig5",)), Job(("figS1",)), Job(studies=("figS1_variational",)),
    Job(("fig4",)), Job(("fig3",)), Job(studies=("domain", "cusp_published")), Job(("fig2",)),
)


def plan(names: Sequence[str]) -> list[Job]:
    """The jobs that make the figures ``names`` (the ledger's computations too when the ledger
    is among them), in :data:`PLAN` order; figures not in the plan after it."""
    wanted = set(names)
    jobs = [j for j in PLAN if (j.specs and set(j.specs) <= wanted)
            or (j.studies and LEDGER in wanted)]
    planned = {s for j in jobs for s in j.specs}
    jobs += [Job((n,)) for n in names if n not in planned and n != LEDGER]
    return jobs


def _init_worker(parent: int, out: str) -> None:
    """A batch worker: the pool's usual initializer (one BLAS thread, dies with its parent) and
    ``out`` counted as held (the parent holds its lock)."""
    _exit_with_parent(parent)
    output.join_held(out)


def measured(run: Callable[[], Any]) -> tuple[Any, dict[str, Any]]:
    """``run()`` and what it cost in this process and its finished children: ``cpu`` seconds
    (user + system) and the solves by kind (:data:`replicate.solver.COUNTS`: ``calls``,
    ``failed``, ``solve_cpu``; those of a figure's own worker processes not included)."""
    COUNTS.reset()
    c0 = _cpu()
    value = run()
    return value, {"cpu": _cpu() - c0, "calls": dict(COUNTS.calls),
                   "failed": dict(COUNTS.failed), "solve_cpu": dict(COUNTS.cpu_seconds)}


def _cpu() -> float:
    own, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def _run_job(job: Job, configs: dict[str, RunConfig], out: str,
             claims_cfg: RunConfig | None) -> dict[str, Any]:
    """Run one job in a worker: ``{"records": [(name, record), ...], "studies": exported,
    "stats": {name: cost}}`` (:func:`measured`; the studies under ``study:<keys>``)."""
    from .ledger.sources import run_studies
    from .registry import specs

    by_name = {s.name: s for s in specs()}
    records, stats = [], {}
    for n in job.specs:
        record, stats[n] = measured(lambda n=n: run_figure(by_name[n], configs[n], out,
                                                           command=f"replicate all ({n})"))
        records.append((n, record))
    exported = None
    if job.studies:
        exported, stats[f"study:{job.name}"] = measured(
            lambda: run_studies(claims_cfg, job.studies))
    return {"records": records, "studies": exported, "stats": stats}


def run_all(specs: Sequence[FigureSpec], configs: dict[str, RunConfig], out: str | Path,
            workers: int, on_done: Callable[[str, dict], None] | None = None,
            stats: dict[str, dict] | None = None) -> list[tuple[str, dict]]:
    """Every spec of ``specs`` (each with its configuration in ``configs``, by name) into
    ``out``: on ``workers`` processes as :func:`plan` says, the ledger last in this process
    with the studies adopted; with one worker, serially in this order. ``on_done`` sees each
    figure's name and record as it is committed; ``stats`` (for benchmarks) gets each job's
    cost by figure name (:func:`measured`). Returns (name, record) in the order of
    ``specs``."""
    stats = {} if stats is None else stats
    out = str(out)
    names = [s.name for s in specs]
    by_name = {s.name: s for s in specs}
    done: dict[str, dict] = {}

    def finished(name: str, record: dict) -> None:
        done[name] = record
        if on_done is not None:
            on_done(name, record)

    with output.folder_lock(out):
        studies: dict[str, Any] = {"memo": {}, "tables": {}, "computed": {}, "seconds": {}}
        if workers > 1 and len(names) > 1:
            claims_cfg = configs.get(LEDGER)
            for result in _pool(plan(names), configs, out, claims_cfg, workers):
                stats.update(result["stats"])
                for name, record in result["records"]:
                    finished(name, record)
                for part, values in (result["studies"] or {}).items():
                    studies[part].update(values)
        for name in names:
            if name in done:
                continue
            spec = by_name[name]
            if name == LEDGER and studies["memo"]:
                from .commands import claims

                spec = replace(spec, compute=lambda cfg, s=studies: claims.compute(cfg, s))
            record, stats[name] = measured(lambda spec=spec, name=name: run_figure(
                spec, configs[name], out, command=f"replicate all ({name})"))
            finished(name, record)
    return [(n, done[n]) for n in names]


def _pool(jobs: list[Job], configs: dict[str, RunConfig], out: str,
          claims_cfg: RunConfig | None, workers: int):
    """The results of ``jobs`` on a process pool, in completion order; on any exception
    (Ctrl-C included) the workers are terminated before it propagates."""
    quiet = {n: replace(c, progress=False) for n, c in configs.items()}
    pool = ProcessPoolExecutor(max_workers=min(workers, len(jobs)), initializer=_init_worker,
                               initargs=(os.getpid(), out))
    clean = False
    try:
        pending: dict[Future, Job] = {
            pool.submit(_run_job, j, quiet, out, claims_cfg and replace(claims_cfg,
                                                                         progress=False)): j
            for j in jobs}
        with progress.stage("jobs", total=len(jobs), unit="job") as line:
            while pending:
                ready, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in ready:
                    job = pending.pop(fut)
                    result = fut.result()
                    line.advance(now=f"{job.name} done; left: "
                                     f"{', '.join(j.name for j in pending.values()) or '-'}")
                    yield result
        clean = True
    finally:
        if clean:
            pool.shutdown(wait=True)
        else:
            _terminate_pool(pool)
