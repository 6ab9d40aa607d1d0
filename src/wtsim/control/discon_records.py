"""The host's tables of the Bladed-style DISCON interface: which avrSWAP record each
element of each measurement goes to, the settings a user may fix, and the protocol's
constants and the values the host accepts back, as OpenFAST's ServoDyn fills and checks
the swap array.

Record numbers live in :mod:`wtsim.control.swap` (looked up by name); the measurement and
command vectors in :mod:`wtsim.control.interface`.  The tables are checked against both
at import.  Used by the adapter :class:`wtsim.control.discon.DisconController` and the
compiled call :mod:`wtsim.control.discon_ffi`.

References: OpenFAST ServoDyn (``modules/servodyn/src/BladedInterface.f90``: ``CallBladedLegacyDLL``,
``Fill_avrSWAP``, ``Retrieve_avrSWAP``, ``CheckDLLReturnValues``, ``BladedInterface_End``),
see also ``/work/shared/reference/bladed_discon_interface.md``.
"""
from __future__ import annotations

import math

from wtsim.control import swap
from wtsim.control.interface import COMMANDS, MEAS, MEASUREMENTS

# --------------------------------------------------------------------------------------
# constants of the protocol (record numbers live in wtsim.control.swap)

STATUS_FIRST_CALL = 0
STATUS_TIME_STEP = 1
STATUS_FINAL_CALL = -1

MSG_CHARS = 1024
"""Characters of the MESSAGE argument (OpenFAST ``ErrMsgLen``); the buffer and
record 49 hold one more for the terminating NUL, as ServoDyn."""

PITCH_COLLECTIVE = 0
PITCH_INDIVIDUAL = 1
YAW_RATE_CONTROL = 0
PITCH_POSITION_ACTUATOR = 0
CONTACTOR_VALUES = frozenset({0, 1})
BRAKE_VALUES = frozenset({0, 1, 16})
BRAKE_TORQUE_FROM_RECORD = 16
YAW_FLAG_VALUES = frozenset({0.0, 4.0})

OUTNAME_SUFFIX = ".SrvD"
"""OpenFAST sends ``<OutFileRoot>.SrvD`` as avcOUTNAME (FAST_Subs.f90)."""

DT_RTOL = 1e-9
"""Relative tolerance of the "controller interval is an integer multiple of the
simulation step" check (ServoDyn uses EqualRealNos on the same product)."""

# measurement -> swap records (one record per element), keyed by the measurement's
# quantity: its interface name without the ``meas_`` sensor prefix
MEASUREMENT_RECORDS: dict[str, tuple[str, ...]] = {
    "gen_speed_rad_s": ("gen_speed",),
    "rotor_speed_rad_s": ("rotor_speed",),
    "blade_pitch_rad": ("blade1_pitch", "blade2_pitch", "blade3_pitch"),
    "gen_torque_n_m": ("gen_torque",),
    "elec_power_w": ("elec_power",),
    "shaft_power_w": ("shaft_power",),
    "hub_wind_speed_m_s": ("hub_wind_speed",),
    "yaw_error_rad": ("yaw_error",),
    "nacelle_yaw_rad": ("nacelle_yaw_from_north",),
    "rotor_azimuth_rad": ("rotor_azimuth",),
    "tower_top_acc_fa_m_s2": ("tower_top_acc_fa",),
    "tower_top_acc_ss_m_s2": ("tower_top_acc_ss",),
    "blade_root_moop_n_m": ("blade1_root_moop", "blade2_root_moop", "blade3_root_moop"),
    "blade_root_moip_n_m": ("blade1_root_moip", "blade2_root_moip", "blade3_root_moip"),
    "lss_torque_n_m": ("lss_torque",),
}
"""Which avrSWAP record each element of each measurement goes to.  Blade records
beyond ``n_blades`` are not sent."""

PER_BLADE_MEASUREMENTS = frozenset({"blade_pitch_rad", "blade_root_moop_n_m", "blade_root_moip_n_m"})

MEAS_PREFIX = "meas_"


def quantity(signal_name: str) -> str:
    """Key of :data:`MEASUREMENT_RECORDS` for an interface measurement name."""
    return signal_name.removeprefix(MEAS_PREFIX)


def measurement_slice(key: str) -> slice:
    """Slice of the measurement vector holding quantity ``key``."""
    for sig in MEASUREMENTS:
        if quantity(sig.name) == key:
            return MEAS[sig.name]
    raise KeyError(f"no measurement {key!r} in wtsim.control.interface.MEASUREMENTS")


INDIVIDUAL_PITCH_DEMANDS = ("blade1_pitch_demand", "blade2_pitch_demand", "blade3_pitch_demand")

SETTING_RECORDS = frozenset({
    "pitch_setpoint_below_rated", "min_pitch", "max_pitch", "min_pitch_rate", "max_pitch_rate",
    "power_demand", "optimal_mode_gain", "min_gen_speed", "optimal_mode_max_speed",
    "gen_speed_demand_above_rated", "gen_torque_demand_above_rated", "pitch_control_mode",
    "air_density", "average_wind_speed",
})
"""Records a user may set through ``extra_records`` (ServoDyn takes them from its
input file; default 0 as in OpenFAST's NREL-5MW ServoDyn deck)."""

# records the adapter writes itself on every call (never constants)
_DYNAMIC_RECORDS = frozenset({"status", "current_time", "current_pitch_demand", "gen_contactor"}) | frozenset(
    r for recs in MEASUREMENT_RECORDS.values() for r in recs)


def nint(x: float) -> int:
    """Fortran NINT: nearest integer, halves away from zero (ServoDyn rounds the
    flags it reads back with NINT; Python's round() rounds halves to even)."""
    return int(math.copysign(math.floor(abs(x) + 0.5), x))


def _check_tables() -> None:
    names = [quantity(s.name) for s in MEASUREMENTS]
    if sorted(MEASUREMENT_RECORDS) != sorted(names):
        raise AssertionError("MEASUREMENT_RECORDS must map exactly the quantities of interface.MEASUREMENTS; "
                             f"missing {sorted(set(names) - set(MEASUREMENT_RECORDS))}, "
                             f"extra {sorted(set(MEASUREMENT_RECORDS) - set(names))}")
    for s in MEASUREMENTS:
        recs = MEASUREMENT_RECORDS[quantity(s.name)]
        if len(recs) != s.size:
            raise AssertionError(f"{s.name}: {s.size} elements but {len(recs)} records")
        for r in recs:
            if swap.record(r).direction != "in":
                raise AssertionError(f"{s.name}: record {r} is not a host->DLL record")
    if {s.name for s in COMMANDS} != {"gen_torque_demand_n_m", "pitch_demand_rad", "yaw_rate_demand_rad_s",
                                      "gen_contactor", "shaft_brake"}:
        raise AssertionError("interface.COMMANDS changed: update DisconController._retrieve")
    for n in SETTING_RECORDS:
        if swap.record(n).direction != "in":
            raise AssertionError(f"setting record {n} is not a host->DLL record")


_check_tables()
