"""External Bladed-style DISCON controllers (e.g. ROSCO) called through ctypes.

Implements the host side of the legacy Bladed DLL interface
``void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE,
char *avcOUTNAME, char *avcMSG)`` the way OpenFAST's ServoDyn does it
(``modules/servodyn/src/BladedInterface.f90``: ``CallBladedLegacyDLL``,
``Fill_avrSWAP``, ``Retrieve_avrSWAP``, ``CheckDLLReturnValues``,
``BladedInterface_End``), see also ``/work/shared/reference/bladed_discon_interface.md``.

Layers
------
* :class:`DisconLibrary`: the raw ctypes layer.  Each instance loads its *own copy*
  of the shared library (ROSCO keeps its state in module variables of the loaded
  library and refuses a second first call), after preloading any vendored runtime
  libraries of a wheel (``<pkg>.libs``, e.g. ROSCO's libgfortran) with RTLD_GLOBAL.
* :class:`DisconController`: the adapter between the simulator's measurement and
  command vectors (:mod:`wtsim.control.interface`) and the swap array
  (:mod:`wtsim.control.swap`, looked up by name: no record numbers in this module).
  Every foreign call goes through one compiled call, :func:`discon_call` (records
  filled for the status, aviFAIL/avcMSG reset, the call timed on CLOCK_MONOTONIC into
  ``call_count`` / ``call_time_s``, so the simulator reports the controller's own cost
  apart from the plant's); the time-step call :func:`discon_sample` adds the read-back
  and the host-side checks and returns a code that one Python handler,
  :meth:`DisconController.sample_result`, turns into a note or a typed error
  (:class:`DisconFailure`, :class:`DisconProtocolError`).  The plant's step calls
  :func:`discon_sample` from compiled code through the addresses in
  :attr:`DisconController.call_args` (:class:`wtsim.control.external.DisconBlock`).
* Helpers: :func:`rosco_paths`, :func:`prepare_rosco_param_file`,
  :func:`redirect_fd_stdout` (ROSCO prints through Fortran unit 6 = fd 1).
"""
from __future__ import annotations

import contextlib
import ctypes
import importlib.util
import io
import math
import os
import shutil
import sys
import tempfile
import weakref
from collections.abc import Callable, Iterator, Mapping
from typing import NoReturn
from pathlib import Path

import numpy as np
from numba import carray, njit

from wtsim.control import swap
from wtsim.control.interface import CMD, COMMANDS, MEAS, MEASUREMENTS, N_BLADES, N_CMD, N_MEAS
from wtsim.errors import ControllerError
from wtsim.numerics.ffi import (CLOCK_GETTIME_ADDRESS, address_of, call_void_p5, f32_ptr, f64_ptr,
                                function_address, i32_ptr, i64_ptr, monotonic_ns, u8_ptr)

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


# ---- compiled host side of a call (the Python path cost ~25 us a call; from the compiled
# plant step a controller sample now costs no Python at all)
# packed int vector iv: [n_const, n_meas, i_cur_pitch, i_contactor, i_status, i_time,
#                        const_idx..., meas_dst..., meas_src..., ret_idx (N_CMD)...,
#                        pos_contactor, pos_brake, pos_pitch1, i_brake_torque, check_idx (6)...]
# host vector hv: [last_pitch_demand_1, contactor, status, time, brake_torque_demand, max_log]
# call arguments (int64, DisconController._args): addresses of the function and of every
# buffer, see A_* below; stats: [calls, ns inside the foreign function]
A_FN, A_SWAP, A_FAIL, A_INFILE, A_OUTNAME, A_MSG, A_ROOT, A_ROOT_LEN = range(8)
A_IV, A_N_IV, A_CV, A_N_CV, A_HV, A_STATS, A_LAST_MEAS, A_CLOCK, A_TIMESPEC = range(8, 17)
N_ARGS = 17

CALL_OK = 0
CALL_WARNED = 1        # aviFAIL > 0: a message, the run goes on
CALL_FAILED = 2        # aviFAIL < 0: the controller failed
CALL_REJECTED = 3      # a host-side check (ServoDyn CheckDLLReturnValues) rejected a record
CALL_CLOSED = 4        # the library was unloaded
_SWAP_SIZE = swap.SWAP_SIZE
@njit(cache=True)
def _nint(x):
    return math.copysign(math.floor(abs(x) + 0.5), x)


@njit(cache=True)
def _swap_fill(s, iv, cv, meas, hv):
    """Host -> DLL records (ServoDyn Fill_avrSWAP) plus status and time."""
    nc, nm = iv[0], iv[1]
    o = 6
    for j in range(nc):
        s[iv[o + j]] = cv[j]
    o += nc
    for j in range(nm):
        s[iv[o + j]] = meas[iv[o + nm + j]]
    s[iv[2]] = hv[0]
    s[iv[3]] = hv[1]
    s[iv[4]] = hv[2]
    s[iv[5]] = hv[3]


@njit(cache=True)
def _swap_retrieve(s, iv, out, hv, n_cmd):
    """DLL -> host commands (ServoDyn Retrieve_avrSWAP); returns 0, or 1 when a host-side
    check fails (the Python path then names it)."""
    nc, nm = iv[0], iv[1]
    o = 6 + nc + 2 * nm
    c = o + n_cmd
    chk = c + 4
    po, to, nl, yf, ct, br = (s[iv[chk]], s[iv[chk + 1]], s[iv[chk + 2]], s[iv[chk + 3]],
                              s[iv[chk + 4]], s[iv[chk + 5]])
    if not (_nint(po) == 0.0 and _nint(to) == 0.0 and _nint(nl) <= hv[5] and (yf == 0.0 or yf == 4.0)
            and (_nint(ct) == 0.0 or _nint(ct) == 1.0)
            and (_nint(br) == 0.0 or _nint(br) == 1.0 or _nint(br) == 16.0)):
        return 1
    for j in range(n_cmd):
        out[j] = s[iv[o + j]]
    contactor = _nint(out[iv[c]])
    brake = _nint(out[iv[c + 1]])
    out[iv[c]] = contactor
    out[iv[c + 1]] = brake
    hv[1] = contactor
    hv[0] = out[iv[c + 2]]
    hv[4] = s[iv[c + 3]] if brake == BRAKE_TORQUE_FROM_RECORD else 0.0
    return 0


@njit(cache=True)
def discon_call(a, status, t, meas):
    """The foreign call with the records filled for ``status`` at time ``t`` (ServoDyn
    Fill_avrSWAP + CallBladedLegacyDLL): resets aviFAIL and avcMSG, restores avcOUTNAME
    to the root name, times the call into the stats; returns aviFAIL."""
    s = carray(f32_ptr(a[A_SWAP]), _SWAP_SIZE)
    iv = carray(i64_ptr(a[A_IV]), a[A_N_IV])
    cv = carray(f64_ptr(a[A_CV]), a[A_N_CV])
    hv = carray(f64_ptr(a[A_HV]), 6)
    hv[2] = status
    hv[3] = t
    _swap_fill(s, iv, cv, meas, hv)
    lm = carray(f64_ptr(a[A_LAST_MEAS]), meas.shape[0])
    lm[:] = meas
    fail = carray(i32_ptr(a[A_FAIL]), 1)
    fail[0] = 0
    msg = carray(u8_ptr(a[A_MSG]), 1)
    msg[0] = 0
    n = a[A_ROOT_LEN]
    out = carray(u8_ptr(a[A_OUTNAME]), n + 1)
    root = carray(u8_ptr(a[A_ROOT]), n)
    out[:n] = root
    out[n] = 0
    st = carray(i64_ptr(a[A_STATS]), 2)
    t0 = monotonic_ns(a[A_CLOCK], a[A_TIMESPEC])
    call_void_p5(a[A_FN], a[A_SWAP], a[A_FAIL], a[A_INFILE], a[A_OUTNAME], a[A_MSG])
    st[1] += monotonic_ns(a[A_CLOCK], a[A_TIMESPEC]) - t0
    st[0] += 1
    return fail[0]


@njit(cache=True)
def discon_sample(a, t, meas, out):
    """A time-step call (status 1) with the commands read back into ``out``; returns
    CALL_OK, CALL_WARNED, CALL_FAILED, CALL_REJECTED or CALL_CLOSED (``out`` is
    untouched unless OK or WARNED).  The one path of every time-step call: the plant's
    compiled step (:class:`wtsim.control.external.DisconBlock`) and
    :meth:`DisconController.step`."""
    if a[A_FN] == 0:
        return CALL_CLOSED
    fail = discon_call(a, 1.0, t, meas)
    if fail < 0:
        return CALL_FAILED
    s = carray(f32_ptr(a[A_SWAP]), _SWAP_SIZE)
    iv = carray(i64_ptr(a[A_IV]), a[A_N_IV])
    hv = carray(f64_ptr(a[A_HV]), 6)
    if _swap_retrieve(s, iv, out, hv, out.shape[0]):
        return CALL_REJECTED
    return CALL_WARNED if fail > 0 else CALL_OK


_COMPILED = False


def _compile_calls() -> None:
    """Compile (or load from the cache) both call paths now, not at the first call: a
    controller behind a network bridge must answer its first samples in time."""
    global _COMPILED
    if _COMPILED:
        return
    from numba import types
    arr_i, arr_f = types.Array(types.int64, 1, "C"), types.Array(types.float64, 1, "C")
    discon_call.compile((arr_i, types.float64, types.float64, arr_f))
    discon_sample.compile((arr_i, types.float64, arr_f, arr_f))
    _COMPILED = True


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


# --------------------------------------------------------------------------------------
# errors

class DisconLoadError(ControllerError):
    """The library file is missing, cannot be loaded, or has no ``DISCON`` symbol."""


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
# loading

_PRELOADED: dict[Path, list[ctypes.CDLL]] = {}
_FOREIGN_FLUSHERS: list[Callable[[], None]] = []
_SHLIB_SUFFIXES = (".so", ".dylib", ".dll")


def _is_shared_lib(p: Path) -> bool:
    return p.is_file() and any(suf in p.name for suf in _SHLIB_SUFFIXES)


def vendored_lib_dirs(library: Path, depth: int = 4) -> list[Path]:
    """Wheel-vendored runtime folders for ``library``: ``<parent>/<name>.libs`` for
    each of the library's first ``depth`` ancestor folders (auditwheel puts the
    runtime of package ``pkg`` in ``site-packages/pkg.libs``; for
    ``site-packages/rosco/lib/libdiscon.so`` that is ``site-packages/rosco.libs``)."""
    out: list[Path] = []
    for anc in list(library.parents)[:depth]:
        if anc.parent == anc:
            break
        cand = anc.parent / f"{anc.name}.libs"
        if cand.is_dir():
            out.append(cand)
    return out


def _preload_order(paths: list[Path]) -> list[Path]:
    def rank(p: Path) -> int:
        n = p.name
        if "quadmath" in n:
            return 0
        if "gfortran" in n:
            return 2
        return 1
    return sorted(paths, key=lambda p: (rank(p), p.name))


def preload_vendored_libs(library: Path) -> list[Path]:
    """Load every shared library in the vendored folders of ``library`` with
    RTLD_GLOBAL (once per process), so a *copy* of ``library`` placed elsewhere
    resolves its dependencies although its relative RPATH no longer points there.
    Order: libquadmath, others, libgfortran; then retried until all load (their
    own dependencies among each other decide).  Returns the folders used."""
    dirs = vendored_lib_dirs(library)
    real = library.resolve()
    if real != library:  # a symlinked install: the RPATH ($ORIGIN) is relative to the real file
        dirs += [d for d in vendored_lib_dirs(real) if d not in dirs]
    for d in dirs:
        if d in _PRELOADED:
            continue
        pending = _preload_order([p for p in d.iterdir() if _is_shared_lib(p)])
        loaded: list[ctypes.CDLL] = []
        errors: dict[Path, str] = {}
        while pending:
            progress = False
            for p in list(pending):
                try:
                    loaded.append(ctypes.CDLL(str(p), mode=ctypes.RTLD_GLOBAL))
                except OSError as exc:
                    errors[p] = str(exc)
                else:
                    pending.remove(p)
                    errors.pop(p, None)
                    progress = True
            if not progress:
                detail = "; ".join(f"{p.name}: {errors[p]}" for p in pending)
                raise DisconLoadError(f"cannot preload the vendored runtime of {library} from {d}: {detail}")
        _PRELOADED[d] = loaded
    return dirs


def _dlclose(handle: int) -> None:
    try:
        import _ctypes
        closer = getattr(_ctypes, "dlclose", None) or getattr(_ctypes, "FreeLibrary", None)
    except ImportError:  # pragma: no cover
        return
    if closer is not None:
        closer(handle)


class DisconLibrary:
    """One private copy of a DISCON shared library, loaded with ctypes.

    The file at ``path`` is copied into a fresh temporary folder
    (:func:`tempfile.mkdtemp`) and that copy is loaded, so every instance has its own
    static state.  :meth:`close` unloads it and deletes the copy (also done at
    interpreter exit if forgotten).  ``fn`` is the ``DISCON`` entry point with
    argtypes ``(float*, int*, char*, char*, char*)`` and no result."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path).expanduser().absolute()
        if not self.path.is_file():
            raise DisconLoadError(f"DISCON library not found: {self.path}")
        preload_vendored_libs(self.path)
        tmpdir = tempfile.mkdtemp(prefix="wtsim-discon-")
        self._cleanup = weakref.finalize(self, shutil.rmtree, tmpdir, True)
        self.tmpdir = Path(tmpdir)
        self.loaded_path = self.tmpdir / self.path.name
        self._dll: ctypes.CDLL | None = None
        self.fn = None
        self._gf_flush: list[Callable[[None], None]] = []
        try:
            shutil.copy2(self.path, self.loaded_path)
            self._dll = ctypes.CDLL(str(self.loaded_path), mode=getattr(ctypes, "RTLD_LOCAL", 0))
        except OSError as exc:
            self._cleanup()
            raise DisconLoadError(f"cannot load DISCON library {self.path}: {exc}") from exc
        try:
            fn = self._dll["DISCON"]
        except AttributeError:
            self.close()
            raise DisconLoadError(
                f"DISCON library {self.path} has no symbol 'DISCON' "
                f"(a Bladed-style controller must export void DISCON(float*, int*, char*, char*, char*))"
            ) from None
        fn.argtypes = [ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_int),
                       ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p]
        fn.restype = None
        self.fn = fn
        # gfortran buffers unit 6 when fd 1 is not a terminal: find its flush so
        # redirect_fd_stdout can empty the buffer before restoring fd 1
        self._gf_flush = self._fortran_flushers()
        if self._gf_flush:
            _FOREIGN_FLUSHERS.append(self.flush_stdout)

    def _fortran_flushers(self) -> list[Callable[[None], None]]:
        """``_gfortran_flush_i4`` of every libgfortran this library may write through.
        Its references bind to the global scope first (e.g. a vendored runtime
        preloaded RTLD_GLOBAL) and to its own dependency tree otherwise; when
        another wheel loaded a libgfortran of the same soname first, the two are
        different copies, so both are flushed."""
        assert self._dll is not None
        try:
            own = self._dll["_gfortran_flush_i4"]
        except AttributeError:
            return []  # not a gfortran library
        candidates = [own]
        with contextlib.suppress(OSError, AttributeError):
            candidates.insert(0, ctypes.CDLL(None)["_gfortran_flush_i4"])  # global scope
        found: list[Callable[[None], None]] = []
        seen: set[int | None] = set()
        for fn in candidates:
            addr = ctypes.cast(fn, ctypes.c_void_p).value
            if addr in seen:
                continue
            seen.add(addr)
            fn.argtypes = [ctypes.c_void_p]
            fn.restype = None
            found.append(fn)
        return found

    @property
    def loaded(self) -> bool:
        return self._dll is not None

    def symbol(self, name: str) -> ctypes._CFuncPtr:  # type: ignore[name-defined]
        """Another exported function of this copy (e.g. a test hook)."""
        if self._dll is None:
            raise ControllerError(f"DISCON library {self.path} is closed")
        try:
            return self._dll[name]
        except AttributeError:
            raise ControllerError(f"DISCON library {self.path} has no symbol {name!r}") from None

    def flush_stdout(self) -> None:
        """Flush the library's Fortran runtime units (no-op for a C library)."""
        if self._dll is not None:
            for flush in self._gf_flush:
                flush(None)

    def close(self) -> None:
        """Unload the copy and delete it; idempotent."""
        if self.flush_stdout in _FOREIGN_FLUSHERS:
            self.flush_stdout()
            _FOREIGN_FLUSHERS.remove(self.flush_stdout)
        if self._dll is not None:
            handle = self._dll._handle
            self._dll = None
            self.fn = None  # type: ignore[assignment]
            self._gf_flush = []
            _dlclose(handle)
        self._cleanup()

    def __repr__(self) -> str:
        return f"DisconLibrary({str(self.path)!r}, copy={str(self.loaded_path)!r}, loaded={self.loaded})"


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


# --------------------------------------------------------------------------------------
# ROSCO helpers

ROSCO_PATH_KEYS = ("PerfFileName", "OL_Filename", "DLL_FileName", "DLL_InFile")
"""DISCON.IN entries holding file paths (ROSCO 2.10: relative to the DISCON.IN)."""

_UNUSED_PATH_VALUES = frozenset({"", "unused", "none"})


def rosco_paths() -> tuple[Path, Path]:
    """(ROSCO's packaged DISCON library, its NREL-5MW ``DISCON.IN``) of the
    installed ``rosco`` distribution, located without importing it."""
    spec = importlib.util.find_spec("rosco")
    if spec is None or not spec.submodule_search_locations:
        raise ControllerError("ROSCO is not installed (pip install --no-deps rosco==2.10.6); "
                              "it provides the DISCON library and the NREL-5MW DISCON.IN")
    pkg = Path(next(iter(spec.submodule_search_locations)))
    libs = sorted(p for p in (pkg / "lib").glob("libdiscon*") if _is_shared_lib(p))
    if not libs:
        raise ControllerError(f"ROSCO is installed at {pkg} but has no DISCON library in {pkg / 'lib'}")
    deck = pkg.parent / "Examples" / "Test_Cases" / "NREL-5MW" / "DISCON.IN"
    if not deck.is_file():
        raise ControllerError(f"ROSCO is installed at {pkg} but its NREL-5MW parameter file is missing: {deck}")
    return libs[0], deck


def prepare_rosco_param_file(src_discon_in: str | os.PathLike[str], run_dir: str | os.PathLike[str]) -> Path:
    """Copy a ROSCO ``DISCON.IN`` into ``run_dir`` with every relative file path
    (:data:`ROSCO_PATH_KEYS`, e.g. the Cp/Ct/Cq ``PerfFileName``) made absolute,
    resolved against the source file's folder.  Returns the new file's path."""
    src = Path(src_discon_in).expanduser().absolute()
    if not src.is_file():
        raise ControllerError(f"ROSCO parameter file not found: {src}")
    run = Path(run_dir).expanduser().absolute()
    run.mkdir(parents=True, exist_ok=True)
    dst = run / src.name
    if dst.resolve() == src.resolve():
        raise ControllerError(f"run_dir {run} is the parameter file's own folder")
    lines = src.read_text(encoding="utf-8", errors="replace").splitlines(keepends=True)
    found: set[str] = set()
    out: list[str] = []
    for line in lines:
        value_part, bang, comment = line.partition("!")
        words = comment.split()
        key = words[0] if bang and words else ""
        if key not in ROSCO_PATH_KEYS:
            out.append(line)
            continue
        found.add(key)
        value = value_part.strip().strip('"').strip("'")
        if value.lower() in _UNUSED_PATH_VALUES or Path(value).is_absolute():
            out.append(line)
            continue
        target = (src.parent / value).resolve()
        if key == "PerfFileName" and not target.is_file():
            raise ControllerError(f"{src}: PerfFileName: file not found: {target}")
        if '"' in str(target):
            raise ControllerError(f"{src}: {key}: path contains a double quote: {target}")
        eol = line[len(line.rstrip("\r\n")):]
        out.append(f'"{target}"    !{comment.rstrip(chr(13) + chr(10))}{eol}')
    if "PerfFileName" not in found:
        raise ControllerError(f"{src}: no PerfFileName entry; is this a ROSCO DISCON.IN?")
    dst.write_text("".join(out), encoding="utf-8")
    return dst


# --------------------------------------------------------------------------------------
# stdout of foreign code

def _flush_stdout_everywhere() -> None:
    for stream in (sys.stdout, sys.__stdout__):
        if stream is not None:
            with contextlib.suppress(Exception):
                stream.flush()
    for flush in list(_FOREIGN_FLUSHERS):
        with contextlib.suppress(Exception):
            flush()
    with contextlib.suppress(Exception):
        ctypes.CDLL(None).fflush(None)


@contextlib.contextmanager
def redirect_fd_stdout(path: str | os.PathLike[str], keep_python_stdout: bool = True) -> Iterator[Path]:
    """Send everything written to file descriptor 1 (C ``printf``, Fortran
    ``WRITE(*,*)``) to ``path`` (appended) for the duration of the block; fd 1 is
    restored on exit, also after an exception.  Python-level and foreign buffers
    are flushed before and after.  With ``keep_python_stdout`` and ``sys.stdout``
    writing to fd 1, Python's own prints (the simulator's progress display) keep
    going to the original stdout."""
    target = Path(path).expanduser().absolute()
    target.parent.mkdir(parents=True, exist_ok=True)
    _flush_stdout_everywhere()
    saved = os.dup(1)
    old_stdout = sys.stdout
    replaced = False
    try:
        with open(target, "ab") as log:
            os.dup2(log.fileno(), 1)
            try:
                try:
                    python_on_fd1 = keep_python_stdout and old_stdout is not None and old_stdout.fileno() == 1
                except (AttributeError, OSError, ValueError):
                    python_on_fd1 = False
                if python_on_fd1:
                    sys.stdout = io.TextIOWrapper(io.FileIO(saved, "w", closefd=False),
                                                  encoding=getattr(old_stdout, "encoding", None) or "utf-8",
                                                  errors=getattr(old_stdout, "errors", None) or "strict",
                                                  line_buffering=True)
                    replaced = True
                yield target
            finally:
                if replaced:
                    with contextlib.suppress(Exception):
                        sys.stdout.flush()
                    sys.stdout = old_stdout
                _flush_stdout_everywhere()
                os.dup2(saved, 1)
    finally:
        os.close(saved)
