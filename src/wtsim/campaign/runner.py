"""Running a campaign's cases on dask.distributed (``wtsim campaign``).

Every case of ``<dir>/manifest.json`` is one task: a worker process loads the
scenario and runs it into ``<dir>/results/<case>/``.  Workers use one thread,
so one case per process at a time: a DISCON library such as ROSCO keeps its
state inside the loaded library.  wtsim loads a private copy per case anyway.

* By default the cases run on a ``LocalCluster`` on this machine (one worker per
  core).  ``--scheduler ADDRESS`` uses any running dask scheduler.  Its workers
  need wtsim installed and the campaign folder at the same path, for example on
  a shared file system.
* A case whose run fails, or whose task raises, is retried once.  If it fails
  again it is reported as failed in the summary, never dropped.
* Results are resumable.  A case whose ``done.json`` records the same input
  hash (scenario file, process file, wtsim version) and a completed run is
  skipped on a re-run.
"""
from __future__ import annotations

import hashlib
import json
import time
from pathlib import Path

from wtsim import __version__


def case_hash(scenario_file: Path) -> str:
    from wtsim.model.run import load_run
    from wtsim.model.turbine import find_process_file

    sc = load_run(scenario_file)
    h = hashlib.sha256()
    h.update(Path(scenario_file).read_bytes())
    h.update(find_process_file(sc.turbine).read_bytes())
    h.update(__version__.encode())
    return h.hexdigest()


def is_done(result_dir: Path, digest: str) -> bool:
    f = result_dir / "done.json"
    if not f.is_file():
        return False
    try:
        d = json.loads(f.read_text())
    except ValueError:
        return False
    return d.get("hash") == digest and d.get("status") == "completed"


def run_case(scenario_file: str, result_dir: str) -> dict:
    """Run one case (executed on a worker); returns its record."""
    from wtsim.model.run import load_run
    from wtsim.session import simulate

    scenario_file, result_dir = Path(scenario_file), Path(result_dir)
    digest = case_hash(scenario_file)
    run = load_run(scenario_file)
    t0 = time.perf_counter()
    res = simulate(run, result_dir)
    rec = {"case": result_dir.name, "status": res.status, "hash": digest,
           "error": res.summary.get("error"), "sim_time_s": res.sim_time_s,
           "wall_time_s": time.perf_counter() - t0}
    (result_dir / "done.json").write_text(json.dumps(rec, indent=2) + "\n")
    if res.status != "completed":
        # raise so that dask retries the case once
        raise RuntimeError(f"case {result_dir.name} {res.status}: {res.summary.get('error')}")
    return rec


def run_campaign(campaign_dir: str | Path, scheduler: str | None = None, n_workers: int | None = None,
                 progress=None) -> dict:
    """Run (or resume) every case; returns {"completed": [...], "skipped": [...], "failed": {...}}."""
    from dask.distributed import Client, LocalCluster, as_completed

    cdir = Path(campaign_dir).resolve()
    manifest = json.loads((cdir / "manifest.json").read_text())
    todo, skipped = [], []
    for c in manifest["cases"]:
        sf = cdir / c["scenario"]
        rd = cdir / "results" / c["name"]
        if is_done(rd, case_hash(sf)):
            skipped.append(c["name"])
        else:
            todo.append((c["name"], sf, rd))
    out = {"completed": [], "skipped": skipped, "failed": {}}
    if not todo:
        return out
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        import os
        cluster = LocalCluster(n_workers=n_workers or max(1, os.cpu_count() or 1), threads_per_worker=1,
                               processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        futs = {client.submit(run_case, str(sf), str(rd), retries=1, pure=False, key=f"case-{name}"): name
                for name, sf, rd in todo}
        done = 0
        for fut in as_completed(futs):
            name = futs[fut]
            try:
                fut.result()
                out["completed"].append(name)
            except Exception as e:  # noqa: BLE001 - reported per case
                out["failed"][name] = f"{type(e).__name__}: {e}"
            done += 1
            if progress is not None:
                progress(done, len(todo), name, name in out["failed"])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return out
