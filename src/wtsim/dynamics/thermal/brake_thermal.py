"""Brake-disc thermic model: two storages with the design-point parameter
derivation (report 4.4, brake system, eqs 4.60-4.68).

Outer ring (braking track, = lining temperature) o and inner ring i of the disc,
surrounding s = nacelle interior::

    C_o dtheta_o/dt = Q_brk,loss - Q_os - Q_oi,   C_i dtheta_i/dt = Q_oi - Q_is        (4.60)
    Q_oi = G_oi (theta_o - theta_i), Q_os = G_os (theta_o - theta_s), Q_is = G_is (theta_i - theta_s)

Design derivation.  With G_o = G_os + G_oi, tau_o = C_o/G_o, the direct response
of the outer ring to the braking power is first order, H = 1/(G_o (1 + tau_o s))
(4.61, 4.62).  Braking at the design torque from the design speed decelerates the
drive train linearly in t_brk = J Omega_dsgn / T_dsgn, so the power falls as a ramp
Q(t) = Q_0 (1 - alpha t), alpha = 1/t_brk (the report's "inverse talud", 4.63).  The
response has its maximum at (4.64, 4.65)::

    t_max = tau_o ln(1 + 1/(alpha tau_o))
    dtheta_o,max = (Q_0 tau_o / C_o) (1 - alpha tau_o ln(1 + 1/(alpha tau_o)))

(the standard closed form; the transcription is garbled), which rises
monotonically with tau_o from 0 to the adiabatic limit Q_0 t_brk / (2 C_o); tau_o is
found from the design maximum by bisection.  Then (4.66-4.68) C = c m,
G_o = C_o/tau_o, G_os = f_os G_o, G_oi = (1 - f_os) G_o,
G_is = f_is G_oi / (1 - f_is) (f_is = G_is / G_i).  Because the first-order
estimate neglects the inner ring's feedback, the report then iterates: G_o (the
fractions kept) is corrected by a secant iteration on the maximum of the full
two-storage response until it equals the design maximum (relative 1e-6).

References: report 4.4 (brake); T.P. Newcomb, R.T. Spurr, "Braking of Road
Vehicles", 1967, ch. 8 (disc temperatures under ramp heat input); R. Limpert,
"Brake Design and Safety", 3rd ed., SAE 2011, ch. 3.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numba import njit
from pydantic import Field

from wtsim.devices.params import BrakeThermalSpec
from wtsim.numerics.thermal_network import BuiltNetwork, ThermalNetwork, network_block_update, network_state_size
from wtsim.sim.block import Block, Params, Signal


@dataclass(frozen=True)
class BrakeThermalConstants:
    network: BuiltNetwork
    c_o: float
    c_i: float
    g_os: float
    g_oi: float
    g_is: float
    tau_o_first_order_s: float
    braking_power_w: float
    braking_time_s: float
    iterations: int


def first_order_max_rise(tau, q0, c_o, alpha):
    """Eq 4.65: maximum outer-ring rise of the first-order model [K]."""
    at = alpha * tau
    return q0 * tau / c_o * (1.0 - at * np.log1p(1.0 / at))


def brake_network(c_o, c_i, g_os, g_oi, g_is) -> BuiltNetwork:
    net = ThermalNetwork(["outer", "inner"], ["q_brake", "sur"], outputs=["to_surrounding"])
    net.capacity_of("outer", c_o)
    net.capacity_of("inner", c_i)
    net.heat("outer", {"q_brake": 1.0})
    net.conductance("outer", "inner", g_oi)
    a = net.conductance("outer", "sur", g_os)
    b = net.conductance("inner", "sur", g_is)
    t = dict(a)
    for k, v in b.items():
        t[k] = t.get(k, 0.0) + v
    net.output("to_surrounding", t)
    return net.build()


def ramp_response_max(net: BuiltNetwork, q0: float, t_brk: float, n: int = 4000) -> float:
    """Maximum outer-ring rise of the full network under Q(t) = q0 (1 - t/t_brk),
    exact for a piecewise-linear input (first-order hold), from rest at theta_s = 0."""
    a, b = net.matrices([])
    h = t_brk / n
    nn = a.shape[0]
    # augmented system for exact first-order-hold: states theta, q, dq/dt
    big = np.zeros((nn + 2, nn + 2))
    big[:nn, :nn] = a
    big[:nn, nn] = b[:, 0]
    big[nn, nn + 1] = 1.0
    e = scipy.linalg.expm(big * h)
    z = np.zeros(nn + 2)
    z[nn], z[nn + 1] = q0, -q0 / t_brk
    best = 0.0
    for _ in range(n):
        z = e @ z
        best = max(best, z[0])
    # after standstill the outer ring only cools: the maximum is within the braking
    return best


def derive_brake_thermal(spec: BrakeThermalSpec, design_torque_n_m: float, hss_inertia_kg_m2: float,
                         iterate: bool = True) -> BrakeThermalConstants:
    """Eqs 4.63-4.68 and the report's correcting iteration."""
    om = spec.design_speed_rad_s
    q0 = design_torque_n_m * om
    t_brk = hss_inertia_kg_m2 * om / design_torque_n_m
    alpha = 1.0 / t_brk
    c_o = spec.outer_ring.mass_kg * spec.outer_ring.specific_heat_j_kg_k
    c_i = spec.inner_ring.mass_kg * spec.inner_ring.specific_heat_j_kg_k
    target = spec.design_max_outer_rise_k
    adiabatic = q0 * t_brk / (2.0 * c_o)
    if not target < adiabatic:
        raise ValueError(f"brake thermal: design rise {target:.1f} K is not below the adiabatic rise "
                         f"{adiabatic:.1f} K of the outer ring (E = {q0 * t_brk / 2:.3g} J); "
                         "enlarge the outer ring")
    lo, hi = 1e-6 * t_brk, 1e9 * t_brk
    for _ in range(200):
        mid = np.sqrt(lo * hi)
        if first_order_max_rise(mid, q0, c_o, alpha) < target:
            lo = mid
        else:
            hi = mid
    tau = np.sqrt(lo * hi)
    f_os, f_is = spec.outer_to_surrounding_fraction, spec.inner_to_surrounding_fraction

    def build(g_o):
        g_os, g_oi = f_os * g_o, (1.0 - f_os) * g_o
        g_is = f_is * g_oi / (1.0 - f_is)
        return brake_network(c_o, c_i, g_os, g_oi, g_is), (g_os, g_oi, g_is)

    g_o = c_o / tau
    it = 0
    if iterate:
        # secant on log G_o: the full model's maximum falls as G_o rises
        def err(lg):
            return ramp_response_max(build(np.exp(lg))[0], q0, t_brk) / target - 1.0
        x0, x1 = np.log(g_o), np.log(g_o) - 0.1
        f0, f1 = err(x0), err(x1)
        while abs(f1) > 1e-6 and it < 50:
            x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
            x0, f0, x1 = x1, f1, x2
            f1 = err(x1)
            it += 1
        if abs(f1) > 1e-6:
            raise ValueError("brake thermal: the design iteration did not converge")
        g_o = np.exp(x1)
    net, (g_os, g_oi, g_is) = build(g_o)
    return BrakeThermalConstants(net, c_o, c_i, g_os, g_oi, g_is, tau, q0, t_brk, it)


class BrakeThermalParams(Params):
    spec: BrakeThermalSpec
    design_torque_n_m: float = Field(gt=0, description="T_brk^dsgn of the brake [N m]")
    hss_inertia_kg_m2: float = Field(gt=0, description="HSS-equivalent drive-train inertia [kg m^2]")
    step_s: float = Field(gt=0, description="base step [s]")
    initial_temp_k: float = Field(gt=200, lt=500, description="initial disc temperature [K]")


_NS = network_state_size(2, 2, 0)


@njit(cache=True)
def brake_thermal_update(t, dt, x, u, p):
    network_block_update(x, dt, u, np.zeros(0), p)


@njit(cache=True)
def brake_thermal_output(t, x, u, y, p):
    y[0] = x[0]
    y[1] = x[1]
    y[2] = x[_NS]


class BrakeThermal(Block):
    """Brake disc outer (lining) and inner ring temperatures (4.60-4.68)."""

    inputs = (
        Signal("hss_brake_heat_w", "W", 1, "braking power dissipated in the disc"),
        Signal("nacelle_temp_k", "K", 1, "nacelle interior temperature"),
    )
    outputs = (
        Signal("brake_disc_outer_temp_k", "K", 1, "braking track = lining temperature"),
        Signal("brake_disc_inner_temp_k", "K", 1, "inner ring temperature"),
        Signal("brake_heat_to_nacelle_w", "W", 1, "heat from the disc to the nacelle"),
    )
    Params = BrakeThermalParams
    output_kernel = brake_thermal_output
    update_kernel = brake_thermal_update

    @property
    def constants(self) -> BrakeThermalConstants:
        s = self.params
        return derive_brake_thermal(s.spec, s.design_torque_n_m, s.hss_inertia_kg_m2)

    @property
    def states(self):
        return (Signal("temperatures_k", "K", 2), Signal("cache", "-", _NS - 2), Signal("heat_w", "W", 1))

    def n_states(self) -> int:
        return _NS + 1

    def pack_params(self) -> np.ndarray:
        return self.constants.network.pack(self.params.step_s * self.rate)

    def initial_state(self) -> np.ndarray:
        t0 = self.params.initial_temp_k
        x = self.constants.network.initial_state([t0, t0], self.params.step_s * self.rate, [])
        return np.concatenate([x, [0.0]])
