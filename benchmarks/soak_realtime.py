"""Real-time soak under fuzz load: ``wtsim serve`` (the hardware-in-the-loop setup: the
UDP lockstep bridge with ROSCO behind it in another process, ``examples/udp_rosco_client.py``,
and the Modbus TCP server for a PLC) paced at real time, first for an idle baseline
segment, then for the soak segment while fuzz clients flood both servers.

The flood (issue 25): several clients per server, each at ``--rate-factor`` (default 10)
times the step rate (100 Hz base step: 1000 messages/s per client), of

* UDP datagrams to the bridge's port from other peers: random bytes, truncated and
  oversized commands, wrong kinds (never HELLO, which would make a flooder the peer),
  wrong versions and magic, wrong value counts, stale and future sequence numbers,
  NaN/inf commands;
* Modbus TCP frames: random bytes, truncated frames, oversized frames, lying MBAP
  lengths, wrong protocol ids, unit ids and function codes, reads out of range and
  writes outside the register map (never a write inside it: that would command the
  turbine, e.g. stop it).

A monitor reads the input registers once a second during each segment and once more
shortly before the segment's end (the server is still up: a valid read succeeds).  Each
segment's ``summary.json`` gives the real-time figures (lateness p50/p99/max, overruns,
the stepping thread's scheduling: wtsim raises its own priority to SCHED_FIFO where
permitted, ``WTSIM_RT_PRIORITY``, see ``--rt-priority``) and the bridge's events.

    python benchmarks/soak_realtime.py --duration 7200 --idle 600          # the issue's 2 h
    python benchmarks/soak_realtime.py --duration 120 --idle 60            # a quick check

Writes ``benchmarks/soak_realtime.json`` (``--json``) and prints the criterion: no overrun
beyond the idle figures (the soak's overruns at most the idle segment's, scaled to the
soak's length), both servers up to the end (the last Modbus read answered, the UDP bridge
not tripped, ``wtsim serve`` exiting 0).  Not part of ``make test``.
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
#: messages drawn ahead per fuzz client (sent round robin)
POOL = 4096


# ---------------------------------------------------------------- traffic generators

def udp_garbage(rng: np.random.Generator, seq: int, n_cmd: int) -> bytes:
    """One fuzz datagram for the UDP bridge (test_fuzz_bridges.py's kinds, drawn with numpy)."""
    from wtsim.control.udp import BYE, CMDK, HEADER, MAGIC, MEAS, pack
    good = np.zeros(n_cmd)
    k = int(rng.integers(0, 9))
    if k == 0:                                                   # random bytes
        return rng.bytes(int(rng.integers(0, 64)))
    if k == 1:                                                   # truncated command
        return pack(CMDK, seq, 0.0, good)[: int(rng.integers(0, HEADER.size + 8 * n_cmd))]
    if k == 2:                                                   # oversized
        return pack(CMDK, seq, 0.0, good) + rng.bytes(int(rng.integers(1, 3000)))
    if k == 3:                                                   # wrong kind (never HELLO)
        return pack(int(rng.choice([MEAS, BYE, 0, 7, 65535])), seq, 0.0, good)
    if k == 4:                                                   # wrong length
        return pack(CMDK, seq, 0.0, np.ones(int(rng.integers(0, 40))))
    if k == 5:                                                   # stale / future sequence
        return pack(CMDK, seq + int(rng.choice([-3, -2, -1, 1, 2, 5])), 0.0, good)
    if k == 6:                                                   # bad magic
        return b"WTSN" + pack(CMDK, seq, 0.0, good)[4:]
    if k == 7:                                                   # bad version
        return MAGIC + struct.pack("<H", int(rng.integers(2, 9))) + pack(CMDK, seq, 0.0, good)[6:]
    values = rng.normal(0.0, 1e6, n_cmd)                         # NaN / inf values
    values[int(rng.integers(0, n_cmd))] = float(rng.choice([np.nan, np.inf, -np.inf]))
    return pack(CMDK, seq, 0.0, values)


def _mbap(pdu: bytes, tid: int = 1, proto: int = 0, length: int | None = None, unit: int = 1) -> bytes:
    return struct.pack(">HHHB", tid, proto, len(pdu) + 1 if length is None else length, unit) + pdu


def _writes_in_map(b: bytes) -> bool:
    """Whether bytes may hold a write inside the register map (test_fuzz_bridges.py's filter)."""
    return any(b[j + 2:j + 4] == b"\x00\x00" and b[j + 7] in (5, 6, 15, 16) and b[j + 8] == 0
               for j in range(0, len(b) - 9))


def modbus_garbage(rng: np.random.Generator) -> bytes:
    """One fuzz frame for the Modbus server: never a write inside the register map."""
    k = int(rng.integers(0, 9))
    tid = int(rng.integers(0, 65536))
    if k == 0:                                                   # random bytes
        while True:
            b = rng.bytes(int(rng.integers(1, 300)))
            if not _writes_in_map(b):
                return b
    if k == 1:                                                   # a read anywhere, any count
        return _mbap(struct.pack(">BHH", int(rng.integers(1, 5)), int(rng.integers(0, 65536)),
                                 int(rng.integers(0, 2001))), tid)
    if k == 2:                                                   # wrong function code
        fc = int(rng.choice([f for f in range(256) if f not in (5, 6, 15, 16)]))
        return _mbap(bytes([fc]) + rng.bytes(int(rng.integers(0, 40))), tid)
    if k == 3:                                                   # writes outside the map
        addr = int(rng.integers(200, 65000))
        return _mbap(struct.pack(">BHH", int(rng.choice([5, 6])), addr, 0), tid)
    if k == 4:                                                   # truncated
        return _mbap(struct.pack(">BHHH", int(rng.choice([3, 4, 6, 16])), 0, 1, 1), tid)[: int(rng.integers(1, 12))]
    if k == 5:                                                   # oversized
        body = rng.bytes(int(rng.integers(260, 3000)))
        return _mbap(b"\x03" + body, tid, length=len(body) + 2)
    if k == 6:                                                   # a lying length
        return _mbap(b"\x04" + rng.bytes(int(rng.integers(0, 20))), tid, length=int(rng.integers(0, 65536)))
    if k == 7:                                                   # wrong protocol id
        return _mbap(struct.pack(">BHH", 4, 0, 4), tid, proto=int(rng.integers(1, 65536)))
    return _mbap(struct.pack(">BHH", 4, 0, 4), tid, unit=int(rng.integers(0, 256)))


def _paced(rate_hz: float, stop_at: float, send) -> int:
    """Call ``send()`` at ``rate_hz`` (in bursts of a millisecond's worth) until ``stop_at``."""
    n, t0 = 0, time.monotonic()
    while True:
        now = time.monotonic()
        if now >= stop_at:
            return n
        due = int((now - t0) * rate_hz) + 1
        while n < due:
            send()
            n += 1
        time.sleep(0.001)


def udp_flooder(i: int, port: int, rate_hz: float, stop_at: float, n_cmd: int, q) -> None:
    rng = np.random.default_rng(1000 + i)
    pool = [udp_garbage(rng, seq, n_cmd) for seq in range(POOL)]   # drawn ahead: the flood costs syscalls only
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    errors = 0
    k = [0]

    def send():
        nonlocal errors
        k[0] += 1
        try:
            s.sendto(pool[k[0] % POOL], ("127.0.0.1", port))
        except OSError:
            errors += 1
    n = _paced(rate_hz, stop_at, send)
    s.close()
    q.put(("udp", i, n, errors))


def modbus_flooder(i: int, port: int, rate_hz: float, stop_at: float, q) -> None:
    """Frames on one connection until the server closes it (a broken frame may), then a new one."""
    rng = np.random.default_rng(2000 + i)
    pool = [modbus_garbage(rng) for _ in range(POOL)]
    state = {"sock": None, "reconnects": 0, "errors": 0, "k": 0}

    def send():
        if state["sock"] is None:
            try:
                state["sock"] = socket.create_connection(("127.0.0.1", port), timeout=0.5)
                state["sock"].setblocking(False)
                state["reconnects"] += 1
            except OSError:
                state["errors"] += 1
                return
        s = state["sock"]
        try:
            state["k"] += 1
            s.send(pool[state["k"] % POOL])
            try:
                while s.recv(65536):
                    pass
            except BlockingIOError:
                pass
        except OSError:
            state["errors"] += 1
            s.close()
            state["sock"] = None
    n = _paced(rate_hz, stop_at, send)
    if state["sock"] is not None:
        state["sock"].close()
    q.put(("modbus", i, n, state["errors"], state["reconnects"]))


# ---------------------------------------------------------------- monitor

def modbus_read(port: int, count: int = 8, timeout: float = 2.0) -> list[int] | None:
    """A valid read of the first input registers (function code 4), or None."""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
            s.sendall(_mbap(struct.pack(">BHH", 4, 0, count), tid=4242))
            data = b""
            while len(data) < 9 + 2 * count:
                chunk = s.recv(1024)
                if not chunk:
                    return None
                data += chunk
        tid, _, _, _, fc, nbytes = struct.unpack(">HHHBBB", data[:9])
        if tid != 4242 or fc != 4 or nbytes != 2 * count:
            return None
        return list(struct.unpack(f">{count}h", data[9:9 + 2 * count]))
    except OSError:
        return None


def free_port(kind=socket.SOCK_STREAM) -> int:
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def data_rows(out_file: Path) -> bool:
    try:
        return out_file.stat().st_size > 2000       # the header and a first block of rows
    except OSError:
        return False


# ---------------------------------------------------------------- one segment

def segment(name: str, duration: float, args, flood: bool) -> dict:
    out = Path(args.out) / name
    udp_port, mb_port = free_port(socket.SOCK_DGRAM), free_port()
    env = dict(os.environ)
    if args.rt_priority is not None:
        env["WTSIM_RT_PRIORITY"] = str(args.rt_priority)
    code = "import sys; from wtsim.cli import main; sys.argv = ['wtsim'] + sys.argv[1:]; main()"
    cmd = [sys.executable, "-c", code, "serve", "--controller", f"udp://127.0.0.1:{udp_port}",
           "--modbus", f"127.0.0.1:{mb_port}", "--tmax", f"{duration:g}", "--wind", args.wind,
           "--turbine", args.turbine, "--no-plot", "--out", str(out)]
    out.mkdir(parents=True, exist_ok=True)
    log = open(out.parent / f"{name}.serve.log", "w")
    serve = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env)
    client = subprocess.Popen([sys.executable, str(REPO / "examples" / "udp_rosco_client.py"), "127.0.0.1",
                               str(udp_port), "--connect-timeout", "600"],
                              stdout=open(out.parent / f"{name}.client.log", "w"), stderr=subprocess.STDOUT)
    res: dict = {"segment": name, "duration_s": duration, "flooded": flood, "udp_port": udp_port,
                 "modbus_port": mb_port}
    try:
        t_wait = time.monotonic() + 900
        while not data_rows(out / "wtsim.out"):     # the plant compiled, ROSCO connected, stepping
            if serve.poll() is not None or time.monotonic() > t_wait:
                raise SystemExit(f"{name}: wtsim serve ended or did not start: "
                                 f"{(out.parent / f'{name}.serve.log').read_text()[-2000:]}")
            time.sleep(0.2)
        t_start = time.monotonic()
        t_end = t_start + duration
        procs, q = [], mp.Queue()
        if flood:
            from wtsim.control.interface import N_CMD
            rate = args.rate_factor * 100.0                     # the 0.01 s base step
            stop_at = t_end - 5.0
            for i in range(args.clients):
                if args.flood in ("both", "udp"):
                    procs.append(mp.Process(target=udp_flooder, args=(i, udp_port, rate, stop_at, N_CMD, q),
                                            daemon=True))
                if args.flood in ("both", "modbus"):
                    procs.append(mp.Process(target=modbus_flooder, args=(i, mb_port, rate, stop_at, q),
                                            daemon=True))
            for p in procs:
                p.start()
        reads_ok = reads_failed = 0
        failed_at: list[float] = []
        last_read = None
        while time.monotonic() < t_end - 3.0 and serve.poll() is None:
            r = modbus_read(mb_port)
            if r is None:
                reads_failed += 1
                if len(failed_at) < 50:
                    failed_at.append(round(time.monotonic() - t_start, 1))
            else:
                reads_ok += 1
            time.sleep(1.0)
        for p in procs:
            p.join(30)
        final = modbus_read(mb_port, timeout=5.0)         # the server still up near the end
        last_read = final
        sent = {"udp": [], "modbus": []}
        while not q.empty():
            item = q.get()
            sent[item[0]].append(item[2:])
        rc = serve.wait(duration + 600)
        client.wait(60)
    finally:
        for p in (serve, client):
            if p.poll() is None:
                p.kill()
                p.wait()
        log.close()
    s = json.loads((out / "summary.json").read_text())
    rt = s.get("realtime", {})
    res.update({
        "exit_code": rc, "status": s.get("status"),
        "realtime": {k: rt.get(k) for k in ("lateness_p50_ms", "lateness_p99_ms", "lateness_max_ms", "overruns",
                                            "overrun_at_s", "cpu_load", "wall_time_s", "scheduling") if k in rt},
        "controller_events": s.get("controller_events"),
        "modbus_reads_ok": reads_ok, "modbus_reads_failed": reads_failed,
        "modbus_read_failed_at_s": failed_at,           # wall seconds from the first rows (2 s timeout each)
        "final_modbus_read_ok": last_read is not None, "final_modbus_read": last_read,
    })
    if flood:
        wall = max(duration - 5.0, 1.0)
        res["flood"] = {"servers": args.flood, "clients_per_server": args.clients,
                        "rate_per_client_hz": args.rate_factor * 100.0,
                        "udp_datagrams_sent": int(sum(x[0] for x in sent["udp"])),
                        "udp_send_errors": int(sum(x[1] for x in sent["udp"])),
                        "modbus_frames_sent": int(sum(x[0] for x in sent["modbus"])),
                        "modbus_errors": int(sum(x[1] for x in sent["modbus"])),
                        "modbus_connections": int(sum(x[2] for x in sent["modbus"]))}
        res["flood"]["achieved_rate_per_client_hz"] = round(
            (res["flood"]["udp_datagrams_sent"] + res["flood"]["modbus_frames_sent"])
            / ((2 if args.flood == "both" else 1) * args.clients * wall), 1)
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=7200.0, help="soak segment under the flood [s]")
    ap.add_argument("--idle", type=float, default=600.0, help="idle baseline segment before it [s]")
    ap.add_argument("--clients", type=int, default=3, help="fuzz clients per server")
    ap.add_argument("--rate-factor", type=float, default=10.0, help="messages per client per base step")
    ap.add_argument("--flood", choices=("both", "udp", "modbus"), default="both",
                    help="which servers the fuzz clients flood (udp, modbus: to tell their loads apart)")
    ap.add_argument("--wind", default="turbulent:12,B,seed=3", help="wind of both segments")
    ap.add_argument("--turbine", default="nrel5mw")
    ap.add_argument("--rt-priority", type=int, default=None,
                    help="SCHED_FIFO priority of the stepping thread (WTSIM_RT_PRIORITY; 0: none) "
                         "[default: wtsim's own]")
    ap.add_argument("--out", type=Path, default=REPO / "runs" / "soak_realtime")
    ap.add_argument("--json", type=Path, default=REPO / "benchmarks" / "soak_realtime.json")
    a = ap.parse_args()
    t0 = time.time()
    idle = segment("idle", a.idle, a, flood=False) if a.idle > 0 else {
        "segment": "idle", "duration_s": 0.0, "skipped": True, "realtime": {"overruns": 0}, "exit_code": 0,
        "final_modbus_read_ok": True}
    print(json.dumps(idle, indent=1), flush=True)
    soak = segment("flood", a.duration, a, flood=True)
    print(json.dumps(soak, indent=1), flush=True)
    i_ov, f_ov = idle["realtime"].get("overruns", 0), soak["realtime"].get("overruns", 0)
    allowed = math.ceil(i_ov * a.duration / a.idle) if a.idle > 0 else 0
    ev = soak.get("controller_events") or {}
    checks = {
        "overruns_within_idle_figure": f_ov <= allowed,
        "modbus_up_to_the_end": soak["final_modbus_read_ok"] and idle["final_modbus_read_ok"],
        "udp_bridge_not_tripped": ev.get("tripped_at_s") is None,
        "serve_completed": soak["exit_code"] == 0 and soak["status"] == "completed" and idle["exit_code"] == 0,
    }
    result = {
        "what": "wtsim serve (UDP bridge + ROSCO client, Modbus server) in real time: idle baseline, then a "
                "fuzz flood of both servers (benchmarks/soak_realtime.py)",
        "started": time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(t0)),
        "host": {"cpus": os.cpu_count(), "platform": sys.platform},
        "priority": ("wtsim's own (SCHED_FIFO where permitted; see realtime.scheduling)"
                     if a.rt_priority is None else f"WTSIM_RT_PRIORITY={a.rt_priority}"),
        "idle": idle, "flood": soak,
        "criterion": f"soak overruns <= idle overruns scaled to the soak's length ({allowed}); both servers up "
                     "to the end",
        "checks": checks, "pass": all(checks.values()),
    }
    a.json.write_text(json.dumps(result, indent=1) + "\n")
    ri, rf = idle["realtime"], soak["realtime"]
    print(f"idle  {a.idle:g} s: lateness p50 {ri.get('lateness_p50_ms')} ms, p99 {ri.get('lateness_p99_ms')} ms, "
          f"max {ri.get('lateness_max_ms')} ms, overruns {i_ov}")
    print(f"flood {a.duration:g} s: lateness p50 {rf.get('lateness_p50_ms')} ms, p99 {rf.get('lateness_p99_ms')} ms, "
          f"max {rf.get('lateness_max_ms')} ms, overruns {f_ov}; bridge events {ev}")
    print(f"criterion: no overrun beyond the idle figures ({f_ov} <= {allowed}) and the servers up: "
          f"{'PASS' if result['pass'] else 'FAIL'} {checks}")
    print(f"written {a.json}")
    sys.exit(0 if result["pass"] else 1)


if __name__ == "__main__":
    main()
