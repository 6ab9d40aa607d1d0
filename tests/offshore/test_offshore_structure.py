"""The NREL 5-MW on the OC3 monopile: support-structure chain from the mudline, water mass,
tower element force inputs, first tower frequencies against OC3, the process file, and the
hydro-elastic loop of the linear structure with waves and Morison loads."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numba import njit

from wtsim.dynamics.structure.assembly import assemble
from wtsim.dynamics.structure.from_deck import structure_from_turbine
from wtsim.dynamics.structure.mbc import to_fixed_frame
from wtsim.dynamics.structure.modes import natural_frequencies
from wtsim.errors import ConfigError
from wtsim.model.process import load_process_file
from wtsim.model.turbine import load_turbine

#: OC3 monopile, rigid foundation, first tower fore-aft natural frequency [Hz] (Jonkman & Musial
#: 2010, NREL/TP-5000-48191, eigenanalysis of the OC3 Phase I model; quoted as 0.2766 Hz).
OC3_FA1_HZ = 0.2766


@pytest.fixture(scope="module")
def monopile():
    return load_turbine("nrel5mw_monopile")


@pytest.fixture(scope="module")
def sd(monopile):
    return structure_from_turbine(monopile)


def test_offshore_chain_from_the_mudline(sd):
    tw, sub = sd.tower, sd.substructure
    assert tw.base_height_m == -20.0 and tw.top_height_m == pytest.approx(87.6)
    assert tw.n_elements - 2 == 27 and sub.n_pile_elements == 14 and sub.i_first_tower_joint == 14
    assert np.any(np.isclose(tw.joint_height_m, 0.0, atol=1e-9))            # the MSL on a joint
    assert np.all(np.diff(tw.joint_height_m) > 0)
    # masses: pile 30 m of 6 m x 60 mm at 8500 kg/m^3 (less the foundation segment) + OC3 tower
    m_pile = 8500 * math.pi * (6 - 0.06) * 0.06
    assert tw.foundation_mass_kg == pytest.approx(m_pile * 20 / 19, rel=1e-9)
    onshore_tower = 347460.0 * 77.6 / 87.6 * 0.770                           # ElastoDyn deck, x 0.770 (OC3 walls)
    assert tw.elem_mass_kg.sum() + tw.foundation_mass_kg == pytest.approx(m_pile * 30 + onshore_tower, rel=2e-3)


def test_offshore_water_mass_is_weightless_inertia(sd, monopile):
    from wtsim.dynamics.structure.assembly import build_topology
    sub = sd.substructure
    wet = 20.0 - 20.0 / 19                                                    # above the foundation segment
    added = 1025 * (2.0 - 1.0) * math.pi * 36 / 4 * wet
    assert sub.elem_hydro_mass_kg.sum() == pytest.approx(added, rel=1e-12)
    topo = build_topology(sd)
    assert topo.pt_mass[topo.pt_weightless].sum() == pytest.approx(added, rel=1e-12)
    assert np.all(topo.pt_pos[topo.pt_weightless, 2] < 0)
    # enclosed water adds rho pi (D - 2t)^2 / 4 per metre
    spec = monopile.process.substructure.model_copy(update={"enclosed_water": True})
    sd2 = structure_from_turbine(monopile, substructure=spec)
    inner = 1025 * math.pi * (6 - 0.12) ** 2 / 4 * wet
    assert sd2.substructure.elem_hydro_mass_kg.sum() == pytest.approx(added + inner, rel=1e-12)
    # the water adds inertia but no weight: same stiffness (gravity P-delta) with and without it
    pa, pb = assemble(sd, 0.0, 0.0, 0.0), assemble(sd2, 0.0, 0.0, 0.0)
    assert np.array_equal(pa.K, pb.K) and not np.allclose(pa.M, pb.M)
    assert sum(n.startswith("tower_elem_force") for n in pa.input_names) == 2 * 27


def test_offshore_tower_element_forces_and_base_moments(sd):
    """Static response to a unit force at a submerged element (gravity off: no P-delta):
    mudline moment = F x height above the mudline, tower-base (flange) moment = 0; a force on a
    tower element above the flange gives F x lever at both."""
    g0 = dataclasses.replace(sd, geometry=dataclasses.replace(sd.geometry, gravity_m_s2=0.0))
    pm = assemble(g0, 0.0, 0.0, 0.0)
    nr = to_fixed_frame(pm)
    keep = np.ones(nr.K.shape[0], bool)
    keep[nr.i_gen] = False
    on = pm.output_names
    i_mud, i_base = on.index("mudline_my"), on.index("tower_base_my")
    i_mudx = on.index("mudline_mx")
    tw = sd.tower
    from wtsim.dynamics.structure.assembly import build_topology
    topo = build_topology(g0)
    zc = {int(topo.pt_elem[k]): topo.pt_pos[k, 2] for k, r in enumerate(topo.pt_role) if r == "tower_elem"}
    for e, name, row, sign in ((4, "tower_elem_force_fa", i_mud, 1.0), (20, "tower_elem_force_fa", i_mud, 1.0),
                               (4, "tower_elem_force_ss", i_mudx, -1.0)):
        j = [i for i, (n, s) in enumerate(zip(pm.input_names, pm.input_slot)) if n == name and s == e][0]
        q = np.zeros(nr.K.shape[0])
        q[keep] = np.linalg.solve(nr.K[np.ix_(keep, keep)], nr.B[keep, j] * 1.0e5)
        y = nr.Cq @ q
        assert y[row] == pytest.approx(sign * 1.0e5 * (zc[e] - tw.base_height_m), rel=1e-6)
        if name.endswith("fa"):
            lever = max(zc[e] - 10.0, 0.0)
            assert y[i_base] == pytest.approx(1.0e5 * lever, abs=1e-3 * 1.0e5)


def test_offshore_onshore_model_has_tower_forces_but_no_mudline(nrel5mw):
    """Onshore the tower element forces are inputs too (the tower's aerodynamic drag); the
    mudline outputs exist only with a substructure."""
    pm = assemble(structure_from_turbine(nrel5mw), 0.0, 0.0, 0.0)
    assert pm.input_names.count("tower_elem_force_fa") == 13 == pm.input_names.count("tower_elem_force_ss")
    assert pm.input_names[-1] == "tower_elem_force_ss" and "mudline_my" not in pm.output_names


def test_offshore_first_tower_frequency_vs_oc3(monopile):
    modes = {n: f for n, f, _ in natural_frequencies(monopile)}
    fa, ss = modes["1st tower fore-aft"], modes["1st tower side-to-side"]
    assert fa == pytest.approx(OC3_FA1_HZ, rel=0.03)          # measured: 0.2726 Hz (-1.4 %)
    assert ss == pytest.approx(OC3_FA1_HZ, rel=0.03)          # measured: 0.2710 Hz
    assert fa < 0.324                                         # softer than the onshore turbine (Jonkman 2009)


# ------------------------------------------------------------------ process file
def test_offshore_monopile_process_file_is_the_onshore_one_plus_the_substructure(monopile, nrel5mw):
    a = monopile.process.model_dump(exclude={"name", "kind", "substructure", "structure"})
    b = nrel5mw.process.model_dump(exclude={"name", "kind", "substructure", "structure"})
    assert a == b
    assert monopile.process.deck == nrel5mw.process.deck
    assert monopile.process.kind == "monopile" and nrel5mw.process.substructure is None
    s = monopile.process.substructure
    assert (s.water_depth_m, s.pile_diameter_m, s.pile_wall_thickness_m, s.drag_coefficient,
            s.inertia_coefficient) == (20.0, 6.0, 0.06, 1.0, 2.0)


def _monopile_text() -> str:
    """The monopile's process file with its base made absolute (to be written elsewhere)."""
    f = load_turbine("nrel5mw_monopile").process_file
    base = (f.parent / "../nrel5mw/process.yaml").resolve()
    return f.read_text().replace("base: ../nrel5mw/process.yaml", f"base: {base}")


def test_offshore_process_file_base_keeps_its_relative_paths(tmp_path):
    """``base:``: the derived file overrides section by section; relative paths of the base
    stay relative to the base file."""
    import yaml
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    onshore = yaml.safe_load(load_turbine("nrel5mw").process_file.read_text())
    onshore["rotor_performance"] = "perf.txt"
    (tmp_path / "a" / "process.yaml").write_text(yaml.safe_dump(onshore))
    (tmp_path / "b" / "process.yaml").write_text("base: ../a/process.yaml\nname: derived\n"
                                                 "generator: {torque_time_constant_s: 0.05}\n")
    p = load_process_file(tmp_path / "b" / "process.yaml")
    assert p.name == "derived" and p.generator.torque_time_constant_s == 0.05
    assert p.generator.max_torque_n_m == onshore["generator"]["max_torque_n_m"]     # merged, not replaced
    assert p.rotor_performance == str(tmp_path / "a" / "perf.txt")
    (tmp_path / "c.yaml").write_text("base: c.yaml\n")
    with pytest.raises(ConfigError, match="circular base"):
        load_process_file(tmp_path / "c.yaml")


@pytest.mark.parametrize("key,value,needle", [
    ("water_depth_m", "-5.0", "substructure.water_depth_m: expected > 0, <= 100 (mean water depth at "
                              "the site [m]); got -5.0"),
    ("drag_coefficient", "7", "substructure.drag_coefficient"),
    ("pile_wall_thickness_m", "3.1", "expected > 0, <= 0.5"),
    ("tower_base_elevation_m", "1.0", "must be at least 1.68 m"),
])
def test_offshore_bad_substructure_value(tmp_path, key, value, needle):
    src = _monopile_text()
    lines = [(f"  {key}: {value}" if ln.strip().startswith(f"{key}:") else ln) for ln in src.splitlines()]
    f = tmp_path / "process.yaml"
    f.write_text("\n".join(lines))
    with pytest.raises(ConfigError) as e:
        load_process_file(f)
    assert str(f) in str(e.value) and needle in str(e.value)


def test_offshore_unknown_substructure_key(tmp_path):
    src = _monopile_text()
    f = tmp_path / "process.yaml"
    f.write_text(src.replace("  drag_coefficient:", "  cd:"))
    with pytest.raises(ConfigError, match=r"substructure\.cd: unknown key; allowed here: added_mass_in_structure, "
                                          r"drag_coefficient"):
        load_process_file(f)


# ------------------------------------------------------------------ hydro-elastic loop
@njit(cache=True)
def _src_out(t, x, u, y, p):
    for i in range(y.shape[0]):
        y[i] = p[i]


def test_offshore_hydroelastic_loop_spectrum(monopile, tmp_path, monkeypatch):
    """LinearStructure (equilibrium rotor loads held) + waves (Hs 6 m, Tp 10 s) + Morison in one
    diagram: the tower-base and mudline fore-aft moment spectra show the wave peak near
    0.1 Hz and the first tower mode near 0.27 Hz; the loop is stable."""
    from scipy.signal import welch

    from wtsim.dynamics.structure.structure_block import LinearStructure
    from wtsim.dynamics.structure.working_points import build_working_points
    from wtsim.model.derive import default_working_points
    from wtsim.model.offshore import hydro_blocks
    from wtsim.sim.block import Block, Params
    from wtsim.sim.runner import Simulation
    from wtsim.sim.scheduler import Diagram

    pts = default_working_points(monopile)
    su = [p for p in pts if p.regime == "startup"]
    pa = [p for p in pts if p.regime == "partial"]
    wps = build_working_points(monopile, [su[-1], pa[0], pa[-1]])
    i = 2
    blk = LinearStructure.from_turbine(monopile, working_points=wps, initial_rotor_speed=wps.points[i].omega_rad_s)
    assert [s.name for s in blk.inputs][-5:] == ["gbx_loss_torque_n_m", "tower_aero_force_fa_n",
                                                  "tower_aero_force_ss_n", "tower_elem_force_fa_n",
                                                  "tower_elem_force_ss_n"]
    u = blk.equilibrium_inputs(i)
    keep = tuple(s for s in blk.inputs if not s.name.startswith("tower_elem_force"))

    class P(Params):
        values: tuple[float, ...]

    class Source(Block):
        outputs = keep
        Params = P
        output_kernel = _src_out

        def pack_params(self):
            return np.asarray(self.params.values, float)

    n_keep = sum(s.size for s in keep)
    d = Diagram([Source("loads", P(values=tuple(u[:n_keep]))), blk,
                 *hydro_blocks(monopile, "6,10", 0.01, 600.0, structure=blk)], 0.01)
    sim = Simulation(d)
    names = ("tower_base_my_n_m", "mudline_my_n_m", "hydro_mudline_my_n_m", "rotor_speed_rad_s")
    sl = {n: d.signal_slice(n) for n in names}
    n_steps = 40000
    rec = np.zeros((n_steps, len(names)))
    for k in range(n_steps):
        sim.advance(1)
        for c, n in enumerate(names):
            rec[k, c] = d.sig[sl[n]][0]
    # stable; the rotor (constant torques) keeps its speed within 0.1 % (tower-top motion couples in)
    assert np.all(np.isfinite(rec)) and np.abs(rec[:, 3] / wps.points[i].omega_rad_s - 1).max() < 1e-3
    x = rec[5000:, 0] - rec[5000:, 0].mean()
    f, p = welch(x, fs=100.0, nperseg=2 ** 13)
    lo, hi = (f > 0.05) & (f < 0.16), (f > 0.2) & (f < 0.4)
    f_wave, f_tower = f[lo][np.argmax(p[lo])], f[hi][np.argmax(p[hi])]
    assert f_wave == pytest.approx(0.1, abs=0.02)             # measured: 0.10 Hz
    assert f_tower == pytest.approx(0.272, abs=0.015)         # measured: 0.27 Hz
    # below the tower mode the pile's mudline moment follows the hydrodynamic overturning moment
    m = rec[5000:, 1] - rec[5000:, 1].mean()
    h = rec[5000:, 2] - rec[5000:, 2].mean()
    assert 0.5 < np.std(m) / np.std(h) < 3.0
