"""Property-based tests of the command line: every command's options given generated
values (NaN, inf, negative, huge, garbage text, paths that cannot be written).  The
property: exit code 0 or 2, and for 2 exactly one line ``error: <option or file>: ...``
without pydantic's wording or a traceback.

The commands are called in-process (typer's CliRunner) and stop after their validation:
the part that would simulate, compute or serve (``_execute`` of run/serve, the BEM
surface of cp-table, the modes, the campaign, the benchmarks, the warm-up, the viewer's
server) is replaced by a stand-in, so each example takes milliseconds.  A run's turbine
is still loaded, as the real ``_execute`` does first."""
from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import ExitStack
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from fuzzing import GARBAGE, check_cli_error, fuzz, number_text
from wtsim import cli
from wtsim.errors import ConfigError

SCRATCH = Path(tempfile.gettempdir()) / f"wtsim-fuzz-cli-{os.getpid()}"   # this process's own


def _paths():
    SCRATCH.mkdir(exist_ok=True)
    (SCRATCH / "a_file").write_text("not a folder")
    return st.sampled_from([str(SCRATCH / "out"), str(SCRATCH / "a_file" / "below"), "/proc/no/such",
                            str(SCRATCH / "a_file"), str(SCRATCH / "deep" / "er" / "x.txt"), ""])


def _text(*valid):
    return st.one_of(st.sampled_from(list(valid)), st.sampled_from(GARBAGE), number_text())


WIND = _text("12", "step:8,14@5", "turbulent:12,B", "eog:16@3", "ramp:4,24@1,3", "nan", "/no/file.wnd",
             "/no/f.bts", "step:8,nan@5", "turbulent:12,Z", "turbulent:nan,B,seed=-1", "eog:", "ramp:1,2@3,1")
TURBINE = _text("nrel5mw", "/no/such/process.yaml", "/no/deck.fst", "nosuch")

#: command -> option -> strategy of its value (text as typed)
COMMANDS: dict[str, dict[str, st.SearchStrategy]] = {
    "run": {
        "--turbine": TURBINE, "--controller": _text("builtin", "rosco", "udp://127.0.0.1:99999", "x.so:y",
                                                   "udp://h", "garbage", "ctrl.fmu", "udp://10.1.1.1:5"),
        "--wind": WIND, "--shear": number_text(), "--yaw-error": number_text(),
        "--turbulence": _text("A", "B", "C", "A+", "Q"), "--tmax": number_text(), "--seed": number_text(),
        "--stats-from": number_text(), "--controller-dt": number_text(), "--dt-out": number_text(),
        "--on-overrun": _text("warn", "stop"), "--speed": number_text(),
        "--modbus": _text("127.0.0.1:5020", "127.0.0.1:99999", "8.8.8.8:502", "garbage", ":5"),
        "--generator": _text("torque_lag", "dfig", "dfig_reduced"),
        "--grid": _text("dip:0.33,0.2@5", "dip:2,0.2@5", "freq:49.5,2@10", "phase:10@3", "dip:nan,1@1"),
        "--aero": _text("bem", "rotor_effective"), "--structure": _text("rigid", "linear"),
        "--sea": _text("calm", "6,10", "regular:2,8", "nan,10", "6,10,gamma=0.5"),
        "--ambient": number_text(), "--out": _paths(),
    },
    "serve": {
        "--turbine": TURBINE, "--controller": _text("builtin", "udp://127.0.0.1:50000", "udp://127.0.0.1:0"),
        "--modbus": _text("", "127.0.0.1:5020", "127.0.0.1:99999"), "--wind": WIND, "--tmax": number_text(),
        "--speed": number_text(), "--controller-dt": number_text(), "--out": _paths(),
    },
    "wind": {"--turbine": TURBINE, "--mean": number_text(), "--class": _text("A", "B", "0.12", "14", "Z"),
             "--rpm": number_text(), "--tmax": number_text(), "--seed": number_text(),
             "--scales": _text("iec_ed3", "iec_ed2", "report"), "--out": _paths()},
    "cp-table": {"--turbine": TURBINE, "--tsr": _text("2:14:0.25", "2:1:1", "0:1e9:1e-9", "-5:5:1", "a:b:c"),
                 "--pitch": _text("-1:20:0.5", "1:2:inf", "-100:0:1"), "--wind": number_text(), "--out": _paths()},
    "modes": {"--turbine": TURBINE, "--rpm": number_text(), "--pitch": number_text(),
              "--generator": _text("locked", "free"), "--out": _paths()},
    "linearize": {"--turbine": TURBINE, "--out": _paths()},
    "dlc": {"--set": _text("iec-basic", "nosuch"), "--out": _paths(), "--controller": _text("rosco", "builtin",
                                                                                          "garbage")},
    "bench": {"--tmax": number_text(), "--only": _text("table_builtin", "nosuch", ","), "--out": _paths()},
    "warmup": {"--turbine": TURBINE, "--only": _text("nosuch", ","), "--workers": number_text()},
    "init": {"--out": _paths()},
    "campaign": {"--workers": number_text(), "--scheduler": _text("tcp://127.0.0.1:1")},
}
#: the positional argument of the commands that take one
ARGUMENT = {"init": st.sampled_from(["/no/deck.fst", str(SCRATCH / "a_file"), "x.txt", ""]),
            "campaign": st.sampled_from([str(SCRATCH / "camp"), "/no/such/campaign", str(SCRATCH / "a_file")])}


def _fake_execute(run_desc, out, started_s, file=None, **_):
    """What ``_execute`` does before simulating: load the turbine (a bad one is one line)."""
    from wtsim.model.turbine import load_turbine
    if run_desc.turbine != "nrel5mw":
        try:
            load_turbine(run_desc.turbine)
        except ConfigError as e:
            cli._fail(str(e), 2)


def _write_cp(turbine, tsr_spec, pitch_spec, out, wind_m_s):
    from wtsim.model.process import _rosco_root
    shutil.copy(_rosco_root() / "Examples" / "Test_Cases" / "NREL-5MW" / "Cp_Ct_Cq.NREL5MW.txt", out)


STAND_INS = {
    "wtsim.cli._execute": _fake_execute,
    "wtsim.external.wind_report.write_wind_report": lambda *a, **k: {"ok": 1},
    "wtsim.dynamics.aero.cp_table.write_cp_table": _write_cp,
    "wtsim.dynamics.structure.modes.write_modes_csv": lambda *a, **k: [("mode", 1.0, 0.01)],
    "wtsim.model.derive.linearize": lambda tb, out: ([], Path(out) / "wps"),
    "wtsim.campaign.dlc.write_campaign": lambda *a, **k: [],
    "wtsim.campaign.runner.run_campaign": lambda *a, **k: {"completed": [], "skipped": [], "failed": {}},
    "wtsim.post.report.write_report": lambda folder: (Path(folder) / "s.csv", Path(folder) / "r.html"),
    "wtsim.bench.run_benchmarks": lambda *a, **k: {},
    "wtsim.model.warmup.warm": lambda *a, **k: [],
}


@pytest.fixture(scope="module")
def stand_ins():
    SCRATCH.mkdir(exist_ok=True)
    (SCRATCH / "camp").mkdir(exist_ok=True)
    (SCRATCH / "camp" / "manifest.json").write_text('{"set": "x", "cases": []}\n')
    cwd = os.getcwd()
    os.chdir(SCRATCH)                     # the commands' default outputs land in the scratch folder
    try:
        with ExitStack() as stack:
            for target, fn in STAND_INS.items():
                stack.enter_context(mock.patch(target, fn))
            yield
    finally:
        os.chdir(cwd)
        shutil.rmtree(SCRATCH, ignore_errors=True)


def invoke(args: list[str]):
    r = CliRunner().invoke(cli.app, args)
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise AssertionError(f"wtsim {' '.join(args)!r} raised") from r.exception
    assert r.exit_code in (0, 2), (args, r.exit_code, r.output)
    if r.exit_code == 2:
        check_cli_error(r.output)
    return r


@st.composite
def command_line(draw, command: str):
    opts = COMMANDS[command]
    names = draw(st.lists(st.sampled_from(sorted(opts)), min_size=1, max_size=4, unique=True))
    args = [command]
    if command in ARGUMENT:
        args.append(draw(ARGUMENT[command]))
    if command == "run" and "--tmax" not in names:
        args += ["--tmax", "5"]
    for n in names:
        args += [n, draw(opts[n])]
    return args


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_generated_options_exit_0_or_one_line_2(command, stand_ins):
    examples = {"run": 80, "serve": 30}.get(command, 25)

    @fuzz(examples)
    @given(args=command_line(command))
    def prop(args):
        invoke(args)

    prop()


@fuzz(40)
@given(args=st.lists(st.one_of(st.sampled_from(["run", "serve", "--tmax", "--wind", "--help-me", "-x", "--",
                                                 "--seed", "--plot", "--no-plot", "modes", "bogus"]),
                               st.sampled_from(GARBAGE)), min_size=1, max_size=5))
def test_garbage_command_lines(args, stand_ins):
    """Unknown commands and options, options without their value, stray arguments."""
    invoke(args)
