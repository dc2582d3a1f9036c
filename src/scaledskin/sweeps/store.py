"""The sweep store: one SQLite file that loses nothing.

Why SQLite: it ships with Python (no dependency), one file is the whole store, every
design is committed in one transaction (its row and its curves together, or neither), a
process killed at any moment (SIGKILL included) leaves the last committed state readable
(write-ahead log), and a reader (``scaledskin table``, a notebook) can read while a sweep
writes. Parquet or Zarr would need a file per design or a rewrite per commit to be as safe.

Tables::

    meta(key, value)                      schema version, software that created the store
    designs(id PRIMARY KEY, kind, status, params, design, study, row, version,
            wall_seconds, finished_utc)   one row per design; JSON in params/design/study/row
    curves(id PRIMARY KEY, data)          the design's curves, .npz bytes

A design id (:func:`.spec.design_id`) is never written twice: a restarted sweep skips the
ids already present (any status: a failed design is recorded, not retried). One sweep
writes to a store at a time: :meth:`Store.lock` takes an exclusive ``flock`` on
``STORE.lock`` and a second sweep is refused with the holder's pid.
"""

from __future__ import annotations

import fcntl
import json
import os
import sqlite3
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from .._version import __version__
from .record import Record, unpack_curves

__all__ = ["SCHEMA_VERSION", "Store", "StoreBusy", "StoreError", "open_store"]

SCHEMA_VERSION = "1"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS designs (
    id TEXT PRIMARY KEY, kind TEXT NOT NULL, status TEXT NOT NULL, params TEXT NOT NULL,
    design TEXT, study TEXT NOT NULL, row TEXT NOT NULL, version TEXT NOT NULL,
    wall_seconds REAL, finished_utc TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS curves (id TEXT PRIMARY KEY REFERENCES designs(id), data BLOB);
"""


class StoreError(RuntimeError):
    """A store that cannot be opened or read (not a store, a newer schema)."""


class StoreBusy(StoreError):
    """Another sweep is writing to the store."""


@dataclass(frozen=True)
class Entry:
    """One stored design: its row (a mapping), the design and study (mappings) and its
    curves (loaded on demand by :meth:`Store.curves`)."""

    id: str
    row: dict
    design: dict | None
    study: dict


#: called inside :meth:`Store.put`'s transaction, between its two writes (the row and the
#: curves), when set: a seam for the tests that kill a sweep exactly there (None: nothing)
INSIDE_PUT: Callable[[str], None] | None = None


class Store:
    """An open store (see the module docstring). Use :func:`open_store`."""

    def __init__(self, path: Path, connection: sqlite3.Connection):
        self.path = path
        self._db = connection
        self._lock_file = None

    # -- writing ----------------------------------------------------------------------------
    @contextmanager
    def lock(self):
        """Hold the store for one writer; raises :class:`StoreBusy` if another holds it."""
        lock_path = self.path.with_name(self.path.name + ".lock")
        for _ in range(10):  # the file may be removed by its holder between open and flock
            handle = open(lock_path, "a+")  # noqa: SIM115 - held for the context's duration
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                handle.seek(0)
                holder = handle.read().strip() or "?"
                handle.close()
                raise StoreBusy(f"{self.path}: another sweep (pid {holder}) is writing to "
                                "this store; wait for it to finish, or give another --out"
                                ) from None
            try:
                same = os.path.samestat(os.fstat(handle.fileno()), os.stat(lock_path))
            except FileNotFoundError:
                same = False
            if same:
                break
            handle.close()  # locked a file its holder removed as it ended: take the new one
        else:  # pragma: no cover - ten removals in a row
            raise StoreBusy(f"{self.path}: its lock keeps changing hands; try again")
        handle.seek(0)
        handle.truncate()
        handle.write(str(os.getpid()))
        handle.flush()
        try:
            yield self
        finally:
            # removed while still held (nobody else holds this file): a finished sweep
            # leaves no empty .lock beside its store
            lock_path.unlink(missing_ok=True)
            fcntl.flock(handle, fcntl.LOCK_UN)
            handle.close()

    def put(self, record: Record, design_json: str | None, study: dict) -> bool:
        """Commit one design (row and curves in one transaction). False if its id is
        already stored (nothing written)."""
        row = record.row
        with self._db:  # one transaction
            cursor = self._db.execute(
                "INSERT OR IGNORE INTO designs VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (record.id, row["kind"], row["status"], _dumps(row["params"]), design_json,
                 _dumps(study), _dumps(row), row["version"], row.get("wall_seconds"),
                 datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")))
            if cursor.rowcount == 0:
                return False
            if INSIDE_PUT is not None:
                INSIDE_PUT(record.id)
            self._db.execute("INSERT INTO curves VALUES (?, ?)", (record.id, record.curves))
        return True

    # -- reading ----------------------------------------------------------------------------
    def ids(self) -> set[str]:
        """Every stored design id."""
        return {r[0] for r in self._db.execute("SELECT id FROM designs")}

    def __len__(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM designs").fetchone()[0]

    def __contains__(self, design_id: str) -> bool:
        return self._db.execute("SELECT 1 FROM designs WHERE id = ?",
                                (design_id,)).fetchone() is not None

    def entries(self) -> list[Entry]:
        """Every stored design, sorted by id."""
        rows = self._db.execute("SELECT id, row, design, study FROM designs ORDER BY id")
        return [Entry(i, json.loads(r), json.loads(d) if d else None, json.loads(s))
                for i, r, d, s in rows]

    def entry(self, design_id: str) -> Entry:
        """One design by id (or by a unique prefix of it)."""
        found = self._db.execute(
            "SELECT id, row, design, study FROM designs WHERE id LIKE ? ORDER BY id LIMIT 2",
            (design_id.replace("%", "").replace("_", "") + "%",)).fetchall()
        if len(found) != 1:
            why = "no design" if not found else "more than one design"
            raise KeyError(f"{self.path}: {why} with id {design_id!r}")
        i, r, d, s = found[0]
        return Entry(i, json.loads(r), json.loads(d) if d else None, json.loads(s))

    def curves(self, design_id: str) -> dict[str, np.ndarray]:
        """The stored curves of one design (empty for invalid or failed designs)."""
        found = self._db.execute("SELECT data FROM curves WHERE id = ?",
                                 (design_id,)).fetchone()
        if found is None:
            raise KeyError(f"{self.path}: no design with id {design_id!r}")
        return unpack_curves(found[0] or b"")

    def records(self) -> list[dict]:
        """One flat mapping per design, sorted by id: ``id``, the parameters, the row's
        scalars (lists and mappings as JSON text). Columns that change from run to run end
        in ``_seconds``."""
        out = []
        for entry in self.entries():
            flat = {"id": entry.id}
            flat.update(entry.row.get("params", {}))
            for key, value in entry.row.items():
                if key in ("id", "params"):
                    continue
                flat[key] = _dumps(value) if isinstance(value, list | dict) else value
            out.append(flat)
        return out

    def to_pandas(self):
        """The table of :meth:`records` as a ``pandas.DataFrame`` (pandas needed)."""
        try:
            import pandas as pd
        except ImportError:  # pragma: no cover - pandas is in the sweep extra
            raise StoreError("to_pandas needs pandas: pip install 'scaledskin[sweep]'") from None
        return pd.DataFrame.from_records(self.records())

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _dumps(value) -> str:
    return json.dumps(value, sort_keys=True, allow_nan=True)


def open_store(path: str | Path, create: bool = False) -> Store:
    """Open the store at ``path`` (a file); with ``create``, make it if it does not exist.

    Raises
    ------
    StoreError
        ``path`` is missing (and ``create`` is False), is not a scaledskin store, or was
        written by a newer schema.
    """
    path = Path(path)
    if path.is_dir():
        raise StoreError(f"{path}: is a folder; a store is one file (e.g. {path}/sweep.sqlite)")
    fresh = not path.exists() or path.stat().st_size == 0
    if not path.exists():
        if not create:
            raise StoreError(f"{path}: no such store")
        parent = path.parent
        if parent.exists() and not parent.is_dir():
            raise StoreError(f"{path}: {parent} is a file, not a folder")
        try:
            parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(f"{path}: cannot create its folder ({exc.strerror})") from None
    try:
        db = sqlite3.connect(path, timeout=30.0)
        known = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if not fresh and "meta" not in known:
            db.close()
            raise StoreError(f"{path}: not a scaledskin store (an SQLite file with other "
                             "tables); give another path")
        if create:  # the writer: a write-ahead log lets readers read while it writes
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA synchronous=NORMAL")
            with db:
                db.executescript(_SCHEMA)
                db.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,))
                db.execute("INSERT OR IGNORE INTO meta VALUES ('created_by', ?)",
                           (f"scaledskin {__version__}",))
        schema = db.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
    except sqlite3.DatabaseError as exc:
        raise StoreError(f"{path}: not a scaledskin store ({exc})") from None
    if schema is None or schema[0] != SCHEMA_VERSION:
        db.close()
        raise StoreError(f"{path}: store schema {schema and schema[0]!r}, this scaledskin reads "
                         f"{SCHEMA_VERSION!r}")
    return Store(path, db)
