"""Bad input on the command line: one line ``error: <option or file>: <key>: ...; got ...``
and exit 2, never a traceback nor pydantic's wording; an error of wtsim's own: one line
naming the log with its traceback, exit 3, and what the run recorded kept."""
from __future__ import annotations

import sys

import pytest
from typer.testing import CliRunner

from wtsim import cli
from wtsim.cli import app

#: the bad command lines of the robustness issue, each with what its one line must name
BAD = [
    ("run --wind nan", "--wind: wind.spec: cannot use 'nan'"),
    ("run --tmax inf", "--tmax: duration_s: expected a finite number"),
    ("run --seed -3", "--seed: seed: expected >= 0"),
    ("run --controller-dt nan", "--controller-dt: controller_dt_s: expected a finite number"),
    ("run --ambient nan --devices", "--ambient: ambient_temperature_c: expected a finite number"),
    ("run --controller udp://127.0.0.1:99999", "--controller: controller: expected udp://HOST:PORT"),
    ("modes --rpm nan", "--rpm: expected a finite number in 0..200"),
    ("modes --rpm -5", "--rpm: expected a finite number in 0..200"),
    ("cp-table --out {file}/dir/cp.txt", "--out: expected a file in a folder"),    # its folder: under a file
    ("run --dt-out -1", "--dt-out: output.dt_out_s: expected > 0"),
    ("run --shear nan", "--shear: wind.shear_exp: expected a finite number"),
    ("run --yaw-error 400", "--yaw-error: wind.yaw_error_deg: expected >= -180, <= 180"),
    ("run --stats-from 5 --tmax 1", "--stats-from: output.stats_from_s = 5.0 s"),
    ("run --wind step:8,nan@5", "--wind: wind.spec: cannot use 'step:8,nan@5'"),
    ("run --wind -5", "--wind: wind.spec: cannot use '-5'"),
    ("run --grid dip:2,0.2@5", "--grid: grid: cannot use 'dip:2,0.2@5': VoltageDip depth: expected <= 1"),
    ("run --aero bemm", "--aero: aero: expected one of rotor_effective or bem"),
    ("run --sea 6,10,gamma=0.5", "--sea: sea: cannot use '6,10,gamma=0.5': gamma: expected >= 1"),
    ("run --controller bogus", "--controller: controller: expected builtin, rosco"),
    ("run --speed 0 --realtime", "--speed: realtime.speed: expected > 0"),
    ("wind --mean nan", "--mean: expected a finite number"),
    ("bench --tmax -1", "--tmax: expected a finite number"),
    # found going through every option of every command (before: a traceback, accepted, or
    # click's boxed multi-line usage text)
    ("run --seed 99999999999999999999999", "--seed: seed: expected >= 0, <= 4294967295"),
    ("run --dt-out 1e9 --tmax 1", "--dt-out: output.dt_out_s = 1000000000.0 s: expected an output interval "
                                  "within the duration 1.0 s"),
    ("run --modbus 127.0.0.1:99999", "--modbus: modbus: expected HOST:PORT with a port 1..65535; got "
                                     "'127.0.0.1:99999'"),
    ("run --turbine nosuch", "--turbine: no turbine 'nosuch': expected a process file"),
    ("run --tmax abc", "--tmax: expected a number; got 'abc'"),
    ("run --seed 1.5", "--seed: expected an integer; got '1.5'"),
    ("run --tmaxx 3", "--tmaxx: expected an option of this command (see --help) (did you mean --tmax?); got "
                      "an unknown option"),
    ("wind --tmax", "--tmax: expected a value after the option; got none"),
    ("run a.yaml b.yaml", "ARGUMENTS: expected no further arguments; got 'b.yaml'"),
    ("bogus", "COMMAND: expected one of "),
    ("init", "DECK: expected a value (it is required); got none"),
    ("wind --out {file}/x", "--out: expected a folder that exists or can be made (Not a directory)"),
    ("wind --class Z", "--class: expected an IEC turbulence category A+, A, B, C or an intensity; got 'Z'"),
    ("wind --class nan", "--class: expected a finite number in 0..100"),
    ("wind --scales foo", "--scales: expected iec_ed3, iec_ed2 or report; got 'foo'"),
    ("linearize --out {file}/x", "--out: expected a folder that exists or can be made"),
    ("dlc --out {file}/x", "--out: expected a folder that exists or can be made"),
    ("dlc --controller garbage --out {dir}/camp", "--controller: expected builtin, rosco"),
    ("cp-table --tsr garbage", "--tsr: expected START:STOP:STEP of finite numbers, STEP > 0, STOP >= START; "
                               "got 'garbage'"),
    ("cp-table --pitch -100:0:1", "--pitch: expected values in -90..90; got '-100:0:1'"),
    ("bench --tmax 1 --out {dir}", "--out: expected a file name; got the folder"),
    ("campaign {camp} --workers 0", "--workers: expected a whole number from 1 to 256; got 0"),
    ("modes --out " + "a" * 300, f"'{'a' * 40}...': expected a file name the file system accepts (File name "
                                 "too long); got a name of 300 characters"),
    ("wind --turbine " + "a" * 300, "--turbine: expected a turbine name, a directory or a process file"),
]


@pytest.mark.parametrize("line, names", BAD, ids=[b[0] for b in BAD])
def test_bad_option_is_one_line_and_exit_2(line, names, tmp_path):
    (tmp_path / "file").write_text("not a folder")
    (tmp_path / "camp").mkdir()
    (tmp_path / "camp" / "manifest.json").write_text('{"set": "x", "cases": []}')
    args = (line.replace("{file}", str(tmp_path / "file")).replace("{dir}", str(tmp_path))
            .replace("{camp}", str(tmp_path / "camp")).split())
    if args[0] == "run":
        args += ["--out", str(tmp_path / "run")]
    r = CliRunner().invoke(app, args)
    out = r.output.strip()
    assert r.exit_code == 2, out
    assert len(out.splitlines()) == 1 and out.startswith(f"error: {names}"), out
    for pydantic_words in ("Input should", "validation error", "errors.pydantic.dev", "Traceback"):
        assert pydantic_words not in out
    assert not (tmp_path / "run" / "wtsim.out").exists()           # refused before anything ran


def test_bad_scenario_value_names_the_file_and_key(tmp_path):
    p = tmp_path / "case.yaml"
    p.write_text("controller: builtin\nduration_s: 20\nwind: {spec: '12'}\nseed: 1.5\n")
    r = CliRunner().invoke(app, ["run", str(p), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and r.output.strip() == f"error: {p}: seed: expected an integer (seed of every " \
                                                    "random source); got 1.5"


def test_internal_error_of_a_command_is_one_line_with_its_log(tmp_path, monkeypatch, capsys):
    """An exception no command expected: one line naming the log that holds the traceback, exit 3."""
    monkeypatch.setenv("WTSIM_LOG_DIR", str(tmp_path / "logs"))
    monkeypatch.setattr(sys, "argv", ["wtsim", "dlc", "--out", str(tmp_path / "camp")])

    def broken(*a, **k):
        raise RuntimeError("the DLC table is broken\nsecond line")

    monkeypatch.setattr("wtsim.campaign.dlc.write_campaign", broken)
    with pytest.raises(SystemExit) as ex:
        cli.main()
    assert ex.value.code == 3
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("error: internal error: RuntimeError: the DLC table "
                                                         "is broken (traceback in ")
    logs = list((tmp_path / "logs").glob("*-dlc-*.log"))
    assert len(logs) == 1 and "Traceback" in logs[0].read_text() and "broken" in logs[0].read_text()


def test_internal_error_during_a_run_keeps_the_outputs(tmp_path, monkeypatch):
    """A failure inside the stepping that is no input's and no controller's: exit 3, the
    traceback in the run's error.log, the rows simulated up to then in wtsim.out."""
    import wtsim.session as session
    from wtsim.io.outfile import read_out
    real = session.run_batch

    def fails_at_1s(sim, tmax, progress=None):
        real(sim, 1.0)
        raise FloatingPointError("a block diverged")

    monkeypatch.setattr(session, "run_batch", fails_at_1s)
    out = tmp_path / "run"
    r = CliRunner().invoke(app, ["run", "--controller", "builtin", "--wind", "8", "--tmax", "5",
                                 "--aero", "rotor_effective", "--out", str(out), "--no-plot"])
    text = r.output.strip().splitlines()
    errors = [ln for ln in text if ln.startswith("error:")]
    assert r.exit_code == 3 and len(errors) == 1 and "Traceback" not in r.output
    assert errors[0].startswith("error: internal error: FloatingPointError: a block diverged "
                                f"(traceback in {out / 'error.log'}; outputs up to t = 1.000 s")
    assert "fails_at_1s" in (out / "error.log").read_text()
    names, units, data = read_out(out / "wtsim.out")
    assert 0.98 <= data[-1, 0] <= 1.0 and (out / "summary.json").exists()
