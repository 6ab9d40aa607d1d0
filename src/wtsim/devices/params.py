"""Process-file schemas of the peripheral devices (``devices:``), the thermal
networks (``thermal:``) and the sensor models (``sensors:``).

Report chapter 3 (peripheral devices) and section 4.4 (thermic conversion).  Every
field is a *rated* or *design* datum of the kind found on a nameplate, a data
sheet or a design note, with its SI unit in the description and physical bounds;
the model constants (Kloss constants, conductances, resistances, capacities ...)
are derived from them by one function per device in the device's own module
(``derive_*``), the way the report derives them.  All models are frozen and reject
unknown keys (``wtsim.sim.block.Params``).

Temperatures are in kelvin (``_k``); pressures in Pa, flows in m^3/s, speeds in
rad/s.  the ``devices:``, ``thermal:`` and ``sensors:`` sections of ``turbines/nrel5mw/process.yaml``
hold the values for the NREL 5-MW.

A direct drive (no gearbox) has no ``devices.gearbox``, ``devices.gearbox_oil`` and
``thermal.gearbox``: its generator cooling water goes from the radiator straight to the
generator jacket (no oil/water heat exchanger in the loop).

The module holds the schemas only and imports no device: the check of the three
sections together (the rated chain of the cooling circuits, which needs the heat
exchanger's derivation) is :class:`wtsim.model.process.DevicesFile`, with the
process-file schema.
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from wtsim.sim.block import Params

# --------------------------------------------------------------------------- generic parts


class SupplySpec(Params):
    """Auxiliary (400 V / 50 Hz) supply of the grid-fed motors."""

    voltage_v: float = Field(400.0, gt=0, le=1000, description="line-to-line supply voltage [V]")
    frequency_hz: float = Field(50.0, gt=1, le=100, description="supply frequency [Hz]")


class MotorSpec(Params):
    """Induction motor nameplate and catalogue data (report 3.1.1, eqs 3.1-3.9)."""

    rated_power_w: float = Field(gt=0, le=5e5, description="rated shaft power [W]")
    rated_voltage_v: float = Field(gt=0, le=1000, description="rated line voltage [V]")
    rated_frequency_hz: float = Field(gt=1, le=100, description="rated supply frequency [Hz]")
    rated_speed_rad_s: float = Field(gt=0, le=400, description="rated shaft speed [rad/s]")
    rated_current_a: float = Field(gt=0, le=2000, description="rated line current [A]")
    rated_cos_phi: float = Field(gt=0.1, lt=1.0, description="rated power factor [-]")
    pole_pairs: int = Field(ge=1, le=12, description="pole pairs [-]")
    breakdown_torque_ratio: float = Field(gt=1.05, le=6, description="mu = T_max / T_rated [-]")
    starting_torque_ratio: float = Field(gt=0.2, le=6, description="T_start / T_rated (catalogue) [-]")
    starting_current_ratio: float = Field(gt=1.0, le=12, description="I_start / I_rated (catalogue) [-]")
    torque_correction_exponent: float = Field(
        2.0, ge=1.0, le=6, description="alpha_t of eq 3.8 (shape of the skin-effect torque correction) [-]")
    current_correction_exponent: float = Field(
        2.0, ge=1.0, le=6, description="alpha_i of eq 3.8 (shape of the current correction) [-]")
    rotor_inertia_kg_m2: float = Field(gt=0, le=50, description="motor rotor inertia [kg m^2]")

    @model_validator(mode="after")
    def _slip(self):
        w_syn = 2.0 * 3.141592653589793 * self.rated_frequency_hz / self.pole_pairs
        s = (w_syn - self.rated_speed_rad_s) / w_syn
        if not 0.002 < s < 0.25:
            raise ValueError(f"rated speed gives a rated slip of {s:.4f}; expected 0.002..0.25 "
                             f"(synchronous speed {w_syn:.2f} rad/s)")
        eta = self.rated_power_w / (3 ** 0.5 * self.rated_voltage_v * self.rated_current_a * self.rated_cos_phi)
        if not 0.4 < eta < 1.0 - s:
            raise ValueError(f"nameplate data give an efficiency of {eta:.3f}; expected 0.4 .. 1 - s_rated")
        return self


class PumpSpec(Params):
    """Centrifugal pump data (report 3.1.2, eqs 3.10-3.12).  The rated speed is not
    a datum: it is the equilibrium speed of the driving motor at rated hydraulic load."""

    rated_pressure_pa: float = Field(gt=0, le=5e7, description="p_pmp,rat: pressure at the rated point [Pa]")
    rated_flow_m3_s: float = Field(gt=0, le=0.1, description="phi_pmp,rat: flow at the rated point [m^3/s]")
    max_flow_m3_s: float = Field(gt=0, le=0.2, description="phi_pmp,max: (virtual) flow at zero pressure, rated speed [m^3/s]")
    drive_efficiency: float = Field(gt=0.1, le=1.0, description="eta_drv: hydraulic / shaft power at rated, incl. viscous friction [-]")

    @model_validator(mode="after")
    def _flows(self):
        if self.max_flow_m3_s <= self.rated_flow_m3_s:
            raise ValueError("max_flow_m3_s must exceed rated_flow_m3_s")
        return self


class CircuitSpec(Params):
    """Single-capacitor hydraulic circuit (report eqs 3.21-3.25, 3.40-3.44)."""

    tau_s: float = Field(gt=0, le=100, description="tau_sys: pressure time constant, C_sys = tau/R_sys [s]")
    pre_pressure_pa: float = Field(ge=0, le=5e6, description="p_0: static counter pressure, leakage zero above [Pa]")
    pipe_inertia_kg_m2: float = Field(0.0, ge=0, le=10, description="pump impeller + coupling inertia added to the motor [kg m^2]")


class TwoStorageSpec(Params):
    """Two-storage brake hydraulics (report eqs 3.52-3.58 / 3.63-3.69)."""

    rated_check_valve_drop_pa: float = Field(gt=0, le=5e6, description="p_uv,rat: unidirectional-valve drop at rated flow [Pa]")
    check_valve_opening_pa: float = Field(ge=0, le=5e6, description="p_uv^0: minimum drop to open the unidirectional valve [Pa]")
    pump_leakage_m3_s: float = Field(gt=0, le=1e-3, description="phi_pl,rat: pump-side leakage at rated pressure [m^3/s]")
    system_leakage_m3_s: float = Field(gt=0, le=1e-3, description="phi_sl,rat: system-side leakage at rated pressure [m^3/s]")
    relief_rated_flow_m3_s: float = Field(gt=0, le=1e-2, description="phi_po,rat: overpressure-valve flow at rated pressure [m^3/s]")
    relief_max_flow_m3_s: float = Field(gt=0, le=1e-2, description="phi_po,max [m^3/s]")
    relief_switch_pa: float = Field(gt=0, le=6e7, description="p_pmp^sw: overpressure-valve switch level [Pa]")
    relief_hysteresis_pa: float = Field(gt=0, le=1e7, description="p_pmp^hys: half width of the relief hysteresis [Pa]")
    check_valve_max_flow_m3_s: float = Field(gt=0, le=1e-2, description="phi_uv,max [m^3/s]")
    tau_pump_side_s: float = Field(gt=0, le=1e4, description="tau_p: C_p = tau_p G_pl [s]")
    tau_system_side_s: float = Field(gt=0, le=1e5, description="tau_s: C_s = tau_s G_sl (accumulator) [s]")
    control_valve_switch_time_s: float = Field(gt=0, le=10, description="finite switching time of the control valve [s]")
    control_valve_max_flow_m3_s: float = Field(gt=0, le=1e-1, description="phi_sv,max [m^3/s]")



def _check_two_storage(pump: "PumpSpec", h: "TwoStorageSpec") -> None:
    if h.rated_check_valve_drop_pa >= pump.rated_pressure_pa:
        raise ValueError("hydraulics.rated_check_valve_drop_pa must be below pump.rated_pressure_pa")
    if h.relief_switch_pa - h.relief_hysteresis_pa <= pump.rated_pressure_pa - h.rated_check_valve_drop_pa:
        raise ValueError("the relief valve must close above the rated system pressure "
                         "(pump.rated_pressure_pa - hydraulics.rated_check_valve_drop_pa)")


class FrictionSpec(Params):
    """Coulomb + stick friction state machine (report 3.1.3)."""

    stick_factor: float = Field(1.2, ge=1.0, le=5, description="stick level / Coulomb level [-]")
    speed_quantum_rad_s: float = Field(gt=0, le=1.0, description="speed quantisation of the state machine [rad/s]")


# --------------------------------------------------------------------------- gearbox (3.2)


class GearboxLossSpec(Params):
    """Gearbox loss model (report eqs 3.13-3.19); slow-shaft (LSS) equivalents."""

    rated_torque_n_m: float = Field(gt=0, le=1e9, description="T_gbx,rat: rated LSS torque [N m]")
    rated_speed_rad_s: float = Field(gt=0, le=10, description="Omega_gbx,rat: rated LSS speed [rad/s]")
    rated_efficiency: float = Field(gt=0.8, lt=1.0, description="eta_gbx,rat at rated torque and speed [-]")
    gear_ratio: float = Field(gt=1, le=500, description="HSS / LSS speed ratio [-]")
    design_speed_ratio: float = Field(1.5, ge=1.0, le=3, description="gearbox design speed / rated speed [-]")
    design_torque_ratio: float = Field(1.25, ge=1.0, le=3, description="gearbox design torque / rated torque [-]")
    torque_loss_fraction: float = Field(gt=0, lt=0.2, description="C_T: torque-proportional (Coulomb) part of the rated torque loss, / T_rat [-]")
    ssb_loss_fraction: float = Field(ge=0, lt=0.5, description="f: slow-shaft bearing share of the rated loss [-]")
    fsb_loss_fraction: float = Field(ge=0, lt=0.5, description="f: fast-shaft bearing share of the rated loss [-]")
    loss_table_speed: tuple[float, ...] | None = Field(None, description="speed axis of F_loss, / design speed [-]")
    loss_table_torque: tuple[float, ...] | None = Field(None, description="torque axis of F_loss, / design torque [-]")
    loss_table: tuple[tuple[float, ...], ...] | None = Field(
        None, description="F_loss [speed][torque]: power loss / full-load power loss at that speed [-]; "
                          "default: the stated spur-gear breakdown (gearbox.default_loss_table)")

    @model_validator(mode="after")
    def _fractions(self):
        if self.torque_loss_fraction >= 1 - self.rated_efficiency:
            raise ValueError("torque_loss_fraction must be below 1 - rated_efficiency (eq 3.18 gives C_Omega > 0)")
        if self.ssb_loss_fraction + self.fsb_loss_fraction >= 1:
            raise ValueError("bearing loss fractions must leave a mesh loss")
        t = (self.loss_table_speed, self.loss_table_torque, self.loss_table)
        if any(x is not None for x in t) and any(x is None for x in t):
            raise ValueError("give loss_table_speed, loss_table_torque and loss_table together")
        if self.loss_table is not None:
            if len(self.loss_table) != len(self.loss_table_speed) or any(
                    len(r) != len(self.loss_table_torque) for r in self.loss_table):
                raise ValueError("loss_table must be [len(speed)][len(torque)]")
        return self


class FluidSpec(Params):
    density_kg_m3: float = Field(gt=500, le=2000, description="density [kg/m^3]")
    specific_heat_j_kg_k: float = Field(gt=500, le=6000, description="specific heat [J/(kg K)]")


class HeatExchangerSpec(Params):
    """Oil/water plate heat exchanger (report eqs 3.27-3.36)."""

    rated_oil_in_temp_k: float = Field(gt=250, lt=420, description="theta_1u,rat (gearbox sump) [K]")
    rated_oil_out_temp_k: float = Field(gt=250, lt=420, description="theta_1y,rat [K]")
    rated_water_in_temp_k: float = Field(gt=250, lt=420, description="theta_2u,rat (radiator outlet) [K]")
    rated_surrounding_temp_k: float = Field(gt=230, lt=350, description="theta_s,rat (nacelle) [K]")
    oil_leak_fraction: float = Field(ge=0, lt=0.5, description="f: Q_1s / Q_1phi at rated [-]")
    water_leak_fraction: float = Field(ge=0, lt=0.5, description="f: Q_2s / Q_2phi at rated [-]")
    oil_volume_m3: float = Field(gt=0, le=1, description="V_1 oil-side volume [m^3]")
    water_volume_m3: float = Field(gt=0, le=1, description="V_2 water-side volume [m^3]")


class ThermoValveSpec(Params):
    """Thermostatic bypass valve (report eq 3.26)."""

    switch_temp_k: float = Field(gt=250, lt=400, description="theta_vlv^sw [K]")
    hysteresis_k: float = Field(gt=0, le=20, description="theta_vlv^hys: half width [K]")
    travel_time_s: float = Field(gt=0, le=1000, description="tau_vlv: full closed-to-open travel over 2 [s]")


class GearboxOilSpec(Params):
    """Gearbox lubrication and cooling: two-speed pump drive, circuit, bypass, HEX (3.2)."""

    motor_high: MotorSpec = Field(description="high-speed winding of the two-speed pump motor")
    motor_low: MotorSpec = Field(description="low-speed winding")
    pump: PumpSpec
    circuit: CircuitSpec
    filter_resistance_fraction: float = Field(gt=0, lt=1, description="f: R_filt / R_sys,rat [-]")
    valve_resistance_fraction: float = Field(ge=0, lt=1, description="f: R_vlv / R_sys,rat [-]")
    hex_resistance_fraction: float = Field(gt=0, lt=1, description="f: R_hex / R_sys,rat [-]")
    filter_pollution: float = Field(0.0, ge=0, le=10, description="mu_filt: filter pollution, R_filt (1 + mu) [-]")
    oil: FluidSpec
    thermo_valve: ThermoValveSpec
    heat_exchanger: HeatExchangerSpec
    motor_substeps: int = Field(4, ge=1, le=100, description="motor speed substeps per block step [-]")

    @model_validator(mode="after")
    def _fr(self):
        if self.filter_resistance_fraction + self.valve_resistance_fraction + self.hex_resistance_fraction >= 1:
            raise ValueError("resistance fractions must leave a gearbox resistance")
        return self


# --------------------------------------------------------------------------- generator (3.3)


class GeneratorLossSpec(Params):
    """Generator losses (report eqs 3.37-3.39)."""

    rated_mech_power_w: float = Field(gt=0, le=5e7, description="Q_gen,mech,rat: rated shaft power [W]")
    rated_elec_power_w: float = Field(gt=0, le=5e7, description="rated electrical power (for phase currents from power) [W]")
    rated_speed_rad_s: float = Field(gt=0, le=400, description="Omega_gen,rat [rad/s]")
    rated_efficiency: float = Field(gt=0.8, lt=1.0, description="eta_gen,rat of the generator itself [-]")
    stator_voltage_v: float = Field(gt=0, le=2e4, description="stator line voltage [V]")
    stator_cos_phi: float = Field(gt=0.1, le=1.0, description="stator power factor [-]")
    stator_resistance_ohm: float = Field(gt=0, le=1, description="R_s^ph per phase [ohm]")
    rotor_resistance_ohm: float = Field(gt=0, le=1, description="R_r^ph per phase of the rotor winding [ohm]")
    rotor_stator_current_ratio: float = Field(gt=0, le=5, description="I_r,ph / I_s,ph (no electrical model) [-]")
    front_bearing_fraction: float = Field(ge=0, lt=1, description="f: front-bearing share of the rated mechanical loss [-]")
    rear_bearing_fraction: float = Field(ge=0, lt=1, description="f: rear-bearing share of the rated mechanical loss [-]")

    @model_validator(mode="after")
    def _f(self):
        if self.front_bearing_fraction + self.rear_bearing_fraction >= 1:
            raise ValueError("bearing fractions must leave a ventilation loss")
        return self


class RadiatorSpec(Params):
    """Roof radiator (report eqs 3.45-3.50)."""

    rated_in_temp_k: float = Field(gt=250, lt=420, description="theta_1u,rat (generator water outlet) [K]")
    rated_out_temp_k: float = Field(gt=250, lt=420, description="theta_1y,rat (to the gearbox HEX) [K]")
    rated_ambient_temp_k: float = Field(gt=230, lt=330, description="theta_s,rat [K]")
    rated_roof_wind_m_s: float = Field(gt=0, le=40, description="V_w,roof,rat [m/s]")
    still_air_fraction: float = Field(gt=0, lt=1, description="f: wind-independent share of the rated heat [-]")
    roof_wind_factor: float = Field(gt=0, le=2, description="roof wind speed / hub wind speed [-]")
    water_volume_m3: float = Field(gt=0, le=2, description="V_1 water volume of the radiator [m^3]")


class GeneratorCoolingSpec(Params):
    motor: MotorSpec
    pump: PumpSpec
    circuit: CircuitSpec
    hex_resistance_fraction: float = Field(ge=0, lt=1, description="f: R_hex / R_sys,rat; 0 without a gearbox HEX in the loop (direct drive) [-]")
    radiator_resistance_fraction: float = Field(gt=0, lt=1, description="f: R_rad / R_sys,rat [-]")
    water: FluidSpec
    radiator: RadiatorSpec
    motor_substeps: int = Field(4, ge=1, le=100, description="motor speed substeps per block step [-]")

    @model_validator(mode="after")
    def _fr(self):
        if self.hex_resistance_fraction + self.radiator_resistance_fraction >= 1:
            raise ValueError("resistance fractions must leave a generator resistance")
        return self


# --------------------------------------------------------------------------- yaw (3.4)


class YawBrakeSpec(Params):
    """Active hydraulic yaw brakes (report eqs 3.60-3.61)."""

    design_torque_n_m: float = Field(gt=0, le=1e9, description="T_brk^dsgn at the design pressure [N m]")
    design_pressure_pa: float = Field(gt=0, le=5e7, description="system pressure of the design torque [Pa]")
    brake_on_pressure_pa: float = Field(gt=0, le=5e7, description="p_sys^brkon: pressure at which the linings touch [Pa]")
    friction_coefficient: float = Field(gt=0, le=1, description="f_fric of the linings [-]")
    ring_radius_m: float = Field(gt=0, le=10, description="R_ring [m]")
    release_time_s: float = Field(gt=0, le=60, description="time from opening the control valve to zero brake torque [s]")

    @model_validator(mode="after")
    def _p(self):
        if self.brake_on_pressure_pa >= self.design_pressure_pa:
            raise ValueError("brake_on_pressure_pa must be below design_pressure_pa")
        return self


class YawDriveSpec(Params):
    motor: MotorSpec
    n_motors: int = Field(3, ge=1, le=12, description="number of yaw drives [-]")
    gear_ratio: float = Field(gt=10, le=1e6, description="motor speed / yaw speed [-]")
    gear_efficiency: float = Field(gt=0.3, le=1, description="yaw gearbox efficiency [-]")
    viscous_loss_fraction: float = Field(ge=0, lt=0.5, description="viscous motor-side loss at rated speed / rated motor torque [-]")


class YawSpec(Params):
    pump_motor: MotorSpec
    pump: PumpSpec
    hydraulics: TwoStorageSpec
    brake: YawBrakeSpec
    drives: YawDriveSpec
    nacelle_inertia_kg_m2: float = Field(gt=0, le=1e9, description="NacYIner (ElastoDyn) about the yaw axis [kg m^2]")
    bearing_friction_n_m: float = Field(ge=0, le=1e8, description="Coulomb friction of the yaw bearing [N m]")
    friction: FrictionSpec
    vane_time_constant_s: float = Field(gt=0, le=600, description="wind-vane low-pass time constant [s]")
    initial_yaw_rad: float = Field(0.0, ge=-20, le=20, description="initial nacelle yaw [rad]")
    substeps: int = Field(4, ge=1, le=100, description="hydraulics and mechanics substeps per block step [-]")

    @model_validator(mode="after")
    def _hyd(self):
        _check_two_storage(self.pump, self.hydraulics)
        return self


# --------------------------------------------------------------------------- HSS brake (3.5)


class HssBrakeSpec(Params):
    """Fail-safe hydraulic HSS disc brake (report eqs 3.62-3.71)."""

    pump_motor: MotorSpec
    pump: PumpSpec
    hydraulics: TwoStorageSpec
    design_torque_n_m: float = Field(gt=0, le=1e8, description="T_brk^dsgn at zero pressure (HSS; a direct drive's rotor brake up to 1e8) [N m]")
    brake_on_pressure_pa: float = Field(gt=0, le=5e7, description="p_sys^brkon: braking starts below [Pa]")
    friction_coefficient: float = Field(gt=0, le=1, description="f_fric [-]")
    disc_radius_m: float = Field(gt=0, le=6, description="R_disc (effective friction radius) [m]")
    apply_time_s: float = Field(gt=0, le=60, description="time from the apply command to 95 % of the design torque [s]")
    friction: FrictionSpec
    hss_inertia_kg_m2: float = Field(gt=0, le=1e9, description="HSS-equivalent drive-train inertia (hold correction, t_brk) [kg m^2]")
    substeps: int = Field(4, ge=1, le=100, description="hydraulics and mechanics substeps per block step [-]")

    @model_validator(mode="after")
    def _hyd(self):
        _check_two_storage(self.pump, self.hydraulics)
        return self


# --------------------------------------------------------------------------- pitch (3.6)


class PitchServoFullSpec(Params):
    """Electric pitch speed servo (report 3.6, eqs 3.72-3.76)."""

    mode: Literal["full", "second_order", "pure_delay"] = Field(
        "full", description="full PI speed servo with friction, or the reduced eq 3.75 / 3.76")
    gear_ratio: float = Field(gt=1, le=1e5, description="i: motor speed / pitch speed [-]")
    motor_inertia_kg_m2: float = Field(gt=0, le=10, description="J_m [kg m^2]")
    blade_pitch_inertia_kg_m2: float = Field(gt=0, le=1e6, description="J_pb about the pitch axis [kg m^2]")
    torque_constant_n_m_a: float = Field(gt=0, le=100, description="K_t [N m/A]")
    max_current_a: float = Field(gt=0, le=5000, description="current limit of the drive [A]")
    natural_frequency_rad_s: float = Field(gt=0, le=5000, description="omega_pt0: speed-loop design (gives K_p, K_i) [rad/s]")
    damping_ratio: float = Field(gt=0, le=5, description="beta_pt: speed-loop design [-]")
    position_gain_1_s: float = Field(gt=0, le=1000, description="outer pitch-angle loop gain [1/s]")
    max_rate_rad_s: float = Field(gt=0, le=1.0, description="pitch-speed set-point limit [rad/s]")
    bearing_friction_coefficient: float = Field(ge=0, le=0.1, description="mu: Coulomb friction / bending moment (1-2 %) [-]")
    friction: FrictionSpec
    min_angle_rad: float = Field(ge=-0.5, le=0.5, description="lower pitch end stop [rad]")
    max_angle_rad: float = Field(gt=0, le=1.7, description="upper pitch end stop [rad]")
    delay_s: float = Field(0.0, ge=0, le=1, description="tau_pt (second_order) / tau_pteff (pure_delay) [s]")
    min_speed_setpoint_rad_s: float = Field(gt=0, le=1, description="theta_dot_set,min of eq 3.74 [rad/s]")
    rated_bending_moment_n_m: float = Field(gt=0, le=1e9, description="M_bend for tau_v of eq 3.74 [N m]")
    substeps: int = Field(30, ge=1, le=1000, description="speed-loop substeps per block step [-]")


# --------------------------------------------------------------------------- auxiliary logic


class AuxiliaryLogicSpec(Params):
    """Default auxiliary logic (until the supervisory controller issue)."""

    oil_pump_high_on_k: float = Field(gt=250, lt=400, description="oil pump to high speed above [K]")
    oil_pump_high_off_k: float = Field(gt=250, lt=400, description="back to low speed below [K]")
    water_pump_on_k: float = Field(gt=250, lt=400, description="water pump on above (oil or winding) [K]")
    water_pump_off_k: float = Field(gt=250, lt=400, description="water pump off below [K]")
    yaw_pressure_on_pa: float = Field(gt=0, le=5e7, description="yaw brake pump on below [Pa]")
    yaw_pressure_off_pa: float = Field(gt=0, le=5e7, description="yaw brake pump off above [Pa]")
    brake_pressure_on_pa: float = Field(gt=0, le=5e7, description="HSS brake pump on below [Pa]")
    brake_pressure_off_pa: float = Field(gt=0, le=5e7, description="HSS brake pump off above [Pa]")
    yaw_start_error_rad: float = Field(gt=0, le=1.0, description="start yawing above this misalignment [rad]")
    yaw_stop_error_rad: float = Field(gt=0, le=1.0, description="stop yawing below [rad]")
    yaw_start_delay_s: float = Field(ge=0, le=600, description="misalignment must persist this long [s]")
    yaw_brake_released_pa: float = Field(gt=0, le=5e7, description="motors start once the brake pressure is below [Pa]")

    @model_validator(mode="after")
    def _h(self):
        for lo, hi in (("oil_pump_high_off_k", "oil_pump_high_on_k"), ("water_pump_off_k", "water_pump_on_k"),
                       ("yaw_pressure_on_pa", "yaw_pressure_off_pa"), ("brake_pressure_on_pa", "brake_pressure_off_pa"),
                       ("yaw_stop_error_rad", "yaw_start_error_rad")):
            if getattr(self, lo) >= getattr(self, hi):
                raise ValueError(f"{lo} must be below {hi} (hysteresis)")
        return self


class DevicesSection(Params):
    """All peripheral devices.  A direct drive (no gearbox) has neither ``gearbox`` nor
    ``gearbox_oil``: give both or neither."""

    supply: SupplySpec = SupplySpec()
    gearbox: GearboxLossSpec | None = Field(None, description="gearbox losses; none for a direct drive")
    gearbox_oil: GearboxOilSpec | None = Field(
        None, description="gearbox lubrication and cooling; none for a direct drive (with gearbox)")
    generator: GeneratorLossSpec
    generator_cooling: GeneratorCoolingSpec
    yaw: YawSpec
    hss_brake: HssBrakeSpec
    pitch_servo: PitchServoFullSpec
    auxiliary_logic: AuxiliaryLogicSpec
    hydraulics_rate_s: float = Field(0.01, gt=0, le=1, description="step of the device blocks [s]")

    @model_validator(mode="after")
    def _gearbox_pair(self):
        if (self.gearbox is None) != (self.gearbox_oil is None):
            have, miss = ("gearbox", "gearbox_oil") if self.gearbox is not None else ("gearbox_oil", "gearbox")
            raise ValueError(f"{miss} is missing: give gearbox and gearbox_oil together (a geared turbine "
                             f"has both, a direct drive neither; {have} is given)")
        return self

    @property
    def has_gearbox(self) -> bool:
        """A geared drive train (``gearbox`` and ``gearbox_oil`` given), not a direct drive."""
        return self.gearbox is not None


# --------------------------------------------------------------------------- thermal (4.4)


class MassSpec(Params):
    mass_kg: float = Field(gt=0, le=1e6, description="m = rho V of the storage [kg]")
    specific_heat_j_kg_k: float = Field(gt=100, le=6000, description="c [J/(kg K)]")


class GearboxThermalSpec(Params):
    """Gearbox thermic model, 5 storages (report eqs 4.38-4.45)."""

    rated_mesh_temp_k: float = Field(gt=250, lt=450, description="theta_m,rat: gear mesh [K]")
    rated_oil_temp_k: float = Field(gt=250, lt=450, description="oil mixture = sump [K]")
    rated_housing_temp_k: float = Field(gt=250, lt=450, description="theta_h,rat: housing [K]")
    rated_ssb_temp_k: float = Field(gt=250, lt=450, description="slow-shaft bearing [K]")
    rated_fsb_temp_k: float = Field(gt=250, lt=450, description="fast-shaft bearing [K]")
    rated_oil_in_temp_k: float = Field(gt=250, lt=450, description="oil inlet = HEX oil outlet at rated [K]")
    rated_surrounding_temp_k: float = Field(gt=230, lt=350, description="nacelle interior at rated [K]")
    ssb_to_oil_fraction: float = Field(ge=0, le=1, description="f: share of the ssb loss to the oil [-]")
    ssb_to_housing_fraction: float = Field(ge=0, le=1, description="f: share of the ssb loss to the housing [-]")
    fsb_to_oil_fraction: float = Field(ge=0, le=1, description="f: share of the fsb loss to the oil [-]")
    fsb_to_housing_fraction: float = Field(ge=0, le=1, description="f: share of the fsb loss to the housing [-]")
    mesh: MassSpec
    oil: MassSpec
    housing: MassSpec
    ssb: MassSpec
    fsb: MassSpec
    initial_temp_k: float | None = Field(None, gt=230, lt=450, description="initial temperature of all storages; default: the rated surrounding [K]")

    @model_validator(mode="after")
    def _f(self):
        for b in ("ssb", "fsb"):
            if getattr(self, f"{b}_to_oil_fraction") + getattr(self, f"{b}_to_housing_fraction") > 1:
                raise ValueError(f"{b} fractions to oil and housing exceed 1")
        return self


class GeneratorThermalSpec(Params):
    """Generator thermic model (report eqs 4.46-4.59), per phase section."""

    rated_stator_cu_temp_k: float = Field(gt=250, lt=500, description="theta_SCu,rat: stator winding [K]")
    rated_stator_fe_temp_k: float = Field(gt=250, lt=500, description="theta_SFe,rat: stator iron [K]")
    rated_rotor_cu_temp_k: float = Field(gt=250, lt=500, description="theta_RCu,rat: rotor winding [K]")
    rated_rotor_fe_temp_k: float = Field(gt=250, lt=500, description="theta_RFe,rat: rotor iron [K]")
    rated_air_out_temp_k: float = Field(gt=250, lt=450, description="theta_Ay [K]")
    rated_housing_temp_k: float = Field(gt=250, lt=450, description="theta_H,rat: housing [K]")
    rated_front_bearing_temp_k: float = Field(gt=250, lt=450, description="theta_Bfs,rat [K]")
    rated_rear_bearing_temp_k: float = Field(gt=250, lt=450, description="theta_Brs,rat [K]")
    rated_water_in_temp_k: float = Field(gt=250, lt=420, description="theta_Wu = HEX water outlet at rated [K]")
    rated_water_out_temp_k: float = Field(gt=250, lt=420, description="theta_Wy [K]")
    rated_surrounding_temp_k: float = Field(gt=230, lt=350, description="nacelle interior = air inlet theta_Au [K]")
    stator_to_air_fraction: float = Field(ge=0, lt=1, description="f: Q_SFeA,i / Q_SCu,i at rated [-]")
    front_bearing_to_housing_fraction: float = Field(ge=0, le=1, description="f: share of the front-bearing loss to the housing [-]")
    rear_bearing_to_housing_fraction: float = Field(ge=0, le=1, description="f: share of the rear-bearing loss to the housing [-]")
    rotor_section_coupling: float = Field(ge=0, le=1, description="f_RFe,ij: G_RFe,ij = f Q_RCu,i / 2 per K [1/K]")
    stator_section_coupling: float = Field(ge=0, le=1, description="f_SFe,ij [1/K]")
    stator_cu: MassSpec = Field(description="copper of all three stator phases")
    stator_fe: MassSpec
    rotor_cu: MassSpec
    rotor_fe: MassSpec
    air: MassSpec
    water: MassSpec
    housing: MassSpec
    front_bearing: MassSpec
    rear_bearing: MassSpec
    initial_temp_k: float | None = Field(None, gt=230, lt=450, description="initial temperature of all storages; default: the rated surrounding [K]")


class BrakeThermalSpec(Params):
    """Brake disc, 2 storages, design-point derivation (report eqs 4.60-4.68)."""

    design_max_outer_rise_k: float = Field(gt=0, le=1000, description="theta_o^max - theta_s under the design braking [K]")
    design_speed_rad_s: float = Field(gt=0, le=400, description="Omega_brk^dsgn (HSS) [rad/s]")
    outer_ring: MassSpec
    inner_ring: MassSpec
    outer_to_surrounding_fraction: float = Field(gt=0, lt=1, description="f_os: G_os / G_o [-]")
    inner_to_surrounding_fraction: float = Field(gt=0, lt=1, description="f_is: G_is / G_i [-]")


class NacelleThermalSpec(Params):
    """Nacelle interior air (one storage, ventilated to ambient)."""

    rated_heat_w: float = Field(gt=0, le=5e7, description="heat released into the nacelle at rated [W]")
    rated_temp_rise_k: float = Field(gt=0, le=60, description="nacelle - ambient at rated [K]")
    capacity_j_k: float = Field(gt=0, le=1e9, description="air + structure heat capacity [J/K]")


class ThermalSection(Params):
    """The thermal networks.  ``gearbox`` goes with the devices' gearbox: none for a direct
    drive (checked with the devices section, :class:`wtsim.model.process.DevicesFile`)."""

    ambient_temp_k: float = Field(gt=220, lt=340, description="outside air temperature (default scenario) [K]")
    rate_s: float = Field(1.0, gt=0, le=60, description="step of the thermal blocks [s]")
    brake_rate_s: float = Field(0.1, gt=0, le=60, description="step of the brake-disc block [s]")
    nacelle: NacelleThermalSpec
    gearbox: GearboxThermalSpec | None = Field(None, description="gearbox thermal network; none for a direct drive")
    generator: GeneratorThermalSpec
    brake: BrakeThermalSpec


# --------------------------------------------------------------------------- sensors


class SensorChannelSpec(Params):
    """One measured signal: gain, offset, first-order filter, sample-and-hold,
    quantisation, noise, range."""

    signal: str = Field(min_length=1, description="plant signal measured")
    name: str = Field(min_length=1, description="measurement signal produced (meas_...)")
    size: int = Field(1, ge=1, le=64, description="elements of the signal [-]")
    gain: float = Field(1.0, ge=-1e6, le=1e6, description="scale factor [-]")
    offset: float = Field(0.0, ge=-1e12, le=1e12, description="additive offset [signal unit]")
    time_constant_s: float = Field(0.0, ge=0, le=3600, description="first-order filter; 0 = none [s]")
    sample_period_s: float = Field(0.0, ge=0, le=3600, description="sample-and-hold period; 0 = every step [s]")
    quantum: float = Field(0.0, ge=0, le=1e12, description="quantisation step (LSB); 0 = none [signal unit]")
    noise_std: float = Field(0.0, ge=0, le=1e12, description="white-noise standard deviation [signal unit]")
    min_value: float = Field(-1e300, ge=-1e300, le=1e300, description="lower range limit [signal unit]")
    max_value: float = Field(1e300, ge=-1e300, le=1e300, description="upper range limit [signal unit]")


class SensorsSection(Params):
    seed: int = Field(0, ge=0, le=2**62, description="noise seed of the counter-based generator [-]")
    channels: tuple[SensorChannelSpec, ...] = Field((), description="measured signals, one entry per signal")
