"""Run independent tasks (e.g. the grid lines of a phase diagram) in parallel, with a
resumable on-disk cache.

Each task has a name (its cache file stem), picklable arguments and a content key (a hash of
everything its result depends on). :func:`run_tasks` reuses every cached result whose key,
content digest and schema (the caller's ``validate``) check out — anything else (a truncated,
binary, edited or NaN-containing file) is computed again — and computes only the missing ones:
serially in this process (``workers=1``), on local worker processes (``workers > 1``) or on an
existing dask.distributed cluster (``dask_address``). Every result is written to
``cache_dir/<name>.json`` atomically the moment it is finished (by the local worker itself), so
an interrupted run (Ctrl-C, SIGTERM, a killed process) loses at most the tasks in flight.

Interruptions: on Ctrl-C or SIGTERM the local workers are terminated at once, and a worker
whose parent dies (even by SIGKILL) exits within a second. On dask the scheduler is probed
with a timeout before anything is submitted; a task whose worker dies is resubmitted by dask
(up to its ``allowed-failures``, then :class:`ParallelError` names it), and a cluster left
without workers for the timeout is an error too. The module knows nothing about membranes: a
task function maps its arguments to a JSON-serialisable dict.
"""

from __future__ import annotations

import contextlib
import ctypes
import hashlib
import json
import os
import re
import signal
import stat
import threading
import time
from collections.abc import Callable, Generator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import output
from .progress import stage
from .schemas import CACHE_RECORD, problem

#: Seconds to wait for a dask scheduler to answer, and for a cluster without workers to get
#: one back (``--dask-timeout``).
DASK_TIMEOUT = 10.0


class ParallelError(RuntimeError):
    """The tasks could not all be run (a lost worker, an unreachable cluster): one line."""


class CacheError(output.OutputError):
    """The cache folder cannot be used (not writable, full, a name too long) or holds, at a
    task's name, something the cache did not write (a link, a folder): one line, exit status
    2; it is never written through or replaced."""


@dataclass(frozen=True)
class Task:
    """One unit of work.

    Attributes:
        name: cache file stem (unique within a run), e.g. ``lambda0_kappa_07``.
        args: positional arguments of the task function (picklable).
        key: content hash of everything the result depends on (see :func:`task_key`).
    """

    name: str
    args: tuple
    key: str


@dataclass
class RunReport:
    """Outcome of :func:`run_tasks`.

    Attributes:
        results: task name -> result dict, for every finished task (cached or computed).
        computed: names computed in this run, in completion order.
        reused: names taken from the cache.
        missing: names neither cached nor computed (only when ``limit`` stopped the run).
        invalid: names whose cache file existed but failed its checks (then computed again).
        seconds: wall time (s).
    """

    results: dict[str, dict[str, Any]] = field(default_factory=dict)
    computed: list[str] = field(default_factory=list)
    reused: list[str] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)
    invalid: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def complete(self) -> bool:
        return not self.missing


def task_key(*parts: Any) -> str:
    """Stable hash (hex, 20 characters) of JSON-serialisable ``parts``."""
    text = json.dumps(parts, sort_keys=True, default=repr, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def default_workers() -> int:
    """Number of local worker processes by default: the CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def cache_path(cache_dir: Path, name: str) -> Path:
    return Path(cache_dir) / f"{name}.json"


def result_digest(result: dict[str, Any]) -> str:
    """SHA-256 of a result's canonical JSON (what its cache file must reproduce)."""
    return hashlib.sha256(json.dumps(result, sort_keys=True, allow_nan=False).encode()
                          ).hexdigest()


def _no_constants(name: str) -> float:
    raise ValueError(f"{name} in a cache file")


#: ``validate(task, result)`` returns "" for a good result, else what is wrong with it.
Validator = Callable[[Task, dict[str, Any]], str]


def cached_result(cache_dir: Path, task: Task, validate: Validator | None = None
                  ) -> tuple[dict[str, Any] | None, str]:
    """(result, "") if the cache file of ``task`` is good: a regular file of at most
    :data:`replicate.output.MAX_RECORD_BYTES` that parses (strict JSON, no NaN), has the shape
    of :data:`replicate.schemas.CACHE_RECORD`, carries the task's key and the digest of its
    result, and ``validate`` accepts it; else (None, why not) — "" as the reason when there is
    no file or it is of another key. :class:`CacheError` if the name holds anything but a
    regular file (a link, a folder: not ours to read or replace)."""
    path = cache_path(cache_dir, task.name)
    try:
        raw = output.read_regular(path, output.MAX_RECORD_BYTES)
    except FileNotFoundError:
        return None, ""
    except output.InvalidOutput as exc:
        if _foreign(path):
            raise CacheError(f"--cache: {exc}; remove it (the cache holds only files it "
                             "wrote)") from None
        return None, "larger than any cache record"  # a file of ours gone wrong: redone
    try:
        record = json.loads(raw, parse_constant=_no_constants)
    except ValueError as exc:  # binary, truncated, NaN
        return None, f"unreadable ({type(exc).__name__})"
    wrong = problem(record, CACHE_RECORD)
    if wrong:
        return None, f"not a cache record ({wrong})"
    if record["key"] != task.key:
        return None, ""  # another configuration's line: not an error, just not ours
    result = record["result"]
    if record["digest"] != result_digest(result):
        return None, "its content does not match its digest"
    why = validate(task, result) if validate is not None else ""
    return (None, why) if why else (result, "")


def _foreign(path: Path) -> str:
    """What ``path`` is if it is something other than a regular file (never ours to read or
    replace: "a symbolic link", "a folder", ...), else ""."""
    try:
        mode = os.lstat(path).st_mode
    except OSError:
        return ""
    return "" if stat.S_ISREG(mode) else output.kind_of(mode)


def check_cache(cache_dir: Path) -> Path:
    """``cache_dir`` created and writable (:func:`replicate.output.usable_folder`), holding no
    entry that is not a regular file; :class:`CacheError` with one line otherwise. Run before
    anything is computed."""
    try:
        folder = output.usable_folder(cache_dir, "--cache", parents=True)
        entries = list(folder.glob("*.json"))
    except output.OutputError as exc:
        raise CacheError(str(exc)) from None
    except OSError as exc:
        raise CacheError(f"--cache {cache_dir}: {exc.strerror or exc}") from None
    for entry in entries:
        kind = _foreign(entry)
        if kind:
            raise CacheError(f"--cache: {entry} is {kind}, not a file the cache wrote; "
                             "remove it")
    return folder


def load_cached(cache_dir: Path, task: Task, validate: Validator | None = None
                ) -> dict[str, Any] | None:
    """The cached result of ``task`` if its file passes every check (:func:`cached_result`)."""
    return cached_result(cache_dir, task, validate)[0]


def store(cache_dir: Path, task: Task, result: dict[str, Any]) -> None:
    """Write the result of ``task`` with its key and digest, atomically (a reader never sees
    half a file); :class:`CacheError` with one line if the disk refuses (full, read-only)."""
    record = {"key": task.key, "name": task.name, "digest": result_digest(result),
              "result": result}
    path = cache_path(cache_dir, task.name)
    try:
        output.atomic_write_text(path, json.dumps(record, allow_nan=False, indent=1) + "\n")
    except OSError as exc:
        raise CacheError(f"--cache: cannot write {path} ({exc.strerror or exc})") from None


def run_tasks(
    fn: Callable[..., dict[str, Any]],
    tasks: Sequence[Task],
    cache_dir: Path,
    workers: int | None = None,
    dask_address: str | None = None,
    progress: bool = False,
    label: str = "tasks",
    limit: int | None = None,
    on_done: Callable[[str], None] | None = None,
    validate: Validator | None = None,
    dask_timeout: float = DASK_TIMEOUT,
) -> RunReport:
    """Results of ``fn(*task.args)`` for every task, reusing and filling the cache.

    Args:
        fn: module-level function (picklable) returning a JSON-serialisable dict.
        tasks: the tasks; names must be unique.
        cache_dir: folder of the per-task JSON files (created).
        workers: local processes (default: CPU count); 1 runs serially in this process.
        dask_address: address of a running dask.distributed scheduler; when given the work is
            submitted there (``Client(address).map``) and ``workers`` is ignored.
        progress: a progress line over the tasks (:func:`replicate.progress.stage`, shown
            when the progress display is on), labelled ``label``.
        limit: compute at most this many missing tasks, then return (``report.missing`` lists
            the rest); for tests and for doing a long job in instalments.
        on_done: called with the task name after each computed result has been written.
        validate: schema check of a cached result (see :data:`Validator`); failing ones are
            recomputed (``report.invalid``).
        dask_timeout: seconds to wait for the scheduler to answer and, during the run, for a
            cluster without workers to get one.

    Raises:
        ParallelError: a local worker process died, a dask task was lost with its worker too
            often, or the cluster cannot be reached or has no workers (finished tasks are kept).
        CacheError: the cache folder is unusable or holds a foreign entry (before anything is
            computed), or a result cannot be written.
        ValueError: a malformed ``dask_address`` (before anything is computed).
    """
    t0 = time.perf_counter()
    names = [t.name for t in tasks]
    if len(set(names)) != len(names):
        raise ValueError("task names must be unique")
    if dask_address is not None:
        dask_address = check_dask_address(dask_address)
    cache_dir = check_cache(Path(cache_dir))
    report = RunReport()
    todo: list[Task] = []
    for task in tasks:
        cached, why = cached_result(cache_dir, task, validate)
        if why:
            report.invalid.append(task.name)
        if cached is None:
            todo.append(task)
        else:
            report.results[task.name] = cached
            report.reused.append(task.name)
    if limit is not None:
        report.missing = [t.name for t in todo[limit:]]
        todo = todo[:limit]
    bar = contextlib.ExitStack()
    line = bar.enter_context(stage(label, total=len(tasks), unit="task")) if progress else None
    if line is not None:
        line.advance(len(report.reused), now=f"{len(report.reused)} from the cache")
    by_name = {t.name: t for t in todo}
    stored_by_worker = False
    if not todo:
        stream: Generator[tuple[str, dict], None, None] = (item for item in ())
    elif dask_address:
        stream = _run_dask(fn, todo, dask_address, dask_timeout)
    elif (workers or default_workers()) <= 1 or len(todo) <= 1:
        stream = ((t.name, fn(*t.args)) for t in todo)
    else:
        stream = _run_pool(fn, todo, workers or default_workers(), cache_dir)
        stored_by_worker = True
    try:
        for name, result in stream:
            if not stored_by_worker:
                store(cache_dir, by_name[name], result)
            report.results[name] = result
            report.computed.append(name)
            if line is not None:
                line.advance(now=name)
            if on_done is not None:
                on_done(name)
    finally:
        stream.close()  # stops the workers at once if we got here by an exception
        bar.close()
    report.seconds = time.perf_counter() - t0
    return report


def _compute_and_store(fn: Callable[..., dict[str, Any]], task: Task, cache_dir: Path
                       ) -> dict[str, Any]:
    """In a worker: compute a task and write its cache file before returning the result, so a
    finished task is kept however the parent ends."""
    result = fn(*task.args)
    store(cache_dir, task, result)
    return result


def single_threaded_blas() -> None:
    """Limit this process's BLAS (and OpenMP) thread pools to one thread. The solver's dense
    work is on 6x6 blocks and short vectors, where extra BLAS threads only spin: with
    OpenBLAS's default pool `replicate fig7 --quick` used 17.9 s CPU in 15.8 s, with one
    thread 13.8 s in 14.6 s, and parallel workers no longer compete with those threads for
    the cores (fig8 on 2 workers: 0.92x the wall time, --quick 0.90x)."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)


def _exit_with_parent(parent: int) -> None:
    """Worker initializer: one BLAS thread (:func:`single_threaded_blas`), ignore Ctrl-C (the
    parent decides and terminates the workers), die quietly on SIGTERM, and exit when the
    parent process dies, whatever killed it (Linux: PR_SET_PDEATHSIG; elsewhere and as a
    backstop: a thread that checks the parent's pid twice a second)."""
    single_threaded_blas()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not a handler inherited from the parent
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # not Linux
        pass

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    if os.getppid() != parent:
        os._exit(1)
    threading.Thread(target=watch, daemon=True, name="exit-with-parent").start()


def _run_pool(fn, todo: Sequence[Task], workers: int, cache_dir: Path
              ) -> Generator[tuple[str, dict], None, None]:
    """Results from local worker processes (each stores its own results), in completion order.
    If the consumer stops early (Ctrl-C, SIGTERM, an exception) the workers are terminated."""
    pool = ProcessPoolExecutor(max_workers=min(workers, len(todo)), initializer=_exit_with_parent,
                               initargs=(os.getpid(),))
    finished = False
    try:
        futures = {pool.submit(_compute_and_store, fn, t, cache_dir): t.name for t in todo}
        for fut in as_completed(futures):
            try:
                result = fut.result()
            except BrokenProcessPool:
                left = sum(not f.done() or f.exception() is not None for f in futures)
                raise ParallelError(
                    f"a worker process died (killed, or out of memory?) with {left} of "
                    f"{len(futures)} tasks unfinished; the finished ones are cached, rerun to "
                    "resume") from None
            yield futures[fut], result
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            _terminate_pool(pool)


def _terminate_pool(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: cancel what has not started and terminate every worker process."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        proc.terminate()
    for proc in processes:
        proc.join(timeout=2.0)
        if proc.is_alive():
            proc.kill()


_ADDRESS = re.compile(r"(?:([a-z]+)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})")
#: The schemes of a scheduler address that work from this command (tls and wss need
#: credentials it does not pass; inproc is a scheduler inside this very process).
DASK_SCHEMES = ("tcp", "ws")


def check_dask_address(address: str) -> str:
    """``address`` as a scheduler address ``scheme://host:port`` with a scheme of
    :data:`DASK_SCHEMES` (tcp if none given); ValueError with one line if it is not of that
    form or names another scheme."""
    m = _ADDRESS.fullmatch(address.strip())
    scheme = re.match(r"([a-z]+)://", address.strip())
    if scheme and scheme[1] not in DASK_SCHEMES:
        raise ValueError(f"--dask {address!r}: the {scheme[1]}:// scheme is not supported "
                         f"here; expected {' or '.join(f'{s}://' for s in DASK_SCHEMES)}"
                         "HOST:PORT, e.g. tcp://127.0.0.1:8786 (not a scheduler address "
                         "this command can use)")
    if not m or not 0 < int(m[3]) < 65536:
        raise ValueError(f"--dask {address!r} is not a scheduler address; expected "
                         "[tcp://]HOST:PORT, e.g. tcp://127.0.0.1:8786")
    return f"{m[1] or 'tcp'}://{m[2]}:{m[3]}"


def _probe_scheduler(address: str, timeout: float) -> None:
    """Check within ``timeout`` seconds that a dask scheduler answers at ``address``
    (distributed's own connect can wait forever on a server that accepts and stays silent)."""
    import asyncio

    from distributed.comm import connect

    async def identity() -> Any:
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity"})
            return await comm.read()
        finally:
            comm.abort()

    async def bounded() -> Any:
        return await asyncio.wait_for(identity(), timeout)

    try:
        reply = asyncio.run(bounded())
    except (OSError, asyncio.TimeoutError, TimeoutError) as exc:
        raise ParallelError(f"no dask scheduler answered at {address} within {timeout:g} s "
                            f"({type(exc).__name__}); see --dask-timeout") from None
    except Exception as exc:  # noqa: BLE001 - whatever a non-dask server makes the comm raise
        raise ParallelError(f"{address} is not a dask scheduler ({type(exc).__name__})"
                            ) from None
    if not (isinstance(reply, dict) and reply.get("type") == "Scheduler"):
        raise ParallelError(f"{address} is not a dask scheduler (it answered {reply!r:.60})")


def _run_dask(fn, todo: Sequence[Task], address: str, timeout: float
              ) -> Generator[tuple[str, dict], None, None]:
    """Results from a dask.distributed cluster at ``address``, in completion order."""
    try:
        from distributed import Client, wait
        from distributed.scheduler import KilledWorker
    except ImportError:  # pragma: no cover - depends on the environment
        raise ParallelError("--dask needs dask.distributed: pip install 'replicate[dask]'"
                            ) from None
    _probe_scheduler(address, timeout)
    with Client(address, timeout=timeout) as client:
        futures = {client.submit(fn, *t.args, key=f"{t.name}-{t.key}", pure=False): t.name
                   for t in todo}
        pending = set(futures)
        no_workers_since: float | None = None
        try:
            while pending:
                try:
                    done = wait(pending, timeout=1.0, return_when="FIRST_COMPLETED").done
                except TimeoutError:
                    done = set()
                for fut in done:
                    pending.discard(fut)
                    try:
                        result = fut.result()
                    except KilledWorker as exc:
                        raise ParallelError(
                            f"{futures[fut]} was lost with its dask worker too often "
                            f"({exc}); the finished tasks are cached, rerun to resume"
                        ) from None
                    yield futures[fut], result
                if done:
                    continue
                if client.nthreads():
                    no_workers_since = None
                elif no_workers_since is None:
                    no_workers_since = time.monotonic()
                elif time.monotonic() - no_workers_since > timeout:
                    raise ParallelError(
                        f"the dask cluster at {address} has had no workers for {timeout:g} s "
                        f"({len(pending)} tasks left); the finished tasks are cached")
        finally:
            if pending:
                client.cancel(list(pending))
