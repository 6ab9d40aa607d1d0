"""Property-based tests of every file reader: process files and scenario files mutated
(wrong types, out of range, NaN/inf, missing and unknown keys, deep nesting, broken YAML),
``.wnd``, ``.bts``, DISCON.IN, Cp-table and OpenFAST deck files mutated (truncated,
garbage, NaN, huge numbers).  Property: the reader returns a value whose numbers are all
finite, or raises ConfigError naming the file in one line; nothing else escapes."""
from __future__ import annotations

import copy
import dataclasses
import math
import shutil
import struct
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from fuzzing import check_one_line, fuzz, mutated_bytes, mutated_text, yaml_value
from wtsim.errors import ConfigError

REPO = Path(__file__).resolve().parents[2]
PROCESS = REPO / "turbines" / "nrel5mw" / "process.yaml"
SCENARIOS = sorted((REPO / "scenarios").glob("*.yaml"))


def _rosco_case() -> Path:
    from wtsim.model.process import _rosco_root
    return _rosco_root() / "Examples" / "Test_Cases" / "NREL-5MW"


def refused_in_one_line(fn, path: Path):
    """``fn(path)``'s value, or None when it raised a one-line ConfigError naming ``path``."""
    try:
        return fn(path)
    except ConfigError as e:
        check_one_line(str(e))
        assert e.file is not None and Path(e.file).name in str(e), str(e)
        return None


# ---------------------------------------------------------------- structural YAML mutations

def _paths(tree, prefix=()):
    yield prefix
    if isinstance(tree, dict):
        for k, v in tree.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            yield from _paths(v, prefix + (i,))


def _mutate_tree(tree, path, op, value):
    if not path:
        return value if op == "set" else tree
    parent = tree
    for k in path[:-1]:
        parent = parent[k]
    last = path[-1]
    if op == "set":
        parent[last] = value
    elif op == "delete":
        del parent[last]
    elif op == "unknown" and isinstance(parent, dict):
        parent[f"{last}_x"] = value
    elif op == "wrap":                       # a value nested one level deeper than expected
        parent[last] = {"value": parent[last]}
    return tree


@st.composite
def mutated_yaml(draw, original: dict):
    tree = copy.deepcopy(original)
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(tree))
        path = draw(st.sampled_from(paths))
        tree = _mutate_tree(tree, path, draw(st.sampled_from(["set", "set", "delete", "unknown", "wrap"])),
                            draw(yaml_value()))
    return tree


def _dump(tree) -> str:
    try:
        return yaml.dump(tree, Dumper=getattr(yaml, "CSafeDumper", yaml.SafeDumper), sort_keys=False)
    except (RecursionError, yaml.YAMLError):
        return "x: 1\n"


def _finite_tree(obj) -> bool:
    """Every float in a validated model (pydantic) is finite."""
    data = obj.model_dump() if hasattr(obj, "model_dump") else obj
    stack = [data]
    while stack:
        v = stack.pop()
        if isinstance(v, float) and not math.isfinite(v):
            return False
        if isinstance(v, dict):
            stack.extend(v.values())
        elif isinstance(v, (list, tuple)):
            stack.extend(v)
    return True


@fuzz(40)
@given(tree=mutated_yaml(yaml.load(PROCESS.read_text(), Loader=yaml.CSafeLoader)))
def test_mutated_process_file_loads_or_is_one_line(tree, tmp_path_factory):
    from wtsim.model.process import load_process_file
    p = tmp_path_factory.mktemp("proc") / "process.yaml"
    p.write_text(_dump(tree))
    proc = refused_in_one_line(load_process_file, p)
    if proc is not None:
        assert _finite_tree(proc)


@fuzz(25)
@given(text=mutated_text(PROCESS.read_text(), max_ops=2))
def test_process_file_text_mutations(text, tmp_path_factory):
    from wtsim.model.process import load_process_file
    p = tmp_path_factory.mktemp("proct") / "process.yaml"
    p.write_text(text)
    proc = refused_in_one_line(load_process_file, p)
    if proc is not None:
        assert _finite_tree(proc)


@pytest.mark.parametrize("bad, key", [(".nan", "rated_power_w"), (".inf", "rated_gen_speed_rad_s"),
                                      ("-.inf", "cut_in_wind_m_s")])
def test_process_file_non_finite_value_names_its_key(tmp_path, bad, key):
    """A NaN or infinite number anywhere in a process file: one line with its key (before
    the fix: accepted, the simulation then computed with it)."""
    from wtsim.model.process import load_process_file
    tree = yaml.safe_load(PROCESS.read_text())
    tree["operation"][key] = bad
    p = tmp_path / "process.yaml"
    p.write_text(yaml.safe_dump(tree).replace(f"'{bad}'", bad))
    with pytest.raises(ConfigError) as ex:
        load_process_file(p)
    assert str(ex.value) == f"{p}: operation.{key}: expected a finite number; got {yaml.safe_load(bad)!r}"


def test_binary_and_broken_yaml_files_are_one_line(tmp_path):
    """A binary file and a YAML syntax error: one line naming the file and the position
    (before: UnicodeDecodeError traceback; a multi-line PyYAML message)."""
    from wtsim.model.process import load_process_file
    p = tmp_path / "process.yaml"
    p.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    with pytest.raises(ConfigError) as ex:
        load_process_file(p)
    assert str(ex.value) == f"{p}: expected a UTF-8 text file; got byte 0x89 at offset 0"
    p.write_text("name: x\noperation: {rated_power_w: 5\n  bad: [\n")
    with pytest.raises(ConfigError) as ex:
        load_process_file(p)
    msg = check_one_line(str(ex.value))
    assert msg.startswith(f"{p}: expected valid YAML at line ")


@fuzz(40)
@given(data=st.data())
def test_mutated_scenario_file_is_a_run_or_one_line(data, tmp_path_factory):
    from wtsim.model.run import load_run
    src = data.draw(st.sampled_from(SCENARIOS))
    tree = data.draw(mutated_yaml(yaml.safe_load(src.read_text())))
    p = tmp_path_factory.mktemp("scen") / src.name
    p.write_text(_dump(tree))
    run = refused_in_one_line(load_run, p)
    if run is not None:
        assert _finite_tree(run) and run.duration_s > 0


@fuzz(15)
@given(text=mutated_text((REPO / "scenarios" / "pitch_stuck_16ms.yaml").read_text(), max_ops=2))
def test_scenario_text_mutations(text, tmp_path_factory):
    from wtsim.model.run import load_run
    p = tmp_path_factory.mktemp("scent") / "case.yaml"
    p.write_text(text)
    run = refused_in_one_line(load_run, p)
    if run is not None:
        assert _finite_tree(run)


# ---------------------------------------------------------------- .wnd

WND = "! time speed dir vert hshear vshear lvshear gust\n" + "".join(
    f"{t:.1f} {8 + t / 10:.2f} 0 0 0 0.2 0 0\n" for t in (0, 10, 20, 30.5, 60))


@fuzz(60)
@given(text=mutated_text(WND))
def test_mutated_wnd_file(text, tmp_path_factory):
    from wtsim.io.wnd import read_uniform_wind
    p = tmp_path_factory.mktemp("wnd") / "w.wnd"
    p.write_text(text)
    w = refused_in_one_line(read_uniform_wind, p)
    if w is not None:
        for f in dataclasses.fields(w):
            assert np.all(np.isfinite(getattr(w, f.name)))
        assert np.all(np.diff(w.time_s) > 0)


@fuzz(20)
@given(blob=st.binary(max_size=500))
def test_binary_garbage_as_wnd(blob, tmp_path_factory):
    from wtsim.io.wnd import read_uniform_wind
    p = tmp_path_factory.mktemp("wndb") / "w.wnd"
    p.write_bytes(blob)
    refused_in_one_line(read_uniform_wind, p)


# ---------------------------------------------------------------- .bts

def _bts_bytes(ny=4, nz=4, nt=6) -> bytes:
    """A small TurbSim full field, laid out as the TurbSim user's guide describes."""
    u = 10.0 + np.arange(nt * ny * nz * 3).reshape(nt, 3, ny, nz) * 0.01
    lo, hi = u.min(), u.max()
    scl = 65535.0 / (hi - lo)
    off = -32768.0 - scl * lo
    head = struct.pack("<h4l", 7, nz, ny, 0, nt) + struct.pack("<6f", 10.0, 10.0, 0.05, 10.0, 90.0, 75.0)
    head += struct.pack("<6f", scl, off, scl, off, scl, off) + struct.pack("<l", 4) + b"test"
    body = b"".join(np.clip(np.round(u[it] * scl + off), -32768, 32767).astype("<i2")
                    .transpose(0, 1, 2).ravel(order="F").tobytes() for it in range(nt))
    return head + body


def test_small_bts_reads():
    """The generator of the fuzzed files makes a valid one."""
    import tempfile
    from wtsim.external.turbulence.bts import read_bts
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "f.bts"
        p.write_bytes(_bts_bytes())
        ff = read_bts(p)
        assert ff.u.shape == (6, 4, 4) and ff.dt_s == pytest.approx(0.05)
        assert 9.9 < ff.u.min() and ff.u.max() < 10.0 + 0.01 * 6 * 48 + 0.01


@fuzz(60)
@given(blob=mutated_bytes(_bts_bytes()))
def test_mutated_bts_file(blob, tmp_path_factory):
    from wtsim.external.turbulence.bts import read_bts
    p = tmp_path_factory.mktemp("bts") / "f.bts"
    p.write_bytes(blob)
    ff = refused_in_one_line(read_bts, p)
    if ff is not None:
        assert np.all(np.isfinite(ff.u)) and np.all(np.isfinite(ff.y_m)) and np.all(np.isfinite(ff.z_m))
        assert math.isfinite(ff.dt_s) and ff.dt_s > 0 and math.isfinite(ff.hub_height_m)


# ---------------------------------------------------------------- DISCON.IN

DISCON_KEYS = ("VS_RtPwr", "VS_RefSpd", "VS_MinOMSpd", "PC_MaxPit", "PC_MinPit", "VS_MaxTq", "WE_GearboxRatio")


@fuzz(40)
@given(text=mutated_text((_rosco_case() / "DISCON.IN").read_text(errors="replace")))
def test_mutated_discon_in(text, tmp_path_factory):
    from wtsim.model.discon_in import read_discon_in
    p = tmp_path_factory.mktemp("discon") / "DISCON.IN"
    p.write_text(text)
    d = refused_in_one_line(read_discon_in, p)
    if d is not None:
        for key in DISCON_KEYS:
            try:
                assert math.isfinite(d.number(key))
            except ConfigError as e:
                check_one_line(str(e))
                assert key in str(e)


# ---------------------------------------------------------------- Cp table (rotor performance)

def _small_cp_text() -> str:
    """The first rows of the shipped table, written as ROSCO writes it (fast to fuzz)."""
    from wtsim.io.rotor_performance import RotorPerformance, read_rotor_performance, write_rotor_performance
    import tempfile
    full = read_rotor_performance(_rosco_case() / "Cp_Ct_Cq.NREL5MW.txt")
    small = RotorPerformance(full.pitch_rad[:6], full.tsr[:5], full.wind_m_s[:3], full.cp[:5, :6],
                             full.ct[:5, :6], full.cq[:5, :6])
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "cp.txt"
        write_rotor_performance(p, small, "fuzz")
        return p.read_text()


@fuzz(60)
@given(text=mutated_text(_small_cp_text()))
def test_mutated_cp_table(text, tmp_path_factory):
    from wtsim.io.rotor_performance import read_rotor_performance
    p = tmp_path_factory.mktemp("cp") / "Cp_Ct_Cq.txt"
    p.write_text(text)
    perf = refused_in_one_line(read_rotor_performance, p)
    if perf is not None:
        for a in (perf.pitch_rad, perf.tsr, perf.wind_m_s, perf.cp, perf.ct, perf.cq):
            assert np.all(np.isfinite(a))
        assert perf.cp.shape == (perf.tsr.size, perf.pitch_rad.size)


# ---------------------------------------------------------------- OpenFAST deck

DECK_FILES = ("NREL-5MW.fst", "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat", "NRELOffshrBsline5MW_Onshore_ServoDyn.dat",
              "NRELOffshrBsline5MW_Tower_Onshore.dat", "NRELOffshrBsline5MW_Blade.dat")


@pytest.fixture(scope="module")
def deck_copy(tmp_path_factory):
    d = tmp_path_factory.mktemp("deck") / "NREL-5MW"
    shutil.copytree(_rosco_case(), d)
    return d


@fuzz(20)
@given(data=st.data())
def test_mutated_openfast_deck(deck_copy, data):
    from wtsim.model.deck import read_deck
    name = data.draw(st.sampled_from([n for n in DECK_FILES if (deck_copy / n).is_file()]))
    f = deck_copy / name
    original = f.read_text(errors="replace")
    f.write_text(data.draw(mutated_text(original, max_ops=2)))
    try:
        deck = refused_in_one_line(read_deck, deck_copy / "NREL-5MW.fst")
    finally:
        f.write_text(original)
    if deck is not None:
        for fld in dataclasses.fields(deck):
            v = getattr(deck, fld.name)
            if isinstance(v, float):
                assert math.isfinite(v) and abs(v) <= 1e14, (fld.name, v)
        assert deck.blade_mass_kg > 0 and deck.hub_mass_kg >= 0 and deck.tower_height_m >= 0
        assert 1 <= deck.n_blades <= 3 and deck.tip_radius_m > deck.hub_radius_m >= 0


@pytest.mark.parametrize("key, value", [("HubMass", "-1"), ("TowerHt", "1e308"), ("HubIner", "-5"),
                                        ("NumBl", "7")])
def test_deck_value_out_of_physical_range_is_one_line(deck_copy, key, value):
    """Before: a negative hub mass or a 1e308 m tower was read as given."""
    import re
    from wtsim.model.deck import read_deck
    f = deck_copy / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
    original = f.read_text()
    f.write_text(re.sub(rf"^\s*\S+(\s+{key}\b)", rf"{value}\1", original, count=1, flags=re.M))
    try:
        with pytest.raises(ConfigError) as ex:
            read_deck(deck_copy / "NREL-5MW.fst")
    finally:
        f.write_text(original)
    assert str(ex.value).startswith(f"{f}: {key}: expected a number in ") and str(ex.value).endswith(
        f"; got {float(value)!r}") or str(ex.value).endswith(f"; got {int(value)!r}"), str(ex.value)


@pytest.mark.parametrize("offset, raw, message", [
    (42, b"\x00\x00\xc0\x7f", "scale: expected finite scales"),          # NaN scale of u: NaN wind
    (34, b"\x00\x00\x80\x7f", "HubHeight: expected a finite number; got inf"),
    (14, b"\xff\xff\xff\x7f", "expected 206158430186 bytes for 2147483647 steps"),   # 768 GiB asked
    (6, b"\xfc\xff\xff\xff", "NumGrid_Y: expected a count >= 2; got -4")])
def test_broken_bts_header_is_one_line(tmp_path, offset, raw, message):
    """Before: a NaN scale gave a field of NaN, an infinite hub height was accepted, a huge
    step count made the reader allocate hundreds of GiB."""
    from wtsim.external.turbulence.bts import read_bts
    b = bytearray(_bts_bytes())
    b[offset:offset + 4] = raw
    p = tmp_path / "f.bts"
    p.write_bytes(bytes(b))
    with pytest.raises(ConfigError) as ex:
        read_bts(p)
    assert str(ex.value).startswith(f"{p}: {message}"), str(ex.value)


def test_truncated_outlist_is_one_line(deck_copy):
    """Before: a ServoDyn file cut before its OutList's END line made openfast_io's reader loop
    for ever (found by test_mutated_openfast_deck)."""
    from wtsim.model.deck import read_deck
    f = deck_copy / "NRELOffshrBsline5MW_Onshore_ServoDyn.dat"
    original = f.read_text()
    f.write_text(original[: original.index("END of input file")])
    try:
        with pytest.raises(ConfigError) as ex:
            read_deck(deck_copy / "NREL-5MW.fst")
    finally:
        f.write_text(original)
    assert str(ex.value).startswith(f"{f}: OutList: expected the output list to end with a line starting with END")
