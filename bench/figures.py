"""Benchmark of ``replicate all``: what it does, as it does it.

    python bench/figures.py [fig7 fig8 ...] [--quick] [--tol 1e-4] [--workers N]

Runs the figures like ``replicate all`` (:func:`replicate.batch.run_all`: the same jobs on
``--workers`` processes, default the CPUs this process may use; the claims ledger last, in
place, reading the figures this run wrote and adopting the computations it ran beside them)
into one temporary folder, and prints per figure (or ledger computation, ``study:...``) its
wall seconds (from its run record; a job's figures run one after another in one worker), its
CPU seconds (user + system, its worker's processes included, fig8's line workers too) and its
solves by kind (cold / warm / trace / pulled / fold: count, failed, CPU; those of fig8's line
workers from its run record). Then the totals: wall, CPU of the whole run
(this process and every child), and the CPU per solve against the warm-solve floor (the
median CPU of a warm-started solve of a dome from a state 5 % away in lambda0, measured
here): the factor CPU / (solves x floor) says how much of the run is not solving, and its
two parts are printed beside it (the solves' own CPU against solves x floor: how much harder
the run's solves are than the floor's small warm dome; the CPU outside solves).
The machine may be shared: the CPU seconds are the steadier number.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time

from replicate.batch import run_all
from replicate.bench import STATES, WARM_OFFSET
from replicate.membrane import equilibrium
from replicate.parallel import default_workers, single_threaded_blas
from replicate.pipeline import QUICK_TOL, RunConfig
from replicate.registry import registry
from replicate.solver import SolverSettings, solve

KINDS = ("cold", "warm", "trace", "pulled", "fold")


def warm_floor_s(tol: float, repeat: int = 15) -> float:
    """Median CPU seconds of a warm-started solve of the benchmark dome (replicate.bench)."""
    settings = SolverSettings(tol=tol)
    params = STATES["dome"]
    guess = equilibrium(params.with_(lambda0=params.lambda0 * (1 + WARM_OFFSET)),
                        settings=settings)
    times = []
    for _ in range(repeat):
        c0 = time.process_time()
        solve(params, guess=guess, settings=settings)
        times.append(time.process_time() - c0)
    return statistics.median(times)


def _total_cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="figures (default: all that `replicate all` runs)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--tol", type=float, default=None)
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args()
    single_threaded_blas()  # as the `replicate` command runs
    tol = args.tol or (QUICK_TOL if args.quick else SolverSettings().tol)
    workers = args.workers or default_workers()
    specs = [s for s in registry() if not args.names or s.name in args.names]
    configs = {s.name: RunConfig(model=s.default_model, quick=args.quick,
                                 settings=SolverSettings(tol=tol),
                                 options={o.name: o.default for o in s.options})
               for s in specs}
    floor = warm_floor_s(tol)
    print(f"replicate all benchmark: {'--quick, ' if args.quick else ''}tol {tol:g}, "
          f"{workers} workers, {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}, "
          f"warm-solve floor {1e3 * floor:.1f} ms CPU", flush=True)
    stats: dict[str, dict] = {}
    with tempfile.TemporaryDirectory() as out:
        t0, c0 = time.perf_counter(), _total_cpu()
        records = dict(run_all(specs, configs, out, workers, stats=stats))
        wall, cpu = time.perf_counter() - t0, _total_cpu() - c0
    head = f"{'figure':<36} {'wall s':>7} {'cpu s':>7} | " + " | ".join(
        f"{k:>5} n  fail  cpu s" for k in KINDS)
    print(head)
    print("-" * len(head))
    solves, solve_cpu = 0, 0.0
    for name, st in stats.items():
        par = records.get(name, {}).get("parallel") or {}
        if par.get("workers", 0) > 1 or par.get("dask"):  # fig8's lines ran elsewhere
            for part, by_kind in (par.get("solves") or {}).items():
                for kind, v in by_kind.items():
                    st[part][kind] = st[part].get(kind, 0) + v
        seconds = records[name]["seconds"] if name in records else float("nan")
        cells = " | ".join(f"{st['calls'].get(k, 0):>7} {st['failed'].get(k, 0):>5} "
                           f"{st['solve_cpu'].get(k, 0.0):>6.1f}" for k in KINDS)
        solves += sum(st["calls"].values())
        solve_cpu += sum(st["solve_cpu"].values())
        print(f"{name:<36} {seconds:>7.1f} {st['cpu']:>7.1f} | {cells}")
    print(f"{'total':<36} {wall:>7.1f} {cpu:>7.1f} | {solves} solves, CPU / (solves x floor) "
          f"= {cpu / (solves * floor):.2f}")
    # the factor's two parts: what a solve costs against the floor, and the CPU outside solves
    print(f"{'':<36} {'':>7} {'':>7} | solves' CPU {solve_cpu:.1f} s = "
          f"{solve_cpu / (solves * floor):.2f} x solves x floor; outside solves "
          f"{cpu - solve_cpu:.1f} s ({(cpu - solve_cpu) / cpu:.0%})")


if __name__ == "__main__":
    main()
