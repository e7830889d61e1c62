"""Output machinery shared by every command: the output folder, one consistent set of files per
command, CSV + JSON sidecar and reading them back (the plot style: :mod:`replicate.drawing`).

Layout under an output root ``DIR`` (default: the current directory):
``DIR/data/<name>.csv`` (and ``DIR/data/<name>_<key>.csv`` for further tables),
``DIR/data/<name>.json`` (the sidecar) and ``DIR/figures/<name>.png``.

A command's files are one set: :class:`OutputSet` writes every file under a temporary name and
moves them into place together at the end, the sidecar last, naming the SHA-256 digest of each
file; while it moves them, SIGINT and SIGTERM wait, and if a move fails the previous set is put
back. An interrupted or failed run leaves the previous set untouched, or (only if killed
mid-move) no sidecar, never a sidecar beside files of another run; what a killed run left
(temporary and backup files, each written down in the folder lock's journal before it is made)
is removed by the next command in the folder, and nothing else is: a user's own ``.x.tmp`` is
never touched. Files are made new (``O_EXCL``, never through a link) and renamed into place;
a link, folder or device at one of a set's names is refused, never written through.
Everything read back is a regular file read with a size bound (:func:`read_regular`) and every
JSON record is checked against its schema (:mod:`replicate.schemas`) before it is used.
:func:`folder_lock` keeps a second command out of a folder another one is writing to: it fails
at once with one line (:class:`OutputError`). :func:`load` reads a set back where it is (even
if the folder was moved) and checks the digests. Any OSError while writing is an
:class:`OutputError` (one line).

The tracked files of a set are deterministic: regenerated with the same numbers (same machine
and library versions) they are byte-identical. What changes from run to run — the command line,
time stamps, host, wall and CPU times, how the work was spread over workers — is a
*measurement of the run*, not a result (:func:`is_measurement`). It is split off the sidecar and
the tables and written to the set's run record ``DIR/data/<name>.run.json`` (ignored by git;
:func:`load_run`), schema :data:`RUN_SCHEMA`:

``{"schema": "replicate.run/1", "name": ..., "sidecar_sha256": ..., "command": ...,
"created_utc": ..., "host": ..., "seconds": ..., "compute_seconds": ...,
["replotted_utc": ...,] "measured": {JSON pointer: value}, "columns": {output key:
{column: [value per row]}}}``

``measured`` maps RFC 6901 JSON pointers into the sidecar record (``/series/0/seconds``) to the
values taken out there; ``columns`` holds the measurement columns taken out of each table
(``seconds`` of the stress map), one value per row. :func:`load` with ``run=True`` puts both
back. The sidecar's digests cover the tracked files only; the run record names the digest of
the sidecar it belongs to, so a record left beside another run's set is recognised and ignored.
Sidecar ``outputs`` are paths relative to ``DIR`` (the set reads the same wherever it is).
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import errno
import fcntl
import hashlib
import io
import json
import math
import os
import platform
import re
import secrets
import signal
import stat
import tempfile
import threading
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np
import pandas as pd

from .schemas import RUN_SCHEMA_ID


class OutputError(RuntimeError):
    """The output folder cannot be used (missing parent, not writable, in use), or a file the
    project reads is not what it wrote: one line, exit status 2."""


class MissingOutput(OutputError):
    """A set that is not there: no sidecar (a reader may compute it)."""


class InvalidOutput(OutputError):
    """A set that is there but fails its check (a file missing, edited or of another run, a
    sidecar of the wrong shape): never overwritten silently."""


# ---------------------------------------------------------------- the folder


def paths(out: str | Path, name: str) -> dict[str, Path]:
    """The CSV, sidecar, PNG and (untracked) run-record paths of output ``name`` under root
    ``out``."""
    root = Path(out)
    return {"csv": root / "data" / f"{name}.csv", "json": root / "data" / f"{name}.json",
            "png": root / "figures" / f"{name}.png", "run": root / "data" / f"{name}{RUN_SUFFIX}"}


def table_path(out: str | Path, name: str, key: str = "") -> Path:
    """``data/<name>.csv`` or, for a further table ``key``, ``data/<name>_<key>.csv``."""
    return Path(out) / "data" / (f"{name}_{key}.csv" if key else f"{name}.csv")


def prepare(out: str | Path) -> Path:
    """Check that ``out`` can take outputs (creating it and its data/ and figures/ folders,
    and writing and syncing a small probe file in each, so that a read-only or full disk shows
    here); :class:`OutputError` with one line if not, whatever the OSError (a name too long,
    a file in the way, no permission, no space). Called before any computation."""
    return usable_folder(out, "--out", ("data", "figures"))


#: Bytes written (and synced) to probe a folder: a full disk fails here, not after the work.
PROBE_BYTES = 4096


def usable_folder(folder: str | Path, option: str, subfolders: tuple[str, ...] = (),
                  parents: bool = False) -> Path:
    """``folder`` (created, with ``subfolders``; with its missing parents if ``parents``) after
    checking that a file can be written there (:data:`PROBE_BYTES`, synced);
    :class:`OutputError` naming ``option`` otherwise."""
    root = Path(folder)
    try:
        if root.exists() and not root.is_dir():
            raise OutputError(f"{option} {root} is not a folder")
        if not parents and not root.exists() and not root.parent.is_dir():
            why = "is not a folder" if root.parent.exists() else "does not exist"
            raise OutputError(f"{option} {root}: its parent folder {root.parent} {why}")
        for sub in subfolders or ("",):
            target = root / sub
            try:
                target.mkdir(parents=True, exist_ok=True)
                with tempfile.TemporaryFile(dir=target) as probe:
                    probe.write(b"\0" * PROBE_BYTES)
                    probe.flush()
                    os.fsync(probe.fileno())
            except OSError as exc:
                raise OutputError(f"{option} {root}: cannot write to {target} "
                                  f"({exc.strerror or exc})") from None
    except OSError as exc:  # a name too long, a loop of links, ...: before anything is made
        raise OutputError(f"{option} {root}: {exc.strerror or exc}") from None
    return root


LOCK_NAME = ".lock"
#: Largest lock file read back (its first line names the holder; the rest is its journal).
MAX_LOCK_BYTES = 1 << 20

#: Output roots this process holds (resolved path -> the lock's descriptor), so that a command
#: that runs another into the same folder (``replicate all``, the ledger computing a missing
#: figure) does not try to take the lock it already holds, and so that every temporary or
#: backup file is written down in the journal of its folder's lock.
_HELD: dict[Path, int] = {}


@contextlib.contextmanager
def folder_lock(out: str | Path) -> Iterator[None]:
    """Hold the output folder ``out`` for one command (an advisory lock on ``out/.lock``);
    re-entrant within this process.

    A second command that wants the same folder fails at once with :class:`OutputError` naming
    the process that holds it (it does not wait: a figure can run for minutes). The lock goes
    with the process, however it ends. The lock file is opened without following a link and
    must be a regular file (a link, a folder or anything else there is refused in one line,
    never written through). Below its first line (``pid N``) it is the folder's journal: the
    names of the temporary and backup files the holder makes, written before each is made,
    so the next holder removes exactly what a killed run left and nothing else
    (:func:`_remove_leftovers`).
    """
    root = prepare(out)
    key = root.resolve()
    if key in _HELD:
        yield
        return
    path = root / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC,
                     0o644)
    except OSError as exc:
        raise OutputError(f"--out {root}: its lock {path} {_not_a_file(path, exc)}") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise OutputError(f"--out {root}: its lock {path} is not a regular file; remove "
                              "it (replicate makes it)")
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EAGAIN, errno.EACCES):
                raise OutputError(f"--out {root}: cannot lock {path} "
                                  f"({exc.strerror or exc})") from None
            first = os.pread(fd, 64, 0).decode(errors="replace").partition("\n")[0]
            holder = first.strip() or "another process"
            raise OutputError(f"--out {root} is in use by another replicate run ({holder}); "
                              "wait for it to finish or choose another --out") from None
        journal = os.pread(fd, MAX_LOCK_BYTES, 0).decode(errors="replace")
        _remove_leftovers(root, journal.splitlines()[1:])
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, f"pid {os.getpid()}\n".encode())  # the journal follows (_journal)
        # appended from here on: workers (join_held) write into the same journal
        fcntl.fcntl(fd, fcntl.F_SETFL, fcntl.fcntl(fd, fcntl.F_GETFL) | os.O_APPEND)
        _HELD[key] = fd
        try:
            yield
        finally:
            del _HELD[key]
    finally:
        os.close(fd)  # closing the descriptor releases the lock


def join_held(out: str | Path) -> None:
    """In a worker process of the process that holds ``out`` (:func:`folder_lock`): count the
    folder as held here too, so its files are made as the holder's are and journaled into the
    holder's lock file (appended). The holder's lock covers the worker, which never takes or
    releases it; the descriptor goes with the worker."""
    key = Path(out).resolve()
    if key in _HELD:  # a forked worker inherits the holder's descriptor
        return
    path = key / LOCK_NAME
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_NOFOLLOW | os.O_CLOEXEC)
    except OSError as exc:
        raise OutputError(f"--out {key}: its lock {path} {_not_a_file(path, exc)}") from None
    _HELD[key] = fd


def _not_a_file(path: Path, exc: OSError) -> str:
    """Why ``path`` could not be opened as a file of ours, for a message."""
    if exc.errno == errno.ELOOP:
        return "is a symbolic link (not followed); remove it"
    if exc.errno == errno.EISDIR or path.is_dir():
        return "is a folder, not a file; remove it"
    return f"cannot be opened ({exc.strerror or exc})"


#: The names :func:`_new_name` gives temporary and backup files: ``.<final>.<8 hex>.tmp|.bak``.
_OURS = re.compile(r"^\.[^/]+\.[0-9a-f]{8}\.(tmp|bak)$")


def _journal(path: Path) -> None:
    """Write ``path`` (a temporary or backup file about to be made) into the journal of the
    held folder it is in, if any (a file made outside a held folder is never removed by
    anyone but its maker)."""
    folder = path.parent.resolve()
    for root, fd in _HELD.items():
        if folder == root or root in folder.parents:
            rel = (folder / path.name).relative_to(root).as_posix()
            os.write(fd, f"{rel}\n".encode())  # at the descriptor's offset: the end
            return


def _remove_leftovers(root: Path, journal: list[str]) -> None:
    """Delete the temporary and backup files a killed run left under ``root``: only those its
    journal names, only names of :data:`_OURS` inside ``root``, only regular files (never
    through a link). Called with the folder's lock held, so no run is using them."""
    for rel in journal:
        parts = Path(rel).parts
        if not rel or Path(rel).is_absolute() or ".." in parts or not _OURS.match(parts[-1]):
            continue
        leftover = root / rel
        with contextlib.suppress(OSError):
            if stat.S_ISREG(os.lstat(leftover).st_mode):
                leftover.unlink()


# ---------------------------------------------------------------- writing

TEMP_SUFFIX = ".tmp"
BACKUP_SUFFIX = ".bak"


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that a reader never sees a half-written file."""
    atomic_write_bytes(path, text.encode())


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that a reader never sees a half-written file: into a new
    temporary file beside it (:func:`write_beside`), then renamed over it (a link there is
    replaced, never followed)."""
    tmp = write_beside(path, data)
    try:
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_beside(final: Path, data: bytes) -> Path:
    """``data`` in a new temporary file beside ``final`` (its folder made if missing; the name
    journalled, :func:`_new_name`; never through a link, :func:`write_new`), removed again if
    writing fails; its path."""
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = _new_name(final, TEMP_SUFFIX)
    try:
        write_new(tmp, data)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    return tmp


def write_new(path: Path, data: bytes) -> None:
    """Write ``data`` to a file that must not exist yet (``O_EXCL``: a file, link or anything
    else of that name is never opened), mode 0644 less the umask."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC,
                 0o644)
    with os.fdopen(fd, "wb") as f:
        f.write(data)


def _new_name(path: Path, suffix: str) -> Path:
    """A name beside ``path`` that nothing has (``.<name>.<8 hex><suffix>``), written into the
    folder's journal before anything of that name is made."""
    while True:
        candidate = path.with_name(f".{path.name}.{secrets.token_hex(4)}{suffix}")
        if not os.path.lexists(candidate):
            _journal(candidate)
            return candidate


def png_bytes(fig) -> bytes:
    """A matplotlib figure as PNG bytes (and closed), without the writer's ``Software`` text:
    the bytes depend on the pixels only."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def csv_text(df: pd.DataFrame, sparse: Collection[str] = ()) -> str:
    """A table as CSV text (column names carry their units; numbers to 10 significant digits).

    Missing values are handled here, once: a missing number is an empty cell, and numeric
    columns stay numeric. A number may be missing only in a row that did not converge
    (``converged`` False) or in a column listed in ``sparse`` (one that applies to some rows
    only); any other NaN, and any infinity, is refused (ValueError naming the columns).
    """
    numeric = df.select_dtypes(include=[np.number])
    if numeric.size:
        values = numeric.to_numpy(dtype=float)
        inf = [c for c, bad in zip(numeric.columns, np.isinf(values).any(axis=0), strict=True)
               if bad]
        if inf:
            raise ValueError(f"refusing to write infinite values: columns {inf}")
        failed = (~df["converged"].astype(bool)).to_numpy() if "converged" in df else \
            np.zeros(len(df), dtype=bool)
        nan = np.isnan(values) & ~failed[:, None]
        bad = [c for c, b in zip(numeric.columns, nan.any(axis=0), strict=True)
               if b and c not in sparse]
        if bad:
            raise ValueError(f"refusing to write NaN in converged rows: columns {bad}")
        floats = df.select_dtypes(include=[np.floating]).columns
        df = df.assign(**{c: df[c] + 0.0 for c in floats})  # -0.0 + 0.0 = 0.0: never "-0"
    return df.to_csv(index=False, float_format="%.10g", na_rep="")


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (np.floating, float)):
        v = float(value) + 0.0  # never -0
        return v if math.isfinite(v) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, Path):
        return str(value)
    return value


def number_text(value: float | None, digits: int = 2, none: str = "none") -> str:
    """``value`` with ``digits`` decimals for a message, ``none`` when missing (None or NaN),
    and never "-0.00": what rounds to zero is printed as zero."""
    if value is None or not math.isfinite(value):
        return none
    return f"{round(value, digits) + 0.0:.{digits}f}"


def json_text(record: Mapping[str, Any]) -> str:
    """A record as JSON (non-finite numbers become null)."""
    return json.dumps(_jsonable(record), indent=2, allow_nan=False) + "\n"


#: The libraries whose versions can change the numbers or the pictures (named in the sidecar).
LIBRARIES = ("numpy", "scipy", "pandas", "matplotlib")


def provenance() -> dict[str, Any]:
    """What made the numbers, for the tracked sidecar: the package, Python and library
    versions (the same on every run on one machine)."""
    from . import __version__

    return {"replicate_version": __version__, "python": platform.python_version(),
            "libraries": {lib: metadata.version(lib) for lib in LIBRARIES}}


def utc_now() -> str:
    """The current time, UTC, to the second (ISO 8601)."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def run_facts(command: str) -> dict[str, Any]:
    """The facts of this run for its run record: the command, when and on which host."""
    return {"command": command, "created_utc": utc_now(), "host": platform.node()}


# ---------------------------------------------------------------- measurements of the run

RUN_SUFFIX = ".run.json"
RUN_SCHEMA = RUN_SCHEMA_ID

#: Sidecar keys whose whole value describes how the run went, not its result: the command line
#: and host of :func:`run_facts` (older sidecars hold them), fig8's workers, cache use and line
#: times.
RUN_KEYS = frozenset({"command", "host", "parallel"})
#: Keys that look like measurements but are settings: the solver's time limits.
SETTING_KEYS = frozenset({"max_seconds"})
_MEASUREMENT = re.compile(r"(^|_)(seconds|ms|utc)$")


def is_measurement(key: str) -> bool:
    """Whether a sidecar key or CSV column measures the run rather than its result: a
    duration (``seconds``, ``*_seconds``, ``*_ms``), a time stamp (``*_utc``) or one of
    :data:`RUN_KEYS`; the time limits of :data:`SETTING_KEYS` are settings and stay."""
    return key in RUN_KEYS or (key not in SETTING_KEYS and bool(_MEASUREMENT.search(key)))


def _pointer(parts: tuple[str | int, ...]) -> str:
    """RFC 6901 JSON pointer of a path of keys and list indices."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def _unpointer(pointer: str) -> list[str]:
    return [p.replace("~1", "/").replace("~0", "~") for p in pointer.split("/")[1:]]


def split_measured(record: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """``record`` (made JSON-able) without its measurements, and the measurements taken out
    (JSON pointer -> value), at any depth of dicts and lists."""
    measured: dict[str, Any] = {}

    def strip(value: Any, parts: tuple[str | int, ...]) -> Any:
        if isinstance(value, dict):
            kept = {}
            for k, v in value.items():
                if is_measurement(k):
                    measured[_pointer((*parts, k))] = v
                else:
                    kept[k] = strip(v, (*parts, k))
            return kept
        if isinstance(value, list):
            return [strip(v, (*parts, i)) for i, v in enumerate(value)]
        return value

    return strip(_jsonable(record), ()), measured


def merge_measured(record: Mapping[str, Any], measured: Mapping[str, Any]) -> dict[str, Any]:
    """``record`` with the measurements of :func:`split_measured` put back where they were
    (a pointer whose parent is gone is skipped)."""
    full = json.loads(json.dumps(_jsonable(record)))  # a deep copy
    for pointer, value in measured.items():
        *parents, last = _unpointer(pointer)
        node: Any = full
        try:
            for p in parents:
                node = node[int(p)] if isinstance(node, list) else node[p]
        except (KeyError, IndexError, ValueError, TypeError):
            continue
        if isinstance(node, dict):
            node[last] = value
    return full


def split_columns(df: pd.DataFrame) -> tuple[pd.DataFrame, dict[str, list]]:
    """A table without its measurement columns (:func:`is_measurement`), and those columns
    (name -> one JSON-able value per row, None where missing)."""
    names = [c for c in df.columns if is_measurement(str(c))]
    return df.drop(columns=names), {
        str(c): _jsonable([None if pd.isna(v) else v for v in df[c].tolist()]) for c in names}


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@dataclass
class OutputSet:
    """The files of one command run, staged under temporary names until :meth:`commit`.

    Attributes:
        out: output root; name: output name (``fig5``, ``solve``, ``continue_lambda0``).
    """

    out: Path
    name: str
    _staged: dict[str, tuple[Path, Path, str]] = field(default_factory=dict)
    _kept: dict[str, tuple[Path, str]] = field(default_factory=dict)
    _columns: dict[str, dict[str, list]] = field(default_factory=dict)
    _companions: dict[Path, Path] = field(default_factory=dict)

    def _write_staged(self, final: Path, data: bytes) -> Path:
        """``data`` in a new temporary file beside ``final`` (journalled, never through a
        link); its path."""
        try:
            return write_beside(final, data)
        except OSError as exc:
            raise OutputError(f"cannot write {final} ({exc.strerror or exc})") from None

    def _stage(self, key: str, final: Path, data: bytes) -> Path:
        self._staged[key] = (self._write_staged(final, data), final, sha256(data))
        return final

    def table(self, df: pd.DataFrame, key: str = "", sparse: Collection[str] = ()) -> str:
        """Stage a table (``data/<name>.csv`` or ``data/<name>_<key>.csv``) without its
        measurement columns (they go to the run record); returns its CSV text (what a reader
        of the file will see)."""
        kept, measured = split_columns(df)
        text = csv_text(kept, sparse)
        out_key = "csv" + (f"_{key}" if key else "")
        self._stage(out_key, table_path(self.out, self.name, key), text.encode())
        if measured:
            self._columns[out_key] = measured
        return text

    def figure(self, fig) -> None:
        """Stage the PNG of a matplotlib figure (and close it; :func:`png_bytes`)."""
        self._stage("png", paths(self.out, self.name)["png"], png_bytes(fig))

    def member(self, key: str, rel: str, text: str) -> None:
        """Stage a further file of the set at ``rel`` (a path relative to the output root,
        e.g. ``data/findings.csv``), listed and digested under ``key`` like the tables (a
        ``.csv`` one is read back as a table of that key)."""
        self._stage(key, _inside(self.out, rel), text.encode())

    def companion(self, rel: str, text: str) -> None:
        """Stage a file at ``rel`` that is replaced in the same commit as the set but is not
        one of its files (it holds more than the set: the README's generated section); the
        sidecar neither lists nor digests it."""
        final = _inside(self.out, rel)
        self._companions[final] = self._write_staged(final, text.encode())

    def adopt(self, files: Mapping[str, tuple[Path, str]]) -> None:
        """Keep files already in place (key -> (path, digest)) as part of the set."""
        self._kept.update(files)

    @property
    def outputs(self) -> dict[str, str]:
        """Key -> final path of every file of the set, the sidecar last."""
        return {**{k: str(p) for k, (p, _) in self._kept.items()},
                **{k: str(f) for k, (_, f, _) in self._staged.items()},
                "json": str(paths(self.out, self.name)["json"])}

    @property
    def digests(self) -> dict[str, str]:
        return {**{k: d for k, (_, d) in self._kept.items()},
                **{k: d for k, (_, _, d) in self._staged.items()}}

    def commit(self, record: Mapping[str, Any], run: Mapping[str, Any] | None = None
               ) -> dict[str, Any]:
        """Move every staged file (and companion) into place, write the sidecar (``record``
        without its measurements, with the files' digests and root-relative paths) last, then
        the run record (this run's facts ``run``, the measurements, the digest of the
        sidecar); SIGINT/SIGTERM wait until it is done. Returns the record as the run made it:
        the measurements in place, the run's facts at the top, ``outputs`` as paths under
        ``out``.

        ``run`` may carry ``measured`` and ``columns`` of an earlier run record (a replot keeps
        them). A name to be replaced that holds anything but a regular file (a link, a folder)
        is refused first (:class:`OutputError`, nothing moved). The files being replaced are
        renamed to new backup names (the old sidecar first, so it never stands beside new
        files); if a move fails, the old set is put back and :class:`OutputError` raised. A
        kill mid-move leaves no sidecar (and backups, journalled, that the next run in the
        folder removes)."""
        run = dict(run or {})
        stable, measured = split_measured(record)
        measured = {**run.get("measured", {}), **measured}
        columns = {**run.get("columns", {}), **self._columns}
        where = self.outputs
        side_record = {**stable, "outputs": {k: Path(v).relative_to(self.out).as_posix()
                                             for k, v in where.items()},
                       "digests": self.digests}
        text = json_text(side_record)
        run_record = {"schema": RUN_SCHEMA, "name": self.name,
                      "sidecar_sha256": sha256(text.encode()),
                      **_jsonable(run_record_facts(run)),
                      "measured": _jsonable(measured), "columns": columns}
        side, run_path = paths(self.out, self.name)["json"], paths(self.out, self.name)["run"]
        moves = [(tmp, final) for tmp, final, _ in self._staged.values()]
        moves += [(tmp, final) for final, tmp in self._companions.items()]
        finals = [side, run_path, *(final for _, final in moves)]
        try:
            for final in finals:
                replaceable(final)
        except OutputError:
            self.discard()
            raise
        backups: dict[Path, Path] = {}
        placed: list[Path] = []
        with _signals_deferred():
            try:
                for final in finals:
                    if os.path.lexists(final):
                        backups[final] = _new_name(final, BACKUP_SUFFIX)
                        os.replace(final, backups[final])
                for tmp, final in moves:
                    os.replace(tmp, final)
                    placed.append(final)
                atomic_write_text(side, text)
                placed.append(side)
                atomic_write_text(run_path, json_text(run_record))
            except BaseException as exc:
                for final in placed:
                    final.unlink(missing_ok=True)
                for final, backup in backups.items():
                    with contextlib.suppress(OSError):
                        os.replace(backup, final)
                self.discard()
                if not isinstance(exc, OSError):
                    raise
                raise OutputError(f"cannot write the outputs of {self.name} under {self.out} "
                                  f"({exc.strerror or exc}); the previous ones are kept") from None
            self._staged.clear()
            self._companions.clear()
            for backup in backups.values():
                backup.unlink(missing_ok=True)
        return {**merge_measured({**side_record, "outputs": where}, measured),
                **run_record_facts(run_record)}

    def discard(self) -> None:
        """Remove the staged files (the previous set stays as it was)."""
        for tmp in [t for t, _, _ in self._staged.values()] + list(self._companions.values()):
            tmp.unlink(missing_ok=True)
        self._staged.clear()
        self._companions.clear()


def _inside(out: Path, rel: str) -> Path:
    """``out/rel`` for a relative path that stays inside ``out`` (ValueError otherwise: a
    caller's mistake)."""
    parts = PurePosixPath(rel).parts
    if not parts or PurePosixPath(rel).is_absolute() or ".." in parts:
        raise ValueError(f"{rel!r} is not a path inside the output root")
    return Path(out, *parts)


def replaceable(path: Path) -> None:
    """Nothing or a regular file at ``path`` (what a commit may replace); :class:`OutputError`
    naming it otherwise: a link, a folder or a device there is not ours to replace."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    except OSError as exc:
        raise OutputError(f"cannot check {path} ({exc.strerror or exc})") from None
    if not stat.S_ISREG(mode):
        raise OutputError(f"{path} is {kind_of(mode)}, not a file replicate wrote; remove it or "
                          "choose another --out (the previous outputs are kept)")


def kind_of(mode: int) -> str:
    """What a file of mode ``mode`` is, for a message."""
    for test, what in ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISDIR, "a folder"),
                       (stat.S_ISFIFO, "a named pipe"), (stat.S_ISCHR, "a device"),
                       (stat.S_ISBLK, "a device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return what
    return "not a regular file"


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """SIGINT and SIGTERM are held back while the block runs, then delivered (to the handlers
    that were in place). Python handlers, not the thread's signal mask: the kernel may deliver
    a process signal to any thread (BLAS threads do not block it), but Python runs its
    handlers in the main thread."""
    if threading.current_thread() is not threading.main_thread():  # cannot defer: no-op
        yield
        return
    held: list[int] = []
    previous = {s: signal.signal(s, lambda signum, frame: held.append(signum))
                for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, signal.SIG_DFL if handler is None else handler)
        for s in dict.fromkeys(held):
            signal.raise_signal(s)


# ---------------------------------------------------------------- reading back


@dataclass(frozen=True)
class Loaded:
    """A command's outputs read back: the sidecar record and its tables by key ('' for the
    main table)."""

    record: dict[str, Any]
    tables: dict[str, pd.DataFrame]


def file_of(out: str | Path, name: str, key: str, rel: str | None = None) -> Path:
    """Where the file ``key`` of output ``name`` lives under ``out``: at ``rel`` (the path the
    sidecar records, relative to the root) when given, else where ``csv``, ``csv_<table>`` and
    ``png`` always are; a set is read where it is, even if its folder was moved."""
    if rel is not None:
        try:
            return _inside(Path(out), rel)
        except ValueError:
            raise InvalidOutput(f"the sidecar of {name} under {out} names {rel!r}, a path "
                                "outside its folder") from None
    if key == "png":
        return paths(out, name)["png"]
    if key == "csv" or key.startswith("csv_"):
        return table_path(out, name, key[4:])
    raise InvalidOutput(f"unknown output {key!r} in the sidecar of {name}")


#: Largest files read back (bytes): a sidecar or run record, a table, a figure. Far above what
#: any command writes (the largest table, fig8's at 400 x 400, is ~100 MB); a larger file (or
#: a link to /dev/zero) is refused before it is read, never read whole.
MAX_RECORD_BYTES = 64 << 20
MAX_TABLE_BYTES = 512 << 20
MAX_FIGURE_BYTES = 256 << 20


def read_regular(path: Path, limit: int, follow: bool = False) -> bytes:
    """The bytes of ``path``, a regular file of at most ``limit`` bytes, opened without
    following a link (unless ``follow``: a file the user names) and without blocking;
    FileNotFoundError if there is none, :class:`InvalidOutput` (one line naming it) if it is
    a link, a folder, a pipe or a device, or larger than ``limit``."""
    flags = os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | (0 if follow else os.O_NOFOLLOW)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise
    except OSError as exc:
        raise InvalidOutput(f"{path} {_not_a_file(Path(path), exc)}") from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise InvalidOutput(f"{path} is {kind_of(mode)}, not a file replicate wrote")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            raise InvalidOutput(f"{path} is larger than {limit >> 20} MiB, more than replicate "
                                "writes there; not read")
        return b"".join(chunks)
    except OSError as exc:
        raise InvalidOutput(f"cannot read {path} ({exc.strerror or exc})") from None
    finally:
        os.close(fd)


def read_record(path: Path, schema: Mapping[str, Any], what: str = "sidecar",
                follow: bool = False) -> tuple[dict[str, Any], bytes]:
    """A JSON record read from ``path`` (:func:`read_regular`, :data:`MAX_RECORD_BYTES`) and
    checked against ``schema`` (:mod:`replicate.schemas`), with its bytes;
    FileNotFoundError if absent, :class:`InvalidOutput` naming the file and what is wrong."""
    from .schemas import problem

    raw = read_regular(path, MAX_RECORD_BYTES, follow)
    try:
        record = json.loads(raw, parse_constant=_no_constant)
    except ValueError as exc:  # not JSON, not text, NaN
        raise InvalidOutput(f"{path} is not a valid {what} ({type(exc).__name__})") from None
    wrong = problem(record, schema)
    if wrong:
        raise InvalidOutput(f"{path} is not a valid {what}: {wrong}")
    return record, raw


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not JSON")


def load(name: str, out: str | Path = ".", run: bool = False,
         schema: Mapping[str, Any] | None = None, without: Collection[str] = ()) -> Loaded:
    """The outputs of ``name`` under ``out``, with the sidecar checked against ``schema``
    (default :data:`replicate.schemas.SIDECAR`) and every file against the digest the sidecar
    names: :class:`MissingOutput` if there is no sidecar, :class:`InvalidOutput` if the set
    fails its check (a file missing, edited or of another run, a sidecar of the wrong shape).
    Files of the keys in ``without`` are not read (``--replot`` makes the PNG anew).

    With ``run``, the set as its run made it: the measurements of its run record
    (:func:`load_run`) put back into the record and the tables, and the run's facts
    (``command``, ``created_utc``, ``seconds``, ...) at the top of the record; without a
    matching run record, the tracked set alone."""
    from .schemas import SIDECAR

    side = paths(out, name)["json"]
    try:
        record, raw = read_record(side, SIDECAR if schema is None else schema)
    except FileNotFoundError:
        raise MissingOutput(f"no outputs of {name} under {out} (missing {side}); run "
                            f"`replicate {name}` first") from None
    digests = record["digests"]
    tables = {}
    for key, rel in record["outputs"].items():
        if key == "json" or key in without:
            continue
        path = file_of(out, name, key, rel)
        limit = MAX_FIGURE_BYTES if key == "png" else MAX_TABLE_BYTES
        try:
            data = read_regular(path, limit)
        except FileNotFoundError:
            raise InvalidOutput(f"{path} named by {side} is missing") from None
        if key in digests and sha256(data) != digests[key]:
            raise InvalidOutput(f"{path} does not match its sidecar {side} (another run?)")
        if key.startswith("csv"):
            try:
                tables[key[4:]] = read_csv_text(data.decode())
            except (UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
                raise InvalidOutput(f"{path} is not a table ({type(exc).__name__})") from None
    facts = _run_record(out, name, sha256(raw)) if run else None
    if facts:
        record = {**merge_measured(record, facts.get("measured", {})),
                  **run_record_facts(facts)}
        for key, columns in facts.get("columns", {}).items():
            table = tables.get(key[4:])
            if table is not None and all(len(v) == len(table) for v in columns.values()):
                tables[key[4:]] = table.assign(**columns)
    return Loaded(record, tables)


#: Run-record keys that are bookkeeping, not facts of the run.
_RUN_BOOKKEEPING = ("schema", "name", "sidecar_sha256", "measured", "columns")


def run_record_facts(run: Mapping[str, Any]) -> dict[str, Any]:
    """The facts of a run record (``command``, ``created_utc``, ``seconds``, ...)."""
    return {k: v for k, v in run.items() if k not in _RUN_BOOKKEEPING}


def load_run(name: str, out: str | Path = ".") -> dict[str, Any] | None:
    """The run record of the set ``name`` under ``out`` (see the module docstring), or None if
    there is none, it is unreadable or of the wrong shape, or it belongs to another sidecar
    than the one in place."""
    try:
        raw = read_regular(paths(out, name)["json"], MAX_RECORD_BYTES)
    except (OSError, OutputError):
        return None
    return _run_record(out, name, sha256(raw))


def _run_record(out: str | Path, name: str, sidecar_digest: str) -> dict[str, Any] | None:
    from .schemas import RUN_RECORD

    try:
        record, _ = read_record(paths(out, name)["run"], RUN_RECORD, "run record")
    except (OSError, OutputError):
        return None
    return record if record["sidecar_sha256"] == sidecar_digest else None


def read_csv_text(text: str) -> pd.DataFrame:
    """A table from CSV text, as every reader of the outputs gets it: empty cells are missing
    values, and a column of True / False cells is boolean (pandas' nullable ``boolean`` where
    some cells are empty: a flag that does not apply to the row), never strings."""
    df = pd.read_csv(io.StringIO(text), keep_default_na=False, na_values=[""])
    for name in df.columns:
        present = df[name].dropna()
        if df[name].dtype == "object" and len(present) and \
                all(isinstance(v, (bool, np.bool_)) for v in present):
            df[name] = df[name].astype("boolean")
    return df
