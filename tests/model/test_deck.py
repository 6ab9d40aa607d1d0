"""OpenFAST decks other than the NREL 5-MW: what the keywords mean, the DOF switches, and one
line naming the file and the key for each bad deck (``wtsim run --turbine DECK.fst``)."""
from __future__ import annotations

import math
import re
import shutil

import pytest
from typer.testing import CliRunner

from wtsim.cli import app
from wtsim.errors import ConfigError
from wtsim.model.deck import read_deck
from wtsim.model.discon_in import read_discon_in
from wtsim.model.process import _rosco_root

CASES = _rosco_root() / "Examples" / "Test_Cases"
D28 = CASES / "NREL_2p8_127"
FST28 = D28 / "NREL-2p8-127.fst"
FST15 = CASES / "IEA-15-240-RWT" / "IEA-15-240-RWT-Monopile" / "IEA-15-240-RWT-Monopile.fst"


def test_nrel_2p8_deck_reads_with_openfast_meanings():
    d = read_deck(FST28)
    assert d.air_density_kg_m3 == 1.225                 # AeroDyn AirDens "default" -> the .fst's
    assert d.raw["AeroDyn"]["KinVisc"] == pytest.approx(1.464e-5, rel=1e-3)
    assert d.gearbox_ratio == 97.0 and d.gearbox_efficiency == pytest.approx(0.955)
    assert d.gen_efficiency == pytest.approx(0.93948, abs=1e-5)
    assert d.tip_radius_m == pytest.approx(63.4568, abs=1e-4) and d.n_blades == 3
    # the deck's DOFs: flexible blades and the generator; tower, drive train and yaw rigid
    on = {k for k, v in d.dofs if v}
    assert on == {"FlapDOF1", "FlapDOF2", "EdgeDOF", "GenDOF"}
    assert d.individual_pitch                            # ServoDyn Ptch_Cntrl 1 (ROSCO's IPC)
    assert d.discon_in == (D28 / "NREL-2p8-127_DISCON.IN").resolve()
    assert d.kind == "onshore" and not d.direct_drive


def test_iea15_monopile_deck_reads_direct_drive():
    d = read_deck(FST15)
    assert d.direct_drive and d.kind == "monopile"
    assert d.tip_radius_m == pytest.approx(120.97) and d.tower_base_height_m == 15.0
    assert d.water_depth_m == 30.0


def test_discon_in_values():
    d = read_discon_in(D28 / "NREL-2p8-127_DISCON.IN")
    assert d.number("VS_RtPwr") == 2.8e6
    assert d.number("PC_RefSpd") == pytest.approx(12.1 * 97 * math.pi / 30, rel=1e-4)
    assert len(d.numbers("PC_GS_angles")) == 30
    assert d.path_value("PerfFileName") == (D28 / "NREL-2p8-127_Cp_Ct_Cq.txt").resolve()


def _copy_deck(tmp_path):
    dst = tmp_path / "deck"
    shutil.copytree(D28, dst, ignore=shutil.ignore_patterns("*.xlsx"))
    return dst


def _edit(path, pattern, repl):
    text = path.read_text()
    new, n = re.subn(pattern, repl, text, count=1, flags=re.M)
    assert n == 1, pattern
    path.write_text(new)


def _nan_in_polar(path):
    """The lift coefficient of the polar's first data line made NaN."""
    lines = path.read_text().splitlines(keepends=True)
    i = next(k for k, line in enumerate(lines) if "NumAlf" in line) + 3
    w = lines[i].split()
    lines[i] = "  ".join([w[0], "NaN", *w[2:]]) + "\n"
    path.write_text("".join(lines))


def _bad(tmp_path, edit):
    d = _copy_deck(tmp_path)
    edit(d)
    return d / "NREL-2p8-127.fst"


BAD_DECKS = {
    "misspelled ElastoDyn file": (
        lambda d: _edit(d / "NREL-2p8-127.fst", r'^"NREL-2p8-127_ElastoDyn.dat"', '"NREL-2p8-127_ElastoDin.dat"'),
        "NREL-2p8-127.fst: ElastoDyn: expected an existing ElastoDyn input file"),
    "missing blade file": (
        lambda d: (d / "NREL-2p8-127_ElastoDyn_blade.dat").unlink(),
        "NREL-2p8-127_ElastoDyn_blade.dat"),
    "BeamDyn blades": (
        lambda d: _edit(d / "NREL-2p8-127.fst", r"^\s*1\s+CompElast", "2   CompElast"),
        "NREL-2p8-127.fst: CompElast: expected 1 (ElastoDyn; BeamDyn blades"),
    "AeroDisk": (
        lambda d: _edit(d / "NREL-2p8-127.fst", r"^\s*2\s+CompAero", "1   CompAero"),
        "NREL-2p8-127.fst: CompAero: expected 2 (AeroDyn 15"),
    "no DISCON controller": (
        lambda d: _edit(d / "NREL-2p8-127_ServoDyn.dat", r"^\s*5\s+PCMode", "0   PCMode"),
        "NREL-2p8-127_ServoDyn.dat: PCMode: expected PCMode = 5"),
    "DISCON.IN not there": (
        lambda d: (d / "NREL-2p8-127_DISCON.IN").unlink(),
        "NREL-2p8-127_ServoDyn.dat: DLL_InFile: expected the controller's parameter file"),
    "NaN in an airfoil table": (
        lambda d: _nan_in_polar(d / "Airfoils" / "NREL-2p8-127_AeroDyn15_Polar_10.dat"),
        "NREL-2p8-127_AeroDyn15_Polar_10.dat: Cl: expected finite numbers in the polar table"),
    "TipRad not a number": (
        lambda d: _edit(d / "NREL-2p8-127_ElastoDyn.dat", r"^\S+(\s+TipRad)", r"abc\1"),
        "NREL-2p8-127_ElastoDyn.dat"),
}


@pytest.mark.parametrize("case", list(BAD_DECKS))
def test_bad_deck_is_one_line_naming_file_and_key(case, tmp_path):
    edit, names = BAD_DECKS[case]
    fst = _bad(tmp_path, edit)
    with pytest.raises(ConfigError) as e:
        read_deck(fst)
    assert names in str(e.value)
    r = CliRunner().invoke(app, ["run", "--turbine", str(fst), "--tmax", "1", "--out", str(tmp_path / "o")])
    out = r.output.strip()
    assert r.exit_code == 2, out
    assert len(out.splitlines()) == 1 and out.startswith("error: ") and names in out, out
    assert "Traceback" not in out


def test_missing_deck_is_one_line(tmp_path):
    r = CliRunner().invoke(app, ["run", "--turbine", str(tmp_path / "nope.fst"), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and r.output.strip().startswith("error: --turbine: expected an OpenFAST deck")
