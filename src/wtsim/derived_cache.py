"""Derived data cached on disk, keyed by their inputs and by the code that computes them.

What a run derives from the turbine alone (the BEM's steady C_P/C_T/C_Q surface, the
structural working-point set) takes seconds to compute and is the same every run: it
is computed once and stored as ``.npz`` under ``$WTSIM_CACHE_DIR/<kind>`` (or
``~/.cache/wtsim/<kind>``).  A file's name holds :func:`digest` of everything the data
depend on: the parsed values of the deck and of the process file that the computation
reads, its options, and :func:`source_digest` of the packages whose code computes it.
A changed input or a changed line of that code gives a new key, and the data are
computed afresh; the old file is left for the old inputs.  Files are written whole
(a temporary file renamed into place), so concurrent builders (test workers, campaign
workers) never read half a file; one that cannot be read is computed again.

Compiled kernels are cached apart, by :mod:`wtsim.jit_cache`, under the digest of the
whole package's source.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

import numpy as np

__all__ = ["cache_dir", "source_digest", "digest", "save_npz", "load_npz", "load_cached", "store_cached"]

_PACKAGE = Path(__file__).resolve().parent


def cache_dir(kind: str) -> Path:
    """The folder of one kind of derived data: ``$WTSIM_CACHE_DIR/<kind>`` or
    ``~/.cache/wtsim/<kind>`` (made when first written)."""
    d = os.environ.get("WTSIM_CACHE_DIR")
    return (Path(d) if d else Path.home() / ".cache" / "wtsim") / kind


@lru_cache(maxsize=None)
def source_digest(*paths: str) -> str:
    """SHA-256 (first 16 hex digits) over the package-relative paths and the contents of the
    ``.py`` files under ``paths`` (folders or files of the package, e.g. ``"dynamics/aero"``,
    ``"io/rotor_performance.py"``); no ``paths``: the whole package."""
    roots = [_PACKAGE / p for p in paths] or [_PACKAGE]
    files = sorted({f for r in roots for f in ([r] if r.is_file() else r.rglob("*.py"))})
    h = hashlib.sha256()
    for f in files:
        h.update(f.relative_to(_PACKAGE).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _feed(h, v) -> None:
    """``v`` into the hash ``h``, tagged by type, so that equal values (and only they) give
    equal bytes: no ``repr`` that abbreviates a long array or rounds a float."""
    if v is None:
        h.update(b"N")
    elif isinstance(v, (bool, np.bool_)):
        h.update(b"T" if v else b"F")
    elif isinstance(v, (int, np.integer)):
        h.update(b"i%d;" % int(v))
    elif isinstance(v, (float, np.floating)):
        h.update(b"f" + float(v).hex().encode() + b";")
    elif isinstance(v, str):
        b = v.encode()
        h.update(b"s%d:" % len(b) + b)
    elif isinstance(v, bytes):
        h.update(b"b%d:" % len(v) + v)
    elif isinstance(v, Path):
        _feed(h, v.as_posix())
    elif isinstance(v, np.ndarray):
        if v.dtype.hasobject:
            h.update(b"A" + repr(v.shape).encode())
            for x in v.ravel():
                _feed(h, x)
        else:
            h.update(b"a" + v.dtype.str.encode() + repr(v.shape).encode())
            h.update(np.ascontiguousarray(v).tobytes())
    elif isinstance(v, Mapping):
        h.update(b"d%d:" % len(v))
        for k in sorted(v, key=lambda k: (type(k).__name__, str(k))):
            _feed(h, k)
            _feed(h, v[k])
    elif isinstance(v, (list, tuple)):
        h.update(b"l%d:" % len(v))
        for x in v:
            _feed(h, x)
    elif hasattr(v, "model_dump"):                   # a pydantic model (a process-file section)
        h.update(type(v).__name__.encode())
        _feed(h, v.model_dump())
    elif dataclasses.is_dataclass(v) and not isinstance(v, type):
        h.update(type(v).__name__.encode())
        _feed(h, {f.name: getattr(v, f.name) for f in dataclasses.fields(v)})
    else:
        raise TypeError(f"cannot key derived data on a {type(v).__name__}")


def digest(*parts) -> str:
    """SHA-256 (first 24 hex digits) of ``parts``: numbers, strings, arrays, and lists,
    dictionaries, dataclasses and pydantic models of them, each by its exact value."""
    h = hashlib.sha256()
    for p in parts:
        _feed(h, p)
    return h.hexdigest()[:24]


def save_npz(path: str | os.PathLike, arrays: Mapping[str, np.ndarray], *, compress: bool = True,
             durable: bool = False) -> Path:
    """Write ``arrays`` to ``path`` (``.npz``), whole or not at all: into a temporary file of
    this process first, then renamed into place.  ``compress``: zip-deflated (the caches);
    ``durable``: the file and its folder ``fsync``-ed, so that the renamed file is on disk
    (a checkpoint).  Returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.npz")
    try:
        with open(tmp, "wb") as fh:
            (np.savez_compressed if compress else np.savez)(fh, **arrays)
            if durable:
                fh.flush()
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    if durable:
        fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(fd)
        except OSError:
            pass
        finally:
            os.close(fd)
    return path


def load_npz(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """The arrays of an ``.npz`` file, read into memory (no pickled objects)."""
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def load_cached(path: Path) -> dict[str, np.ndarray] | None:
    """The arrays cached at ``path``, or None when there are none or the file cannot be
    read (a partial or corrupt file is computed again)."""
    if not path.is_file():
        return None
    try:
        return load_npz(path)
    except Exception:  # noqa: BLE001 - any unreadable file is a miss
        return None


def store_cached(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """Cache ``arrays`` at ``path``; a cache folder that cannot be written is skipped (the
    data are computed again next time)."""
    try:
        save_npz(path, arrays)
    except OSError:
        pass
