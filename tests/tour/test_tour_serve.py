"""``wtsim serve`` of the README's CLI tour with its two example clients, each a process (tour.py)."""
from __future__ import annotations

import json
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO
from tour import SERVED, _free_port, _wait_for_registers


@pytest.mark.slow
def test_tour_serve_with_the_example_clients(tmp_path):
    """``wtsim serve`` as the README starts it (ports free ones here, 50 s of real time),
    ROSCO behind the UDP bridge from ``examples/udp_rosco_client.py`` and, once the turbine
    turns, a PLC from ``examples/modbus_client.py``, each a process: the run completes, the
    PLC reads the turbine (30 reads a second apart) and its emergency stop slows the rotor."""
    serve, udp_client, plc = SERVED
    udp, mb = _free_port(socket.SOCK_DGRAM), _free_port()
    argv = [a.replace(":50000", f":{udp}").replace(":5020", f":{mb}") for a in serve]
    wtsim = str(Path(sys.executable).with_name("wtsim"))
    server = subprocess.Popen([wtsim, *argv[1:], "--tmax", "50", "--out", str(tmp_path / "serve"), "--no-plot"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=REPO)

    def client(c, port):
        return subprocess.Popen([sys.executable, c[1], "127.0.0.1", str(port)], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, cwd=REPO)

    procs = [server]
    try:
        procs.append(client(udp_client, udp))       # the simulation waits for it, after its build
        _wait_for_registers(mb, 600)
        procs.append(client(plc, mb))
        out, _ = server.communicate(timeout=400)
        assert server.returncode == 0, out
        outs = [p.communicate(timeout=60)[0] for p in procs[1:]]
    finally:
        for p in procs:
            p.kill()
    assert all(p.returncode == 0 for p in procs[1:]), outs
    speeds = [float(ln.split()[1]) for ln in outs[1].splitlines() if ln.startswith("GenSpeed")]
    assert len(speeds) == 30 and min(speeds) > 500.0           # rpm (8 m/s: 870): a producing turbine
    assert "emergency stop sent" in outs[1] and "served" in outs[0]
    s = json.loads((tmp_path / "serve" / "summary.json").read_text())
    assert s["status"] == "completed" and s["controller"].startswith("UDP bridge")
    assert s["run"]["realtime"]["enabled"] and s["run"]["modbus"] == f"127.0.0.1:{mb}"
    assert s["channels"]["SupState"]["max"] == 4                 # the PLC's emergency stop
