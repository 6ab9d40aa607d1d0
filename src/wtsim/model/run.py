"""The run description: one validated object for everything a simulation run is.

A run names the turbine and the controller, the wind, the sea and the grid, the
models (aerodynamics, structure, generator, devices), the initial state, the timed
faults and operator commands, the output settings, the real-time pacing, the
network bridges and the seed.  A scenario file, the options of ``wtsim run`` and
``wtsim serve``, a campaign case and the ``run`` record of a ``summary.json`` all
produce one :class:`Run`; :func:`wtsim.session.simulate` and
:func:`wtsim.model.plant.build_plant` take it whole, and nothing unpacks it into
keyword lists.

Layers, lowest first:

1. the defaults of the command (``wtsim run``: 120 s of ``step:8,14@60``), or a
   file: a scenario file (YAML) or a ``summary.json`` / ``run.yaml`` of an earlier
   run (``--from``), whose relative paths are relative to the file;
2. the options given on the command line, each mapped onto one field by
   :data:`OPTIONS`.

The result is validated once: unknown keys, wrong types, NaN or infinite numbers,
out-of-range values, unknown fault or command names and event times past the
duration are rejected with the file (or the option), the key and what was expected.
Paths (wind files, turbine directories, a DISCON library and its parameter file) are
made absolute, so that the recorded run repeats from any folder.

Example scenario file::

    turbine: nrel5mw
    controller: rosco
    duration_s: 120
    wind: {spec: "step:8,14@60"}
    faults:
      - {kind: pitch_stuck, at_s: 30, blade: 2}
    commands:
      - {at_s: 90, command: emergency_stop}

The faults and commands are declared in :mod:`wtsim.model.scenario`.  The JSON
schema of this model is generated into ``docs/run_schema.json``.
"""
from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from wtsim.errors import ConfigError
from wtsim.model.process import config_error, read_yaml_mapping
from wtsim.model.scenario import Command, Fault, device_fault_problem
from wtsim.sim.realtime import RealtimeSpec


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class WindSpec(_Strict):
    spec: str = Field(description="a --wind spec: 11.4 | step:8,14@60 | turbulent:12,B,seed=3 | eog:16@30 | "
                      "ramp:4,24@20,620 | file.wnd | file.bts")
    shear_exp: float | None = Field(None, ge=-1.0, le=1.0, description="power-law shear exponent "
                                    "(reference height = hub height)")
    yaw_error_deg: float = Field(0.0, ge=-180, le=180, description="steady wind direction relative to the "
                                 "rotor axis [deg]")

    @field_validator("spec")
    @classmethod
    def _spec(cls, v):
        from wtsim.external.wind_spec import check_wind_spec
        return _checked(check_wind_spec, v)


class OutputSpec(_Strict):
    stats_from_s: float | None = Field(None, ge=0, description="statistics over t >= this [s]; default "
                                       "half the duration")
    dt_out_s: float | None = Field(None, gt=0, description="output interval [s]; default the base step")
    plot: bool = Field(True, description="write plot.png of the main channels")


def _expect_entry(text: str) -> str:
    """One ``expect:`` check, parsed (:mod:`wtsim.post.requirements`) to reject a malformed one."""
    from wtsim.post.requirements import RequirementError, parse_check
    try:
        parse_check(text)
    except RequirementError as e:
        raise ValueError(str(e)) from None
    return text


class Run(_Strict):
    """One simulation run (see the module docstring)."""
    turbine: str = Field("nrel5mw", description="turbine name, directory with process.yaml, or process file")
    controller: str = Field("rosco", description="builtin | rosco | LIB.so:PARAMFILE | CTRL.fmu | udp://HOST:PORT")
    controller_dt_s: float | None = Field(None, gt=0, le=1.0, description="controller interval [s]; "
                                          "default the base step (ROSCO: the process file's)")
    aero: Literal["rotor_effective", "bem"] | None = Field(None, description="aerodynamic model "
                                                           "(default: process file)")
    structure: Literal["rigid", "linear"] | None = Field(None, description="structural model "
                                                         "(default: process file)")
    generator: Literal["torque_lag", "dfig", "dfig_reduced"] | None = Field(
        None, description="electric conversion model (default: process file)")
    grid: str | None = Field(None, description="grid events, e.g. 'dip:0.33,0.2@5 freq:49.5,2@10' (DFIG)")
    sea: str | None = Field(None, description="sea state, as --sea: 'HS,TP[,DIR][,KEY=VALUE...]', "
                            "'regular:H,T[,DIR]' or 'calm' (offshore turbines)")
    devices: bool = Field(False, description="peripheral devices and thermal networks in the plant")
    duration_s: float = Field(gt=0, le=1e6, description="simulated time [s]")
    seed: int = Field(0, ge=0, le=2 ** 32 - 1, description="seed of every random source")
    wind: WindSpec
    ambient_temperature_c: float = Field(10.0, ge=-40, le=50, description="ambient temperature [degC] "
                                         "(with the devices)")
    initial_state: Literal["production", "parked"] = Field(
        "production", description="start at the operating point of the initial wind, or parked: "
        "rotor at rest, blades feathered, generator off, shaft brake applied")
    faults: tuple[Fault, ...] = ()
    commands: tuple[Command, ...] = ()
    output: OutputSpec = OutputSpec()
    expect: tuple[Annotated[str, AfterValidator(_expect_entry)], ...] = Field(
        (), description="pass/fail checks over the run's channels, states and events, read by `wtsim test` "
        "(grammar: wtsim.post.requirements), e.g. 'max(RotSpeed) < 1.15 * rated(RotSpeed)', 'no trip'")
    realtime: RealtimeSpec = RealtimeSpec()
    modbus: str | None = Field(None, description="serve a Modbus TCP server at HOST:PORT")
    allow_remote: bool = Field(False, description="allow binding a network bridge to a non-loopback address")
    description: str = ""

    @field_validator("sea")
    @classmethod
    def _sea(cls, v):
        from wtsim.external.waves.sea_state import parse_sea
        return v if v is None else _checked(parse_sea, v)

    @field_validator("grid")
    @classmethod
    def _grid(cls, v):
        from wtsim.external.grid import grid_params_from_spec
        return v if v is None else _checked(grid_params_from_spec, v)

    @field_validator("controller")
    @classmethod
    def _controller(cls, v):
        if v.startswith("udp://"):
            from wtsim.control.udp import parse_udp_url
            _checked(parse_udp_url, v, allow_remote=True)     # the host is checked when it binds
        elif v not in ("builtin", "rosco") and ":" not in v and not v.endswith(".fmu"):
            raise ValueError("expected builtin, rosco, LIB.so:PARAMFILE, CTRL.fmu or udp://HOST:PORT")
        return v

    @field_validator("modbus")
    @classmethod
    def _modbus(cls, v):
        from wtsim.control.modbus import parse_address
        if v is not None:
            try:
                port = parse_address(v, allow_remote=True)[1]    # the host is checked when it binds
            except ConfigError:
                port = 0
            if not 1 <= port <= 65535:
                raise ValueError(f"expected HOST:PORT with a port 1..65535; got {v!r}")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        dt_out = self.output.dt_out_s
        if dt_out is not None and dt_out > self.duration_s:
            raise ValueError(f"output.dt_out_s = {dt_out} s: expected an output interval within the duration "
                             f"{self.duration_s} s")
        sf = self.output.stats_from_s
        if sf is not None and sf >= self.duration_s:
            raise ValueError(f"output.stats_from_s = {sf} s: statistics need t >= stats_from_s inside the "
                             f"duration {self.duration_s} s")
        for i, f in enumerate(self.faults):
            bad = device_fault_problem(f)
            if bad is not None:
                raise ValueError(f"faults.{i}.{bad[0]}: {bad[1]}")
            if f.at_s >= self.duration_s:
                raise ValueError(f"faults.{i}.at_s = {f.at_s} s lies beyond the duration "
                                 f"{self.duration_s} s")
        for i, c in enumerate(self.commands):
            if c.at_s >= self.duration_s:
                raise ValueError(f"commands.{i}.at_s = {c.at_s} s lies beyond the duration "
                                 f"{self.duration_s} s")
        if self.expect:
            from wtsim.post.requirements import check_against_run, parse_check
            for i, text in enumerate(self.expect):
                bad = check_against_run(parse_check(text), self.duration_s, len(self.faults), len(self.commands))
                if bad is not None:
                    raise ValueError(f"expect.{i}: {bad}; got {text!r}")
        return self

    def record(self) -> dict:
        """The run as plain data (JSON types), as ``summary.json`` and ``run.yaml`` hold it
        (``expect`` only when the run has checks: a run without them records, and digests,
        as before they existed)."""
        rec = self.model_dump(mode="json")
        if not rec.get("expect"):
            rec.pop("expect", None)
        return rec

    def digest(self) -> str:
        """12 hex digits of a hash of the whole description: equal runs, equal digests."""
        text = json.dumps(self.record(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:12]


def _checked(parse, text: str, **kw) -> str:
    """``text`` if ``parse`` accepts it; its ConfigError's problem as the field's error."""
    try:
        parse(text, **kw)
    except ConfigError as e:
        raise ValueError(e.problem) from None
    return text


#: the flat option names of ``wtsim run`` / ``wtsim serve`` and the field each one sets
OPTIONS: dict[str, tuple[str, ...]] = {
    "turbine": ("turbine",),
    "controller": ("controller",),
    "controller_dt": ("controller_dt_s",),
    "wind": ("wind", "spec"),
    "shear": ("wind", "shear_exp"),
    "yaw_error": ("wind", "yaw_error_deg"),
    "tmax": ("duration_s",),
    "seed": ("seed",),
    "stats_from": ("output", "stats_from_s"),
    "dt_out": ("output", "dt_out_s"),
    "plot": ("output", "plot"),
    "realtime": ("realtime", "enabled"),
    "on_overrun": ("realtime", "on_overrun"),
    "speed": ("realtime", "speed"),
    "modbus": ("modbus",),
    "allow_remote": ("allow_remote",),
    "generator": ("generator",),
    "grid": ("grid",),
    "aero": ("aero",),
    "structure": ("structure",),
    "sea": ("sea",),
    "devices": ("devices",),
    "ambient": ("ambient_temperature_c",),
    "initial_state": ("initial_state",),
    "faults": ("faults",),
    "commands": ("commands",),
}

#: what ``wtsim run`` simulates when neither a file nor an option says otherwise
RUN_DEFAULTS: dict[str, Any] = {"duration_s": 120.0, "wind": {"spec": "step:8,14@60"}}


def option_flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def _set(raw: dict, path: tuple[str, ...], value) -> None:
    d = raw
    for k in path[:-1]:
        nxt = d.get(k)
        d[k] = nxt = dict(nxt) if isinstance(nxt, dict) else {}
        d = nxt
    d[path[-1]] = value


def run_from_options(options: dict[str, Any], base: dict | None = None, base_file: Path | None = None,
                     defaults: dict | None = None) -> Run:
    """The run of ``base`` (a file's mapping, else ``defaults``, else :data:`RUN_DEFAULTS`)
    with every option that is not None set on top, validated once.  ``options`` are the
    flat names of :data:`OPTIONS`, plus ``turbulence`` (``--wind 16 --turbulence B`` is
    ``--wind turbulent:16,B,seed=<seed + 1>``).  Relative paths of ``base`` are relative
    to ``base_file``'s folder, those of the options to the working directory."""
    raw = json.loads(json.dumps(base if base is not None else (defaults or RUN_DEFAULTS)))
    given: dict[tuple[str, ...], str] = {}
    opts = {k: v for k, v in options.items() if v is not None}
    turbulence = opts.pop("turbulence", None)
    for name, value in opts.items():
        if name not in OPTIONS:
            raise ConfigError(None, option_flag(name), f"not a run option; expected one of "
                              f"{', '.join(option_flag(n) for n in OPTIONS)}")
        _set(raw, OPTIONS[name], value)
        given[OPTIONS[name]] = name
    if turbulence:
        mean = (raw.get("wind") or {}).get("spec")
        try:
            mean_f = float(mean)
        except (TypeError, ValueError):
            raise ConfigError(None, "--turbulence", f"needs a steady mean wind (--wind 16); got {mean!r}") from None
        _set(raw, ("wind", "spec"), f"turbulent:{mean_f:g},{turbulence},seed={int(raw.get('seed', 0)) + 1}")
        given[("wind", "spec")] = "turbulence"
    try:
        run = Run.model_validate(raw)
    except ValidationError as e:
        raise _run_error(e, given, base_file) from None
    file_dir = Path(base_file).resolve().parent if base_file is not None else Path.cwd()
    return _absolute_paths(run, {p: Path.cwd() if p in given else file_dir for p in
                                 (("turbine",), ("controller",), ("wind", "spec"))})


def _run_error(e: ValidationError, given: dict, base_file: Path | None) -> ConfigError:
    """The file's error, or the option's when the offending value came from an option."""
    ce = config_error(base_file, e, Run)
    loc = tuple(str(p) for p in e.errors()[0]["loc"])
    if not loc:           # a check across fields: its message starts with the key it names
        m = re.match(r"([a-z_][\w.]*)[ :]", ce.problem)
        loc = tuple(m.group(1).split(".")) if m else ()
    if loc[:1] == ("expect",) and len(loc) > 1 and base_file is not None:
        ce = _expect_error(ce, base_file, loc)
    for path, name in given.items():
        if loc[:len(path)] == path:
            return ConfigError(option_flag(name), ce.key, ce.problem)
    return ce


def _expect_error(ce: ConfigError, base_file: Path, loc: tuple) -> ConfigError:
    """A bad ``expect:`` entry's error with the file's line of the entry in its key."""
    from wtsim.post.requirements import expect_line
    try:
        i = int(loc[1])
    except ValueError:
        return ce
    line = expect_line(base_file, i)
    problem = re.sub(r"^expect\.\d+: ", "", ce.problem)
    return ConfigError(ce.file, f"expect.{i}" + (f" (line {line})" if line else ""), problem)


def _absolute(text: str, base: Path) -> str:
    p = Path(text).expanduser()
    return str(p if p.is_absolute() else (base / p).resolve())


def _absolute_paths(run: Run, bases: dict[tuple[str, ...], Path]) -> Run:
    """Wind files, turbine paths (not names of shipped turbines) and a DISCON library with
    its parameter file, absolute."""
    upd: dict[str, Any] = {}
    spec = run.wind.spec
    if spec.endswith((".wnd", ".bts")):
        upd["wind"] = run.wind.model_copy(update={"spec": _absolute(spec, bases[("wind", "spec")])})
    tb = bases[("turbine",)]
    if run.turbine.endswith((".yaml", ".yml")) or "/" in run.turbine or (tb / run.turbine).exists():
        upd["turbine"] = _absolute(run.turbine, tb)
    c = run.controller
    if c.endswith(".fmu") and not c.startswith("udp://"):            # an FMU (wtsim.control.fmu)
        upd["controller"] = _absolute(c, bases[("controller",)])
    elif c not in ("builtin", "rosco") and not c.startswith("udp://") and ":" in c:
        lib, param = c.rsplit(":", 1)
        cb = bases[("controller",)]
        upd["controller"] = f"{_absolute(lib, cb)}:{_absolute(param, cb)}"
    return run.model_copy(update=upd) if upd else run


def read_run_file(path: str | Path) -> dict:
    """The run mapping of a scenario file, a ``run.yaml`` or a ``summary.json`` (its
    ``run`` record)."""
    path = Path(path)
    raw = read_yaml_mapping(path, "run file")      # JSON is YAML
    if "run" in raw and "wtsim_version" in raw:     # a summary.json
        raw = raw["run"]
        if not isinstance(raw, dict):
            raise ConfigError(path, "run", "expected the run description of a wtsim summary")
    return raw


def load_run(path: str | Path) -> Run:
    """A scenario file (or ``run.yaml``, ``summary.json``) as a validated run."""
    path = Path(path)
    return run_from_options({}, read_run_file(path), path)


def write_run_yaml(run: Run, path: Path) -> None:
    import yaml
    path.write_text("# wtsim run description: `wtsim run --from " + path.name + "` repeats it\n"
                    + yaml.safe_dump(run.record(), sort_keys=False))


def run_schema() -> str:
    """The JSON schema of a run (``docs/run_schema.json``)."""
    return json.dumps(Run.model_json_schema(), indent=2) + "\n"
