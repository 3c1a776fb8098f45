"""Logging to a rule's log file, and atomic writes of result files."""

from __future__ import annotations

import contextlib
import json
import logging
import os
import tempfile
from pathlib import Path

log = logging.getLogger("kirigami")


@contextlib.contextmanager
def log_to(path: str | os.PathLike | None):
    """Send the ``kirigami`` logger's lines (one per load step / iteration) to ``path``."""
    handler: logging.Handler
    if path is None:
        handler = logging.StreamHandler()
    else:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        handler = logging.FileHandler(path, mode="w")
    handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(message)s"))
    log.addHandler(handler)
    logging.getLogger("skfem").setLevel(logging.WARNING)
    old = log.level
    log.setLevel(logging.INFO)
    try:
        yield log
    finally:
        log.removeHandler(handler)
        handler.close()
        log.setLevel(old)


def _fsync(path, strict: bool = True) -> None:
    """Flush a file's (or, ``strict=False``, a folder's: best effort) data to disk, so a rename never
    lands before the bytes it names."""
    try:
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError:
        if strict:
            raise


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success.

    The temporary file is hidden (``.<name>.<random><suffix>``, the suffix kept so writers that
    infer the format from it still work), flushed to disk before the rename, and removed on any
    exception (including ``KeyboardInterrupt`` and the ``SystemExit`` of a SIGTERM handler).  So
    ``path`` is either the complete new file or untouched.  Only a hard kill (SIGKILL, power loss)
    between creation and rename can leave the hidden temporary behind; nothing reads it.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        _fsync(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
        _fsync(path.parent, strict=False)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_json(path: str | os.PathLike, data) -> None:
    """Write ``data`` as indented, key-sorted JSON, atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "w") as f:
            json.dump(data, f, indent=2, sort_keys=True)
            f.write("\n")


def write_csv(path: str | os.PathLike, frame) -> None:
    """Write a pandas frame as CSV (fixed float format), atomically."""
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.10g")
