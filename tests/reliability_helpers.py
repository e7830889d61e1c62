"""Stand-ins for the expensive parts of fig8, for tests of the cache and of interruptions:
a well-formed line record without solving anything, and a slow line that leaves its pid."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from replicate import phase_grid


def synthetic_line(line: phase_grid.Line) -> dict[str, Any]:
    """A record of the schema of :func:`replicate.phase_grid.compute_line` for ``line``: every
    point converged (lengths 50, 51, ... nm)."""
    points = [{"value": v, "converged": True, "start": "cold" if k == 0 else "warm",
               "reason": "", "length_nm": 50.0 + k, "radius_nm": 40.0, "energy_pN_nm": 300.0,
               "energy_over_kappa": 7.0, "n_nodes": 500} for k, v in enumerate(line.values)]
    return {"points": points, "sweep_seconds": 0.1}


def synthetic_boundary(ys: tuple[float, ...]) -> dict[str, Any]:
    """A record of the schema of :func:`replicate.phase_grid.plane_boundary`: no fold."""
    return {"curve": [], "lines": [[] for _ in ys], "states": [[] for _ in ys], "cusps": [],
            "n_solves": 0, "message": "test: no fold", "seconds": 0.1}


def slow_line(line: phase_grid.Line) -> dict[str, Any]:
    """A line that takes ``0.5 + 20 * index`` seconds (lines 0 finish, the others do not) and
    writes its worker's pid to ``$RELIABILITY_PIDS/<name>``."""
    Path(os.environ["RELIABILITY_PIDS"], line.name).write_text(str(os.getpid()))
    time.sleep(0.5 + 20.0 * line.index)
    return synthetic_line(line)


def sleeper(i: int, seconds: float) -> dict[str, Any]:
    """A generic task: sleeps, returns its number and the pid that ran it."""
    time.sleep(seconds)
    return {"i": i, "pid": os.getpid()}


def blas_threads(i: int) -> dict[str, Any]:
    """A task that reports the largest BLAS thread pool of the process running it."""
    from threadpoolctl import threadpool_info

    return {"i": i, "threads": max((p["num_threads"] for p in threadpool_info()
                                    if p["user_api"] == "blas"), default=0)}
