"""Soak: a day of simulated operation of the complete plant at full speed, checked for
what goes wrong only in long runs (not part of ``make test``; issue "never a traceback,
never lost work").

The run: ``wtsim run`` with ROSCO, the flexible structure, the devices and the DFIG, in
turbulent wind re-seeded every 10 minutes (``turbulent:MEAN,CLASS,reseed=600``), for
``--hours`` simulated hours (24 by default), outputs every ``--dt-out`` seconds.  While it
runs, the script samples the process's resident memory (``/proc``) with the simulated time
reached (the last row of ``wtsim.out``).  Afterwards it checks and reports:

* **no NaN**: every value of every channel finite;
* **outputs complete**: one row per output interval from 0 to the end, no gap;
* **energy balance closed**: over every hour and the whole run, the aerodynamic work
  on the rotor against where it went:

      int RtAeroPwr dt = int (GenPwr + ElLoss + GbxLoss + HSSBrTq w_g) dt + Delta E_kin + r

  with the drive train's kinetic energy E_kin = (J_rotor w_r^2 + J_gen w_g^2) / 2 from the
  turbine deck's rotor and generator inertias; r relative to the
  aerodynamic work is the closure error (the flexible drive train's elastic energy and
  the structure's own damping are not in the sum: bounded, and small against an hour's
  work);
* **temperatures bounded**: every temperature channel's maximum per hour, and the last
  hours' maximum no higher than the day's first hours' by more than a few kelvin (no drift);
* **memory flat**: resident size growth after the first simulated hour under 5 %, for the
  run's own (anonymous) memory; the recorded rows are a memory-mapped file whose touched
  pages count as file-backed resident memory (page cache, on disk) and grow with the rows
  by design: both are reported.

    .venv/bin/python benchmarks/soak.py [--hours 24] [--mean 12] [--out DIR]

Writes ``benchmarks/soak.json`` (with ``--record``) and prints the figures.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

WTSIM = Path(sys.executable).parent / "wtsim"
HERE = Path(__file__).resolve().parent


def _rss_bytes(pid: int) -> tuple[int, int, int] | None:
    """(resident, anonymous resident, file-backed resident) bytes of a process: the recorded
    rows are a memory-mapped file (wtsim.sim.runner.DiskRows), whose touched pages count as
    file-backed resident memory (page cache the kernel can drop), not as memory the run holds."""
    want = {"VmRSS:": 0, "RssAnon:": 1, "RssFile:": 2}
    got = [0, 0, 0]
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            k = line.split(None, 1)[0] if line else ""
            if k in want:
                got[want[k]] = int(line.split()[1]) * 1024
    except OSError:
        return None
    return tuple(got) if got[0] else None


def _last_time(out: Path) -> float | None:
    """Simulated time of the last complete row of a growing wtsim.out."""
    try:
        with out.open("rb") as f:
            f.seek(0, os.SEEK_END)
            n = f.tell()
            f.seek(max(0, n - 65536))
            lines = f.read().split(b"\n")
    except OSError:
        return None
    for ln in reversed(lines[:-1]):         # the last piece may be a partial row
        tok = ln.split()
        if tok:
            try:
                return float(tok[0])
            except ValueError:
                return None
    return None


def run(turbine: str, hours: float, mean: float, turb: str, dt_out: float, out: Path, seed: int) -> dict:
    tmax = 3600.0 * hours
    cmd = [str(WTSIM), "run", "--turbine", turbine, "--controller", "rosco", "--structure", "linear", "--devices",
           "--generator", "dfig", "--wind", f"turbulent:{mean:g},{turb},reseed=600", "--seed", str(seed),
           "--tmax", f"{tmax:g}", "--dt-out", f"{dt_out:g}", "--no-plot", "--out", str(out)]
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    samples = []                              # (wall s, simulated s, rss, anon, file bytes)
    while proc.poll() is None:
        rss = _rss_bytes(proc.pid)
        ts = _last_time(out / "wtsim.out")
        if rss is not None and ts is not None:
            samples.append((time.monotonic() - t0, ts, *rss))
        time.sleep(5.0)
    log = proc.stdout.read()
    return {"cmd": " ".join(cmd[1:]), "exit_code": proc.returncode, "wall_s": time.monotonic() - t0,
            "samples": samples, "log_tail": log.strip().splitlines()[-6:]}


def _read(out: Path):
    import pandas as pd
    path = out / "wtsim.out"
    with path.open() as f:
        head = [next(f) for _ in range(12)]
    i_names = next(i for i, ln in enumerate(head) if ln.split()[:1] == ["Time"])
    names = head[i_names].split()
    units = head[i_names + 1].split()
    df = pd.read_csv(path, sep=r"\s+", skiprows=i_names + 2, header=None, names=names,
                     engine="c", dtype=np.float64)
    return df, dict(zip(names, units))


def energy_balance(df, j_rotor: float, j_gen: float, window_s: float) -> list[dict]:
    """Closure of the drive train's energy balance per window (see module docstring)."""
    t = df["Time"].to_numpy()
    aero = 1e3 * df["RtAeroPwr"].to_numpy()
    sink = 1e3 * (df["GenPwr"].to_numpy() + df["ElLoss"].to_numpy() + df["GbxLoss"].to_numpy())
    w_g = df["GenSpeed"].to_numpy() * math.pi / 30.0
    w_r = df["RotSpeed"].to_numpy() * math.pi / 30.0
    sink = sink + 1e3 * df["HSSBrTq"].to_numpy() * np.abs(w_g)
    ekin = 0.5 * (j_rotor * w_r ** 2 + j_gen * w_g ** 2)
    rows = []
    edges = np.arange(t[0], t[-1] + 1e-9, window_s)
    for a, b in zip(edges[:-1], edges[1:]):
        m = (t >= a - 1e-9) & (t <= b + 1e-9)
        e_aero = float(np.trapezoid(aero[m], t[m]))
        e_sink = float(np.trapezoid(sink[m], t[m]))
        d_kin = float(ekin[m][-1] - ekin[m][0])
        r = e_aero - e_sink - d_kin
        rows.append({"from_s": float(a), "to_s": float(b), "aero_MWh": e_aero / 3.6e9,
                     "out_MWh": e_sink / 3.6e9, "dEkin_MWh": d_kin / 3.6e9,
                     "closure": r / e_aero if abs(e_aero) > 0 else float("nan")})
    return rows


def check(turbine: str, out: Path, hours: float, dt_out: float, samples) -> dict:
    from wtsim.model.turbine import load_turbine
    summary = json.loads((out / "summary.json").read_text())
    deck = load_turbine(turbine).deck
    df, units = _read(out)
    t = df["Time"].to_numpy()
    n_expected = int(round(3600.0 * hours / dt_out))      # rows at t = 0 .. tmax - dt_out
    steps = np.diff(t)
    finite = np.isfinite(df.to_numpy())
    res = {"rows": int(len(t)), "rows_expected": n_expected, "t_end_s": float(t[-1]),
           "max_gap_s": float(steps.max()) if steps.size else 0.0,
           "non_finite_values": int((~finite).sum()),
           "non_finite_channels": [c for c, ok in zip(df.columns, finite.all(axis=0)) if not ok]}
    res["outputs_complete"] = bool(len(t) == n_expected and abs(res["max_gap_s"] - dt_out) < 1e-6)
    # energy balance
    j_r, j_g = deck.rotor_inertia_kg_m2, deck.gen_inertia_kg_m2
    hourly = energy_balance(df, j_r, j_g, min(3600.0, t[-1] - t[0]))
    whole = energy_balance(df, j_r, j_g, t[-1] - t[0])[0]
    res["energy_balance"] = {"whole_run": whole, "hourly_closure_max_abs":
                             max(abs(h["closure"]) for h in hourly), "hourly": hourly}
    # temperatures
    temps = [c for c in df.columns if units.get(c, "").strip("()") == "degC"]
    hour = (t // 3600.0).astype(int)
    tmax = {}
    for c in temps:
        v = df[c].to_numpy()
        per_hour = [float(v[hour == h].max()) for h in np.unique(hour)]
        tmax[c] = {"max_degC": float(v.max()), "min_degC": float(v.min()), "per_hour_max": per_hour,
                   "drift_K": float(max(per_hour[-4:]) - max(per_hour[1:5])) if len(per_hour) > 8 else None}
    res["temperatures"] = tmax
    # memory
    smp = np.asarray(samples, float) if samples else np.zeros((0, 5))
    after = smp[smp[:, 1] >= 3600.0] if smp.size else smp
    if len(after) >= 2:
        mem = {}
        for col, name in ((2, "rss"), (3, "anon"), (4, "file")):
            if after.shape[1] > col:
                v1, vmax = after[0, col], after[:, col].max()
                mem[f"{name}_at_1h_MB"], mem[f"{name}_max_after_1h_MB"] = v1 / 1e6, vmax / 1e6
                mem[f"{name}_growth_after_1h"] = (vmax - v1) / v1 if v1 else None
        res["memory"] = mem
    res["real_time_factor"] = summary.get("real_time_factor")
    res["plant_real_time_factor"] = summary.get("plant_real_time_factor")
    res["status"] = summary.get("status")
    res["supervisor_states"] = {int(k): int(n) for k, n in zip(*np.unique(df["SupState"].to_numpy(),
                                                                          return_counts=True))}
    res["trips"] = sorted({int(v) for v in df["SupTrip"].to_numpy() if v != 0})
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--turbine", default="nrel5mw")
    ap.add_argument("--hours", type=float, default=24.0)
    ap.add_argument("--mean", type=float, default=12.0)
    ap.add_argument("--turbulence", default="B")
    ap.add_argument("--dt-out", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/soak"))
    ap.add_argument("--record", action="store_true", help="write benchmarks/soak.json")
    ap.add_argument("--check-only", action="store_true", help="check an existing run in --out")
    a = ap.parse_args()
    if a.check_only:
        f = a.out / "soak_samples.json"
        r = {"samples": json.loads(f.read_text()) if f.is_file() else []}
    else:
        r = run(a.turbine, a.hours, a.mean, a.turbulence, a.dt_out, a.out, a.seed)
        (a.out / "soak_samples.json").write_text(json.dumps(r["samples"]))
        if r["exit_code"] != 0:
            print(json.dumps({k: v for k, v in r.items() if k != "samples"}, indent=1))
    res = {"turbine": a.turbine, "hours": a.hours, "mean_m_s": a.mean, "turbulence": a.turbulence, "dt_out_s": a.dt_out,
           **{k: v for k, v in r.items() if k != "samples"}, **check(a.turbine, a.out, a.hours, a.dt_out, r["samples"])}
    short = {k: v for k, v in res.items() if k not in ("temperatures", "energy_balance")}
    short["energy_balance"] = {k: v for k, v in res.get("energy_balance", {}).items() if k != "hourly"}
    short["temperatures_max_degC"] = {c: round(v["max_degC"], 2) for c, v in res["temperatures"].items()}
    short["temperature_drift_K"] = {c: v["drift_K"] for c, v in res["temperatures"].items()}
    print(json.dumps(short, indent=1))
    if a.record:
        (HERE / "soak.json").write_text(json.dumps(res, indent=1) + "\n")
    return 0 if res.get("exit_code", 0) == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
