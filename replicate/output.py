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
(temporary and backup files) is removed by the next command in the folder.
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
import signal
import tempfile
import threading
from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd


class OutputError(RuntimeError):
    """The output folder cannot be used (missing parent, not writable, in use): one line."""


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
    """Check that ``out`` can take outputs (creating it and its data/ and figures/ folders);
    :class:`OutputError` with one line if not. Called before any computation."""
    root = Path(out)
    if root.exists() and not root.is_dir():
        raise OutputError(f"--out {root} is not a folder")
    if not root.exists() and not root.parent.is_dir():
        why = "is not a folder" if root.parent.exists() else "does not exist"
        raise OutputError(f"--out {root}: its parent folder {root.parent} {why}")
    for sub in ("data", "figures"):
        folder = root / sub
        try:
            folder.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=folder):
                pass
        except OSError as exc:
            raise OutputError(f"--out {root}: cannot write to {folder} "
                              f"({exc.strerror or exc})") from None
    return root


@contextlib.contextmanager
def folder_lock(out: str | Path) -> Iterator[None]:
    """Hold the output folder ``out`` for one command (an advisory lock on ``out/.lock``).

    A second command that wants the same folder fails at once with :class:`OutputError` naming
    the process that holds it (it does not wait: a figure can run for minutes). The lock goes
    with the process, however it ends.
    """
    root = prepare(out)
    path = root / ".lock"
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EAGAIN, errno.EACCES):
                raise
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "another process"
            raise OutputError(f"--out {root} is in use by another replicate run ({holder}); "
                              "wait for it to finish or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"pid {os.getpid()}".encode(), 0)
        _remove_leftovers(root)
        yield
    finally:
        os.close(fd)  # closing the descriptor releases the lock


def _remove_leftovers(root: Path) -> None:
    """Delete the temporary and backup files a killed run left in ``root``'s data/ and
    figures/ (only called with the folder's lock held, so no run is using them)."""
    for sub in ("data", "figures"):
        for pattern in (f".*{TEMP_SUFFIX}", f".*{BACKUP_SUFFIX}"):
            for leftover in (root / sub).glob(pattern):
                with contextlib.suppress(OSError):
                    leftover.unlink()


# ---------------------------------------------------------------- writing

TEMP_SUFFIX = ".tmp"
BACKUP_SUFFIX = ".bak"


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that a reader never sees a half-written file."""
    atomic_write_bytes(path, text.encode())


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that a reader never sees a half-written file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _temp_path(path)
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def png_bytes(fig) -> bytes:
    """A matplotlib figure as PNG bytes (and closed), without the writer's ``Software`` text:
    the bytes depend on the pixels only."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def _temp_path(path: Path) -> Path:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=TEMP_SUFFIX)
    os.close(fd)
    os.chmod(tmp, 0o644)  # mkstemp makes 0600 files
    return Path(tmp)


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
RUN_SCHEMA = "replicate.run/1"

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

    def _stage(self, key: str, final: Path, data: bytes) -> Path:
        try:
            final.parent.mkdir(parents=True, exist_ok=True)
            tmp = _temp_path(final)
            self._staged[key] = (tmp, final, sha256(data))
            tmp.write_bytes(data)
        except OSError as exc:
            raise OutputError(f"cannot write {final} ({exc.strerror or exc})") from None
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
        """Move every staged file into place, write the sidecar (``record`` without its
        measurements, with the files' digests and root-relative paths) last, then the run
        record (this run's facts ``run``, the measurements, the digest of the sidecar);
        SIGINT/SIGTERM wait until it is done. Returns the record as the run made it: the
        measurements in place, the run's facts at the top, ``outputs`` as paths under ``out``.

        ``run`` may carry ``measured`` and ``columns`` of an earlier run record (a replot keeps
        them). The files being replaced are first renamed to backups (the old sidecar first,
        so it never stands beside new files); if a move fails, the old set is put back and
        :class:`OutputError` raised. A kill mid-move leaves no sidecar (and backups that the
        next run in the folder removes)."""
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
        finals = [side, run_path, *(final for _, final, _ in self._staged.values())]
        backups: dict[Path, Path] = {}
        placed: list[Path] = []
        with _signals_deferred():
            try:
                for final in finals:
                    if final.exists():
                        backups[final] = final.with_name(f".{final.name}{BACKUP_SUFFIX}")
                        os.replace(final, backups[final])
                for tmp, final, _ in self._staged.values():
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
            for backup in backups.values():
                backup.unlink(missing_ok=True)
        return {**merge_measured({**side_record, "outputs": where}, measured),
                **run_record_facts(run_record)}

    def discard(self) -> None:
        """Remove the staged files (the previous set stays as it was)."""
        for tmp, _, _ in self._staged.values():
            tmp.unlink(missing_ok=True)
        self._staged.clear()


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


def file_of(out: str | Path, name: str, key: str) -> Path:
    """Where the file ``key`` (``csv``, ``csv_<table>``, ``png``) of output ``name`` lives under
    ``out``: a set is read where it is, even if its folder was moved since it was written."""
    if key == "png":
        return paths(out, name)["png"]
    if key == "csv" or key.startswith("csv_"):
        return table_path(out, name, key[4:])
    raise OutputError(f"unknown output {key!r} in the sidecar of {name}")


def load(name: str, out: str | Path = ".", run: bool = False) -> Loaded:
    """The outputs of ``name`` under ``out``, with every file checked against the digest its
    sidecar names (:class:`OutputError` if the set is missing, incomplete or mixed).

    With ``run``, the set as its run made it: the measurements of its run record
    (:func:`load_run`) put back into the record and the tables, and the run's facts
    (``command``, ``created_utc``, ``seconds``, ...) at the top of the record; without a
    matching run record, the tracked set alone."""
    side = paths(out, name)["json"]
    try:
        raw = side.read_bytes()
        record = json.loads(raw)
    except FileNotFoundError:
        raise OutputError(f"no outputs of {name} under {out} (missing {side}); run "
                          f"`replicate {name}` first") from None
    except ValueError as exc:  # not JSON, not text
        raise OutputError(f"{side} is not a valid sidecar ({type(exc).__name__})") from None
    if not isinstance(record, dict) or not isinstance(record.get("outputs", {}), dict):
        raise OutputError(f"{side} is not a valid sidecar (no record of outputs)")
    digests = record.get("digests", {})
    tables = {}
    for key in record.get("outputs", {}):
        if key == "json":
            continue
        path = file_of(out, name, key)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise OutputError(f"{path} named by {side} is missing") from None
        if key in digests and sha256(data) != digests[key]:
            raise OutputError(f"{path} does not match its sidecar {side} (another run?)")
        if key.startswith("csv"):
            tables[key[4:]] = read_csv_text(data.decode())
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
    there is none, it is unreadable, or it belongs to another sidecar than the one in place."""
    try:
        raw = paths(out, name)["json"].read_bytes()
    except OSError:
        return None
    return _run_record(out, name, sha256(raw))


def _run_record(out: str | Path, name: str, sidecar_digest: str) -> dict[str, Any] | None:
    try:
        record = json.loads(paths(out, name)["run"].read_bytes())
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("schema") != RUN_SCHEMA \
            or record.get("sidecar_sha256") != sidecar_digest \
            or not isinstance(record.get("measured", {}), dict) \
            or not isinstance(record.get("columns", {}), dict) \
            or not all(isinstance(c, dict) and all(isinstance(v, list) for v in c.values())
                       for c in record.get("columns", {}).values()):
        return None
    return record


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
