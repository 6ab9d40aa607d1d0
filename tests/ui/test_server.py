"""The operator view's server and websocket without a browser: a malformed command is
rejected and the run goes on; a command acts at the next step and the session replays from
its summary.json; a fault injected now is the scenario fault at that time; a yaw target
(an ideal yaw without the devices, the yaw drives with them) and a change of a turbulent
wind replay the same; the view of a finished run gives wtsim.out's values at t; the
channel to the server process (a shared-memory ring, a socket of JSON lines) never blocks
the run."""
from __future__ import annotations

import json
import threading
import time
import urllib.request

import numpy as np
import pytest
from websockets.sync.client import connect

from wtsim.errors import ConfigError
from wtsim.io.outfile import read_out
from wtsim.model.run import load_run, run_from_options
from wtsim.session import simulate
from wtsim.ui.bridge import OUT_LIMIT, LineChannel, SampleRing
from wtsim.ui.operator import LiveOperator
from wtsim.ui.server import UiServer, parse_ui_address
from wtsim.ui.view import RunView


def _recv_until(ws, pred, limit=400, timeout=30):
    for _ in range(limit):
        m = json.loads(ws.recv(timeout=timeout))
        if pred(m):
            return m
    raise AssertionError("no such message")


def _live(tmp_path, **opts):
    run = run_from_options({"controller": "builtin", "wind": "11.4", "tmax": 20.0, "plot": False, **opts})
    op = LiveOperator(speed=None, paused=True)
    srv = UiServer(op, "127.0.0.1", 0)
    box = {}
    th = threading.Thread(target=lambda: box.setdefault("res", simulate(run, tmp_path / "live", operator=op)))
    th.start()
    return op, srv, th, box


def test_commands_rejected_applied_and_replayed(tmp_path):
    op, srv, th, box = _live(tmp_path)
    try:
        with connect(f"ws://127.0.0.1:{srv.port}/ws") as ws:
            meta = _recv_until(ws, lambda m: m["type"] == "meta", timeout=600)  # the first compile
            assert "RotSpeed" in meta["keys"] and meta["mode"] == "live"
            bad = ["not json", json.dumps([1, 2]), json.dumps({"cmd": "explode"}),
                   json.dumps({"cmd": "fault", "fault": {"kind": "pitch_stuck"}}),
                   json.dumps({"cmd": "wind", "wind": {"mean": "fast"}}),
                   json.dumps({"cmd": "speed", "value": 3}),
                   json.dumps({"cmd": "fault", "fault": {"kind": "pump_failure", "device": "gearbox_oil_pump"}})]
            for text in bad:
                ws.send(text)
                r = _recv_until(ws, lambda m: m["type"] == "reply")
                assert r["ok"] is False and r["message"], text
            ws.send(json.dumps({"cmd": "step", "n": 250}))
            assert _recv_until(ws, lambda m: m["type"] == "reply")["ok"]
            while op.sim is None or op.sim.k < 250:
                time.sleep(0.05)
            k = op.sim.k                                  # paused here: the command acts at step k
            assert k == 250
            ws.send(json.dumps({"cmd": "emergency_stop", "id": 7}))
            assert _recv_until(ws, lambda m: m["type"] == "reply")["message"].endswith("next step")
            ws.send(json.dumps({"cmd": "fault", "fault": {"kind": "sensor_offset", "signal": "meas_hub_wind_speed_m_s",
                                                           "value": 1.5}}))
            ws.send(json.dumps({"cmd": "step", "n": 1}))
            applied = _recv_until(ws, lambda m: m["type"] == "reply" and m.get("id") == 7 and m.get("t") is not None)
            assert applied["ok"] and applied["t"] == pytest.approx(2.5)
            ws.send(json.dumps({"cmd": "speed", "value": "max"}))
            ws.send(json.dumps({"cmd": "resume"}))
            th.join(120)
    finally:
        srv.close()
    res = box["res"]
    assert res.status == "completed" and res.sim_time_s == pytest.approx(20.0)
    t, st = res.channel("Time"), res.channel("SupState")
    i = int(np.flatnonzero(np.isclose(t, 2.5))[0])
    assert st[i - 1] == 2 and st[i] == 2 and st[i + 1] == 4       # the update of step k (t = 2.5 s)
    pitch = res.channel("BldPitch1")
    assert pitch[-1] > pitch[i] + 80.0 and res.channel("RotSpeed")[-1] < 0.5 * res.channel("RotSpeed")[i]
    s = res.summary
    assert [a["action"] for a in s["operator"]["actions"]] == ["emergency_stop", "fault"]
    assert s["run"]["commands"] == [{"at_s": 2.5, "command": "emergency_stop"}]
    assert s["run"]["faults"][0]["kind"] == "sensor_offset" and s["run"]["faults"][0]["at_s"] == 251 * 0.01
    assert any(e["text"] == "state emergency stop" and e["t"] == pytest.approx(2.51)
               for e in s["operator"]["events"])
    # the session repeats from its summary.json: the same outputs
    again = simulate(load_run(res.summary_file), tmp_path / "again")
    a, b = read_out(res.out_file)[2], read_out(again.out_file)[2]
    assert a.shape == b.shape and np.array_equal(a, b)


def _step_to(ws, op, k):
    ws.send(json.dumps({"cmd": "step", "n": k - (op.sim.k if op.sim is not None else 0)}))
    assert _recv_until(ws, lambda m: m["type"] == "reply")["ok"]
    while op.sim is None or op.sim.k < k:
        time.sleep(0.05)
    assert op.sim.k == k


def _applied(ws, mid):
    r = _recv_until(ws, lambda m: m["type"] == "reply" and m.get("id") == mid and m.get("t") is not None)
    assert r["ok"], r
    return r


def _replays(res, tmp_path):
    again = simulate(load_run(res.summary_file), tmp_path / "again")
    a, b = read_out(res.out_file)[2], read_out(again.out_file)[2]
    assert again.status == "completed" and a.shape == b.shape and np.array_equal(a, b)
    return again


def test_yaw_without_devices_is_an_ideal_yaw_and_replays(tmp_path):
    op, srv, th, box = _live(tmp_path)
    try:
        with connect(f"ws://127.0.0.1:{srv.port}/ws") as ws:
            meta = _recv_until(ws, lambda m: m["type"] == "meta", timeout=600)
            assert meta["yaw"] == "ideal"
            for bad in ({"cmd": "yaw"}, {"cmd": "yaw", "value": 200}, {"cmd": "yaw", "value": "left"},
                        {"cmd": "yaw", "value": True}, {"cmd": "yaw_auto"}):
                ws.send(json.dumps(bad))
                r = _recv_until(ws, lambda m: m["type"] == "reply")
                assert r["ok"] is False and r["message"].startswith("yaw"), (bad, r)
            _step_to(ws, op, 300)
            ws.send(json.dumps({"cmd": "yaw", "value": 12.5, "id": 3}))
            ws.send(json.dumps({"cmd": "step", "n": 1}))
            assert _applied(ws, 3)["t"] == pytest.approx(3.0)
            ws.send(json.dumps({"cmd": "speed", "value": "max"}))
            ws.send(json.dumps({"cmd": "resume"}))
            th.join(120)
    finally:
        srv.close()
    res = box["res"]
    assert res.status == "completed"
    t, yaw = res.channel("Time"), res.channel("NacYaw")
    assert np.all(yaw[t < 3.0 - 1e-9] == 0.0) and np.allclose(yaw[t > 3.0 + 1e-9], 12.5)
    s = res.summary
    assert [a["action"] for a in s["operator"]["actions"]] == ["yaw"]
    assert s["run"]["commands"] == [{"at_s": 3.0, "command": "yaw", "value": 12.5}]
    again = _replays(res, tmp_path)
    assert again.summary["operator"]["actions"][0]["scheduled"] is True


@pytest.mark.slow
def test_yaw_drive_and_turbulent_wind_change_replay(tmp_path):
    op, srv, th, box = _live(tmp_path, devices=True, wind="turbulent:12,B", tmax=60.0)
    try:
        with connect(f"ws://127.0.0.1:{srv.port}/ws") as ws:
            meta = _recv_until(ws, lambda m: m["type"] == "meta", timeout=900)
            assert meta["yaw"] == "drive" and meta["wind"] == {"kind": "blade", "turbulent": True}
            _step_to(ws, op, 100)
            ws.send(json.dumps({"cmd": "yaw", "value": 6.0, "id": 1}))
            ws.send(json.dumps({"cmd": "wind", "wind": {"mean": 9.0}, "id": 2}))
            ws.send(json.dumps({"cmd": "step", "n": 1}))
            assert _applied(ws, 1)["t"] == pytest.approx(1.0) and _applied(ws, 2)["t"] == pytest.approx(1.0)
            _step_to(ws, op, 2000)
            ws.send(json.dumps({"cmd": "wind", "wind": {"gust": 3.0}, "id": 3}))
            ws.send(json.dumps({"cmd": "wind", "wind": {"turbulence": False}, "id": 4}))
            ws.send(json.dumps({"cmd": "step", "n": 1}))
            _applied(ws, 3), _applied(ws, 4)
            ws.send(json.dumps({"cmd": "speed", "value": "max"}))
            ws.send(json.dumps({"cmd": "resume"}))
            th.join(300)
    finally:
        srv.close()
    res = box["res"]
    assert res.status == "completed"
    t, yaw, wind = res.channel("Time"), res.channel("NacYaw"), res.channel("Wind1VelX")
    assert np.all(yaw[t <= 1.0] == 0.0)
    assert abs(yaw[-1] - 6.0) < 1.0 and np.all(yaw <= 6.0 + 1.0)      # to the target, within the stop band
    assert np.all(np.diff(yaw[t >= 1.0]) >= -1e-9)                    # clockwise only, then held
    s = res.summary
    assert [(c["command"], c.get("value")) for c in s["run"]["commands"]] == [
        ("yaw", 6.0), ("wind_mean", 9.0), ("wind_gust", 3.0), ("turbulence", 0.0)]
    assert s["operator"]["replayable"] is True
    late = (t > 40.0) & (t < 58.0)                                     # after the gust: 9 m/s, no turbulence
    assert np.allclose(wind[late], wind[late][0]) and 8.0 < wind[late][0] < 10.0
    _replays(res, tmp_path)


def test_bridge_ring_and_channel_never_block(tmp_path):
    ring = SampleRing(3, rows=8)
    try:
        other = SampleRing.attach(ring.path)
        for i in range(5):
            ring.write(np.array([0.1 * i, i, -i]))
        rows, k = other.read(0)
        assert k == 5 and rows[:, 1].tolist() == [0, 1, 2, 3, 4]
        for i in range(5, 20):
            ring.write(np.array([0.1 * i, i, -i]))
        rows, k = other.read(5)                       # 15 written since, 8 kept: the oldest 8 of them lost
        assert k == 20 and rows[:, 1].tolist() == list(range(13, 20))
        other.close()
    finally:
        ring.close()
    import socket
    a, b = socket.socketpair()
    run_side, server_side = LineChannel(a, blocking=False), LineChannel(b, blocking=True)
    for i in range(20000):                            # nobody reads: send returns, the lines wait (bounded)
        run_side.send({"type": "status", "i": i, "pad": "x" * 200})
    assert 0 < len(run_side._out) <= OUT_LIMIT
    assert server_side.recv() == {"type": "status", "i": 0, "pad": "x" * 200}
    server_side.send({"op": "msg", "msg": {"cmd": "start"}})
    for _ in range(100):
        got = run_side.poll()
        if got:
            break
        time.sleep(0.01)
    assert got == [{"op": "msg", "msg": {"cmd": "start"}}]
    run_side.close(), server_side.close()


def test_view_of_finished_run_gives_out_file_values(tmp_path):
    run = run_from_options({"controller": "builtin", "wind": "step:8,14@5", "tmax": 12.0, "plot": False})
    res = simulate(run, tmp_path / "done")
    view = RunView(tmp_path / "done")
    srv = UiServer(view, "127.0.0.1", 0)
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}/api/at?t=9&window=5") as r:
            d = json.loads(r.read())
        with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}/plotly.min.js") as r:
            assert len(r.read()) > 1_000_000
        with urllib.request.urlopen(f"http://127.0.0.1:{srv.port}/") as r:
            assert b"/plotly.min.js" in r.read()
    finally:
        srv.close()
    names, _, data = read_out(res.out_file)
    row = int(np.flatnonzero(np.isclose(data[:, 0], 9.0))[0])
    assert d["t"] == 9.0 and d["values"] == data[row, 1:].tolist()
    assert d["trend"]["t"][-1] == 9.0 and d["trend"]["t"][0] == pytest.approx(4.0)


def test_addresses_and_bad_view_folder(tmp_path):
    assert parse_ui_address(None, False) == ("127.0.0.1", 8050)
    assert parse_ui_address("127.0.0.1:9000", False) == ("127.0.0.1", 9000)
    with pytest.raises(ConfigError, match="--allow-remote"):
        parse_ui_address("0.0.0.0:8050", False)
    assert parse_ui_address("0.0.0.0:8050", True) == ("0.0.0.0", 8050)
    with pytest.raises(ConfigError, match="HOST:PORT"):
        parse_ui_address("here:port", False)
    with pytest.raises(ConfigError, match="wtsim.out"):
        RunView(tmp_path)


@pytest.mark.parametrize("args, needle", [
    (["view", "{tmp}"], "expected a run folder with wtsim.out"),
    (["run", "--controller", "builtin", "--tmax", "1", "--ui", "0.0.0.0:8050", "--out", "{tmp}/o"], "--allow-remote"),
    (["run", "--controller", "builtin", "--tmax", "1", "--ui", "nowhere", "--out", "{tmp}/o"], "HOST:PORT"),
])
def test_cli_bad_ui_input_is_one_line_exit_2(tmp_path, args, needle):
    from typer.testing import CliRunner
    from wtsim.cli import app
    r = CliRunner().invoke(app, [a.replace("{tmp}", str(tmp_path)) for a in args])
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert r.exit_code == 2 and len(lines) == 1 and lines[0].startswith("error:") and needle in lines[0], r.output


def test_bare_ui_gets_the_default_address():
    from wtsim.cli import _bare_ui
    argv = ["wtsim", "run", "--ui", "--wind", "8"]
    _bare_ui(argv)
    assert argv == ["wtsim", "run", "--ui", "127.0.0.1:8050", "--wind", "8"]
    argv = ["wtsim", "serve", "--ui"]
    _bare_ui(argv)
    assert argv[-1] == "127.0.0.1:8050"
    argv = ["wtsim", "run", "--ui", "127.0.0.1:9000"]
    _bare_ui(argv)
    assert argv == ["wtsim", "run", "--ui", "127.0.0.1:9000"]


@pytest.mark.parametrize("command, needle", [
    ("{at_s: 1, command: yaw_auto}", "yaw_auto at 1 s: yaw_auto: this plant has no yaw drive"),
    ("{at_s: 1, command: yaw, value: 400}", "yaw needs value: nacelle yaw target [deg] in -180..180"),
    ("{at_s: 1, command: turbulence, value: 0}", "this run's wind has no turbulence to switch"),
])
def test_scenario_operator_commands_checked_one_line_exit_2(tmp_path, command, needle):
    from typer.testing import CliRunner
    from wtsim.cli import app
    scen = tmp_path / "s.yaml"
    scen.write_text(f"controller: builtin\nduration_s: 2\nwind: {{spec: '11.4'}}\ncommands:\n  - {command}\n")
    r = CliRunner().invoke(app, ["run", str(scen), "--no-plot", "--out", str(tmp_path / "o")])
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert r.exit_code == 2 and len(lines) == 1 and lines[0].startswith("error:") and "s.yaml" in lines[0] \
        and needle in lines[0], \
        r.output
