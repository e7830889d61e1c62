"""Benchmark of the fig8 grid-line runner: one N x N plane on 1 and on 2 local workers.

    python bench/fig8_bench.py [--plane lambda0_kappa] [--resolution 20] [--tol 1e-4]

Each run starts from an empty cache (a temporary folder), so every line is computed. Prints
the wall time of each run, the speed-up (1 worker / 2 workers) and the time per solve of the
serial run (grid points plus the fold analysis' solves; a sweep's internal retries are not
counted, so this is an upper bound). The machine is shared: numbers are noisy.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

from replicate import phase_grid
from replicate.solver import SolverSettings


def run(plane: str, n: int, tol: float, workers: int) -> tuple[float, int, int]:
    p = next(q for q in phase_grid.planes() if q.name == plane)
    lines = phase_grid.lines_of(p, n, SolverSettings(tol=tol))
    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        report = phase_grid.run_lines(lines, cache, workers=workers)
        seconds = time.perf_counter() - t0
    points = sum(len(r["points"]) for r in report.results.values())
    solves = points + sum(r["analysis_solves"] for r in report.results.values())
    return seconds, points, solves


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plane", default="lambda0_kappa",
                    choices=[p.name for p in phase_grid.planes()])
    ap.add_argument("--resolution", type=int, default=20)
    ap.add_argument("--tol", type=float, default=SolverSettings().tol)
    args = ap.parse_args()
    print(f"fig8 benchmark: plane {args.plane}, {args.resolution} x {args.resolution}, "
          f"tol {args.tol:g}, {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}")
    times = {}
    for workers in (1, 2):
        seconds, points, solves = run(args.plane, args.resolution, args.tol, workers)
        times[workers] = seconds
        print(f"  workers={workers}: {seconds:7.1f} s  ({points} grid points, {solves} solves, "
              f"{seconds / args.resolution:.2f} s per line)")
        if workers == 1:
            per_solve = seconds / solves
    print(f"  speed-up 1 -> 2 workers: {times[1] / times[2]:.2f}x")
    print(f"  serial time per solve: {1e3 * per_solve:.1f} ms "
          f"(per grid point incl. fold analysis: {1e3 * times[1] / args.resolution**2:.0f} ms)")


if __name__ == "__main__":
    main()
