"""Modbus TCP server for PLC-based supervisory controllers (pymodbus).

The simulated turbine is a Modbus TCP server (device id 1).  It serves:

* **Input registers** (function code 4): every measurement of the controller I/O
  map, one register per element in table order, as a signed 16-bit integer,
  ``raw = round(value / resolution)``, saturated to -32768..32767.  The
  resolution per signal is in :data:`RESOLUTION`; ``docs/modbus.md`` is
  generated from it.  More measurements (pressures, temperatures, ...) follow
  when the peripheral devices join the plant.
* **Holding registers** (function codes 3/6/16): register 0 is the *operator
  command* (1 start, 2 normal stop, 3 emergency stop, 4 reset).  It is edge
  triggered: the supervisor acts when the value changes to a non-zero code.
* **Coils** (function codes 1/5/15), with the peripheral devices in the plant
  (``--devices``): coil 0 hands the auxiliaries to the PLC (1) or leaves them to
  the built-in default logic (0); coils 1.. are the auxiliary commands in the
  order of :data:`wtsim.devices.auxiliary_logic.COMMANDS_AUX` (pump contactors,
  yaw brake valve, yaw motors, pitch drive enables).  The device measurements
  (pressures, flows, temperatures, motor currents) follow the controller
  measurements in the input registers.

The server runs in a process of its own (:mod:`wtsim.control.modbus_server`), the
registers shared with the simulation through memory, so that the network side never
holds the stepping process's interpreter lock.  The registers are refreshed at the
bridge's interval (default 0.05 s, 20 Hz).
That is the usual 10–50 Hz of a PLC's fieldbus cycle.  Writes are read back at
the same instants.  The server binds to 127.0.0.1 unless binding elsewhere is
explicitly allowed.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from wtsim.control.baseline import baseline_output
from wtsim.control.interface import MEASUREMENTS, N_MEAS
from wtsim.errors import ConfigError, ControllerError
from wtsim.sim.block import Block, Params, Signal

LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}

#: SI value per register count, per measurement (docs/modbus.md)
RESOLUTION: dict[str, float] = {
    "meas_gen_speed_rad_s": 0.01,
    "meas_rotor_speed_rad_s": 0.001,
    "meas_blade_pitch_rad": 1e-4,
    "meas_gen_torque_n_m": 2.0,
    "meas_elec_power_w": 1000.0,
    "meas_shaft_power_w": 1000.0,
    "meas_hub_wind_speed_m_s": 0.01,
    "meas_yaw_error_rad": 1e-4,
    "meas_nacelle_yaw_rad": 1e-3,
    "meas_rotor_azimuth_rad": 1e-3,
    "meas_tower_top_acc_fa_m_s2": 1e-3,
    "meas_tower_top_acc_ss_m_s2": 1e-3,
    "meas_blade_root_moop_n_m": 1000.0,
    "meas_blade_root_moip_n_m": 1000.0,
    "meas_lss_torque_n_m": 200.0,
}
#: device measurements (after the controller measurements), by unit
DEVICE_RESOLUTION_BY_UNIT = {"Pa": 1000.0, "K": 0.01, "A": 0.1, "m^3/s": 1e-5, "m3/s": 1e-5, "rad/s": 1e-4,
                             "pu": 1e-4, "Hz": 0.01}
assert set(RESOLUTION) == {s.name for s in MEASUREMENTS}
RES_VECTOR = np.concatenate([np.full(s.size, RESOLUTION[s.name]) for s in MEASUREMENTS])
HR_OPERATOR_COMMAND = 0
#: interval at which the bridge refreshes its registers and reads the writes [s]
BRIDGE_INTERVAL_S = 0.05


_SUFFIX_UNIT = (("_pa", "Pa"), ("_k", "K"), ("_a", "A"), ("_m3_s", "m^3/s"), ("_rad_s", "rad/s"), ("_pu", "pu"),
                ("_hz", "Hz"))


def device_unit(sig: Signal) -> str:
    """The SI unit of a device measurement (from its declaration, else its name suffix)."""
    if sig.unit:
        return sig.unit
    for suffix, unit in _SUFFIX_UNIT:
        if sig.name.endswith(suffix):
            return unit
    return ""


def device_resolution(sig: Signal) -> float:
    return DEVICE_RESOLUTION_BY_UNIT.get(device_unit(sig), 0.01)


def register_table(device_signals: tuple = ()) -> list[tuple[int, str, int, str, float]]:
    """(address, signal, element, unit, resolution) of every input register."""
    rows, a = [], 0
    for s in MEASUREMENTS:
        for e in range(s.size):
            rows.append((a, s.name, e, s.unit, RESOLUTION[s.name]))
            a += 1
    for s in device_signals:
        for e in range(s.size):
            rows.append((a, s.name, e, device_unit(s), device_resolution(s)))
            a += 1
    return rows


def encode(values: np.ndarray, res: np.ndarray = RES_VECTOR) -> list[int]:
    raw = np.clip(np.round(np.asarray(values) / res[: len(values)]), -32768, 32767).astype(np.int64)
    return [int(v) & 0xFFFF for v in raw]


def decode(regs, res: np.ndarray = RES_VECTOR) -> np.ndarray:
    r = np.asarray(regs, dtype=np.int64)
    r = np.where(r >= 32768, r - 65536, r)
    return r * res[: r.size]


def parse_address(spec: str, allow_remote: bool = False) -> tuple[str, int]:
    host, _, port = spec.rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError(None, "--modbus", f"expected HOST:PORT, got {spec!r}")
    if host not in LOCAL_HOSTS and not allow_remote:
        raise ConfigError(None, "--modbus", f"binding to {host} needs --allow-remote "
                          "(the default is 127.0.0.1 only)")
    return host, int(port)


class ModbusServer:
    """pymodbus TCP server in a process of its own (:mod:`wtsim.control.modbus_server`).

    The registers live in a small shared file both processes map: the simulation writes
    the input registers (under a sequence counter) and reads the holding registers and
    coils, the server process answers the clients from them.  Neither side ever waits for
    the other, and the server's work (frames, sockets, its event loop) never takes the
    stepping process's interpreter lock: a client polling hard or a flood of broken frames
    does not delay the simulation's steps.
    """

    def __init__(self, host: str, port: int, n_coils: int = 64, n_holding: int = 16,
                 n_inputs: int = N_MEAS) -> None:
        from wtsim.control.modbus_server import SharedRegisters, start
        self.host, self.port = host, port
        self._n_coils, self._n_holding = n_coils, n_holding
        self._proc = None
        self._regs = SharedRegisters.create(n_inputs, n_holding, n_coils)
        self._proc, why = start(self._regs, host, port)
        if why is not None:
            self.close()
            raise ControllerError(f"cannot start the Modbus server on {host}:{port}: {why}")

    @property
    def alive(self) -> bool:
        """Whether the server's process is running."""
        return self._proc is not None and self._proc.poll() is None

    def set_inputs(self, regs: list[int]) -> None:
        self._regs.write_inputs(regs)

    def holding(self, address: int, count: int = 1) -> list[int]:
        return self._regs.holding[address:address + count].tolist()

    def coils(self, address: int, count: int) -> list[bool]:
        return [bool(v) for v in self._regs.coils[address:address + count]]

    def close(self) -> None:
        if self._regs is None:
            return
        import subprocess
        self._regs.stop()
        if self._proc is not None:
            try:
                self._proc.wait(5.0)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait(2.0)
        self._regs.close(unlink=True)
        self._regs = None


class ModbusBridgeParams(Params):
    pass


class ModbusBridge(Block):
    """Publishes the measurements and reads the operator command, at its rate."""

    inputs = MEASUREMENTS
    outputs = (Signal("operator_command_code", "-", 1,
                      "operator command from the network: 1 start, 2 normal stop, 3 emergency, 4 reset"),)
    states = outputs
    Params = ModbusBridgeParams
    python_update = True
    output_kernel = baseline_output       # copies the held outputs

    def __init__(self, name: str, server: ModbusServer, rate: int = 5) -> None:
        super().__init__(name, ModbusBridgeParams(), rate)
        object.__setattr__(self, "server", server)
        object.__setattr__(self, "_res", np.concatenate(
            [RES_VECTOR] + [np.full(s.size, device_resolution(s)) for s in self.inputs[len(MEASUREMENTS):]]))

    def py_update(self, t: float, dt: float, x: np.ndarray, u: np.ndarray) -> None:
        self.server.set_inputs(encode(u, self._res))
        x[0] = float(self.server.holding(HR_OPERATOR_COMMAND)[0])
        n = x.shape[0] - 1
        if n > 0:
            x[1:] = np.asarray(self.server.coils(0, n), dtype=np.float64)

    def close(self) -> None:
        self.server.close()


def modbus_bridge_with_devices(name: str, server_factory, device_measurements: tuple, rate: int = 5):
    """A bridge that also serves the device measurements and the auxiliary coils."""
    from wtsim.devices.aux_select import PLC
    cls = type("ModbusDeviceBridge", (ModbusBridge,), {
        "inputs": MEASUREMENTS + tuple(device_measurements),
        "outputs": ModbusBridge.outputs + PLC, "states": ModbusBridge.outputs + PLC})
    n_in = N_MEAS + sum(s.size for s in device_measurements)
    return cls(name, server_factory(n_in), rate)


@njit(cache=True)
def _zero_output(t, x, u, y, p):
    for i in range(y.shape[0]):
        y[i] = 0.0


class OperatorPanel(Block):
    """No network operator: the operator command stays 0 (scheduled commands of a
    scenario go to the supervisor directly)."""

    outputs = ModbusBridge.outputs
    Params = ModbusBridgeParams
    output_kernel = _zero_output


def operator_panel_with_devices(name: str) -> Block:
    """No network operator, peripheral devices present: no PLC override either."""
    from wtsim.devices.aux_select import PLC
    cls = type("OperatorPanelDevices", (OperatorPanel,), {"outputs": ModbusBridge.outputs + PLC})
    return cls(name, ModbusBridgeParams())
