"""Derived data cached on disk (wtsim/derived_cache.py): keyed by the exact values they come
from and by the source of the code that computes them.  The BEM surface of the initial
operating point (model/plant.py, dynamics/aero/cp_table.py) is computed for a changed deck
value, a changed process-file value and a changed code digest, and read back otherwise."""
from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from wtsim import derived_cache
from wtsim.dynamics.aero import cp_table
from wtsim.model import plant
from wtsim.model.turbine import with_process


def test_digest_tells_apart_exactly_the_values_that_differ():
    a = np.linspace(0.0, 1.0, 5000)               # far beyond what numpy's repr prints whole
    b = a.copy()
    b[2500] = np.nextafter(b[2500], 2.0)
    assert derived_cache.digest(a) != derived_cache.digest(b)
    assert derived_cache.digest({"x": 1.0, "y": [a, None]}) == derived_cache.digest({"y": [a.copy(), None], "x": 1.0})
    assert len({derived_cache.digest(v) for v in (1, 1.0, "1", True, None, (1,))}) == 6
    assert derived_cache.digest(0.1 + 0.2) != derived_cache.digest(0.3)
    with pytest.raises(TypeError, match="cannot key"):
        derived_cache.digest(object())


def test_npz_is_written_whole_and_an_unreadable_file_is_a_miss(tmp_path):
    arrays = {"cp": np.arange(6.0).reshape(2, 3), "names": np.array(["a", "b"])}
    path = derived_cache.save_npz(tmp_path / "sub" / "x.npz", arrays)
    back = derived_cache.load_cached(path)
    assert set(back) == {"cp", "names"} and np.array_equal(back["cp"], arrays["cp"])
    assert [p.name for p in path.parent.iterdir()] == ["x.npz"]            # no temporary file left
    assert derived_cache.load_cached(tmp_path / "missing.npz") is None
    (tmp_path / "bad.npz").write_bytes(b"PK\x03\x04 not a zip file")
    assert derived_cache.load_cached(tmp_path / "bad.npz") is None


def test_source_digest_covers_the_named_folders_and_files():
    aero = derived_cache.source_digest("dynamics/aero")
    assert aero != derived_cache.source_digest("dynamics/aero", "numerics")
    assert aero != derived_cache.source_digest("dynamics/aero", "io/rotor_performance.py")
    assert derived_cache.source_digest() == derived_cache.source_digest(".")


@pytest.fixture
def surfaces(monkeypatch, tmp_path):
    """The plant's BEM surface on a small grid, cached under ``tmp_path``; returns the list
    of turbines it was computed for (one entry per computation)."""
    monkeypatch.setenv("WTSIM_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(plant, "BEM_TABLE_TSR", np.array([6.0, 7.0, 8.0]))
    monkeypatch.setattr(plant, "BEM_TABLE_PITCH_RAD", np.radians([0.0, 2.0]))
    computed = []
    compute = cp_table.compute_cp_table

    def counted(turbine, *args, **kw):
        computed.append(turbine)
        return compute(turbine, *args, **kw)

    monkeypatch.setattr(cp_table, "compute_cp_table", counted)
    return computed


def _files(tmp_path) -> int:
    return len(list((tmp_path / "aero").glob("cp-*.npz")))


def test_bem_surface_is_computed_once_and_then_read_from_disk(nrel5mw, surfaces, tmp_path):
    first = plant._with_bem_table(nrel5mw).performance
    again = plant._with_bem_table(nrel5mw).performance
    assert len(surfaces) == 1 and _files(tmp_path) == 1
    assert first.cp.shape == (3, 2) and 0.4 < first.cp.max() < 0.5
    for name in ("pitch_rad", "tsr", "wind_m_s", "cp", "ct", "cq"):
        assert np.array_equal(getattr(again, name), getattr(first, name))
        assert not getattr(again, name).flags.writeable


def test_a_changed_deck_or_process_file_value_recomputes(nrel5mw, surfaces, tmp_path):
    base = plant._with_bem_table(nrel5mw).performance
    # a deck value as parsed: one chord of the AeroDyn blade file
    raw = copy.deepcopy(nrel5mw.deck.raw)
    blade = raw["AeroDynBlade"][0] if isinstance(raw["AeroDynBlade"], list) else raw["AeroDynBlade"]
    blade["BlChord"][8] = 1.05 * float(blade["BlChord"][8])
    chord = dataclasses.replace(nrel5mw, deck=dataclasses.replace(nrel5mw.deck, raw=raw))
    assert not np.array_equal(plant._with_bem_table(chord).performance.cp, base.cp)
    # a quantity read from the deck
    rho = dataclasses.replace(nrel5mw, deck=dataclasses.replace(nrel5mw.deck, air_density_kg_m3=1.2))
    plant._with_bem_table(rho)
    # a value of the process file's aero section
    plant._with_bem_table(with_process(nrel5mw, "aero", dynamic_inflow=not nrel5mw.process.aero.dynamic_inflow))
    assert len(surfaces) == 4 and _files(tmp_path) == 4
    plant._with_bem_table(nrel5mw)                 # the unchanged turbine: read back
    plant._with_bem_table(chord)
    assert len(surfaces) == 4


def test_a_changed_code_digest_recomputes(nrel5mw, surfaces, tmp_path, monkeypatch):
    plant._with_bem_table(nrel5mw)
    monkeypatch.setattr(derived_cache, "source_digest", lambda *paths: "0" * 16)
    plant._with_bem_table(nrel5mw)
    assert len(surfaces) == 2 and _files(tmp_path) == 2
