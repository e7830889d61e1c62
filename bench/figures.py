"""Benchmark of the figure commands: wall time, CPU time and solves by kind.

    python bench/figures.py [fig7 fig8 ...] [--quick] [--tol 1e-4] [--workers 1]

Each figure is computed into a temporary folder (fig8 with its line cache empty). Prints per
figure the wall and CPU seconds, and the solves of each kind (cold / warm / trace) with how many
failed and their CPU time; fig8 runs on ``--workers`` local processes (default 1, so that every
solve is counted in this process). The machine may be shared: CPU seconds are the steadier
number.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

from replicate.parallel import single_threaded_blas
from replicate.pipeline import QUICK_TOL, RunConfig, run_figure
from replicate.registry import registry
from replicate.solver import COUNTS, SolverSettings

KINDS = ("cold", "warm", "trace", "pulled", "fold")


def bench(spec, quick: bool, tol: float, workers: int) -> dict:
    options = {o.name: o.default for o in spec.options}
    if spec.name == "fig8":
        options["workers"] = workers
    cfg = RunConfig(quick=quick, settings=SolverSettings(tol=tol), options=options)
    COUNTS.reset()
    with tempfile.TemporaryDirectory() as out:
        t0, c0 = time.perf_counter(), time.process_time()
        run_figure(spec, cfg, out)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"wall": wall, "cpu": cpu, "calls": dict(COUNTS.calls), "failed": dict(COUNTS.failed),
            "solve_cpu": dict(COUNTS.cpu_seconds)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", help="figures (default: all that `replicate all` runs)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--tol", type=float, default=None)
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    single_threaded_blas()  # as the `replicate` command runs
    tol = args.tol or (QUICK_TOL if args.quick else SolverSettings().tol)
    specs = [s for s in registry() if not args.names or s.name in args.names]
    load = os.getloadavg()[0]
    print(f"figures benchmark: {'--quick, ' if args.quick else ''}tol {tol:g}, fig8 workers "
          f"{args.workers}, {os.cpu_count()} CPUs, load {load:.1f}")
    head = f"{'figure':<10} {'wall s':>7} {'cpu s':>7} | " + " | ".join(
        f"{k:>5} n  fail  cpu s" for k in KINDS)
    print(head)
    print("-" * len(head))
    total_wall = total_cpu = 0.0
    for spec in specs:
        r = bench(spec, args.quick, tol, args.workers)
        total_wall += r["wall"]
        total_cpu += r["cpu"]
        cells = " | ".join(f"{r['calls'].get(k, 0):>7} {r['failed'].get(k, 0):>5} "
                           f"{r['solve_cpu'].get(k, 0.0):>6.1f}" for k in KINDS)
        print(f"{spec.name:<10} {r['wall']:>7.1f} {r['cpu']:>7.1f} | {cells}", flush=True)
    print(f"{'total':<10} {total_wall:>7.1f} {total_cpu:>7.1f}")


if __name__ == "__main__":
    main()
