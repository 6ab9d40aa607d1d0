"""Checkpoint and restart (``wtsim run --checkpoint-every``, ``--resume``; wtsim.io.checkpoint):
a run killed with SIGKILL after a checkpoint and resumed gives the uninterrupted run's
wtsim.out, byte for byte with the built-in controller, within ROSCO's restart criterion
(GenPwr relative L2 difference <= 1e-2) with ROSCO; a folder without a checkpoint and a
changed run description are one line and exit 2."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from wtsim.cli import app
from wtsim.io.checkpoint import read_checkpoint_meta
from wtsim.io.outfile import read_out

RUN = ["run", "--tmax", "60", "--wind", "step:8,14@30", "--no-plot", "--realtime", "--speed", "10"]


def _wtsim(args: list[str], log: Path) -> subprocess.Popen:
    code = "import sys; from wtsim.cli import main; sys.argv = ['wtsim'] + sys.argv[1:]; main()"
    with open(log, "w") as fh:
        return subprocess.Popen([sys.executable, "-c", code, *args], stdout=fh, stderr=subprocess.STDOUT)


def _kill_after_checkpoint(args: list[str], out: Path, after_s: float, timeout_s: float = 600.0) -> float:
    """Start ``wtsim run ARGS --out OUT`` and SIGKILL it once its checkpoint is past ``after_s``
    simulated; the checkpoint's time."""
    log = out.parent / f"{out.name}.log"
    p = _wtsim([*args, "--out", str(out)], log)
    ck = out / "checkpoint" / "checkpoint.npz"
    t_end = time.monotonic() + timeout_s
    try:
        while time.monotonic() < t_end:
            if ck.is_file():
                meta = read_checkpoint_meta(ck)[0]
                # past the checkpoint, and wtsim.out written beyond it: the resume must cut it back
                if meta["t"] >= after_s and (out / "wtsim.out").stat().st_size > meta["out_position"]:
                    os.kill(p.pid, signal.SIGKILL)
                    p.wait(30)
                    return meta["t"]
            if p.poll() is not None:
                pytest.fail(f"the run ended before its checkpoint at {after_s} s: {log.read_text()}")
            time.sleep(0.005)
        pytest.fail("no checkpoint in time")
    finally:
        if p.poll() is None:
            p.kill()
            p.wait(30)


def _run(args: list[str]) -> None:
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output


def _resume_and_compare(tmp_path: Path, controller: str) -> tuple[list[str], list[str], float]:
    args = RUN + ["--controller", controller]
    killed = tmp_path / "killed"
    t_ck = _kill_after_checkpoint(args + ["--checkpoint-every", "20"], killed, 35.0)
    assert t_ck == pytest.approx(40.0)
    assert not (killed / "summary.json").exists()               # killed, not ended
    rows_before = (killed / "wtsim.out").read_text().count("\n")
    _run(["run", "--resume", str(killed)])
    _run(args + ["--out", str(tmp_path / "ref")])
    joined = (killed / "wtsim.out").read_text().splitlines()
    ref = (tmp_path / "ref" / "wtsim.out").read_text().splitlines()
    assert len(joined) == len(ref) == 8 + 6000 and rows_before > 8 + 4000
    return joined, ref, t_ck


@pytest.mark.slow
def test_builtin_controller_killed_and_resumed_equals_the_uninterrupted_run(tmp_path):
    joined, ref, _ = _resume_and_compare(tmp_path, "builtin")
    assert joined == ref                                             # every text line, header included
    import json
    s = json.loads((tmp_path / "killed" / "summary.json").read_text())
    r = json.loads((tmp_path / "ref" / "summary.json").read_text())
    assert s["status"] == "completed" and s["checkpoint"]["resumed_from_s"] == pytest.approx(40.0)
    assert s["channels"] == r["channels"] and s["channels"]["GenPwr"]    # statistics over the whole run


@pytest.mark.slow
def test_rosco_killed_and_resumed_meets_the_restart_criterion(tmp_path):
    joined, ref, t_ck = _resume_and_compare(tmp_path, "rosco")
    k = 8 + int(round(t_ck / 0.01))
    assert joined[:k] == ref[:k]                                     # up to the checkpoint: the same run
    names, _, a = read_out(tmp_path / "killed" / "wtsim.out")
    _, _, b = read_out(tmp_path / "ref" / "wtsim.out")
    p = names.index("GenPwr")
    rel = np.linalg.norm(a[:, p] - b[:, p]) / np.linalg.norm(b[:, p])
    assert 0.0 <= rel <= 1e-2
    assert not list((tmp_path / "killed").glob("*.RO.chkp"))        # ROSCO's file went into the checkpoint
    assert not list(Path.cwd().glob("fort.*"))


def test_resume_without_checkpoint_is_one_line_and_exit_2(tmp_path):
    r = CliRunner().invoke(app, ["run", "--resume", str(tmp_path)])
    assert r.exit_code == 2
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: --resume: checkpoint: expected a run folder with")


def test_resume_of_a_changed_run_and_bad_cadence_are_one_line_and_exit_2(tmp_path):
    out = tmp_path / "run"
    _run(["run", "--controller", "builtin", "--tmax", "2", "--no-plot", "--checkpoint-every", "0.5",
          "--out", str(out)])
    meta, arrays = read_checkpoint_meta(out / "checkpoint" / "checkpoint.npz")
    assert meta["t"] == pytest.approx(1.5) and meta["written"] == 3 and arrays["x"].size > 10
    r = CliRunner().invoke(app, ["run", "--resume", str(out), "--tmax", "3"])
    assert r.exit_code == 2
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and "error: --resume: run: expected the checkpointed run unchanged" in lines[0]
    assert "duration_s changed" in lines[0]
    r = CliRunner().invoke(app, ["run", "--resume", str(out)])          # it completed
    assert r.exit_code == 2 and r.output.count("\n") == 1 and "nothing to resume" in r.output
    for bad in ("nan", "-1", "0"):
        r = CliRunner().invoke(app, ["run", "--controller", "builtin", "--checkpoint-every", bad,
                                     "--out", str(tmp_path / "x")])
        assert r.exit_code == 2 and r.output.count("\n") == 1 and "--checkpoint-every" in r.output
    r = CliRunner().invoke(app, ["run", "--controller", "udp://127.0.0.1:50999", "--checkpoint-every", "5",
                                 "--out", str(tmp_path / "y")])
    assert r.exit_code == 2 and r.output.count("\n") == 1 and "a UDP controller keeps its state in its own " \
        "process" in r.output
    r = CliRunner().invoke(app, ["run", "--controller", f"{tmp_path / 'lib.so'}:{tmp_path / 'DISCON.IN'}",
                                 "--checkpoint-every", "5", "--out", str(tmp_path / "z")])
    assert r.exit_code == 2 and "expected --controller builtin or rosco" in r.output


def test_out_file_continues_at_the_checkpoint_position_and_refuses_another_header(tmp_path):
    from wtsim.errors import ConfigError
    from wtsim.io.outfile import OutFileWriter
    f = tmp_path / "a.out"
    w = OutFileWriter(f, ["Time", "A"], ["s", "-"], generated="for run x")
    w.append(np.array([[0.0, 1.0], [0.5, 2.0]]))
    pos = w.position
    w.append(np.array([[1.0, 3.0]]))                       # after the checkpoint: cut away
    w.close()
    w = OutFileWriter(f, ["Time", "A"], ["s", "-"], generated="for run x", append_at=(pos, 2))
    assert w.rows_written == 2
    w.append(np.array([[1.0, 4.0]]))
    w.close()
    assert f.read_text().splitlines()[8:] == ["0\t1", "0.5\t2", "1\t4"]
    with pytest.raises(ConfigError, match="header"):
        OutFileWriter(f, ["Time", "B"], ["s", "-"], generated="for run x", append_at=(pos, 2))
    with pytest.raises(ConfigError, match="size"):
        OutFileWriter(f, ["Time", "A"], ["s", "-"], generated="for run x", append_at=(10 ** 6, 2))
