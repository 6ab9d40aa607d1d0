"""The compiled host side of a DISCON call: the swap array filled, the foreign function
called and timed, the commands read back and checked (Bladed DLL interface
``void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE, char *avcOUTNAME,
char *avcMSG)``).

:func:`discon_call` is every foreign call (records filled for the status, aviFAIL and
avcMSG reset, avcOUTNAME restored, the call timed on CLOCK_MONOTONIC);
:func:`discon_sample` is a time-step call with the read-back and the host-side checks,
returning a ``CALL_*`` code.  Both take the int64 vector of addresses of the function and
of one :class:`wtsim.control.discon.DisconController`'s buffers (``A_*`` below), so that
the plant's compiled step (:class:`wtsim.control.external.DisconBlock`) calls the
controller without Python.

References: OpenFAST ServoDyn (``modules/servodyn/src/BladedInterface.f90``: ``CallBladedLegacyDLL``,
``Fill_avrSWAP``, ``Retrieve_avrSWAP``, ``CheckDLLReturnValues``, ``BladedInterface_End``),
see also ``/work/shared/reference/bladed_discon_interface.md``.
"""
from __future__ import annotations

import math

from numba import carray, njit

from wtsim.control import swap
from wtsim.control.discon_records import BRAKE_TORQUE_FROM_RECORD
from wtsim.numerics.ffi import call_void_p5, f32_ptr, f64_ptr, i32_ptr, i64_ptr, monotonic_ns, u8_ptr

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
# the status of the next time-step call when not 0, then reset to 0: -8 (save the controller's
# state) or -9 (restore it) in place of 1, the checkpoint and the restart (wtsim.io.checkpoint)
A_NEXT_STATUS = 17
N_ARGS = 18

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
    """A time-step call (status 1, or the one asked for in ``a[A_NEXT_STATUS]``: -8 save,
    -9 restore) with the commands read back into ``out``; returns
    CALL_OK, CALL_WARNED, CALL_FAILED, CALL_REJECTED or CALL_CLOSED (``out`` is
    untouched unless OK or WARNED).  The one path of every time-step call: the plant's
    compiled step (:class:`wtsim.control.external.DisconBlock`) and
    :meth:`DisconController.step`."""
    if a[A_FN] == 0:
        return CALL_CLOSED
    status = 1.0
    if a[A_NEXT_STATUS] != 0:
        status = float(a[A_NEXT_STATUS])
        a[A_NEXT_STATUS] = 0
    fail = discon_call(a, status, t, meas)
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
