"""Supervisory (status) control: operating states, stops, trips and operator commands.

The supervisor sits between the feedback controller (built-in baseline, DISCON
library or network bridge, whose demands are the ``fb_*`` signals) and the
plant.  In power production it passes the feedback demands through unchanged.
In the other states it overrides them, as a turbine's safety and status logic
does (report chapters 1 and 6: the process simulator tests this logic too).

States (``supervisor_state``)::

    0 parked       generator off, blades at feather, shaft brake applied
    1 start-up     brake released, blades pitch from feather towards fine pitch at the
                   start-up rate (held while the generator runs above rated speed);
                   power production begins once the generator speed reaches its
                   minimum speed and the feedback controller asks for at least the
                   pitch the ramp has reached (or the ramp is at fine pitch)
    2 production   feedback controller in charge
    3 normal stop  blades to feather at the normal-stop rate; generator stays on
                   while the speed is above its minimum, then opens; brake applied
                   below the brake speed; parked at standstill
    4 emergency    blades to feather at the emergency rate, generator off at once,
                   brake applied below the brake speed; parked at standstill
    5 standby      waiting for wind: blades at feather, generator off, brake released
                   (the rotor idles); entered when a stop for wind has feathered the blades

Transitions:

* operator commands ``start``, ``normal_stop``, ``emergency_stop``, ``reset``
  at scheduled times (scenario files);
* trips to emergency: generator overspeed (trip code 1);
* wind (the hub wind filtered with ``wind_filter_s``): a normal stop when the filtered
  wind exceeds cut-out (trip code 2) or, in power production, falls below cut-in by
  ``low_wind_hysteresis_m_s`` (code 7); these stops end in standby instead of parked,
  and from standby the turbine starts up by itself (clearing the code) once the
  filtered wind lies between cut-in and cut-out minus ``restart_hysteresis_m_s``;
* a normal stop on a device protection trip (codes 3 gearbox oil hot, 4 generator
  winding hot, 5 low gearbox oil pressure; ``control/protection.py``);
* an emergency stop on a grid fault (trip code 6), from the grid voltage and
  frequency at the point of connection (``grid_voltage_pu``, ``grid_frequency_hz``
  of ``external/grid.py``, read directly as a grid protection relay does; a
  ``grid_loss`` fault is voltage 0 there):

  - under-voltage, low-voltage ride-through (LVRT): once the voltage falls below
    the continuous operating level (the last corner of the envelope, 0.9 pu by
    default), the time tau since then is counted; the turbine must ride through
    while the voltage stays at or above the envelope V_lvrt(tau), piecewise
    linear through its corners (default, after FERC Order 661-A App. G with the
    zero-voltage ride-through of its 2005 revision: 0 pu for 0.15 s, 0.15 pu until
    0.625 s, rising linearly to 0.9 pu at 3 s), and trips as soon as the voltage is
    below it -- so a lost grid (0 pu) trips 0.15 s after the loss, and a voltage
    held below 0.9 pu trips at 3 s;
  - over-voltage (ANSI 59, definite time): above ``max_voltage_pu`` (1.1) for
    ``overvoltage_time_s`` (1 s);
  - frequency (ANSI 81 U/O): outside ``min_frequency_pu`` .. ``max_frequency_pu``
    of nominal (0.95 .. 1.03: 47.5 .. 51.5 Hz at 50 Hz, the ENTSO-E RfG
    2016/631 range) for ``frequency_time_s`` (0.5 s).

  A grid fault in start-up, production or a normal stop makes an emergency stop
  (the generator cannot hold the rotor without the grid: fast pitch to feather,
  generator contactor open); parked, the trip is latched so that no start-up
  begins before a reset;
* an emergency stop on a converter fault (trip code 8): the converter's trip relay
  (``converter_fault``, of :mod:`wtsim.dynamics.electric.converter_status`; scenario
  fault ``converter_trip``) -- without the converter the generator makes no torque, so
  the rotor must be stopped by pitch; parked, the trip is latched as a grid fault's.

Every other trip stays latched (no automatic restart) until ``reset`` and then
``start``; ``start`` from standby is accepted too, ``normal_stop`` in standby parks.  The state and the trip code are output channels (``SupState``,
``SupTrip``), so the state sequence is in the ``.out`` file.  Yaw, hydraulic
pump and cooling logic join when the peripheral devices are in the plant.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field, field_validator

from wtsim.control.interface import CMD, COMMANDS, FEEDBACK, MEAS, MEASUREMENTS, N_CMD, N_MEAS
from wtsim.sim.block import Block, Params, Signal

PARKED, STARTUP, PRODUCTION, NORMAL_STOP, EMERGENCY, STANDBY = 0, 1, 2, 3, 4, 5
STATE_NAMES = ("parked", "start-up", "production", "normal stop", "emergency stop", "standby")
COMMAND_CODES = {"start": 1, "normal_stop": 2, "emergency_stop": 3, "reset": 4}
TRIP_OVERSPEED, TRIP_HIGH_WIND, TRIP_GRID, TRIP_LOW_WIND, TRIP_CONVERTER = 1, 2, 6, 7, 8
#: default low-voltage ride-through envelope: (time since the voltage fell below the
#: last corner's level [s], voltage [pu]) corners (see the module docstring)
LVRT_DEFAULT: tuple[tuple[float, float], ...] = ((0.0, 0.0), (0.15, 0.0), (0.15, 0.15), (0.625, 0.15), (3.0, 0.9))


def check_lvrt_curve(curve) -> tuple[tuple[float, float], ...]:
    """The envelope's corners, checked: from t = 0, times non-decreasing, voltages in
    0..1 pu, the last (continuous operating level) above 0."""
    c = tuple((float(a), float(b)) for a, b in curve)
    if len(c) < 2:
        raise ValueError("needs at least two (time_s, voltage_pu) corners")
    if c[0][0] != 0.0 or any(b[0] < a[0] for a, b in zip(c, c[1:])):
        raise ValueError("corner times must start at 0 and not decrease")
    if any(not 0.0 <= v < 1.0 for _, v in c) or not c[-1][1] > 0.0:
        raise ValueError("corner voltages must lie in 0..1 pu, the last one above 0")
    return c


class GridProtection(Params):
    """Grid protection settings, trip code 6 (see the module docstring); the process
    file's ``supervisor.grid`` section."""
    lvrt_curve: tuple[tuple[float, float], ...] = Field(
        LVRT_DEFAULT, description="low-voltage ride-through envelope: [time after the voltage fell below the "
        "last corner's level [s], voltage [pu]] corners; trip below it")
    max_voltage_pu: float = Field(1.1, gt=1.0, le=2.0, description="over-voltage trip level [pu]")
    overvoltage_time_s: float = Field(1.0, gt=0, le=60, description="over-voltage trip delay [s]")
    min_frequency_pu: float = Field(0.95, gt=0.5, lt=1.0, description="under-frequency trip level / nominal [-]")
    max_frequency_pu: float = Field(1.03, gt=1.0, lt=1.5, description="over-frequency trip level / nominal [-]")
    frequency_time_s: float = Field(0.5, gt=0, le=60, description="frequency trip delay [s]")

    @field_validator("lvrt_curve")
    @classmethod
    def _lvrt(cls, v):
        return check_lvrt_curve(v)


class SupervisorParams(Params):
    overspeed_gen_speed_rad_s: float = Field(gt=0, description="generator overspeed trip level [rad/s]")
    min_gen_speed_rad_s: float = Field(ge=0, description="generator cut-in speed [rad/s]")
    brake_gen_speed_rad_s: float = Field(ge=0, description="shaft brake applied below this speed [rad/s]")
    standstill_gen_speed_rad_s: float = Field(1.0, gt=0, description="parked below this speed [rad/s]")
    cut_out_wind_m_s: float = Field(gt=0, le=60)
    cut_in_wind_m_s: float = Field(3.0, ge=0, le=30, description="cut-in wind speed [m/s]")
    rated_gen_speed_rad_s: float = Field(0.0, ge=0, description="start-up holds the pitch above this "
                                         "generator speed (0: never) [rad/s]")
    wind_filter_s: float = Field(30.0, gt=0, description="time constant of the wind filter [s]")
    restart_hysteresis_m_s: float = Field(3.0, ge=0, le=20, description="restart from standby below "
                                          "cut-out minus this [m/s]")
    low_wind_hysteresis_m_s: float = Field(0.5, ge=0, le=5, description="stop for low wind below cut-in "
                                           "minus this [m/s]")
    fine_pitch_rad: float = Field(0.0, ge=-0.2, le=0.5)
    feather_pitch_rad: float = Field(np.radians(90.0), gt=0, le=1.7)
    startup_rate_rad_s: float = Field(np.radians(2.0), gt=0, le=1.0)
    normal_stop_rate_rad_s: float = Field(np.radians(4.0), gt=0, le=1.0)
    emergency_rate_rad_s: float = Field(np.radians(8.0), gt=0, le=1.0)
    initial_state: int = Field(PRODUCTION, ge=0, le=5)
    initial_wind_m_s: float = Field(0.0, ge=0)
    command_times_s: tuple[float, ...] = ()
    command_codes: tuple[int, ...] = ()
    nominal_frequency_hz: float = Field(50.0, ge=40.0, le=70.0, description="grid nominal frequency [Hz]")
    grid: GridProtection = GridProtection()


@njit(cache=True)
def supervisor_output(t, x, u, y, p):
    # u: feedback commands [N_CMD], measurements [N_MEAS]
    nc = N_CMD
    state = int(x[0])
    for i in range(nc):
        y[i] = u[i]
    if state != PRODUCTION:
        y[0] = u[0] if (state == NORMAL_STOP and x[5] > 0.5) else 0.0   # torque
        for b in range(3):
            y[1 + b] = x[1 + b]                                        # pitch
        y[4] = 0.0                                                     # yaw rate
        y[5] = 1.0 if (state == NORMAL_STOP and x[5] > 0.5) else 0.0   # contactor
        y[6] = x[6]                                                    # brake
    y[nc] = x[0]
    y[nc + 1] = x[4]


@njit(cache=True, inline="always")
def _wind_code(code):
    return code == 2.0 or code == 7.0


@njit(cache=True)
def _command(code, state, new, x):
    """Transition requested by an operator command (codes as COMMAND_CODES)."""
    if code == 1 and (state == PARKED or state == STANDBY) and (x[4] == 0 or _wind_code(x[4])):
        x[4] = 0.0
        return STARTUP
    if code == 2 and (state == STARTUP or state == PRODUCTION):
        x[4] = 0.0                        # an operator stop ends parked
        return NORMAL_STOP
    if code == 2 and state == STANDBY:
        return PARKED
    if code == 3 and state != PARKED:
        return EMERGENCY
    if code == 4:
        x[4] = 0.0
    return new


@njit(cache=True)
def _lvrt_limit(tau, p, o):
    """Ride-through envelope voltage at time ``tau`` after the voltage fell below the
    continuous level: piecewise linear through the corners at p[o + 1 ..]."""
    m = int(p[o])
    ts = p[o + 1:o + 1 + m]
    vs = p[o + 1 + m:o + 1 + 2 * m]
    tq = tau + 1e-9                       # tau accumulates steps: resolve corners to 1 ns
    if tq >= ts[m - 1]:
        return vs[m - 1]
    k = 0
    for j in range(m):
        if ts[j] <= tq:
            k = j
    t0, t1 = ts[k], ts[k + 1]
    if t1 <= t0:
        return vs[k + 1]
    return vs[k] + (vs[k + 1] - vs[k]) * (tau - t0) / (t1 - t0)


@njit(cache=True)
def _grid_fault(dt, x, v, f, p, o):
    """Grid protection (under-voltage ride-through, over-voltage, frequency); advances
    its timers x[10..12] and returns True when the grid trips the turbine."""
    fn, vmax, t_ov, fmin, fmax, t_f = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4], p[o + 5]
    o_lv = o + 6
    m = int(p[o_lv])
    trip = False
    if v < p[o_lv + 2 * m]:               # below the continuous level (last corner)
        if v < _lvrt_limit(x[10], p, o_lv):
            trip = True
        x[10] += dt
    else:
        x[10] = 0.0
    if v > vmax:
        if x[11] >= t_ov - 1e-9:
            trip = True
        x[11] += dt
    else:
        x[11] = 0.0
    if f < fmin * fn or f > fmax * fn:
        if x[12] >= t_f - 1e-9:
            trip = True
        x[12] += dt
    else:
        x[12] = 0.0
    return trip


@njit(cache=True, inline="always")
def _electrical_trip(state, new, x, code):
    """A grid or converter fault: an emergency stop from start-up, production, a normal stop
    or standby (trip code ``code``); parked, the code is latched so that no start-up begins
    before a reset.  Returns the new state."""
    if state != PARKED and state != EMERGENCY and new != EMERGENCY:
        x[4] = float(code)
        return EMERGENCY
    if state == PARKED and x[4] == 0.0:
        x[4] = float(code)
    return new


@njit(cache=True)
def supervisor_update(t, dt, x, u, p):
    # p: overspeed, min speed, brake speed, cut-out, wind tau, fine, feather,
    #    startup rate, stop rate, emergency rate, n_cmd, times[n], codes[n], standstill,
    #    grid: nominal f, max V, over-voltage time, min f, max f, frequency time, m, times[m], V[m]
    nc = N_CMD
    gen_speed = u[nc + 0]
    wind = u[nc + 8]
    ovs, wmin, wbrk, vout, tau = p[0], p[1], p[2], p[3], p[4]
    fine, feather, r_su, r_ns, r_es = p[5], p[6], p[7], p[8], p[9]
    n = int(p[10])
    o_w = 12 + 2 * n + 6 + 1 + 2 * int(p[12 + 2 * n + 6])   # cut-in, restart and low-wind hysteresis
    state = int(x[0])
    x[7] += (1.0 - np.exp(-dt / tau)) * (wind - x[7])        # filtered wind
    new = state
    # ---- operator commands: scheduled ones due in [t, t + dt), then a new network code
    while int(x[8]) < n and p[11 + int(x[8])] < t + dt - 1e-12:
        new = _command(int(p[11 + n + int(x[8])]), state, new, x)
        x[8] += 1
    net = int(u[nc + N_MEAS])
    if net != int(x[9]) and net != 0:
        new = _command(net, state, new, x)
    x[9] = net
    # ---- trips
    if state != PARKED and state != EMERGENCY and gen_speed > ovs:
        new = EMERGENCY
        x[4] = 1.0
    if u[nc + N_MEAS + 2] > 0.5:          # the converter reports a trip
        new = _electrical_trip(state, new, x, TRIP_CONVERTER)
    if _grid_fault(dt, x, u[nc + N_MEAS + 3], u[nc + N_MEAS + 4], p, 12 + 2 * n):
        new = _electrical_trip(state, new, x, TRIP_GRID)
    if state == PRODUCTION and new == PRODUCTION and x[7] > vout:
        new = NORMAL_STOP
        x[4] = 2.0
    vin = p[o_w]
    if state == PRODUCTION and new == PRODUCTION and x[7] < vin - p[o_w + 2]:
        new = NORMAL_STOP
        x[4] = float(TRIP_LOW_WIND)
    if (state == STANDBY and new == STANDBY and vin <= x[7] < vout - p[o_w + 1]
            and (x[4] == 0.0 or _wind_code(x[4]))):
        new = STARTUP
        x[4] = 0.0
    prot = u[nc + N_MEAS + 1]
    if prot != 0.0 and (state == PRODUCTION or state == STARTUP) and new == state:
        new = NORMAL_STOP
        x[4] = prot
    if new != state:
        # entering a state: pitch commands start from the measured pitch
        for b in range(3):
            x[1 + b] = u[nc + 2 + b]
        if new == NORMAL_STOP:
            x[5] = 1.0 if state == PRODUCTION else 0.0
        if new == STARTUP:
            x[6] = 0.0
        state = new
        x[0] = state
    # ---- state actions
    if state == STARTUP:
        # pitch from feather at the start-up rate, held while the generator is above its
        # rated speed (high wind); the feedback controller takes over once the generator
        # runs at its minimum speed and asks for no less pitch than the start-up ramp has
        # reached (or the ramp is at fine pitch), so its first demand continues the ramp
        hold = p[o_w + 3] > 0.0 and gen_speed > p[o_w + 3]
        if not hold:
            for b in range(3):
                x[1 + b] = max(fine, x[1 + b] - r_su * dt)
        if gen_speed >= wmin and (u[1] >= x[1] - 1e-4 or x[1] <= fine + 1e-9):
            x[0] = PRODUCTION
    elif state == NORMAL_STOP or state == EMERGENCY:
        r = r_ns if state == NORMAL_STOP else r_es
        for b in range(3):
            x[1 + b] = min(feather, x[1 + b] + r * dt)
        if gen_speed < wmin:
            x[5] = 0.0
        if state == NORMAL_STOP and _wind_code(x[4]):
            # a stop for wind: once feathered the rotor may idle, the generator is off
            if x[1] >= feather - 1e-6 and x[2] >= feather - 1e-6 and x[3] >= feather - 1e-6:
                x[5] = 0.0
                x[0] = STANDBY
        else:
            if gen_speed < wbrk:
                x[6] = 1.0
            if abs(gen_speed) < p[11 + 2 * n] and x[1] >= feather - 1e-6:
                x[0] = PARKED
    elif state == PARKED:
        x[6] = 1.0
        for b in range(3):
            x[1 + b] = feather
    elif state == STANDBY:
        x[6] = 0.0
        for b in range(3):
            x[1 + b] = feather


class Supervisor(Block):
    """Operating-state logic between the feedback controller and the plant."""

    inputs = FEEDBACK + MEASUREMENTS + (
        Signal("operator_command_code", "-", 1, "network operator command (edge-triggered)"),
        Signal("protection_trip_code", "-", 1, "device protection trip (0 none)"),
        Signal("converter_fault", "-", 1, "the converter reports a trip (1)"),
        Signal("grid_voltage_pu", "-", 1, "grid voltage at the point of connection, per unit"),
        Signal("grid_frequency_hz", "Hz", 1, "grid frequency at the point of connection"),)
    outputs = COMMANDS + (
        Signal("supervisor_state", "-", 1, "0 parked, 1 start-up, 2 production, 3 normal stop, 4 emergency, "
               "5 standby"),
        Signal("trip_code", "-", 1, "0 none, 1 overspeed, 2 high wind, 3-5 device protection, 6 grid fault, "
               "7 low wind, 8 converter fault"),
    )
    states = (
        Signal("supervisor_state", "-", 1, "operating state"),
        Signal("pitch_override_rad", "rad", 3, "pitch commands outside production"),
        Signal("trip_code", "-", 1, "latched trip"),
        Signal("generator_on", "-", 1, "contactor during a normal stop"),
        Signal("shaft_brake", "-", 1, "brake command"),
        Signal("wind_filtered_m_s", "m/s", 1, "filtered wind for cut-out"),
        Signal("next_command", "-", 1, "index of the next scheduled operator command"),
        Signal("last_operator_code", "-", 1, "last network operator command seen"),
        Signal("undervoltage_time_s", "s", 1, "time since the grid voltage fell below the continuous level"),
        Signal("overvoltage_time_s", "s", 1, "time the grid voltage has been above the trip level"),
        Signal("frequency_fault_time_s", "s", 1, "time the grid frequency has been out of range"),
    )
    feedthrough = frozenset(s.name for s in FEEDBACK)
    Params = SupervisorParams
    output_kernel = supervisor_output
    update_kernel = supervisor_update

    def pack_params(self) -> np.ndarray:
        p = self.params
        g = p.grid
        if len(p.command_times_s) != len(p.command_codes):
            raise ValueError("command times and codes differ in length")
        order = np.argsort(p.command_times_s, kind="stable")
        return np.array([p.overspeed_gen_speed_rad_s, p.min_gen_speed_rad_s, p.brake_gen_speed_rad_s,
                         p.cut_out_wind_m_s, p.wind_filter_s, p.fine_pitch_rad, p.feather_pitch_rad,
                         p.startup_rate_rad_s, p.normal_stop_rate_rad_s, p.emergency_rate_rad_s,
                         len(order), *np.asarray(p.command_times_s, float)[order],
                         *np.asarray(p.command_codes, float)[order], p.standstill_gen_speed_rad_s,
                         p.nominal_frequency_hz, g.max_voltage_pu, g.overvoltage_time_s, g.min_frequency_pu,
                         g.max_frequency_pu, g.frequency_time_s, len(g.lvrt_curve),
                         *(c[0] for c in g.lvrt_curve), *(c[1] for c in g.lvrt_curve),
                         p.cut_in_wind_m_s, p.restart_hysteresis_m_s, p.low_wind_hysteresis_m_s,
                         p.rated_gen_speed_rad_s],
                        dtype=np.float64)

    def initial_state(self) -> np.ndarray:
        p = self.params
        parked = p.initial_state == PARKED
        th = p.feather_pitch_rad if parked or p.initial_state == STANDBY else 0.0
        return np.array([p.initial_state, th, th, th, 0.0, 0.0, 1.0 if parked else 0.0,
                         p.initial_wind_m_s, 0.0, 0.0, 0.0, 0.0, 0.0])


assert MEAS["meas_gen_speed_rad_s"].start == 0 and MEAS["meas_hub_wind_speed_m_s"].start == 8
assert MEAS["meas_blade_pitch_rad"].start == 2 and N_MEAS == 21
assert CMD["gen_torque_demand_n_m"].start == 0 and CMD["shaft_brake"].start == 6
