"""Property-based tests of the network bridges under generated traffic.

UDP controller bridge (:mod:`wtsim.control.udp`): datagrams that are random, truncated,
oversized, of the wrong kind or version, stale, NaN/inf or from another peer are sent
before each lockstep exchange.  The bridge's commands must follow its documented
reaction exactly (a reference model of it here): a valid command is used, anything else
holds the last good command, ``max_missed`` consecutive misses trip it to the safe
commands for good; it never raises.

Modbus TCP server (:mod:`wtsim.control.modbus`): raw frames that are random, truncated,
oversized, with wrong protocol ids or function codes, or writes outside the register
map.  The server must keep serving: a valid read afterwards returns the measurements,
and the holding registers and coils keep their values.  A flood from several clients
at once must not stop the valid reads."""
from __future__ import annotations

import socket
import struct
import threading
import time

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzing import fuzz
from wtsim.control.interface import CMD, N_CMD, N_MEAS
from wtsim.control.udp import BYE, CMDK, HEADER, HELLO, MEAS, MAGIC, UdpController, pack, unpack

GOOD = np.zeros(N_CMD)
GOOD[CMD["gen_torque_demand_n_m"]] = 40000.0
GOOD[CMD["pitch_demand_rad"]] = 0.1


# ---------------------------------------------------------------- UDP

def _datagram():
    """(peer, build(seq) -> bytes): generated traffic for the exchange of sample ``seq``."""
    cmd = st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=N_CMD, max_size=N_CMD).map(np.array)
    kinds = st.one_of(
        st.binary(max_size=64).map(lambda b: lambda seq: b),                                    # random
        st.integers(0, HEADER.size + 8 * N_CMD - 1).map(
            lambda n: lambda seq: pack(CMDK, seq, 0.0, GOOD)[:n]),                               # truncated
        st.binary(min_size=1, max_size=3000).map(lambda b: lambda seq: pack(CMDK, seq, 0.0, GOOD) + b),  # oversized
        st.sampled_from([HELLO, MEAS, BYE, 0, 7, 65535]).map(
            lambda k: lambda seq: pack(k, seq, 0.0, GOOD)),                                      # wrong kind
        st.integers(0, 40).map(lambda n: lambda seq: pack(CMDK, seq, 0.0, np.ones(n))),          # wrong length
        st.integers(-3, 5).filter(lambda d: d != 0).map(
            lambda d: lambda seq: pack(CMDK, seq + d, 0.0, GOOD)),                                # stale / future
        st.sampled_from([b"WTSN", b"\x00\x00\x00\x00"]).map(
            lambda m: lambda seq: m + pack(CMDK, seq, 0.0, GOOD)[4:]),                           # bad magic
        st.integers(2, 9).map(lambda v: lambda seq: MAGIC + struct.pack("<H", v)
                              + pack(CMDK, seq, 0.0, GOOD)[6:]),                                 # bad version
        cmd.map(lambda c: lambda seq: pack(CMDK, seq, 0.0, c)),                                  # any values (NaN)
    )
    return st.tuples(st.sampled_from(["client", "client", "other"]), kinds)


def _classify(data: bytes, peer_ok: bool, seq: int):
    """The bridge's documented reaction to one datagram: ('ignore'|'nan'|'ok', values)."""
    if not peer_ok:
        return "ignore", None
    try:
        kind, s, _, values = unpack(data)
    except ValueError:
        return "ignore", None
    if kind != CMDK or values.size != N_CMD or s != seq:
        return "ignore", None
    if not np.all(np.isfinite(values)):
        return "nan", None
    return "ok", values


@pytest.fixture(scope="module")
def udp_sockets():
    client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    other = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    client.bind(("127.0.0.1", 0))
    other.bind(("127.0.0.1", 0))
    yield client, other
    client.close()
    other.close()


def _drain(sock):
    sock.setblocking(False)
    try:
        while True:
            sock.recv(65536)
    except (BlockingIOError, OSError):
        pass


@fuzz(50)
@given(steps=st.lists(st.tuples(st.lists(_datagram(), max_size=5), st.booleans()), min_size=1, max_size=8))
def test_udp_bridge_follows_its_safe_reaction(udp_sockets, steps):
    client, other = udp_sockets
    _drain(client)
    ctrl = UdpController("127.0.0.1", 0, timeout_s=0.02, max_missed=3, connect_timeout_s=5.0)
    addr = ("127.0.0.1", ctrl.port)
    try:
        meas = np.arange(N_MEAS, dtype=float)
        client.sendto(pack(HELLO, 0, 0.0), addr)
        client.sendto(pack(CMDK, 1, 0.0, GOOD), addr)
        assert np.array_equal(ctrl.start(0.0, meas), GOOD)
        queue: list = []                  # the model's view of the socket's receive queue
        held, missed, tripped = GOOD.copy(), 0, False
        for k, (traffic, answer) in enumerate(steps):
            seq = ctrl.seq + 1
            sent = [(who, build(seq)) for who, build in traffic]
            if answer:
                fresh = GOOD.copy()
                fresh[CMD["gen_torque_demand_n_m"]] += k + 1.0
                sent.append(("client", pack(CMDK, seq, 0.0, fresh)))
            for who, data in sent:
                (client if who == "client" else other).sendto(data, addr)
                queue.append((who == "client", data))
            # the model: read the queue until a valid command, a NaN one, or its end
            got = None
            if not tripped:
                while queue:
                    peer_ok, data = queue.pop(0)
                    verdict, values = _classify(data, peer_ok, seq)
                    if verdict == "nan":
                        break
                    if verdict == "ok":
                        got = values
                        break
            out = ctrl.step(0.01 * (k + 1), meas)
            assert out.shape == (N_CMD,) and np.all(np.isfinite(out))
            if tripped:
                expected = ctrl._safe()
            elif got is not None:
                expected, held, missed = got, got, 0
            else:
                missed += 1
                tripped = missed >= 3
                expected = ctrl._safe() if tripped else held
            assert np.array_equal(out, expected), (k, out, expected)
            assert (ctrl.events.tripped_at_s is not None) == tripped
        ev = ctrl.events
        assert ev.malformed + ev.wrong_peer + ev.stale + ev.non_finite + ev.timeouts >= 0
    finally:
        ctrl.close()


def test_udp_bridge_under_a_flood_from_several_clients():
    """Three other clients flood garbage (about ten datagrams per exchange each) while the
    controller answers every sample: every exchange gets its command, nothing trips, and
    the flood is counted as datagrams from unknown peers."""
    ctrl = UdpController("127.0.0.1", 0, timeout_s=1.0, max_missed=3, connect_timeout_s=5.0)
    addr = ("127.0.0.1", ctrl.port)
    stop = threading.Event()

    def flood(i):
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        rng = np.random.default_rng(i)
        while not stop.is_set():
            s.sendto(rng.bytes(int(rng.integers(0, 400))), addr)
            s.sendto(pack(CMDK, ctrl.seq + 1, 0.0, np.full(N_CMD, 1e9)), addr)
            time.sleep(0.0005)
        s.close()

    def controller(n):
        c = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        c.settimeout(5.0)
        c.sendto(pack(HELLO, 0, 0.0), addr)
        for _ in range(n):
            kind, seq, t, _ = unpack(c.recvfrom(65536)[0])
            if kind == BYE:
                break
            c.sendto(pack(CMDK, seq, t, GOOD), addr)
        c.close()

    floods = [threading.Thread(target=flood, args=(i,), daemon=True) for i in range(3)]
    ctl = threading.Thread(target=controller, args=(200,), daemon=True)
    ctl.start()
    try:
        meas = np.zeros(N_MEAS)
        first = ctrl.start(0.0, meas)
        for th in floods:
            th.start()
        outs = [ctrl.step(0.01 * k, meas) for k in range(1, 200)]
    finally:
        stop.set()
        for th in floods:
            th.join(5)
        ctl.join(5)
        ctrl.close()
    assert np.array_equal(first, GOOD) and all(np.array_equal(o, GOOD) for o in outs)
    assert ctrl.events.tripped_at_s is None and ctrl.events.timeouts == 0
    assert ctrl.events.wrong_peer > 100


# ---------------------------------------------------------------- Modbus

def _free_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


@pytest.fixture(scope="module")
def modbus():
    from wtsim.control.modbus import ModbusServer
    srv = ModbusServer("127.0.0.1", _free_port())
    srv.set_inputs(list(range(100, 100 + N_MEAS)))
    yield srv
    srv.close()


def _mbap(pdu: bytes, tid: int = 1, proto: int = 0, length: int | None = None, unit: int = 1) -> bytes:
    return struct.pack(">HHHB", tid, proto, len(pdu) + 1 if length is None else length, unit) + pdu


def _read_inputs(port: int, count: int = 8) -> list[int]:
    with socket.create_connection(("127.0.0.1", port), timeout=5.0) as s:
        s.sendall(_mbap(struct.pack(">BHH", 4, 0, count), tid=77))
        data = b""
        while len(data) < 9 + 2 * count:
            chunk = s.recv(1024)
            if not chunk:
                break
            data += chunk
    tid, _, _, _, fc, nbytes = struct.unpack(">HHHBBB", data[:9])
    assert tid == 77 and fc == 4 and nbytes == 2 * count, data
    return list(struct.unpack(f">{count}H", data[9:9 + 2 * count]))


def _writes_in_map(b: bytes) -> bool:
    """Whether random bytes happen to hold a write inside the register map (a valid request)."""
    # MBAP at j: transaction id b[j:j+2], protocol id 0 at b[j+2:j+4], function code b[j+7],
    # start address b[j+8:j+10] (below 256 covers the 16 holding registers and 64 coils)
    return any(b[j + 2:j + 4] == b"\x00\x00" and b[j + 7] in (5, 6, 15, 16) and b[j + 8] == 0
               for j in range(0, len(b) - 9))


def _frame():
    """A generated frame: random, truncated, oversized, wrong protocol id or function code,
    writes outside the register map."""
    read_ok = st.tuples(st.sampled_from([1, 2, 3, 4]), st.integers(0, 65535), st.integers(0, 2000)).map(
        lambda t: _mbap(struct.pack(">BHH", *t)))
    wrong_fc = st.tuples(st.integers(0, 255).filter(lambda f: f not in (5, 6, 15, 16)),
                         st.binary(max_size=40)).map(lambda t: _mbap(bytes([t[0]]) + t[1]))
    write_outside = st.one_of(
        st.tuples(st.integers(200, 65535), st.integers(0, 65535)).map(lambda t: _mbap(struct.pack(">BHH", 6, *t))),
        st.tuples(st.integers(200, 65535), st.integers(0, 1)).map(
            lambda t: _mbap(struct.pack(">BHH", 5, t[0], 0xFF00 * t[1]))),
        st.tuples(st.integers(200, 65000), st.integers(1, 10)).map(
            lambda t: _mbap(struct.pack(">BHHB", 16, t[0], t[1], 2 * t[1]) + b"\x00\x07" * t[1])),
        st.tuples(st.integers(200, 65000), st.integers(1, 16)).map(
            lambda t: _mbap(struct.pack(">BHHB", 15, t[0], t[1], 2) + b"\xff\xff")))
    truncated = st.tuples(st.sampled_from([3, 4, 6, 16]), st.integers(1, 11)).map(
        lambda t: _mbap(struct.pack(">BHHH", t[0], 0, 1, 1))[: t[1]])
    oversized = st.binary(min_size=260, max_size=3000).map(lambda b: _mbap(b"\x03" + b, length=len(b) + 2))
    lying_length = st.tuples(st.integers(0, 65535), st.binary(max_size=20)).map(
        lambda t: _mbap(b"\x04" + t[1], length=t[0]))
    wrong_proto = st.integers(1, 65535).map(lambda p: _mbap(struct.pack(">BHH", 4, 0, 4), proto=p))
    wrong_unit = st.integers(0, 255).map(lambda u: _mbap(struct.pack(">BHH", 4, 0, 4), unit=u))
    random = st.binary(max_size=300).filter(lambda b: not _writes_in_map(b))
    return st.one_of(random, read_ok, wrong_fc, write_outside, truncated, oversized,
                     lying_length, wrong_proto, wrong_unit)


@fuzz(60)
@given(frames=st.lists(_frame(), min_size=1, max_size=6))
def test_modbus_server_keeps_serving_under_fuzzed_frames(modbus, frames):
    holding, coils = modbus.holding(0, 16), modbus.coils(0, 64)
    for f in frames:                      # a connection each: a broken frame cannot frame the next one
        with socket.create_connection(("127.0.0.1", modbus.port), timeout=2.0) as s:
            s.settimeout(0.02)
            try:
                s.sendall(f)
                s.recv(4096)
            except (socket.timeout, ConnectionError, OSError):
                pass                      # no answer, or the server closed the connection: both fine
    assert _read_inputs(modbus.port) == list(range(100, 108))
    assert modbus.holding(0, 16) == holding and modbus.coils(0, 64) == coils
    assert modbus.alive


def test_modbus_flood_from_several_clients_keeps_valid_reads(modbus):
    """Four clients send garbage as fast as they can while a fifth reads the measurements
    twenty times: every read succeeds with the right values."""
    stop = threading.Event()

    def flood(i):
        rng = np.random.default_rng(i)
        while not stop.is_set():
            try:
                with socket.create_connection(("127.0.0.1", modbus.port), timeout=1.0) as s:
                    for _ in range(50):
                        s.sendall(rng.bytes(int(rng.integers(1, 300))))
            except OSError:
                pass

    threads = [threading.Thread(target=flood, args=(i,), daemon=True) for i in range(4)]
    for th in threads:
        th.start()
    try:
        reads = [_read_inputs(modbus.port, 4) for _ in range(20)]
    finally:
        stop.set()
        for th in threads:
            th.join(5)
    assert reads == [[100, 101, 102, 103]] * 20
