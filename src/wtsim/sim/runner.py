"""The step function every runner shares, and the batch runner.

:class:`Simulation` owns a built :class:`~wtsim.sim.scheduler.Diagram` and a
:class:`Recorder`; :meth:`Simulation.advance` moves the base-step counter k
forward, running stretches without a Python-side block due in one compiled call
and stepping one base step at a time around Python-side blocks (external
controllers).  Batch (:func:`run_batch`), real-time paced and network runners all
drive ``advance``; none of them plots.
"""
from __future__ import annotations

import os
import tempfile
import time
import weakref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wtsim.io.channels import Channel
from wtsim.sim.scheduler import Diagram


class DiskRows:
    """The recorded rows of a run in a memory-mapped scratch file, so that a long run's
    channels stay one addressable array without being held in RAM (two hours at 100 Hz
    with 100 channels are 0.6 GB).  The file is unlinked as soon as it is mapped (POSIX):
    nothing is left behind, and the mapping keeps the data until the array is dropped.
    ``max_rows`` is the expected count; more rows double the file."""

    def __init__(self, directory: str | Path, n_cols: int, max_rows: int) -> None:
        self.directory = Path(directory)
        self.n_cols = int(n_cols)
        self.rows = 0
        self._mm = self._map(max(16, int(max_rows)))

    def _map(self, n_rows: int) -> np.ndarray:
        fd, name = tempfile.mkstemp(prefix=".wtsim-rows-", dir=self.directory)
        try:
            os.ftruncate(fd, n_rows * self.n_cols * 8)
            mm = np.memmap(name, dtype=np.float64, mode="r+", shape=(n_rows, self.n_cols))
        finally:
            os.close(fd)
        try:
            os.unlink(name)
        except OSError:                 # (a platform that cannot unlink an open file)
            weakref.finalize(mm, lambda n=name: os.path.exists(n) and os.unlink(n))
        return mm

    def append(self, block: np.ndarray) -> None:
        n = block.shape[0]
        if self.rows + n > self._mm.shape[0]:
            grown = self._map(max(2 * self._mm.shape[0], self.rows + n))
            grown[:self.rows] = self._mm[:self.rows]
            self._mm = grown
        self._mm[self.rows:self.rows + n] = block
        self.rows += n

    def array(self) -> np.ndarray:
        return self._mm[:self.rows]


class Recorder:
    """Preallocated record buffer, flushed in rows to a sink (e.g. an OutFileWriter).

    ``keep``: also keep every row for :meth:`data` (the run summary needs it): True in
    memory, or a :class:`DiskRows` store; False: without a sink, flushed rows are
    discarded (benchmarks)."""

    def __init__(self, diagram: Diagram, channels: list[Channel], every: int = 1,
                 capacity: int = 4096, sink=None, keep: bool | DiskRows = True) -> None:
        self.channels = list(channels)
        self.every = int(every)
        self.dt = diagram.dt
        self.rix = np.array([diagram.signal_slice(c.signal).start + c.element
                             for c in self.channels], dtype=np.int64)
        self.scale = np.array([c.scale for c in self.channels])
        self.offset = np.array([c.offset for c in self.channels])
        self.buf = np.zeros((capacity, max(len(self.channels), 1)))
        self.row = 0
        self.rows_flushed = 0
        self.sink = sink
        self.keep = keep
        self.names = ["Time"] + [c.name for c in self.channels]
        self.units = ["s"] + [c.unit for c in self.channels]
        self._kept: list[np.ndarray] = []

    @property
    def free(self) -> int:
        return self.buf.shape[0] - self.row

    def flush(self) -> None:
        if self.row == 0:
            return
        n = self.row
        if not self.keep and self.sink is None:
            self.rows_flushed += n
            self.row = 0
            return
        k = (np.arange(self.rows_flushed, self.rows_flushed + n) * self.every)
        block = np.empty((n, len(self.channels) + 1))
        block[:, 0] = k * self.dt
        block[:, 1:] = self.buf[:n, : len(self.channels)] * self.scale + self.offset
        if isinstance(self.keep, DiskRows):
            self.keep.append(block)
        elif self.keep:
            self._kept.append(block)
        if self.sink is not None:
            self.sink.append(block)
        self.rows_flushed += n
        self.row = 0

    def data(self) -> np.ndarray:
        """Everything recorded so far (OpenFAST units), Time first."""
        self.flush()
        if isinstance(self.keep, DiskRows):
            return self.keep.array()
        if not self._kept:
            return np.zeros((0, len(self.names)))
        return np.concatenate(self._kept)


@dataclass
class Timing:
    wall_s: float = 0.0
    controller_s: float = 0.0
    steps: int = 0
    extra: dict = field(default_factory=dict)


class Simulation:
    """Fixed-step execution of a diagram from k = 0."""

    def __init__(self, diagram: Diagram, recorder: Recorder | None = None,
                 max_chunk: int = 100_000) -> None:
        self.d = diagram
        self.rec = recorder
        self.k = 0
        self.max_chunk = max_chunk
        self.timing = Timing()
        #: ``hook(sim)`` runs before base step ``hook_k`` and returns the next such step (a
        #: checkpoint, :mod:`wtsim.io.checkpoint`); the compiled stretches stop there
        self.hook = None
        self.hook_k = 1 << 62
        self._py = [(b, diagram.store.offsets[b.name], diagram.in_index[b.name])
                    for b in diagram.py_blocks]
        self._rates = [b.rate for b in diagram.py_blocks]
        self._req = []
        for b in diagram.request_blocks:
            x0, x1 = diagram.store.offsets[b.name]
            self._req.append((b, (x0, x1), diagram.in_index[b.name],
                              x0 + diagram.state_offset(b, b.request_state)))
        m = diagram._module
        self._outputs, self._update, self._chunk, self._record, self._outputs_record = (
            m.outputs_phase, m.update_phase, m.run_chunk, m.record_row, m.outputs_record)
        self._every_step = bool(self._rates) and all(r == 1 for r in self._rates)
        if recorder is None:
            self._rix = np.zeros(0, np.int64)
            self._rbuf = np.zeros((1, 1))
            self._rev = 1 << 62
        else:
            self._rix = recorder.rix
            self._rbuf = recorder.buf
            self._rev = recorder.every

    @property
    def t(self) -> float:
        return self.k * self.d.dt

    def _next_py_due(self, k: int) -> int:
        if self._every_step:
            return k
        if not self._rates:
            return 1 << 62
        return min(((k + r - 1) // r) * r for r in self._rates)

    def _rows_in(self, k0: int, n: int) -> int:
        e = self._rev
        return (k0 + n - 1) // e - (k0 - 1) // e if k0 > 0 else (n - 1) // e + 1

    def advance(self, n_steps: int) -> None:
        """Advance by ``n_steps`` base steps."""
        d = self.d
        k_end = self.k + int(n_steps)
        t0 = time.perf_counter()
        try:
            while self.k < k_end:
                k = self.k
                if k >= self.hook_k:
                    self.hook_k = max(k + 1, int(self.hook(self)))
                if self.rec is not None and self.rec.free == 0:
                    self.rec.flush()
                if self._next_py_due(k) == k:
                    if self._single(k):
                        self._serve(k)
                    self.k = k + 1
                    continue
                n = min(self._next_py_due(k), k_end, k + self.max_chunk, self.hook_k) - k
                if self.rec is not None:
                    # shrink n until its records fit in the buffer
                    while n > 1 and self._rows_in(k, n) > self.rec.free:
                        n = max(1, n // 2)
                row0 = self.rec.row if self.rec is not None else 0
                row, done, req = self._chunk(k, n, d.dt, d.sig, d.store.x, d.params, d.index,
                                             d.scratch, self._rbuf, row0, self._rix, self._rev)
                if self.rec is not None:
                    self.rec.row = row
                if req:                        # a failing request leaves k at its step
                    self.k = k + done - 1
                    self._serve(self.k)
                self.k = k + done
        finally:
            self.timing.wall_s += time.perf_counter() - t0
            self.timing.steps = self.k

    def _single(self, k: int) -> bool:
        d = self.d
        t = k * d.dt
        if self.rec is not None:
            self.rec.row = self._outputs_record(k, t, d.sig, d.store.x, d.params, d.index, d.scratch,
                                                self._rbuf, self.rec.row, self._rix, self._rev)
        else:
            self._outputs(k, t, d.sig, d.store.x, d.params, d.index, d.scratch)
        for b, (x0, x1), idx in self._py:
            if k % b.rate == 0:
                b.py_update(t, d.dt * b.rate, d.store.x[x0:x1], d.sig[idx])
        return self._update(k, t, d.dt, d.sig, d.store.x, d.params, d.index, d.scratch)

    def _serve(self, k: int) -> None:
        """Host requests raised in the updates of step k (the signal buffer still holds
        that step's outputs): each requesting block's ``serve`` with its state and inputs."""
        d = self.d
        x = d.store.x
        for b, (x0, x1), idx, ri in self._req:
            if x[ri] != 0.0:
                b.serve(k * d.dt, x[x0:x1], d.sig[idx])
                if x[ri] != 0.0:
                    raise RuntimeError(f"block {b.name!r}: serve() left its request standing")


def run_batch(sim: Simulation, tmax: float, progress=None, progress_every_s: float = 1.0) -> None:
    """Run to ``tmax`` as fast as possible; ``progress(t, wall_s)`` every ~``progress_every_s``
    of simulated time."""
    n_total = int(round(tmax / sim.d.dt))
    chunk = max(1, int(round(progress_every_s / sim.d.dt)))
    while sim.k < n_total:
        sim.advance(min(chunk, n_total - sim.k))
        if progress is not None:
            progress(sim.t, sim.timing.wall_s)
