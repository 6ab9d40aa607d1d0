"""Compiled code is cached by the package's whole source (wtsim/jit_cache.py): numba keys a
kernel's cache by its own file only, so a kernel that inlined a changed function of another
module would keep stale machine code."""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import wtsim
from wtsim import jit_cache
from wtsim.sim import scheduler


def test_source_digest_covers_every_source_file():
    root = Path(wtsim.__file__).resolve().parent
    h = hashlib.sha256()
    files = sorted(root.rglob("*.py"))
    for f in files:
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    assert len(files) > 50 and any(f.name == "hydraulics.py" for f in files)
    assert jit_cache.source_digest() == h.hexdigest()[:16]


def test_numba_cache_and_generated_steps_are_keyed_by_the_digest(monkeypatch):
    from numba.core import config

    assert config.CACHE_DIR == os.environ["NUMBA_CACHE_DIR"]         # set at package import
    assert jit_cache.source_digest() in config.CACHE_DIR or "NUMBA_CACHE_DIR" in os.environ
    # a changed source (here: its digest) gives the generated step modules another key
    from wtsim.devices.brake import hss_brake_update
    k0 = scheduler._kernel_fingerprint([hss_brake_update])
    monkeypatch.setattr(scheduler, "source_digest", lambda: "0" * 16)
    assert scheduler._kernel_fingerprint([hss_brake_update]) != k0
    # a user-set NUMBA_CACHE_DIR is left alone
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/nowhere/else")
    jit_cache.configure_numba_cache()
    assert os.environ["NUMBA_CACHE_DIR"] == "/nowhere/else"
