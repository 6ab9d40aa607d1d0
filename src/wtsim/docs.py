"""Reference documentation generated from the declarations in the code.

Every quantity is declared once (controller I/O map, DISCON swap records, output
channels, block signal tables, the run description); these pages are rendered from those tables so the
documentation cannot drift from the code.  ``python -m wtsim.docs`` rewrites
``docs/``; a test fails when a page is stale.
"""
from __future__ import annotations

import sys
from pathlib import Path

from wtsim.control import swap
from wtsim.control.interface import COMMANDS, FEEDBACK, MEASUREMENTS, N_MEAS
from wtsim.io.channels import CHANNELS


def _signal_table(signals) -> list[str]:
    rows = ["| name | unit | size | description |", "|---|---|---:|---|"]
    rows += [f"| `{s.name}` | {s.unit} | {s.size} | {s.description} |" for s in signals]
    return rows


def _g(v: float) -> str:
    return f"{v:g}"


def sensor_model_text(ch, unit: str) -> str:
    """The sensor model of one ``sensors:`` channel in words (devices/sensor_models.py)."""
    u = f" {unit}" if unit and unit != "-" else ""
    parts = []
    if ch.gain != 1.0:
        parts.append(f"gain {_g(ch.gain)}")
    if ch.offset != 0.0:
        parts.append(f"offset {_g(ch.offset)}{u}")
    if ch.time_constant_s > 0:
        parts.append(f"low pass {_g(ch.time_constant_s)} s")
    if ch.sample_period_s > 0:
        parts.append(f"sample and hold {_g(ch.sample_period_s)} s")
    if ch.quantum > 0:
        parts.append(f"LSB {_g(ch.quantum)}{u}")
    if ch.noise_std > 0:
        parts.append(f"noise std {_g(ch.noise_std)}{u}")
    if ch.min_value > -1e300 or ch.max_value < 1e300:
        parts.append(f"range {_g(ch.min_value)}..{_g(ch.max_value)}{u}")
    return ", ".join(parts) if parts else "ideal"


def _device_plant():
    """The NREL 5-MW plant with the peripheral devices (built-in controller): its blocks
    declare the measured signals, their units and the rates of the blocks involved."""
    from wtsim.model.plant import build_plant
    from wtsim.model.run import run_from_options
    from wtsim.model.turbine import load_turbine
    turbine = load_turbine("nrel5mw")
    return turbine, build_plant(turbine, run_from_options({"controller": "builtin", "wind": "11.4",
                                                            "devices": True}))


def controller_io_page() -> str:
    from wtsim.control.modbus import BRIDGE_INTERVAL_S, register_table
    from wtsim.control.supervisor import COMMAND_CODES, Supervisor
    from wtsim.devices.auxiliary_logic import COMMANDS_AUX
    turbine, plant = _device_plant()
    dt = plant.dt
    blocks = {b.name: b for b in plant.blocks}
    producer = {s.name: (s, b) for b in plant.blocks for s in b.outputs}
    every = lambda name: _g(blocks[name].rate * dt)                      # noqa: E731
    bank = blocks["aux_sensors"]
    sensors = turbine.process.sensors
    addr: dict[str, list[int]] = {}
    for a, n, _e, _u, _r in register_table(bank.outputs):
        addr.setdefault(n, []).append(a)
    dev_rows = ["| name | measures (block) | unit | size | description | sensor model | Modbus input registers |",
                "|---|---|---|---:|---|---|---|"]
    for ch in sensors.channels:
        sig, blk = producer[ch.signal]
        regs = addr[ch.name]
        r = f"{regs[0]}" if len(regs) == 1 else f"{regs[0]}..{regs[-1]}"
        dev_rows.append(f"| `{ch.name}` | `{ch.signal}` ({blk.name}) | {sig.unit} | {ch.size} | {sig.description} "
                        f"| {sensor_model_text(ch, sig.unit)} | {r} |")
    n_ctrl = len(FEEDBACK) + len(MEASUREMENTS)
    sup_rows = ["| name | unit | size | description | from (block) |", "|---|---|---:|---|---|"]
    for sg in Supervisor.inputs[n_ctrl:]:
        src = producer[sg.name][1].name if sg.name in producer else "-"
        sup_rows.append(f"| `{sg.name}` | {sg.unit} | {sg.size} | {sg.description} | {src} |")
    status_rows = _signal_table(Supervisor.outputs[len(COMMANDS):])
    aux_rows = ["| name | unit | size | description | Modbus coils |", "|---|---|---:|---|---|"]
    coil = 1
    for sg in COMMANDS_AUX:
        c = f"{coil}" if sg.size == 1 else f"{coil}..{coil + sg.size - 1}"
        aux_rows.append(f"| `{sg.name}` | {sg.unit} | {sg.size} | {sg.description} | {c} |")
        coil += sg.size
    op_rows = ["| code | command | effect |", "|---:|---|---|",
               *(f"| {code} | `{name}` | {_OPERATOR_EFFECT[name]} |" for name, code in COMMAND_CODES.items())]
    lines = [
        "# Controller I/O map",
        "",
        "Generated from `wtsim/control/interface.py`, `wtsim/control/swap.py`, "
        "`wtsim/control/supervisor.py`, `wtsim/devices/auxiliary_logic.py` and the `sensors:` section of "
        "the process file, with the units and rates of the blocks of the NREL 5-MW plant "
        "(`python -m wtsim.docs`); do not edit.",
        "",
        "Every controller (built-in baseline, DISCON library) reads these measurements "
        "and returns these commands. It is sampled at its own interval (an integer "
        "multiple of the base step); its commands act from the next base step on.",
        f"The base step of the NREL 5-MW is {_g(dt)} s.",
        "",
        "## Measurements (plant to controller)",
        "",
        "### Feedback-controller measurements",
        "",
        f"Produced every {every('sensors')} s by `devices/sensors.py`; a controller reads them at its "
        "sample instants (a DISCON library through the avrSWAP records below, the UDP bridge as "
        f"its packet, a PLC as Modbus input registers 0..{N_MEAS - 1} every {_g(BRIDGE_INTERVAL_S)} s).",
        "",
        *_signal_table(MEASUREMENTS),
        "",
        "Sensor model: ideal (`devices/sensors.py`); the rigid plant's tower does not "
        "accelerate and its nacelle does not yaw; blade root moments need flexible blades. "
        "Scenario faults per element: stuck, offset, noise.",
        "",
        "### Device measurements (`--devices`)",
        "",
        f"The sensor bank of the process file's `sensors:` section (NREL 5-MW shown), "
        f"`devices/sensor_models.py`, every {every('aux_sensors')} s: "
        "y = clip(q round(S_hold(LP(gain u + offset + noise)) / q)), with the first-order low pass, "
        "sample and hold, quantisation (LSB q) and range of each channel (parts not listed are ideal). "
        f"A PLC reads them as Modbus input registers every {_g(BRIDGE_INTERVAL_S)} s (`docs/modbus.md`); "
        "the device protection (`control/protection.py`) reads some of them.",
        "",
        *dev_rows,
        "",
        "### Supervisor inputs",
        "",
        f"Besides the measurements above, the supervisor (`control/supervisor.py`, every "
        f"{every('supervisor')} s) reads these signals as they are (no sensor model): the grid "
        "at the point of connection as a grid protection relay does, the protection trip, the "
        "converter's trip status and the network operator's command.",
        "",
        *sup_rows,
        "",
        "## Commands (controller to plant)",
        "",
        "### Feedback-controller commands",
        "",
        "Held between the controller's samples. The supervisor passes them on in power production "
        "and overrides them in start-up, stops and trips.",
        "",
        *_signal_table(COMMANDS),
        "",
        "### Auxiliary commands (`--devices`)",
        "",
        f"Pump contactors, valves, yaw motors and pitch drive enables. The default auxiliary logic "
        f"(`devices/auxiliary_logic.py`) sets them every {every('aux')} s; a PLC takes them over "
        f"with Modbus coil 0 and then sets them as the coils below, read every {_g(BRIDGE_INTERVAL_S)} s.",
        "",
        *aux_rows,
        "",
        "### Operator commands",
        "",
        "Scheduled in a scenario (`commands:`), or written by a PLC to Modbus holding register 0 "
        f"(edge-triggered, read every {_g(BRIDGE_INTERVAL_S)} s).",
        "",
        *op_rows,
        "",
        "### Supervisor status (plant to operator)",
        "",
        "Output channels `SupState` and `SupTrip`.",
        "",
        *status_rows,
        "",
        "## DISCON avrSWAP records",
        "",
        "1-based record numbers as in the Bladed interface and OpenFAST ServoDyn.",
        "",
        swap.to_markdown().rstrip(),
        "",
    ]
    return "\n".join(lines)


_OPERATOR_EFFECT = {
    "start": "parked, no latched trip: start-up",
    "normal_stop": "start-up or production: normal stop",
    "emergency_stop": "any state but parked: emergency stop (shutdown)",
    "reset": "clears a latched trip",
}


def channels_page() -> str:
    lines = [
        "# Output channels",
        "",
        "Generated from `wtsim/io/channels.py` (`python -m wtsim.docs`); do not edit.",
        "",
        "| OpenFAST channel | unit | wtsim signal (SI) | element | scale | description |",
        "|---|---|---|---:|---:|---|",
    ]
    lines += [f"| {c.name} | {c.unit} | `{c.signal}` | {c.element} | {c.scale:.6g} | {c.description} |"
              for c in CHANNELS]
    return "\n".join(lines) + "\n"


def modbus_page() -> str:
    from wtsim.control.modbus import HR_OPERATOR_COMMAND, register_table
    from wtsim.devices.auxiliary_logic import COMMANDS_AUX
    from wtsim.devices.sensor_models import sensor_bank
    from wtsim.model.turbine import load_turbine
    dev = sensor_bank("probe", load_turbine("nrel5mw").process.sensors, 0.01).outputs
    lines = ["# Modbus TCP map", "",
             "Generated from `wtsim/control/modbus.py` (`python -m wtsim.docs`); do not edit.", "",
             "Device id 1. Input registers (function code 4) are signed 16-bit integers; "
             "SI value = raw x resolution, saturated to -32768..32767.", "",
             "| input register | signal | element | unit | resolution |", "|---:|---|---:|---|---:|"]
    lines += [f"| {a} | `{n}` | {e} | {u} | {r:g} |" for a, n, e, u, r in register_table(dev)]
    lines += ["", "Registers from 21 on exist with the peripheral devices in the plant (`--devices`; "
              "NREL 5-MW sensor list shown).", "",
              "| holding register | meaning |", "|---:|---|",
              f"| {HR_OPERATOR_COMMAND} | operator command (edge-triggered): 1 start, 2 normal stop, "
              "3 emergency stop, 4 reset |", "",
              "| coil | meaning (with `--devices`) |", "|---:|---|",
              "| 0 | 1: the PLC commands the auxiliaries below; 0: the built-in default logic does |"]
    c = 1
    for sg in COMMANDS_AUX:
        for e in range(sg.size):
            lines.append(f"| {c} | `{sg.name}`{f' [{e}]' if sg.size > 1 else ''}: {sg.description} |")
            c += 1
    lines.append("")
    return "\n".join(lines)


def run_schema_page() -> str:
    """The JSON schema of a run description (scenario files, ``run.yaml``)."""
    from wtsim.model.run import run_schema
    return run_schema()


PAGES = {"controller_io.md": controller_io_page, "channels.md": channels_page, "modbus.md": modbus_page,
         "run_schema.json": run_schema_page}


def write_docs(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for name, fn in PAGES.items():
        p = folder / name
        p.write_text(fn())
        out.append(p)
    return out


if __name__ == "__main__":
    for p in write_docs(Path(sys.argv[1] if len(sys.argv) > 1 else "docs")):
        print(p)
