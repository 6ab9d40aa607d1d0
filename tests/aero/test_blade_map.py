"""Blade maps between the aero nodes and the structural load points
(:mod:`wtsim.dynamics.aero.blade_map`): unit checks of the two matrices and of the compiled
blocks, and the mapped mean loads of the working-point equilibrium."""
from __future__ import annotations

import numpy as np
import pytest

from wtsim.dynamics.aero.blade_map import (BladeLoadMap, BladeMapParams, blade_map_output, blade_maps,
                                           interpolation_matrix, load_matrix)
from wtsim.dynamics.aero.bem_block import BEMAero


@pytest.fixture(scope="module")
def layouts(nrel5mw):
    st = BEMAero.elements_from_turbine(nrel5mw, 14, "structural")
    ad = BEMAero.elements_from_turbine(nrel5mw, 14, "aerodyn_nodes")
    return st, ad


def test_interpolation_matrix_reproduces_linear_fields():
    src = np.array([1.0, 3.0, 7.0, 10.0])
    dst = np.array([0.5, 1.0, 2.0, 5.0, 9.9, 12.0])
    T = interpolation_matrix(src, dst)
    assert T.sum(axis=1) == pytest.approx(np.ones(dst.size))
    f = 2.5 * src - 4.0
    assert T @ f == pytest.approx(2.5 * dst - 4.0)                # extrapolated beyond the ends too
    assert T[2, :2] == pytest.approx([0.5, 0.5]) and T[-1, 2:] == pytest.approx([-2.0 / 3.0, 5.0 / 3.0])
    g = (src - 5.0) ** 2                   # a curved field is interpolated (g(3) = g(7) = 4), not exact (0)
    assert (T @ g)[3] == pytest.approx(4.0)
    with pytest.raises(ValueError, match="increasing"):
        interpolation_matrix([1.0, 1.0, 2.0], dst)


def test_load_map_keeps_force_moment_and_virtual_work(layouts):
    """On the NREL 5-MW layouts (19 AeroDyn nodes -> 14 structural elements) the mapped loads
    have the nodes' total force, their moment about the root and the same virtual work on any motion interpolated to the nodes."""
    st, ad = layouts
    L = load_matrix(st.span_m, st.width_m, ad.span_m, ad.width_m)
    T = interpolation_matrix(st.span_m, ad.span_m)
    rng = np.random.default_rng(3)
    f_node = rng.normal(3000.0, 800.0, ad.span_m.size)
    f_st = L @ f_node
    assert (f_st * st.width_m).sum() == pytest.approx((f_node * ad.width_m).sum(), rel=1e-12)
    assert ad.span_m[-1] > st.span_m[-1]                          # the tip node is extrapolated to
    assert (f_st * st.width_m * st.span_m).sum() == pytest.approx((f_node * ad.width_m * ad.span_m).sum(), rel=1e-12)
    v_st = rng.normal(0.0, 1.0, st.span_m.size)
    assert (f_st * st.width_m) @ v_st == pytest.approx((f_node * ad.width_m) @ (T @ v_st), rel=1e-12)
    # a uniform load stays uniform away from the ends
    u = L @ np.full(ad.span_m.size, 1.0)
    assert u[2:-2] == pytest.approx(np.ones(st.span_m.size - 4), rel=0.2)


def test_blocks_map_their_signals_of_three_blades(layouts):
    """The compiled kernel (two weights per node: a gather for the motions, the adjoint
    scatter for the loads) applies the matrix per signal and blade, as ``map`` does in Python:
    four motion signals (normal and lead speed, setting and cone angle), three loads."""
    st, ad = layouts
    motion, loads = blade_maps(st.span_m, st.width_m, ad.span_m, ad.width_m)
    assert [s.size for s in motion.inputs] == [42] * 4 and [s.size for s in motion.outputs] == [57] * 4
    assert [s.size for s in loads.inputs] == [57] * 3 and [s.size for s in loads.outputs] == [42] * 3
    assert loads.name == "aero_load_map" and set(loads.feedthrough) == {s.name for s in loads.inputs}
    rng = np.random.default_rng(7)
    for blk, n_sig, n_in in ((motion, 4, 14), (loads, 3, 19)):
        u = rng.normal(size=3 * n_sig * n_in)
        y = np.zeros(blk.n_outputs())
        blade_map_output(0.0, np.zeros(0), u, y, blk.pack_params())
        want = blk.map(u.reshape(3 * n_sig, n_in)).ravel()
        assert y == pytest.approx(want, rel=1e-12, abs=1e-12)
    # a setting angle that is the same everywhere (the pitch) reaches every node unchanged,
    # a cone angle linear in span is interpolated exactly
    u = np.zeros(12 * 14)
    u[6 * 14:9 * 14] = np.radians(7.0)
    u[9 * 14:] = np.tile(1e-3 * st.span_m, 3)
    y = np.zeros(motion.n_outputs())
    blade_map_output(0.0, np.zeros(0), u, y, motion.pack_params())
    assert y[6 * 19:9 * 19] == pytest.approx(np.full(3 * 19, np.radians(7.0)))
    assert y[9 * 19:] == pytest.approx(np.tile(1e-3 * ad.span_m, 3), rel=1e-12)


def test_map_params_are_checked():
    ok = dict(struct_span_m=(1.0, 2.0, 3.0), struct_width_m=(1.0, 1.0, 1.0), node_span_m=(1.5,), node_width_m=(1.0,))
    assert BladeLoadMap("m", BladeMapParams(**ok)).matrix().shape == (3, 1)
    with pytest.raises(ValueError, match="struct_width_m has 2 values"):
        BladeMapParams(**(ok | {"struct_width_m": (1.0, 1.0)}))
    with pytest.raises(ValueError, match="must increase"):
        BladeMapParams(**(ok | {"struct_span_m": (1.0, 3.0, 2.0)}))
    with pytest.raises(ValueError, match="finite"):
        BladeMapParams(**(ok | {"node_span_m": (float("nan"),)}))
    with pytest.raises(ValueError, match="positive"):
        BladeMapParams(**(ok | {"node_width_m": (0.0,)}))


def test_mean_loads_on_the_aerodyn_nodes_are_mapped_onto_the_elements(nrel5mw):
    """The working-point equilibrium takes the loads of the BEM on the deck's nodes, mapped:
    same blade thrust and root moment as the node loads, on the 14 structural elements."""
    from wtsim.dynamics.structure.assembly import mean_aero_loads

    st = BEMAero.elements_from_turbine(nrel5mw, 14, "structural")
    ad = BEMAero.elements_from_turbine(nrel5mw, 14, "aerodyn_nodes")
    mapped = mean_aero_loads(nrel5mw, 8.0, 0.94, 0.0, 14, layout="aerodyn_nodes")
    aero = BEMAero.from_turbine(nrel5mw, dynamic_inflow=False, oblique_model="none", tilt_rad=0.0,
                                layout="aerodyn_nodes")
    o = aero.evaluate(aero.input_vector(8.0, 0.94, 0.0))
    fn = np.asarray(o["elem_normal_force_n_m"][:ad.span_m.size])
    assert mapped["normal"].shape == (14,)
    assert (mapped["normal"] * st.width_m).sum() == pytest.approx((fn * ad.width_m).sum(), rel=1e-10)
    assert (mapped["normal"] * st.width_m * st.span_m).sum() == pytest.approx(
        (fn * ad.width_m * ad.span_m).sum(), rel=1e-10)
    # and the BEM's own blade thrust: 1/3 of the rotor's along the coned blade normal
    assert (fn * ad.width_m).sum() * np.cos(nrel5mw.deck.precone_rad) == pytest.approx(mapped["thrust"] / 3, rel=1e-6)
