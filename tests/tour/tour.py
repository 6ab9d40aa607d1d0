"""The README's CLI tour as test data: its commands, and how a test runs each one.

The tests are ``test_tour_runs.py`` (``wtsim run``), ``test_tour_tools.py`` (the other
commands) and ``test_tour_serve.py``: three files, so that the test workers share them.

The commands are read from the README's "CLI tour" block, so a command that is changed
there is tested as written.  Each runs through typer's runner (the command line
parser, not a Python call of the command function) with its output folder in the test's
folder and, for long simulations, a shorter ``--tmax`` given after the README's options
(the last value of an option wins, as on any command line).  ``wtsim serve`` runs as its
own process with the two example clients, ROSCO behind the UDP bridge and a PLC on
Modbus, each a process of its own.
"""
from __future__ import annotations

import json
import shlex
import shutil
import socket
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from conftest import REPO
from wtsim.cli import app

#: shorter runs than the README's: simulated seconds per case (scenario files keep their own)
SHORT_S = 6.0


def tour() -> list[list[str]]:
    """The README's CLI tour, one argv per command line (comments removed)."""
    text = (REPO / "README.md").read_text()
    block = text.split("## CLI tour", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    lines = [ln.split("  #")[0].split(" # ")[0].strip() for ln in block.splitlines()]
    return [shlex.split(ln) for ln in lines if ln and not ln.startswith("#")]


TOUR = tour()
IN_PROCESS = [c for c in TOUR if c[0] == "wtsim" and c[1] != "serve"]
SERVED = [c for c in TOUR if c[0] == "python" or c[1] == "serve"]


def _set_option(argv: list[str], name: str, value: str) -> list[str]:
    """``argv`` with ``name VALUE`` replaced, or added at the end."""
    if name in argv:
        i = argv.index(name)
        return argv[:i + 1] + [value] + argv[i + 2:]
    return argv + [name, value]


def _adapt(argv: list[str], tmp: Path) -> list[str]:
    """The README's command with its outputs in ``tmp``, its placeholders filled in, and
    long simulations shortened."""
    from wtsim.control.discon_library import rosco_paths
    cmd, args = argv[1], list(argv[2:])
    if cmd == "run":
        lib, param = rosco_paths()
        args = [f"{lib}:{param}" if a == "/path/libmyctrl.so:/path/MYCTRL.IN" else a for a in args]
        if "path/to/my_turbine/" in args:        # the user's own turbine folder: a copy of one
            own = tmp / "my_turbine"
            shutil.copytree(REPO / "turbines" / "nrel5mw", own)
            args[args.index("path/to/my_turbine/")] = str(own)
        if "--from" in args:                     # an earlier run of the tour: made here first
            i = args.index("--from")
            earlier = next(c for c in IN_PROCESS if "--out" in c and
                           c[c.index("--out") + 1] == str(Path(args[i + 1]).parent))
            r = CliRunner().invoke(app, _adapt(earlier, tmp / "earlier"))
            assert r.exit_code == 0, r.output
            args[i + 1] = str(tmp / "earlier" / "run" / Path(args[i + 1]).name)
        scenario = bool(args) and not args[0].startswith("-") or "--from" in args
        if not scenario:
            args = _set_option(args, "--tmax", str(SHORT_S))
            if "--checkpoint-every" in args:     # checkpoints inside the shortened run
                args = _set_option(args, "--checkpoint-every", str(SHORT_S / 3))
        args = _set_option(args, "--out", str(tmp / "run")) + ["--no-plot"]
    elif cmd in ("cp-table", "modes"):
        args = _set_option(args, "--out", str(tmp / Path(args[args.index("--out") + 1]).name))
    elif cmd in ("linearize", "wind", "dlc"):
        args = _set_option(args, "--out", str(tmp / cmd))
        if cmd == "wind":
            args = _set_option(args, "--tmax", "60")
    elif cmd == "campaign":
        args = [str(_small_campaign(tmp))]
    elif cmd == "bench":
        # two configurations: every one compiles its own plant (minutes each); make bench runs all
        args = _set_option(args, "--out", str(tmp / "b.json")) + ["--tmax", "2", "--only", "table_builtin,rigid_bem_rosco"]
    return [cmd, *args]


def _small_campaign(tmp: Path) -> Path:
    """The tour's ``wtsim dlc --set iec-basic --quick`` campaign cut to two of its steady
    cases of 10 s, so that ``wtsim campaign`` runs it here in seconds."""
    r = CliRunner().invoke(app, ["dlc", "--set", "iec-basic", "--quick", "--out", str(tmp / "camp")])
    assert r.exit_code == 0, r.output
    d = tmp / "camp"
    man = json.loads((d / "manifest.json").read_text())
    keep = []
    for c in man["cases"]:
        sc = yaml.safe_load((d / c["scenario"]).read_text())
        if not sc.get("faults") and not sc.get("commands") and "@" not in sc["wind"]["spec"]:
            sc["duration_s"] = 10.0
            sc.get("output", {}).pop("stats_from_s", None)      # the case's own lies past 10 s
            (d / c["scenario"]).write_text(yaml.safe_dump(sc))
            keep.append(c)
    man["cases"] = keep[:2]
    (d / "manifest.json").write_text(json.dumps(man))
    return d


def _free_port(kind=socket.SOCK_STREAM) -> int:
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for_registers(port: int, timeout_s: float) -> None:
    """Until the Modbus server of a running simulation reports a turning generator."""
    from pymodbus.client import ModbusTcpClient
    client = ModbusTcpClient("127.0.0.1", port=port, timeout=2)
    deadline = time.monotonic() + timeout_s
    try:
        while time.monotonic() < deadline:
            if client.connect():
                rr = client.read_input_registers(0, count=1, device_id=1)
                if not rr.isError() and rr.registers[0] > 0:
                    return
            time.sleep(0.2)
    finally:
        client.close()
    raise AssertionError(f"no generator speed on the Modbus server within {timeout_s} s")


def run_tour_command(argv: list[str], tmp: Path, monkeypatch) -> None:
    """Run one tour command as adapted by :func:`_adapt` from the repository folder (the
    README's relative paths: ../shared/..., scenarios/); it must exit 0, and a run must
    have completed its whole duration."""
    monkeypatch.chdir(REPO)
    args = _adapt(argv, tmp)
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, f"wtsim {' '.join(args)}\n{r.output}"
    if args[0] == "run":
        s = json.loads((tmp / "run" / "summary.json").read_text())
        assert s["status"] == "completed" and s["sim_time_s"] > 0
        assert s["run"]["duration_s"] == pytest.approx(s["tmax_s"])
