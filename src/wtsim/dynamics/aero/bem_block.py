"""BEM aerodynamics block: blade-element momentum with dynamic inflow (report section 4.2).

The block adapter of :mod:`wtsim.dynamics.aero.bem` (eqs. 4.15, 4.28-4.35,
5.70, 5.74-5.76; the physics, frames and sign conventions are documented
there).  It replaces the table model :class:`~wtsim.dynamics.aero.rotor_table.RotorAeroTable`
and keeps its rotor-total outputs (names and units).

Inputs (all direct feedthrough; the induction is the state):

* ``hub_wind_speed_m_s`` (1): rotor-effective wind speed, used for all blades.
  :class:`BEMAeroPerBlade` takes ``blade_wind_speed_m_s`` (3, the blade-effective
  wind speeds of the wind issue) instead; everything else is identical.
* ``rotor_speed_rad_s`` (1), ``rotor_azimuth_rad`` (1, blade 1, 0 = up; blade X at
  +X 120 deg), ``blade_pitch_rad`` (3).
* ``yaw_error_rad`` (1): wind direction relative to the rotor axis, positive in the
  sense of OpenFAST InflowWind ``PropagationDir`` (wind turned clockwise seen from
  above, its lateral component pointing to the right looking downwind).  With a
  positive yaw error the blade at the top (azimuth 0) moves with the lateral wind
  (it retreats: its leadwise relative speed drops by U sin(yaw)), the blade at the
  bottom against it (it advances), and the skewed wake lies on the right-hand side
  of the rotor (azimuth +90 deg, more induction there); a negative yaw error
  mirrors both, so the phase of the 1P blade loads reverses.

Blade kinematics are those of a rigid rotating blade; :class:`BEMAeroElastic`
takes the element normal/lead velocities and setting angles of the structural
model as further inputs (they enter U_n, U_l and the angle of attack, eq. 4.34).

Outputs: the rotor totals ``aero_torque_n_m``, ``aero_thrust_n``, ``aero_power_w``,
``tip_speed_ratio`` (Omega R_tip / U), ``power_coefficient``,
``thrust_coefficient`` (on the swept area pi (R_tip cos precone)^2, as CCBlade),
``bem_abnormal_elements`` (number of elements whose state flag is not 0); per
element, 3N values each, blade-major (blade 1 elements 1..N, then blade 2, 3):
``elem_normal_force_n_m`` [N/m, downwind], ``elem_lead_force_n_m`` [N/m, in the
direction of rotation], ``elem_pitch_moment_n`` [N m/m, nose-down],
``elem_aoa_rad``, ``elem_axial_induction`` [-, local a incl. the skew variation],
``elem_cl``, ``elem_cd``, ``bem_state_flags`` (0 normal, 1 Buhl, 2 propeller brake,
3 reversed tangential flow, 4 negative induction, 5 no flow / degenerate); per
blade: ``blade_root_moop_n_m`` (RootMyc-like, aerodynamic part) and
``blade_root_moip_n_m`` (RootMxc-like); ``bem_work`` (internal): the rotor
evaluation's annulus sums and element angles/speeds, which the update kernel reads
(``update_reads_outputs``) instead of evaluating the rotor a second time.

States: ``annulus_induction_speed_m_s`` (N), the annulus-average axial induction
speeds; with ``unsteady_airfoil`` (default: as the deck's AeroDyn ``UA_Mod``) five
unsteady-airfoil states per blade element (3N each: two Kelvin-chain lags, C_n',
f'', f''_c; see :mod:`wtsim.dynamics.aero.bem`).  The initial state is the
equilibrium at the initial operating point of the parameters (wind, rotor speed,
pitch, yaw error, azimuth), the airfoil states at rest there, so a run starts in
equilibrium.  The unsteady-airfoil coefficients come from the deck's airfoil files
(:func:`wtsim.dynamics.aero.airfoils.ua_coefficients_from_af_data`).

:func:`bench_aero_update` times one aero step (output + update kernel: 3 blades x
N elements, the induction ODE step and the airfoil states).
"""
from __future__ import annotations

import time
from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field, field_validator, model_validator

from wtsim.dynamics.aero import bem as K
from wtsim.dynamics.aero import bem_layout as L
from wtsim.dynamics.aero.airfoils import UA_ROWS
from wtsim.dynamics.aero.blade import (BladeElements, blade_stations_from_deck, discretise_blade, ua_from_deck,
                                       polar_table_from_deck)
from wtsim.sim.block import Block, Params, Signal

__all__ = ["BEMAeroParams", "BEMAero", "BEMAeroPerBlade", "BEMAeroElastic", "BEMAeroElasticHub",
           "bench_aero_update"]


def _ro(a, ndim):
    arr = np.array(a, dtype=np.float64)
    if arr.ndim != ndim:
        raise ValueError(f"expected a {ndim}-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("array holds non-finite values")
    arr.setflags(write=False)
    return arr


class BEMAeroParams(Params):
    air_density_kg_m3: float = Field(gt=0.5, le=1.6, description="air density [kg/m^3]")
    tip_radius_m: float = Field(gt=0, le=200, description="R_tip along the blade [m]")
    hub_radius_m: float = Field(ge=0, le=20, description="R_hub along the blade [m]")
    precone_rad: float = Field(ge=-0.3, le=0.3, description="cone angle, positive downwind (ElastoDyn PreCone)")
    tilt_rad: float = Field(ge=-0.5, le=0.5, description="effective tilt, hub lifted positive (= -ShftTilt)")
    element_s_m: np.ndarray = Field(description="element distance from the apex along the blade [m]")
    element_width_m: np.ndarray = Field(description="element span (integration weight) [m]")
    chord_m: np.ndarray
    twist_rad: np.ndarray
    curve_angle_rad: np.ndarray | None = Field(default=None, description="(N,) the element's out-of-plane "
                                               "curvature angle (AeroDyn BlCrvAng, positive downwind), added "
                                               "to the precone in its normal flow and thrust; None: straight")
    polar_cl: np.ndarray = Field(description="(N, n_grid) lift coefficients on the common grid")
    polar_cd: np.ndarray
    polar_cm: np.ndarray
    aoa_grid_spec: tuple[float, float, float, float, float, float, float]
    dynamic_inflow: bool = True
    oblique_model: Literal["none", "glauert", "schepers"] = "schepers"
    schepers_c1: float = Field(default=15 * np.pi / 48, ge=0, le=5,
                               description="eq. 5.76b first-harmonic amplitude at 2/3 R per tan(xi/2)")
    schepers_psi1_rad: float = Field(default=0.0, ge=-7, le=7)
    schepers_c2: float = Field(default=0.0, ge=0, le=5,
                               description="eq. 5.76b second-harmonic amplitude per tan(xi/2) (PHATAS f_skew)")
    schepers_psi2_rad: float = Field(default=0.0, ge=-7, le=7)
    max_skew_rad: float = Field(default=1.3, gt=0, lt=np.pi / 2)
    skewed_momentum: Literal["axial", "glauert"] = Field(
        default="axial", description="wake transport: axial flow only (AeroDyn default) or with the "
        "in-plane wind (report eq. 4.29); see wtsim.dynamics.aero.bem")
    tip_loss: bool = True
    hub_loss: Literal["aerodyn", "report", "off"] = "aerodyn"
    fixed_inductions: bool = Field(default=True, description="an element on the tip or hub radius (loss "
                                   "factor 0) takes AeroDyn's fixed inductions a = 1, a' = 0; false: solved "
                                   "with F clipped, as CCBlade (see bem.fixed_induction)")
    drag_in_axial_induction: bool = True
    drag_in_tangential_induction: bool = True
    tangential_induction: bool = True
    tangential_iterations: int = Field(default=1, ge=0, le=10,
                                       description="Newton steps for a' (0: no tangential induction solve)")
    initial_wind_m_s: float = Field(default=11.4, ge=0, le=80)
    initial_rotor_speed_rad_s: float = Field(default=1.2671, ge=0, le=20)
    initial_pitch_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    initial_yaw_error_rad: float = Field(default=0.0, ge=-np.pi / 2, le=np.pi / 2)
    initial_azimuth_rad: float = 0.0
    unsteady_airfoil: bool = Field(default=False, description="unsteady airfoil aerodynamics on the element "
                                   "loads (reduced Beddoes-Leishman with AeroDyn UA_Mod 3 output equations)")
    ua_coefficients: np.ndarray | None = Field(default=None, description="(10, N) unsteady-airfoil "
                                               "coefficients per element, rows airfoils.UA_ROWS")
    ua_enabled: np.ndarray | None = Field(default=None, description="(N,) 1 where the element takes part")
    speed_of_sound_m_s: float = Field(default=335.0, gt=100, le=2000, description="speed of sound [m/s]")
    ua_cutout_rad: float = Field(default=float(np.radians(45.0)), gt=0.1, le=1.5,
                                 description="|angle of attack| above which the airfoil is quasi-steady")
    ua_min_speed_m_s: float = Field(default=1.0, ge=0, le=20,
                                    description="relative speed below which the airfoil is quasi-steady")
    nacelle_yaw_input: bool = Field(default=False, description="take the nacelle yaw as an input: the rotor "
                                    "sees yaw_error_rad - nacelle_yaw_rad (the wind block projects with "
                                    "yaw_error_rad alone)")

    @field_validator("element_s_m", "element_width_m", "chord_m", "twist_rad", mode="before")
    @classmethod
    def _vec(cls, v):
        return _ro(v, 1)

    @field_validator("polar_cl", "polar_cd", "polar_cm", mode="before")
    @classmethod
    def _mat(cls, v):
        return _ro(v, 2)

    @field_validator("ua_coefficients", mode="before")
    @classmethod
    def _ua_mat(cls, v):
        return None if v is None else _ro(v, 2)

    @field_validator("curve_angle_rad", mode="before")
    @classmethod
    def _curve_vec(cls, v):
        return None if v is None else _ro(np.asarray(v, dtype=float), 1)

    @field_validator("ua_enabled", mode="before")
    @classmethod
    def _ua_vec(cls, v):
        return None if v is None else _ro(np.asarray(v, dtype=float), 1)

    @model_validator(mode="after")
    def _consistent(self):
        n = self.element_s_m.size
        if n < 2:
            raise ValueError("at least 2 blade elements are needed")
        for name in ("element_width_m", "chord_m", "twist_rad"):
            if getattr(self, name).size != n:
                raise ValueError(f"{name} has {getattr(self, name).size} entries, element_s_m {n}")
        g = int(self.aoa_grid_spec[6])
        for name in ("polar_cl", "polar_cd", "polar_cm"):
            if getattr(self, name).shape != (n, g):
                raise ValueError(f"{name} must have shape ({n}, {g}), got {getattr(self, name).shape}")
        if self.unsteady_airfoil:
            if self.ua_coefficients is None or self.ua_coefficients.shape != (len(UA_ROWS), n):
                raise ValueError(f"unsteady_airfoil needs ua_coefficients of shape ({len(UA_ROWS)}, {n})")
            if self.ua_enabled is None or self.ua_enabled.shape != (n,):
                raise ValueError(f"unsteady_airfoil needs ua_enabled of shape ({n},)")
            on = self.ua_enabled > 0.5
            c = self.ua_coefficients
            if np.any(c[1][on] <= 0) or np.any(c[4:6][:, on] <= 0) or np.any(c[8:10][:, on] <= 0):
                raise ValueError("ua_coefficients: C_nalpha, T_f0, T_p, b1, b2 must be > 0 where enabled")
        if self.hub_radius_m >= self.tip_radius_m:
            raise ValueError("hub_radius_m must be below tip_radius_m")
        s = self.element_s_m
        tol = 1e-9 * self.tip_radius_m
        if (np.any(np.diff(s) <= 0) or s[0] < self.hub_radius_m - tol
                or s[-1] > self.tip_radius_m + tol):
            raise ValueError("element positions must increase strictly within [hub radius, tip radius] "
                             "(an element on either radius: bem.fixed_induction)")
        if np.any(self.element_width_m <= 0) or np.any(self.chord_m <= 0):
            raise ValueError("element widths and chords must be > 0")
        return self

    @property
    def n_elements(self) -> int:
        return int(self.element_s_m.size)


_COMMON_INPUTS = (
    Signal("rotor_speed_rad_s", "rad/s", 1, "rotor speed"),
    Signal("rotor_azimuth_rad", "rad", 1, "azimuth of blade 1 (0 = up)"),
    Signal("blade_pitch_rad", "rad", 3, "blade pitch angles"),
    Signal("yaw_error_rad", "rad", 1, "wind direction relative to the rotor axis at nacelle yaw 0 "
           "(PropagationDir sense)"),
)
HUB_WIND_INPUTS = (Signal("hub_wind_speed_m_s", "m/s", 1, "rotor-effective wind speed"),) + _COMMON_INPUTS
BLADE_WIND_INPUTS = (Signal("blade_wind_speed_m_s", "m/s", 3, "blade-effective longitudinal wind speeds"),
                     ) + _COMMON_INPUTS
NACELLE_YAW_INPUT = Signal("nacelle_yaw_rad", "rad", 1, "nacelle yaw angle (clockwise seen from above, "
                           "the sense of the yaw error), with nacelle_yaw_input")


class BEMAero(Block):
    """Blade-element momentum aerodynamics with ECN dynamic inflow (hub wind input)."""

    per_blade_wind = False
    elastic = False
    feedthrough = frozenset({"hub_wind_speed_m_s", "rotor_speed_rad_s", "rotor_azimuth_rad",
                             "blade_pitch_rad", "yaw_error_rad", "nacelle_yaw_rad"})
    Params = BEMAeroParams
    output_kernel = K.bem_output
    update_kernel = K.bem_update
    update_reads_outputs = True

    def __init__(self, name, params, rate: int = 1, connect: dict | None = None) -> None:
        if isinstance(params, BEMAeroParams):       # input sizes depend on the parameters
            object.__setattr__(self, "params", params)
        if not self.params.nacelle_yaw_input:
            object.__setattr__(self, "feedthrough", type(self).feedthrough - {"nacelle_yaw_rad"})
        super().__init__(name, params, rate, connect)

    # ------------------------------------------------------------- signals
    def _extra_inputs(self) -> tuple:
        return ()

    @property
    def inputs(self):
        base = BLADE_WIND_INPUTS if self.per_blade_wind else HUB_WIND_INPUTS
        yaw = (NACELLE_YAW_INPUT,) if self.params.nacelle_yaw_input else ()
        return base + self._extra_inputs() + yaw

    def n_inputs(self) -> int:
        return int(sum(s.size for s in self.inputs))

    @property
    def outputs(self):
        n3 = 3 * self.params.n_elements
        return (
            Signal("aero_torque_n_m", "N*m", 1, "aerodynamic rotor torque about the shaft"),
            Signal("aero_thrust_n", "N", 1, "aerodynamic rotor thrust along the shaft"),
            Signal("aero_power_w", "W", 1, "aerodynamic power"),
            Signal("tip_speed_ratio", "-", 1, "tip-speed ratio Omega R / U"),
            Signal("power_coefficient", "-", 1, "rotor power coefficient"),
            Signal("thrust_coefficient", "-", 1, "rotor thrust coefficient"),
            Signal("bem_abnormal_elements", "-", 1, "number of elements with a state flag other than 0"),
            Signal("elem_normal_force_n_m", "N/m", n3, "normal (out-of-plane) force per unit span, downwind"),
            Signal("elem_lead_force_n_m", "N/m", n3, "lead force per unit span, direction of rotation"),
            Signal("elem_pitch_moment_n", "N*m/m", n3, "aerodynamic pitching moment per unit span, nose-down"),
            Signal("elem_aoa_rad", "rad", n3, "angle of attack"),
            Signal("elem_axial_induction", "-", n3, "local axial induction factor"),
            Signal("elem_cl", "-", n3, "lift coefficient"),
            Signal("elem_cd", "-", n3, "drag coefficient"),
            Signal("bem_state_flags", "-", n3, "BEM state per element (0 normal .. 5 degenerate)"),
            Signal("blade_root_moop_n_m", "N*m", 3, "aerodynamic out-of-plane root moment (RootMyc-like)"),
            Signal("blade_root_moip_n_m", "N*m", 3, "aerodynamic in-plane root moment (RootMxc-like)"),
            Signal("bem_work", "-", L.WORK_ROWS * self.params.n_elements,
                   "the rotor evaluation kept for the state update (internal: induction-ODE annulus "
                   "sums, element angle of attack and relative speed)"),
        )

    @property
    def states(self):
        n = self.params.n_elements
        st = (Signal("annulus_induction_speed_m_s", "m/s", n, "annulus-average axial induction speed"),)
        if self.params.unsteady_airfoil:
            n3 = 3 * n
            st += (Signal("ua_aoa_lag_1_rad", "rad", n3, "Kelvin-chain lag 1 of alpha - alpha0 (A1, b1)"),
                   Signal("ua_aoa_lag_2_rad", "rad", n3, "Kelvin-chain lag 2 of alpha - alpha0 (A2, b2)"),
                   Signal("ua_normal_coeff_lagged", "-", n3, "C_n' (potential C_n lagged by T_p)"),
                   Signal("ua_separation_point", "-", n3, "f'' (separation point lagged by T_f0)"),
                   Signal("ua_separation_point_chord", "-", n3, "f''_c (chordwise, lagged by T_f0)"))
        return st

    def n_outputs(self) -> int:  # instance-level: sizes depend on N
        return K.work_offset(self.params.n_elements) + L.WORK_ROWS * self.params.n_elements

    def n_states(self) -> int:
        n = self.params.n_elements
        return n * (1 + 3 * L.N_UA_STATES) if self.params.unsteady_airfoil else n

    # ------------------------------------------------------------- packing
    def pack_params(self) -> np.ndarray:
        p = self.params
        n = p.n_elements
        s = p.element_s_m
        R = p.tip_radius_m
        head = np.zeros(L.HEADER)
        head[L.P_N] = n
        head[L.P_B] = 3
        head[L.P_RHO] = p.air_density_kg_m3
        head[L.P_RTIP] = R
        head[L.P_RHUB] = p.hub_radius_m
        head[L.P_PRECONE] = p.precone_rad
        head[L.P_TILT] = p.tilt_rad
        head[L.P_DYN] = 1.0 if p.dynamic_inflow else 0.0
        head[L.P_OBL] = {"none": L.OBL_NONE, "glauert": L.OBL_GLAUERT, "schepers": L.OBL_SCHEPERS}[p.oblique_model]
        head[L.P_C1] = p.schepers_c1
        head[L.P_PSI1] = p.schepers_psi1_rad
        head[L.P_C2] = p.schepers_c2
        head[L.P_PSI2] = p.schepers_psi2_rad
        head[L.P_TIPLOSS] = 1.0 if p.tip_loss else 0.0
        head[L.P_HUBLOSS] = {"off": 0, "aerodyn": 1, "report": 2}[p.hub_loss]
        head[L.P_FIXIND] = 1.0 if p.fixed_inductions else 0.0
        head[L.P_AIDRAG] = 1.0 if p.drag_in_axial_induction else 0.0
        head[L.P_TIDRAG] = 1.0 if p.drag_in_tangential_induction else 0.0
        head[L.P_TANIND] = 1.0 if p.tangential_induction else 0.0
        head[L.P_WINDMODE] = 1.0 if self.per_blade_wind else 0.0
        head[L.P_NITER] = p.tangential_iterations
        head[L.P_RSWEPT] = R * np.cos(p.precone_rad)
        # annulus pair around 2/3 R (skew angle, eq. 5.70)
        x23 = 2.0 / 3.0 * R
        k23 = int(np.clip(np.searchsorted(s, x23) - 1, 0, n - 2))
        head[L.P_K23] = k23
        head[L.P_W23] = float(np.clip((x23 - s[k23]) / (s[k23 + 1] - s[k23]), 0.0, 1.0))
        head[L.P_NGRID] = int(p.aoa_grid_spec[6])
        head[L.P_SKEWMAX] = p.max_skew_rad
        head[L.P_SKEWMOM] = 1.0 if p.skewed_momentum == "glauert" else 0.0
        head[L.P_ELASTIC] = 1.0 if self.elastic else 0.0
        head[L.P_NACYAW] = 1.0 if p.nacelle_yaw_input else 0.0
        head[L.P_UA] = 1.0 if p.unsteady_airfoil else 0.0
        head[L.P_SOUND] = p.speed_of_sound_m_s
        head[L.P_UACUT] = p.ua_cutout_rad
        head[L.P_UAUMIN] = p.ua_min_speed_m_s
        head[L.P_SPEC:L.P_SPEC + 7] = p.aoa_grid_spec
        r = s * np.cos(p.precone_rad)
        arrays = [s, r, p.element_width_m, p.chord_m, p.twist_rad, K.fa_weighting(s / R),
                  3.0 * p.chord_m / (2.0 * np.pi * s), s - p.hub_radius_m,
                  np.zeros(n) if p.curve_angle_rad is None else p.curve_angle_rad]
        if p.unsteady_airfoil:
            ua = np.concatenate([p.ua_coefficients.ravel(), p.ua_enabled])
        else:
            ua = np.zeros(L.N_UA_ROWS * n)
        return np.concatenate([head, *arrays, p.polar_cl.ravel(), p.polar_cd.ravel(),
                               p.polar_cm.ravel(), ua]).astype(np.float64)

    def input_vector(self, wind_m_s, rotor_speed_rad_s, pitch_rad, yaw_error_rad=0.0,
                     azimuth_rad=0.0) -> np.ndarray:
        """The block's input vector u for an operating point (wind: scalar or 3 per blade)."""
        pitch = np.broadcast_to(np.asarray(pitch_rad, float), (3,))
        w = np.atleast_1d(np.asarray(wind_m_s, float))
        if self.per_blade_wind:
            w = np.broadcast_to(w, (3,))
        else:
            if w.size != 1:
                raise ValueError("hub-wind block: give one wind speed")
        u = [w, [rotor_speed_rad_s, azimuth_rad], pitch, [yaw_error_rad]]
        if self.elastic:      # blades at rest and straight, setting angle = pitch
            n = self.params.n_elements
            u += [np.zeros(6 * n), np.repeat(pitch, n), np.zeros(3 * n)]
        if self.params.nacelle_yaw_input:
            u += [[0.0]]
        return np.concatenate(u).astype(float)

    def equilibrium_state(self, u: np.ndarray, packed: np.ndarray | None = None) -> np.ndarray:
        """Induction state in equilibrium at inputs ``u`` (steady BEM start, then Newton on eq. 4.28)."""
        p = self.pack_params() if packed is None else packed
        n = self.params.n_elements
        x = np.zeros(self.n_states())
        x[:n] = K.quasi_steady_induction(x, u, p)
        if self.params.dynamic_inflow:
            xe, res, _ = K.bem_equilibrium(x, u, p, 60, 1e-10)
            if np.all(np.isfinite(xe)) and res <= 1e-6:
                x = xe
        if self.params.unsteady_airfoil:
            K.ua_steady_fill(x, u, p)       # unsteady-airfoil states at rest at this point
        return x

    def initial_state(self) -> np.ndarray:
        p = self.params
        wind = p.initial_wind_m_s
        if self.per_blade_wind:   # per-blade inputs are axial components (see bem.py)
            wind = wind * np.cos(p.initial_yaw_error_rad) * np.cos(p.tilt_rad)
        u = self.input_vector(wind, p.initial_rotor_speed_rad_s, p.initial_pitch_rad,
                              p.initial_yaw_error_rad, p.initial_azimuth_rad)
        return self.equilibrium_state(u)

    def evaluate(self, u: np.ndarray, x: np.ndarray | None = None, packed: np.ndarray | None = None) -> dict:
        """Outputs at inputs ``u`` and state ``x`` (the equilibrium state if None), by name."""
        p = self.pack_params() if packed is None else packed
        if x is None:
            x = self.equilibrium_state(u, p)
        y = np.zeros(self.n_outputs())
        K.bem_output(0.0, np.asarray(x, float), np.asarray(u, float), y, p)
        out, pos = {}, 0
        for sig in self.outputs:
            out[sig.name] = y[pos] if sig.size == 1 else y[pos:pos + sig.size].copy()
            pos += sig.size
        return out

    # ------------------------------------------------------------- factory
    @classmethod
    def elements_from_turbine(cls, turbine, n_elements: int = 14, layout: str = "structural",
                              polar_method: str = "linear") -> BladeElements:
        deck = turbine.deck
        return discretise_blade(blade_stations_from_deck(deck), polar_table_from_deck(deck, polar_method),
                                n_elements, layout, ua_from_deck(deck))

    @classmethod
    def from_turbine(cls, turbine, n_elements: int = 14, initial_wind: float = 11.4,
                     initial_rotor_speed: float | None = None, initial_pitch=0.0,
                     dynamic_inflow: bool = True, oblique_model: str = "schepers",
                     initial_yaw_error: float = 0.0, name: str = "aero", layout: str = "structural",
                     polar_method: str = "linear", connect: dict | None = None,
                     unsteady_airfoil: bool | None = None, curvature: bool | None = None,
                     **overrides) -> "BEMAero":
        """A block for ``turbine`` (a :class:`~wtsim.model.turbine.Turbine`).

        ``curvature``: cone the elements by the deck's blade curvature ``BlCrvAng``
        (:func:`curve_angle_from_deck`); None: on the flexible blades (:class:`BEMAeroElastic`,
        where it and the elastic bending slope make the blade's shape together, as in AeroDyn;
        also the structural model's working-point loads), off on the rigid ones, which stand for
        the blade in operation: a prebent blade is built to be bent straight by its loads (the
        NREL 2.8-MW tip, 2.5 m upwind, bends 4.4-7.3 m downwind from 7 m/s to rated; with the
        curvature the rigid model's region-2 power falls 1.5 % short of OpenFAST's flexible one).

        ``initial_rotor_speed`` defaults to the rated rotor speed of the process
        file; ``initial_pitch`` [rad] may be one value or three.  ``unsteady_airfoil``
        None follows the deck (AeroDyn ``UA_Mod`` > 0), and the deck's ``UAStartRad``/
        ``UAEndRad`` limit the elements taking part; ``TipLoss``, ``HubLoss``, ``TanInd``, ``AIDrag``
        and ``TIDrag`` are taken from the deck too (the loads always include drag).  Further :class:`BEMAeroParams`
        fields can be given as keyword arguments."""
        deck = turbine.deck
        if deck.n_blades != 3:
            raise ValueError("the BEM block models three-bladed rotors")
        el = cls.elements_from_turbine(turbine, n_elements, layout, polar_method)
        if initial_rotor_speed is None:
            op = turbine.process.operation
            initial_rotor_speed = op.rated_gen_speed_rad_s / deck.gearbox_ratio
        pitch = tuple(float(v) for v in np.broadcast_to(np.asarray(initial_pitch, float), (3,)))
        ad = deck.raw.get("AeroDyn", {})

        def flag(key, default):          # an AeroDyn switch as the deck sets it
            v = ad.get(key, default)
            return v if isinstance(v, bool) else str(v).strip('"').lower() in ("true", "t", "1")

        if unsteady_airfoil is None:
            unsteady_airfoil = int(ad.get("UA_Mod", ad.get("UAMod", 0)) or 0) > 0
        ua_on = el.ua_on.astype(float)
        rr = el.s_m / deck.tip_radius_m
        ua_on *= (rr >= float(ad.get("UAStartRad", 0.0) or 0.0)) & (rr <= float(ad.get("UAEndRad", 1.0) or 1.0))
        kw = dict(
            air_density_kg_m3=deck.air_density_kg_m3, tip_radius_m=deck.tip_radius_m,
            hub_radius_m=deck.hub_radius_m, precone_rad=deck.precone_rad, tilt_rad=-deck.shaft_tilt_rad,
            element_s_m=el.s_m, element_width_m=el.width_m, chord_m=el.chord_m, twist_rad=el.twist_rad,
            curve_angle_rad=curve_angle_from_deck(deck, el.s_m) if (cls.elastic if curvature is None
                                                                     else curvature) else None,
            polar_cl=el.cl, polar_cd=el.cd, polar_cm=el.cm,
            aoa_grid_spec=tuple(float(v) for v in el.table.grid.spec),
            dynamic_inflow=dynamic_inflow, oblique_model=oblique_model,
            initial_wind_m_s=initial_wind, initial_rotor_speed_rad_s=initial_rotor_speed,
            initial_pitch_rad=pitch, initial_yaw_error_rad=initial_yaw_error,
            unsteady_airfoil=bool(unsteady_airfoil), ua_coefficients=el.ua, ua_enabled=ua_on,
            speed_of_sound_m_s=float(ad.get("SpdSound", 335.0) or 335.0),
            tip_loss=flag("TipLoss", True), hub_loss="aerodyn" if flag("HubLoss", True) else "off",
            tangential_induction=flag("TanInd", True),
            drag_in_axial_induction=flag("AIDrag", True), drag_in_tangential_induction=flag("TIDrag", True))
        kw.update(overrides)
        return cls(name, BEMAeroParams(**kw), connect=connect)


def curve_angle_from_deck(deck, s_m) -> np.ndarray | None:
    """AeroDyn's blade curvature angle ``BlCrvAng`` at the elements (distance ``s_m`` from the apex),
    or None for a straight blade.  AeroDyn orients each node's BEM by the node's own frame, which
    the curvature tilts out of plane (BEM_Mod 1: the frame without sweep, pitch and twist), so the
    node's cone is precone + BlCrvAng + elastic slope; the prebend offset ``BlCrvAC`` itself (the
    radius changes by BlCrvAC sin(precone), centimetres) is left out."""
    bl = deck.raw.get("AeroDynBlade")
    if isinstance(bl, list):
        bl = bl[0] if bl else None
    if not bl or "BlCrvAng" not in bl:
        return None
    ang = np.radians(np.asarray(bl["BlCrvAng"], float))
    if not np.any(ang != 0.0):
        return None
    return np.interp(np.asarray(s_m, float) - float(deck.hub_radius_m), np.asarray(bl["BlSpn"], float), ang)


class BEMAeroPerBlade(BEMAero):
    """As :class:`BEMAero`, driven by blade-effective wind speeds (3) instead of the hub wind."""

    per_blade_wind = True
    feedthrough = frozenset({"blade_wind_speed_m_s", "rotor_speed_rad_s", "rotor_azimuth_rad",
                             "blade_pitch_rad", "yaw_error_rad", "nacelle_yaw_rad"})


class _ElasticInputs:
    """Flexible-blade inputs (mixin): the element structural velocities, setting angles and
    elastic cone angles of the structural model (:class:`~wtsim.dynamics.structure.structure_block.LinearStructure`,
    same element layout and N) enter the relative flow and the angle of attack (eq. 4.34).
    ``blade_pitch_rad`` stays an input but is not used: the pitch comes with the setting
    angles."""

    elastic = True
    _extra = ("elem_normal_speed_m_s", "elem_lead_speed_m_s", "elem_setting_angle_rad", "elem_cone_angle_rad")

    def _extra_inputs(self) -> tuple:
        n3 = 3 * self.params.n_elements
        return (
            Signal("elem_normal_speed_m_s", "m/s", n3, "structural element speed out of plane, downwind"),
            Signal("elem_lead_speed_m_s", "m/s", n3, "structural element speed in the direction of rotation"),
            Signal("elem_setting_angle_rad", "rad", n3, "pitch + elastic torsion at the element (to feather)"),
            Signal("elem_cone_angle_rad", "rad", n3, "elastic cone of the element (out-of-plane bending slope, "
                   "downwind), added to the precone"),
        )


class BEMAeroElastic(_ElasticInputs, BEMAeroPerBlade):
    """:class:`BEMAeroPerBlade` on flexible blades (see :class:`_ElasticInputs`)."""

    feedthrough = BEMAeroPerBlade.feedthrough | set(_ElasticInputs._extra)


class BEMAeroElasticHub(_ElasticInputs, BEMAero):
    """:class:`BEMAero` (one hub wind for all blades) on flexible blades."""

    feedthrough = BEMAero.feedthrough | set(_ElasticInputs._extra)


# ------------------------------------------------------------------ benchmark
@njit(cache=True)
def _bench_loop(n, x, u, y, p, dt):
    for i in range(n):
        u[2] = (u[2] + 0.0127) % (2.0 * np.pi)
        K.bem_output(0.0, x, u, y, p)
        K.bem_update(0.0, dt, x, u, p, y)


def bench_aero_update(turbine, n: int = 20000, n_elements: int = 14) -> float:
    """Microseconds per aero step of :class:`BEMAero` (output kernel + update kernel:
    3 blades x ``n_elements`` elements including the induction ODE step), called
    from compiled code as the scheduler does; ``turbine`` (a Turbine; the NREL 5-MW in the
    benchmarks) at 11.4 m/s, 12.1 rpm, 5 deg yaw error (so the skew terms are exercised),
    rotating azimuth."""
    blk = BEMAero.from_turbine(turbine, n_elements=n_elements)
    p = blk.pack_params()
    u = blk.input_vector(11.4, 1.2671, 0.0, np.radians(5.0), 0.3)
    x = blk.equilibrium_state(u, p)
    y = np.zeros(blk.n_outputs())
    _bench_loop(10, x, u, y, p, 0.01)
    best = np.inf
    reps = 20          # best of 20 short runs: robust against other load on the machine
    m = max(1, n // reps)
    for _ in range(reps):
        t0 = time.perf_counter()
        _bench_loop(m, x, u, y, p, 0.01)
        best = min(best, (time.perf_counter() - t0) / m)
    return 1e6 * best
