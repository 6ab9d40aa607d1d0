"""The operator view in a real browser: Debian's headless Chromium driven by selenium.

* the page of a running simulation at 11.4 m/s: the rotor-speed trend moves, the state
  reads production; emergency stop pressed on the page: the page shows the emergency stop
  within 2 s, and the run's outputs show the pitch going to feather from that step and the
  rotor stopping (the screenshot docs/operator_view.png is written here);
* an oil-pump failure injected from the page with the devices: the oil pressure falls on
  the page, the low-oil-pressure trip is in the event list and in summary.json; a yaw
  target set on the page before it: the yaw drives turn the nacelle towards it;
* ``wtsim view`` of the ``make run`` case: the slider at t = 90 s shows wtsim.out's row.

Skipped, with the reason, where chromium or chromedriver is not installed
(``apt-get install -y chromium chromium-driver``; .ci/run installs them).
"""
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

from wtsim.io.outfile import read_out

CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(not (CHROMIUM and DRIVER), reason="no browser: chromium and chromedriver are not "
                                "installed (apt-get install -y chromium chromium-driver)")
REPO = Path(__file__).resolve().parents[2]
WTSIM = Path(sys.executable).parent / "wtsim"


@pytest.fixture
def browser(tmp_path):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
              "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-dev-shm-usage",
              f"--user-data-dir={tmp_path / 'chromium-profile'}", "--window-size=1500,1250"):
        opts.add_argument(a)
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    drv.set_page_load_timeout(60)
    yield drv
    drv.quit()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(tmp_path, out: str, *args):
    port = _free_port()
    proc = subprocess.Popen([str(WTSIM), "run", *args, "--no-plot", "--out", str(tmp_path / out),
                             "--ui", f"127.0.0.1:{port}"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, cwd=tmp_path)
    line = proc.stdout.readline()
    assert line.startswith("operator view: http://127.0.0.1:"), line
    return proc, line.split()[2]


def _wait(drv, cond, timeout):
    from selenium.webdriver.support.ui import WebDriverWait
    return WebDriverWait(drv, timeout, poll_frequency=0.05).until(lambda d: cond(d))


def _text(drv, el_id):
    return drv.find_element("id", el_id).text


def _value(drv, key):
    v = drv.find_element("id", f"v-{key}").get_attribute("data-value")
    return None if v in (None, "") else float(v)


def _finish(proc, drv):
    from selenium.webdriver.support.ui import Select
    Select(drv.find_element("id", "speed")).select_by_value("max")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out
    return out


@pytest.mark.slow
def test_live_page_rated_wind_emergency_stop(browser, tmp_path):
    proc, url = _start(tmp_path, "estop", "--controller", "rosco", "--wind", "11.4", "--tmax", "45")
    try:
        browser.get(url)
        drawn = "var c = document.getElementById('chart1'); return !!(c && c.data && c.data[0].x.length > 10)"
        _wait(browser, lambda d: _text(d, "state") == "production" and d.execute_script(drawn), 300)
        n_pts = "return document.getElementById('chart1').data[0].x.length"
        last_t = "var x = document.getElementById('chart1').data[0].x; return x[x.length - 1]"
        assert browser.find_element("id", "chart1").get_attribute("data-keys") == "RotSpeed,GenSpeed"
        t1, n1 = browser.execute_script(last_t), browser.execute_script(n_pts)
        time.sleep(2.5)                                  # the charts are redrawn once a second
        t2, n2 = browser.execute_script(last_t), browser.execute_script(n_pts)
        assert t2 > t1 + 0.5 and n2 > n1                 # the rotor-speed trend moves
        rpm = _value(browser, "RotSpeed")
        assert 11.0 < rpm < 13.0
        (REPO / "docs").mkdir(exist_ok=True)
        browser.save_screenshot(str(REPO / "docs" / "operator_view.png"))
        browser.find_element("id", "btn-emergency_stop").click()
        pressed = time.monotonic()
        _wait(browser, lambda d: _text(d, "state") == "emergency stop", 2.0)    # within 2 s of wall time
        shown_after_s = time.monotonic() - pressed
        _finish(proc, browser)
    finally:
        if proc.poll() is None:
            proc.kill()
    s = json.loads((tmp_path / "estop" / "summary.json").read_text())
    (cmd,) = s["run"]["commands"]
    assert cmd["command"] == "emergency_stop" and s["operator"]["actions"][0]["t"] == cmd["at_s"]
    names, _, d = read_out(tmp_path / "estop" / "wtsim.out")
    t, st, pitch, rot = d[:, 0], d[:, names.index("SupState")], d[:, names.index("BldPitch1")], d[:, names.index("RotSpeed")]
    i = int(np.flatnonzero(np.isclose(t, cmd["at_s"]))[0])
    assert np.all(st[:i + 1] == 2) and st[i + 1] == 4                 # from the command's step on
    assert np.all(st[i + 1:] != 2) and st[-1] == 0                     # then parked at standstill
    dp = np.diff(pitch[i + 1:i + 400])
    assert np.all(dp >= -1e-9) and pitch[-1] > 85.0                    # to feather from that step
    assert rot[-1] < 0.05 * rot[i]                                     # the rotor stopping
    print(f"emergency stop shown on the page {shown_after_s:.2f} s after the click")


@pytest.mark.slow
def test_live_page_oil_pump_failure_trips(browser, tmp_path):
    from selenium.webdriver.support.ui import Select
    proc, url = _start(tmp_path, "oil", "--controller", "builtin", "--devices", "--ambient", "45",
                       "--wind", "11.4", "--tmax", "40")
    try:
        browser.get(url)
        _wait(browser, lambda d: _text(d, "state") == "production" and float(_text(d, "simtime")) > 3.0, 900)
        p0 = _value(browser, "GbxOilP")
        assert p0 > 1.0
        target = browser.find_element("id", "yaw-target")            # a yaw target on the page
        target.clear()
        target.send_keys("5")
        browser.find_element("id", "btn-yaw").click()
        _wait(browser, lambda d: "yaw target 5 deg" in _text(d, "reply"), 10)
        Select(browser.find_element("id", "fault-kind")).select_by_value("pump_failure")
        Select(browser.find_element("id", "fault-device")).select_by_value("gearbox_oil_pump")
        browser.find_element("id", "btn-fault").click()
        _wait(browser, lambda d: _value(d, "GbxOilP") < 0.5, 30)          # the oil pressure falls on the page
        Select(browser.find_element("id", "speed")).select_by_value("10")
        _wait(browser, lambda d: d.find_elements("css selector", "#events li.trip[data-code='5']"), 120)
        item = browser.find_element("css selector", "#events li.trip[data-code='5']").text
        assert "low gearbox oil pressure" in item
        _finish(proc, browser)
    finally:
        if proc.poll() is None:
            proc.kill()
    s = json.loads((tmp_path / "oil" / "summary.json").read_text())
    (f,) = s["run"]["faults"]
    assert f["kind"] == "pump_failure" and f["device"] == "gearbox_oil_pump"
    (y,) = [c for c in s["run"]["commands"] if c["command"] == "yaw"]
    assert y["value"] == 5.0 and y["at_s"] < f["at_s"]
    names, _, d = read_out(tmp_path / "oil" / "wtsim.out")
    yaw = d[:, names.index("NacYaw")]
    assert np.all(yaw[d[:, 0] <= y["at_s"]] == 0.0) and 3.0 < yaw[-1] < 6.0    # the yaw drives turned it
    trips = [e for e in s["operator"]["events"] if e["kind"] == "trip"]
    assert trips and trips[0]["code"] == 5 and trips[0]["t"] > f["at_s"] + 9.0


@pytest.mark.slow
def test_view_slider_equals_out_file(browser, tmp_path):
    from wtsim.model.run import run_from_options
    from wtsim.session import simulate
    from wtsim.ui.server import UiServer
    from wtsim.ui.view import RunView
    res = simulate(run_from_options({"controller": "rosco", "wind": "step:8,14@60", "tmax": 120.0, "plot": False}),
                   tmp_path / "default")                  # the `make run` case
    srv = UiServer(RunView(tmp_path / "default"), "127.0.0.1", 0)
    try:
        browser.get(f"http://127.0.0.1:{srv.port}/")
        _wait(browser, lambda d: d.execute_script("return !!window.wtsimSeek"), 60)
        browser.execute_script("window.wtsimSeek(90)")
        _wait(browser, lambda d: d.execute_script("return document.body.dataset.shownT") == "90", 30)
        shown = {e.get_attribute("data-key"): e.get_attribute("data-value")
                 for e in browser.find_elements("css selector", "#values td.val")}
        state = _text(browser, "state")
    finally:
        srv.close()
    names, _, d = read_out(res.out_file)
    row = d[int(np.flatnonzero(d[:, 0] == 90.0)[0])]
    assert len(shown) == len(names) - 1
    for j, name in enumerate(names[1:], start=1):
        assert float(shown[name]) == row[j], name
    assert state == "production" and row[names.index("SupState")] == 2
