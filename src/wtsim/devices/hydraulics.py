"""Hydraulic parts: capacitors, resistances, valves with hysteresis and finite
switching time, pressure switch; the single-capacitor circulation circuit and the
two-storage brake circuit (report sections 2.2 "fluid flow", 3.2, 3.3, 3.4, 3.5).

Modelling approach of the report: pressure dynamics are first-order hydraulic
capacitors (storages) ``C dp/dt = sum of flows``; tubes, filters, heat exchangers
and valves are hydraulic resistances (conductances G = 1/R); valves are
discontinuous elements with hysteresis (to avoid shuttling) and a finite
switching time.

Single-capacitor circulation (gearbox oil 3.21-3.25, generator water 3.40-3.44)::

    C_sys dp/dt = phi_pmp(p, Omega) - p / R_sys - phi_0(p)                        (3.22, 3.41)
    phi_0(p)    = max(0, phi_rat (1 - p / p_0))     pre-pressure leakage
    C_sys       = tau_sys / R_sys,rat,   R_sys,rat = p_rat / phi_rat              (3.23-3.25)

The report calls the system characteristic "square" in 3.1.2 but writes and
derives it linearly (R = p/phi, eqs 3.22/3.23, "linear model of the system
load"); the linear form is used.  Pressure is gauge pressure and cannot fall
below zero (open system: the leakage stops at an empty line).

Two-storage brake circuit (yaw 3.52-3.58, HSS brake 3.63-3.69)::

    C_p dp_p/dt = phi_pmp - G_pl p_p - phi_po - phi_uv
    phi_po      = min(phi_po,max, d_po G_po p_p)           overpressure valve, d_po with hysteresis (3.53)
    phi_uv      = min(phi_uv,max, max(0, G_uv (p_p - p_s - p_uv^0)))    unidirectional valve (3.54)
    C_s dp_s/dt = phi_uv - G_sl p_s - phi_sv
    phi_sv      = min(phi_sv,max, x_sv G_sv p_s)            control valve, position x_sv (3.55)
    G_pl = phi_pl/p_rat, G_sl = phi_sl/(p_rat - p_uv), G_uv = (phi_rat - phi_pl)/p_uv,
    G_po = phi_po/p_rat, C_p = tau_p G_pl, C_s = tau_s G_sl                      (3.56)

(the transcription drops p_s from phi_sv in eq 3.55; a valve flow proportional to
the pressure across it is used.)  The control valve moves between closed and open
at a finite rate (switching time); G_sv is set by the device from its release or
apply time.  The stationary equilibrium of a continuously running pump (eqs
3.57/3.58) is :func:`two_storage_equilibrium_closed_form`.

Numerics: both circuits are stiff (small pump-side capacitors, the pump curve's
infinite slope at shut-off), so every step is backward Euler.  Each storage
balance is monotone in its own pressure and solved by a bracketed Illinois
iteration; in the two-storage circuit the system side is eliminated for a given
pump-side pressure, which leaves one increasing residual (exact coupling, also in
the steady-state limit).  The iteration starts by bracketing the pressure before the
step (a quiet circuit's root lies next to it); a stopped pump's side otherwise cost
some 90 residuals a step, its shut-off pressure near zero on the pump curve's
infinite slope.  Switch states (relief hysteresis, valve position) are held over a
step.

References: report 2.2 and 3.1-3.5; H.E. Merritt, "Hydraulic Control Systems",
Wiley 1967, ch. 3-5 (lumped hydraulic capacitance and orifice/laminar
resistances).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from wtsim.devices.params import CircuitSpec, PumpSpec, TwoStorageSpec
from wtsim.devices.pump import PumpConstants, pump_flow

# --------------------------------------------------------------------------- switches and valves


@njit(cache=True, inline="always")
def hysteresis(x, state, lo, hi):
    """Two-level switch: 1 above ``hi``, 0 below ``lo``, else the previous state."""
    if x > hi:
        return 1.0
    if x < lo:
        return 0.0
    return state


@njit(cache=True, inline="always")
def pressure_switch(p, state, p_on, p_off):
    """Pump demand of a pressure switch: 1 (run) once p < p_on, 0 (stop) once p > p_off."""
    if p < p_on:
        return 1.0
    if p > p_off:
        return 0.0
    return state


@njit(cache=True, inline="always")
def valve_travel(position, command, switch_time, h, lo, hi):
    """Output-limited integrator: the valve moves toward ``command`` at the rate
    (hi - lo) / switch_time and stays within [lo, hi] (finite switching time)."""
    rate = (hi - lo) / switch_time
    if command > position:
        position = min(command, position + rate * h)
    elif command < position:
        position = max(command, position - rate * h)
    if position > hi:
        position = hi
    elif position < lo:
        position = lo
    return position


@njit(cache=True, inline="always")
def pre_pressure_leak(p, phi_rat, p0):
    """phi_0 of eqs 3.22/3.41: full leakage at zero pressure, none above p_0."""
    if p0 <= 0.0:
        return 0.0
    v = phi_rat * (1.0 - p / p0)
    return v if v > 0.0 else 0.0


@njit(cache=True, inline="always")
def check_valve_flow(dp, g, p_open, phi_max):
    """Unidirectional valve, eq 3.54."""
    v = g * (dp - p_open)
    if v < 0.0:
        return 0.0
    return v if v < phi_max else phi_max


@njit(cache=True, inline="always")
def limited_flow(g_open, p, phi_max):
    """Valve flow min(phi_max, G p) for p >= 0 (relief and control valves)."""
    v = g_open * p
    if v < 0.0:
        return 0.0
    return v if v < phi_max else phi_max


# --------------------------------------------------------------------------- scalar monotone solver

@njit(cache=True, inline="always")
def _resid_pump_side(x, a, pump):
    """Two-storage pump-side balance for a given system pressure:
    a = TS layout + [p_pn, p_s, h, omega, d_po, ...]."""
    return (a[TS_CP] / a[TS_N + 2] * (x - a[TS_N]) - pump_flow(x, a[TS_N + 3], pump)
            + a[TS_GPL] * x + limited_flow(a[TS_N + 4] * a[TS_GPO], x, a[TS_POMAX])
            + check_valve_flow(x - a[TS_N + 1], a[TS_GUV], a[TS_P0UV], a[TS_UVMAX]))


@njit(cache=True, inline="always")
def _resid(kind, x, a, pump, b):
    if kind == 0:
        # single circuit: a = [p_n, C/h, R, phi0_rat, p0, omega]
        return (a[1] * (x - a[0]) - pump_flow(x, a[5], pump) + x / a[2]
                + pre_pressure_leak(x, a[3], a[4]))
    # kind 2: two-storage pump side with the system pressure eliminated (it follows the
    # pump-side pressure through _system_pressure on ``b``): a = TS layout + [p_pn, (p_s,
    # written here), h, omega, d_po, p_sn, valve_pos]
    a[TS_N + 1] = _system_pressure(x, a[TS_N + 5], a[TS_N + 2], a[TS_N + 6], b, pump)
    return _resid_pump_side(x, a, pump)


@njit(cache=True)
def _solve(kind, lo, hi, a, pump, b, tol, guess):
    """Root of the increasing residual ``kind`` on [lo, hi] (Illinois / regula falsi),
    to a bracket of ``tol`` (abs(hi) + 1); ``hi`` is doubled until it brackets.

    ``guess`` (the pressure before the step) is bracketed first, in steps growing by 8
    from the tolerance (or 1e-6 |guess|): a quiet circuit's root lies next to it.  From
    the whole [0, hi] the iteration took some 90 residuals where a stopped pump's
    shut-off pressure lies near zero on the pump curve's infinite slope."""
    flo = _resid(kind, lo, a, pump, b)
    if flo >= 0.0:
        return lo
    fhi = 0.0
    have_hi = False
    if lo < guess < hi:
        fg = _resid(kind, guess, a, pump, b)
        if fg == 0.0:
            return guess
        # step away from the guess towards the root (up if the residual there is negative)
        # until the residual changes sign; each point narrows the bracket on its side
        up = fg < 0.0
        if up:
            lo, flo = guess, fg
        else:
            hi, fhi, have_hi = guess, fg, True
        d = max(1e-6 * abs(guess), 0.5 * tol * (abs(guess) + 1.0))
        for _ in range(24):
            x = guess + d if up else guess - d
            if x >= hi or x <= lo:
                break
            fx = _resid(kind, x, a, pump, b)
            if fx == 0.0:
                return x
            if fx > 0.0:
                hi, fhi, have_hi = x, fx, True
            else:
                lo, flo = x, fx
            if (fx > 0.0) == up:
                break                      # the sign changed: bracketed
            d *= 8.0
        if have_hi and hi - lo <= tol * (abs(hi) + 1.0):
            return lo - flo * (hi - lo) / (fhi - flo)
    if not have_hi:
        fhi = _resid(kind, hi, a, pump, b)
        k = 0
        while fhi <= 0.0 and k < 60:
            hi = 2.0 * hi + 1.0
            fhi = _resid(kind, hi, a, pump, b)
            k += 1
    side = 0
    x = lo
    for _ in range(200):
        x = (lo * fhi - hi * flo) / (fhi - flo)
        if not (lo < x < hi):
            x = 0.5 * (lo + hi)
        fx = _resid(kind, x, a, pump, b)
        if fx == 0.0:
            return x
        if fx < 0.0:
            lo, flo = x, fx
            if side == -1:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = x, fx
            if side == 1:
                flo *= 0.5
            side = 1
        if hi - lo <= tol * (abs(hi) + 1.0):
            break
    return x


# --------------------------------------------------------------------------- single-capacitor circuit

@dataclass(frozen=True)
class CircuitConstants:
    resistance_rat_pa_s_m3: float
    capacity_m3_pa: float
    leak_flow_m3_s: float
    pre_pressure_pa: float


def derive_circuit(spec: CircuitSpec, pump: PumpConstants) -> CircuitConstants:
    """Eqs 3.23 and 3.25 (3.42, 3.44): R_sys,rat = p_rat/phi_rat, C = tau/R."""
    r = pump.rated_pressure_pa / pump.rated_flow_m3_s
    if spec.pre_pressure_pa >= pump.rated_pressure_pa:
        raise ValueError("circuit.pre_pressure_pa must be below the pump's rated pressure")
    return CircuitConstants(r, spec.tau_s / r, pump.rated_flow_m3_s, spec.pre_pressure_pa)


@njit(cache=True)
def circuit_pressure_step(p, h, capacity, resistance, leak_flow, pre_pressure, omega, pump):
    """Backward-Euler step of eq 3.22 for the pump pressure; returns p(t + h)."""
    a = np.empty(6)
    a[0] = p
    a[1] = capacity / h
    a[2] = resistance
    a[3] = leak_flow
    a[4] = pre_pressure
    a[5] = omega
    r = omega / pump[2]
    hi = max(p, pump[1] * r * r, pre_pressure) + 1.0
    return _solve(0, 0.0, hi, a, pump, a, 1e-12, p)


def circuit_working_point(omega: float, resistance: float, leak_flow: float, pre_pressure: float,
                          pump: np.ndarray) -> tuple[float, float]:
    """Stationary (p, phi_sys) of pump and system at speed ``omega`` (C dp/dt = 0)."""
    p = circuit_pressure_step(0.0, 1e30, 1.0, resistance, leak_flow, pre_pressure, omega, pump)
    return p, p / resistance


# --------------------------------------------------------------------------- two-storage circuit

(TS_GPL, TS_GSL, TS_GUV, TS_GPO, TS_GSV, TS_CP, TS_CS, TS_P0UV, TS_UVMAX, TS_POMAX, TS_SVMAX,
 TS_RELIEF_SW, TS_RELIEF_HYS, TS_VALVE_TIME) = range(14)
TS_N = 14


@dataclass(frozen=True)
class TwoStorageConstants:
    g_pl: float
    g_sl: float
    g_uv: float
    g_po: float
    g_sv: float
    c_p: float
    c_s: float
    p0_uv: float
    uv_max: float
    po_max: float
    sv_max: float
    relief_switch_pa: float
    relief_hysteresis_pa: float
    valve_switch_time_s: float
    rated_system_pressure_pa: float

    def array(self) -> np.ndarray:
        return np.array([self.g_pl, self.g_sl, self.g_uv, self.g_po, self.g_sv, self.c_p, self.c_s,
                         self.p0_uv, self.uv_max, self.po_max, self.sv_max, self.relief_switch_pa,
                         self.relief_hysteresis_pa, self.valve_switch_time_s])


def derive_two_storage(spec: TwoStorageSpec, pump: PumpSpec, g_sv: float) -> TwoStorageConstants:
    """Eq 3.56 / 3.67.  ``g_sv`` (control valve) comes from the device's timing."""
    p_rat = pump.rated_pressure_pa
    p_uv = spec.rated_check_valve_drop_pa
    g_pl = spec.pump_leakage_m3_s / p_rat
    g_sl = spec.system_leakage_m3_s / (p_rat - p_uv)
    g_uv = (pump.rated_flow_m3_s - spec.pump_leakage_m3_s) / p_uv
    g_po = spec.relief_rated_flow_m3_s / p_rat
    return TwoStorageConstants(g_pl, g_sl, g_uv, g_po, g_sv, spec.tau_pump_side_s * g_pl,
                               spec.tau_system_side_s * g_sl, spec.check_valve_opening_pa,
                               spec.check_valve_max_flow_m3_s, spec.relief_max_flow_m3_s,
                               spec.control_valve_max_flow_m3_s, spec.relief_switch_pa,
                               spec.relief_hysteresis_pa, spec.control_valve_switch_time_s, p_rat - p_uv)


def system_capacity_from_spec(spec: TwoStorageSpec, pump: PumpSpec) -> tuple[float, float]:
    """(C_s, G_sl) of eq 3.56, needed by the devices to size their control valve."""
    g_sl = spec.system_leakage_m3_s / (pump.rated_pressure_pa - spec.rated_check_valve_drop_pa)
    return spec.tau_system_side_s * g_sl, g_sl


@njit(cache=True, inline="always")
def _sys_resid(ps, p_p, p_sn, h, valve_pos, a):
    return (a[TS_CS] / h * (ps - p_sn) - check_valve_flow(p_p - ps, a[TS_GUV], a[TS_P0UV], a[TS_UVMAX])
            + a[TS_GSL] * ps + limited_flow(valve_pos * a[TS_GSV], ps, a[TS_SVMAX]))


@njit(cache=True)
def _system_pressure(p_p, p_sn, h, valve_pos, a, pump):
    """Backward-Euler system-side pressure for a given pump-side pressure.

    The residual is increasing and piecewise linear in p_s (check-valve and
    control-valve flows are clipped linear functions), so the root is found exactly
    on the bracketing linear piece between its breakpoints."""
    hi = max(p_sn, p_p) + 1.0
    r0 = _sys_resid(0.0, p_p, p_sn, h, valve_pos, a)
    if r0 >= 0.0:
        return 0.0
    # the breakpoints inside (0, hi) in increasing order (three at most), then hi: as
    # scalars (no allocation or sort: this runs in every residual of the pump-side solve)
    g = valve_pos * a[TS_GSV]
    v1 = p_p - a[TS_P0UV] - a[TS_UVMAX] / a[TS_GUV]
    v2 = p_p - a[TS_P0UV]
    v3 = a[TS_SVMAX] / g if g > 0.0 else -1.0
    b1 = v1 if 0.0 < v1 < hi else hi
    b2 = v2 if 0.0 < v2 < hi else hi
    b3 = v3 if 0.0 < v3 < hi else hi
    if b1 > b2:
        b1, b2 = b2, b1
    if b2 > b3:
        b2, b3 = b3, b2
    if b1 > b2:
        b1, b2 = b2, b1
    lo, rlo = 0.0, r0
    for i in range(4):
        x = b1 if i == 0 else (b2 if i == 1 else (b3 if i == 2 else hi))
        if i > 0 and x <= lo:
            continue                      # a repeated breakpoint, or hi again
        rx = _sys_resid(x, p_p, p_sn, h, valve_pos, a)
        if rx >= 0.0:
            return lo - rlo * (x - lo) / (rx - rlo)
        lo, rlo = x, rx
    return lo


@njit(cache=True)
def _pump_side_pressure(p_p, p_s, h, omega, pump, ts, relief, valve_pos, a, b):
    """Backward-Euler pump-side pressure for a held relief-valve opening (the residual
    with the system pressure eliminated, :func:`_resid` kind 2)."""
    r = omega / pump[2]
    hi = max(p_p, pump[1] * r * r, p_s + ts[TS_P0UV]) + 1.0
    a[TS_N] = p_p
    a[TS_N + 2] = h
    a[TS_N + 3] = omega
    a[TS_N + 4] = relief
    a[TS_N + 5] = p_s
    a[TS_N + 6] = valve_pos
    return _solve(2, 0.0, hi, a, pump, b, 1e-11, p_p)


@njit(cache=True)
def two_storage_step(p_p, p_s, h, omega, pump, ts, relief_state, valve_pos, out):
    """Backward-Euler step of eqs 3.52-3.55.

    The system-side pressure is eliminated (its balance is monotone in p_s for a
    given p_p), which leaves one increasing residual in p_p, solved by a bracketed
    Illinois iteration.  The overpressure valve keeps its hysteresis state (3.53)
    but is resolved within the step: if the held state gives a pressure outside
    the band the other state is tried; if neither is consistent the valve would
    shuttle faster than the step, and its time-averaged effect is used -- the
    pump-side pressure held at the switch level with the relief flow that
    balances the storage.  ``out`` receives [p_p, p_s, phi_pmp, phi_uv, phi_po,
    phi_sv, phi_pl, phi_sl].  Returns the relief state after the step.
    """
    a = np.empty(TS_N + 7)
    b = np.empty(TS_N + 7)
    for i in range(TS_N):
        a[i] = ts[i]
        b[i] = ts[i]
    sw, hys = ts[TS_RELIEF_SW], ts[TS_RELIEF_HYS]
    state = relief_state
    pp = _pump_side_pressure(p_p, p_s, h, omega, pump, ts, state, valve_pos, a, b)
    shuttle = False
    if state < 0.5 and pp > sw + hys:
        pp1 = _pump_side_pressure(p_p, p_s, h, omega, pump, ts, 1.0, valve_pos, a, b)
        state = 1.0
        if pp1 < sw - hys:
            shuttle = True
        else:
            pp = pp1
    elif state >= 0.5 and pp < sw - hys:
        pp0 = _pump_side_pressure(p_p, p_s, h, omega, pump, ts, 0.0, valve_pos, a, b)
        if pp0 > sw + hys:
            shuttle = True
        else:
            pp = pp0
            state = 0.0
    if shuttle:
        pp = sw
    ps = _system_pressure(pp, p_s, h, valve_pos, b, pump)
    out[0] = pp
    out[1] = ps
    out[2] = pump_flow(pp, omega, pump)
    out[3] = check_valve_flow(pp - ps, ts[TS_GUV], ts[TS_P0UV], ts[TS_UVMAX])
    out[6] = ts[TS_GPL] * pp
    if shuttle:
        out[4] = out[2] - out[6] - out[3] - ts[TS_CP] * (pp - p_p) / h
    else:
        out[4] = limited_flow(state * ts[TS_GPO], pp, ts[TS_POMAX])
    out[5] = limited_flow(valve_pos * ts[TS_GSV], ps, ts[TS_SVMAX])
    out[7] = ts[TS_GSL] * ps
    return hysteresis(pp, state, sw - hys, sw + hys)


def two_storage_equilibrium(ts: TwoStorageConstants, pump: np.ndarray, omega: float) -> tuple[float, float, float]:
    """Stationary (p_pmp, p_sys, phi_pmp) of a continuously running pump, relief and
    control valve closed (numerically: a backward-Euler step of infinite length)."""
    out = np.zeros(8)
    a = ts.array()
    a[TS_RELIEF_SW] = 1e300                     # relief valve out of action
    two_storage_step(0.0, 0.0, 1e30, omega, pump, a, 0.0, 0.0, out)
    return out[0], out[1], out[2]


def two_storage_equilibrium_closed_form(ts: TwoStorageConstants, pump: PumpConstants,
                                        omega: float) -> tuple[float, float, float]:
    """Eqs 3.57/3.58 (p_uv^0 = 0, check valve unsaturated): p_pmp = K_a phi with
    K_a = R_p (1 + G_uv R_s) / (1 + G_uv (R_p + R_s)) on the pump curve."""
    rp, rs = 1.0 / ts.g_pl, 1.0 / ts.g_sl
    ka = rp * (1 + ts.g_uv * rs) / (1 + ts.g_uv * (rp + rs))
    k1, k3 = pump.k1_pa_s2_m6, pump.k2_pa / pump.omega_rat_rad_s ** 2
    phi = (ka - np.sqrt(ka * ka - 4 * k1 * k3 * omega ** 2)) / (2 * k1)
    p = ka * phi
    return p, ts.g_uv * rs / (1 + ts.g_uv * rs) * p, phi
