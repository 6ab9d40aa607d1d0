"""Checkpoint and restart, the acceptance case: ``wtsim run --checkpoint-every 60 --tmax 300``
killed (SIGKILL) at about 200 s simulated, then ``wtsim run --resume``; the joined wtsim.out
against the uninterrupted run's (and against an uninterrupted run that writes the same
checkpoints).  Paced (``--realtime --speed``) so that the kill lands mid-run.

    python benchmarks/checkpoint_restart.py [--controller builtin|rosco] [--speed 20] [--out DIR]

Prints one JSON object: the checkpoint the run resumed from, the rows that differ, GenPwr's
relative L2 difference (ROSCO's restart criterion: <= 1e-2) and the largest differences.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np


def wtsim(args: list[str], wait: bool = True):
    code = "import sys; from wtsim.cli import main; sys.argv = ['wtsim'] + sys.argv[1:]; main()"
    p = subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    if wait:
        out, errs = p.communicate()
        if p.returncode != 0:
            raise SystemExit(f"wtsim {' '.join(args)}: exit {p.returncode}\n{out}\n{errs}")
    return p


def last_time(out_file: Path) -> float:
    try:
        with open(out_file, "rb") as fh:
            fh.seek(max(0, os.fstat(fh.fileno()).st_size - 4000))
            lines = fh.read().decode(errors="replace").splitlines()
        for line in reversed(lines[:-1]):          # the last line may be partly written
            try:
                return float(line.split("\t", 1)[0])
            except ValueError:
                continue
    except OSError:
        pass
    return -1.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--controller", default="builtin")
    ap.add_argument("--speed", type=float, default=20.0)
    ap.add_argument("--kill-at", type=float, default=200.0)
    ap.add_argument("--out", type=Path, default=Path("runs/checkpoint_restart"))
    a = ap.parse_args()
    from wtsim.io.checkpoint import read_checkpoint_meta
    from wtsim.io.outfile import read_out
    base = ["run", "--controller", a.controller, "--tmax", "300", "--no-plot", "--realtime", "--speed", str(a.speed)]
    shutil.rmtree(a.out, ignore_errors=True)
    killed, ref, ref_ck = a.out / "killed", a.out / "uninterrupted", a.out / "uninterrupted_checkpointed"
    p = wtsim(base + ["--checkpoint-every", "60", "--out", str(killed)], wait=False)
    while p.poll() is None and last_time(killed / "wtsim.out") < a.kill_at:
        time.sleep(0.01)
    killed_at = last_time(killed / "wtsim.out")
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    meta = read_checkpoint_meta(killed / "checkpoint" / "checkpoint.npz")[0]
    t0 = time.perf_counter()
    wtsim(["run", "--resume", str(killed)])
    resume_wall = time.perf_counter() - t0
    wtsim(base + ["--out", str(ref)])
    wtsim(base + ["--checkpoint-every", "60", "--out", str(ref_ck)])
    res = {"controller": a.controller, "killed_at_s": killed_at, "resumed_from_s": meta["t"],
           "checkpoints_before_kill": meta["written"], "resume_wall_s": round(resume_wall, 2)}
    for name, other in (("uninterrupted", ref), ("uninterrupted_checkpointed", ref_ck)):
        ja = (killed / "wtsim.out").read_bytes()
        jb = (other / "wtsim.out").read_bytes()
        la, lb = ja.splitlines(), jb.splitlines()
        names, _, x = read_out(killed / "wtsim.out")
        _, _, y = read_out(other / "wtsim.out")
        g = names.index("GenPwr")
        diff = np.abs(x - y) if x.shape == y.shape else None
        res[name] = {
            "identical_bytes": ja == jb, "lines": [len(la), len(lb)],
            "differing_lines": sum(1 for u, v in zip(la, lb) if u != v) + abs(len(la) - len(lb)),
            "genpwr_rel_l2": float(np.linalg.norm(x[:, g] - y[:, g]) / np.linalg.norm(y[:, g]))
            if diff is not None else None,
            "genpwr_max_abs_kw": float(diff[:, g].max()) if diff is not None else None,
            "first_differing_time_s": (float(x[np.argmax(diff.max(axis=1) > 0), 0])
                                       if diff is not None and diff.max() > 0 else None),
        }
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
