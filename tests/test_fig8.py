"""fig8 / phase: grid-line sweeps, fold curves, resumable cache, failed points, dask path.

Small grids (3 x 3) at the --quick tolerance 1e-3 keep this file well under a minute.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from replicate import membrane, output, phase_grid
from replicate.branches import branch
from replicate.cli import cli
from replicate.figures import fig8
from replicate.parallel import run_tasks
from replicate.pipeline import QUICK_TOL
from replicate.solver import SolverSettings

QUICK = SolverSettings(tol=QUICK_TOL)
#: Regression tolerance. At tol 1e-3 lengths and energies are within 1e-3 (relative) of the
#: converged values (test_solver) and measured ~1e-4; two valid solves of the same point may
#: differ by that much (e.g. after a change of mesh or BLAS), so compare at 1e-3.
RTOL = 1e-3
DIRECTIONS = {p.name: p.direction for p in phase_grid.planes()}


def plane(name: str) -> phase_grid.Plane:
    return next(p for p in phase_grid.planes() if p.name == name)


def lines(name: str, n: int = 3, settings: SolverSettings = QUICK) -> list[phase_grid.Line]:
    return phase_grid.lines_with_folds(plane(name), n, settings)


def as_tables(ls, results):
    return fig8.tables(ls, results, DIRECTIONS)


@pytest.fixture(scope="module", autouse=True)
def fixed_digest():
    """Other work edits the numerical core while these tests run; the cache key's source
    digest is pinned so that the tests see only the cache logic."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(phase_grid, "core_digest", lambda: "pinned")
        yield


@pytest.fixture(scope="module")
def lk(tmp_path_factory, fixed_digest):
    """The lambda0-kappa plane at 3 x 3, computed serially once (cache folder, report)."""
    ls = lines("lambda0_kappa")
    cache = tmp_path_factory.mktemp("lk_cache")
    report = phase_grid.run_lines(ls, cache, workers=1)
    return ls, cache, report


def test_lambda0_d0_plane_regression(tmp_path, dataframe_regression):
    ls = lines("lambda0_d0")
    report = phase_grid.run_lines(ls, tmp_path, workers=1)
    table, failed, folds = as_tables(ls, report.results)
    assert len(table) == 9 and failed.empty
    # the D0 = 0.02 line folds twice; decreasing lambda0, the dome jumps at the lower fold
    f = folds[(folds.line == 2) & folds.kind.str.startswith("fold")]
    assert len(f) == 2
    lo, hi = sorted(f["lambda0_pN_per_nm"])
    t = folds[(folds.line == 2) & folds.transition]["lambda0_pN_per_nm"].item()
    assert 0.001 < lo < hi < 0.1 and t == lo
    # the protocol's state: the dome above the window, the tube once the sweep has passed it
    assert list(table[table.line == 2].branch) == ["dome", "tube", "tube"]
    assert set(table.branch) <= {"dome", "tube"}
    numbers = ["lambda0_pN_per_nm", "d0_per_nm", "length_nm", "radius_nm", "energy_over_kappa"]
    tolerance = {"rtol": RTOL, "atol": 1e-12}
    dataframe_regression.check(table[numbers].reset_index(drop=True),
                               basename="lambda0_d0_points", default_tolerance=tolerance)
    # the folds (from fold continuation, solved exactly at the line's D0); the steepest change
    # of a line without folds is known to one grid step only and not regressed
    fold_rows = folds[folds.kind.str.startswith("fold")][["line", "lambda0_pN_per_nm",
                                                          "d0_per_nm", "length_nm"]]
    dataframe_regression.check(fold_rows.reset_index(drop=True), basename="lambda0_d0_folds",
                               default_tolerance=tolerance)


def _grid_points(values, lengths, radius=40.0):
    return [{"value": v, "length_nm": ell, "radius_nm": radius, "converged": True}
            for v, ell in zip(values, lengths, strict=True)]


def test_a_steepest_change_counts_only_where_it_is_pronounced():
    """On a line without folds the steepest change between grid points is its transition only
    where l rises at least STEEP_FACTOR times the line's median slope: a dome growing gently
    past the tube criterion (l >= 4 R; Fig 8 (g) at D0 0.0135, l 119-191 nm over a decade of
    lambda0) has none, a crossover (D0 0.0143) has one, in its steep interval."""
    x = list(np.geomspace(0.001, 0.01, 10))
    ln = phase_grid.Line("lambda0_d0", 0, plane("lambda0_d0").base, "lambda0", tuple(x), QUICK)
    gentle = _grid_points(x, [191, 183, 175, 168, 160, 152, 144, 135, 127, 119])
    assert {branch(p["length_nm"], 40.0) for p in gentle} == {"dome", "tube"}
    assert fig8.steepest_between_grid_points(ln, gentle) is None
    steep = _grid_points(x, [262, 256, 250, 241, 230, 213, 172, 152, 139, 129])
    found = fig8.steepest_between_grid_points(ln, steep)
    assert x[5] < found["value"] < x[6] and found["length_nm"] == pytest.approx(192.5)


def test_inside_the_bistable_window_the_sweep_keeps_the_branch_it_came_on():
    """A grid line with points inside its bistable window: coming from high tension the state
    there is the dome; coming from low tension (the reverse line), the tube."""
    base = plane("lambda0_d0").base.with_(d0=0.02)
    curve = membrane.curve(base, "lambda0", 0.001, 0.1, QUICK)
    lo, hi = curve.bistable
    inside = (lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo))
    values = (0.1, 1.05 * hi, *sorted(inside, reverse=True), 0.95 * lo, 0.001)
    folds = tuple((f.value, f.height, f.kind) for f in curve.folds)  # as fold continuation gives
    down = phase_grid.compute_line(
        phase_grid.Line("lambda0_d0", 0, base, "lambda0", values, QUICK, folds))
    up = phase_grid.compute_line(
        phase_grid.Line("lambda0_d0", 1, base, "lambda0", values[::-1], QUICK, folds))
    for res in (down, up):
        assert all(p["converged"] for p in res["points"])
    rec_down = {p["value"]: branch(p["length_nm"], p["radius_nm"], curve.folds)
                for p in down["points"]}
    rec_up = {p["value"]: branch(p["length_nm"], p["radius_nm"], curve.folds)
              for p in up["points"]}
    for v in inside:
        assert rec_down[v] == "dome" and rec_up[v] == "tube"
    assert rec_down[0.95 * lo] == "tube" and rec_up[1.05 * hi] == "dome"  # past the folds


def test_states_follow_the_sweep_direction(lk):
    ls, _, report = lk
    table, failed, folds = as_tables(ls, report.results)
    assert failed.empty and len(table) == 9
    for _, grp in table.groupby("line"):
        # lambda0 decreases along the sweep and the tube grows
        assert np.all(np.diff(grp.lambda0_pN_per_nm) < 0)
        assert np.all(np.diff(grp.length_nm) > 0)
        assert list(grp.start) == ["cold", "warm", "warm"]
    # the published model has no fold in this plane (fold continuation finds none); where a
    # line goes from dome to tube its steepest change is located between grid points
    assert not folds.kind.str.startswith("fold").any()
    assert set(folds.kind) <= {"steepest_grid"}


def test_interrupted_run_resumes_with_only_the_missing_lines(lk, tmp_path):
    ls, _, full = lk
    tasks = phase_grid.tasks_of(ls)

    def stop_after_first(name):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_tasks(phase_grid.compute_line, tasks, tmp_path, workers=1, on_done=stop_after_first)
    assert sorted(p.stem for p in tmp_path.glob("*.json")) == [ls[0].name]
    # a limited run (one line), then a full rerun on two processes: only the rest is computed
    part = phase_grid.run_lines(ls, tmp_path, workers=1, limit=1)
    assert part.reused == [ls[0].name] and part.computed == [ls[1].name]
    assert part.missing == [ls[2].name] and not part.complete
    rest = phase_grid.run_lines(ls, tmp_path, workers=2)
    assert rest.computed == [ls[2].name]
    assert sorted(rest.reused) == sorted([ls[0].name, ls[1].name])
    for a, b in zip(as_tables(ls, rest.results), as_tables(ls, full.results), strict=True):
        pd.testing.assert_frame_equal(a, b, check_exact=False, rtol=1e-12)
    # a deleted line file is recomputed, nothing else
    (tmp_path / f"{ls[1].name}.json").unlink()
    again = phase_grid.run_lines(ls, tmp_path, workers=1)
    assert again.computed == [ls[1].name]


def test_changed_settings_do_not_reuse_the_cache(lk):
    ls, cache, _ = lk
    other = phase_grid.lines_of(plane("lambda0_kappa"), 3, SolverSettings(tol=QUICK_TOL / 2))
    assert all(a.name == b.name for a, b in zip(ls, other, strict=True))
    keys = {t.name: t.key for t in phase_grid.tasks_of(ls)}
    assert all(t.key != keys[t.name] for t in phase_grid.tasks_of(other))
    # a corrupt file is recomputed, not trusted
    (cache / f"{ls[0].name}.json").write_text("{not json")
    report = phase_grid.run_lines(ls, cache, workers=1)
    assert report.computed == [ls[0].name]
    assert json.loads((cache / f"{ls[0].name}.json").read_text())["key"] == keys[ls[0].name]


def test_failed_points_are_marked_not_dropped_or_filled(tmp_path):
    starved = SolverSettings(tol=QUICK_TOL, n_initial=200, max_nodes=300)
    ls = lines("lambda0_kappa", 3, starved)[:1]
    report = phase_grid.run_lines(ls, tmp_path, workers=1)
    table, failed, _ = as_tables(ls, report.results)
    points = failed[failed.stage == "sweep"]
    assert len(table) + len(points) == 3
    assert len(points) >= 1
    assert not points.converged.any()
    assert points.reason.str.contains("mesh nodes").all()
    assert points.reason.str.contains("failed at lambda0=").all()  # where it failed
    assert set(points.point).isdisjoint(table.point)
    # both tables are writable: the writer finds no NaN in them
    output.csv_text(table)
    output.csv_text(failed)


def test_dask_cluster_gives_the_same_numbers(lk, tmp_path):
    distributed = pytest.importorskip("distributed")
    ls, _, local = lk
    # in-process workers on a tcp:// address (--dask accepts only the schemes that work)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  protocol="tcp://", dashboard_address=None) as cluster:
        remote = phase_grid.run_lines(ls, tmp_path, dask_address=cluster.scheduler_address)
    assert sorted(remote.computed) == sorted(ln.name for ln in ls)
    for a, b in zip(as_tables(ls, remote.results), as_tables(ls, local.results), strict=True):
        pd.testing.assert_frame_equal(a, b, check_exact=False, rtol=1e-12)


def test_cli_writes_tables_figure_sidecar_and_line_cache(tmp_path):
    args = ["--quick", "--resolution", "2", "--planes", "lambda0_kappa,lambda0_d0",
            "--out", str(tmp_path)]
    res = CliRunner().invoke(cli, ["phase", *args, "--workers", "2"])
    assert res.exit_code == 0, res.output
    data = tmp_path / "data"
    for name in ("fig8.csv", "fig8_folds.csv", "fig8_failed.csv", "fig8.json"):
        assert (data / name).exists(), name
    assert (tmp_path / "figures" / "fig8.png").exists()
    cached = sorted(p.stem for p in (data / "fig8_lines" / "n2_published_tol0.001").glob("*.json"))
    assert len(cached) == 6 and sum(s.endswith("_boundary") for s in cached) == 2  # 4 lines
    meta = json.loads((data / "fig8.json").read_text())
    assert meta["resolution"] == 2 and set(meta["planes"]) == {"lambda0_kappa", "lambda0_d0"}
    assert "decreasing" in meta["planes"]["lambda0_kappa"]["swept"]
    table = pd.read_csv(data / "fig8.csv")
    failed = pd.read_csv(data / "fig8_failed.csv")
    assert len(table) + (failed.point >= 0).sum() == 2 * 4
    # a rerun computes nothing
    res = CliRunner().invoke(cli, ["fig8", *args])
    assert res.exit_code == 0, res.output
    assert output.load("fig8", tmp_path, run=True).record["parallel"]["lines_computed"] == 0
    res = CliRunner().invoke(cli, ["fig8", "--planes", "nope", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "allowed" in res.output
