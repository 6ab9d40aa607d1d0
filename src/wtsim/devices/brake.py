"""Fail-safe hydraulic disc brake on the high-speed shaft (report section 3.5,
eqs 3.62-3.71).

An on/off grid-fed induction motor (:mod:`~wtsim.devices.motor`) drives the oil
pump (:mod:`~wtsim.devices.pump`, load torque T_sys = p phi / omega, eq 3.62) into
the two-storage circuit of :mod:`~wtsim.devices.hydraulics` (pump side, check
valve, accumulator side, overpressure valve, control valve; eqs 3.63-3.67).  The
brake is spring-applied and held open by the system pressure::

    F_normal = F_spring - A_piston p_sys (>= 0),  F_fric = f_fric F_normal,
    T_brk = F_fric R_disc                                                           (3.70)
    F_spring = T_brk^dsgn / (f_fric R_disc),  A_piston = F_spring / p_sys^brkon       (3.71)

so the brake is free above the brake-on pressure and gives the design torque at
zero pressure: T_c = T^dsgn max(0, 1 - p_sys / p^brkon).  The control command
``shaft_brake`` = 1 (apply) opens the control valve: the accumulator drains and the
spring applies the linings.  The control valve's conductance is set from the
configured apply time (NREL: HSSBrDT = 0.6 s) -- the time from the command to 95 %
of the design torque from the highest system pressure the relief valve allows,
with the valve's switching time::

    G_sv = C_s ln(p_max / (0.05 p^brkon)) / (t_apply - t_switch) - G_sl

The braking torque is Coulomb friction with stick (:func:`~wtsim.devices.friction.friction_torque`):
while the disc slips it is T_c against the HSS rotation; stuck, it balances the
HSS drive torque (shaft torque / N - generator torque) up to the stick level.  That
torque is the output ``hss_brake_torque_n_m`` (channel HSSBrTq); the heat Q_brk =
T_brk |Omega| goes to the brake-disc thermal model.  The drive train (rigid or
flexible) brakes the generator with ``hss_brake_available_torque_n_m``, the Coulomb
torque T_c of the present pressure, and solves stick and slip itself, exactly for its
step (the plant's connection ``BRAKE_CAPACITY``): so a held rotor's generator stands
exactly still instead of following the one-step-old balance of this block.

Faults (scenario files), each from a given time on (block parameters compared
with ``t`` in the kernels):

* *pump failure* (broken coupling): the pump shaft stands still and delivers no
  flow; the motor, commanded on, runs unloaded near synchronous speed with its
  no-load current.  The accumulator then drains through its leakage (and the
  control valve when the brake is applied) and is not recharged;
* *motor failure* (supply lost): no motor torque and no current although the
  contactor is commanded on; the pump coasts down;
* *brake failure* (calipers seized in the released position, or no path from
  the springs to the linings): no braking torque whatever the pressure, so the
  brake gives 0 when commanded and the applied detection stays 0.

References: report 3.5; OpenFAST ServoDyn HSS brake (HSSBrTqF, HSSBrDT) for the
NREL 5-MW data.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.devices.friction import friction_torque
from wtsim.devices.hydraulics import (TS_N, TS_VALVE_TIME, TwoStorageConstants, derive_two_storage,
                                      system_capacity_from_spec, two_storage_step, valve_travel)
from wtsim.devices.motor import MOTOR_NP, MotorConstants, derive_motor, drive_speed_step, motor_operating_point
from wtsim.devices.params import HssBrakeSpec, SupplySpec
from wtsim.devices.pump import PUMP_NP, PumpConstants, derive_pump, pump_load_torque
from wtsim.sim.block import Block, Params, Signal


@dataclass(frozen=True)
class HssBrakeConstants:
    motor: MotorConstants
    pump: PumpConstants
    hydraulics: TwoStorageConstants
    spring_force_n: float
    piston_area_m2: float
    control_valve_conductance: float


def derive_hss_brake(spec: HssBrakeSpec, supply: SupplySpec) -> HssBrakeConstants:
    """Eq 3.71, the pump drive (3.11, 3.12) and the circuit (3.67) with G_sv from
    the apply time."""
    m = derive_motor(spec.pump_motor)
    pump = derive_pump(spec.pump, m, supply.voltage_v, supply.frequency_hz)
    h = spec.hydraulics
    f_spring = spec.design_torque_n_m / (spec.friction_coefficient * spec.disc_radius_m)      # (3.71)
    area = f_spring / spec.brake_on_pressure_pa
    c_s, g_sl = system_capacity_from_spec(h, spec.pump)
    p_max = h.relief_switch_pa + h.relief_hysteresis_pa
    p_end = 0.05 * spec.brake_on_pressure_pa
    if spec.apply_time_s <= h.control_valve_switch_time_s:
        raise ValueError("hss_brake.apply_time_s must exceed the control valve's switching time")
    g_sv = c_s * np.log(p_max / p_end) / (spec.apply_time_s - h.control_valve_switch_time_s) - g_sl
    if g_sv * p_max > h.control_valve_max_flow_m3_s:
        raise ValueError(f"hss_brake: the apply time needs {g_sv * p_max:.3g} m^3/s through the control "
                         f"valve, above its maximum {h.control_valve_max_flow_m3_s:.3g} m^3/s")
    ts = derive_two_storage(h, spec.pump, g_sv)
    return HssBrakeConstants(m, pump, ts, f_spring, area, g_sv)


(B_U, B_W, B_J, B_NSUB, B_TDSGN, B_PON, B_STICK, B_DQ, B_JHSS, B_H, B_N, B_PUMP_FAIL, B_MOTOR_FAIL,
 B_BRAKE_FAIL) = range(14)
B_NS = 14
B_MOT = B_NS
B_PUMP = B_MOT + MOTOR_NP
B_TS = B_PUMP + PUMP_NP
# state: pump speed, p_pump, p_sys, relief state, valve position, friction state
S_OM, S_PP, S_PS, S_RELIEF, S_VALVE, S_FRIC = range(6)


@njit(cache=True, inline="always")
def _brake_friction(t, x, u, p):
    t_c = p[B_TDSGN] * max(0.0, 1.0 - x[S_PS] / p[B_PON])
    if t >= p[B_BRAKE_FAIL]:            # fault: the linings cannot reach the disc
        t_c = 0.0
    om = u[2]
    t_drive = u[3] / p[B_N] - u[4]
    return friction_torque(om, t_drive, t_c, p[B_STICK], p[B_DQ], int(x[S_FRIC]), p[B_JHSS], p[B_H]), t_c


@njit(cache=True)
def hss_brake_update(t, dt, x, u, p):
    on = u[0] if t < p[B_MOTOR_FAIL] else 0.0       # fault: motor supply lost
    coupled = t < p[B_PUMP_FAIL]                     # fault: pump coupling broken
    mot = p[B_MOT:B_MOT + MOTOR_NP]
    pump = p[B_PUMP:B_PUMP + PUMP_NP]
    ts = p[B_TS:B_TS + TS_N]
    (t_f, st), _ = _brake_friction(t, x, u, p)
    x[S_FRIC] = st
    n_sub = int(p[B_NSUB])
    h = dt / n_sub
    u_s = p[B_U] if on >= 0.5 else 0.0
    d = 1.0 if on >= 0.5 else 0.0
    out = np.empty(8)
    for _ in range(n_sub):
        om = x[S_OM]
        tm = motor_operating_point(u_s, p[B_W], om, d, mot)[0]
        dom = 1e-4 * pump[2]
        tm2 = motor_operating_point(u_s, p[B_W], om + dom, d, mot)[0]
        tl, dtl = pump_load_torque(x[S_PP], om, pump) if coupled else (0.0, 0.0)
        x[S_OM] = drive_speed_step(om, h, tm, (tm2 - tm) / dom, tl, dtl, p[B_J], on)
    # the circuit is integrated implicitly: one step of the block length
    x[S_VALVE] = valve_travel(x[S_VALVE], 1.0 if u[1] >= 0.5 else 0.0, ts[TS_VALVE_TIME], dt, 0.0, 1.0)
    om_pump = x[S_OM] if coupled else 0.0
    x[S_RELIEF] = two_storage_step(x[S_PP], x[S_PS], dt, om_pump, pump, ts, x[S_RELIEF], x[S_VALVE], out)
    x[S_PP] = out[0]
    x[S_PS] = out[1]


@njit(cache=True)
def hss_brake_output(t, x, u, y, p):
    on = u[0] if t < p[B_MOTOR_FAIL] else 0.0
    om_pump = x[S_OM] if t < p[B_PUMP_FAIL] else 0.0
    mot = p[B_MOT:B_MOT + MOTOR_NP]
    pump = p[B_PUMP:B_PUMP + PUMP_NP]
    (t_f, st), t_c = _brake_friction(t, x, u, p)
    om = u[2]
    u_s = p[B_U] if on >= 0.5 else 0.0
    tq, cur, cphi, pe, loss = motor_operating_point(u_s, p[B_W], x[S_OM], 1.0 if on >= 0.5 else 0.0, mot)
    y[0] = t_f
    y[1] = abs(t_f * om) if st != 0 else 0.0
    y[2] = x[S_PS]
    y[3] = x[S_PP]
    y[4] = om_pump
    y[5] = cur
    y[6] = t_c
    y[7] = x[S_VALVE]
    y[8] = loss + pump[3] * om_pump ** 2
    y[9] = 1.0 if t_c > 0.0 else 0.0


class HssBrakeParams(Params):
    spec: HssBrakeSpec
    supply: SupplySpec
    gear_ratio: float = Field(gt=0, description="HSS / LSS speed ratio (drive torque at the HSS) [-]")
    step_s: float = Field(gt=0, description="block step [s]")
    initial_pressurised: bool = Field(True, description="start with the system pressure at the pump-off level")
    initial_pressure_pa: float = Field(1.5e7, gt=0, description="initial system pressure when pressurised [Pa]")
    pump_failure_at_s: float = Field(float("inf"), ge=0, description="fault: pump coupling broken from [s]")
    motor_failure_at_s: float = Field(float("inf"), ge=0, description="fault: pump motor supply lost from [s]")
    brake_failure_at_s: float = Field(float("inf"), ge=0, description="fault: the brake cannot apply from [s]")


class HssBrake(Block):
    """Hydraulic fail-safe HSS parking brake (report 3.5)."""

    inputs = (
        Signal("brake_pump_on", "-", 1, "brake oil pump contactor (0/1)"),
        Signal("shaft_brake", "-", 1, "shaft brake command: 1 apply (open the control valve)"),
        Signal("gen_speed_rad_s", "rad/s", 1, "HSS speed"),
        Signal("lss_torque_n_m", "N*m", 1, "low-speed shaft torque"),
        Signal("gen_torque_n_m", "N*m", 1, "generator air-gap torque (HSS)"),
    )
    outputs = (
        Signal("hss_brake_torque_n_m", "N*m", 1, "brake friction torque on the HSS, against its rotation"),
        Signal("hss_brake_heat_w", "W", 1, "braking power into the disc"),
        Signal("hss_brake_pressure_pa", "Pa", 1, "brake system (accumulator) pressure"),
        Signal("brake_pump_pressure_pa", "Pa", 1, "brake pump outlet pressure"),
        Signal("brake_pump_speed_rad_s", "rad/s", 1, "brake pump speed"),
        Signal("brake_pump_current_a", "A", 1, "brake pump motor current"),
        Signal("hss_brake_available_torque_n_m", "N*m", 1, "Coulomb torque of the present pressure"),
        Signal("hss_brake_valve_position", "-", 1, "control valve: 0 closed (released) .. 1 open (applied)"),
        Signal("brake_pump_loss_w", "W", 1, "brake pump motor and drive losses"),
        Signal("hss_brake_applied", "-", 1, "detection: linings on the disc (0/1)"),
    )
    feedthrough = frozenset({"brake_pump_on", "gen_speed_rad_s", "lss_torque_n_m", "gen_torque_n_m"})
    Params = HssBrakeParams
    output_kernel = hss_brake_output
    update_kernel = hss_brake_update

    @property
    def constants(self) -> HssBrakeConstants:
        return derive_hss_brake(self.params.spec, self.params.supply)

    states = (Signal("brake_pump_speed_rad_s", "rad/s"), Signal("brake_pump_pressure_pa", "Pa"),
              Signal("hss_brake_pressure_pa", "Pa"), Signal("relief_valve_state", "-"),
              Signal("hss_brake_valve_position", "-"), Signal("friction_state", "-"))

    def pack_params(self) -> np.ndarray:
        s, c = self.params.spec, self.constants
        sc = np.zeros(B_NS)
        sc[B_U], sc[B_W] = self.params.supply.voltage_v, 2 * np.pi * self.params.supply.frequency_hz
        sc[B_J], sc[B_NSUB] = s.pump_motor.rotor_inertia_kg_m2, s.substeps
        sc[B_TDSGN], sc[B_PON] = s.design_torque_n_m, s.brake_on_pressure_pa
        sc[B_STICK], sc[B_DQ] = s.friction.stick_factor, s.friction.speed_quantum_rad_s
        sc[B_JHSS], sc[B_H], sc[B_N] = s.hss_inertia_kg_m2, self.params.step_s * self.rate, self.params.gear_ratio
        sc[B_PUMP_FAIL], sc[B_MOTOR_FAIL] = self.params.pump_failure_at_s, self.params.motor_failure_at_s
        sc[B_BRAKE_FAIL] = self.params.brake_failure_at_s
        return np.concatenate([sc, c.motor.array(), c.pump.array(), c.hydraulics.array()])

    def initial_state(self) -> np.ndarray:
        p0 = self.params.initial_pressure_pa if self.params.initial_pressurised else 0.0
        return np.array([0.0, p0 + self.params.spec.hydraulics.check_valve_opening_pa if p0 else 0.0,
                         p0, 0.0, 0.0, 0.0])
