"""Controllers in the closed loop: failure handling, outputs kept, timing of the
sample-and-hold (one-step delay), and the CLI's exit codes and messages."""
from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from test_discon import FAILING_C, NOSYM_C, _compile
from conftest import make_run
from wtsim.cli import app
from wtsim.io.outfile import read_out
from wtsim.session import simulate

# torque demand = 1000 * (time of the call); pitch demand = 0
CLOCK_C = r"""
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    *fail = 0;
    avr[46] = 1000.0f * avr[1];
    avr[44] = 0.0f;
}
"""


# as CLOCK_C, and a warning (aviFAIL = 1 with a message) in the calls at t = 0.05 and 0.07 s
WARNING_C = r"""
#include <stdio.h>
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    int k = (int)(avr[1] * 100.0f + 0.5f);
    *fail = 0;
    avr[46] = 1000.0f * avr[1];
    avr[44] = 0.0f;
    if (avr[0] == 1.0f && (k == 5 || k == 7)) {
        *fail = 1;
        snprintf(msg, 64, "test warning at step %d", k);
    }
}
"""


@pytest.fixture(scope="module")
def clibs(tmp_path_factory):
    d = tmp_path_factory.mktemp("inloop")
    return {k: _compile(v, d / f"lib{k}.so") for k, v in
            {"failing": FAILING_C, "nosym": NOSYM_C, "clock": CLOCK_C, "warning": WARNING_C}.items()}


def test_controller_warning_is_kept_and_the_run_goes_on(nrel5mw, clibs, param, tmp_path):
    """aviFAIL > 0 from the compiled step: the sample's commands act as usual, the message
    is kept (summary.json ``controller_messages``) and the run completes."""
    res = simulate(make_run(controller=f"{clibs['warning']}:{param}", wind="11.4", tmax=0.2, aero="rotor_effective"), tmp_path / "run", turbine=nrel5mw)
    assert res.status == "completed"
    assert res.summary["controller_messages"] == ["t = 0.05 s: test warning at step 5",
                                                  "t = 0.07 s: test warning at step 7"]
    t, q = res.channel("Time"), res.channel("GenTqCom")
    # the commands of the warning samples acted one step later, as every sample's
    for tc in (0.05, 0.07):
        assert q[np.argmin(np.abs(t - (tc + 0.01)))] == pytest.approx(tc, rel=1e-5)   # kN m = 1000 N m x t


@pytest.fixture
def param(tmp_path):
    p = tmp_path / "ctrl.in"
    p.write_text("no parameters\n")
    return p


def test_failing_controller_stops_run_and_keeps_outputs(nrel5mw, clibs, param, tmp_path):
    res = simulate(make_run(controller=f"{clibs['failing']}:{param}", wind="11.4", tmax=10.0), tmp_path / "run", turbine=nrel5mw)
    assert res.status == "failed"
    assert "test failure at t=0.050" in str(res.error)
    names, units, data = read_out(res.out_file)
    # steps k = 0..5 were simulated (t = 0 .. 0.05); the failing call was at t = 0.05
    assert data[:, 0] == pytest.approx(np.arange(6) * 0.01)
    assert res.summary["status"] == "failed" and "test failure" in res.summary["error"]
    assert res.summary["sim_time_s"] == pytest.approx(0.05)


def test_commands_act_one_step_after_their_sample(nrel5mw, clibs, param, tmp_path):
    res = simulate(make_run(controller=f"{clibs['clock']}:{param}", wind="11.4", tmax=0.2, controller_dt=0.02), tmp_path / "run", turbine=nrel5mw)
    t = res.channel("Time")
    tq_cmd = res.channel("GenTqCom") * 1e3          # kN-m -> N-m
    # row k shows the command held at the start of step k: computed at the last
    # sample strictly before t_k (samples every 0.02 s); row 0 the initial torque.
    for k in range(1, len(t)):
        last_sample = np.floor((t[k] - 1e-9) / 0.02) * 0.02
        assert tq_cmd[k] == pytest.approx(1000 * last_sample, abs=1e-3)


def test_out_file_loads_with_openfast_io_and_has_channels(nrel5mw, tmp_path):
    res = simulate(make_run(controller="builtin", wind="12", tmax=2.0), tmp_path, turbine=nrel5mw)
    from openfast_io.FAST_output_reader import FASTOutputFile
    f = FASTOutputFile(str(res.out_file))
    df = f.toDataFrame()
    for ch in ("Time_[s]", "Wind1VelX_[m/s]", "RotSpeed_[rpm]", "GenSpeed_[rpm]", "GenPwr_[kW]",
               "GenTq_[kN-m]", "BldPitch1_[deg]", "RotThrust_[kN]", "RotTorq_[kN-m]", "Azimuth_[deg]"):
        assert ch in df.columns, ch
    assert len(df) == 200
    # GenPwr = GenTq * GenSpeed * 0.944 (OpenFAST reference README note)
    p = df["GenTq_[kN-m]"] * df["GenSpeed_[rpm]"] * np.pi / 30 * 0.944
    assert np.allclose(df["GenPwr_[kW]"], p, rtol=1e-5)


def test_cli_bad_process_file_exit_2(tmp_path):
    from wtsim.model.turbine import find_process_file
    bad = tmp_path / "process.yaml"
    bad.write_text(find_process_file("nrel5mw").read_text() + "bogus: 1\n")
    r = CliRunner().invoke(app, ["run", "--turbine", str(bad), "--tmax", "1", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert "bogus" in r.output and str(bad) in r.output and "Traceback" not in r.output


def test_cli_bad_wind_exit_2(tmp_path):
    r = CliRunner().invoke(app, ["run", "--controller", "builtin", "--wind", "step:8@", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--wind" in r.output


def test_cli_missing_library_and_symbol(clibs, param, tmp_path):
    r = CliRunner().invoke(app, ["run", "--controller", f"{tmp_path}/none.so:{param}", "--tmax", "1",
                                 "--out", str(tmp_path / "a")])
    assert r.exit_code == 1 and "none.so" in r.output
    r = CliRunner().invoke(app, ["run", "--controller", f"{clibs['nosym']}:{param}", "--tmax", "1",
                                 "--out", str(tmp_path / "b")])
    assert r.exit_code == 1 and "DISCON" in r.output


def test_cli_failing_controller_writes_outputs(clibs, param, tmp_path):
    r = CliRunner().invoke(app, ["run", "--controller", f"{clibs['failing']}:{param}", "--tmax", "5",
                                 "--wind", "10", "--out", str(tmp_path / "f")])
    assert r.exit_code == 1
    assert "test failure at t=0.050" in r.output
    names, units, data = read_out(tmp_path / "f" / "wtsim.out")
    assert data.shape[0] == 6 and (tmp_path / "f" / "summary.json").exists()
