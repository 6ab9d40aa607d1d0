"""The process file: what an OpenFAST deck does not describe.

``turbines/<name>/process.yaml`` names the turbine's OpenFAST deck and holds the
data of the process simulator's own blocks: rated operation, the generator's
converter lag, the pitch servo (report 3.6), the built-in baseline controller and
the external controller's files; later issues add peripheral devices, thermal,
electrical and hydraulic data.  Every value is validated (type, unit, range);
unknown keys are errors.  Paths are relative to the process file, or
``rosco:<path>`` inside the installed rosco distribution (its ``Examples/``).
``base: <process file>`` starts from another process file and overrides it section by
section (the offshore variant ``turbines/nrel5mw_monopile`` is the onshore file plus the
``substructure`` section).
"""
from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from wtsim.control.baseline import BaselineParams
from wtsim.control.fmu import FmuSection
from wtsim.control.supervisor import GridProtection
from wtsim.devices.params import DevicesSection, SensorsSection, ThermalSection
from wtsim.dynamics.electric.dfig_params import ElectricalSpec
from wtsim.errors import ConfigError, problem_text
from wtsim.sim.block import Params


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class OperationSpec(Strict):
    rated_power_w: float = Field(gt=0, le=5e7, description="rated electrical power [W]")
    rated_gen_speed_rad_s: float = Field(gt=0, le=2000, description="rated generator speed [rad/s]")
    min_gen_speed_rad_s: float = Field(ge=0, le=2000, description="minimum generator speed in region 2 [rad/s]")
    optimal_tsr: float | None = Field(None, gt=0, le=20, description="region-2 tip-speed ratio; default: argmax of Cp")
    cut_in_wind_m_s: float = Field(gt=0, le=10)
    cut_out_wind_m_s: float = Field(gt=10, le=60)


class GeneratorSpec(Strict):
    model: Literal["torque_lag", "dfig"] = Field(
        "torque_lag", description="torque_lag: first-order converter lag (reduced); dfig: the "
        "doubly-fed induction generator of report 4.5 (needs the electrical section)")
    torque_time_constant_s: float = Field(gt=0, le=5, description="converter torque lag [s]")
    max_torque_n_m: float = Field(gt=0, description="generator torque limit (HSS) [N m]")


class PitchSpec(Strict):
    natural_frequency_rad_s: float = Field(gt=0, le=2000, description="w0 of eq. 3.75 [rad/s]")
    damping_ratio: float = Field(gt=0, le=5, description="beta of eq. 3.75 [-]")
    delay_s: float = Field(0.0, ge=0, le=1.0, description="servo + Coulomb-reversal delay [s]")
    max_rate_deg_s: float = Field(gt=0, le=50, description="pitch rate limit [deg/s]")
    min_angle_deg: float = Field(ge=-20, le=20)
    max_angle_deg: float = Field(gt=0, le=95)


class SupervisorSpec(Strict):
    overspeed_ratio: float = Field(1.2, gt=1.0, le=2.0, description="generator overspeed trip / rated speed [-]")
    brake_speed_ratio: float = Field(0.1, gt=0.0, le=1.0, description="shaft brake applied below this / rated speed [-]")
    wind_filter_s: float = Field(30.0, gt=0, le=600, description="time constant of the wind filter for "
                                 "cut-out, low-wind stop and restart [s]")
    restart_hysteresis_m_s: float = Field(3.0, ge=0, le=20, description="after a cut-out stop, restart from "
                                          "standby below cut-out minus this [m/s]")
    low_wind_hysteresis_m_s: float = Field(0.5, ge=0, le=5, description="stop for low wind (to standby) below "
                                           "cut-in minus this [m/s]")
    startup_rate_deg_s: float = Field(2.0, gt=0, le=20, description="pitch rate in start-up [deg/s]")
    normal_stop_rate_deg_s: float = Field(4.0, gt=0, le=20, description="pitch rate in a normal stop [deg/s]")
    emergency_rate_deg_s: float = Field(8.0, gt=0, le=20, description="pitch rate in an emergency stop [deg/s]")
    feather_deg: float = Field(90.0, gt=0, le=95, description="feathered pitch [deg]")
    max_gbx_oil_temp_c: float = Field(80.0, gt=0, lt=140, description="gearbox oil trip level [degC] (--devices)")
    max_gen_winding_temp_c: float = Field(155.0, gt=0, lt=220, description="stator winding trip level [degC] (class F)")
    min_gbx_oil_pressure_bar: float = Field(0.5, ge=0, le=20, description="low oil pressure trip level [bar]")
    grid: GridProtection = Field(GridProtection(), description="grid protection, trip code 6 "
                                 "(control/supervisor.py)")


class RoscoSpec(Strict):
    library: str = Field("rosco:rosco/lib/libdiscon.so", description="DISCON shared library")
    param_file: str = Field(description="DISCON.IN of this turbine")
    interval_s: float | None = Field(None, gt=0, le=1.0, description="controller interval; default the base step")


class AeroSpec(Strict):
    model: Literal["rotor_effective", "bem"] = Field(
        "bem", description="bem: blade-element momentum with dynamic inflow and unsteady airfoils "
        "(report 4.2); rotor_effective: Cp/Ct/Cq table (reduced, fast)")
    n_elements: int = Field(14, ge=4, le=60, description="blade elements (flange + N-1 lumped) [-]")
    layout: Literal["structural", "aerodyn_nodes"] = Field(
        "structural", description="where the BEM evaluates the blade: structural: one aero element per "
        "structural element (n_elements); aerodyn_nodes: at the nodes of the deck's AeroDyn blade file, as "
        "OpenFAST (like for like with it, 2 % less C_P on the NREL 5-MW; 19 nodes cost 5 us more a step; the "
        "flexible structure gets the loads mapped onto its elements, conserving force and moment)")
    dynamic_inflow: bool = Field(True, description="ECN differential-equation dynamic inflow (eq. 4.28)")
    oblique_model: Literal["glauert", "schepers"] = Field("schepers", description="skewed-wake induction variation")
    unsteady_airfoil: Literal["deck", "on", "off"] = Field(
        "deck", description="unsteady airfoil model on the BEM element loads (reduced Beddoes-Leishman with "
        "AeroDyn UA_Mod 3's output equations): deck follows the AeroDyn file's UA_Mod")

    def unsteady_airfoil_flag(self) -> bool | None:
        """True / False, or None: as the deck says (the BEM factory's ``unsteady_airfoil``)."""
        return {"deck": None, "on": True, "off": False}[self.unsteady_airfoil]


class StructureSpec(Strict):
    model: Literal["rigid", "linear"] = Field(
        "rigid", description="rigid: stiff rotor and tower on a two-mass drive train (reduced); linear: the "
        "scheduled linear structural models of report 4.1 (flexible blades, tower, drive train; needs the BEM)")
    selection: Literal["continuous", "report"] = Field(
        "continuous", description="working-point pair selection: report: eqs. 4.25-4.27 (start-up and full-load "
        "models by pitch, partial load by rotor speed); continuous: the same off the operating curve, and one "
        "chain coordinate blended in rotor speed and pitch near it (no switch between the partial- and "
        "full-load models where ROSCO's peak shaving holds pitch below rated speed)")
    blade_torsion: Literal["elastodyn", "beamdyn"] = Field(
        "elastodyn", description="elastodyn: no blade torsion, as the deck's ElastoDyn blade (like for like with "
        "OpenFAST); beamdyn: torsion springs from the BeamDyn blade's GJ (report 4.1.1)")


class SubstructureSpec(Strict):
    """Monopile below the tower (report 4.1.3, 4.3; wtsim.dynamics.structure.substructure)."""
    water_depth_m: float = Field(gt=0, le=100, description="mean water depth at the site [m]")
    tower_base_elevation_m: float = Field(gt=0, le=50, description="tower base flange above the mean sea level [m]")
    pile_diameter_m: float = Field(gt=0, le=15, description="monopile outer diameter [m]")
    pile_wall_thickness_m: float = Field(gt=0, le=0.5, description="monopile wall thickness [m]")
    pile_density_kg_m3: float = Field(gt=1000, le=20000, description="effective steel density of the pile [kg/m^3]")
    pile_youngs_modulus_pa: float = Field(2.1e11, gt=1e9, le=1e12, description="Young's modulus of the pile [Pa]")
    water_density_kg_m3: float = Field(1025.0, gt=900, le=1100, description="sea water density [kg/m^3]")
    drag_coefficient: float = Field(1.0, ge=0, le=5, description="Morison drag coefficient C_D [-]")
    inertia_coefficient: float = Field(2.0, ge=1, le=5, description="Morison inertia coefficient C_M = 1 + C_a [-]")
    marine_growth_thickness_m: float = Field(0.0, ge=0, le=0.5, description="marine growth on the submerged pile [m]")
    marine_growth_density_kg_m3: float = Field(1100.0, ge=0, le=2000, description="marine growth density [kg/m^3]")
    enclosed_water: bool = Field(False, description="the water inside the pile moves with it (report 4.1.3)")
    added_mass_in_structure: bool = Field(True, description="added mass rho C_a A in the structural mass matrix "
                                          "(false: in the Morison block from the held tower accelerations)")
    mccamy_fuchs: bool = Field(True, description="McCamy-Fuchs diffraction scaling of the wave acceleration")
    n_submerged_elements: int = Field(10, ge=2, le=40, description="pile elements below the mean sea level [-]")
    tower_mass_factor: float = Field(1.0, gt=0, le=2, description="factor on the deck's tower mass density [-]")
    tower_stiffness_factor: float = Field(1.0, gt=0, le=2, description="factor on the deck's tower stiffness [-]")

    @model_validator(mode="after")
    def _geometry(self):
        if not self.pile_wall_thickness_m < 0.5 * self.pile_diameter_m:
            raise ValueError(f"pile_wall_thickness_m ({self.pile_wall_thickness_m:g} m) must be below half the "
                             f"pile diameter ({0.5 * self.pile_diameter_m:g} m)")
        s = self.water_depth_m / (self.n_submerged_elements - 0.5)
        if self.tower_base_elevation_m < 0.8 * s:
            raise ValueError(f"tower_base_elevation_m ({self.tower_base_elevation_m:g} m) must be at least "
                             f"{0.8 * s:.3g} m (0.8 submerged pile elements of water_depth_m / "
                             f"(n_submerged_elements - 1/2)) above the mean sea level")
        return self


# --------------------------------------------------------------------------- the device sections together


class DevicesFile(Params):
    """The ``devices:``, ``thermal:`` and ``sensors:`` sections, validated together
    (:func:`device_sections_problem`)."""

    devices: DevicesSection
    thermal: ThermalSection
    sensors: SensorsSection = SensorsSection()

    @model_validator(mode="after")
    def _rated_chain(self):
        bad = _pairing_problem(self)
        if bad:
            raise ValueError(f"{bad[0]}: {bad[1]}")
        bad = rated_chain_mismatches(self)
        if bad:
            raise ValueError("rated cooling chain inconsistent: " + "; ".join(bad))
        return self


#: signal prefixes of the gearbox, its oil system and its oil/water heat exchanger
GEARBOX_SIGNAL_PREFIXES = ("gbx_", "hex_")


def _pairing_problem(f) -> tuple[str, str] | None:
    """(key, problem) if the gearbox entries of ``f.devices`` and ``f.thermal`` do not go
    together, or a turbine without a gearbox measures a gearbox signal; else None."""
    d, t = f.devices, f.thermal
    if d.gearbox is None and t.gearbox is not None:
        return "thermal.gearbox", ("expected none: the devices section has no gearbox (a direct drive), so there "
                                   "is no gearbox thermal network; got a gearbox section")
    if d.gearbox is not None and t.gearbox is None:
        return "thermal.gearbox", "required key is missing (the thermal network of devices.gearbox)"
    if d.gearbox is None:
        for i, c in enumerate(f.sensors.channels if f.sensors is not None else ()):
            if c.signal.startswith(GEARBOX_SIGNAL_PREFIXES):
                return f"sensors.channels.{i}.signal", (
                    "expected a signal of a turbine without a gearbox (no gbx_* or hex_* signals; the generator "
                    f"water inlet is radiator_out_temp_k); got {c.signal!r}")
    return None


def _chain_pairs(f) -> list[tuple[str, float, str, float]]:
    """(key, value, key it must equal, that value) of the rated cooling chain."""
    d, t = f.devices, f.thermal
    gc = d.generator_cooling
    if d.gearbox_oil is None:            # direct drive: radiator -> generator jacket -> radiator
        return [
            ("thermal.generator.rated_water_in_temp_k", t.generator.rated_water_in_temp_k,
             "devices.generator_cooling.radiator.rated_out_temp_k", gc.radiator.rated_out_temp_k),
            ("thermal.generator.rated_water_out_temp_k", t.generator.rated_water_out_temp_k,
             "devices.generator_cooling.radiator.rated_in_temp_k", gc.radiator.rated_in_temp_k),
        ]
    from wtsim.devices.gearbox import derive_heat_exchanger  # local: the device kernels load on use

    hx = d.gearbox_oil.heat_exchanger
    hxd = derive_heat_exchanger(hx, d.gearbox_oil.oil, d.gearbox_oil.pump.rated_flow_m3_s,
                                gc.water, gc.pump.rated_flow_m3_s)
    return [
        ("thermal.gearbox.rated_oil_temp_k", t.gearbox.rated_oil_temp_k,
         "devices.gearbox_oil.heat_exchanger.rated_oil_in_temp_k", hx.rated_oil_in_temp_k),
        ("thermal.gearbox.rated_oil_in_temp_k", t.gearbox.rated_oil_in_temp_k,
         "devices.gearbox_oil.heat_exchanger.rated_oil_out_temp_k", hx.rated_oil_out_temp_k),
        ("thermal.generator.rated_water_in_temp_k", t.generator.rated_water_in_temp_k,
         "HEX water outlet derived by eq 3.32", hxd.rated_water_out_temp_k),
        ("thermal.generator.rated_water_out_temp_k", t.generator.rated_water_out_temp_k,
         "devices.generator_cooling.radiator.rated_in_temp_k", gc.radiator.rated_in_temp_k),
        ("devices.generator_cooling.radiator.rated_out_temp_k", gc.radiator.rated_out_temp_k,
         "devices.gearbox_oil.heat_exchanger.rated_water_in_temp_k", hx.rated_water_in_temp_k),
        ("thermal.gearbox.rated_surrounding_temp_k", t.gearbox.rated_surrounding_temp_k,
         "devices.gearbox_oil.heat_exchanger.rated_surrounding_temp_k", hx.rated_surrounding_temp_k),
        ("thermal.generator.rated_surrounding_temp_k", t.generator.rated_surrounding_temp_k,
         "thermal.gearbox.rated_surrounding_temp_k", t.gearbox.rated_surrounding_temp_k),
    ]


def rated_chain_mismatches(f: DevicesFile, tol_k: float = 0.05) -> list[str]:
    """The rated temperatures the device and thermal sections must share.

    Geared: gearbox sump = HEX oil inlet; HEX oil outlet = gearbox oil inlet; HEX water
    outlet (derived, eq 3.32) = generator water inlet; generator water outlet =
    radiator inlet; radiator outlet = HEX water inlet; nacelle = HEX surrounding.
    Direct drive (no gearbox): generator water inlet = radiator outlet; generator water
    outlet = radiator inlet.  Returns one message per mismatch larger than ``tol_k``.
    """
    return [f"{a} = {va:.3f} K but {b} = {vb:.3f} K" for a, va, b, vb in _chain_pairs(f) if abs(va - vb) > tol_k]


def device_sections_problem(f, tol_k: float = 0.05) -> tuple[str, str] | None:
    """(key, problem) of the first inconsistency of the ``devices``, ``thermal`` and
    ``sensors`` sections of ``f`` (a :class:`DevicesFile` or a :class:`ProcessFile` with
    the three sections), or None: the gearbox entries together, no gearbox signal
    measured without a gearbox, the rated cooling chain."""
    bad = _pairing_problem(f)
    if bad is not None:
        return bad
    for a, va, b, vb in _chain_pairs(f):
        if abs(va - vb) > tol_k:
            return a, (f"expected {vb:.3f} K, the rated cooling chain's {b} (within {tol_k:g} K); "
                       f"got {va:.3f} K")
    return None


def check_device_sections(proc: "ProcessFile", file) -> None:
    """The device sections of a process file checked together for a plant with the
    devices: one :class:`~wtsim.errors.ConfigError` naming ``file`` and the key."""
    for key in ("devices", "thermal", "sensors"):
        if getattr(proc, key) is None:
            raise ConfigError(file, key, "required key is missing: --devices needs the devices, thermal and "
                              "sensors sections")
    bad = device_sections_problem(proc)
    if bad is not None:
        raise ConfigError(file, *bad)


class ShaftBrakeSpec(Strict):
    """The reduced shaft brake (``devices/shaft_brake.py``) used without ``--devices``."""
    full_torque_n_m: float = Field(gt=0, description="fully deployed brake torque, generator side [N m]")
    deploy_time_s: float = Field(gt=0, le=60, description="time to full deployment [s]")


class SimulationSpec(Strict):
    step_s: float = Field(0.01, gt=1e-4, le=0.1, description="base (mechanics) step [s]")


class ProcessFile(Strict):
    name: str = Field(min_length=1)
    deck: str = Field(description="OpenFAST main input file (.fst)")
    rotor_performance: str = Field(description="Cp/Ct/Cq table (ROSCO format)")
    simulation: SimulationSpec = SimulationSpec()
    aero: AeroSpec = AeroSpec()
    structure: StructureSpec = StructureSpec()
    operation: OperationSpec
    generator: GeneratorSpec
    pitch_actuator: PitchSpec
    baseline_controller: BaselineParams | None = Field(
        None, description="the built-in controller's constants; default: tuned from rosco.param_file "
        "(wtsim.model.from_deck.baseline_section)")
    supervisor: SupervisorSpec = SupervisorSpec()
    electrical: ElectricalSpec | None = None
    devices: DevicesSection | None = None
    thermal: ThermalSection | None = None
    sensors: SensorsSection | None = None
    rosco: RoscoSpec
    controller_fmu: FmuSection | None = Field(None, description="how a controller FMU (--controller CTRL.fmu) "
        "maps to the controller I/O (wtsim.control.fmu); default: by name")
    shaft_brake: ShaftBrakeSpec | None = Field(None, description="default: the deck's ServoDyn HSSBrTqF, HSSBrDT")
    # filled in by later issues: devices, thermal, electrical, hydraulics
    kind: Literal["onshore", "monopile"] = "onshore"
    substructure: SubstructureSpec | None = None


def _rosco_root() -> Path:
    import importlib.util
    spec = importlib.util.find_spec("rosco")
    if spec is None or not spec.submodule_search_locations:
        raise ConfigError(None, None, "the rosco package is not installed "
                          "(pip install --no-deps rosco==2.10.6)")
    return Path(list(spec.submodule_search_locations)[0]).parent


def resolve_path(ref: str, base: Path, file: Path, key: str, must_exist: bool = True) -> Path:
    """Resolve a process-file path (relative to the file, or ``rosco:...``)."""
    if ref.startswith("rosco:"):
        p = _rosco_root() / ref[len("rosco:"):]
    else:
        p = Path(ref).expanduser()
        if not p.is_absolute():
            p = base / p
    if must_exist and not p.exists():
        raise ConfigError(file, key, f"file not found: {p}")
    return p.resolve()


def _loc(err: dict) -> str:
    return ".".join(str(x) for x in err["loc"])


#: libyaml's parser where PyYAML has it (ten times faster on a process file), else PyYAML's
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def yaml_problem(e: yaml.YAMLError) -> str:
    """A YAML syntax error in one line: where (line, column) and what."""
    mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    what = " ".join(str(getattr(e, "problem", None) or e).split())
    return f"expected valid YAML{where}; got {what}"


def parse_yaml(text: str, path: Path | None):
    """``text`` parsed as YAML, or a ConfigError naming ``path`` (one line)."""
    try:
        return yaml.load(text, Loader=_YAML_LOADER)
    except yaml.YAMLError as e:
        raise ConfigError(path, None, yaml_problem(e)) from None
    except RecursionError:
        raise ConfigError(path, None, "expected YAML nested less deeply; got too deep a nesting") from None


def read_yaml_mapping(path: Path, what: str) -> dict:
    """The top-level mapping of a YAML file, or a ConfigError naming the file."""
    if not path.is_file():
        raise ConfigError(path, None, f"{what} not found")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise ConfigError(path, None, f"expected a UTF-8 text file; got byte {e.object[e.start]:#04x} at "
                          f"offset {e.start}") from None
    except OSError as e:
        raise ConfigError(path, None, f"cannot read the file: {e.strerror or e}") from None
    raw = parse_yaml(text, path)
    if not isinstance(raw, dict):
        raise ConfigError(path, None, f"expected a mapping of keys at the top level; got {type(raw).__name__}")
    return raw


def non_finite_key(raw, prefix: str = "") -> tuple[str, float] | None:
    """The first key (``a.b.0``) holding a NaN or infinite number in a parsed file, if any."""
    import math
    if isinstance(raw, float) and not math.isfinite(raw):
        return prefix, raw
    items = raw.items() if isinstance(raw, dict) else enumerate(raw) if isinstance(raw, list) else ()
    for k, v in items:
        hit = non_finite_key(v, f"{prefix}.{k}" if prefix else str(k))
        if hit is not None:
            return hit
    return None


def config_error(path: Path, e: ValidationError, root) -> ConfigError:
    """One clear message for a pydantic error: the file, the key and what was expected
    (allowed keys for an unknown key, bounds and description for a bad value)."""
    errs = e.errors()
    # an unknown key first: a misspelt key usually also makes a required one "missing"
    err = next((x for x in errs if x["type"] == "extra_forbidden"), errs[0])
    key = _loc(err) or None
    if err["type"] == "extra_forbidden":
        model = root
        for part in err["loc"][:-1]:
            f = getattr(model, "model_fields", {}).get(str(part))
            model = _section_model(f.annotation) if f is not None else model
        allowed = sorted(getattr(model, "model_fields", {}))
        return ConfigError(path, key, f"unknown key; allowed here: {', '.join(allowed)}")
    return ConfigError(path, key, problem_text(err, _field_info(root, err["loc"])))


_PATH_KEYS = (("deck",), ("rotor_performance",), ("rosco", "library"), ("rosco", "param_file"))


def _merge(base: dict, over: dict) -> dict:
    """``over`` on top of ``base``: mappings merge key by key, anything else replaces."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _with_base(path: Path, raw: dict, seen: tuple = ()) -> dict:
    """A process file may start from another: ``base: <process file>`` (relative to it); its
    keys then override the base's, section by section.  The base's relative paths stay
    relative to the base file."""
    ref = raw.pop("base", None)
    if ref is None:
        return raw
    if not isinstance(ref, str):
        raise ConfigError(path, "base", f"expected the path of a process file, got {ref!r}")
    bp = (path.parent / ref).resolve()
    if bp in seen or bp == path.resolve():
        raise ConfigError(path, "base", f"circular base: {bp}")
    base = _with_base(bp, read_yaml_mapping(bp, "base process file"), seen + (path.resolve(),))
    for keys in _PATH_KEYS:
        d = base
        for k in keys[:-1]:
            d = d.get(k) if isinstance(d, dict) else None
        if isinstance(d, dict) and isinstance(d.get(keys[-1]), str):
            v = d[keys[-1]]
            if not v.startswith("rosco:") and not Path(v).expanduser().is_absolute():
                d[keys[-1]] = str(bp.parent / v)
    return _merge(base, raw)


def load_process_file(path: str | Path) -> ProcessFile:
    path = Path(path)
    return validate_process(_with_base(path, read_yaml_mapping(path, "process file")), path)


def load_process_text(text: str, path: Path) -> ProcessFile:
    """A process file held in memory (``path`` names it in errors and is the base of its
    relative paths): the turbine derived from a deck (``wtsim.model.from_deck``)."""
    raw = parse_yaml(text, path)
    if not isinstance(raw, dict):
        raise ConfigError(path, None, "expected a mapping of keys at the top level")
    return validate_process(_with_base(path, raw), path)


def validate_process(raw: dict, path: Path) -> ProcessFile:
    bad = non_finite_key(raw)            # every section's numbers, the blocks' own parameters too
    if bad is not None:
        raise ConfigError(path, bad[0], f"expected a finite number; got {bad[1]!r}")
    try:
        return ProcessFile.model_validate(raw)
    except ValidationError as e:
        raise config_error(path, e, ProcessFile) from None


def _section_model(annotation):
    """The model class of a section annotation (``X`` or an optional ``X | None``)."""
    import typing
    if getattr(annotation, "model_fields", None) is not None:
        return annotation
    for a in typing.get_args(annotation):
        if getattr(a, "model_fields", None) is not None:
            return a
    return annotation


def _field_info(model, loc):
    for i, part in enumerate(loc):
        f = getattr(model, "model_fields", {}).get(str(part))
        if f is None:
            return None
        if i == len(loc) - 1:
            return f
        model = _section_model(f.annotation)
    return None
