"""Benchmark: phase boundaries by two-parameter fold continuation (replicate.foldcurve).

Targets on 2 cores (issue 13): one fold curve across D0 0.0155-0.020 (lambda0 folds, kappa 168,
coat 37,700 nm^2, published) <= 10 s; the cusp <= 3 s (the bisection over traced curves it
replaces took ~13 s: ``replicate cusp --param lambda0 --second d0 --second-from 0.015
--second-to 0.017 --kappa 168``).

Then Fig 8's planes (replicate.figures.fig8.planes: lambda0-kappa at coat 37,700 / D0 0.015,
coat-D0 at kappa 42 / lambda0 0.01, lambda0-D0 at coat 37,700 / kappa 42; p1 = x over its
paper range, p2 = y), both models: the fold curve over the whole y range, and
:func:`replicate.foldcurve.folds_along` at the figure's y grid (24 values by default).

Run: python bench/foldcurve.py [--resolution N] [--skip-planes]
Prints wall and CPU seconds (the machine may be shared: CPU time is the fairer number).
"""

import sys
import time

from replicate import Params
from replicate.figures.fig8 import grid_values, planes
from replicate.foldcurve import find_cusp, fold_curve, folds_along, folds_at
from replicate.membrane import curve as analyse_curve
from replicate.parameters import parameter

BASE = Params(kappa=168, coat_area=37700)
LAM = (0.005, 0.1)
#: The cusp D0 (1/nm) of the deleted bisection on a spline fold indicator (commit a173a5d),
#: the benchmark's point of comparison.
BISECTION = 0.015455056381374311


def line(name: str, fc) -> None:
    q2 = parameter(fc.p2)
    cusp = f"cusp {q2.symbol} = {fc.cusp.value2:.9g} {q2.unit}" if fc.cusp else "no cusp"
    print(f"{name:<48} {fc.seconds:>7.2f} {fc.cpu_seconds:>7.2f} {fc.n_solves:>6} "
          f"{len(fc.table):>5}  {cusp}", flush=True)


def timed(f, *args, **kw):
    t0, c0 = time.perf_counter(), time.process_time()
    out = f(*args, **kw)
    return out, time.perf_counter() - t0, time.process_time() - c0


if __name__ == "__main__":
    n = int(sys.argv[sys.argv.index("--resolution") + 1]) if "--resolution" in sys.argv else 24
    print(f"{'case':<48} {'wall s':>7} {'cpu s':>7} {'solves':>6} {'rows':>5}")
    curve = fold_curve(BASE, "lambda0", "d0", (0.0155, 0.020), p1_range=LAM)
    line("fold curve lambda0(D0), D0 0.0155-0.020", curve)
    cusp = find_cusp(BASE, "lambda0", "d0", (0.015, 0.017), p1_range=LAM)
    line("cusp of the lambda0 folds, D0 0.015-0.017", cusp)
    whole = fold_curve(BASE, "lambda0", "d0", (0.015, 0.020), p1_range=LAM)
    line("whole curve through the cusp, D0 0.015-0.020", whole)
    c = cusp.cusp.value2
    print(f"  cusp D0 {c:.10f} (estimated rel. error {cusp.cusp.rel_error:.1e}); bisection "
          f"fixture {BISECTION:.10f}: {1 - BISECTION / c:.1e} below; whole curve "
          f"{whole.cusp.value2:.10f} ({whole.cusp.value2 / c - 1:+.1e})")

    print("\nfold curve vs one-parameter traces (membrane.curve):")
    for d0 in (0.016, 0.018, 0.020):
        (an, wall, _) = timed(analyse_curve, BASE.with_(d0=d0), "lambda0", *LAM)
        direct = folds_at(curve, d0)
        for name, f in zip(("lower", "upper"), sorted(an.folds, key=lambda f: f.height),
                           strict=True):
            p = direct[name]
            print(f"  D0 {d0:.3f} {name:<5}: lambda0 {p.value1:.9f} vs {f.value:.9f} "
                  f"(rel {p.value1 / f.value - 1:+.1e}), l {p.length_nm:.3f} vs "
                  f"{f.height:.3f} nm (trace {wall:.1f} s)")

    if "--skip-planes" in sys.argv:
        raise SystemExit
    print(f"\nFig 8 planes: fold curve over the y range; folds_along at {n} y values")
    print(f"{'plane':<28} {'model':<12} {'curve s':>8} {'along s':>8} {'cpu s':>7} "
          f"{'y with folds':>12}  cusp / message")
    for model in ("published", "variational"):
        for plane in planes(model):
            ys = grid_values(plane.y, n)
            (fc, wall_fc, _) = timed(fold_curve, plane.base, plane.x, plane.y,
                                     (float(ys[0]), float(ys[-1])))
            (along, wall, cpu) = timed(folds_along, plane.base, plane.x, plane.y, ys)
            with_folds = sum(bool(v) for v in along.values())
            q2 = parameter(plane.y)
            note = (f"cusp {q2.symbol} = {fc.cusp.value2:.7g} {q2.unit}" if fc.cusp else
                    fc.message[:70])
            print(f"{plane.name:<28} {model:<12} {wall_fc:>8.2f} {wall:>8.2f} {cpu:>7.2f} "
                  f"{with_folds:>5}/{len(ys):<6}  {note}", flush=True)
