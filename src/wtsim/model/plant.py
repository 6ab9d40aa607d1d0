"""Assembling the plant: the blocks of a turbine, wired by signal name.

The foundation plant (reduced, rigid): uniform wind -> rotor-effective
aerodynamics (Cp/Ct/Cq table) -> rigid rotor on a two-mass drive train ->
generator torque lag; electric pitch servos; ideal sensors; a controller (the
built-in NREL baseline or an external DISCON library).  All start from the steady
operating point of the initial wind.

Options replace blocks by the full models: ``aero="bem"`` (report 4.2),
``structure="linear"`` (report 4.1, with the BEM on flexible blades and the tower
drag), ``generator="dfig"`` with its grid (report 4.5), ``devices=True`` (report
ch. 3, 4.4: devices, thermal networks, auxiliary logic, device protection) and,
for a turbine with a substructure, the waves and Morison loads (report 5.2, 4.3).
The supervisor always sits between the controller and the plant.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wtsim.control.baseline import BaselineController
from wtsim.control.supervisor import COMMAND_CODES, PARKED, PRODUCTION, Supervisor, SupervisorParams
from wtsim.devices.pitch import PitchServo, PitchServoParams
from wtsim.devices.shaft_brake import ShaftBrake, ShaftBrakeParams
from wtsim.devices.sensors import (IdealSensorParams, IdealSensors, IdealSensorsFlexible,
                                   IdealSensorsWithRootMoments)
from wtsim.dynamics.aero.rotor_table import RotorAeroTable, RotorTableParams
from wtsim.dynamics.electric.torque_lag import GeneratorTorqueLag, TorqueLagParams
from wtsim.dynamics.structure.drivetrain import DrivetrainParams, TwoMassDrivetrain
from wtsim.errors import ConfigError
from wtsim.external.gravity import RotorGravity, RotorGravityParams
from wtsim.external.wind_spec import make_wind_block
from wtsim.model.operating_point import OperatingPoint, nominal_rotor_speed, steady_operating_point
from wtsim.model.run import Run
from wtsim.model.turbine import Turbine
from wtsim.sim.block import Block


@dataclass
class Plant:
    blocks: list[Block]
    dt: float
    operating_point: OperatingPoint
    controller: Block
    controller_label: str
    aero_model: str = "rotor_effective"      # as resolved from the options and the process file
    structure_model: str = "rigid"


# device fault (kind, device) -> (block, parameter, element or None); the names are
# declared once in wtsim.model.scenario.FAULT_DEVICES
_DEVICE_FAULT_TARGETS = {
    ("pump_failure", "gearbox_oil_pump"): ("gbx_oil", "pump_failure_at_s", None),
    ("pump_failure", "generator_water_pump"): ("gen_cooling", "pump_failure_at_s", None),
    ("pump_failure", "yaw_brake_pump"): ("yaw", "pump_failure_at_s", None),
    ("pump_failure", "hss_brake_pump"): ("hss_brake", "pump_failure_at_s", None),
    ("motor_failure", "gearbox_oil_pump_motor"): ("gbx_oil", "motor_failure_at_s", None),
    ("motor_failure", "generator_water_pump_motor"): ("gen_cooling", "motor_failure_at_s", None),
    ("motor_failure", "yaw_brake_pump_motor"): ("yaw", "motor_failure_at_s", None),
    ("motor_failure", "hss_brake_pump_motor"): ("hss_brake", "motor_failure_at_s", None),
    **{("motor_failure", f"yaw_motor_{i + 1}"): ("yaw", "drive_motor_failure_at_s", i) for i in range(3)},
    **{("motor_failure", f"pitch_motor_{i + 1}"): ("pitch", "drive_failure_at_s", i) for i in range(3)},
    ("brake_failure", "hss_brake"): ("hss_brake", "brake_failure_at_s", None),
    ("brake_failure", "yaw_brake"): ("yaw", "brake_failure_at_s", None),
}


def fault_parameters(faults, devices: bool = True) -> dict:
    """Scenario faults as the timed parameters of the blocks that carry them.

    ``devices``: the peripheral devices are in the plant (device faults need them).
    ``gearbox_faults``: the faults on the gearbox oil system, (index, kind, device) each,
    which a turbine without a gearbox refuses (:func:`_check_gearbox_faults`)."""
    from wtsim.control.interface import MEAS, N_MEAS
    from wtsim.model.scenario import DEVICE_FAULT_KINDS, FAULT_DEVICES, device_fault_problem
    assert set(_DEVICE_FAULT_TARGETS) == {(k, d) for k, v in FAULT_DEVICES.items() for d in v}
    inf = float("inf")
    pitch = {"stuck_at_s": [inf] * 3, "runaway_at_s": [inf] * 3, "runaway_rate_rad_s": [0.0] * 3}
    sens = {k: [inf] * N_MEAS for k in ("stuck_at_s", "offset_at_s", "noise_at_s")}
    sens.update(offset_value=[0.0] * N_MEAS, noise_std=[0.0] * N_MEAS)
    dev: dict[str, dict] = {"gbx_oil": {}, "gen_cooling": {}, "yaw": {"drive_motor_failure_at_s": [inf] * 3},
                            "hss_brake": {}, "pitch": {"drive_failure_at_s": [inf] * 3}}
    trip = grid_loss = converter = inf
    gearbox_faults: list[tuple[int, str, str | None]] = []    # (index, kind, device) on the gearbox oil system
    for i, f in enumerate(faults):
        if f.kind == "pitch_stuck":
            pitch["stuck_at_s"][f.blade - 1] = min(pitch["stuck_at_s"][f.blade - 1], f.at_s)
        elif f.kind == "pitch_runaway":
            pitch["runaway_at_s"][f.blade - 1] = f.at_s
            pitch["runaway_rate_rad_s"][f.blade - 1] = f.value
        elif f.kind.startswith("sensor_"):
            j = MEAS[f.signal].start + f.element
            if f.kind == "sensor_stuck":
                sens["stuck_at_s"][j] = f.at_s
            elif f.kind == "sensor_offset":
                sens["offset_at_s"][j], sens["offset_value"][j] = f.at_s, f.value
            else:
                sens["noise_at_s"][j], sens["noise_std"][j] = f.at_s, f.value
        elif f.kind in ("grid_loss", "converter_trip"):
            trip = min(trip, f.at_s)
            if f.kind == "grid_loss":
                grid_loss = min(grid_loss, f.at_s)
            else:
                converter = min(converter, f.at_s)
        elif f.kind in DEVICE_FAULT_KINDS:
            bad = device_fault_problem(f)
            if bad is not None:
                raise ConfigError(None, f"faults.{i}.{bad[0]}", bad[1])
            if not devices:
                raise ConfigError(None, f"faults.{i}.kind", f"{f.kind} acts on the peripheral device models: "
                                  "run with the devices in the plant (--devices, or devices: true in the scenario)")
            if f.kind == "filter_pollution" or _DEVICE_FAULT_TARGETS[(f.kind, f.device)][0] == "gbx_oil":
                gearbox_faults.append((i, f.kind, f.device))
            if f.kind == "filter_pollution":
                if "pollution_at_s" in dev["gbx_oil"]:
                    raise ConfigError(None, f"faults.{i}", "one filter_pollution fault per run "
                                      "(the filter's pollution steps once, at at_s)")
                dev["gbx_oil"].update(pollution_at_s=f.at_s, pollution_value=f.value)
                continue
            blk, key, el = _DEVICE_FAULT_TARGETS[(f.kind, f.device)]
            if el is None:
                dev[blk][key] = min(dev[blk].get(key, inf), f.at_s)
            else:
                dev[blk][key][el] = min(dev[blk][key][el], f.at_s)
        else:
            raise ConfigError(None, f"faults.{i}.kind", f"unknown fault {f.kind!r}")
    dev = {b: {k: tuple(v) if isinstance(v, list) else v for k, v in d.items()} for b, d in dev.items()}
    return {"pitch": {k: tuple(v) for k, v in pitch.items()},
            "sensors": {k: tuple(v) for k, v in sens.items()}, "trip_at_s": trip, "converter_trip_at_s": converter,
            "grid_loss_at_s": grid_loss, "devices": dev, "gearbox_faults": tuple(gearbox_faults)}


def _pitch(turbine, dt, th0, fx, devices: bool, aero_model: str) -> Block:
    pa = turbine.process.pitch_actuator
    if not devices:
        return PitchServo("pitch", PitchServoParams(
            natural_frequency_rad_s=pa.natural_frequency_rad_s, damping_ratio=pa.damping_ratio,
            delay_s=pa.delay_s, max_rate_rad_s=np.radians(pa.max_rate_deg_s),
            min_angle_rad=np.radians(pa.min_angle_deg), max_angle_rad=np.radians(pa.max_angle_deg),
            step_s=dt, initial_angle_rad=(th0, th0, th0), **fx["pitch"]))
    from wtsim.devices.pitch_servo_full import PitchServoFull, PitchServoFullParams
    spec = turbine.process.devices.pitch_servo
    connect = {"blade_root_moment_n_m": "aero.blade_root_moop_n_m"} if aero_model == "bem" else {
        "blade_root_moment_n_m": "ambient.blade_root_moment_n_m"}
    return PitchServoFull("pitch", PitchServoFullParams(spec=spec, step_s=dt, initial_angle_rad=(th0,) * 3,
                                                        **fx["pitch"], **fx["devices"]["pitch"]),
                          connect=connect)


#: a turbine without a gearbox (direct drive): what the gearbox, its oil system and its
#: heat exchanger gave the rest of the device plant, as constants (block ``no_gearbox``)
NO_GEARBOX_SIGNALS = [
    ("gbx_loss_torque_n_m", "N*m", 0.0, "no gearbox: no loss torque on the drive train"),
    ("gbx_heat_to_nacelle_w", "W", 0.0, "no gearbox: no housing or bearing heat into the nacelle"),
    ("hex_heat_loss_w", "W", 0.0, "no oil/water heat exchanger: no leakage heat"),
    ("gbx_oil_pump_loss_w", "W", 0.0, "no gearbox oil pump: no drive losses"),
    ("no_gearbox_oil_temp_k", "K", 0.0, "no gearbox oil: 0 K for the auxiliary logic and the protection (below "
     "every switch and trip level: the oil pump never goes to high speed, the water pump follows the windings)"),
    ("no_gearbox_oil_pressure_pa", "Pa", 0.0, "no gearbox oil circuit (the low-pressure trip needs the oil "
     "pump at high speed, which never comes)"),
    ("no_gearbox_oil_pump_high", "-", 0.0, "no gearbox oil pump: never at high speed"),
]


def _check_gearbox_faults(turbine, fx: dict) -> None:
    """A fault on the gearbox oil system of a turbine without one: one ConfigError."""
    if turbine.process.devices.gearbox is not None or not fx["gearbox_faults"]:
        return
    from wtsim.model.scenario import FAULT_DEVICES
    i, kind, device = fx["gearbox_faults"][0]
    what = f"{turbine.process.name} is a direct drive: no gearbox oil system"
    if kind == "filter_pollution":
        raise ConfigError(None, f"faults.{i}.kind", f"expected a fault of a device this turbine has ({what}, so no "
                          f"oil filter); got {kind!r}")
    have = [n for n in FAULT_DEVICES[kind] if _DEVICE_FAULT_TARGETS[(kind, n)][0] != "gbx_oil"]
    raise ConfigError(None, f"faults.{i}.device", f"expected one of {', '.join(have)} ({what}); got {device!r}")


def _devices(turbine, dt: float, initial_state: str, ambient_c: float, aero_model: str, fx: dict,
             dfig: bool = False) -> list[Block]:
    """Peripheral devices and thermal networks (report ch. 3, 4.4), cold start at ambient.

    The fail-safe hydraulic HSS brake replaces the simple ramped brake, the full pitch
    servo the reduced one (see :func:`_pitch`).  Coupled back into the plant: the
    gearbox loss torque (drive train or flexible structure), the yaw drive's nacelle
    angle (into the BEM's rotor yaw error) and, with the DFIG, its copper losses (into
    the generator thermal network).  Timed device faults come from ``fx``.

    Without a gearbox (a direct drive: no ``devices.gearbox``) there are no gearbox loss,
    oil-system and gearbox thermal blocks; the constants :data:`NO_GEARBOX_SIGNALS` stand
    for what they gave the others (no loss torque, no heat), the generator's cooling water
    comes straight from the radiator, and the brake acts on the rotor shaft (the deck's
    gear ratio 1).  The device sections are checked together first
    (:func:`wtsim.model.process.check_device_sections`)."""
    from wtsim.devices.auxiliary_logic import AuxiliaryLogicParams
    from wtsim.devices.aux_select import AutoAuxiliaryLogic, AuxCommandSelect, AuxSelectParams
    from wtsim.devices.brake import HssBrake, HssBrakeParams
    from wtsim.devices.generator_cooling import (GeneratorCooling, GeneratorCoolingParams, GeneratorLosses,
                                                 GeneratorLossParams)
    from wtsim.devices.sensor_models import sensor_bank
    from wtsim.devices.yaw import YawParams, YawSystem
    from wtsim.dynamics.thermal.brake_thermal import BrakeThermal, BrakeThermalParams
    from wtsim.dynamics.thermal.generator_thermal import GeneratorThermal, GeneratorThermalParams
    from wtsim.dynamics.thermal.networks import NacelleThermal, NacelleThermalParams
    from wtsim.model.process import check_device_sections
    from wtsim.sim.sources import constant

    proc = turbine.process
    check_device_sections(proc, turbine.process_file)
    _check_gearbox_faults(turbine, fx)
    d, th = proc.devices, proc.thermal
    geared = d.gearbox is not None
    fd = fx["devices"]                 # timed device faults, per block
    t0 = ambient_c + 273.15
    r_th = max(1, int(round(th.rate_s / dt)))
    r_brk = max(1, int(round(th.brake_rate_s / dt)))
    w = d.generator_cooling.water
    q = d.generator_cooling.pump.rated_flow_m3_s
    # with the DFIG its own copper losses per phase heat the windings; without the gearbox
    # HEX the cooling water enters the generator at the radiator outlet temperature
    gen_connect = ({"gen_stator_cu_loss_w": "generator.stator_copper_loss_w",
                    "gen_rotor_cu_loss_w": "generator.rotor_copper_loss_w"} if dfig else {}) | (
        {} if geared else {"hex_water_out_temp_k": "gen_cooling.radiator_out_temp_k"})
    return [
        constant("ambient", [("ambient_temp_k", "K", t0, "ambient air temperature"),
                             ("yaw_load_torque_n_m", "N*m", 0.0, "aerodynamic yaw moment (rigid plant: 0)"),
                             ("blade_root_moment_n_m", "N*m", (0.0, 0.0, 0.0),
                              "root bending moment for the pitch bearings (table aerodynamics: none)")]),
        *(_gearbox_blocks(d, th, dt, t0, r_th, fd) if geared else [constant("no_gearbox", NO_GEARBOX_SIGNALS)]),
        GeneratorLosses("gen_losses", GeneratorLossParams(spec=d.generator)),
        GeneratorCooling("gen_cooling", GeneratorCoolingParams(
            spec=d.generator_cooling, supply=d.supply, step_s=dt, initial_temp_k=t0, initial_running=False,
            **fd["gen_cooling"])),
        GeneratorThermal("gen_thermal", GeneratorThermalParams(
            spec=th.generator.model_copy(update={"initial_temp_k": t0}), losses=d.generator, water=w,
            rated_water_flow_m3_s=q, step_s=dt), rate=r_th, connect=gen_connect or None),
        NacelleThermal("nacelle", NacelleThermalParams(spec=th.nacelle, step_s=dt, initial_temp_k=t0), rate=r_th),
        HssBrake("hss_brake", HssBrakeParams(spec=d.hss_brake, supply=d.supply, gear_ratio=turbine.deck.gearbox_ratio,
                                             step_s=dt, initial_pressure_pa=1.5e7,
                                             initial_pressurised=initial_state != "parked",   # parked: applied
                                             **fd["hss_brake"])),
        BrakeThermal("brake_thermal", BrakeThermalParams(
            spec=th.brake, design_torque_n_m=d.hss_brake.design_torque_n_m,
            hss_inertia_kg_m2=d.hss_brake.hss_inertia_kg_m2, step_s=dt, initial_temp_k=t0), rate=r_brk),
        YawSystem("yaw", YawParams(spec=d.yaw, supply=d.supply, step_s=dt, initial_pressure_pa=1.5e7,
                                   initial_wind_direction_rad=0.0, **fd["yaw"])),
        AutoAuxiliaryLogic("aux", AuxiliaryLogicParams(spec=d.auxiliary_logic, step_s=dt), rate=10,
                           connect=None if geared else {"gbx_oil_sump_temp_k": "no_gearbox.no_gearbox_oil_temp_k"}),
        AuxCommandSelect("aux_select", AuxSelectParams()),
        sensor_bank("aux_sensors", proc.sensors, dt),
    ]


def _gearbox_blocks(d, th, dt: float, t0: float, r_th: int, fd: dict) -> list[Block]:
    """The gearbox's loss model, its lubrication and cooling system (with the oil/water
    heat exchanger in the generator's water loop) and its thermal network (report 3.2, 4.4)."""
    from wtsim.devices.gearbox import GearboxLosses, GearboxLossParams, GearboxLubrication, GearboxLubricationParams
    from wtsim.dynamics.thermal.gearbox_thermal import GearboxThermal, GearboxThermalParams
    w = d.generator_cooling.water
    q = d.generator_cooling.pump.rated_flow_m3_s
    return [
        GearboxLosses("gbx_losses", GearboxLossParams(spec=d.gearbox)),
        GearboxLubrication("gbx_oil", GearboxLubricationParams(
            spec=d.gearbox_oil, supply=d.supply, water=w, rated_water_flow_m3_s=q, step_s=dt,
            initial_temp_k=t0, initial_running=False, **fd["gbx_oil"])),
        GearboxThermal("gbx_thermal", GearboxThermalParams(
            spec=th.gearbox.model_copy(update={"initial_temp_k": t0}), losses=d.gearbox, oil=d.gearbox_oil.oil,
            rated_oil_flow_m3_s=d.gearbox_oil.pump.rated_flow_m3_s, step_s=dt), rate=r_th),
    ]


#: the grid of the BEM's rotor performance surface for the initial operating point
BEM_TABLE_TSR = np.arange(2.0, 14.0 + 1e-9, 0.25)
BEM_TABLE_PITCH_RAD = np.radians(np.arange(-2.0, 40.0 + 1e-9, 0.5))


def _with_bem_table(turbine):
    """The turbine with its rotor performance surface computed by the BEM model (used
    for the initial operating point, so that a BEM run starts at its own equilibrium):
    computed once for the deck, the process file's ``aero`` section and the code, then
    read from the disk cache (:func:`~wtsim.dynamics.aero.cp_table.cached_cp_table`)."""
    import dataclasses
    from wtsim.dynamics.aero.cp_table import cached_cp_table
    spec = turbine.process.aero
    perf = cached_cp_table(turbine, BEM_TABLE_TSR, BEM_TABLE_PITCH_RAD, layout=spec.layout,
                           n_elements=spec.n_elements, key=spec)
    return dataclasses.replace(turbine, performance=perf)


def _sensors(aero_model: str, flexible: bool, dt: float, seed: int, fx: dict) -> Block:
    par = IdealSensorParams(step_s=dt, seed=seed, **fx["sensors"])
    if flexible:        # root moments and tower-top accelerations of the structural model
        return IdealSensorsFlexible("sensors", par, connect={
            "blade_root_moop_n_m": "structure.blade_root_myc_n_m",
            "blade_root_moip_n_m": "structure.blade_root_mxc_n_m"})
    return (IdealSensors if aero_model == "rotor_effective" else IdealSensorsWithRootMoments)("sensors", par)


#: with the devices, the drive train (rigid or flexible) brakes with the hydraulic brake's
#: available Coulomb torque and solves the stick / slip itself, exactly for its step; the
#: brake block's own friction torque is its report (HSSBrTq) and heat
BRAKE_CAPACITY = {"hss_brake_torque_n_m": "hss_brake.hss_brake_available_torque_n_m"}


def _structure(turbine, op, th0, devices: bool = False) -> list[Block]:
    """The scheduled linear structural model (report 4.1) in place of the rigid drive train;
    its working-point set is built once per turbine and cached on disk.  With the BEM on the
    deck's AeroDyn nodes (``aero: layout``) the two blade maps of
    :mod:`wtsim.dynamics.aero.blade_map` carry the motions to the nodes and the loads back."""
    from wtsim.dynamics.aero.blade_map import STRUCTURE_CONNECT, blade_maps, turbine_layouts
    from wtsim.dynamics.structure.structure_block import LinearStructure
    from wtsim.model.derive import default_working_points
    spec, aspec = turbine.process.structure, turbine.process.aero
    mapped = aspec.layout != "structural"
    connect = (dict(STRUCTURE_CONNECT) if mapped else {}) | (BRAKE_CAPACITY if devices else {})
    blocks: list[Block] = [LinearStructure.from_turbine(
        turbine, name="structure", initial_rotor_speed=op.rotor_speed_rad_s, initial_pitch=th0,
        selection=spec.selection, points=default_working_points(turbine), n_blade_elements=aspec.n_elements,
        blade_torsion=spec.blade_torsion, connect=connect or None)]
    if mapped:
        blocks += blade_maps(*turbine_layouts(turbine, aspec.n_elements, aspec.layout))
    return blocks


def _aero(turbine, model, wind_block, op, th0, flexible: bool = False) -> Block:
    deck, perf, spec = turbine.deck, turbine.performance, turbine.process.aero
    if model == "rotor_effective":
        return RotorAeroTable("aero", RotorTableParams(
            rotor_radius_m=deck.tip_radius_m, air_density_kg_m3=deck.air_density_kg_m3,
            n_blades=deck.n_blades, tsr=tuple(perf.tsr), pitch_rad=tuple(perf.pitch_rad),
            cp=tuple(map(tuple, perf.cp)), ct=tuple(map(tuple, perf.ct)), cq=tuple(map(tuple, perf.cq))))
    from wtsim.dynamics.aero.bem_block import BEMAero, BEMAeroElastic, BEMAeroElasticHub, BEMAeroPerBlade
    per_blade = any(s.name == "blade_wind_speed_m_s" for s in wind_block.outputs)
    if flexible:
        cls = BEMAeroElastic if per_blade else BEMAeroElasticHub
    else:
        cls = BEMAeroPerBlade if per_blade else BEMAero
    yaw0 = 0.0
    if per_blade:
        yaw0 = float(wind_block.params.info.get("yaw_error_rad", 0.0)) if hasattr(wind_block.params, "info") else 0.0
    connect = {"yaw_error_rad": "wind.wind_direction_rad"}
    if flexible and spec.layout != "structural":
        from wtsim.dynamics.aero.blade_map import AERO_CONNECT
        connect |= AERO_CONNECT
    return cls.from_turbine(turbine, n_elements=spec.n_elements, initial_wind=op.wind_m_s,
                            initial_rotor_speed=op.rotor_speed_rad_s, initial_pitch=th0,
                            dynamic_inflow=spec.dynamic_inflow, oblique_model=spec.oblique_model,
                            unsteady_airfoil=spec.unsteady_airfoil_flag(), layout=spec.layout,
                            initial_yaw_error=yaw0, nacelle_yaw_input=True, connect=connect)


def _generator(turbine, op, fx, grid: str | None, model: str | None, devices: bool = False) -> list[Block]:
    """The electric conversion system: the reduced torque lag, or the DFIG with its grid.

    With the devices in the plant the gearbox losses are modelled there, so the
    generator's share of the deck's overall efficiency (ServoDyn GenEff times ElastoDyn
    GBoxEff) is GenEff GBoxEff / eta_gearbox,rated; without a gearbox (direct drive) it
    is GenEff."""
    proc, deck = turbine.process, turbine.deck
    model = model or proc.generator.model
    eta = deck.gen_efficiency
    if devices and proc.devices is not None and proc.devices.gearbox is not None:
        eta = deck.gen_efficiency * deck.gearbox_efficiency / proc.devices.gearbox.rated_efficiency
    from wtsim.dynamics.electric.converter_status import ConverterStatus, ConverterStatusParams
    from wtsim.external.grid import Grid, GridParams, grid_params_from_spec
    status = ConverterStatus("converter", ConverterStatusParams(trip_at_s=fx["converter_trip_at_s"]))
    if model == "torque_lag":
        if grid:
            raise ConfigError(None, "--grid", "grid events need the DFIG model (--generator dfig)")
        # the rigid grid, for the supervisor's grid protection; a grid loss takes its voltage
        f_n = proc.electrical.grid_frequency_hz if proc.electrical is not None else 50.0
        return [Grid("grid", GridParams(nominal_frequency_hz=f_n, loss_at_s=fx["grid_loss_at_s"])), status,
                GeneratorTorqueLag("generator", TorqueLagParams(
                    time_constant_s=proc.generator.torque_time_constant_s,
                    max_torque_n_m=proc.generator.max_torque_n_m, efficiency=min(eta, 1.0),
                    initial_torque_n_m=op.gen_torque_n_m, trip_at_s=fx["trip_at_s"]))]
    if model not in ("dfig", "dfig_reduced"):
        raise ConfigError(None, "--generator", f"expected torque_lag, dfig or dfig_reduced, got {model!r}")
    if proc.electrical is None:
        raise ConfigError(turbine.process_file, "electrical", "the DFIG model needs an electrical section")
    from wtsim.dynamics.electric.dfig import DFIGenerator
    from wtsim.dynamics.electric.dfig_params import derive_dfig_params
    spec = proc.electrical
    if model == "dfig_reduced":
        spec = spec.model_copy(update={"reduced": True})
    # grid loss, and a converter trip (the DFIG block has no trip input): the voltage is gone
    gp = grid_params_from_spec(grid or "", nominal_frequency_hz=spec.grid_frequency_hz)
    return [
        Grid("grid", gp.model_copy(update={"loss_at_s": fx["trip_at_s"]})), status,
        DFIGenerator("generator", derive_dfig_params(
            spec, max_torque_n_m=proc.generator.max_torque_n_m, initial_torque_n_m=op.gen_torque_n_m,
            initial_gen_speed_rad_s=op.rotor_speed_rad_s * deck.gearbox_ratio,
            initial_connected=op.region != "parked",
            rated_efficiency=min(eta, 0.999),
            rated_gen_speed_rad_s=proc.operation.rated_gen_speed_rad_s)),
    ]


def _protection(turbine, devices: bool) -> Block:
    from wtsim.control.protection import DeviceProtection, ProtectionParams
    from wtsim.sim.sources import constant
    if devices:
        sp = turbine.process.supervisor
        # without a gearbox the oil inputs are the no_gearbox constants (0 K, 0 Pa, pump never
        # at high speed): the oil temperature and low-oil-pressure trips cannot fire
        geared = turbine.process.devices is None or turbine.process.devices.gearbox is not None
        return DeviceProtection("protection", ProtectionParams(
            max_gbx_oil_temp_k=sp.max_gbx_oil_temp_c + 273.15,
            max_gen_winding_temp_k=sp.max_gen_winding_temp_c + 273.15,
            min_gbx_oil_pressure_pa=sp.min_gbx_oil_pressure_bar * 1e5), connect=None if geared else {
                "meas_gbx_oil_sump_temp_k": "no_gearbox.no_gearbox_oil_temp_k",
                "meas_gbx_oil_pressure_pa": "no_gearbox.no_gearbox_oil_pressure_pa",
                "gbx_oil_pump_high": "no_gearbox.no_gearbox_oil_pump_high"})
    return constant("no_devices", [("protection_trip_code", "-", 0.0, "no device protection in this plant"),
                                   ("nacelle_yaw_rad", "rad", 0.0, "no yaw drive: the nacelle stays at yaw 0")])


def _gearbox_efficiency(turbine) -> Block:
    """Without the devices: the deck's constant gearbox efficiency (ElastoDyn GBoxEff)."""
    from wtsim.devices.gearbox_efficiency import GearboxEfficiency, GearboxEfficiencyParams
    return GearboxEfficiency("gearbox_efficiency", GearboxEfficiencyParams(
        efficiency=turbine.deck.gearbox_efficiency))


def _operator(modbus: str | None, allow_remote: bool, dt: float, devices_turbine=None) -> Block:
    from wtsim.control.modbus import (BRIDGE_INTERVAL_S, ModbusBridge, ModbusBridgeParams, ModbusServer,
                                      OperatorPanel, modbus_bridge_with_devices, operator_panel_with_devices,
                                      parse_address)
    if modbus is None:
        if devices_turbine is not None:
            return operator_panel_with_devices("operator")
        return OperatorPanel("operator", ModbusBridgeParams())
    host, port = parse_address(modbus, allow_remote)
    rate = max(1, int(round(BRIDGE_INTERVAL_S / dt)))
    if devices_turbine is not None:
        from wtsim.devices.sensor_models import sensor_bank
        meas = sensor_bank("probe", devices_turbine.process.sensors, dt).outputs
        return modbus_bridge_with_devices("modbus", lambda n: ModbusServer(host, port, n_inputs=n), meas, rate)
    return ModbusBridge("modbus", ModbusServer(host, port), rate=rate)


def _supervisor(turbine, op, commands, initial_state) -> Supervisor:
    sp, opr = turbine.process.supervisor, turbine.process.operation
    if initial_state not in ("production", "parked"):
        raise ConfigError(None, "initial_state", f"expected production or parked, got {initial_state!r}")
    return Supervisor("supervisor", SupervisorParams(
        overspeed_gen_speed_rad_s=sp.overspeed_ratio * opr.rated_gen_speed_rad_s,
        min_gen_speed_rad_s=opr.min_gen_speed_rad_s,
        brake_gen_speed_rad_s=sp.brake_speed_ratio * opr.rated_gen_speed_rad_s,
        cut_out_wind_m_s=opr.cut_out_wind_m_s, wind_filter_s=sp.wind_filter_s,
        cut_in_wind_m_s=opr.cut_in_wind_m_s, restart_hysteresis_m_s=sp.restart_hysteresis_m_s,
        rated_gen_speed_rad_s=opr.rated_gen_speed_rad_s,
        low_wind_hysteresis_m_s=sp.low_wind_hysteresis_m_s,
        fine_pitch_rad=max(0.0, np.radians(turbine.process.pitch_actuator.min_angle_deg)),
        feather_pitch_rad=np.radians(sp.feather_deg),
        startup_rate_rad_s=np.radians(sp.startup_rate_deg_s),
        normal_stop_rate_rad_s=np.radians(sp.normal_stop_rate_deg_s),
        emergency_rate_rad_s=np.radians(sp.emergency_rate_deg_s),
        initial_state=PARKED if initial_state == "parked" else PRODUCTION,
        initial_wind_m_s=op.wind_m_s,
        command_times_s=tuple(c.at_s for c in commands),
        command_codes=tuple(COMMAND_CODES[c.command] for c in commands),
        nominal_frequency_hz=(turbine.process.electrical.grid_frequency_hz
                              if turbine.process.electrical is not None else 50.0),
        grid=sp.grid))


def controller_rate(interval_s: float | None, dt: float, key: str) -> int:
    if interval_s is None:
        return 1
    r = interval_s / dt
    if r < 1 - 1e-9 or abs(r - round(r)) > 1e-6:
        raise ConfigError(None, key, f"controller interval {interval_s} s must be an integer "
                          f"multiple of the base step {dt} s")
    return int(round(r))


def build_plant(turbine: Turbine, run: Run, run_dir: Path | None = None) -> Plant:
    """The plant's blocks for ``run`` (:class:`~wtsim.model.run.Run`) on ``turbine``.

    ``run.structure``: rigid | linear (default: the process file); the linear structure
    needs the BEM and selects it unless ``run.aero`` says otherwise (an error).
    ``run.sea``: a ``--sea`` spec (:mod:`wtsim.external.waves.sea_state`; default calm)
    for a turbine with a substructure and the linear structure: waves and Morison loads
    (:mod:`.offshore`).  ``run_dir``: the run's output folder (an external controller
    writes its files there)."""
    proc, deck, perf = turbine.process, turbine.deck, turbine.performance
    dt = proc.simulation.step_s
    devices, initial_state, generator, sea = run.devices, run.initial_state, run.generator, run.sea
    fx = fault_parameters(run.faults, devices)
    wind_block, u0 = make_wind_block(turbine, run.wind.spec, run.duration_s, run.seed, run.wind.shear_exp,
                                     run.wind.yaw_error_deg, rotor_speed=nominal_rotor_speed(turbine))
    structure_model = run.structure or proc.structure.model
    if structure_model not in ("rigid", "linear"):
        raise ConfigError(None, "--structure", f"expected rigid or linear, got {structure_model!r}")
    flexible = structure_model == "linear"
    aero_model = run.aero or ("bem" if flexible else proc.aero.model)
    if aero_model not in ("rotor_effective", "bem"):
        raise ConfigError(None, "--aero", f"expected rotor_effective or bem, got {aero_model!r}")
    if flexible and aero_model != "bem":
        raise ConfigError(None, "--aero", "the linear (flexible) structure takes the element loads of the BEM: "
                          "use --aero bem with --structure linear")
    if initial_state == "parked":
        # at rest: rotor stopped, blades feathered, generator off, shaft untwisted (the brake
        # holds the small torque of the feathered rotor; the supervisor keeps it applied)
        op = OperatingPoint(wind_m_s=float(u0), rotor_speed_rad_s=0.0, pitch_rad=np.radians(proc.supervisor.feather_deg),
                            aero_torque_n_m=0.0, gen_torque_n_m=0.0, region="parked")
    else:
        op_turbine = turbine if aero_model == "rotor_effective" else _with_bem_table(turbine)
        op = steady_operating_point(op_turbine, u0)
    pa = proc.pitch_actuator
    th0 = float(np.clip(op.pitch_rad, np.radians(pa.min_angle_deg), np.radians(pa.max_angle_deg)))
    blocks: list[Block] = [
        wind_block,
        _aero(turbine, aero_model, wind_block, op, th0, flexible),
        *(_structure(turbine, op, th0, devices) if flexible else [TwoMassDrivetrain("drivetrain", DrivetrainParams(
            rotor_inertia_kg_m2=deck.rotor_inertia_kg_m2, gen_inertia_kg_m2=deck.gen_inertia_kg_m2,
            gearbox_ratio=deck.gearbox_ratio, shaft_stiffness_n_m_rad=deck.shaft_stiffness_n_m_rad,
            shaft_damping_n_m_s_rad=deck.shaft_damping_n_m_s_rad,
            initial_rotor_speed_rad_s=op.rotor_speed_rad_s,
            initial_shaft_torque_n_m=op.aero_torque_n_m), connect=BRAKE_CAPACITY if devices else None)]),
        RotorGravity("gravity", RotorGravityParams(
            rotor_mass_kg=deck.rotor_mass_kg, shaft_tilt_rad=deck.shaft_tilt_rad,
            gravity_m_s2=deck.gravity_m_s2)),
        *_generator(turbine, op, fx, run.grid, generator, devices),
        _pitch(turbine, dt, th0, fx, devices, aero_model),
        _sensors(aero_model, flexible, dt, run.seed, fx),
        *(_devices(turbine, dt, initial_state, run.ambient_temperature_c, aero_model, fx,
                   (generator or proc.generator.model) != "torque_lag") if devices else [
            ShaftBrake("shaft_brake", ShaftBrakeParams(
                full_torque_n_m=proc.shaft_brake.full_torque_n_m if proc.shaft_brake else deck.hss_brake_torque_n_m,
                deploy_time_s=proc.shaft_brake.deploy_time_s if proc.shaft_brake else deck.hss_brake_deploy_s,
                initial_fraction=1.0 if initial_state == "parked" else 0.0))]),
        _supervisor(turbine, op, [c for c in run.commands if c.command in COMMAND_CODES], initial_state),
        _operator(run.modbus, run.allow_remote, dt, turbine if devices else None),
        _protection(turbine, devices),
        *([] if devices else [_gearbox_efficiency(turbine)]),
    ]
    if flexible:                     # the tower's own aerodynamic drag (AeroDyn TwrAero)
        from wtsim.dynamics.aero.tower_drag import tower_drag_from_turbine
        blocks.append(tower_drag_from_turbine(turbine, shear_exponent=run.wind.shear_exp))
    if flexible and getattr(proc, "substructure", None) is not None:    # offshore: report 5.2, 4.3
        from wtsim.model.offshore import hydro_blocks
        blocks += hydro_blocks(turbine, sea, dt, run.duration_s, structure=next(b for b in blocks if b.name == "structure"))
    elif sea is not None:
        raise ConfigError(None, "--sea", "waves act on a turbine with a substructure and the linear structure "
                          "(e.g. --turbine nrel5mw_monopile, --structure linear)")
    if run.controller == "builtin":
        rate = controller_rate(run.controller_dt_s, dt, "--controller-dt")
        if proc.baseline_controller is not None:
            bp = proc.baseline_controller
        else:                       # tuned from the turbine's ROSCO parameter file
            from wtsim.model.from_deck import baseline_params
            bp = baseline_params(turbine)
        ctrl: Block = BaselineController("controller", bp, rate=rate,
                                         initial_torque_n_m=op.gen_torque_n_m, initial_pitch_rad=th0)
        label = "built-in baseline (NREL DISCON.F90 law)"
    else:
        ctrl, label = _external(turbine, run, run_dir, dt, op, th0)
    blocks.append(ctrl)
    return Plant(blocks, dt, op, ctrl, label, aero_model, structure_model)


def _external(turbine, run, run_dir, dt, op, th0):
    from wtsim.control.discon import DisconController
    from wtsim.control.discon_library import prepare_rosco_param_file
    from wtsim.control.external import DisconBlock, ExternalController

    spec, controller_dt = run.controller, run.controller_dt_s
    if run_dir is None:
        raise ValueError("an external controller needs a run directory")
    run_dir = Path(run_dir)
    if spec.startswith("udp://"):
        from wtsim.control.udp import UdpController, parse_udp_url
        host, port = parse_udp_url(spec, allow_remote=run.allow_remote)
        rate = controller_rate(controller_dt, dt, "--controller-dt")
        uc = UdpController(host, port, log_path=run_dir / "controller_events.log")
        return ExternalController("controller", uc, rate=rate, initial_torque_n_m=op.gen_torque_n_m,
                                  initial_pitch_rad=th0), f"UDP bridge udp://{host}:{uc.port}"
    if spec.endswith(".fmu"):                  # an FMI co-simulation FMU (wtsim.control.fmu)
        from wtsim.control.fmu import FmuController, default_interval, read_fmu
        md = read_fmu(spec)
        try:
            rate = controller_rate(default_interval(md, controller_dt), dt, "--controller-dt")
        except ConfigError as e:
            if controller_dt is not None:
                raise
            raise ConfigError(spec, "DefaultExperiment.stepSize", f"{e.problem}; or give --controller-dt") from None
        sec = turbine.process.controller_fmu
        bp = None
        if sec is not None and sec.baseline_parameters:
            bp = turbine.process.baseline_controller
            if bp is None:
                from wtsim.model.from_deck import baseline_params
                bp = baseline_params(turbine)
        fc = FmuController(spec, dt * rate, sec, baseline=bp, process_file=turbine.process_file, md=md)
        return ExternalController("controller", fc, rate=rate, initial_torque_n_m=op.gen_torque_n_m,
                                  initial_pitch_rad=th0), fc.label
    if spec == "rosco":
        rs = turbine.process.rosco
        lib = turbine.path(rs.library, "rosco.library")
        param = prepare_rosco_param_file(turbine.path(rs.param_file, "rosco.param_file"), run_dir,
                                         perf_file=turbine.path(turbine.process.rotor_performance,
                                                                "rotor_performance"))
        interval = controller_dt if controller_dt is not None else rs.interval_s
        label = f"ROSCO ({lib.name})"
    else:
        if ":" not in spec:
            raise ConfigError(None, "--controller", f"expected builtin, rosco or LIB.so:PARAMFILE, got {spec!r}")
        lib_s, param_s = spec.rsplit(":", 1)
        lib, param = Path(lib_s).expanduser().resolve(), Path(param_s).expanduser().resolve()
        if not param.is_file():
            raise ConfigError(param, "--controller", "controller parameter file not found")
        interval = controller_dt
        label = f"DISCON {lib.name}"
    rate = controller_rate(interval, dt, "--controller-dt")
    dc = DisconController(lib, param, dt_controller=dt * rate, dt_sim=dt,
                          out_root=str(run_dir / "wtsim"), n_blades=turbine.deck.n_blades,
                          individual_pitch=turbine.deck.individual_pitch)
    return DisconBlock("controller", dc, rate=rate, initial_torque_n_m=op.gen_torque_n_m,
                       initial_pitch_rad=th0), label
