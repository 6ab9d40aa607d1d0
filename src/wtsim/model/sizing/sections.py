"""The process-file sections of all devices together, and the auxiliary logic.

:func:`size_devices` runs the device sizings in the order the rated heat balance
needs -- gearbox (its HEX heat), generator (its jacket heat, the water flow and the
chain temperatures), the nacelle (the heat all of them release into it) -- and returns
the ``devices``, ``thermal``, ``sensors`` and ``electrical`` sections of a process
file (``electrical`` is ``None`` for a direct drive, whose PMSG is a later issue).

A direct drive's sections have no ``devices.gearbox``, ``devices.gearbox_oil`` and
``thermal.gearbox``: the device plant then has no gearbox lubrication system and the
generator's cooling water runs from the radiator straight to the generator.

The auxiliary logic (:class:`wtsim.devices.params.AuxiliaryLogicSpec`) switches on
the chain's temperatures and the brake hydraulics' pressures: oil pump to high speed
and water pump on at 40 degC (off at 35), brake pumps on below 0.875 x and off at
the 160 bar pump rating, yaw motors start once the yaw brake pressure is below 0.75
x its brake-on pressure; yaw control starts beyond 8 deg for 30 s, stops within 1 deg.

References: report ch. 3, 4.4; the NREL 5-MW process file for the anchors.
"""
from __future__ import annotations

import math

from wtsim.model.sizing.base import Group, Sized
from wtsim.model.sizing.electrical import size_electrical
from wtsim.model.sizing.gearbox import gearbox_heat, size_gearbox, size_gearbox_oil, size_gearbox_thermal
from wtsim.model.sizing.generator import (generator_heat, size_generator, size_generator_cooling,
                                          size_generator_thermal)
from wtsim.model.sizing.hss_brake import PUMP_PRESSURE_PA as BRAKE_PUMP_PA, size_brake_thermal, size_hss_brake
from wtsim.model.sizing.nacelle import C0, size_nacelle_thermal, thermal_globals
from wtsim.model.sizing.pitch import size_pitch_servo
from wtsim.model.sizing.rated import RatedData
from wtsim.model.sizing.sensors import size_sensors
from wtsim.model.sizing.yaw import BRAKE_ON_PA as YAW_BRAKE_ON_PA, PUMP_PRESSURE_PA as YAW_PUMP_PA, size_yaw


def size_auxiliary_logic() -> Group:
    return Group(
        "default auxiliary logic",
        oil_pump_high_on_k=Sized(C0 + 40.0, "40 degC: below the 45 degC thermostat (design)"),
        oil_pump_high_off_k=Sized(C0 + 35.0, "5 K hysteresis"),
        water_pump_on_k=Sized(C0 + 40.0, "40 degC oil or winding (design)"),
        water_pump_off_k=Sized(C0 + 35.0, "5 K hysteresis"),
        yaw_pressure_on_pa=Sized(0.875 * YAW_PUMP_PA, "0.875 x yaw pump rated pressure"),
        yaw_pressure_off_pa=Sized(YAW_PUMP_PA, "yaw pump rated pressure"),
        brake_pressure_on_pa=Sized(0.875 * BRAKE_PUMP_PA, "0.875 x brake pump rated pressure"),
        brake_pressure_off_pa=Sized(BRAKE_PUMP_PA, "brake pump rated pressure"),
        yaw_start_error_rad=Sized(math.radians(8.0), "8 deg misalignment (assumption)"),
        yaw_stop_error_rad=Sized(math.radians(1.0), "1 deg (assumption)"),
        yaw_start_delay_s=Sized(30.0, "misalignment must persist 30 s (assumption)"),
        yaw_brake_released_pa=Sized(0.75 * YAW_BRAKE_ON_PA, "0.75 x the yaw brake-on pressure"),
    )


def size_devices(r: RatedData) -> dict[str, Group | None]:
    """``{"devices", "thermal", "sensors", "electrical"}`` sections for ``r``."""
    gbx = gearbox_heat(r)
    gen = generator_heat(r, gbx)
    devices = Group("report ch. 3 (wtsim.devices.params)")
    devices["supply"] = Group("auxiliary supply", voltage_v=Sized(400.0, "400 V auxiliary supply"),
                              frequency_hz=Sized(50.0, "50 Hz"))
    if gbx is not None:
        devices["gearbox"] = size_gearbox(r)
        devices["gearbox_oil"] = size_gearbox_oil(r)
    devices["generator"] = size_generator(r, gen)
    devices["generator_cooling"] = size_generator_cooling(r, gen)
    devices["yaw"] = size_yaw(r)
    devices["hss_brake"] = size_hss_brake(r)
    devices["pitch_servo"] = size_pitch_servo(r)
    devices["auxiliary_logic"] = size_auxiliary_logic()
    devices["hydraulics_rate_s"] = Sized(0.01, "device block step (numerics)")

    heat = {}
    if gbx is not None:
        heat["gearbox"] = gbx.to_nacelle_w
    heat["generator"] = gen.to_nacelle_w
    if gbx is not None:
        heat["HEX leak"] = gbx.hex_leak_w
    heat["pumps"] = gen.pump_loss_w + (gbx.pump_loss_w if gbx is not None else 0.0)
    thermal = Group("report 4.4", **thermal_globals())
    thermal["nacelle"] = size_nacelle_thermal(r, heat)
    if gbx is not None:
        thermal["gearbox"] = size_gearbox_thermal(r)
    thermal["generator"] = size_generator_thermal(r, gen)
    thermal["brake"] = size_brake_thermal(r)
    return {
        "devices": devices,
        "thermal": thermal,
        "sensors": size_sensors(r, gbx.oil_flow_m3_s if gbx is not None else None, gen.water_flow_m3_s),
        "electrical": size_electrical(r),
    }
