"""Fixed-step multi-rate scheduler: build-time wiring checks and the compiled step.

Build (:class:`Diagram`):

* every output is a named signal; a signal produced by two blocks is an error
  naming both;
* every input is resolved once to integer positions in the flat signal buffer,
  either by signal name (an output of the same name anywhere in the diagram) or by
  an explicit ``connect={"input": "block.output"}``; an input with no producer is
  an error naming the block and the input; sizes must agree;
* output evaluation is ordered by direct feedthrough (topological sort); a cycle
  of feedthrough blocks is an algebraic loop, reported with the blocks in it;
* each block updates its state when ``k % rate == 0`` (k = base-step counter);
  a block with feedthrough evaluates its outputs at those instants too and holds
  them in between; a block without feedthrough (outputs = function of its state)
  has its outputs refreshed every base step, so what it computed at its sample k
  acts from step k + 1 on: the one-step delay of a sampled controller, the same
  at any controller interval (OpenFAST ServoDyn's behaviour with DLL_DT > DT).

Stepping: one base step k -> k+1 is

1. outputs of all due blocks, in feedthrough order, written to the signal buffer;
2. the recorder row (if due);
3. ``py_update`` of due Python-side blocks (external controllers);
4. state updates of all due compiled blocks from t_k to t_k + rate*dt, with the
   inputs gathered after phase 1 (zero-order hold);
5. if a block raised a host request in phase 4 (its ``request_state``), the
   compiled run stops after this step and the runner calls its ``serve``.

Phases 1, 2 and 4 are generated as Python source calling each block's numba
kernels with literal offsets into a handful of flat arrays (signal buffer, state
store, packed parameters, index table, scratch), compiled once and cached on
disk; so a step costs one compiled call, with no per-step Python objects.  Runs
of steps without a Python-side block due are executed in one compiled call.
"""
from __future__ import annotations

import hashlib
import importlib.util
import inspect
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wtsim.errors import WiringError
from wtsim.jit_cache import cache_base, source_digest
from wtsim.sim.block import Block
from wtsim.sim.store import StateStore


@dataclass(frozen=True)
class Port:
    block: str
    port: str
    start: int
    size: int


def _cache_dir() -> Path:
    base = cache_base()
    base.mkdir(parents=True, exist_ok=True)
    return base


class Diagram:
    """A checked, compiled block diagram with base step ``dt`` [s]."""

    def __init__(self, blocks: list[Block], dt: float) -> None:
        if dt <= 0:
            raise WiringError(f"base step must be > 0 s, got {dt}")
        self.dt = float(dt)
        names = [b.name for b in blocks]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise WiringError(f"duplicate block names: {sorted(dup)}")
        self.blocks: list[Block] = list(blocks)
        self.by_name = {b.name: b for b in blocks}

        # ---- signal buffer: outputs of each block, contiguous
        self.signals: dict[str, Port] = {}
        self.out_start: dict[str, int] = {}
        pos = 0
        for b in blocks:
            self.out_start[b.name] = pos
            for s in b.outputs:
                if s.name in self.signals:
                    other = self.signals[s.name].block
                    raise WiringError(
                        f"signal {s.name!r} is driven by two blocks: {other!r} and {b.name!r}")
                self.signals[s.name] = Port(b.name, s.name, pos, s.size)
                pos += s.size
        self.n_signals = pos

        # ---- resolve inputs
        self.in_index: dict[str, np.ndarray] = {}
        self.sources: dict[tuple[str, str], Port] = {}
        for b in blocks:
            idx = []
            for s in b.inputs:
                src = self._resolve(b, s.name)
                if src.size != s.size:
                    raise WiringError(
                        f"{b.name}.{s.name} has size {s.size} but its producer "
                        f"{src.block}.{src.port} has size {src.size}")
                self.sources[(b.name, s.name)] = src
                idx.extend(range(src.start, src.start + src.size))
            self.in_index[b.name] = np.asarray(idx, dtype=np.int64)

        self.order = self._feedthrough_order()
        self.store = StateStore(blocks)
        self._check_python_blocks()
        self._compile()

    # ---------------------------------------------------------------- wiring
    def _resolve(self, b: Block, inp: str) -> Port:
        ref = b.connect.get(inp, inp)
        if "." in ref:
            blk, port = ref.split(".", 1)
            if blk not in self.by_name:
                raise WiringError(f"{b.name}.{inp} is connected to unknown block {blk!r}")
            p = self.signals.get(port)
            if p is None or p.block != blk:
                outs = [s.name for s in self.by_name[blk].outputs]
                raise WiringError(f"{b.name}.{inp} is connected to {ref!r}, but block "
                                  f"{blk!r} has no output {port!r} (outputs: {outs})")
            return p
        p = self.signals.get(ref)
        if p is None:
            raise WiringError(f"input {b.name}.{inp} is unconnected: no block produces "
                              f"signal {ref!r}")
        return p

    def _feedthrough_order(self) -> list[Block]:
        deps: dict[str, set[str]] = {b.name: set() for b in self.blocks}
        for b in self.blocks:
            for inp in b.feedthrough:
                src = self.sources[(b.name, inp)].block
                deps[b.name].add(src)
        order: list[Block] = []
        done: set[str] = set()
        remaining = [b.name for b in self.blocks]
        while remaining:
            ready = [n for n in remaining if deps[n] <= done]
            if not ready:
                raise WiringError("algebraic loop through direct feedthrough between blocks: "
                                  + " -> ".join(self._cycle(deps, set(remaining))))
            for n in ready:
                order.append(self.by_name[n])
                done.add(n)
            remaining = [n for n in remaining if n not in done]
        return order

    @staticmethod
    def _cycle(deps: dict[str, set[str]], pending: set[str]) -> list[str]:
        start = sorted(pending)[0]
        path = [start]
        seen = {start}
        node = start
        while True:
            node = sorted(deps[node] & pending)[0]
            if node in seen:
                return path[path.index(node):] + [node]
            path.append(node)
            seen.add(node)

    def _check_python_blocks(self) -> None:
        for b in self.blocks:
            if b.python_update and b.n_states() < b.n_outputs():
                raise WiringError(f"Python-side block {b.name!r} must hold its outputs "
                                  "as its first states")

    # --------------------------------------------------------------- compile
    def _compile(self) -> None:
        blocks = self.blocks
        # packed parameters and index table
        p_parts, p_off = [], {}
        pos = 0
        for b in blocks:
            v = np.ascontiguousarray(b.pack_params(), dtype=np.float64).ravel()
            if v.size == 0:
                v = np.zeros(1)
            p_off[b.name] = (pos, pos + v.size)
            p_parts.append(v)
            pos += v.size
        self.params = np.concatenate(p_parts)
        i_parts, i_off, u_off = [], {}, {}
        pos = 0
        for b in blocks:
            ii = self.in_index[b.name]
            i_off[b.name] = (pos, pos + ii.size)
            u_off[b.name] = (pos, pos + ii.size)
            i_parts.append(ii)
            pos += ii.size
        self.index = np.concatenate(i_parts) if i_parts else np.zeros(0, np.int64)
        self.scratch = np.zeros(max(pos, 1))
        self.u_off = u_off
        self.sig = np.zeros(max(self.n_signals, 1))

        imports, out_lines, upd_lines = [], [], []
        aliases: dict[object, str] = {}

        def alias(fn) -> str:
            if fn not in aliases:
                py = getattr(fn, "py_func", fn)
                a = f"k{len(aliases)}"
                aliases[fn] = a
                imports.append(f"from {py.__module__} import {py.__name__} as {a}")
            return aliases[fn]

        for b in self.order:
            x0, x1 = self.store.offsets[b.name]
            y0 = self.out_start[b.name]
            y1 = y0 + b.n_outputs()
            p0, p1 = p_off[b.name]
            i0, i1 = i_off[b.name]
            out_lines.append(f"    # {b.name} ({type(b).__name__})")
            # outputs without feedthrough are functions of the state only: refreshed
            # every base step, so a sampled block's new outputs act from the next
            # base step on (one-step delay), whatever its rate
            out_lines.append("    if True:" if not b.feedthrough else f"    if k % {b.rate} == 0:")
            if b.python_update:
                out_lines.append(f"        sig[{y0}:{y1}] = xs[{x0}:{x0 + (y1 - y0)}]")
                continue
            if b.inputs:
                out_lines.append(f"        for j in range({i0}, {i1}):")
                out_lines.append("            us[j] = sig[ix[j]]")
            out_lines.append(f"        {alias(b.output_kernel)}(t, xs[{x0}:{x1}], us[{i0}:{i1}], "
                             f"sig[{y0}:{y1}], ps[{p0}:{p1}])")
        for b in blocks:
            if b.python_update or b.n_states() == 0 or b.update_kernel is None:
                continue
            x0, x1 = self.store.offsets[b.name]
            p0, p1 = p_off[b.name]
            i0, i1 = i_off[b.name]
            upd_lines.append(f"    # {b.name} ({type(b).__name__})")
            upd_lines.append(f"    if k % {b.rate} == 0:")
            if b.inputs:
                upd_lines.append(f"        for j in range({i0}, {i1}):")
                upd_lines.append("            us[j] = sig[ix[j]]")
            if b.update_reads_outputs:
                y0 = self.out_start[b.name]
                upd_lines.append(f"        {alias(b.update_kernel)}(t, dt * {b.rate}, xs[{x0}:{x1}], "
                                 f"us[{i0}:{i1}], ps[{p0}:{p1}], sig[{y0}:{y0 + b.n_outputs()}])")
            else:
                upd_lines.append(f"        {alias(b.update_kernel)}(t, dt * {b.rate}, xs[{x0}:{x1}], "
                                 f"us[{i0}:{i1}], ps[{p0}:{p1}])")
            if b.request_state is not None:
                ri = x0 + self.state_offset(b, b.request_state)
                upd_lines.append(f"        if xs[{ri}] != 0.0:")
                upd_lines.append("            req = True")
        src = "\n".join([
            '"""Generated by wtsim.sim.scheduler: do not edit."""',
            "from numba import njit",
            *sorted(imports),
            "",
            "@njit(cache=True)",
            "def outputs_phase(k, t, sig, xs, ps, ix, us):",
            *(out_lines or ["    pass"]),
            "",
            "@njit(cache=True)",
            "def update_phase(k, t, dt, sig, xs, ps, ix, us):",
            '    """State updates of step k; True if a block raised a host request."""',
            "    req = False",
            *upd_lines,
            "    return req",
            "",
            "@njit(cache=True)",
            "def record_row(sig, rec, row, rix):",
            "    for j in range(rix.shape[0]):",
            "        rec[row, j] = sig[rix[j]]",
            "",
            "@njit(cache=True)",
            "def outputs_record(k, t, sig, xs, ps, ix, us, rec, row, rix, rec_every):",
            '    """Outputs of step k and its record row (the steps with a Python-side block)."""',
            "    outputs_phase(k, t, sig, xs, ps, ix, us)",
            "    if k % rec_every == 0:",
            "        record_row(sig, rec, row, rix)",
            "        row += 1",
            "    return row",
            "",
            "@njit(cache=True)",
            "def run_chunk(k0, n, dt, sig, xs, ps, ix, us, rec, row0, rix, rec_every):",
            '    """Steps k0 .. k0+n-1; records every rec_every-th step.  Stops after a step',
            '    whose update raised a host request; returns (next row, steps done, request)."""',
            "    row = row0",
            "    for kk in range(n):",
            "        k = k0 + kk",
            "        t = k * dt",
            "        outputs_phase(k, t, sig, xs, ps, ix, us)",
            "        if k % rec_every == 0:",
            "            record_row(sig, rec, row, rix)",
            "            row += 1",
            "        if update_phase(k, t, dt, sig, xs, ps, ix, us):",
            "            return row, kk + 1, True",
            "    return row, n, False",
            "",
        ])
        self.source = src
        t0 = time.perf_counter()
        self._module = _load_generated(src, [b.output_kernel for b in blocks]
                                       + [b.update_kernel for b in blocks])
        self.py_blocks = [b for b in blocks if b.python_update]
        self.request_blocks = [b for b in blocks if b.request_state is not None]
        self._warm_up()
        #: wall time [s] of compiling the step functions, or of loading them from the cache
        self.compile_time_s = time.perf_counter() - t0

    def _warm_up(self) -> None:
        """Compile (or load from the cache) every generated function now, on copies,
        so that no compilation happens inside a timed or real-time run."""
        m = self._module
        sig, xs, us = self.sig.copy(), self.store.x.copy(), self.scratch.copy()
        rec = np.zeros((1, 1))
        rix = np.zeros(0, np.int64)
        m.run_chunk(0, 0, self.dt, sig, xs, self.params, self.index, us, rec, 0, rix, 1)
        m.outputs_phase(0, 0.0, sig, xs, self.params, self.index, us)
        m.update_phase(0, 0.0, self.dt, sig, xs, self.params, self.index, us)
        m.record_row(sig, rec, 0, rix)
        m.outputs_record(0, 0.0, sig, xs, self.params, self.index, us, rec, 0, rix, 1)

    # ------------------------------------------------------------ accessors
    @staticmethod
    def state_offset(b: Block, name: str) -> int:
        """Offset of state ``name`` within block ``b``'s state slice."""
        pos = 0
        for st in b.states:
            if st.name == name:
                return pos
            pos += st.size
        raise KeyError(f"block {b.name!r} has no state {name!r}")

    def signal_slice(self, name: str) -> slice:
        p = self.signals[name]
        return slice(p.start, p.start + p.size)

    def inputs_of(self, block: str) -> np.ndarray:
        return self.sig[self.in_index[block]]

    def describe(self) -> str:
        """Execution schedule as text (block, rate, feedthrough order)."""
        lines = [f"base step {self.dt} s; output order:"]
        for b in self.order:
            lines.append(f"  {b.name:<14} {type(b).__name__:<24} every {b.rate} step(s)")
        return "\n".join(lines)

    def close(self) -> None:
        for b in self.blocks:
            b.close()


def _kernel_fingerprint(kernels) -> str:
    """The package's source digest (the kernels inline functions of other modules) and the
    files of kernels defined outside it."""
    h = hashlib.sha256(source_digest().encode())
    package = Path(__file__).resolve().parents[1]
    files = set()
    for fn in kernels:
        if fn is None:
            continue
        py = getattr(fn, "py_func", fn)
        try:
            f = inspect.getsourcefile(py)
        except TypeError:
            continue
        if f and not Path(f).resolve().is_relative_to(package):     # the digest has the package's
            files.add(f)
    for f in sorted(x for x in files if x):
        h.update(Path(f).read_bytes())
    return h.hexdigest()


def _load_generated(src: str, kernels):
    digest = hashlib.sha256((src + _kernel_fingerprint(kernels)).encode()).hexdigest()[:20]
    name = f"wtsim_step_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    path = _cache_dir() / f"{name}.py"
    if not path.exists():
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod
