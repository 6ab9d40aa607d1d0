"""Mapping between the aerodynamic blade nodes and the structural load points.

The report couples the aerodynamic conversion (section 4.2) and the structural dynamic
system (section 4.1) element by element, one aero element per structural element.  An
OpenFAST deck evaluates its aerodynamics at the nodes of its AeroDyn blade file instead
(NREL 5-MW: 17 inner nodes, refined towards the tip) and maps the loads onto the
structure; evaluated on the 14 structural elements, the same BEM gives 1 % more power
at TSR 7.4 (the steep tip-loss fall-off is integrated differently).  These two blocks
let the BEM run on the deck's nodes (process ``aero: layout: aerodyn_nodes``) while the
structural model keeps its element layout:

* motion (structure -> aero): the element speeds and setting angles at the structural
  load points s_j are interpolated linearly in span to the aero nodes s_i,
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
  ``elem_setting_angle_rad`` (3 n_struct, of the structure) -> ``node_normal_speed_m_s``,
  ``node_lead_speed_m_s``, ``node_setting_angle_rad`` (3 n_aero, to the BEM);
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

__all__ = ["interpolation_matrix", "load_matrix", "BladeMapParams", "BladeMotionMap", "BladeLoadMap", "blade_map_output",
           "blade_maps"]


def interpolation_matrix(src_span_m, dst_span_m) -> np.ndarray:
    """T (n_dst x n_src): linear interpolation in span from the points ``src`` to ``dst``,
    extrapolated linearly from the two end points beyond them (the tip node of an AeroDyn
    blade lies outboard of the last structural load point and moves more).  Each row sums
    to 1 and T reproduces every linear function of span exactly."""
    src = np.asarray(src_span_m, float)
    dst = np.asarray(dst_span_m, float)
    if src.ndim != 1 or src.size < 2 or np.any(np.diff(src) <= 0):
        raise ValueError("the source spans must be at least two increasing values")
    T = np.zeros((dst.size, src.size))
    for i, s in enumerate(dst):
        j = int(np.clip(np.searchsorted(src, s, side="right") - 1, 0, src.size - 2))
        t = (s - src[j]) / (src[j + 1] - src[j])
        T[i, j], T[i, j + 1] = 1.0 - t, t
    return T


def load_matrix(struct_span_m, struct_width_m, node_span_m, node_width_m) -> np.ndarray:
    """L (n_struct x n_node): per-unit-span loads at the aero nodes -> per-unit-span loads of
    the structural elements, f_s = L f_a with L = diag(1/w_s) T^T diag(w_a) (the adjoint of
    :func:`interpolation_matrix` from the structure to the nodes)."""
    T = interpolation_matrix(struct_span_m, node_span_m)
    ws = np.asarray(struct_width_m, float)
    wa = np.asarray(node_width_m, float)
    if np.any(ws <= 0) or np.any(wa <= 0):
        raise ValueError("element widths must be positive")
    return (T.T * wa[None, :]) / ws[:, None]


class BladeMapParams(Params):
    n_in: int = Field(ge=1, le=500, description="points per blade on the input side [-]")
    n_out: int = Field(ge=1, le=500, description="points per blade on the output side [-]")
    matrix: tuple[float, ...] = Field(description="n_out x n_in map, row-major [-]")

    @model_validator(mode="after")
    def _size(self):
        if len(self.matrix) != self.n_in * self.n_out:
            raise ValueError(f"matrix has {len(self.matrix)} entries, expected n_out x n_in = "
                             f"{self.n_out} x {self.n_in}")
        if not np.all(np.isfinite(self.matrix)):
            raise ValueError("matrix entries must be finite")
        return self


@njit(cache=True)
def blade_map_output(t, x, u, y, p):
    """y[m, X, :] = M u[m, X, :] for the three signals m and the three blades X."""
    ni = int(p[0])
    no = int(p[1])
    for m in range(3):
        for X in range(3):
            ui = (3 * m + X) * ni
            yo = (3 * m + X) * no
            for i in range(no):
                acc = 0.0
                row = 2 + i * ni
                for j in range(ni):
                    acc += p[row + j] * u[ui + j]
                y[yo + i] = acc


class _BladeMap(Block):
    """Three per-blade signals mapped by one constant matrix (see the module notes)."""

    Params = BladeMapParams
    output_kernel = blade_map_output
    IN: tuple = ()
    OUT: tuple = ()

    def __init__(self, name, params, rate: int = 1, connect: dict | None = None) -> None:
        if isinstance(params, BladeMapParams):          # signal sizes depend on the parameters
            object.__setattr__(self, "params", params)
        super().__init__(name, params, rate, connect)

    @property
    def inputs(self):
        n = 3 * self.params.n_in
        return tuple(Signal(nm, unit, n, desc) for nm, unit, desc in self.IN)

    @property
    def outputs(self):
        n = 3 * self.params.n_out
        return tuple(Signal(nm, unit, n, desc) for nm, unit, desc in self.OUT)

    def n_inputs(self) -> int:
        return 9 * self.params.n_in

    def n_outputs(self) -> int:
        return 9 * self.params.n_out

    def pack_params(self) -> np.ndarray:
        p = self.params
        return np.array([p.n_in, p.n_out, *p.matrix], dtype=np.float64)

    def map(self, values: np.ndarray) -> np.ndarray:
        """The map applied to one per-blade array (n_in,) or (..., n_in) in Python (tests, set-up)."""
        M = np.asarray(self.params.matrix, float).reshape(self.params.n_out, self.params.n_in)
        return np.asarray(values, float) @ M.T


class BladeMotionMap(_BladeMap):
    """Structural element speeds and setting angles -> the aero nodes (linear interpolation)."""

    IN = (("elem_normal_speed_m_s", "m/s", "structural out-of-plane speed at the load points, downwind"),
          ("elem_lead_speed_m_s", "m/s", "structural speed at the load points in the direction of rotation"),
          ("elem_setting_angle_rad", "rad", "pitch + elastic torsion at the load points (to feather)"))
    OUT = (("node_normal_speed_m_s", "m/s", "structural out-of-plane speed at the aero nodes, downwind"),
           ("node_lead_speed_m_s", "m/s", "structural speed at the aero nodes in the direction of rotation"),
           ("node_setting_angle_rad", "rad", "pitch + elastic torsion at the aero nodes (to feather)"))
    feedthrough = frozenset(n for n, _, _ in IN)


class BladeLoadMap(_BladeMap):
    """Aero node loads -> the structural elements (the adjoint of the motion map)."""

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
                "elem_setting_angle_rad": "aero_motion_map.node_setting_angle_rad"}


def blade_maps(struct_span_m, struct_width_m, node_span_m, node_width_m) -> tuple[BladeMotionMap, BladeLoadMap]:
    """The two map blocks (named ``aero_motion_map`` and ``aero_load_map``) between the
    structural load points and the aero nodes (spans from the blade root [m], widths [m])."""
    T = interpolation_matrix(struct_span_m, node_span_m)
    L = load_matrix(struct_span_m, struct_width_m, node_span_m, node_width_m)
    ns, na = len(struct_span_m), len(node_span_m)
    return (BladeMotionMap("aero_motion_map", BladeMapParams(n_in=ns, n_out=na, matrix=tuple(T.ravel()))),
            BladeLoadMap("aero_load_map", BladeMapParams(n_in=na, n_out=ns, matrix=tuple(L.ravel()))))
