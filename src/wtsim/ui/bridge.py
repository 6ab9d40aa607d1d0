"""The channel between a live run and the process that serves its page.

The page's server runs in a process of its own (:mod:`.remote`), so that the stepping
process never shares its interpreter lock (GIL) with the web server, the JSON encoding or
the websocket: the simulation's only work for the page is, between two steps,

* to write a decimated sample (20 Hz) into a :class:`SampleRing`, a ring of rows in a
  memory-mapped file in ``/dev/shm`` (a row write and a counter, no system call, never
  blocking), which the server process reads at its own pace;
* to look, without blocking, for the page's messages on a :class:`LineChannel` (a Unix
  socket pair, one JSON object a line), and to send it its replies, events and twice a
  second its status the same way (a non-blocking send: if the server stalls, the lines
  wait in a bounded buffer, and the run never waits for it).

The ring's file begins with two int64: the number of rows written so far and the row
length (time plus the page's values); row ``i`` of the run is at ``i % rows``.  The
reader copies the rows it has not seen and drops those overwritten meanwhile (the writer
increments the count after writing a row; x86-64 keeps stores in order).
"""
from __future__ import annotations

import json
import mmap
import os
import socket
import tempfile
from pathlib import Path

import numpy as np

RING_ROWS = 8192                 # 410 s at 20 Hz: the server drains it 20 times a second
OUT_LIMIT = 1 << 20              # bytes of lines kept for a server that does not read


def _shm_dir() -> str:
    return "/dev/shm" if os.path.isdir("/dev/shm") and os.access("/dev/shm", os.W_OK) else tempfile.gettempdir()


class SampleRing:
    """Rows of ``n`` float64 (time first) in a shared memory-mapped file (module docstring).
    ``SampleRing(n)`` creates it (the run's side); ``SampleRing.attach(path)`` opens it."""

    HEADER = 16

    def __init__(self, n: int, path: str | None = None, rows: int = RING_ROWS) -> None:
        self.n, self.rows = int(n), int(rows)
        size = self.HEADER + 8 * self.rows * self.n
        self.owner = path is None
        if self.owner:
            fd, path = tempfile.mkstemp(prefix="wtsim-ui-", suffix=".ring", dir=_shm_dir())
            os.ftruncate(fd, size)
        else:
            fd = os.open(path, os.O_RDWR)
        self.path = str(path)
        try:
            self._mm = mmap.mmap(fd, size)
        finally:
            os.close(fd)
        self.head = np.ndarray((2,), np.int64, self._mm, 0)
        self.data = np.ndarray((self.rows, self.n), np.float64, self._mm, self.HEADER)
        if self.owner:
            self.head[1] = self.n

    @classmethod
    def attach(cls, path: str) -> "SampleRing":
        with open(path, "rb") as f:
            n = int(np.frombuffer(f.read(16), np.int64)[1])
        rows = (os.path.getsize(path) - cls.HEADER) // (8 * n)
        return cls(n, path, rows)

    def write(self, row: np.ndarray) -> None:
        k = int(self.head[0])
        self.data[k % self.rows] = row
        self.head[0] = k + 1

    def read(self, since: int) -> tuple[np.ndarray, int]:
        """(rows written after the first ``since``, the count now); rows overwritten while
        copying are dropped."""
        k = int(self.head[0])
        first = max(since, k - self.rows + 1)
        if first >= k:
            return np.empty((0, self.n)), k
        idx = np.arange(first, k) % self.rows
        out = self.data[idx].copy()
        k2 = int(self.head[0])
        drop = max(0, k2 - self.rows + 1 - first)       # overwritten during the copy
        return out[drop:], k

    def close(self) -> None:
        for a in ("head", "data"):
            self.__dict__.pop(a, None)
        try:
            self._mm.close()
        except BufferError:                # a view still alive: the map goes with it
            pass
        if self.owner:
            Path(self.path).unlink(missing_ok=True)


class LineChannel:
    """JSON objects, one a line, over a socket.  Non-blocking (the run's side): ``send``
    never waits (what the peer has not taken yet waits in a buffer of at most
    :data:`OUT_LIMIT` bytes, flushed at the next ``send`` or ``poll``), ``poll`` returns the
    objects arrived so far.  Blocking (the server's side): ``recv`` waits for the next one
    (None at the end)."""

    def __init__(self, sock: socket.socket, blocking: bool) -> None:
        self.sock = sock
        self.blocking = blocking
        sock.setblocking(blocking)
        self._in = b""
        self._out = b""
        self.closed = False
        self._file = sock.makefile("rb") if blocking else None

    def send(self, obj) -> None:
        if self.closed:
            return
        line = (json.dumps(obj, separators=(",", ":")) + "\n").encode()
        if self.blocking:
            try:
                self.sock.sendall(line)
            except OSError:
                self.closed = True
            return
        if len(self._out) + len(line) <= OUT_LIMIT:
            self._out += line
        self.flush()

    def flush(self) -> None:
        while self._out and not self.closed:
            try:
                n = self.sock.send(self._out)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:
                self.closed, self._out = True, b""
                return
            self._out = self._out[n:]

    def poll(self) -> list:
        """The objects received so far (non-blocking side)."""
        if self._out:
            self.flush()
        if self.closed:
            return []
        try:
            data = self.sock.recv(1 << 16)
        except (BlockingIOError, InterruptedError):
            return []
        except OSError:
            self.closed = True
            return []
        if not data:
            self.closed = True
            return []
        self._in += data
        *lines, self._in = self._in.split(b"\n")
        out = []
        for ln in lines:
            try:
                out.append(json.loads(ln))
            except ValueError:
                pass
        return out

    def recv(self):
        """The next object (blocking side), None once the peer closed."""
        while True:
            try:
                ln = self._file.readline()
            except OSError:
                ln = b""
            if not ln:
                self.closed = True
                return None
            try:
                return json.loads(ln)
            except ValueError:
                continue

    def close(self, linger_s: float = 0.0) -> None:
        """Close; with ``linger_s`` first send what waits, for at most that long."""
        if self._out and not self.closed and linger_s > 0:
            try:
                self.sock.settimeout(linger_s)
                self.sock.sendall(self._out)
            except OSError:
                pass
        self.closed = True
        for c in (self._file, self.sock):
            try:
                if c is not None:
                    c.close()
            except OSError:
                pass
