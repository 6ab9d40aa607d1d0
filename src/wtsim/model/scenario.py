"""Scenario events: the timed faults and operator commands of a run.

A scenario file (:mod:`wtsim.model.run`, ``wtsim run SCENARIO.yaml``) lists them::

    faults:
      - {kind: pitch_stuck, at_s: 30, blade: 2}
      - {kind: sensor_offset, at_s: 50, signal: meas_gen_speed_rad_s, value: 2.0}
    commands:
      - {at_s: 60, command: yaw, value: 15}
      - {at_s: 90, command: emergency_stop}

Faults (``kind``):

* ``pitch_stuck``: a blade holds its angle (``blade``);
* ``pitch_runaway``: a blade moves at ``value`` rad/s regardless of its demand;
* ``sensor_stuck``: a measurement holds its last value (``signal``, ``element``);
* ``sensor_offset``: a measurement reads ``value`` too high;
* ``sensor_noise``: white noise of standard deviation ``value`` on a measurement;
* ``grid_loss``: the grid is lost, so the generator torque is zero and the
  contactor open; the grid voltage is 0, which the supervisor's grid protection
  sees (trip code 6, emergency stop after the ride-through time);
* ``converter_trip``: the converter trips, so the generator torque is zero, and
  reports the trip, which the supervisor answers with an emergency stop (trip code 8);

Device faults act on the peripheral device models, so they need the devices in
the plant (``devices: true`` or ``--devices``); ``device`` names what fails (see
:data:`FAULT_DEVICES`):

* ``pump_failure``: from ``at_s`` the pump delivers no flow although its motor is
  commanded on (broken coupling: the motor runs unloaded, with its no-load
  current); ``device`` one of ``gearbox_oil_pump``, ``generator_water_pump``,
  ``yaw_brake_pump``, ``hss_brake_pump``.  The circuit's pressure falls: GbxOilP
  (and, with the pump at high speed, the low-oil-pressure trip), GenWatP/GenWatQ
  and the generator temperatures, YawBrP, HSSBrP;
* ``motor_failure``: the motor's supply is lost from ``at_s`` (no torque, no
  current, the drive coasts down); ``device`` one of the pump motors
  (``gearbox_oil_pump_motor``, ``generator_water_pump_motor``,
  ``yaw_brake_pump_motor``, ``hss_brake_pump_motor``), a yaw drive
  (``yaw_motor_1`` .. ``yaw_motor_3``) or a pitch drive (``pitch_motor_1`` ..
  ``pitch_motor_3``).  Visible in the motor current channels and the driven flow;
* ``brake_failure``: the brake cannot apply from ``at_s`` (calipers seized in the
  released position); ``device`` ``hss_brake`` (HSSBrTq stays 0 when commanded,
  the rotor is not braked in a stop) or ``yaw_brake`` (YawBrTq 0);
* ``filter_pollution``: the gearbox oil filter's pollution becomes ``value``
  (0..10, R_filt (1 + value)) at ``at_s`` (0: from the start).

A turbine without a gearbox (a direct drive) has no gearbox oil pump, pump motor or
filter: those faults are refused when its plant is built (one ConfigError naming the
fault and the devices it has).

Commands: ``start``, ``normal_stop``, ``emergency_stop``, ``reset`` go to the
supervisor (its operator command code at that step); the operator's
:data:`OPERATOR_COMMANDS` act on the plant between steps (:mod:`wtsim.ui.operator`):
``yaw`` (a nacelle yaw target [deg]: with the devices the yaw logic drives the yaw drives
to it and holds it, without them the nacelle is set to it, an ideal yaw), ``yaw_auto``
(with the devices: back to following the wind vane), ``wind_mean``, ``wind_gust`` and
``turbulence`` (the page's wind changes, on the wind's table or the turbulence switch).

``pitch_stuck`` and ``pitch_runaway`` act on the reduced pitch servo and, with
the devices, on the full pitch servo.
"""
from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_serializer, model_validator

from wtsim.control.interface import MEASUREMENTS

FAULT_KINDS = ("pitch_stuck", "pitch_runaway", "sensor_stuck", "sensor_offset", "sensor_noise",
               "grid_loss", "converter_trip", "pump_failure", "motor_failure", "filter_pollution",
               "brake_failure")
COMMAND_NAMES = ("start", "normal_stop", "emergency_stop", "reset")
MEAS_NAMES = {s.name: s.size for s in MEASUREMENTS}

#: device faults: for each kind, the devices it can hit (``device``) and what fails
FAULT_DEVICES: dict[str, dict[str, str]] = {
    "pump_failure": {
        "gearbox_oil_pump": "gearbox lubrication oil pump",
        "generator_water_pump": "generator cooling water pump",
        "yaw_brake_pump": "yaw brake hydraulic pump",
        "hss_brake_pump": "HSS brake hydraulic pump",
    },
    "motor_failure": {
        "gearbox_oil_pump_motor": "motor of the gearbox oil pump (two-speed)",
        "generator_water_pump_motor": "motor of the generator water pump",
        "yaw_brake_pump_motor": "motor of the yaw brake pump",
        "hss_brake_pump_motor": "motor of the HSS brake pump",
        **{f"yaw_motor_{i}": f"yaw drive motor {i}" for i in (1, 2, 3)},
        **{f"pitch_motor_{i}": f"pitch drive motor of blade {i}" for i in (1, 2, 3)},
    },
    "brake_failure": {
        "hss_brake": "fail-safe HSS disc brake",
        "yaw_brake": "hydraulic yaw brakes",
    },
}
#: fault kinds that need the peripheral devices in the plant
DEVICE_FAULT_KINDS = (*FAULT_DEVICES, "filter_pollution")


def device_fault_problem(f) -> tuple[str, str] | None:
    """(key, what is wrong) for a device fault without a valid device or value, else None."""
    if f.kind in FAULT_DEVICES:
        names = FAULT_DEVICES[f.kind]
        if f.device not in names:
            got = "missing" if f.device is None else f"{f.device!r} is unknown"
            return "device", f"{f.kind} needs device: one of {', '.join(names)} ({got})"
    elif f.kind == "filter_pollution":
        if f.value is None or not 0.0 <= f.value <= 10.0:
            return "value", (f"filter_pollution needs value: pollution 0..10 (R_filt (1 + value)), "
                             f"got {f.value!r}")
    return None


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Fault(_Strict):
    kind: str = Field(description=f"one of {', '.join(FAULT_KINDS)}")
    at_s: float = Field(ge=0, description="time the fault occurs [s]")
    blade: int | None = Field(None, ge=1, le=3, description="blade number for pitch faults")
    signal: str | None = Field(None, description="measurement name for sensor faults")
    element: int = Field(0, ge=0, le=2, description="element of a vector measurement (0-based)")
    value: float | None = Field(None, description="offset [signal unit], noise std, or runaway rate [rad/s]")
    device: str | None = Field(None, description="device name for device faults")

    @model_validator(mode="after")
    def _check(self):
        if self.kind not in FAULT_KINDS:
            raise ValueError(f"unknown fault {self.kind!r}; expected one of {', '.join(FAULT_KINDS)}")
        if self.kind.startswith("pitch_") and self.blade is None:
            raise ValueError(f"{self.kind} needs blade: 1..3")
        if self.kind == "pitch_runaway" and self.value is None:
            raise ValueError("pitch_runaway needs value: rate [rad/s]")
        if self.kind.startswith("sensor_"):
            if self.signal not in MEAS_NAMES:
                raise ValueError(f"{self.kind} needs signal: one of {', '.join(MEAS_NAMES)}")
            if self.element >= MEAS_NAMES[self.signal]:
                raise ValueError(f"{self.signal} has {MEAS_NAMES[self.signal]} element(s)")
            if self.kind != "sensor_stuck" and self.value is None:
                raise ValueError(f"{self.kind} needs value")
        return self


#: the operator's commands that act on the plant between two steps rather than through the
#: supervisor (:mod:`wtsim.ui.operator` applies them, also in a run without the page), with
#: their value's range and unit: a nacelle yaw target (``yaw_auto``: back to the automatic
#: yaw), a new mean wind, a gust, the turbulence switched off (0) or on (1)
OPERATOR_COMMANDS: dict[str, tuple[float, float, str] | None] = {
    "yaw": (-180.0, 180.0, "nacelle yaw target [deg]"), "yaw_auto": None,
    "wind_mean": (0.0, 60.0, "mean wind [m/s]"), "wind_gust": (0.1, 20.0, "gust rise [m/s]"),
    "turbulence": (0.0, 1.0, "turbulence 0 off, 1 on")}


class Command(_Strict):
    at_s: float = Field(ge=0, description="time of the operator command [s]")
    command: Literal["start", "normal_stop", "emergency_stop", "reset", "yaw", "yaw_auto", "wind_mean",
                     "wind_gust", "turbulence"]
    value: float | None = Field(None, description="the value of yaw [deg], wind_mean [m/s], wind_gust [m/s], "
                                "turbulence (0 off, 1 on)")

    @model_validator(mode="after")
    def _check(self):
        rng = OPERATOR_COMMANDS.get(self.command)
        if rng is None and self.value is not None:
            raise ValueError(f"{self.command} takes no value")
        if rng is not None:
            lo, hi, what = rng
            if self.value is None or not lo <= self.value <= hi:
                raise ValueError(f"{self.command} needs value: {what} in {lo:g}..{hi:g}, got {self.value!r}")
            if self.command == "turbulence" and self.value not in (0.0, 1.0):
                raise ValueError(f"turbulence needs value 0 (off) or 1 (on), got {self.value!r}")
        return self

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        d = handler(self)
        if self.value is None:         # a supervisor command records (and digests) as before
            d.pop("value", None)
        return d
