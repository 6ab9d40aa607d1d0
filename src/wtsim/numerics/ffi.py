"""Foreign calls from compiled code: C functions and buffers known by address.

A DISCON controller (and the monotonic clock that times it) is called from inside the
compiled step, so that a controller sample costs no Python.  numba can call a
``ctypes`` function object, but it bakes the address into the machine code, which
breaks the on-disk cache (the library lands at another address in the next process).
These intrinsics take the addresses as ordinary int64 values at run time instead:

* :func:`call_void_p5` -- ``void f(void*, void*, void*, void*, void*)``, the Bladed
  DISCON signature ``DISCON(float *avrSWAP, int *aviFAIL, char *accINFILE,
  char *avcOUTNAME, char *avcMSG)`` (every argument a pointer);
* :func:`call_int_int_p` -- ``int f(int, void*)``, i.e. ``clock_gettime``;
* :func:`f32_ptr`, :func:`i32_ptr`, :func:`i64_ptr`, :func:`u8_ptr`, :func:`f64_ptr`
  -- a typed pointer from an address, for ``numba.carray(ptr, n)`` views of buffers
  that Python owns (the swap array, the string buffers).

Addresses come from :func:`address_of` (a NumPy array or a ctypes object) and
:func:`function_address`.  The caller keeps every buffer alive while compiled code
may use it.
"""
from __future__ import annotations

import ctypes
import ctypes.util

import numpy as np
from llvmlite import ir
from numba import carray, njit, types
from numba.core.errors import TypingError
from numba.extending import intrinsic

_I8P = ir.IntType(8).as_pointer()


def _is_int(t) -> bool:
    return isinstance(t, types.Integer)


@intrinsic
def call_void_p5(typingctx, fn, a0, a1, a2, a3, a4):
    """Call ``void fn(void*, void*, void*, void*, void*)``; every argument an int64 address."""
    if not all(_is_int(t) for t in (fn, a0, a1, a2, a3, a4)):
        raise TypingError("call_void_p5 takes integer addresses")
    sig = types.void(types.int64, types.int64, types.int64, types.int64, types.int64, types.int64)

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.VoidType(), [_I8P] * 5)
        f = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(f, [builder.inttoptr(a, _I8P) for a in args[1:]])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def call_int_int_p(typingctx, fn, a0, a1):
    """Call ``int fn(int, void*)`` at address ``fn``; returns the int."""
    if not all(_is_int(t) for t in (fn, a0, a1)):
        raise TypingError("call_int_int_p takes integers")
    sig = types.int32(types.int64, types.int64, types.int64)

    def codegen(context, builder, signature, args):
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(i32, [i32, _I8P])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(f, [builder.trunc(args[1], i32), builder.inttoptr(args[2], _I8P)])

    return sig, codegen


def _pointer_intrinsic(nbtype, name):
    @intrinsic
    def ptr(typingctx, addr):
        if not _is_int(addr):
            raise TypingError(f"{name} takes an integer address")
        sig = types.CPointer(nbtype)(types.int64)

        def codegen(context, builder, signature, args):
            llty = context.get_value_type(nbtype).as_pointer()
            return builder.inttoptr(args[0], llty)

        return sig, codegen

    ptr.__name__ = name
    ptr.__doc__ = f"A ``{nbtype}*`` from an int64 address (for ``numba.carray``)."
    return ptr


f32_ptr = _pointer_intrinsic(types.float32, "f32_ptr")
f64_ptr = _pointer_intrinsic(types.float64, "f64_ptr")
i32_ptr = _pointer_intrinsic(types.int32, "i32_ptr")
i64_ptr = _pointer_intrinsic(types.int64, "i64_ptr")
u8_ptr = _pointer_intrinsic(types.uint8, "u8_ptr")


def address_of(obj) -> int:
    """Address of a NumPy array's data or of a ctypes object."""
    if isinstance(obj, np.ndarray):
        if not obj.flags.c_contiguous:
            raise ValueError("address_of: the array must be C-contiguous")
        return int(obj.ctypes.data)
    return int(ctypes.addressof(obj))


def function_address(fn) -> int:
    """Address of a ctypes foreign function."""
    return int(ctypes.cast(fn, ctypes.c_void_p).value)


# ---- monotonic clock (CLOCK_MONOTONIC) callable from compiled code
CLOCK_MONOTONIC = 1
_libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
CLOCK_GETTIME_ADDRESS = function_address(_libc.clock_gettime)


@njit(cache=True)
def monotonic_ns(clock_fn, timespec_addr):
    """CLOCK_MONOTONIC in ns via ``clock_gettime`` at ``clock_fn``, using the 2 x int64
    buffer at ``timespec_addr`` (struct timespec on 64-bit Linux)."""
    call_int_int_p(clock_fn, CLOCK_MONOTONIC, timespec_addr)
    ts = carray(i64_ptr(timespec_addr), 2)
    return ts[0] * 1_000_000_000 + ts[1]
