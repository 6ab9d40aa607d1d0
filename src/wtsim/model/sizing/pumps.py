"""Pumps, their drives and hydraulic circuits, shared by the device sizings.

* Centrifugal pump (report 3.1.2, eqs 3.10-3.12): the rated flow comes from the
  device (heat to carry, or brake volume to fill), the rated pressure and the
  virtual zero-pressure flow ratio phi_max / phi_rat are the circuit's class
  values; the drive needs P_shaft = p phi / eta_drv (3.12) and gets the motor of
  :func:`wtsim.model.sizing.motors.pump_motor_kw`.
* Single-capacitor circuit (3.21-3.25, 3.40-3.44): tau_sys, pre-pressure, and the
  impeller + coupling inertia taken as half the motor rotor's (anchor: NREL 5-MW
  0.01 / 0.021 and 0.005 / 0.0095 kg m^2).
* Two-storage brake hydraulics (3.51-3.58, 3.62-3.69): the data-sheet leakages and
  valve flows scale with the rated pump flow (ratios of the NREL 5-MW file); valve
  pressure levels and time constants are class values.  The control valve's
  maximum flow is sized by the device (release or apply time) with 5 % margin.
* Fluids: ISO VG 320 gear oil (880 kg/m^3, 2000 J/(kg K)) and 30 % glycol water
  (1040 kg/m^3, 3700 J/(kg K)), data-sheet values.

References: report 3.1.2, 3.2-3.5; ISO 3448 (viscosity grades).
"""
from __future__ import annotations

from dataclasses import dataclass

from wtsim.model.sizing.base import Group, Sized
from wtsim.model.sizing.motors import motor_section, pump_motor_kw, rotor_inertia

OIL = {"density_kg_m3": 880.0, "specific_heat_j_kg_k": 2000.0}
WATER = {"density_kg_m3": 1040.0, "specific_heat_j_kg_k": 3700.0}


def rho_c(fluid: dict) -> float:
    return fluid["density_kg_m3"] * fluid["specific_heat_j_kg_k"]


def fluid_section(fluid: dict, what: str) -> Group:
    return Group(what, density_kg_m3=Sized(fluid["density_kg_m3"], f"{what}, data sheet"),
                 specific_heat_j_kg_k=Sized(fluid["specific_heat_j_kg_k"], f"{what}, data sheet"))


def pump_section(flow_m3_s: float, flow_note: str, pressure_pa: float, pressure_note: str,
                 max_flow_ratio: float, drive_efficiency: float, ratio_note: str) -> Group:
    return Group(
        f"{flow_m3_s * 6e4:.4g} l/min at {pressure_pa / 1e5:.4g} bar",
        rated_pressure_pa=Sized(pressure_pa, pressure_note),
        rated_flow_m3_s=Sized(flow_m3_s, flow_note),
        max_flow_m3_s=Sized(max_flow_ratio * flow_m3_s, f"{max_flow_ratio:g} x rated flow (virtual zero-pressure "
                                                        f"point, {ratio_note})"),
        drive_efficiency=Sized(drive_efficiency, f"eta_drv incl. viscous friction ({ratio_note})"),
    )


def shaft_power_w(pump: Group) -> float:
    """Eq 3.12: the shaft power the drive must deliver at the rated point."""
    return pump["rated_pressure_pa"].v * pump["rated_flow_m3_s"].v / pump["drive_efficiency"].v


def pump_motor(pump: Group) -> tuple[Group, float]:
    """(MotorSpec section, rating in kW) of a pump's drive."""
    p_shaft = shaft_power_w(pump)
    kw = pump_motor_kw(p_shaft)
    return motor_section(kw, f"first IEC 60072-1 rating >= 1.2 x pump shaft power {p_shaft / 1e3:.3g} kW "
                             "(eq 3.12)"), kw


def circuit_section(tau_s: float, tau_note: str, pre_pressure_pa: float, pre_note: str, motor_kw: float) -> Group:
    return Group(
        "eqs 3.22-3.25",
        tau_s=Sized(tau_s, tau_note),
        pre_pressure_pa=Sized(pre_pressure_pa, pre_note),
        pipe_inertia_kg_m2=Sized(0.5 * rotor_inertia(motor_kw),
                                 "impeller + coupling: 0.5 x motor rotor inertia (anchor: NREL 5-MW)"),
    )


@dataclass(frozen=True)
class TwoStorageLaw:
    """Class values and flow ratios of a two-storage brake circuit (eqs 3.63-3.67)."""

    anchor: str
    pump_leak_ratio: float
    system_leak_ratio: float
    relief_rated_ratio: float
    relief_max_ratio: float
    check_max_ratio: float
    valve_switch_s: float
    check_drop_pa: float = 1.0e6
    check_opening_pa: float = 1.0e5
    relief_switch_pa: float = 1.9e7
    relief_hysteresis_pa: float = 5.0e5
    tau_pump_side_s: float = 1.0
    tau_system_side_s: float = 600.0

    def system_capacity(self, flow_m3_s: float, pump_pressure_pa: float) -> tuple[float, float]:
        """(C_s, G_sl) of eq 3.67, as the devices derive them."""
        g_sl = self.system_leak_ratio * flow_m3_s / (pump_pressure_pa - self.check_drop_pa)
        return self.tau_system_side_s * g_sl, g_sl

    def highest_pressure_pa(self) -> float:
        return self.relief_switch_pa + self.relief_hysteresis_pa


def two_storage_section(law: TwoStorageLaw, flow_m3_s: float, control_valve_max_m3_s: float,
                        control_valve_note: str) -> Group:
    a = law.anchor
    q = flow_m3_s
    return Group(
        "eqs 3.63-3.67",
        rated_check_valve_drop_pa=Sized(law.check_drop_pa, "10 bar at rated flow (valve class)"),
        check_valve_opening_pa=Sized(law.check_opening_pa, "1 bar cracking pressure (valve class)"),
        pump_leakage_m3_s=Sized(law.pump_leak_ratio * q, f"{law.pump_leak_ratio:g} x pump flow (data-sheet class; {a})"),
        system_leakage_m3_s=Sized(law.system_leak_ratio * q,
                                  f"{law.system_leak_ratio:.4g} x pump flow (data-sheet class; {a})"),
        relief_rated_flow_m3_s=Sized(law.relief_rated_ratio * q, f"{law.relief_rated_ratio:g} x pump flow ({a})"),
        relief_max_flow_m3_s=Sized(law.relief_max_ratio * q, f"{law.relief_max_ratio:g} x pump flow ({a})"),
        relief_switch_pa=Sized(law.relief_switch_pa, "190 bar, above the 160 bar pump rating (valve class)"),
        relief_hysteresis_pa=Sized(law.relief_hysteresis_pa, "5 bar (valve class)"),
        check_valve_max_flow_m3_s=Sized(law.check_max_ratio * q, f"{law.check_max_ratio:g} x pump flow ({a})"),
        tau_pump_side_s=Sized(law.tau_pump_side_s, "tau_p, report: pump side small"),
        tau_system_side_s=Sized(law.tau_system_side_s, "tau_s, accumulator: report > 10 tau_p"),
        control_valve_switch_time_s=Sized(law.valve_switch_s, f"solenoid valve class ({a})"),
        control_valve_max_flow_m3_s=Sized(control_valve_max_m3_s, control_valve_note),
    )
