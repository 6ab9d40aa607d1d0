"""Device sensor channels: filter, sample-and-hold, quantisation and noise by transducer class.

Each measured device signal gets the data of its transducer class (the NREL 5-MW
file's choices, :class:`wtsim.devices.params.SensorChannelSpec`): pressure
transmitters 0.01 bar (0.1 bar for the 160 bar hydraulics) with 50 ms filters,
Pt100 temperatures 0.1 K at 1 s with 5 s thermal lag, current transducers 0.01 A,
the grid transducer a one-cycle rms and a 5-cycle frequency.  The only scaled data
are the flow quanta, 1/400 of the rated flow rounded down to 1-2-5 (12-bit ADC over
~1.7 x the rated flow; the NREL 5-MW 1e-5 m^3/s).  A direct drive has no gearbox
channels, and its generator water inlet is the radiator outlet.

References: IEC 60751 (Pt100); IEC 61869 (instrument transformers).
"""
from __future__ import annotations

import math

from wtsim.model.sizing.base import Group, Sized
from wtsim.model.sizing.rated import RatedData

SEED = 20070601
_P = dict(time_constant_s=(0.05, "pressure transmitter, 50 ms"), quantum=(1000.0, "0.01 bar resolution"),
          noise_std=(500.0, "transmitter noise"))
_T = dict(time_constant_s=(5.0, "Pt100 in a thermowell"), sample_period_s=(1.0, "1 s scan"),
          quantum=(0.1, "0.1 K resolution"), noise_std=(0.05, "Pt100 noise"))
_TQ = dict(time_constant_s=(5.0, "Pt100 in a thermowell"), sample_period_s=(1.0, "1 s scan"),
           quantum=(0.1, "0.1 K resolution"))
_I = dict(time_constant_s=(0.1, "current transducer rms"), quantum=(0.01, "0.01 A resolution"))
_HP = dict(time_constant_s=(0.02, "hydraulic pressure transmitter"), quantum=(1.0e4, "0.1 bar resolution"),
           noise_std=(5.0e3, "transmitter noise"))


def flow_quantum(rated_flow_m3_s: float) -> float:
    x = rated_flow_m3_s / 400.0
    e = math.floor(math.log10(x))
    m = x / 10 ** e
    step = 5.0 if m >= 5 else 2.0 if m >= 2 else 1.0
    return step * 10 ** e


def _channel(signal: str, name: str, cls: dict | None = None, size: int = 1, **extra) -> dict:
    ch = {"signal": Sized(signal, "plant signal"), "name": Sized(name, "measurement signal")}
    if size > 1:
        ch["size"] = Sized(size, "one per element")
    for k, (v, note) in {**(cls or {}), **extra}.items():
        ch[k] = Sized(v, note)
    return ch


def size_sensors(r: RatedData, oil_flow_m3_s: float | None, water_flow_m3_s: float) -> Group:
    """``sensors`` section; ``oil_flow_m3_s`` None for a direct drive."""
    ch = []
    if oil_flow_m3_s is not None:
        ch += [
            _channel("gbx_oil_pressure_pa", "meas_gbx_oil_pressure_pa", _P),
            _channel("gbx_oil_inlet_pressure_pa", "meas_gbx_oil_inlet_pressure_pa", _P),
            _channel("gbx_oil_flow_m3_s", "meas_gbx_oil_flow_m3_s", time_constant_s=(0.5, "flow meter"),
                     quantum=(flow_quantum(oil_flow_m3_s), "rated flow / 400, 1-2-5")),
            _channel("gbx_oil_sump_temp_k", "meas_gbx_oil_sump_temp_k", _T),
            _channel("gbx_oil_inlet_temp_k", "meas_gbx_oil_inlet_temp_k", _T),
            _channel("gbx_mesh_temp_k", "meas_gbx_mesh_temp_k", _T),
            _channel("gbx_ssb_temp_k", "meas_gbx_ssb_temp_k", _T),
            _channel("gbx_fsb_temp_k", "meas_gbx_fsb_temp_k", _T),
            _channel("gbx_oil_pump_current_a", "meas_gbx_oil_pump_current_a", time_constant_s=(0.1, "rms"),
                     quantum=(0.01, "0.01 A resolution")),
        ]
    ch += [
        _channel("gen_stator_winding_temp_k", "meas_gen_stator_winding_temp_k", _T, size=3),
        _channel("gen_front_bearing_temp_k", "meas_gen_front_bearing_temp_k", _T),
        _channel("gen_rear_bearing_temp_k", "meas_gen_rear_bearing_temp_k", _T),
        _channel("gen_water_out_temp_k", "meas_gen_water_out_temp_k", _TQ),
        _channel("radiator_out_temp_k" if oil_flow_m3_s is None else "hex_water_out_temp_k",
                 "meas_gen_water_in_temp_k", _TQ),
        _channel("gen_water_pressure_pa", "meas_gen_water_pressure_pa", _P),
        _channel("gen_water_flow_m3_s", "meas_gen_water_flow_m3_s", time_constant_s=(0.5, "flow meter"),
                 quantum=(flow_quantum(water_flow_m3_s), "rated flow / 400, 1-2-5")),
        _channel("gen_water_pump_current_a", "meas_gen_water_pump_current_a", _I),
        _channel("yaw_brake_pressure_pa", "meas_yaw_brake_pressure_pa", _HP),
        _channel("yaw_pump_current_a", "meas_yaw_pump_current_a", _I),
        _channel("yaw_motor_current_a", "meas_yaw_motor_current_a", _I, size=3),
        _channel("yaw_rate_rad_s", "meas_yaw_rate_rad_s", time_constant_s=(0.1, "gyro filter"),
                 quantum=(1.0e-5, "encoder-derived rate resolution")),
        _channel("hss_brake_pressure_pa", "meas_hss_brake_pressure_pa", _HP),
        _channel("hss_brake_applied", "meas_hss_brake_applied"),
        _channel("brake_pump_current_a", "meas_brake_pump_current_a", _I),
        _channel("brake_disc_outer_temp_k", "meas_brake_lining_temp_k", time_constant_s=(2.0, "lining thermocouple"),
                 sample_period_s=(0.1, "100 ms scan"), quantum=(0.5, "0.5 K resolution")),
        _channel("pitch_motor_current_a", "meas_pitch_motor_current_a", size=3,
                 time_constant_s=(0.005, "drive current feedback"), quantum=(0.1, "0.1 A resolution")),
        _channel("nacelle_temp_k", "meas_nacelle_temp_k", _TQ | {"time_constant_s": (10.0, "room sensor")}),
        _channel("grid_voltage_pu", "meas_grid_voltage_pu", time_constant_s=(0.02, "one-cycle rms (assumption)"),
                 quantum=(1.0e-3, "0.1 % resolution")),
        _channel("grid_frequency_hz", "meas_grid_frequency_hz", time_constant_s=(0.1, "5-cycle frequency (assumption)"),
                 quantum=(0.01, "10 mHz resolution")),
    ]
    return Group("device sensor models", seed=Sized(SEED, "noise seed"), channels=ch)
