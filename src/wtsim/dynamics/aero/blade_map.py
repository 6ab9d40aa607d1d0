"""Mapping between the aerodynamic blade nodes and the structural load points.

The report couples the aerodynamic conversion (section 4.2) and the structural dynamic
system (section 4.1) element by element, one aero element per structural element.  An
OpenFAST deck evaluates its aerodynamics at the nodes of its AeroDyn blade file instead
(NREL 5-MW: 19 nodes from the root to the tip, refined towards the tip) and maps the loads
onto the structure; evaluated on the 14 structural elements, the same BEM gives 2 % more
power at TSR 7.4 (the steep tip-loss fall-off is integrated differently, and no element
lies on the tip radius, where AeroDyn's fixed inductions load the tip node).  These two blocks
let the BEM run on the deck's nodes (process ``aero: layout: aerodyn_nodes``) while the
structural model keeps its element layout:

* motion (structure -> aero): the element speeds, setting angles and elastic cone angles
  at the structural load points s_j are interpolated linearly in span to the aero nodes s_i,
  v_i = sum_j T_ij v_j (T: linear interpolation, linear extrapolation beyond the end points);
* loads (aero -> structure): the node forces F_i = f_i w_i (per-unit-span load times the
  node's integration width) are distributed with the transpose, F_j = sum_i T_ij F_i,
  and returned per unit span of the structural element, f_j = F_j / w_j.

The load map is the adjoint of the motion map (the virtual work of the loads is the same
on both sides, ``sum_i F_i v_i = sum_j F_j v_j``); as T reproduces linear functions of span
(interpolation inside, linear extrapolation beyond the end points), the total force and
the moment about any point are kept exactly -- the two properties of OpenFAST's
line-to-point load transfer (NWTC ``ModMesh_Mapping``, Sprague et al. 2014).

Inputs / outputs, blade-major (blade 1 points 1..n, then blades 2 and 3):

* :class:`BladeMotionMap`: ``elem_normal_speed_m_s``, ``elem_lead_speed_m_s``,
  ``elem_setting_angle_rad``, ``elem_cone_angle_rad`` (3 n_struct, of the structure) ->
  ``node_normal_speed_m_s``, ``node_lead_speed_m_s``, ``node_setting_angle_rad``,
  ``node_cone_angle_rad`` (3 n_aero, to the BEM);
* :class:`BladeLoadMap`: ``elem_normal_force_n_m``, ``elem_lead_force_n_m``,
  ``elem_pitch_moment_n`` (3 n_aero, of the BEM) -> ``struct_normal_force_n_m``,
  ``struct_lead_force_n_m``, ``struct_pitch_moment_n`` (3 n_struct, to the structure).

Both are pure direct feedthrough without states.

References: Sprague, Jonkman, Jonkman, FAST modular framework for wind turbine simulation:
new algorithms and numerical examples, AIAA 2015-1461 (mesh mapping of motions and loads);
OpenFAST AeroDyn (blade nodes of ``ADBlFile``), ElastoDyn (blade load nodes).
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field, model_validator

from wtsim.sim.block import Block, Params, Signal

__all__ = ["interpolation_matrix", "load_matrix", "turbine_layouts", "BladeMapParams", "BladeMotionMap",
           "BladeLoadMap", "blade_map_output", "blade_maps"]


def _bands(src_span_m, dst_span_m):
    """Per destination point i: the source interval j_i (between points j_i and j_i + 1, the
    end intervals extended beyond the ends) and the two linear-interpolation weights."""
    src = np.asarray(src_span_m, float)
    dst = np.asarray(dst_span_m, float)
    if src.ndim != 1 or src.size < 2 or np.any(np.diff(src) <= 0):
        raise ValueError("the source spans must be at least two increasing values")
    j = np.clip(np.searchsorted(src, dst, side="right") - 1, 0, src.size - 2)
    t = (dst - src[j]) / (src[j + 1] - src[j])
    return j, 1.0 - t, t


def _load_bands(struct_span_m, struct_width_m, node_span_m, node_width_m):
    """The adjoint of :func:`_bands` per unit span: node i sends a_i f_i to element j_i and
    b_i f_i to element j_i + 1 (a_i = (1 - t_i) w_i / W_j, b_i = t_i w_i / W_(j+1))."""
    j, a, b = _bands(struct_span_m, node_span_m)
    ws = np.asarray(struct_width_m, float)
    wa = np.asarray(node_width_m, float)
    if np.any(ws <= 0) or np.any(wa <= 0):
        raise ValueError("element widths must be positive")
    return j, a * wa / ws[j], b * wa / ws[j + 1]


def _dense(j, a, b, n_cols, transpose=False):
    rows = np.arange(j.size)
    M = np.zeros((j.size, n_cols))
    M[rows, j] = a
    M[rows, j + 1] = b
    return M.T if transpose else M


def interpolation_matrix(src_span_m, dst_span_m) -> np.ndarray:
    """T (n_dst x n_src): linear interpolation in span from the points ``src`` to ``dst``,
    extrapolated linearly from the two end points beyond them (the tip node of an AeroDyn
    blade lies outboard of the last structural load point and moves more).  Each row sums
    to 1 and T reproduces every linear function of span exactly."""
    return _dense(*_bands(src_span_m, dst_span_m), len(src_span_m))


def load_matrix(struct_span_m, struct_width_m, node_span_m, node_width_m) -> np.ndarray:
    """L (n_struct x n_node): per-unit-span loads at the aero nodes -> per-unit-span loads of
    the structural elements, f_s = L f_a with L = diag(1/w_s) T^T diag(w_a) (the adjoint of
    :func:`interpolation_matrix` from the structure to the nodes)."""
    return _dense(*_load_bands(struct_span_m, struct_width_m, node_span_m, node_width_m),
                  len(struct_span_m), transpose=True)


def turbine_layouts(turbine, n_elements: int, layout: str):
    """(structural spans, widths, node spans, widths) of ``turbine``'s blade: the structural
    model's load points (the BEM's ``structural`` layout with ``n_elements``) and the BEM's
    ``layout``, spans from the blade root [m]."""
    from wtsim.dynamics.aero.bem_block import BEMAero

    st = BEMAero.elements_from_turbine(turbine, n_elements, "structural")
    el = BEMAero.elements_from_turbine(turbine, n_elements, layout)
    return st.span_m, st.width_m, el.span_m, el.width_m


class BladeMapParams(Params):
    struct_span_m: tuple[float, ...] = Field(min_length=2, description="structural load points, span from the root [m]")
    struct_width_m: tuple[float, ...] = Field(min_length=2, description="structural element widths [m]")
    node_span_m: tuple[float, ...] = Field(min_length=1, description="aero nodes, span from the root [m]")
    node_width_m: tuple[float, ...] = Field(min_length=1, description="aero node integration widths [m]")

    @model_validator(mode="after")
    def _check(self):
        if len(self.struct_width_m) != len(self.struct_span_m):
            raise ValueError(f"struct_width_m has {len(self.struct_width_m)} values, struct_span_m "
                             f"{len(self.struct_span_m)}")
        if len(self.node_width_m) != len(self.node_span_m):
            raise ValueError(f"node_width_m has {len(self.node_width_m)} values, node_span_m {len(self.node_span_m)}")
        for name in ("struct_span_m", "struct_width_m", "node_span_m", "node_width_m"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"{name} must be finite")
        if np.any(np.diff(self.struct_span_m) <= 0):
            raise ValueError("struct_span_m must increase")
        if min(self.struct_width_m) <= 0 or min(self.node_width_m) <= 0:
            raise ValueError("element widths must be positive")
        return self


@njit(cache=True)
def blade_map_output(t, x, u, y, p):
    """The map for the n_sig signals m and the three blades X, with p = (mode, n_struct, n_node,
    n_sig, j_i, a_i, b_i for the nodes i): mode 0 (motion) gathers y_i = a_i u_j + b_i u_(j+1);
    mode 1 (loads) scatters y_j += a_i u_i, y_(j+1) += b_i u_i -- two multiplications per node."""
    mode = p[0]
    ns = int(p[1])
    na = int(p[2])
    nm = 3 * int(p[3])
    oj, oa, ob = 4, 4 + na, 4 + 2 * na
    if mode < 0.5:
        for mx in range(nm):
            ui = mx * ns
            yo = mx * na
            for i in range(na):
                j = int(p[oj + i])
                y[yo + i] = p[oa + i] * u[ui + j] + p[ob + i] * u[ui + j + 1]
    else:
        for mx in range(nm):
            ui = mx * na
            yo = mx * ns
            for j in range(ns):
                y[yo + j] = 0.0
            for i in range(na):
                j = int(p[oj + i])
                f = u[ui + i]
                y[yo + j] += p[oa + i] * f
                y[yo + j + 1] += p[ob + i] * f


class _BladeMap(Block):
    """Per-blade signals (``IN`` -> ``OUT``) mapped between the load points and the nodes (see the module notes)."""

    Params = BladeMapParams
    output_kernel = blade_map_output
    IN: tuple = ()
    OUT: tuple = ()
    MODE = 0

    def __init__(self, name, params, rate: int = 1, connect: dict | None = None) -> None:
        if isinstance(params, BladeMapParams):          # signal sizes depend on the parameters
            object.__setattr__(self, "params", params)
        super().__init__(name, params, rate, connect)

    @property
    def _n(self) -> tuple[int, int]:
        """(points per blade in, out)."""
        ns, na = len(self.params.struct_span_m), len(self.params.node_span_m)
        return (ns, na) if self.MODE == 0 else (na, ns)

    @property
    def inputs(self):
        n = 3 * self._n[0]
        return tuple(Signal(nm, unit, n, desc) for nm, unit, desc in self.IN)

    @property
    def outputs(self):
        n = 3 * self._n[1]
        return tuple(Signal(nm, unit, n, desc) for nm, unit, desc in self.OUT)

    def n_inputs(self) -> int:
        return 3 * len(self.IN) * self._n[0]

    def n_outputs(self) -> int:
        return 3 * len(self.OUT) * self._n[1]

    def matrix(self) -> np.ndarray:
        """The map as an (n_out x n_in) matrix per blade and signal."""
        pr = self.params
        if self.MODE == 0:
            return interpolation_matrix(pr.struct_span_m, pr.node_span_m)
        return load_matrix(pr.struct_span_m, pr.struct_width_m, pr.node_span_m, pr.node_width_m)

    def pack_params(self) -> np.ndarray:
        pr = self.params
        if self.MODE == 0:
            j, a, b = _bands(pr.struct_span_m, pr.node_span_m)
        else:                                   # the adjoint, per unit span of the elements
            j, a, b = _load_bands(pr.struct_span_m, pr.struct_width_m, pr.node_span_m, pr.node_width_m)
        return np.concatenate([[self.MODE, len(pr.struct_span_m), len(pr.node_span_m), len(self.IN)], j, a,
                               b]).astype(np.float64)

    def map(self, values: np.ndarray) -> np.ndarray:
        """The map applied to one per-blade array (n_in,) or (..., n_in) in Python (tests, set-up)."""
        return np.asarray(values, float) @ self.matrix().T


class BladeMotionMap(_BladeMap):
    """Structural element speeds, setting angles and elastic cone angles -> the aero nodes (linear interpolation)."""

    MODE = 0
    IN = (("elem_normal_speed_m_s", "m/s", "structural out-of-plane speed at the load points, downwind"),
          ("elem_lead_speed_m_s", "m/s", "structural speed at the load points in the direction of rotation"),
          ("elem_setting_angle_rad", "rad", "pitch + elastic torsion at the load points (to feather)"),
          ("elem_cone_angle_rad", "rad", "elastic cone (out-of-plane bending slope) at the load points"))
    OUT = (("node_normal_speed_m_s", "m/s", "structural out-of-plane speed at the aero nodes, downwind"),
           ("node_lead_speed_m_s", "m/s", "structural speed at the aero nodes in the direction of rotation"),
           ("node_setting_angle_rad", "rad", "pitch + elastic torsion at the aero nodes (to feather)"),
           ("node_cone_angle_rad", "rad", "elastic cone (out-of-plane bending slope) at the aero nodes"))
    feedthrough = frozenset(n for n, _, _ in IN)


class BladeLoadMap(_BladeMap):
    """Aero node loads -> the structural elements (the adjoint of the motion map)."""

    MODE = 1
    IN = (("elem_normal_force_n_m", "N/m", "aerodynamic normal force per unit span at the aero nodes"),
          ("elem_lead_force_n_m", "N/m", "aerodynamic lead force per unit span at the aero nodes"),
          ("elem_pitch_moment_n", "N*m/m", "aerodynamic pitching moment per unit span at the aero nodes"))
    OUT = (("struct_normal_force_n_m", "N/m", "aerodynamic normal force per unit span of the structural elements"),
           ("struct_lead_force_n_m", "N/m", "aerodynamic lead force per unit span of the structural elements"),
           ("struct_pitch_moment_n", "N*m/m", "aerodynamic pitching moment per unit span of the structural elements"))
    feedthrough = frozenset(n for n, _, _ in IN)


# the structure's and the BEM's inputs re-connected to the maps' outputs
STRUCTURE_CONNECT = {"elem_normal_force_n_m": "aero_load_map.struct_normal_force_n_m",
                     "elem_lead_force_n_m": "aero_load_map.struct_lead_force_n_m",
                     "elem_pitch_moment_n": "aero_load_map.struct_pitch_moment_n"}
AERO_CONNECT = {"elem_normal_speed_m_s": "aero_motion_map.node_normal_speed_m_s",
                "elem_lead_speed_m_s": "aero_motion_map.node_lead_speed_m_s",
                "elem_setting_angle_rad": "aero_motion_map.node_setting_angle_rad",
                "elem_cone_angle_rad": "aero_motion_map.node_cone_angle_rad"}


def blade_maps(struct_span_m, struct_width_m, node_span_m, node_width_m) -> tuple[BladeMotionMap, BladeLoadMap]:
    """The two map blocks (named ``aero_motion_map`` and ``aero_load_map``) between the
    structural load points and the aero nodes (spans from the blade root [m], widths [m])."""
    pr = BladeMapParams(struct_span_m=tuple(map(float, struct_span_m)), struct_width_m=tuple(map(float, struct_width_m)),
                        node_span_m=tuple(map(float, node_span_m)), node_width_m=tuple(map(float, node_width_m)))
    return BladeMotionMap("aero_motion_map", pr), BladeLoadMap("aero_load_map", pr)
