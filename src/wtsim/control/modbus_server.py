"""The Modbus TCP server's own process and the shared registers it serves.

The simulator's Modbus server (:class:`wtsim.control.modbus.ModbusServer`) runs pymodbus in
a process of its own, so that a PLC polling hard, or a flood of broken frames, never takes
the stepping process's interpreter lock (GIL): decoding frames, the asyncio loop and the
socket work happen there.  Both processes map one small file in ``/dev/shm``
(:class:`SharedRegisters`):

* the **input registers**, written by the simulation at the bridge's interval under a
  sequence counter (a seqlock: odd while a write is in progress), so the server copies a
  consistent set without a lock the writer could wait on;
* the **holding registers** and **coils**, written by the server when a client writes them
  and read by the simulation at the bridge's interval (one 32-bit word or byte each:
  a multi-register write is seen whole at the latest one interval later);
* a **stop** flag the simulation sets at the end of the run.

The server process also stops when its parent is gone (killed), and then removes the file.
Only the standard library, NumPy and pymodbus are imported here, and the process runs
this file as a script, without the wtsim package: it starts in well under a second.
"""
from __future__ import annotations

import mmap
import os
import tempfile
import uuid
from pathlib import Path

import numpy as np

_HDR = 4          # int64: sequence counter, stop flag, n_inputs, n_holding


class SharedRegisters:
    """The register file shared by the simulation and the server process (module docstring)."""

    def __init__(self, path: Path, n_inputs: int, n_holding: int, n_coils: int, create: bool) -> None:
        self.path = Path(path)
        size = 8 * _HDR + 4 * n_inputs + 4 * n_holding + n_coils
        if create:
            with open(self.path, "wb") as f:
                f.truncate(size)
        with open(self.path, "r+b") as f:
            self._mm = mmap.mmap(f.fileno(), size)
        buf = self._mm
        self.header = np.frombuffer(buf, dtype=np.int64, count=_HDR)
        off = 8 * _HDR
        self.inputs = np.frombuffer(buf, dtype=np.int32, count=n_inputs, offset=off)
        off += 4 * n_inputs
        self.holding = np.frombuffer(buf, dtype=np.int32, count=n_holding, offset=off)
        off += 4 * n_holding
        self.coils = np.frombuffer(buf, dtype=np.uint8, count=n_coils, offset=off)
        if create:
            self.header[2], self.header[3] = n_inputs, n_holding

    @classmethod
    def create(cls, n_inputs: int, n_holding: int, n_coils: int) -> "SharedRegisters":
        d = "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else tempfile.gettempdir()
        return cls(Path(d) / f"wtsim-modbus-{os.getpid()}-{uuid.uuid4().hex[:8]}", n_inputs, n_holding,
                   n_coils, create=True)

    # the simulation's side
    def write_inputs(self, regs) -> None:
        h = self.header
        h[0] += 1                                     # odd: a write in progress
        self.inputs[:] = regs
        h[0] += 1

    # the server's side
    def read_inputs(self) -> list[int]:
        """A consistent copy of the inputs; after many tries (a writer killed between its two
        increments leaves the counter odd for ever) the values as they stand, so the server's
        loop is never held and still notices that its simulator is gone."""
        h = self.header
        for _ in range(100_000):
            s1 = int(h[0])
            if s1 & 1:
                continue
            v = self.inputs.tolist()
            if int(h[0]) == s1:
                return v
        return self.inputs.tolist()

    @property
    def stopped(self) -> bool:
        return bool(self.header[1])

    def stop(self) -> None:
        self.header[1] = 1

    def close(self, unlink: bool = False) -> None:
        self.header = self.inputs = self.holding = self.coils = None
        try:
            self._mm.close()
        except (BufferError, ValueError):
            pass
        if unlink:
            self.path.unlink(missing_ok=True)


def serve(path: str, host: str, port: int, n_inputs: int, n_holding: int, n_coils: int,
          parent_pid: int, answer=print) -> None:
    """The server process: serve the shared registers on host:port until stopped or orphaned.
    ``answer`` gets "ok" or the start-up error's text (one line)."""
    import asyncio
    import logging

    logging.getLogger("pymodbus").setLevel(logging.CRITICAL)    # a flood of bad frames is not news
    regs = SharedRegisters(Path(path), n_inputs, n_holding, n_coils, create=False)

    async def action(function_code, start_address, address, count, current_registers, set_values):
        if function_code == 4:
            current_registers[:n_inputs] = regs.read_inputs()
        elif function_code in (6, 16) and set_values is not None:
            for i, v in enumerate(set_values):
                if 0 <= address + i < n_holding:
                    regs.holding[address + i] = int(v)
        elif function_code in (5, 15) and set_values is not None:
            for i, v in enumerate(set_values):
                if 0 <= address + i < n_coils:
                    regs.coils[address + i] = 1 if v else 0
        return None

    async def main() -> None:
        from pymodbus.server import ModbusTcpServer
        from pymodbus.simulator.simdata import DataType, SimData
        from pymodbus.simulator.simdevice import SimDevice

        device = SimDevice(id=1, action=action, simdata=(
            [SimData(0, count=n_coils, values=False, datatype=DataType.BITS)],
            [SimData(0, count=8, values=False, datatype=DataType.BITS)],
            [SimData(0, count=n_holding, values=0, datatype=DataType.REGISTERS)],
            [SimData(0, count=n_inputs, values=0, datatype=DataType.REGISTERS)]))
        try:
            server = ModbusTcpServer(device, address=(host, port))
            await server.listen()
        except BaseException as e:  # noqa: BLE001 - reported to the simulation, which raises it
            answer(" ".join(f"{type(e).__name__}: {e}".split()))
            return
        answer("ok")
        while not regs.stopped and os.getppid() == parent_pid:
            await asyncio.sleep(0.1)
        await server.shutdown()

    try:
        asyncio.run(main())
    finally:
        orphaned = os.getppid() != parent_pid
        regs.close(unlink=orphaned)        # the simulation removes the file, unless it is gone


def start(regs: SharedRegisters, host: str, port: int, timeout_s: float = 20.0):
    """Start the server process on ``regs``; (process, None) once it listens, or
    (process, why) if it did not start."""
    import select
    import subprocess
    import sys

    n_in, n_h, n_c = regs.inputs.size, regs.holding.size, regs.coils.size
    # run as a script (not -m): the wtsim package and its kernels are not imported there
    proc = subprocess.Popen([sys.executable, "-I", "-B", __file__, str(regs.path), host,
                             str(port), str(n_in), str(n_h), str(n_c), str(os.getpid())],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    ready, _, _ = select.select([proc.stdout], [], [], timeout_s)
    line = proc.stdout.readline().strip() if ready else ""
    if line == "ok":
        proc.stdout.close()
        return proc, None
    return proc, line or f"no answer from its process in {timeout_s:g} s"


if __name__ == "__main__":
    import sys

    a = sys.argv[1:]
    serve(a[0], a[1], int(a[2]), int(a[3]), int(a[4]), int(a[5]), int(a[6]),
          answer=lambda s: print(s, flush=True))
