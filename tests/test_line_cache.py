"""Fig 8's line cache (issue 11, items 4 and 5): a corrupt cached line is recomputed, never
trusted; the key covers the modules that compute a line; --planes keeps the other planes'
cached lines.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import reliability_helpers as helpers
from cli_helpers import (
    ROOT,
    run_cli,
)

from replicate import SolverSettings, output, phase_grid
from replicate.figures import fig8
from replicate.parallel import (
    Task,
    cache_path,
    load_cached,
    result_digest,
    run_tasks,
    store,
)

# ---------------------------------------------------------------- 4-5. the fig8 line cache



def one_line() -> tuple[phase_grid.Line, Task]:
    (line,) = phase_grid.lines_of(phase_grid.planes()[0], 3, SolverSettings(tol=1e-3))[:1]
    return line, phase_grid.tasks_of([line])[0]


def _with_digest(record: dict) -> str:
    return json.dumps({**record, "digest": result_digest(record["result"])})


def _edited(record: dict, length: float, redigest: bool) -> str:
    result = json.loads(json.dumps(record["result"]))
    result["points"][1]["length_nm"] = length
    edited = {**record, "result": result}
    return _with_digest(edited) if redigest else json.dumps(edited)


CORRUPTIONS = {
    "binary": lambda rec: b"\x89PNG\r\n\x1a\n\x00\xff\xfe" * 30,
    "list": lambda rec: "[]",
    "null": lambda rec: "null",
    "empty result": lambda rec: '{"result": {}}',
    "empty result, right key": lambda rec: _with_digest({"key": rec["key"], "result": {}}),
    "NaN": lambda rec: json.dumps(rec).replace("40.0", "NaN", 1),
    "truncated": lambda rec: json.dumps(rec)[: len(json.dumps(rec)) // 2],
    "edited number": lambda rec: _edited(rec, -12345.0, redigest=False),
    "edited number, digest redone": lambda rec: _edited(rec, -12345.0, redigest=True),
    "a point missing, digest redone": lambda rec: _with_digest(
        {**rec, "result": {**rec["result"], "points": rec["result"]["points"][:2]}}),
}


@pytest.mark.parametrize("kind", CORRUPTIONS)
def test_a_corrupt_cached_line_is_recomputed_never_trusted_nor_a_traceback(kind, tmp_path):
    line, task = one_line()
    good = helpers.synthetic_line(line)
    store(tmp_path, task, good)
    assert load_cached(tmp_path, task, phase_grid.line_problem) == good  # a good file is used
    record = json.loads(cache_path(tmp_path, task.name).read_text())
    data = CORRUPTIONS[kind](record)
    path = cache_path(tmp_path, task.name)
    path.write_bytes(data) if isinstance(data, bytes) else path.write_text(data)
    assert load_cached(tmp_path, task, phase_grid.line_problem) is None
    calls = []
    report = run_tasks(lambda ln: calls.append(ln) or good, [task], tmp_path, workers=1,
                       validate=phase_grid.line_problem)
    assert calls == [line] and report.invalid == [task.name]
    # and the file is good again
    assert load_cached(tmp_path, task, phase_grid.line_problem) == good


def test_the_cache_key_covers_the_numerical_modules_and_resolutions_do_not_collide():
    names = {f.relative_to(ROOT / "replicate").as_posix() for f in phase_grid.core_files()}
    for module in ("energy.py", "bvp.py", "solver.py", "model.py", "membrane.py", "parameters.py",
                   "continuation/trace.py", "continuation/sweep.py", "foldcurve/__init__.py",
                   "foldsystem/extended.py", "foldsystem/refine.py",
                   "phase_grid.py"):
        assert module in names
    # what draws, tabulates or reads lines does not compute one: editing it keeps the cache
    assert not {n for n in names if n.startswith(("drawing/", "figures/"))
                or n in ("ledger.py", "cli.py", "rows.py", "series.py", "output.py")}
    from replicate.pipeline import RunConfig

    def folder(**kw) -> Path:
        opts = {"resolution": kw.pop("n", 5)}
        return fig8._cache_dir(RunConfig(options=opts, **kw))

    assert len({folder(n=2), folder(n=3), folder(model="variational"),
                folder(settings=SolverSettings(tol=1e-3))}) == 4


def _fill_cache(out: Path, n: int) -> None:
    """Cache the boundary and every line of the three planes at resolution ``n`` (tol 1e-3)
    with stand-ins."""
    from replicate.pipeline import RunConfig

    settings = SolverSettings(tol=1e-3)
    cache = fig8._cache_dir(RunConfig(options={"resolution": n}, out=out, settings=settings))
    planes = phase_grid.planes()
    for p, task in zip(planes, phase_grid.boundary_tasks(planes, n, settings), strict=True):
        boundary = helpers.synthetic_boundary(task.args[1])
        store(cache, task, boundary)
        lines = phase_grid.lines_of(p, n, settings, boundary)
        for ln, line_task in zip(lines, phase_grid.tasks_of(lines), strict=True):
            store(cache, line_task, helpers.synthetic_line(ln))


def test_planes_keeps_the_cached_lines_of_the_other_planes(tmp_path):
    _fill_cache(tmp_path, 2)
    res = run_cli(["fig8", "--quick", "--resolution", "2", "--planes", "lambda0_kappa",
                   "--out", str(tmp_path)])
    assert res.code == 0, res.err
    loaded = output.load("fig8", tmp_path, run=True)
    table = loaded.tables[""]
    assert sorted(table.plane.unique()) == sorted(p.name for p in phase_grid.planes())
    assert len(table) == 3 * 2 * 2  # every plane's rows, none computed
    par = loaded.record["parallel"]
    assert par["lines_computed"] == 0 and par["lines_kept_from_other_planes"] == 4
    assert par["boundaries_computed"] == []
    assert set(loaded.record["planes"]) == {p.name for p in phase_grid.planes()}
