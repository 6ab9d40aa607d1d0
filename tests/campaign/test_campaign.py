"""Campaigns: DEL against a hand rainflow count, a 4-case campaign on a LocalCluster
against direct runs, resumability, failure reporting, and an external scheduler."""
from __future__ import annotations

import json
import os
import shutil
import signal
import threading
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
    # tried twice: the retry's reason is the first failure, and both attempts are logged
    assert len(res["retried"]["broken"]) == 1 and "nonexistent" in res["retried"]["broken"][0]
    starts = [json.loads(x) for x in (d / "results" / "broken" / "attempts.jsonl").read_text().splitlines()]
    assert [a["attempt"] for a in starts if a["event"] == "start"] == [1, 2]
    summ = json.loads((d / "campaign_summary.json").read_text())
    assert summ["failed"] == res["failed"] and summ["cases"]["broken"]["attempts"] == 2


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


@pytest.mark.slow
def test_worker_killed_during_a_case_is_rerun_and_reported(tmp_path):
    cases = {f"c{i}": {"turbine": "nrel5mw", "controller": "builtin", "duration_s": 10,
                       "wind": {"spec": f"{9 + i}"}} for i in range(4)}
    d = _campaign(tmp_path, cases)
    killed = []

    def killer():
        # kill the worker process of case c0 as soon as it has started the case
        log = d / "results" / "c0" / "attempts.jsonl"
        t_end = time.monotonic() + 300
        while time.monotonic() < t_end and not killed:
            if log.is_file():
                for line in log.read_text().splitlines():
                    a = json.loads(line)
                    if a["event"] == "start":
                        os.kill(a["pid"], signal.SIGKILL)
                        killed.append(a["pid"])
                        return
            time.sleep(0.02)

    th = threading.Thread(target=killer, daemon=True)
    th.start()
    res = run_campaign(d, n_workers=2)
    th.join(5)
    assert killed
    assert sorted(res["completed"]) == sorted(cases) and not res["failed"]
    assert list(res["retried"]) == ["c0"] and "died" in res["retried"]["c0"][0]
    log = [json.loads(x) for x in (d / "results" / "c0" / "attempts.jsonl").read_text().splitlines()]
    starts = [a for a in log if a["event"] == "start"]
    assert len(starts) == 2 and starts[0]["pid"] == killed[0] and starts[1]["pid"] != killed[0]
    assert res["cases"]["c0"]["attempts"] == 2 and res["cases"]["c1"]["attempts"] == 1
    # the rerun's outputs are complete: 10 s at the process file's step
    out = (d / "results" / "c0" / "wtsim.out").read_text().splitlines()
    assert float(out[-1].split()[0]) == pytest.approx(10.0, abs=0.05)
    # the campaign summary: totals, the aggregate factor and per-case times
    summ = json.loads((d / "campaign_summary.json").read_text())
    assert summ["sim_time_s"] == pytest.approx(40.0, abs=0.1)
    assert summ["real_time_factor"] == pytest.approx(summ["sim_time_s"] / summ["wall_time_s"])
    assert summ["workers"] == 2 and summ["retried"] == res["retried"]
    for name, rec in summ["cases"].items():
        assert 0 < rec["stepping_time_s"] < rec["wall_time_s"] < summ["wall_time_s"], name


def test_config_key_groups_cases_and_dispatcher_keeps_workers_on_one(tmp_path):
    from wtsim.campaign.runner import _Dispatcher, config_key
    write_campaign("iec-basic", tmp_path, quick=True)
    man = json.loads((tmp_path / "manifest.json").read_text())
    keys = {c["name"]: config_key(load_run(tmp_path / c["scenario"])) for c in man["cases"]}
    # the six DLC 1.1 cases differ only in wind speed and seed: one configuration
    assert len({keys[n] for n in keys if n.startswith("dlc11")}) == 1
    # a fault, another wind kind or a parked start is another configuration
    assert len({keys["dlc11_v08.0_s1"], keys["dlc21_v11.4"], keys["dlc14_v11.4"], keys["dlc64_v20.0"]}) == 4
    todo = [{"name": n, "config": k} for n, k in keys.items()]
    disp = _Dispatcher(todo)
    first = disp.pick("w1", {}, set())
    seq = [first] + [disp.pick("w1", {}, {"other"}) for _ in range(5)]
    assert {c["config"] for c in seq} == {first["config"]}      # w1 stays on its configuration
    other = disp.pick("w2", {}, {first["config"]})
    assert other["config"] != first["config"]                    # w2 takes another one
    # a retried case is not given back to the worker it failed on while another could take it
    disp2 = _Dispatcher([{"name": "x", "config": "a"}])
    assert disp2.pick("w1", {"x": "w1"}, set()) is None and disp2.pick("w2", {"x": "w1"}, set())["name"] == "x"
    assert len(disp) == len(todo) - 7
