"""Controllers exported as FMUs: FMI 2.0 and 3.0 co-simulation through FMPy.

``wtsim run --controller path/to/ctrl.fmu`` puts a Functional Mock-up Unit (FMI standard,
https://fmi-standard.org: the export route out of Simulink, Modelica tools and others) in
the loop as the feedback controller.  It is stepped like a DISCON library
(:class:`wtsim.control.external.ExternalController`): at each controller sample t the
mapped measurements of that instant are set as the FMU's inputs, ``doStep(t, h)`` advances
it over the controller interval h, and its outputs become the demands the plant sees from
the next base step on, held until the next sample.  h is ``--controller-dt``, else the
FMU's ``DefaultExperiment stepSize``, else the base step (an integer multiple of it).

Variable mapping (``docs/controller_io.md`` lists wtsim's controller I/O):

* inputs: every FMU input (causality ``input``, type Real / Float64) gets one wtsim
  measurement.  By default the FMU variable named as the measurement, element by element
  for the per-blade ones: ``meas_gen_speed_rad_s``, ``meas_rotor_speed_rad_s``,
  ``meas_blade_pitch_rad[1]`` .. ``[3]``, ``meas_gen_torque_n_m``, ``meas_elec_power_w``,
  ``meas_hub_wind_speed_m_s``, ``meas_yaw_error_rad``, ...; all in SI units.
* outputs: the demands ``gen_torque_demand_n_m`` and ``pitch_demand_rad[1]`` .. ``[3]``
  are required, ``yaw_rate_demand_rad_s``, ``gen_contactor`` and ``shaft_brake`` optional
  (held at 0, 1 and 0 when the FMU has no such output); ``pitch_demand_rad`` maps one
  collective output to every blade.  FMU outputs left unmapped are ignored.
* the process file's ``controller_fmu`` section (:class:`FmuSection`) renames them
  (``inputs: {meas_gen_speed_rad_s: GenSpeed}``, ``outputs: {gen_torque_demand_n_m: GenTq}``),
  sets FMU parameters (``parameters: {Kp: 0.02}``) and, with ``baseline_parameters: true``,
  sets the FMU parameters named as the turbine's ``baseline_controller`` keys to its values.

Every FMI call goes through one checked call, :meth:`FmuController._call` (as FMPy's
``_FMU._call``), which turns a status above *warning* into :class:`FmuError` naming the
function, the status, the time and the FMU's last logged message; warnings are kept in
``messages``.  A bad FMU (missing file, not co-simulation, FMI 1.0, a mapped variable it
lacks, a failing instantiation or initialisation) is a :class:`~wtsim.errors.ConfigError`
(one line, exit 2); a failing step stops the run as a failing DISCON call does (exit 1, one
line naming the FMU, the FMI call, its status and the time), with what was recorded written;
the FMU is then only freed (after error) or left alone (after fatal), as the FMI standard asks.
"""
from __future__ import annotations

import ctypes
import math
import shutil
import tempfile
import time
from collections import deque
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from wtsim.control.interface import CMD, COMMANDS, MEAS, MEASUREMENTS, N_CMD, N_MEAS
from wtsim.errors import ConfigError, ControllerError


def _elements(signals, layout) -> dict[str, int]:
    """Element name -> position in the flat vector: ``name`` or ``name[k]`` (k from 1)."""
    out = {}
    for s in signals:
        sl = layout[s.name]
        for k in range(s.size):
            out[s.name if s.size == 1 else f"{s.name}[{k + 1}]"] = sl.start + k
    return out


#: measurement element -> position in the measurement vector
MEASUREMENT_ELEMENTS: dict[str, int] = _elements(MEASUREMENTS, MEAS)
#: demand element -> position in the command vector
DEMAND_ELEMENTS: dict[str, int] = _elements(COMMANDS, CMD)
#: demands the FMU must provide
REQUIRED_DEMANDS = ("gen_torque_demand_n_m", "pitch_demand_rad[1]", "pitch_demand_rad[2]", "pitch_demand_rad[3]")
#: held values of the optional demands the FMU does not provide
DEMAND_DEFAULTS = {"yaw_rate_demand_rad_s": 0.0, "gen_contactor": 1.0, "shaft_brake": 0.0}
#: one output for every element of a per-blade demand
COLLECTIVE = {"pitch_demand_rad": ("pitch_demand_rad[1]", "pitch_demand_rad[2]", "pitch_demand_rad[3]")}

_STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")
_REAL = ("Real", "Float64")
_PARAM_TYPES = ("Real", "Float64", "Integer", "Int32", "Boolean")
assert len(DEMAND_ELEMENTS) == N_CMD and len(MEASUREMENT_ELEMENTS) == N_MEAS


class FmuSection(BaseModel):
    """The process file's ``controller_fmu`` section: how an FMU controller's variables map
    to wtsim's controller I/O (see the module docstring for the defaults)."""
    model_config = ConfigDict(extra="forbid", frozen=True)

    inputs: dict[str, str] = Field(default_factory=dict, description="wtsim measurement -> FMU input "
                                   "variable, e.g. {meas_gen_speed_rad_s: GenSpeed}")
    outputs: dict[str, str] = Field(default_factory=dict, description="wtsim demand -> FMU output variable, "
                                    "e.g. {gen_torque_demand_n_m: GenTq, pitch_demand_rad: PitchCom}")
    parameters: dict[str, bool | int | float] = Field(default_factory=dict, description="FMU parameter -> "
                                                      "value, set before its initialisation")
    baseline_parameters: bool = Field(False, description="set the FMU parameters named as the "
                                      "baseline_controller keys to the turbine's values")

    @field_validator("inputs")
    @classmethod
    def _inputs(cls, v):
        for k in v:
            if k not in MEASUREMENT_ELEMENTS:
                raise ValueError(f"unknown measurement {k!r}; expected one of {', '.join(MEASUREMENT_ELEMENTS)}")
        return v

    @field_validator("outputs")
    @classmethod
    def _outputs(cls, v):
        for k in v:
            if k not in DEMAND_ELEMENTS and k not in COLLECTIVE:
                raise ValueError(f"unknown demand {k!r}; expected one of "
                                 f"{', '.join([*DEMAND_ELEMENTS, *COLLECTIVE])}")
        if "pitch_demand_rad" in v and any(b in v for b in COLLECTIVE["pitch_demand_rad"]):
            raise ValueError("give pitch_demand_rad (collective) or pitch_demand_rad[k] (per blade), not both")
        return v

    @field_validator("parameters")
    @classmethod
    def _parameters(cls, v):
        for k, x in v.items():
            if not math.isfinite(float(x)):
                raise ValueError(f"parameter {k!r} must be finite, got {x!r}")
        return v


class FmuError(ControllerError):
    """An FMI call of the controller FMU failed (status discard, error or fatal)."""

    def __init__(self, text: str, *, function: str = "", status: int = -1, time_s: float | None = None,
                 message: str = "") -> None:
        super().__init__(text)
        self.function = function
        self.status = status
        self.time_s = time_s
        self.message = message


class FmuController:
    """An FMI 2.0 / 3.0 co-simulation FMU as the feedback controller, with the
    ``start``/``step``/``finish``/``close`` interface of
    :class:`~wtsim.control.external.ExternalController`.

    ``path``: the .fmu; ``interval_s``: the communication step h (see
    :func:`default_interval`); ``section``: the process file's mapping (None: the
    defaults); ``baseline``: the turbine's baseline constants (``baseline_parameters``);
    ``process_file``: named in errors about the section's entries; ``md``: the FMU's model
    description if read already (:func:`read_fmu`).  The FMU is loaded,
    checked, instantiated and initialised here: any problem is a ConfigError."""

    def __init__(self, path: str | Path, interval_s: float, section: FmuSection | None = None,
                 baseline=None, process_file: str | Path | None = None, instance_name: str = "controller",
                 max_messages: int = 100, md=None) -> None:
        self.path = Path(path)
        self.h = float(interval_s)
        self.section = section or FmuSection()
        self._pfile = str(process_file) if process_file is not None else str(self.path)
        self.max_messages = int(max_messages)
        self.messages: list[str] = []
        self._log: deque[str] = deque(maxlen=5)
        self.call_time_s = 0.0
        self.call_count = 0
        self._t = 0.0
        self._fmu = None
        self._comp = None
        self._unzip: Path | None = None
        self._started = self._terminated = self._closed = False
        self._failed = 0                  # the worst status an FMI call returned (3 error, 4 fatal)
        md = read_fmu(self.path) if md is None else md
        self.md = md
        self.version = md.fmiVersion[0]                  # "2" or "3"
        self.label = f"FMU {self.path.name} (FMI {md.fmiVersion} co-simulation)"
        self._map(md)
        params = self._parameters(md, baseline)
        try:
            self._load(md, instance_name)
            self._initialise(params)
        except FmuError as e:
            self.close()
            raise ConfigError(self.path, None, f"the FMU failed to start: {e}") from None
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ mapping
    def _map(self, md) -> None:
        sec = self.section
        vars_ = {v.name: v for v in md.modelVariables}
        fmu_inputs = {v.name: v for v in md.modelVariables if v.causality == "input"}
        fmu_outputs = {v.name: v for v in md.modelVariables if v.causality == "output"}
        # inputs: every FMU input gets a measurement
        names = {m: m for m in MEASUREMENT_ELEMENTS} | dict(sec.inputs)
        for meas, var in sec.inputs.items():
            if var not in fmu_inputs:
                raise ConfigError(self._pfile, f"controller_fmu.inputs.{meas}", self._missing(var, vars_, "input",
                                                                                        fmu_inputs))
        by_var: dict[str, str] = {}
        for meas, var in names.items():
            if var in fmu_inputs:
                if var in by_var:
                    raise ConfigError(self._pfile, "controller_fmu.inputs", f"FMU input {var!r} is mapped from "
                                      f"both {by_var[var]} and {meas}; expected one measurement per input")
                by_var[var] = meas
        vr_in, src = [], []
        for var, v in fmu_inputs.items():
            if var not in by_var:
                raise ConfigError(self.path, f"input {var}", "expected an input named as a wtsim measurement "
                                  "or mapped from one in the process file's controller_fmu.inputs "
                                  f"(measurements: {', '.join(MEASUREMENT_ELEMENTS)}); got an unmapped input")
            self._check_scalar(v, _REAL, f"input {var}")
            vr_in.append(v.valueReference)
            src.append(MEASUREMENT_ELEMENTS[by_var[var]])
        self.input_map = {var: by_var[var] for var in fmu_inputs}
        # outputs: the required demands, the optional ones if present
        given = dict(sec.outputs)
        for coll, blades in COLLECTIVE.items():
            if coll in given:
                given |= {b: given[coll] for b in blades}
        out_names: dict[str, str] = {}
        for dem in DEMAND_ELEMENTS:
            var = given.get(dem, dem)
            if var in fmu_outputs:
                self._check_scalar(fmu_outputs[var], _REAL, f"output {var}")
                out_names[dem] = var
            elif dem in given:
                key = "pitch_demand_rad" if dem in COLLECTIVE["pitch_demand_rad"] and "pitch_demand_rad" in \
                    sec.outputs else dem
                raise ConfigError(self._pfile, f"controller_fmu.outputs.{key}",
                                  self._missing(var, vars_, "output", fmu_outputs))
            elif dem in REQUIRED_DEMANDS:
                raise ConfigError(self.path, f"output {dem}", "expected an FMU output for this demand, named as it "
                                  "or mapped in the process file's controller_fmu.outputs (FMU outputs: "
                                  f"{', '.join(fmu_outputs) or 'none'}); got none")
        self.output_map = out_names
        out_vars = list(dict.fromkeys(out_names.values()))
        self._vr_in = (ctypes.c_uint32 * len(vr_in))(*vr_in)
        self._val_in = (ctypes.c_double * len(vr_in))()
        self._in_np = np.ctypeslib.as_array(self._val_in) if vr_in else np.zeros(0)
        self._in_src = np.array(src, dtype=np.intp)
        self._vr_out = (ctypes.c_uint32 * len(out_vars))(*[fmu_outputs[v].valueReference for v in out_vars])
        self._val_out = (ctypes.c_double * len(out_vars))()
        self._out_np = np.ctypeslib.as_array(self._val_out)
        self._cmd_pos = np.array([DEMAND_ELEMENTS[d] for d in out_names], dtype=np.intp)
        self._cmd_src = np.array([out_vars.index(out_names[d]) for d in out_names], dtype=np.intp)
        self._cmd_default = np.zeros(N_CMD)
        for d, val in DEMAND_DEFAULTS.items():
            self._cmd_default[DEMAND_ELEMENTS[d]] = val

    def _missing(self, var: str, vars_: dict, kind: str, of_kind: dict) -> str:
        what = f"an {kind} variable of the FMU"
        if var in vars_:
            what += f" ({var!r} is a {vars_[var].causality})"
        return f"expected {what} ({kind}s: {', '.join(of_kind) or 'none'}); got {var!r}"

    def _check_scalar(self, v, types: tuple[str, ...], key: str) -> None:
        if v.type not in types:
            raise ConfigError(self.path, key, f"expected a variable of type {' or '.join(types)}; got {v.type}")
        if getattr(v, "dimensions", None):
            raise ConfigError(self.path, key, "expected a scalar variable; got an array")

    def _parameters(self, md, baseline) -> list[tuple[object, float]]:
        """(variable, value) of the parameters to set: the baseline's, then the section's."""
        params = {v.name: v for v in md.modelVariables if v.causality == "parameter"}
        values: dict[str, tuple[str, float]] = {}
        if self.section.baseline_parameters:
            if baseline is None:
                raise ConfigError(self._pfile, "controller_fmu.baseline_parameters", "expected a turbine "
                                  "with a baseline_controller section; got none")
            found = {k: v for k, v in baseline.model_dump().items() if k in params}
            if not found:
                raise ConfigError(self._pfile, "controller_fmu.baseline_parameters", "expected FMU parameters "
                                  f"named as the baseline_controller keys; the FMU has {', '.join(params) or 'none'}")
            values |= {k: ("controller_fmu.baseline_parameters", float(x)) for k, x in found.items()}
        values |= {k: (f"controller_fmu.parameters.{k}", x) for k, x in self.section.parameters.items()}
        out = []
        for name, (key, x) in values.items():
            if name not in params:
                raise ConfigError(self._pfile, key, f"expected a parameter of the FMU (parameters: "
                                  f"{', '.join(params) or 'none'}); got {name!r}")
            v = params[name]
            if v.type not in _PARAM_TYPES or getattr(v, "dimensions", None):
                raise ConfigError(self._pfile, key, f"expected a scalar parameter of type "
                                  f"{' or '.join(_PARAM_TYPES)}; got {v.type}")
            if v.variability not in ("fixed", "tunable") or getattr(v, "initial", None) == "calculated":
                raise ConfigError(self._pfile, key, f"expected a parameter the FMU lets set (variability fixed "
                                  f"or tunable, initial exact); got variability {v.variability}, "
                                  f"initial {getattr(v, 'initial', None)}")
            out.append((v, x))
        return out

    # ------------------------------------------------------------------ FMI calls
    def _call(self, fname: str, *args):
        """The one checked FMI call: status > warning -> :class:`FmuError`; a warning is
        kept in ``messages``."""
        from fmpy.fmi1 import FMICallException
        try:
            res = getattr(self._fmu, fname)(*args)
        except FMICallException as e:
            status = int(e.status)
            self._failed = max(self._failed, status)
            label = _STATUS[status] if 0 <= status < len(_STATUS) else "illegal status"
            msg = self._log[-1] if self._log else ""
            when = f" at t = {self._t:.6g} s" if self._started else ""
            raise FmuError(f"{self.label}: {fname} returned {label}{when}" + (f": {msg}" if msg else ""),
                           function=fname, status=status, time_s=self._t if self._started else None,
                           message=msg) from None
        if res == 1 and not fname.startswith(("fmi2Instantiate", "fmi3Instantiate")):
            self._note(f"{fname} returned warning" + (f": {self._log[-1]}" if self._log else ""))
        return res

    def _on_log(self, status: int, category: bytes | None, message: bytes | None) -> None:
        text = (message or b"").decode("utf-8", errors="replace").strip()
        cat = (category or b"").decode("utf-8", errors="replace")
        label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
        self._log.append(text)
        if status >= 1:
            self._note(f"[{label}{'/' + cat if cat else ''}] {text}")

    def _note(self, text: str) -> None:
        self.messages.append(text)
        if len(self.messages) > self.max_messages:
            del self.messages[: len(self.messages) - self.max_messages]

    def _load(self, md, instance_name: str) -> None:
        import fmpy
        self._unzip = Path(tempfile.mkdtemp(prefix="wtsim-fmu-"))
        try:
            fmpy.extract(str(self.path), unzipdir=str(self._unzip))
        except Exception as e:  # noqa: BLE001 - a broken archive is the FMU's problem
            raise ConfigError(self.path, None, f"expected an FMU (a ZIP archive); cannot extract it: {e}") from None
        kw = dict(guid=md.guid, unzipDirectory=str(self._unzip), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=instance_name)
        try:
            if self.version == "2":
                from fmpy.fmi2 import FMU2Slave
                self._fmu = FMU2Slave(**kw)
            else:
                from fmpy.fmi3 import FMU3Slave
                self._fmu = FMU3Slave(**kw)
        except Exception as e:  # noqa: BLE001 - FMPy raises Exception/AttributeError for a bad binary
            first = (str(e).strip().splitlines() or [type(e).__name__])[0]
            raise ConfigError(self.path, None, f"expected a co-simulation binary for this platform "
                              f"({fmpy.platform}) with every FMI {md.fmiVersion} function; cannot load it: "
                              f"{first}") from None
        name = instance_name.encode()
        if self.version == "2":
            from fmpy import calloc, free
            from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                                   fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CoSimulation)
            from fmpy.logging import addLoggerProxy
            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: self._on_log(status, cat, msg))
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            addLoggerProxy(ctypes.byref(cb))
            self._callbacks = cb
            resources = (self._unzip / "resources").as_uri().encode()
            self._comp = self._call("fmi2Instantiate", name, fmi2CoSimulation, md.guid.encode(), resources,
                                    ctypes.byref(cb), 0, 0)
        else:
            from fmpy.fmi3 import fmi3IntermediateUpdateCallback, fmi3LogMessageCallback, fmi3ValueReference
            self._callbacks = (fmi3LogMessageCallback(lambda env, status, cat, msg: self._on_log(status, cat, msg)),
                               fmi3IntermediateUpdateCallback(), (fmi3ValueReference * 0)())
            resources = (str(self._unzip / "resources") + "/").encode()
            self._comp = self._call("fmi3InstantiateCoSimulation", name, md.guid.encode(), resources, False, False,
                                    False, False, self._callbacks[2], 0, None, self._callbacks[0],
                                    self._callbacks[1])
        if not self._comp:
            msg = self._log[-1] if self._log else "(no message)"
            raise FmuError(f"{self.label}: instantiation returned no instance: {msg}", function="instantiate")

    def _initialise(self, params) -> None:
        c = self._comp
        for v, x in params:
            vr = (ctypes.c_uint32 * 1)(v.valueReference)
            if v.type in _REAL:
                val, fn = (ctypes.c_double * 1)(float(x)), "Real" if self.version == "2" else "Float64"
            elif v.type == "Boolean":
                val = (ctypes.c_int * 1)(int(bool(x))) if self.version == "2" else (ctypes.c_bool * 1)(bool(x))
                fn = "Boolean"
            else:
                if float(x) != int(x):
                    raise ConfigError(self._pfile, f"controller_fmu.parameters.{v.name}",
                                      f"expected an integer (an {v.type} parameter); got {x!r}")
                val, fn = (ctypes.c_int32 * 1)(int(x)), "Integer" if self.version == "2" else "Int32"
            if self.version == "2":
                self._call(f"fmi2Set{fn}", c, vr, 1, val)
            else:
                self._call(f"fmi3Set{fn}", c, vr, 1, val, 1)
        if self.version == "2":
            self._call("fmi2SetupExperiment", c, 0, 0.0, 0.0, 0, 0.0)
            self._call("fmi2EnterInitializationMode", c)
            self._call("fmi2ExitInitializationMode", c)
        else:
            self._call("fmi3EnterInitializationMode", c, False, 0.0, 0.0, False, 0.0)
            self._call("fmi3ExitInitializationMode", c)
            from fmpy.fmi3 import fmi3Boolean, fmi3Float64
            self._step_flags = (fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64())
            self._step_refs = tuple(ctypes.byref(f) for f in self._step_flags)

    # ------------------------------------------------------------------ controller interface
    def start(self, t: float, meas: np.ndarray) -> np.ndarray:
        """The first sample (a time step as every other; the FMU is initialised already)."""
        if self._closed:
            raise ControllerError(f"{self.label}: controller is closed")
        self._started = True
        return self.step(t, meas)

    def step(self, t: float, meas: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Inputs of time ``t``, one ``doStep(t, h)``, the demands (into ``out``)."""
        out = np.empty(N_CMD) if out is None else out
        self._t = float(t)
        c = self._comp
        t0 = time.perf_counter()
        self._in_np[:] = np.asarray(meas, dtype=np.float64)[self._in_src]
        n_in, n_out = len(self._in_np), len(self._out_np)
        if self.version == "2":
            if n_in:
                self._call("fmi2SetReal", c, self._vr_in, n_in, self._val_in)
            self._call("fmi2DoStep", c, self._t, self.h, 1)
            self._call("fmi2GetReal", c, self._vr_out, n_out, self._val_out)
        else:
            if n_in:
                self._call("fmi3SetFloat64", c, self._vr_in, n_in, self._val_in, n_in)
            self._call("fmi3DoStep", c, self._t, self.h, True, *self._step_refs)
            if self._step_flags[1].value:
                raise FmuError(f"{self.label}: fmi3DoStep asked to terminate the simulation at t = {t:.6g} s",
                               function="fmi3DoStep", time_s=self._t)
            self._call("fmi3GetFloat64", c, self._vr_out, n_out, self._val_out, n_out)
        self.call_time_s += time.perf_counter() - t0
        self.call_count += 1
        out[:] = self._cmd_default
        out[self._cmd_pos] = self._out_np[self._cmd_src]
        if not np.isfinite(out).all():
            bad = next(d for d, i in DEMAND_ELEMENTS.items() if not math.isfinite(out[i]))
            raise FmuError(f"{self.label}: at t = {t:.6g} s the demand {bad} = {out[DEMAND_ELEMENTS[bad]]!r} "
                           f"(FMU output {self.output_map[bad]!r}) is not finite", time_s=self._t)
        return out

    def finish(self, t: float | None = None, meas: np.ndarray | None = None) -> None:
        """Terminate the FMU (once)."""
        if self._comp is None or self._terminated or self._closed or self._failed >= 3:
            return                                # after error or fatal: no fmiTerminate (see close)
        self._terminated = True
        self._call("fmi2Terminate" if self.version == "2" else "fmi3Terminate", self._comp)

    def close(self) -> None:
        """Terminate if still due (a failure is kept in ``messages``), free the instance,
        unload the library and delete the extracted files.  After a call returned error the
        instance is freed without terminating it, after fatal it is neither terminated nor
        freed: what the FMI standard allows then (FMI 2.0 2.1.3, FMI 3.0 2.2.3)."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._comp is not None and self._failed >= 4:
                # fatal: no further call of any function of any instance (FMI 2.0 2.1.3, FMI 3.0 2.2.3)
                self._note("the FMU returned fatal: not terminated and not freed")
                self._comp = None
            if self._comp is not None:
                if not self._terminated and self._failed < 3:     # after error: free it only (FMI 2.0 2.1.3)
                    self._terminated = True
                    try:
                        self._call("fmi2Terminate" if self.version == "2" else "fmi3Terminate", self._comp)
                    except FmuError as e:
                        self._note(f"terminate failed: {e}")
                self._call("fmi2FreeInstance" if self.version == "2" else "fmi3FreeInstance", self._comp)
                self._comp = None
        finally:
            if self._fmu is not None:
                self._fmu.freeLibrary()
                self._fmu = None
            if self._unzip is not None:
                shutil.rmtree(self._unzip, ignore_errors=True)

    # ------------------------------------------------------------------ checkpoint
    def save_state(self) -> bytes:
        """The FMU's state, serialized (FMI 2 ``fmi2GetFMUstate`` + ``fmi2SerializeFMUstate``,
        FMI 3 ``fmi3GetFMUState`` + ``fmi3SerializeFMUState``), for a checkpoint
        (:mod:`wtsim.io.checkpoint`); the FMU must declare the capability (:func:`fmu_can_save_state`)."""
        v2, c = self.version == "2", self._comp
        state = ctypes.c_void_p()
        self._call("fmi2GetFMUstate" if v2 else "fmi3GetFMUState", c, ctypes.byref(state))
        try:
            size = ctypes.c_size_t()
            self._call("fmi2SerializedFMUstateSize" if v2 else "fmi3SerializedFMUStateSize", c, state,
                       ctypes.byref(size))
            buf = ctypes.create_string_buffer(size.value)
            self._call("fmi2SerializeFMUstate" if v2 else "fmi3SerializeFMUState", c, state,
                       buf if v2 else ctypes.cast(buf, ctypes.POINTER(ctypes.c_uint8)), size)
            return buf.raw
        finally:
            self._call("fmi2FreeFMUstate" if v2 else "fmi3FreeFMUState", c, ctypes.byref(state))

    def restore_state(self, data: bytes) -> None:
        """Set the FMU's state from :meth:`save_state`'s bytes (deserialize, set, free)."""
        v2, c = self.version == "2", self._comp
        buf = ctypes.create_string_buffer(bytes(data), size=len(data))
        state = ctypes.c_void_p()
        if v2:
            self._call("fmi2DeSerializeFMUstate", c, buf, len(data), ctypes.byref(state))
        else:
            self._call("fmi3DeserializeFMUState", c, ctypes.cast(buf, ctypes.POINTER(ctypes.c_uint8)), len(data),
                       ctypes.byref(state))
        try:
            self._call("fmi2SetFMUstate" if v2 else "fmi3SetFMUState", c, state)
        finally:
            self._call("fmi2FreeFMUstate" if v2 else "fmi3FreeFMUState", c, ctypes.byref(state))

    def __repr__(self) -> str:
        return f"FmuController({str(self.path)!r}, h={self.h}, calls={self.call_count})"


def fmu_can_save_state(md) -> bool:
    """Whether the FMU declares that its state can be got, set and serialized (FMI 2
    ``canGetAndSetFMUstate`` and ``canSerializeFMUstate``, FMI 3 ``canGetAndSetFMUState`` and
    ``canSerializeFMUState``): what a checkpoint (``--checkpoint-every``) of it needs."""
    cs = md.coSimulation
    return bool(cs is not None and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate)


def read_fmu(path: str | Path):
    """The model description of a co-simulation FMU of FMI 2.0 or 3.0, or a ConfigError."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError("--controller", "controller", f"expected an existing FMU file; got {str(path)!r}")
    from fmpy import read_model_description

    def read(validate: bool):
        try:
            return read_model_description(str(path), validate=validate)
        except Exception as e:  # noqa: BLE001 - FMPy raises Exception for a bad archive or description
            lines = [ln.strip(" -") for ln in str(e).strip().splitlines()] or [type(e).__name__]
            raise ConfigError(path, None, "expected an FMU with a valid modelDescription.xml; "
                              + " ".join(lines[:2])) from None

    md = read(False)                 # what it is first, then whether its description is valid
    if not md.fmiVersion.startswith(("2.", "3.")):
        raise ConfigError(path, "fmiVersion", f"expected an FMU of FMI 2.0 or 3.0; got {md.fmiVersion}")
    if md.coSimulation is None:
        kinds = [k for k, x in (("model exchange", md.modelExchange),
                                ("scheduled execution", getattr(md, "scheduledExecution", None))) if x is not None]
        raise ConfigError(path, "CoSimulation", "expected a co-simulation FMU; got "
                          f"{' and '.join(kinds) or 'no interface'} only")
    return read(True)


def default_interval(md, controller_dt: float | None) -> float | None:
    """The controller interval: ``--controller-dt``, else the FMU's DefaultExperiment
    stepSize, else None (the base step)."""
    if controller_dt is not None:
        return controller_dt
    de = getattr(md, "defaultExperiment", None)
    step = getattr(de, "stepSize", None) if de is not None else None
    return float(step) if step else None
