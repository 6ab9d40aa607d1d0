"""Campaigns: DEL against a hand rainflow count, a 4-case campaign on a LocalCluster
against direct runs, resumability, failure reporting, and an external scheduler."""
from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from wtsim.campaign.dlc import write_campaign
from wtsim.campaign.runner import run_campaign
from wtsim.model.run import load_run
from wtsim.post.report import write_report
from wtsim.post.stats import damage_equivalent_load
from wtsim.session import simulate


def test_del_matches_hand_rainflow_count():
    # 100 cycles of range 2 plus 10 cycles of range 6 superposed as separate blocks
    t = np.linspace(0, 100, 100 * 40, endpoint=False)
    x = np.concatenate([np.sin(2 * np.pi * t), 3 * np.sin(2 * np.pi * t[:400])])
    m, T = 4.0, 110.0
    hand = ((100 * 2.0 ** m + 10 * 6.0 ** m) / T) ** (1 / m)
    assert damage_equivalent_load(x, m, T) == pytest.approx(hand, rel=0.01)


def _campaign(tmp_path, cases):
    d = tmp_path / "camp"
    (d / "cases").mkdir(parents=True)
    man = {"set": "test", "quick": True, "cases": []}
    for name, sc in cases.items():
        (d / "cases" / f"{name}.yaml").write_text(yaml.safe_dump(sc))
        man["cases"].append({"name": name, "dlc": "x", "wind_m_s": 0.0, "seed": 0,
                             "scenario": f"cases/{name}.yaml"})
    (d / "manifest.json").write_text(json.dumps(man))
    return d


CASES = {
    "steady10": {"turbine": "nrel5mw", "controller": "builtin", "duration_s": 20, "wind": {"spec": "10"}},
    "step": {"turbine": "nrel5mw", "controller": "builtin", "duration_s": 20, "wind": {"spec": "step:10,14@5"}},
    "estop": {"turbine": "nrel5mw", "controller": "builtin", "duration_s": 20, "wind": {"spec": "16"},
              "commands": [{"at_s": 5, "command": "emergency_stop"}]},
    "rosco12": {"turbine": "nrel5mw", "controller": "rosco", "duration_s": 20, "wind": {"spec": "12"}},
}


@pytest.mark.slow
def test_local_cluster_campaign_equals_direct_runs_and_resumes(tmp_path):
    d = _campaign(tmp_path, CASES)
    res = run_campaign(d, n_workers=2)
    assert sorted(res["completed"]) == sorted(CASES) and not res["failed"]
    for name in CASES:
        direct = simulate(load_run(d / "cases" / f"{name}.yaml"), tmp_path / "direct" / name)
        a = json.loads((d / "results" / name / "summary.json").read_text())["channels"]
        b = direct.summary["channels"]
        # equal to round-off (seen: the last digit of one std differed between the worker
        # process and this one, with identical means, minima and maxima)
        assert a.keys() == b.keys(), name
        for ch in a:
            assert a[ch]["unit"] == b[ch]["unit"]
            for k in ("mean", "std", "min", "max"):
                assert a[ch][k] == pytest.approx(b[ch][k], rel=1e-9, abs=1e-9), (name, ch, k)
    csv_path, rep = write_report(d)
    text = rep.read_text()
    assert "4 of 4 cases completed" in text and "data:image/png;base64" in text
    assert csv_path.read_text().count("\n") == 5
    # a re-run skips every finished case; touching one scenario reruns only that one
    res2 = run_campaign(d, n_workers=1)
    assert sorted(res2["skipped"]) == sorted(CASES) and not res2["completed"]
    p = d / "cases" / "step.yaml"
    p.write_text(p.read_text() + "description: changed\n")
    res3 = run_campaign(d, n_workers=1)
    assert res3["completed"] == ["step"]


@pytest.mark.slow
def test_failed_case_is_reported_not_dropped(tmp_path):
    bad = {"broken": {"turbine": "nrel5mw", "controller": "/nonexistent/lib.so:/etc/hostname",
                      "duration_s": 5, "wind": {"spec": "10"}},
           "ok": CASES["steady10"]}
    d = _campaign(tmp_path, bad)
    res = run_campaign(d, n_workers=1)
    assert res["completed"] == ["ok"] and "broken" in res["failed"]
    assert "nonexistent" in res["failed"]["broken"]


def _free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


@pytest.mark.slow
def test_external_scheduler_gives_identical_results(tmp_path):
    cases = {k: CASES[k] for k in ("steady10", "estop")}
    d1 = _campaign(tmp_path / "a", cases)
    d2 = _campaign(tmp_path / "b", cases)
    run_campaign(d1, n_workers=1)
    port = _free_port()
    dask = str(Path(sys.executable).parent / "dask")
    sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                              "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([dask, "worker", f"tcp://127.0.0.1:{port}", "--nthreads", "1",
                               "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(3)
        res = run_campaign(d2, scheduler=f"tcp://127.0.0.1:{port}")
    finally:
        worker.terminate()
        sched.terminate()
        worker.wait(20)
        sched.wait(20)
    assert sorted(res["completed"]) == sorted(cases)
    for name in cases:
        a = json.loads((d1 / "results" / name / "summary.json").read_text())["channels"]
        b = json.loads((d2 / "results" / name / "summary.json").read_text())["channels"]
        assert a == b


def test_dlc_quick_set_is_valid(tmp_path):
    paths = write_campaign("iec-basic", tmp_path, quick=True)
    man = json.loads((tmp_path / "manifest.json").read_text())
    dlcs = {c["dlc"] for c in man["cases"]}
    assert {"1.1", "1.3", "1.4", "1.5", "2.1", "2.3", "3.1", "4.1", "5.1", "6.1", "6.4"} <= dlcs
    assert sum(c["dlc"] == "1.1" for c in man["cases"]) == 6
    from wtsim.external.wind_spec import make_wind_block
    from wtsim.model.operating_point import nominal_rotor_speed
    from wtsim.model.turbine import load_turbine
    tb = load_turbine("nrel5mw")
    for p in paths:
        sc = load_run(p)
        assert sc.duration_s == 60
        # every wind spec builds its block
        make_wind_block(tb, sc.wind.spec, sc.duration_s, rotor_speed=nominal_rotor_speed(tb))
