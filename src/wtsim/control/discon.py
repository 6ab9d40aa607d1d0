"""External Bladed-style DISCON controllers (e.g. ROSCO) called through ctypes: the adapter.

Implements the host side of the legacy Bladed DLL interface
``void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE,
char *avcOUTNAME, char *avcMSG)`` the way OpenFAST's ServoDyn does it
(``modules/servodyn/src/BladedInterface.f90``: ``CallBladedLegacyDLL``,
``Fill_avrSWAP``, ``Retrieve_avrSWAP``, ``CheckDLLReturnValues``,
``BladedInterface_End``), see also ``/work/shared/reference/bladed_discon_interface.md``.

Layers
------
* :class:`~wtsim.control.discon_library.DisconLibrary` (:mod:`wtsim.control.discon_library`):
  the raw ctypes layer, one private copy of the shared library per instance.
* :class:`DisconController` (this module): the adapter between the simulator's
  measurement and command vectors (:mod:`wtsim.control.interface`) and the swap array
  (:mod:`wtsim.control.swap`, looked up by name: no record numbers in this module; the
  record tables and protocol constants are :mod:`wtsim.control.discon_records`).
  Every foreign call goes through one compiled call,
  :func:`~wtsim.control.discon_ffi.discon_call` (:mod:`wtsim.control.discon_ffi`: records
  filled for the status, aviFAIL/avcMSG reset, the call timed on CLOCK_MONOTONIC into
  ``call_count`` / ``call_time_s``, so the simulator reports the controller's own cost
  apart from the plant's); the time-step call :func:`~wtsim.control.discon_ffi.discon_sample`
  adds the read-back and the host-side checks and returns a code that one Python handler,
  :meth:`DisconController.sample_result`, turns into a note or a typed error
  (:class:`DisconFailure`, :class:`DisconProtocolError`).  The plant's step calls
  :func:`~wtsim.control.discon_ffi.discon_sample` from compiled code through the addresses
  in :attr:`DisconController.call_args` (:class:`wtsim.control.external.DisconBlock`).
* Helpers (:mod:`wtsim.control.discon_library`): ``rosco_paths``,
  ``prepare_rosco_param_file``, ``redirect_fd_stdout`` (ROSCO prints through Fortran
  unit 6 = fd 1).
"""
from __future__ import annotations

import ctypes
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import NoReturn

import numpy as np

from wtsim.control import swap
from wtsim.control.discon_ffi import (A_CLOCK, A_CV, A_FAIL, A_FN, A_HV, A_INFILE, A_IV, A_LAST_MEAS, A_MSG,
                                      A_N_CV, A_N_IV, A_NEXT_STATUS, A_OUTNAME, A_ROOT, A_ROOT_LEN, A_STATS, A_SWAP,
                                      A_TIMESPEC, CALL_CLOSED, CALL_OK, CALL_REJECTED, N_ARGS, _compile_calls,
                                      _swap_retrieve, discon_call, discon_sample)
from wtsim.control.discon_library import DisconLibrary
from wtsim.control.discon_records import (BRAKE_VALUES, CONTACTOR_VALUES, DT_RTOL, INDIVIDUAL_PITCH_DEMANDS,
                                          MEASUREMENT_RECORDS, MSG_CHARS, OUTNAME_SUFFIX,
                                          PER_BLADE_MEASUREMENTS, PITCH_COLLECTIVE, PITCH_INDIVIDUAL,
                                          PITCH_POSITION_ACTUATOR, SETTING_RECORDS, STATUS_FINAL_CALL,
                                          STATUS_FIRST_CALL, STATUS_TIME_STEP, YAW_FLAG_VALUES,
                                          YAW_RATE_CONTROL, _DYNAMIC_RECORDS, measurement_slice, nint,
                                          quantity)
from wtsim.control.interface import CMD, MEAS, MEASUREMENTS, N_BLADES, N_CMD, N_MEAS
from wtsim.errors import ControllerError
from wtsim.numerics.ffi import CLOCK_GETTIME_ADDRESS, address_of, function_address


# --------------------------------------------------------------------------------------
# errors

class DisconFailure(ControllerError):
    """The controller returned aviFAIL < 0; carries its own message."""

    def __init__(self, text: str, *, library: str, time_s: float, status: int, message: str) -> None:
        super().__init__(text)
        self.library = library
        self.time_s = time_s
        self.status = status
        self.message = message


class DisconProtocolError(ControllerError):
    """The controller wrote a value the host rejects (mirrors ServoDyn's checks)."""


# --------------------------------------------------------------------------------------
# the adapter

def check_controller_interval(dt_controller: float, dt_sim: float) -> int:
    """Number of simulation steps per controller call; raises :class:`ControllerError`
    unless ``dt_controller`` > 0 is an integer multiple of ``dt_sim`` > 0 (ServoDyn:
    "DLL_DT must be an integer multiple of DT", "DLL_DT must be larger than zero")."""
    if not (math.isfinite(dt_sim) and dt_sim > 0.0):
        raise ControllerError(f"simulation step must be > 0, got dt_sim = {dt_sim!r} s")
    if not (math.isfinite(dt_controller) and dt_controller > 0.0):
        raise ControllerError(f"controller interval must be > 0, got dt_controller = {dt_controller!r} s")
    n = round(dt_controller / dt_sim)
    if n < 1 or abs(n * dt_sim - dt_controller) > DT_RTOL * max(dt_controller, dt_sim):
        raise ControllerError(
            f"controller interval dt_controller = {dt_controller!r} s must be an integer multiple "
            f"of the simulation step dt_sim = {dt_sim!r} s")
    return int(n)


def _resolve_setting(key: int | str) -> swap.SwapRecord:
    try:
        rec = swap.by_number(key) if isinstance(key, (int, np.integer)) else swap.record(str(key))
    except KeyError as exc:
        raise ControllerError(f"extra_records: {exc.args[0]}") from None
    if rec.name not in SETTING_RECORDS:
        allowed = ", ".join(f"{swap.number(n)} {n}" for n in sorted(SETTING_RECORDS, key=swap.number))
        raise ControllerError(
            f"extra_records: record {rec.number} ({rec.name}) is not a setting the host may fix; "
            f"allowed: {allowed}")
    return rec


class DisconController:
    """A Bladed-style DISCON controller behind the simulator's measurement/command
    vectors (layouts :data:`wtsim.control.interface.MEAS` / ``CMD``).

    Parameters
    ----------
    library_path: the shared library (copied per instance, see :class:`DisconLibrary`).
    param_file: the controller's parameter file, sent as accINFILE (absolute path).
    dt_controller, dt_sim: controller call interval and simulation step, s; the
        first must be an integer multiple of the second.
    out_root: simulation root name (e.g. ``<run dir>/wtsim``); avcOUTNAME is
        ``out_root + outname_suffix``.  Its folder is created.
    outname_suffix: appended to ``out_root`` as OpenFAST does (it sends
        ``<root>.SrvD``).  ROSCO strips the last extension and writes
        ``<out_root>.RO.dbg``; given a name without extension it writes its debug
        table to a file named exactly like the root instead.
    n_blades: 1..3, sent in record 61; blade records beyond it are not sent.
    extra_records: settings by record number or name (see :data:`SETTING_RECORDS`),
        e.g. ``{6: 0.0, 7: 1.57, 9: 0.1745}``; all others 0 as ServoDyn's defaults.
    individual_pitch: send record 28 = 1 and read blade demands from records 42-44;
        otherwise 0 and the collective demand (record 45) goes to every blade (as
        ServoDyn's ``Retrieve_avrSWAP``).  Record 28 in ``extra_records`` also works.
    trace: keep ``trace``, a list of (time, status, aviFAIL) per call.
    max_messages: number of controller warnings (aviFAIL > 0) kept in ``messages``.

    Use :meth:`start` once, :meth:`step` at each controller sample, :meth:`finish`
    at the end (or :meth:`close`, which also makes the final call if needed).
    """

    def __init__(self, library_path: str | os.PathLike[str], param_file: str | os.PathLike[str],
                 dt_controller: float, dt_sim: float, out_root: str | os.PathLike[str],
                 n_blades: int = 3, extra_records: Mapping[int | str, float] | None = None, *,
                 individual_pitch: bool = False, outname_suffix: str = OUTNAME_SUFFIX,
                 trace: bool = False, max_messages: int = 100) -> None:
        self.dt_controller = float(dt_controller)
        self.dt_sim = float(dt_sim)
        self.steps_per_call = check_controller_interval(self.dt_controller, self.dt_sim)
        if int(n_blades) != n_blades or not 1 <= n_blades <= N_BLADES:
            raise ControllerError(f"n_blades must be 1..{N_BLADES}, got {n_blades!r}")
        self.n_blades = int(n_blades)
        self.param_file = Path(param_file).expanduser().absolute()
        if not self.param_file.is_file():
            raise ControllerError(f"DISCON parameter file not found: {self.param_file}")
        self.out_root = Path(out_root).expanduser().absolute()
        self.max_messages = int(max_messages)
        self.out_root.parent.mkdir(parents=True, exist_ok=True)

        settings: dict[str, float] = {}
        for key, value in (extra_records or {}).items():
            rec = _resolve_setting(key)
            v = float(value)
            if not math.isfinite(v):
                raise ControllerError(f"extra_records: record {rec.number} ({rec.name}) must be finite, got {value!r}")
            settings[rec.name] = v
        pitch_mode = PITCH_INDIVIDUAL if individual_pitch else PITCH_COLLECTIVE
        if "pitch_control_mode" in settings:
            given = settings["pitch_control_mode"]
            if given not in (PITCH_COLLECTIVE, PITCH_INDIVIDUAL):
                raise ControllerError(f"extra_records: record {swap.number('pitch_control_mode')} "
                                      f"(pitch_control_mode) must be 0 or 1, got {given!r}")
            if individual_pitch and given != PITCH_INDIVIDUAL:
                raise ControllerError("individual_pitch=True contradicts extra_records pitch_control_mode = 0")
            pitch_mode = int(given)
        settings["pitch_control_mode"] = float(pitch_mode)
        self.individual_pitch = pitch_mode == PITCH_INDIVIDUAL
        self.settings = dict(settings)

        # string arguments (NUL-terminated; sizes sent in records 49, 50, 51, 64)
        infile = os.fsencode(str(self.param_file))
        self.outname = str(self.out_root) + outname_suffix
        root = os.fsencode(self.outname)
        if b"\0" in infile or b"\0" in root:
            raise ControllerError("paths must not contain NUL characters")
        self._infile = ctypes.create_string_buffer(infile, len(infile) + 1)
        outname_size = max(len(root), swap.MAX_LOGGING_CHANNELS * 2 * (1 + swap.CHAN_LEN)) + 1
        self._root = root
        self._outname = ctypes.create_string_buffer(outname_size)
        self._msg = ctypes.create_string_buffer(MSG_CHARS + 1)

        # the swap array (float32, shared with the DLL)
        self.swap = np.zeros(swap.SWAP_SIZE, dtype=np.float32)
        self._fail = ctypes.c_int(0)

        # record indices, looked up by name once
        ix = swap.index
        self._i_status = ix("status")
        self._i_time = ix("current_time")
        self._i_cur_pitch_dem = ix("current_pitch_demand")
        self._i_contactor = ix("gen_contactor")
        self._i_brake = ix("shaft_brake")
        self._i_torque_dem = ix("gen_torque_demand")
        self._i_coll_pitch_dem = ix("collective_pitch_demand")
        self._i_yaw_rate_dem = ix("yaw_rate_demand")
        self._i_brake_torque = ix("brake_torque_demand")
        self._i_pitch_override = ix("pitch_override")
        self._i_torque_override = ix("torque_override")
        self._i_n_log = ix("n_log_channels")
        self._i_log_start = ix("log_start_record")
        self._i_yaw_flag = ix("yaw_control_flag")
        self._i_msg_size = ix("msg_max_chars")

        # commands: one gather swap[_ret_idx] -> out, in COMMANDS order (ServoDyn Retrieve_avrSWAP:
        # records 42.. per blade with individual pitch, else 45 broadcast to every blade)
        pitch_pos = range(CMD["pitch_demand_rad"].start, CMD["pitch_demand_rad"].stop)
        if self.individual_pitch:
            blade_recs = [ix(n) for n in INDIVIDUAL_PITCH_DEMANDS[: self.n_blades]]
            pitch_recs = blade_recs + [blade_recs[0]] * (N_BLADES - self.n_blades)
        else:
            pitch_recs = [self._i_coll_pitch_dem] * N_BLADES
        ret = [(CMD["gen_torque_demand_n_m"].start, self._i_torque_dem),
               *zip(pitch_pos, pitch_recs),
               (CMD["yaw_rate_demand_rad_s"].start, self._i_yaw_rate_dem),
               (CMD["gen_contactor"].start, self._i_contactor),
               (CMD["shaft_brake"].start, self._i_brake)]
        if [p for p, _ in ret] != list(range(N_CMD)):
            raise AssertionError("command gather must follow interface.COMMANDS order")
        self._ret_idx = np.array([i for _, i in ret], dtype=np.intp)
        self._pos_pitch1 = CMD["pitch_demand_rad"].start
        self._pos_contactor = CMD["gen_contactor"].start
        self._pos_brake = CMD["shaft_brake"].start
        # host-side checks: one gather of the checked records
        self._check_idx = np.array([self._i_pitch_override, self._i_torque_override, self._i_n_log,
                                    self._i_yaw_flag, self._i_contactor, self._i_brake], dtype=np.intp)

        dst: list[int] = []
        src: list[int] = []
        for sig in MEASUREMENTS:
            sl = MEAS[sig.name]
            key = quantity(sig.name)
            for k, rec_name in enumerate(MEASUREMENT_RECORDS[key]):
                if key in PER_BLADE_MEASUREMENTS and k >= self.n_blades:
                    continue
                dst.append(ix(rec_name))
                src.append(sl.start + k)
        self._meas_dst = np.array(dst, dtype=np.intp)
        self._meas_src = np.array(src, dtype=np.intp)
        self._meas_pitch1 = measurement_slice("blade_pitch_rad").start

        constants: dict[str, float] = {r.name: 0.0 for r in swap.RECORDS
                                       if r.direction == "in" and r.name not in _DYNAMIC_RECORDS}
        constants.update({
            "communication_interval": self.dt_controller,
            "pitch_actuator_type": float(PITCH_POSITION_ACTUATOR),
            "current_pitch_rate_demand": 0.0,
            "torque_table_start_record": 0.0,  # no torque-speed table
            "torque_table_points": 0.0,
            "yaw_control_mode": float(YAW_RATE_CONTROL),
            "msg_max_chars": float(MSG_CHARS + 1),
            "infile_chars": float(len(infile) + 1),
            "outname_chars": float(len(root) + 1),
            "n_blades": float(self.n_blades),
            "max_log_channels": float(swap.MAX_LOGGING_CHANNELS),
            "log_start_record": float(swap.TORQUE_TABLE_START),  # R + 2 * 0 table points
            "outname_max_chars": float(outname_size),
            "platform_motion_start_record": float(swap.PLATFORM_MOTION_START),
            "safety_system_number": 0.0,
            "controller_state": 0.0,
            "swap_size": float(swap.SWAP_SIZE),
            "ex_interface_version": swap.EX_INTERFACE_VERSION,
        })
        constants.update(settings)
        self._const_idx = np.array([ix(n) for n in constants], dtype=np.intp)
        self._const_val = np.array(list(constants.values()), dtype=np.float32)
        self.constants = constants
        # the same tables packed for the compiled time-step path (_swap_fill / _swap_retrieve)
        self._iv = np.concatenate([
            [len(self._const_idx), len(self._meas_dst), self._i_cur_pitch_dem, self._i_contactor,
             self._i_status, self._i_time], self._const_idx, self._meas_dst, self._meas_src, self._ret_idx,
            [self._pos_contactor, self._pos_brake, self._pos_pitch1, self._i_brake_torque],
            self._check_idx]).astype(np.int64)
        self._cv = self._const_val.astype(np.float64)
        # host state, in arrays the compiled call shares: hv (see _swap_fill), the last
        # measurements (repeated in the final call), call statistics [calls, ns]
        self._hv = np.zeros(6)
        self._hv[1] = 1.0                      # contactor: ServoDyn's GenState starts at 1
        self._hv[5] = swap.MAX_LOGGING_CHANNELS
        self._last_meas = np.zeros(N_MEAS)
        self._stats = np.zeros(2, dtype=np.int64)
        self._root_buf = np.frombuffer(root, dtype=np.uint8).copy()
        self._timespec = np.zeros(2, dtype=np.int64)

        self.messages: list[str] = []
        self.trace: list[tuple[float, int, int]] | None = [] if trace else None
        self.log_channels: list[tuple[str, str]] = []
        self._started = False
        self._finished = False
        self._closed = False

        self.library = DisconLibrary(library_path)
        self._args = np.zeros(N_ARGS, dtype=np.int64)
        a = self._args
        a[A_FN] = function_address(self.library.fn)
        a[A_SWAP] = address_of(self.swap)
        a[A_FAIL] = address_of(self._fail)
        a[A_INFILE] = address_of(self._infile)
        a[A_OUTNAME] = address_of(self._outname)
        a[A_MSG] = address_of(self._msg)
        a[A_ROOT] = address_of(self._root_buf)
        a[A_ROOT_LEN] = self._root_buf.size
        a[A_IV], a[A_N_IV] = address_of(self._iv), self._iv.size
        a[A_CV], a[A_N_CV] = address_of(self._cv), self._cv.size
        a[A_HV] = address_of(self._hv)
        a[A_STATS] = address_of(self._stats)
        a[A_LAST_MEAS] = address_of(self._last_meas)
        a[A_CLOCK] = CLOCK_GETTIME_ADDRESS
        a[A_TIMESPEC] = address_of(self._timespec)
        _compile_calls()

    # ---------------------------------------------------------------- public API
    @property
    def call_count(self) -> int:
        """Foreign DISCON calls made so far."""
        return int(self._stats[0])

    @property
    def call_time_ns(self) -> int:
        """Wall time spent inside the foreign DISCON calls so far, ns (CLOCK_MONOTONIC
        around each call)."""
        return int(self._stats[1])

    @property
    def call_time_s(self) -> float:
        """Wall time spent inside the foreign DISCON calls so far, s."""
        return self.call_time_ns * 1e-9

    @property
    def brake_torque_demand_n_m(self) -> float:
        """Shaft-brake torque demand of the last call (record 107, with brake status 16)."""
        return float(self._hv[4])

    @property
    def call_args(self) -> np.ndarray:
        """The int64 argument vector of :func:`discon_call` / :func:`discon_sample`
        (addresses of the function and of this instance's buffers); valid while the
        instance is open."""
        return self._args

    @property
    def started(self) -> bool:
        return self._started

    @property
    def finished(self) -> bool:
        return self._finished

    def start(self, t: float, meas: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """First call (status 0) at time ``t`` with measurements ``meas``; returns
        the commands (into ``out`` if given, else a new float64 vector)."""
        if self._closed:
            raise ControllerError(f"{self._name()}: controller is closed")
        if self._started:
            raise ControllerError(f"{self._name()}: already started (a DISCON instance takes one first call)")
        meas = self._check_meas(meas)
        self.swap[:] = 0.0
        self._hv[1] = 1.0                              # ServoDyn: GenState initialised to 1
        self._hv[0] = float(meas[self._meas_pitch1])   # ServoDyn: BlPitchCom = BlPitchInit
        self._started = True
        self._call(STATUS_FIRST_CALL, t, meas)
        self._read_log_channel_names()
        return self._retrieve(out)

    def step(self, t: float, meas: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """A time-step call (status 1); returns the commands as :meth:`start`.

        The call is :func:`discon_sample`, the same compiled path the plant's step
        uses; :meth:`sample_result` handles what it reports."""
        if not self._started:
            raise ControllerError(f"{self._name()}: step() before start()")
        if self._finished or self._closed:
            raise ControllerError(f"{self._name()}: step() after the final call")
        out = self._command_vector(out)
        self.sample_result(discon_sample(self._args, float(t), self._check_meas(meas), out), t)
        return out

    def sample_result(self, code: int, t: float) -> None:
        """Act on what a time-step call reported (:func:`discon_sample`): keep the
        trace, note a warning (aviFAIL > 0), raise :class:`DisconFailure` (aviFAIL < 0)
        or :class:`DisconProtocolError` naming the rejected record."""
        code = int(code)
        if code == CALL_CLOSED:
            raise ControllerError(f"{self._name()}: library is closed")
        fail = int(self._fail.value)
        if self.trace is not None:
            self.trace.append((float(t), STATUS_TIME_STEP, fail))
        if code == CALL_OK:
            return
        if code == CALL_REJECTED:
            self._rejected(t)
        self._failure(fail, STATUS_TIME_STEP, t)

    def finish(self, t: float | None = None, meas: np.ndarray | None = None) -> None:
        """Final call (status -1), made once if the controller was started; later
        calls do nothing.  Raises :class:`DisconFailure` if that call fails."""
        if not self._started or self._finished or self._closed:
            return
        self._finished = True
        t = float(self._hv[3]) if t is None else t
        self._call(STATUS_FINAL_CALL, t, self._last_meas.copy() if meas is None else self._check_meas(meas))

    def close(self) -> None:
        """Make the final call if still due (a failure there is kept in
        ``messages``, not raised), unload the library and delete its copy."""
        if self._closed:
            return
        try:
            self.finish()
        except ControllerError as exc:
            self._note(f"final call failed: {exc}")
        finally:
            self._closed = True
            self._args[A_FN] = 0                  # compiled callers now get CALL_CLOSED
            self.library.close()

    def log_values(self) -> np.ndarray:
        """The logging values the controller returned in the last call (record 65
        of them from the record named in record 63), as float64."""
        n = nint(self.swap.item(self._i_n_log))
        start = nint(self.swap.item(self._i_log_start)) - 1
        return self.swap[start:start + n].astype(np.float64)

    # ---------------------------------------------------------------- checkpoint
    def request_status(self, status: int) -> None:
        """Make the next time-step call (:func:`discon_sample`, from the compiled step or
        :meth:`step`) with ``status`` in place of 1: the Bladed interface's -8 (the controller
        saves its state) or -9 (it restores it), each also a time step in ROSCO."""
        if int(status) not in (-8, -9):
            raise ValueError(f"status must be -8 or -9, got {status!r}")
        self._args[A_NEXT_STATUS] = int(status)

    def host_state(self) -> dict:
        """What the host side holds between calls, for a checkpoint: the swap array (the
        records the controller wrote are read again by it), the host vector, the last
        measurements, the call statistics, the messages and the logging channel names."""
        return {"swap": self.swap.copy(), "hv": self._hv.copy(), "last_meas": self._last_meas.copy(),
                "stats": self._stats.copy(), "messages": list(self.messages),
                "log_channels": [list(c) for c in self.log_channels], "started": self._started}

    def restore_host_state(self, state: Mapping) -> None:
        """The host side as :meth:`host_state` gave it (a restarted run: the library itself
        restores its own state in the -9 call, :meth:`request_status`)."""
        if self._closed or self._finished:
            raise ControllerError(f"{self._name()}: restore on a finished controller")
        self.swap[:] = np.asarray(state["swap"], dtype=np.float32)
        self._hv[:] = np.asarray(state["hv"], dtype=np.float64)
        self._last_meas[:] = np.asarray(state["last_meas"], dtype=np.float64)
        self._stats[:] = np.asarray(state["stats"], dtype=np.int64)
        self.messages = [str(m) for m in state["messages"]]
        self.log_channels = [(str(a), str(b)) for a, b in state["log_channels"]]
        self._started = bool(state["started"])

    def __enter__(self) -> DisconController:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return (f"DisconController({str(self.library.path)!r}, param_file={str(self.param_file)!r}, "
                f"dt_controller={self.dt_controller}, calls={self.call_count})")

    # ---------------------------------------------------------------- internals
    def _name(self) -> str:
        return f"DISCON {self.library.path}"

    def _check_meas(self, meas: np.ndarray) -> np.ndarray:
        m = np.asarray(meas, dtype=np.float64)
        if m.shape != (N_MEAS,):
            raise ValueError(f"measurement vector must have shape ({N_MEAS},), got {m.shape}")
        return m

    def _call(self, status: int, t: float, meas: np.ndarray) -> int:
        """The first and the final call (the time-step calls are :meth:`step` and the
        compiled step): both through :func:`discon_call`, then aviFAIL and avcMSG handled
        as for every call."""
        if self.library.fn is None or self._args[A_FN] == 0:
            raise ControllerError(f"{self._name()}: library is closed")
        fail = int(discon_call(self._args, float(status), float(t), meas))
        if self.trace is not None:
            self.trace.append((float(t), int(status), fail))
        if fail != 0:
            self._failure(fail, status, t)
        return fail

    def _failure(self, fail: int, status: int, t: float) -> None:
        text = self._message()
        if fail < 0:
            what = text or "(no message)"
            raise DisconFailure(
                f"{self._name()} reported a failure at t = {t:.6g} s (status {status}): {what}",
                library=str(self.library.path), time_s=float(t), status=int(status), message=text)
        self._note(f"t = {t:.6g} s: {text}")

    def _message(self) -> str:
        size = min(nint(self.swap.item(self._i_msg_size)), len(self._msg))
        raw = self._msg.raw[:max(size, 0)]
        return raw.split(b"\0", 1)[0].decode("utf-8", errors="replace").strip()

    def _note(self, text: str) -> None:
        self.messages.append(text)
        if len(self.messages) > self.max_messages:
            del self.messages[: len(self.messages) - self.max_messages]

    def _host_checks(self, t: float) -> None:
        """ServoDyn's Retrieve_avrSWAP / CheckDLLReturnValues rejections."""
        pitch_ovr, torque_ovr, n_log, yaw_flag, contactor, brake = self.swap.take(self._check_idx).tolist()
        if (nint(pitch_ovr) == 0 and nint(torque_ovr) == 0 and nint(n_log) <= swap.MAX_LOGGING_CHANNELS
                and yaw_flag in YAW_FLAG_VALUES and nint(contactor) in CONTACTOR_VALUES
                and nint(brake) in BRAKE_VALUES):
            return
        s = self.swap

        def bad(name: str, problem: str) -> DisconProtocolError:
            return DisconProtocolError(
                f"{self._name()} at t = {t:.6g} s: {problem}: avrSWAP({swap.number(name)}) ({name}) = "
                f"{float(s[swap.index(name)]):g}")

        if nint(pitch_ovr) != 0:
            raise bad("pitch_override", "built-in pitch override unsupported (must be 0)")
        if nint(torque_ovr) != 0:
            raise bad("torque_override", "built-in torque override unsupported (must be 0)")
        if nint(n_log) > swap.MAX_LOGGING_CHANNELS:
            raise bad("n_log_channels", f"more logging values than the {swap.MAX_LOGGING_CHANNELS} allowed")
        if yaw_flag not in YAW_FLAG_VALUES:
            raise bad("yaw_control_flag", "invalid yaw control flag (must be 0 or 4)")
        if nint(contactor) not in CONTACTOR_VALUES:
            raise bad("gen_contactor", "only off (0) and main (1) generator contactor supported")
        raise bad("shaft_brake", "shaft brake status must be 0, 1 or 16")

    def _retrieve(self, out: np.ndarray | None) -> np.ndarray:
        """DLL -> host commands, as ServoDyn's Retrieve_avrSWAP / CheckDLLReturnValues
        (compiled: :func:`_swap_retrieve`); a rejected record is named by :meth:`_host_checks`."""
        out = self._command_vector(out)
        if _swap_retrieve(self.swap, self._iv, out, self._hv, N_CMD):
            self._rejected(float(self._hv[3]))
        return out

    @staticmethod
    def _command_vector(out: np.ndarray | None) -> np.ndarray:
        if out is None:
            return np.empty(N_CMD, dtype=np.float64)
        if out.shape != (N_CMD,) or out.dtype != np.float64:
            raise ValueError(f"command vector must be float64 of shape ({N_CMD},)")
        return out

    def _rejected(self, t: float) -> NoReturn:
        """The compiled read-back rejected a record: name it (ServoDyn's checks)."""
        self._host_checks(t)                             # raises, naming the record
        raise AssertionError("compiled and Python host-side checks disagree")

    def _read_log_channel_names(self) -> None:
        n = nint(self.swap.item(self._i_n_log))
        self.log_channels = []
        if n <= 0:
            return
        text = self._outname.raw.split(b"\0", 1)[0].decode("utf-8", errors="replace")
        items = [it for it in text.split(";") if it.strip()]
        for k in range(n):
            if k < len(items) and ":" in items[k]:
                name, unit = items[k].split(":", 1)
                self.log_channels.append((name.strip(), unit.strip()))
            else:
                self.log_channels.append((f"LogChan{k + 1}", "Unknown"))
