"""UDP lockstep bridge: protocol codec, closed loop through a separate process,
and robustness against malformed, late, NaN and missing commands."""
from __future__ import annotations

import socket
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from conftest import make_run
from wtsim.control.interface import CMD, N_CMD, N_MEAS
from wtsim.control.udp import CMDK, HELLO, MEAS, BYE, UdpControllerClient, pack, unpack
from wtsim.errors import ConfigError
from wtsim.model.plant import build_plant
from wtsim.session import simulate

REPO = Path(__file__).resolve().parents[2]


def _free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def test_codec_roundtrip_and_errors():
    v = np.arange(N_MEAS, dtype=float) * 0.5
    kind, seq, t, w = unpack(pack(MEAS, 7, 1.25, v))
    assert (kind, seq, t) == (MEAS, 7, 1.25) and np.array_equal(v, w)
    d = pack(CMDK, 1, 0.0, np.zeros(N_CMD))
    with pytest.raises(ValueError, match="shorter than"):
        unpack(d[:10])
    with pytest.raises(ValueError, match="announces"):
        unpack(d[:-8])
    with pytest.raises(ValueError, match="magic"):
        unpack(b"XXXX" + d[4:])


def test_remote_bind_needs_flag(nrel5mw, tmp_path):
    from wtsim.external.wind import wind_params_from_spec
    with pytest.raises(ConfigError, match="--allow-remote"):
        build_plant(nrel5mw, make_run(wind="10", controller="udp://10.1.2.3:5000"), run_dir=tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("wind", [8.0, 16.0])
def test_rosco_through_bridge_matches_in_process(wind, nrel5mw, tmp_path):
    port = _free_port()
    # a fresh clone compiles the plant before the first sample: give the client time for it
    client = subprocess.Popen([sys.executable, str(REPO / "examples" / "udp_rosco_client.py"),
                               "127.0.0.1", str(port), "--connect-timeout", "600"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        a = simulate(make_run(controller=f"udp://127.0.0.1:{port}", wind=str(wind), tmax=150.0, stats_from=100.0), tmp_path / "udp", turbine=nrel5mw)
    finally:
        out, err = client.communicate(timeout=60)
    assert client.returncode == 0, err.decode()
    b = simulate(make_run(controller="rosco", wind=str(wind), tmax=150.0, stats_from=100.0), tmp_path / "dll", turbine=nrel5mw)
    assert a.status == "completed" and a.summary["controller_events"]["timeouts"] == 0
    for ch in ("RotSpeed", "GenPwr", "BldPitch1"):
        ma, mb = a.summary["channels"][ch]["mean"], b.summary["channels"][ch]["mean"]
        assert ma == pytest.approx(mb, rel=0.005, abs=0.01), ch


def _misbehaving_client(port, done):
    """Answers 20 samples correctly (torque 40 kN m, pitch 0.1 rad), mixing in a malformed
    datagram, a wrong-length CMD, a stale sequence number and a NaN command, then goes silent."""
    c = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    c.settimeout(0.2)
    good = np.zeros(N_CMD)
    good[CMD["gen_torque_demand_n_m"]] = 40000.0
    good[CMD["pitch_demand_rad"]] = 0.1
    good[CMD["gen_contactor"]] = 1.0
    n = 0
    while not done.is_set():
        if n == 0:
            c.sendto(pack(HELLO, 0, 0.0), ("127.0.0.1", port))
        try:
            data, addr = c.recvfrom(65536)
        except socket.timeout:
            continue
        kind, seq, t, _ = unpack(data)
        if kind == BYE:
            break
        n += 1
        if n > 20:
            continue                                         # stops answering
        if n == 5:
            c.sendto(b"garbage", addr)
        if n == 6:
            c.sendto(pack(CMDK, seq, t, np.zeros(3)), addr)  # wrong length
        if n == 7:
            c.sendto(pack(CMDK, seq - 1, t, good), addr)     # stale
        if n == 8:
            bad = good.copy()
            bad[0] = np.nan
            c.sendto(pack(CMDK, seq, t, bad), addr)          # NaN -> held
            continue
        c.sendto(pack(CMDK, seq, t, good), addr)
    c.close()


def test_bridge_faults_are_logged_held_and_trip(nrel5mw, tmp_path):
    port = _free_port()
    done = threading.Event()
    th = threading.Thread(target=_misbehaving_client, args=(port, done), daemon=True)
    th.start()
    try:
        res = simulate(make_run(controller=f"udp://127.0.0.1:{port}", wind="12", tmax=3.0, controller_dt=0.05), tmp_path, turbine=nrel5mw)
    finally:
        done.set()
        th.join(5)
    ev = res.summary["controller_events"]
    assert res.status == "completed"
    assert ev["malformed"] >= 2 and ev["stale"] >= 1 and ev["non_finite"] == 1
    assert ev["timeouts"] == 5 and ev["tripped_at_s"] == pytest.approx(20 * 0.05 + 4 * 0.05)
    log = (tmp_path / "controller_events.log").read_text()
    assert "TRIP" in log and "NaN" in log and "stale" in log
    # after the trip: torque command 0, pitch commanded to feather, outputs kept to the end
    t = res.channel("Time")
    after = t > ev["tripped_at_s"] + 0.1
    assert np.all(res.channel("GenTqCom")[after] == 0.0)
    assert np.all(res.channel("BlPitchCom1")[after] == pytest.approx(90.0))
    assert t[-1] == pytest.approx(2.99)
