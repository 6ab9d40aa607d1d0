"""The complete aeroelastic model in closed loop with ROSCO: the scheduled linear structure
(flexible blades, tower, drive train; report 4.1) coupled with the BEM (report 4.2) through
the element loads one way and the element speeds, setting angles and elastic cone angles the
other.

References: ../shared/reference/openfast_nrel5mw_rosco_steady.csv (OpenFAST v5.0.0 +
ROSCO 2.10.6, ElastoDyn 2 flap + 1 edge per blade, tower 2 FA + 2 SS; means of the
last 30 s of 150 s) and openfast_nrel5mw_rosco_step_10-16.csv (step wind
10 -> 12 -> 14 -> 16 m/s).  The tolerances are the structure issue's: rotor speed 1 %,
power 2 %, pitch 0.5 deg, RotThrust 3 %, TTDspFA / OoPDefl1 / TwrBsMyt / RootMyc1 10 %.
Like for like with the reference: the blade torsion is locked as in the deck's ElastoDyn
(``blade_torsion: elastodyn``, the default) and the BEM evaluates the deck's AeroDyn blade
nodes (``aero: layout: aerodyn_nodes``; the default layout, one aero element per structural
element, converts 2 % more power: at 8 m/s +3.1 % instead of +1.3 %).

The flexible blade reaches the BEM as element speeds, setting angles and elastic cone
angles (the bending slope tilts each element's normal flow, as AeroDyn orients its BEM by
the deflected blade): the 4.4-5.7 m tip deflection around rated costs 0.4-0.7 % of the
power.  The deck's last AeroDyn node lies on the tip radius, where the Prandtl factor
vanishes; AeroDyn gives it the fixed inductions a = 1, a' = 0 (``BEMT.f90``,
``FixedInductions``; :func:`wtsim.dynamics.aero.bem.fixed_induction`), so it sees
alpha = -(twist + pitch): at 20 m/s -17 deg and -5.9 kN/m on the outermost 0.7 m.  Before
wtsim did the same, OoPDefl1 was 0.16-0.21 m above OpenFAST's at every wind speed (+18 % at
20 m/s, +29 % at 24 m/s) and IPDefl1 17 % below; now 20 m/s is within 1 %.

What is left in region 2 grows with the wind speed: at the same TSR the rigid BEM's C_P
rises from 0.452 at 6 m/s to 0.456 at 10 m/s, through the Prandtl-Glauert factor of the
unsteady airfoil model's cap on the DU sections' normal force (C_nalpha/beta (alpha -
alpha0), AeroDyn's ``Get_f_from_Lookup`` clips f at 1 the same way), while OpenFAST's falls
from 0.451 to 0.445.

Kept in view:

* the tower's own aerodynamic drag (AeroDyn ``TwrAero``, on in the reference) is in the
  plant (:mod:`wtsim.dynamics.aero.tower_drag`); without it TwrBsMyt fell short by 7 % at
  16 m/s and 12.5 % at 20 m/s.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_run, reference_file, steady_reference
from wtsim.session import simulate

WINDS = (8.0, 11.4, 16.0, 20.0)
# channel: (kind, tolerance) -- rel: relative, abs: absolute in the channel's unit
CHECKS = {"RotSpeed": ("rel", 0.01), "GenPwr": ("rel", 0.02), "BldPitch1": ("abs", 0.5),
          "RotThrust": ("rel", 0.03), "TTDspFA": ("rel", 0.10), "OoPDefl1": ("rel", 0.10),
          "TwrBsMyt": ("rel", 0.10), "RootMyc1": ("rel", 0.10)}
# (wind, channel): reason -- known gaps, kept as strict expected failures (none at present)
KNOWN: dict[tuple[float, str], str] = {}


@pytest.fixture(scope="module")
def flexible_runs(nrel5mw_aerodyn_nodes, tmp_path_factory):
    out = {}
    for w in WINDS:
        res = simulate(make_run(controller="rosco", wind=str(w), tmax=150.0, structure="linear"), tmp_path_factory.mktemp(f"flex{w:g}"), turbine=nrel5mw_aerodyn_nodes)
        assert res.status == "completed", res.summary["error"]
        m = res.channel("Time") >= 120.0          # the reference's window: last 30 s
        out[w] = {c: float(res.channel(c)[m].mean()) for c in CHECKS} | {"_res": res}
    return out


def _cases():
    for w in WINDS:
        for c in CHECKS:
            marks = [pytest.mark.xfail(strict=True, reason=KNOWN[(w, c)])] if (w, c) in KNOWN else []
            yield pytest.param(w, c, marks=marks, id=f"{w:g}-{c}")


@pytest.mark.slow
@pytest.mark.parametrize("wind, channel", list(_cases()))
def test_flexible_steady_state_vs_openfast(flexible_runs, wind, channel):
    ref = steady_reference()[wind][channel]
    got = flexible_runs[wind][channel]
    kind, tol = CHECKS[channel]
    if kind == "rel":
        assert got == pytest.approx(ref, rel=tol), (wind, channel, got, ref)
    else:
        assert got == pytest.approx(ref, abs=tol), (wind, channel, got, ref)


@pytest.mark.slow
def test_flexible_plant_has_the_structural_channels(flexible_runs):
    """The flexible plant records ElastoDyn's structural channels, with ElastoDyn's signs:
    downwind tower-top and tip deflection, positive tower-base and root moments at 16 m/s,
    a blade-1 root moment that varies once per revolution with the rotor weight."""
    res = flexible_runs[16.0]["_res"]
    for c in ("TTDspFA", "TTDspSS", "YawBrTAxp", "OoPDefl1", "IPDefl1", "RootMyc1", "RootMxc1",
              "TwrBsMyt", "TwrBsMxt", "SDSWrkPt"):
        assert c in res.names, c
    m = res.channel("Time") >= 100.0
    assert res.channel("TTDspFA")[m].mean() > 0.1 and res.channel("OoPDefl1")[m].mean() > 1.0
    # in-plane root moment: gravity of the blade, +-M g r_cg once per revolution (OpenFAST's
    # std at 16 m/s is 2493 kN m)
    assert res.channel("RootMxc1")[m].std() == pytest.approx(2493.0, rel=0.15)
    # the three blades' out-of-plane deflections have the same mean
    assert np.ptp([res.channel(f"OoPDefl{b}")[m].mean() for b in (1, 2, 3)]) < 0.01


@pytest.mark.slow
def test_flexible_step_response_vs_openfast(nrel5mw_aerodyn_nodes, tmp_path):
    """Wind steps 10 -> 12 -> 14 -> 16 m/s: means of RotSpeed / GenPwr over the last 10 s of
    each step within 2 % / 3 %, peak rotor speed and peak thrust within 5 %.  (At the 10 m/s
    level, region 2, the power is +2.8 %, see the module docstring.)"""
    ref = np.genfromtxt(reference_file("openfast_nrel5mw_rosco_step_10-16.csv"), delimiter=",", names=True)
    res = simulate(make_run(controller="rosco", wind=str(reference_file("step_10-12-14-16_50s.wnd")), tmax=200.0, structure="linear"), tmp_path, turbine=nrel5mw_aerodyn_nodes)
    assert res.status == "completed", res.summary["error"]
    t, tr = res.channel("Time"), ref["Time_s"]

    def mean(y, tt, a):
        return y[(tt >= a) & (tt < a + 10)].mean()

    for a in (40, 90, 140, 190):
        sp, spr = mean(res.channel("RotSpeed"), t, a), mean(ref["RotSpeed_rpm"], tr, a)
        pw, pwr = mean(res.channel("GenPwr"), t, a), mean(ref["GenPwr_kW"], tr, a)
        assert sp == pytest.approx(spr, rel=0.02), (a, sp, spr)
        assert pw == pytest.approx(pwr, rel=0.03), (a, pw, pwr)
    after = t > 50
    assert res.channel("RotSpeed")[after].max() == pytest.approx(ref["RotSpeed_rpm"][tr > 50].max(), rel=0.05)
    assert res.channel("RotThrust")[after].max() == pytest.approx(ref["RotThrust_kN"][tr > 50].max(), rel=0.05)


@pytest.mark.slow
def test_working_point_switches_cause_no_jumps(nrel5mw, tmp_path):
    """Slow wind ramp 4 -> 24 m/s over 600 s through every working-point pair of the chain:
    at each change of the pair (eq. 4.24 re-initialisation) the one-step change of every
    output stays below 3 x its normal one-step change (95th percentile of |dy| within
    +-1 s around the switch).  The first second (start-up transient) is excluded."""
    res = simulate(make_run(controller="rosco", wind="ramp:4,24@20,620", tmax=640.0, structure="linear", dt_out=None), tmp_path, turbine=nrel5mw)
    assert res.status == "completed", res.summary["error"]
    t, wp = res.channel("Time"), res.channel("SDSWrkPt")
    switches = np.nonzero(np.diff(np.floor(wp)) != 0)[0] + 1
    switches = switches[t[switches] > 1.0]
    assert np.floor(wp).min() <= 6 and np.floor(wp).max() >= 15      # partial and full load traversed
    assert len(switches) >= 10
    for c in ("RotSpeed", "GenPwr", "BldPitch1", "RotThrust", "TTDspFA", "OoPDefl1", "RootMyc1",
              "TwrBsMyt", "YawBrTAxp", "LSShftTq"):
        d = np.abs(np.diff(res.channel(c)))
        for k in switches:
            win = np.r_[d[max(0, k - 100):k - 2], d[k + 1:k + 100]]
            assert d[k - 1] <= 3.0 * np.percentile(win, 95) + 1e-9, (c, t[k], d[k - 1], np.percentile(win, 95))


@pytest.mark.slow
@pytest.mark.parametrize("event", ["emergency_stop", "grid_loss"])
def test_flexible_stop_from_full_load_stays_physical(nrel5mw, tmp_path, event):
    """An emergency stop at 16 m/s and a grid loss at 14 m/s with the flexible structure:
    the blades feather at 8 deg/s from full load to a parked rotor.  The trajectory leaves
    the working-point chain (high pitch at falling rotor speed); with the report's pair
    selection (eqs. 4.25-4.27, the default) the start-up models take over by pitch once the
    speed is below the partial-load range.  The chain coordinate that followed the rotor
    speed at high pitch had the speed and the model pair drive each other unstable (rotor
    speed 39 rpm, tip deflection 50 m, tower-base moment 1.2 GN m, 33x its mean).  Bounds: no
    overspeed beyond 10 %; the tip deflection at most 2.5x, the tower-base moment and the
    tower-top deflection at most 4x their full-load means (the thrust reverses within a
    tower period: 2.5-2.7x here); the rotor at rest and feathered at the end."""
    from wtsim.model.scenario import Command, Fault

    wind, kw = ("16", dict(commands=(Command(at_s=30.0, command="emergency_stop"),))) if event == "emergency_stop" \
        else ("14", dict(faults=(Fault(kind="grid_loss", at_s=30.0),)))
    res = simulate(make_run(controller="rosco", wind=wind, tmax=90.0, structure="linear", **kw), tmp_path, turbine=nrel5mw)
    assert res.status == "completed", res.summary["error"]
    t = res.channel("Time")
    before = (t > 20.0) & (t < 30.0)
    after = t >= 30.0
    rpm = res.channel("RotSpeed")
    assert rpm[after].max() < 1.10 * 12.1
    for c, k in (("OoPDefl1", 2.5), ("TwrBsMyt", 4.0), ("TTDspFA", 4.0)):
        full = abs(res.channel(c)[before].mean())
        assert np.abs(res.channel(c)[after]).max() < k * full, (c, np.abs(res.channel(c)[after]).max(), full)
    assert abs(rpm[t > 85.0]).max() < 0.2
    assert res.channel("BldPitch1")[-1] == pytest.approx(90.0, abs=0.5)
    # parked on the shaft brake: the disc sticks (Coulomb friction with stiction, solved
    # for the linear step); the regularised friction it replaces let the feathered rotor
    # creep at 0.04 deg/s under its small aerodynamic torque
    held = t > 80.0
    assert res.channel("HSSBrTq")[held].min() > 0.0
    az = np.unwrap(np.radians(res.channel("Azimuth")[held]))
    assert abs(np.degrees(az[-1] - az[0])) < 0.05
