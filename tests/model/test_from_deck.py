"""``wtsim init DECK.fst`` and ``--turbine DECK.fst``: the process file derived from an OpenFAST
deck and its DISCON.IN, the same in memory and written; its values traced to their sources."""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from wtsim.cli import app
from wtsim.model.from_deck import fit_gain_schedule, process_text
from wtsim.model.process import _rosco_root
from wtsim.model.turbine import load_turbine

CASES = _rosco_root() / "Examples" / "Test_Cases"
FST28 = CASES / "NREL_2p8_127" / "NREL-2p8-127.fst"
FST15 = CASES / "IEA-15-240-RWT" / "IEA-15-240-RWT-Monopile" / "IEA-15-240-RWT-Monopile.fst"


def test_gain_schedule_fit_recovers_the_baseline_law():
    th = np.linspace(0.05, 0.4, 30)
    k0, thk = 0.0188, 0.11
    got = fit_gain_schedule(th, -k0 / (1 + th / thk))           # ROSCO's sign convention
    assert got == pytest.approx((k0, thk), rel=1e-9)


def test_nrel2p8_operation_from_its_discon_in():
    tb = load_turbine(FST28)
    op = tb.process.operation
    assert op.rated_power_w == 2.8e6                               # VS_RtPwr
    assert op.rated_gen_speed_rad_s * 30 / math.pi / 97 == pytest.approx(12.1, rel=1e-3)   # PC_RefSpd
    assert tb.process.generator.max_torque_n_m == pytest.approx(26673.4)                    # VS_MaxTq
    assert tb.process.pitch_actuator.max_rate_deg_s == pytest.approx(10.0, abs=0.01)        # PC_MaxRat
    assert tb.process.aero.layout == "aerodyn_nodes"
    # no HSS brake in the deck (HSSBrDT 99999 s): sized from the rated torque
    assert 0 < tb.process.shaft_brake.deploy_time_s <= 60
    assert tb.process.rosco.param_file.endswith("NREL-2p8-127_DISCON.IN")
    bp = tb.process.baseline_controller
    assert bp.pc_ref_speed_rad_s == op.rated_gen_speed_rad_s and bp.vs_max_torque_n_m == 26673.4
    assert 0 < bp.pc_kk_rad < 0.3 and 0 < bp.pc_kp_s < 0.1


def test_every_value_says_where_it_came_from(tmp_path):
    text, _ = process_text(FST28, out_dir=tmp_path)
    for line in text.splitlines():
        s = line.strip()
        if not s or s.startswith("#") or s.endswith(":") or s.startswith("- "):
            continue
        assert "#" in s, f"a value without its source: {line!r}"
    raw = yaml.safe_load(text)
    assert raw["operation"]["rated_power_w"] == 2.8e6


def test_init_then_turbine_folder_is_the_deck_in_memory(tmp_path):
    out = tmp_path / "nrel2p8"
    r = CliRunner().invoke(app, ["init", str(FST28), "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert (out / "process.yaml").is_file() and "wrote" in r.output
    written = load_turbine(out)
    memory = load_turbine(FST28)
    assert written.process == memory.process
    assert written.deck == memory.deck
    np.testing.assert_array_equal(written.performance.cp, memory.performance.cp)
    again = CliRunner().invoke(app, ["init", str(FST28), "--out", str(out)])
    assert again.exit_code == 2 and "--force" in again.output


def test_direct_drive_monopile_derivation():
    tb = load_turbine(FST15)
    assert tb.deck.direct_drive and tb.process.kind == "monopile"
    assert tb.process.operation.rated_power_w == 15e6
    sub = tb.process.substructure
    assert sub.water_depth_m == 30.0 and sub.tower_base_elevation_m == 15.0
    assert sub.pile_diameter_m == pytest.approx(10.0)
    assert 0.041 < sub.pile_wall_thickness_m < 0.056                # SubDyn XsecT, 55 -> 41 mm
    assert tb.process.electrical is None                            # no DFIG on a direct drive


def test_missing_performance_table_is_computed_by_the_bem(tmp_path):
    import shutil
    deck = tmp_path / "deck"
    shutil.copytree(FST28.parent, deck, ignore=shutil.ignore_patterns("*.xlsx", "*Cp_Ct_Cq*"))
    out = tmp_path / "t"
    r = CliRunner().invoke(app, ["init", str(deck / FST28.name), "--out", str(out)])
    assert r.exit_code == 0, r.output
    tb = load_turbine(out)
    assert tb.process.rotor_performance == "Cp_Ct_Cq.txt" and (out / "Cp_Ct_Cq.txt").is_file()
    cp, lam, pitch = tb.performance.max_cp()
    ref = load_turbine(FST28).performance.max_cp()        # ROSCO's table of the same rotor
    assert cp == pytest.approx(ref[0], abs=0.02) and lam == pytest.approx(ref[1], abs=0.5)
    from wtsim.control.discon_library import prepare_rosco_param_file
    p = prepare_rosco_param_file(tb.path(tb.process.rosco.param_file, "x"), tmp_path / "run",
                                 perf_file=out / "Cp_Ct_Cq.txt")
    assert str((out / "Cp_Ct_Cq.txt").resolve()) in p.read_text()


def test_init_folder_and_deck_give_the_same_outputs(tmp_path):
    from conftest import make_run
    from wtsim.session import simulate
    out = tmp_path / "t"
    assert CliRunner().invoke(app, ["init", str(FST28), "--out", str(out)]).exit_code == 0
    rows = []
    for name, turbine in (("folder", out), ("deck", FST28)):
        res = simulate(make_run(turbine=str(turbine), controller="rosco", wind="step:8,12@2", tmax=4.0, plot=False),
                       tmp_path / name)
        assert res.status == "completed"
        lines = (tmp_path / name / "wtsim.out").read_text().splitlines()
        rows.append(lines[2:])          # line 2 names the run (its digest differs by the turbine's name)
    assert rows[0] == rows[1] and len(rows[0]) > 400
