"""Compiled code is cached by the source of every package kernels can come from
(wtsim/jit_cache.py): numba keys a kernel's cache by its own file only, so a kernel that
inlined a changed function of another module would keep stale machine code.  The packages
left out must hold no kernel, and no kernel package may import from them."""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import wtsim
from wtsim import jit_cache
from wtsim.sim import scheduler


ROOT = Path(wtsim.__file__).resolve().parent


def _free(f: Path) -> bool:
    return f.relative_to(ROOT).parts[0] in jit_cache.KERNEL_FREE


def test_source_digest_covers_every_kernel_source_file():
    h = hashlib.sha256()
    files = sorted(f for f in ROOT.rglob("*.py") if not _free(f))
    for f in files:
        h.update(f.relative_to(ROOT).as_posix().encode())
        h.update(f.read_bytes())
    assert len(files) > 50 and any(f.name == "hydraulics.py" for f in files)
    assert not any(f.name == "cli.py" or f.name == "deck.py" for f in files)
    assert jit_cache.source_digest() == h.hexdigest()[:16]


def test_the_packages_left_out_of_the_digest_hold_no_kernel_and_kernels_do_not_import_them():
    free = [f for f in ROOT.rglob("*.py") if _free(f)]
    assert any(f.name == "cli.py" for f in free) and any(f.name == "deck.py" for f in free)
    assert [f.name for f in free if "njit" in f.read_text() or "@intrinsic" in f.read_text()] == []
    importing = []
    for f in ROOT.rglob("*.py"):
        text = f.read_text()
        if _free(f) or "njit" not in text:
            continue
        for m in (p.removesuffix(".py") for p in jit_cache.KERNEL_FREE):
            # io is allowed: the wind reads its file there, in Python, before any kernel runs
            if m != "io" and (f"from wtsim.{m}" in text or f"import wtsim.{m}" in text):
                importing.append((f.relative_to(ROOT).as_posix(), m))
    assert importing == []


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
