"""The commissioning test suite: scenario files with pass/fail checks for any turbine.

``wtsim test --suite commissioning --turbine T --controller C`` writes the suite's
scenario files into ``OUT/suite/`` and runs them (:mod:`wtsim.post.verdicts`).  Every
wind speed, time and limit is derived from the turbine's rated data (process file and
deck: rated power and generator speed, cut-in and cut-out wind, the supervisor's trip
levels and pitch rates, the rated wind speed of the steady operating point) or from
IEC 61400-1 practice, and written into the scenario's ``expect:`` list, where the user
can edit it and rerun ``wtsim test OUT/suite/``.

Scenarios (each tens of seconds to two minutes of simulated time):

* start-up from parked at low, rated and high wind: production reached, no trip, the
  generator speed below the overspeed trip level less 5 % of rated (a transient of normal
  operation must not trip); "in time" is the supervisor's pitch ramp from feather at its
  start-up rate and an allowance for the spin-up (:data:`START_ALLOWANCE_S`);
* normal stop and emergency stop from partial and full load: parked in time (the ramp to
  feather at the stop's rate and :data:`STOP_ALLOWANCE_S`), no trip, no overspeed, the pitch
  rate within the actuator's limit;
* overspeed with a stuck blade (IEC 61400-1 DLC 2.1/2.2, a control system fault): the
  overspeed trip, the speed below the maximum n_max (:data:`NMAX_OVER_TRIP` x the trip
  level n_A: IEC 61400-1 ed. 3, 3.30 and 7.4.3), parked afterwards;
* grid loss (DLC 2.3 without the gust) and a ride-through voltage dip (DFIG, when the
  turbine has an electrical section): the grid trip within the ride-through time, the
  speed below n_max; through the dip, production without a trip;
* cut-out wind and restart: the high-wind stop, standby, production again once the wind
  has fallen (supervisor hysteresis), the speed below the overspeed trip level throughout;
  standby in time is the filtered wind's crossing and the ramp to feather at the normal
  stop's rate, production again the filtered wind's fall and the ramp from feather at the
  start-up rate (the rotor idles in standby: 10 s for the hand-over), each at least the
  former fixed windows;
* extreme operating gust at rated wind (EOG, IEC 61400-1 6.3.2.2, as in DLC 2.3 without the
  grid loss): no trip, the speed below the trip level less 5 % of rated;
* yaw misalignment recovery (devices): the misalignment below 5 deg within 100 s;
* generator-speed sensor stuck and noisy, pitch-angle sensor offset: speed below n_max
  (stuck), no trip and rated power held within 5 % (noise, offset);
* device faults (devices): gearbox oil pump failure (the low-oil-pressure trip, parked),
  HSS brake failure during a normal stop (the rotor, turning either way, below the brake
  speed by pitch alone), yaw brake failure (a 20 deg misalignment recovered without the
  brakes, no trip).  Each brake scenario also checks that the failed brake gave no torque
  (HSSBrTq, YawBrTq 0 from 1 s after the fault), so that it tests what it says.  The plant
  has no aerodynamic yaw moment yet (devices/yaw.py: ``yaw_load_torque_n_m`` 0), so a nacelle
  drifting without its yaw brakes cannot be tested: the yaw brake check is that the yaw
  system works without them.

References: IEC 61400-1 ed. 3 (2005) sections 3.30, 6.3.2.2, 7.4; the report's chapter 6
(supervisory control); control/supervisor.py and control/protection.py for the states
and trip codes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import yaml

#: steady operation and stops: the generator speed below this x rated (IEC 61400-1 ed. 3,
#: 7.4.2: the control system keeps the turbine within its normal operating limits)
NORMAL_SPEED_RATIO = 1.1
#: transients of normal operation (start-up, operating gust): below the overspeed trip level
#: n_A by this fraction of rated, so that no transient of normal operation trips
TRANSIENT_MARGIN = 0.05
#: n_max, the speed the protection system must keep the rotor below in a fault, over n_A
#: (IEC 61400-1 ed. 3, 3.30 and 7.4.3 leave n_max to the design; 1.125 n_A, i.e. 1.35 x rated
#: for a trip at 1.2 x rated, is the value wtsim writes: edit it to the design's)
NMAX_OVER_TRIP = 1.125
#: start-up: after the supervisor's pitch ramp from feather (feather / startup rate), this
#: allowance [s] for the rotor to spin up to the cut-in speed and the generator to connect;
#: the window is at least START_WINDOW_MIN_S
START_ALLOWANCE_S = 50.0
START_WINDOW_MIN_S = 100.0
#: stops: after the pitch ramp to feather at the stop's rate, this allowance [s] for the rotor
#: to slow to the brake speed; the windows are at least the STOP_WINDOW_MIN_S of each stop
STOP_ALLOWANCE_S = 25.0
STOP_WINDOW_MIN_S = {"normal_stop": 60.0, "emergency_stop": 40.0}


def _window(ramp_s: float, allowance_s: float, least_s: float) -> float:
    """A check's time window [s]: the ramp and the allowance, up to the next 10 s, at least
    ``least_s``."""
    return max(least_s, 10.0 * math.ceil((ramp_s + allowance_s) / 10.0 - 1e-9))


@dataclass(frozen=True)
class SuiteCase:
    name: str
    description: str
    scenario: dict

    @property
    def checks(self) -> list[str]:
        return list(self.scenario.get("expect", ()))


def _r(x: float, nd: int = 1) -> float:
    return round(float(x), nd)


def commissioning_cases(turbine_name: str, controller: str, turbine=None) -> list[SuiteCase]:
    """The suite's scenarios for ``turbine_name`` (loaded unless ``turbine`` is given)."""
    from wtsim.model.turbine import load_turbine
    from wtsim.post.verdicts import rated_values
    tb = turbine if turbine is not None else load_turbine(turbine_name)
    p = tb.process
    op, sup, act = p.operation, p.supervisor, p.pitch_actuator
    rated = rated_values(tb)
    u_r = rated["Wind1VelX"]
    if not math.isfinite(u_r):
        u_r = 0.5 * (op.cut_in_wind_m_s + op.cut_out_wind_m_s)
    u_low = _r(op.cut_in_wind_m_s + 0.4 * (u_r - op.cut_in_wind_m_s))
    u_part = _r(op.cut_in_wind_m_s + 0.6 * (u_r - op.cut_in_wind_m_s))
    u_rated = _r(u_r)
    u_above = _r(u_r + 0.35 * (op.cut_out_wind_m_s - u_r))
    u_high = _r(op.cut_out_wind_m_s - 0.2 * (op.cut_out_wind_m_s - u_r))
    over = sup.overspeed_ratio
    nmax = _r(over * NMAX_OVER_TRIP, 3)
    normal = NORMAL_SPEED_RATIO
    transient = _r(over - TRANSIENT_MARGIN, 3)
    rate_lim = _r(act.max_rate_deg_s * 1.05, 2)          # the numerical derivative's 5 % margin
    brake = _r(sup.brake_speed_ratio, 3)
    base = {"turbine": turbine_name, "controller": controller}
    # the cut-out scenario: the wind rises in 2 m/s steps from 2 m/s below cut-out to 2 m/s
    # above it until the filtered wind (wind_filter_s) stops the turbine, then falls to the
    # full-load wind, below cut-out minus the restart hysteresis, until it restarts
    tau = sup.wind_filter_s
    co = op.cut_out_wind_m_s
    ramp_down = 10.0 * math.ceil((0.7 * tau + sup.feather_deg / sup.normal_stop_rate_deg_s) / 10.0 - 1e-9)
    t_down = _r(max(50.0, 1.7 * tau, ramp_down))
    ramp_up = 10.0 * math.ceil(sup.feather_deg / sup.startup_rate_deg_s / 10.0 - 1e-9) + 10.0
    t_restart = _r(tau * math.log(max(co + 1.5 - u_above, 1.0) / max(co - sup.restart_hysteresis_m_s - u_above,
                                                                     0.5)) + max(60.0, ramp_up))

    def case(name, desc, duration, wind, expect, yaw_error_deg=None, **kw):
        sc = {"description": desc, **base, "duration_s": float(duration), "wind": {"spec": str(wind)}}
        if yaw_error_deg is not None:
            sc["wind"]["yaw_error_deg"] = float(yaw_error_deg)
        sc.update(kw)
        sc["expect"] = expect
        return SuiteCase(name, desc, sc)

    t_start = _window(sup.feather_deg / sup.startup_rate_deg_s, START_ALLOWANCE_S, START_WINDOW_MIN_S)
    stop_rate = {"normal_stop": sup.normal_stop_rate_deg_s, "emergency_stop": sup.emergency_rate_deg_s}

    def startup(name, u, label):
        end = t_start + 20.0
        return case(name, f"start-up from parked at {label} wind ({u:g} m/s)", end, u, [
            f"state == production within {t_start:g} s after command",
            "no trip",
            f"max(GenSpeed) < {transient:g} * rated(GenSpeed)",
            f"min(GenSpeed, {end - 10:g}..{end:g}) > 0",
        ], initial_state="parked", commands=[{"at_s": 2.0, "command": "start"}])

    def stop(name, u, label, command):
        within = _window(sup.feather_deg / stop_rate[command], STOP_ALLOWANCE_S, STOP_WINDOW_MIN_S[command])
        return case(name, f"{command.replace('_', ' ')} from {label} load ({u:g} m/s)", 20 + within, u, [
            f"state == parked within {within:g} s after command",
            "no trip",
            f"max(GenSpeed) < {normal:g} * rated(GenSpeed)",
            f"max(abs(rate(BldPitch1))) <= {rate_lim:g}",
        ], commands=[{"at_s": 10.0, "command": command}])

    cases = [
        startup("startup_low_wind", u_low, "low"),
        startup("startup_rated_wind", u_rated, "rated"),
        startup("startup_high_wind", u_high, "high"),
        stop("normal_stop_partial_load", u_part, "partial", "normal_stop"),
        stop("normal_stop_full_load", u_above, "full", "normal_stop"),
        stop("emergency_stop_partial_load", u_part, "partial", "emergency_stop"),
        stop("emergency_stop_full_load", u_above, "full", "emergency_stop"),
        case("overspeed_stuck_blade", "overspeed with blade 1's pitch stuck, wind step to cut-out", 80,
             f"step:{u_above:g},{op.cut_out_wind_m_s:g}@15", [
                 "trip == overspeed within 40 s after fault",
                 f"max(GenSpeed) < {nmax:g} * rated(GenSpeed)",
                 "state == parked within 50 s after trip",
             ], faults=[{"kind": "pitch_stuck", "at_s": 5.0, "blade": 1}]),
        case("grid_loss_full_load", f"grid loss at full load ({u_above:g} m/s)", 70, u_above, [
            "trip == grid within 1 s after fault",
            f"max(GenSpeed) < {nmax:g} * rated(GenSpeed)",
            "state == parked within 50 s after fault",
        ], faults=[{"kind": "grid_loss", "at_s": 10.0}]),
        case("cut_out_and_restart", f"wind above cut-out ({co + 2:g} m/s), stop, and restart at {u_above:g} m/s",
             t_down + t_restart + 20, f"step:{co - 2:g},{co:g},{co + 2:g},{u_above:g}@5,15,{t_down:g}", [
                 f"trip == high_wind within {t_down - 5:g} s after t=5",
                 f"state == standby within {t_down - 5:g} s after t=5",
                 f"state == production within {t_restart:g} s after t={t_down:g}",
                 "trip != overspeed",
                 # the restart from standby hands over to the controller at speed: below the trip level
                 f"max(GenSpeed) < {over:g} * rated(GenSpeed)",
             ]),
        case("eog_rated_wind", f"extreme operating gust at rated wind ({u_rated:g} m/s)", 45,
             f"eog:{u_rated:g}@10", [
                 "no trip",
                 f"max(GenSpeed) < {transient:g} * rated(GenSpeed)",
                 "state == production",
             ]),
        case("gen_speed_sensor_stuck", f"generator-speed sensor stuck at full load ({u_above:g} m/s)", 60,
             u_above, [
                 f"max(GenSpeed) < {nmax:g} * rated(GenSpeed)",
             ], faults=[{"kind": "sensor_stuck", "at_s": 10.0, "signal": "meas_gen_speed_rad_s"}]),
        case("gen_speed_sensor_noise", f"noisy generator-speed sensor at full load ({u_above:g} m/s)", 60,
             u_above, [
                 "no trip",
                 f"max(GenSpeed) < {normal:g} * rated(GenSpeed)",
                 "mean(GenPwr, 20..60) within 5 % of rated(GenPwr)",
             ], faults=[{"kind": "sensor_noise", "at_s": 0.0, "signal": "meas_gen_speed_rad_s",
                         "value": _r(0.02 * op.rated_gen_speed_rad_s, 3)}]),
        case("pitch_sensor_offset", f"blade 1 pitch-angle sensor reads 2 deg high ({u_above:g} m/s)", 60,
             u_above, [
                 "no trip",
                 f"max(GenSpeed) < {normal:g} * rated(GenSpeed)",
                 "mean(GenPwr, 30..60) within 5 % of rated(GenPwr)",
             ], faults=[{"kind": "sensor_offset", "at_s": 10.0, "signal": "meas_blade_pitch_rad", "element": 0,
                         "value": _r(math.radians(2.0), 5)}]),
    ]
    if p.electrical is not None:
        cases.append(case("voltage_dip_ride_through", f"50 % voltage dip for 0.5 s at full load "
                          f"({u_above:g} m/s), DFIG", 20, u_above, [
                              "no trip",
                              "state == production",
                              f"max(GenSpeed) < {normal:g} * rated(GenSpeed)",
                          ], generator="dfig", grid="dip:0.5,0.5@5"))
    if p.devices is not None:
        dev = {"devices": True}
        cases += [
            case("yaw_misalignment_recovery", f"20 deg yaw misalignment at {u_part:g} m/s, recovered by the yaw "
                 "system", 120, u_part, [
                     "abs(YawMis) < 5 within 100 s",
                     "no trip",
                 ], yaw_error_deg=20.0, **dev),
            # the brakes fail before the yaw system starts to align the nacelle: it must align
            # without them; the last check proves they gave no torque (the scenario is what it says)
            case("yaw_brake_failure", f"yaw brakes fail at {u_part:g} m/s, then a 20 deg misalignment is "
                 "recovered without them", 120, u_part, [
                     "no trip",
                     "abs(YawMis) < 5 within 100 s",
                     "max(abs(YawBrTq)) <= 0 within 1 s after fault",
                 ], yaw_error_deg=20.0, faults=[{"kind": "brake_failure", "at_s": 5.0, "device": "yaw_brake"}],
                 **dev),
            # the rotor, turning either way, below the brake speed by pitch alone; the last check
            # proves the brake gave no torque
            case("hss_brake_failure_stop", f"HSS brake fails, then a normal stop at {u_part:g} m/s", 100, u_part, [
                "no trip",
                f"max(abs(GenSpeed)) < {brake:g} * rated(GenSpeed) within 70 s after command",
                "max(abs(HSSBrTq)) <= 0 within 1 s after fault",
            ], faults=[{"kind": "brake_failure", "at_s": 5.0, "device": "hss_brake"}],
                commands=[{"at_s": 10.0, "command": "normal_stop"}], **dev),
        ]
        if p.devices.gearbox is not None:
            cases.append(case("gearbox_oil_pump_failure", f"gearbox oil pump fails on a 45 degC day at rated wind "
                              f"({u_rated:g} m/s)", 90, u_rated, [
                                  "trip == low_oil_pressure within 15 s after fault",
                                  "state == parked within 70 s after fault",
                                  f"max(GenSpeed) < {normal:g} * rated(GenSpeed)",
                              ], faults=[{"kind": "pump_failure", "at_s": 10.0, "device": "gearbox_oil_pump"}],
                              ambient_temperature_c=45.0, **dev))
    return cases


def write_suite(cases: list[SuiteCase], out: Path) -> list[Path]:
    """Each case as ``OUT/suite/NAME.yaml`` (a commented scenario file); returns the paths."""
    folder = Path(out) / "suite"
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for c in cases:
        path = folder / f"{c.name}.yaml"
        text = (f"# wtsim commissioning suite: {c.description}\n"
                "# Limits from the turbine's rated data and IEC 61400-1 practice (wtsim.campaign.commissioning);\n"
                "# edit them and rerun with `wtsim test <this folder>`.\n")
        path.write_text(text + yaml.safe_dump(c.scenario, sort_keys=False, width=110))
        paths.append(path)
    return paths
