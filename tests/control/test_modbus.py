"""Modbus TCP server: a pymodbus client on 127.0.0.1 reads measurements and sends
an operator command while the simulation runs in real time."""
from __future__ import annotations

import socket
import threading
import time

import numpy as np
import pytest

from conftest import make_run
from wtsim.control.modbus import RES_VECTOR, decode, encode, register_table
from wtsim.session import simulate


def _free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def test_register_codec_and_table():
    v = np.array([122.9, -1.5, 0.1, 0.2, 0.3] + [0.0] * 16)
    back = decode(encode(v))
    assert np.all(np.abs(back - v) <= RES_VECTOR / 2 + 1e-12)
    rows = register_table()
    assert rows[0][:2] == (0, "meas_gen_speed_rad_s") and len(rows) == 21
    sat = decode(encode(np.full(21, 1e9)))
    assert np.allclose(sat, 32767 * RES_VECTOR)


def test_plc_reads_speed_and_commands_emergency_stop(nrel5mw, tmp_path):
    from pymodbus.client import ModbusTcpClient

    port = _free_port()
    box = {}

    def run():
        box["res"] = simulate(make_run(controller="builtin", wind="16", tmax=6.0, realtime=True, modbus=f"127.0.0.1:{port}"), tmp_path, turbine=nrel5mw)

    th = threading.Thread(target=run)
    th.start()
    try:
        client = ModbusTcpClient("127.0.0.1", port=port, timeout=2)
        for _ in range(100):
            if client.connect():
                break
            time.sleep(0.1)
        # the registers fill once the simulation runs (after its diagram is compiled)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            rr = client.read_input_registers(0, count=21, device_id=1)
            assert not rr.isError()
            meas = decode(rr.registers)
            if meas[8] > 0:
                break
            time.sleep(0.05)
        time.sleep(0.5)
        meas = decode(client.read_input_registers(0, count=21, device_id=1).registers)
        assert meas[0] == pytest.approx(122.91, abs=0.5)          # generator speed, rad/s
        assert meas[8] == pytest.approx(16.0, abs=0.01)           # wind speed
        wr = client.write_register(0, 3, device_id=1)             # emergency stop
        assert not wr.isError()
        t_cmd = time.monotonic()
        client.close()
    finally:
        th.join(30)
    res = box["res"]
    st = res.channel("SupState")
    t = res.channel("Time")
    assert st[0] == 2 and st[-1] == 4
    t_switch = t[np.argmax(st == 4)]
    # the write came 0.5 s of wall time after the registers first filled; paced at real
    # time the simulation was then about 0.5 s in, a little less when the machine is loaded
    # (seen: 0.47 s with two test workers) -- the stop acted on the PLC's command, not before
    assert 0.3 < t_switch < 5.0
    assert res.channel("GenTqCom")[st == 4].max() == 0.0


@pytest.mark.slow
def test_plc_switches_yaw_brake_pump_off_and_pressure_falls(nrel5mw, tmp_path):
    """With the devices in the plant: the PLC reads the generator speed, takes over the
    auxiliaries (coil 0), leaves the yaw brake pump off and sees the yaw brake pressure
    fall below the level at which the default logic would have restarted the pump."""
    from pymodbus.client import ModbusTcpClient
    from wtsim.control.modbus import device_resolution, register_table
    from wtsim.devices.auxiliary_logic import COMMANDS_AUX
    from wtsim.devices.sensor_models import sensor_bank

    dev = sensor_bank("probe", nrel5mw.process.sensors, 0.01).outputs
    table = register_table(dev)
    addr = {(n, e): a for a, n, e, _, _ in table}
    res = np.array([r for *_, r in table])
    a_p = addr[("meas_yaw_brake_pressure_pa", 0)]
    port = _free_port()
    box = {}
    th = threading.Thread(target=lambda: box.update(res=simulate(make_run(controller="builtin", wind="11.4", tmax=40.0, realtime=True, devices=True, modbus=f"127.0.0.1:{port}"), tmp_path, turbine=nrel5mw)))
    th.start()
    try:
        client = ModbusTcpClient("127.0.0.1", port=port, timeout=2)
        for _ in range(200):
            if client.connect():
                break
            time.sleep(0.1)
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            regs = client.read_input_registers(0, count=len(table), device_id=1).registers
            if regs[8] != 0:
                break
            time.sleep(0.05)
        meas = decode(regs, res)
        assert meas[0] == pytest.approx(121.0, abs=3.0)              # generator speed, rad/s
        # PLC in charge: everything on as the default logic would have it, but the yaw pump off
        coils = {"gbx_oil_pump_on": 1, "gbx_oil_pump_high": 0, "gen_water_pump_on": 1, "yaw_pump_on": 0,
                 "yaw_brake_release": 0, "yaw_motor_cw": 0, "yaw_motor_ccw": 0, "brake_pump_on": 1}
        values = [True] + [bool(coils[s.name]) for s in COMMANDS_AUX if s.name in coils] + [True] * 3
        assert not client.write_coils(0, values, device_id=1).isError()
        p_first = decode(client.read_input_registers(0, count=len(table), device_id=1).registers, res)[a_p]
        client.close()
    finally:
        th.join(120)
    r = box["res"]
    p = r.channel("YawBrP")
    t = r.channel("Time")
    late = t > t[-1] - 15.0
    assert np.all(np.diff(p[late]) <= 1e-9)                          # the pump stays off: pressure falls
    assert p[-1] < p_first / 1e5 - 3.0
    assert p[-1] < 140.0 or p[late].min() < p[late].max() - 3.0


def test_server_runs_in_its_own_process_and_goes_with_a_killed_simulator(tmp_path):
    """The server answers from its own process (registers shared through memory, written
    and read back across the two processes), and when the simulator is killed (SIGKILL) its
    server process ends and removes the shared file: nothing is left listening."""
    import os
    import signal
    import subprocess
    import sys
    from pathlib import Path

    from pymodbus.client import ModbusTcpClient

    port = _free_port()
    code = ("import sys, time\n"
            "from wtsim.control.modbus import ModbusServer\n"
            f"s = ModbusServer('127.0.0.1', {port}, n_inputs=4)\n"
            "s.set_inputs([11, 22, 33, 44])\n"
            "print(s._proc.pid, s._regs.path, flush=True)\n"
            "while s.holding(0)[0] != 7: time.sleep(0.01)\n"
            "print('seen', s.coils(0, 3), flush=True)\n"
            "time.sleep(600)\n")
    sim = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        pid, shm = sim.stdout.readline().split()
        assert int(pid) != sim.pid
        c = ModbusTcpClient("127.0.0.1", port=port, timeout=5)
        assert c.connect()
        assert c.read_input_registers(0, count=4, device_id=1).registers == [11, 22, 33, 44]
        assert not c.write_coils(1, [True, True], device_id=1).isError()
        assert not c.write_register(0, 7, device_id=1).isError()
        assert sim.stdout.readline().strip() == "seen [False, True, True]"
        c.close()
        os.kill(sim.pid, signal.SIGKILL)
        sim.wait(10)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and (Path(f"/proc/{pid}").exists() or Path(shm).exists()):
            time.sleep(0.05)
        assert not Path(shm).exists()
        assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text()
        with socket.socket() as s:
            assert s.connect_ex(("127.0.0.1", port)) != 0          # nothing listens any more
    finally:
        if sim.poll() is None:
            sim.kill()
