"""Real-time lateness with the operator view attached: a paced run (``--realtime``) with
``--ui`` and headless Chromium showing its page for the whole run, against the same run
without the page.  Prints both runs' lateness p50/p99/max and overruns (from their
summary.json), the stepping thread's scheduling policy and the machine's load average
(``os.getloadavg()``) before and after each run as JSON; with ``--write`` also into
``benchmarks/ui_lateness.json`` (the parts measured replace theirs).

    .venv/bin/python benchmarks/ui_lateness.py [TMAX_S] [OUT_DIR] [with_page|without_ui|both] [--write]

TMAX_S defaults to 600 (the issue's 10 minutes).
Needs chromium and chromedriver (Debian packages) and selenium.
"""
from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

WTSIM = Path(sys.executable).parent / "wtsim"
ARGS = ["--realtime", "--controller", "rosco", "--wind", "11.4", "--no-plot"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def with_page(tmax: float, out: Path) -> dict:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    port = _free_port()
    proc = subprocess.Popen([str(WTSIM), "run", *ARGS, "--tmax", str(tmax), "--out", str(out),
                             "--ui", f"127.0.0.1:{port}"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    url = proc.stdout.readline().split()[2]
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
              "--disable-component-update", "--disable-sync", "--no-first-run", "--window-size=1500,1250",
              f"--user-data-dir={tempfile.mkdtemp(prefix='wtsim-chromium-')}"):
        opts.add_argument(a)
    drv = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    try:
        drv.get(url)
        proc.communicate(timeout=tmax + 600)
    finally:
        drv.quit()
    return json.loads((out / "summary.json").read_text())["realtime"]


def without_page(tmax: float, out: Path) -> dict:
    subprocess.run([str(WTSIM), "run", *ARGS, "--tmax", str(tmax), "--out", str(out)], check=True,
                   capture_output=True)
    return json.loads((out / "summary.json").read_text())["realtime"]


if __name__ == "__main__":
    argv = [a for a in sys.argv[1:] if a != "--write"]
    tmax = float(argv[0]) if argv else 600.0
    base = Path(argv[1]) if len(argv) > 1 else Path(tempfile.mkdtemp(prefix="wtsim-ui-lateness-"))
    which = argv[2] if len(argv) > 2 else "both"
    keys = ("lateness_p50_ms", "lateness_p99_ms", "lateness_max_ms", "overruns", "steps", "cpu_load", "scheduling")
    res = {}
    for name, fn in (("with_page", with_page), ("without_ui", without_page)):
        if which not in ("both", name):
            continue
        load0, t0 = os.getloadavg(), time.time()
        r = fn(tmax, base / name)
        load1 = os.getloadavg()
        res[name] = {k: r.get(k) for k in keys} | {
            "sim_time_s": tmax, "measured": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(t0)),
            "wall_s": round(time.time() - t0, 1), "loadavg_1_5_15_before": [round(v, 2) for v in load0],
            "loadavg_1_5_15_after": [round(v, 2) for v in load1]}
    print(json.dumps(res, indent=2))
    if "--write" in sys.argv:
        path = Path(__file__).with_suffix(".json")
        old = json.loads(path.read_text()) if path.exists() else {}
        path.write_text(json.dumps(old | res, indent=2) + "\n")
