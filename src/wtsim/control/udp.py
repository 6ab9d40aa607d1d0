"""Lockstep UDP bridge to a controller in another process or on another machine.

Protocol (version 1), one datagram each way per controller interval, all
little-endian.  Every datagram is a 24-byte header followed by ``n`` float64
values::

    offset  type     field
    0       4 bytes  magic  b"WTSM"
    4       uint16   version (1)
    6       uint16   kind: 1 HELLO (client->sim), 2 MEAS (sim->client),
                           3 CMD (client->sim), 4 BYE (sim->client, final)
    8       uint32   sequence number (the sim's; a CMD echoes its MEAS's)
    12      uint32   n, the number of float64 values that follow
    16      float64  simulated time of the sample, s
    24      n x float64  values

MEAS carries the measurement vector and CMD the command vector, each in the
order and the SI units of the controller I/O map (``docs/controller_io.md``,
:mod:`wtsim.control.interface`).  The simulator binds the socket; the controller
is the client.  It sends HELLO, then answers every MEAS with a CMD of the same
sequence number, until it receives BYE.

Faults never crash the run.  The simulator counts and logs each of them:

* a datagram that is malformed, of the wrong length or kind, or from another
  peer;
* a CMD holding NaN or inf;
* a stale sequence number;
* no answer within ``timeout_s``.

On any of these it holds the last good commands.  After ``max_missed``
consecutive missed samples it *trips*: from then on the commands are the safe
ones (generator torque 0 and contactor open, pitch to ``trip_pitch_rad``,
shaft brake applied).  It keeps the run going so the plant's response to the
trip is recorded.
"""
from __future__ import annotations

import math
import socket
import struct
import sys
import time
from dataclasses import dataclass, field
from urllib.parse import urlparse

import numpy as np

from wtsim.control.interface import CMD, N_CMD, N_MEAS
from wtsim.errors import ConfigError, ControllerError

MAGIC = b"WTSM"
VERSION = 1
HEADER = struct.Struct("<4sHHIId")
HELLO, MEAS, CMDK, BYE = 1, 2, 3, 4
LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}


def pack(kind: int, seq: int, t: float, values: np.ndarray | None = None) -> bytes:
    v = np.zeros(0) if values is None else np.ascontiguousarray(values, dtype="<f8")
    return HEADER.pack(MAGIC, VERSION, kind, seq & 0xFFFFFFFF, v.size, float(t)) + v.tobytes()


def unpack(data: bytes) -> tuple[int, int, float, np.ndarray]:
    """Decode a datagram; raises ValueError describing what is wrong."""
    if len(data) < HEADER.size:
        raise ValueError(f"datagram of {len(data)} bytes is shorter than the {HEADER.size}-byte header")
    magic, ver, kind, seq, n, t = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise ValueError(f"bad magic {magic!r}")
    if ver != VERSION:
        raise ValueError(f"protocol version {ver}, expected {VERSION}")
    if len(data) != HEADER.size + 8 * n:
        raise ValueError(f"header announces {n} values but the datagram carries "
                         f"{(len(data) - HEADER.size) / 8:g}")
    return kind, seq, t, np.frombuffer(data, dtype="<f8", offset=HEADER.size, count=n).astype(np.float64)


def parse_udp_url(url: str, allow_remote: bool = False) -> tuple[str, int]:
    u = urlparse(url)
    try:
        port = u.port
    except ValueError:                  # urllib: port out of range 0-65535, or not a number
        port = None
    if u.scheme != "udp" or not u.hostname or not port:
        raise ConfigError(None, "--controller", f"expected udp://HOST:PORT with a port 1..65535; got {url!r}")
    if u.hostname not in LOCAL_HOSTS and not allow_remote:
        raise ConfigError(None, "--controller", f"binding to {u.hostname} needs --allow-remote "
                          "(the default is 127.0.0.1 only)")
    return u.hostname, int(port)


@dataclass
class BridgeEvents:
    malformed: int = 0
    wrong_peer: int = 0
    stale: int = 0
    non_finite: int = 0
    timeouts: int = 0
    tripped_at_s: float | None = None
    log: list[str] = field(default_factory=list)

    def note(self, t: float, text: str, max_lines: int = 1000) -> None:
        if len(self.log) < max_lines:
            self.log.append(f"t = {t:.3f} s: {text}")

    def summary(self) -> dict:
        return {"malformed": self.malformed, "wrong_peer": self.wrong_peer, "stale": self.stale,
                "non_finite": self.non_finite, "timeouts": self.timeouts,
                "tripped_at_s": self.tripped_at_s}


class UdpController:
    """The simulator's side of the bridge, with the DisconController interface
    (``start``/``step``/``finish``/``close``, ``call_time_s``)."""

    def __init__(self, host: str, port: int, timeout_s: float = 1.0, max_missed: int = 5,
                 connect_timeout_s: float = 60.0, trip_pitch_rad: float = math.radians(90.0),
                 log_path=None) -> None:
        self.addr = (host, port)
        self.timeout = float(timeout_s)
        self.max_missed = int(max_missed)
        self.connect_timeout = float(connect_timeout_s)
        self.trip_pitch = float(trip_pitch_rad)
        self.events = BridgeEvents()
        self.log_path = log_path
        self.peer = None
        self.seq = 0
        self.missed = 0
        self.call_time_s = 0.0
        self.call_count = 0
        self.last_cmd: np.ndarray | None = None
        self.sock = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind(self.addr)
        except OSError as e:
            self.sock.close()
            raise ControllerError(f"cannot bind the controller bridge to udp://{host}:{port}: {e}") from None
        self.port = self.sock.getsockname()[1]

    # ---------------------------------------------------------------- calls
    def start(self, t: float, meas: np.ndarray) -> np.ndarray:
        sys.stderr.write(f"waiting for a controller on udp://{self.addr[0]}:{self.port} "
                         f"(up to {self.connect_timeout:g} s)\n")
        sys.stderr.flush()
        deadline = time.monotonic() + self.connect_timeout
        while self.peer is None:
            left = deadline - time.monotonic()
            if left <= 0:
                raise ControllerError(f"no controller said HELLO on udp://{self.addr[0]}:{self.port} "
                                      f"within {self.connect_timeout:g} s")
            self.sock.settimeout(left)
            try:
                data, peer = self.sock.recvfrom(65536)
            except socket.timeout:
                continue
            try:
                kind, _, _, _ = unpack(data)
            except ValueError as e:
                self.events.malformed += 1
                self.events.note(t, f"malformed datagram before HELLO from {peer}: {e}")
                continue
            if kind == HELLO:
                self.peer = peer
                self.events.note(t, f"controller connected from {peer[0]}:{peer[1]}")
        return self.step(t, meas)

    def step(self, t: float, meas: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """One lockstep exchange; the commands are returned (and written to ``out`` if given)."""
        cmd = self._exchange(t, meas)
        if out is not None:
            out[:] = cmd
        return cmd

    def _exchange(self, t: float, meas: np.ndarray) -> np.ndarray:
        if self.events.tripped_at_s is not None:
            return self._safe()
        self.seq += 1
        t0 = time.perf_counter()
        self.sock.sendto(pack(MEAS, self.seq, t, meas), self.peer)
        cmd = self._await(t)
        self.call_time_s += time.perf_counter() - t0
        self.call_count += 1
        if cmd is None:
            self.missed += 1
            if self.missed >= self.max_missed:
                self.events.tripped_at_s = float(t)
                self.events.note(t, f"TRIP: {self.missed} consecutive samples without a valid "
                                    "command; safe commands from now on")
                return self._safe()
            if self.last_cmd is None:
                raise ControllerError("the controller gave no valid first command")
            return self.last_cmd.copy()
        self.missed = 0
        self.last_cmd = cmd
        return cmd.copy()

    def _await(self, t: float) -> np.ndarray | None:
        deadline = time.monotonic() + self.timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                self.events.timeouts += 1
                self.events.note(t, f"no command for sample {self.seq} within {self.timeout:g} s; "
                                    "holding the last commands")
                return None
            self.sock.settimeout(left)
            try:
                data, peer = self.sock.recvfrom(65536)
            except socket.timeout:
                continue
            if peer != self.peer:
                self.events.wrong_peer += 1
                self.events.note(t, f"datagram from unknown peer {peer} ignored")
                continue
            try:
                kind, seq, _, values = unpack(data)
            except ValueError as e:
                self.events.malformed += 1
                self.events.note(t, f"malformed datagram ignored: {e}")
                continue
            if kind == HELLO:
                continue                      # a client repeating its HELLO
            if kind != CMDK or values.size != N_CMD:
                self.events.malformed += 1
                self.events.note(t, f"expected a CMD with {N_CMD} values, got kind {kind} with "
                                    f"{values.size}; ignored")
                continue
            if seq != self.seq:
                self.events.stale += 1
                self.events.note(t, f"stale command for sample {seq} (waiting for {self.seq}) ignored")
                continue
            if not np.all(np.isfinite(values)):
                self.events.non_finite += 1
                self.events.note(t, "command with NaN/inf rejected; holding the last commands")
                return None
            return values

    def _safe(self) -> np.ndarray:
        c = np.zeros(N_CMD)
        c[CMD["pitch_demand_rad"]] = self.trip_pitch
        c[CMD["shaft_brake"]] = 1.0
        return c

    def finish(self, t: float, meas: np.ndarray) -> None:
        if self.peer is not None:
            self.sock.sendto(pack(BYE, self.seq + 1, t, meas), self.peer)

    def close(self) -> None:
        if self.log_path is not None and self.events.log:
            with open(self.log_path, "a") as f:
                f.write("\n".join(self.events.log) + "\n")
        self.sock.close()


class UdpControllerClient:
    """The controller's side: ``serve(fn)`` answers every MEAS with ``fn(t, meas)``.

    ``fn`` returns the command vector (I/O map order, SI units).  Returns the
    number of samples served when the simulator says BYE.
    """

    def __init__(self, host: str, port: int, timeout_s: float = 30.0) -> None:
        self.addr = (host, port)
        self.sock = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.settimeout(timeout_s)

    def serve(self, fn, hello_every_s: float = 0.2, connect_timeout_s: float = 60.0) -> int:
        n = 0
        timeout = self.sock.gettimeout()
        first = time.monotonic()
        self.sock.sendto(pack(HELLO, 0, 0.0), self.addr)
        while True:
            self.sock.settimeout(hello_every_s if n == 0 else timeout)
            try:
                data, _ = self.sock.recvfrom(65536)
            except (socket.timeout, ConnectionRefusedError):
                if n == 0 and time.monotonic() - first < connect_timeout_s:
                    self.sock.sendto(pack(HELLO, 0, 0.0), self.addr)   # simulator not up yet
                    continue
                raise
            kind, seq, t, values = unpack(data)
            if kind == BYE:
                return n
            if kind != MEAS or values.size != N_MEAS:
                continue
            cmd = np.asarray(fn(t, values), dtype=np.float64)
            self.sock.sendto(pack(CMDK, seq, t, cmd), self.addr)
            n += 1

    def close(self) -> None:
        self.sock.close()
