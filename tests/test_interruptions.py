"""Interruptions and lost workers (issue 11, items 7 and 8): Ctrl-C and SIGTERM stop fig8 at
once, keep the finished lines and leave no worker; a killed local or dask worker is one line
or costs nothing; dask addresses are checked and a silent scheduler times out in one line.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import pytest
import reliability_helpers as helpers
from cli_helpers import (
    ENV,
    cli_script,
    one_error_line,
    run_cli,
)

from replicate.parallel import (
    ParallelError,
    Task,
    check_dask_address,
    load_cached,
    run_tasks,
)

# ---------------------------------------------------------------- 7. interruptions


def _children(pid: int) -> list[int]:
    return [int(c) for t in Path(f"/proc/{pid}/task").iterdir()
            for c in (t / "children").read_text().split()]


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


_STAND_IN = (f"import sys\nsys.path.insert(0, {str(Path(__file__).parent)!r})\n"
             "import reliability_helpers\nfrom replicate import phase_grid\n"
             "phase_grid.compute_line = reliability_helpers.slow_line\n")


def _line_files(cache: Path) -> list[str]:
    """The cached grid lines (the planes' boundaries left out)."""
    return sorted(p.name for p in cache.glob("*.json") if not p.stem.endswith("_boundary"))


def _stand_in_fig8(tmp_path: Path) -> tuple[subprocess.Popen, Path, Path]:
    """`replicate fig8` on one plane at 3 x 3 with stand-in lines (helpers.slow_line) on 2
    workers: the process, its --out and the folder where the lines leave their pids."""
    pids = tmp_path / "pids"
    pids.mkdir()
    out = tmp_path / "out"
    proc = subprocess.Popen([*cli_script(_STAND_IN), "fig8", "--quick", "--resolution", "3",
                             "--planes", "lambda0_kappa", "--workers", "2", "--out", str(out)],
                            env={**ENV, "RELIABILITY_PIDS": str(pids)}, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    return proc, out, pids


def _wait_for_running_lines(proc: subprocess.Popen, out: Path, pids: Path) -> Path:
    """Wait until stand-in line 0 is cached and lines 1 and 2 are running; the cache folder."""
    lines = out / "data" / "fig8_lines" / "n3_published_tol0.001"
    deadline = time.monotonic() + 60
    while not ((lines / "lambda0_kappa_00.json").exists()
               and all((pids / f"lambda0_kappa_0{i}").exists() for i in (1, 2))):
        assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
        time.sleep(0.05)
    time.sleep(0.2)
    return lines


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                       (signal.SIGKILL, -9)])
def test_fig8_stops_at_once_keeps_finished_lines_and_leaves_no_worker(sig, code, tmp_path):
    """fig8 with stand-in lines (line 0 takes 0.5 s, lines 1 and 2 far longer) on 2 workers:
    signalled once line 0 is cached and the others are running, it stops within 2 s, line 0
    stays cached, and no worker outlives it."""
    proc, out, pids = _stand_in_fig8(tmp_path)
    lines = _wait_for_running_lines(proc, out, pids)
    workers = [int((pids / f"lambda0_kappa_0{i}").read_text()) for i in (1, 2)]
    assert set(workers) <= set(_children(proc.pid))
    t0 = time.perf_counter()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    stopped = time.perf_counter() - t0
    assert proc.returncode == code and stopped < 2.0, (stopped, err)
    if code > 0:
        assert err.strip() == ("Aborted." if code == 130 else "Terminated.")
    deadline = time.monotonic() + 2.0  # a worker whose parent was SIGKILLed exits by itself
    while any(_alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not any(_alive(w) for w in workers)
    assert _line_files(lines) == ["lambda0_kappa_00.json"]
    assert not (out / "data" / "fig8.json").exists()


@pytest.mark.slow
def test_a_killed_local_worker_is_one_line_and_keeps_the_finished_lines(tmp_path):
    proc, out, pids = _stand_in_fig8(tmp_path)
    lines = _wait_for_running_lines(proc, out, pids)
    os.kill(int((pids / "lambda0_kappa_01").read_text()), signal.SIGKILL)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 1 and err.count("\n") == 1, err
    assert err.startswith("Error: a worker process died") and "rerun to resume" in err
    assert _line_files(lines) == ["lambda0_kappa_00.json"]


# ---------------------------------------------------------------- 8. dask


@pytest.mark.parametrize("address, expected", [
    ("tcp://127.0.0.1:8786", "tcp://127.0.0.1:8786"), ("localhost:8786", "tcp://localhost:8786"),
    ("ws://[::1]:99", "ws://[::1]:99"),  # tls:// and inproc:// are refused (test_no_loss)
])
def test_dask_addresses_are_normalised(address, expected):
    assert check_dask_address(address) == expected


@pytest.mark.parametrize("address", ["notanaddress", "tcp://host", "http://h:1", "h:0",
                                     "h:99999", "tcp://h:1/x", ""])
def test_malformed_dask_addresses_are_one_line_exit_2(address, tmp_path):
    with pytest.raises(ValueError, match="not a scheduler address"):
        check_dask_address(address)
    one_error_line(run_cli(["fig8", "--quick", "--dask", address, "--out", str(tmp_path)]), 2,
                   "--dask", "HOST:PORT")


@pytest.fixture
def mute_server():
    """A TCP server that accepts connections and never says anything (or, with
    ``.garbage = True``, answers with bytes that are not dask's)."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    state = SimpleNamespace(port=srv.getsockname()[1], garbage=False, conns=[])

    def accept():
        while True:
            try:
                conn, _ = srv.accept()
            except OSError:
                return
            state.conns.append(conn)
            if state.garbage:
                conn.sendall(b"HTTP/1.0 400 Bad Request\r\n\r\n" * 64)

    threading.Thread(target=accept, daemon=True).start()
    yield state
    srv.close()
    for c in state.conns:
        c.close()


@pytest.mark.parametrize("garbage", [False, True], ids=["silent", "not dask"])
def test_a_scheduler_that_does_not_answer_is_one_line_within_the_timeout(mute_server, garbage,
                                                                          tmp_path):
    mute_server.garbage = garbage
    t0 = time.perf_counter()
    res = run_cli(["fig8", "--quick", "--resolution", "2", "--planes", "lambda0_kappa",
                   "--dask", f"tcp://127.0.0.1:{mute_server.port}", "--dask-timeout", "1",
                   "--out", str(tmp_path)])
    one_error_line(res, 1, f"127.0.0.1:{mute_server.port}")
    assert time.perf_counter() - t0 < 5.0
    assert not list((tmp_path / "data" / "fig8_lines").rglob("*.json"))


def _worker_pids(address: str) -> list[int]:
    from distributed import Client

    with Client(address, set_as_default=False) as c:
        return list(c.run(os.getpid).values())


def test_local_workers_run_one_blas_thread(tmp_path):
    """Each local worker limits its BLAS pool to one thread (extra threads only spin on the
    solver's small blocks and compete with the other workers), whatever the parent has."""
    from threadpoolctl import threadpool_limits

    tasks = [Task(f"t{i}", (i,), f"k{i}") for i in range(2)]
    with threadpool_limits(limits=2, user_api="blas"):
        report = run_tasks(helpers.blas_threads, tasks, tmp_path, workers=2)
    assert [report.results[t.name]["threads"] for t in tasks] == [1, 1]


@pytest.mark.slow
def test_a_killed_dask_worker_costs_nothing(tmp_path):
    """A real LocalCluster (2 worker processes); one worker is SIGKILLed mid-run: its tasks are
    resubmitted and every result arrives."""
    distributed = pytest.importorskip("distributed")
    import cloudpickle

    cloudpickle.register_pickle_by_value(helpers)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        victim = _worker_pids(cluster.scheduler_address)[0]
        threading.Timer(1.0, os.kill, (victim, signal.SIGKILL)).start()
        tasks = [Task(f"t{i}", (i, 0.8), f"k{i}") for i in range(6)]
        report = run_tasks(helpers.sleeper, tasks, tmp_path,
                           dask_address=cluster.scheduler_address)
    assert sorted(report.computed) == [t.name for t in tasks]
    assert all(load_cached(tmp_path, t) == report.results[t.name] for t in tasks)


def test_a_task_lost_with_its_worker_too_often_is_one_line_naming_it(tmp_path):
    distributed = pytest.importorskip("distributed")
    import cloudpickle
    import dask

    cloudpickle.register_pickle_by_value(helpers)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster:
        victim = _worker_pids(cluster.scheduler_address)[0]
        threading.Timer(1.0, os.kill, (victim, signal.SIGKILL)).start()
        with pytest.raises(ParallelError, match="long-line was lost with its dask worker"):
            run_tasks(helpers.sleeper, [Task("long-line", (0, 30.0), "k")], tmp_path,
                      dask_address=cluster.scheduler_address)
