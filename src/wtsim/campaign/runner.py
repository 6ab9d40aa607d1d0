"""Running a campaign's cases on dask.distributed (``wtsim campaign``).

Every case of ``<dir>/manifest.json`` is one task: a worker process loads the
scenario and runs it into ``<dir>/results/<case>/``.  Workers use one thread,
so one case per process at a time: a DISCON library such as ROSCO keeps its
state inside the loaded library.  wtsim loads a private copy per case anyway.

* By default the cases run on a ``LocalCluster`` on this machine (one worker per
  core).  ``--scheduler ADDRESS`` uses any running dask scheduler.  Its workers
  need wtsim installed and the campaign folder at the same path, for example on
  a shared file system.
* Start-up is paid once per worker and configuration, not per case.  A worker
  process lives for the whole campaign (and, on an external scheduler, for the
  next ones) and keeps, between cases: its imports (loaded when it joins, by
  :class:`WarmWorker`), the loaded turbines (re-read when a file they come from
  changed), the compiled step modules (kept in ``sys.modules`` by the scheduler's
  code generator) and the per-block cost calibration of each diagram
  (:func:`wtsim.sim.profile.block_costs_us` measures each generated step once per
  process: at the first case of a configuration on that worker).  Each case builds its plant afresh, so no state is shared.
  Cases are dispatched one at a time per worker, each worker staying on one
  configuration (:func:`config_key`: turbine, controller, wind kind, faults,
  models) while that configuration has cases left.
* A worker process that dies during a case (killed, out of memory, a crashing
  controller library) is detected and the case is run again on another worker.
  A case whose run fails, or whose task raises, is also run once more.  Each
  attempt is logged in ``results/<case>/attempts.jsonl``; a case that fails on
  its second attempt is reported as failed with its error, never dropped.  The
  summary lists the retried cases with the reason of each retry.
* Results are resumable.  A case whose ``done.json`` records the same input
  hash (scenario file, process file, wtsim version) and a completed run is
  skipped on a re-run.
* ``<dir>/campaign_summary.json`` holds the campaign's timing: wall time,
  workers, simulated seconds of all cases, the aggregate real-time factor
  (simulated / wall), and per case its wall and stepping time, worker and
  attempts.
"""
from __future__ import annotations

import hashlib
import json
import os
import socket
import time
import uuid
from collections import OrderedDict, deque
from pathlib import Path

from wtsim import __version__

#: attempts per case (the first and one retry)
MAX_ATTEMPTS = 2
#: resubmissions of a case whose worker died before the case started (not an attempt)
_MAX_LOST_STARTS = 5


def case_hash(scenario_file: Path) -> str:
    from wtsim.model.run import load_run
    from wtsim.model.turbine import find_process_file

    sc = load_run(scenario_file)
    h = hashlib.sha256()
    h.update(Path(scenario_file).read_bytes())
    h.update(find_process_file(sc.turbine).read_bytes())
    h.update(__version__.encode())
    return h.hexdigest()


def config_key(run) -> str:
    """What decides a case's plant and its compiled step: the run's record without its
    per-case values (duration, seed, times and magnitudes of the wind and the events).
    Cases with equal keys reuse a worker's compiled modules and calibration."""
    rec = run.record()
    spec = str(rec["wind"]["spec"])
    if ":" in spec:
        kind = spec.split(":", 1)[0]
    else:
        try:
            float(spec)
            kind = "steady"
        except ValueError:
            kind = "file" + os.path.splitext(spec)[1]
    rec["wind"] = {**rec["wind"], "spec": kind}
    rec["faults"] = sorted({f["kind"] for f in rec.get("faults") or []})
    for k in ("duration_s", "seed", "description", "output", "commands"):
        rec.pop(k, None)
    return hashlib.sha256(json.dumps(rec, sort_keys=True, default=str).encode()).hexdigest()[:16]


def is_done(result_dir: Path, digest: str) -> bool:
    f = result_dir / "done.json"
    if not f.is_file():
        return False
    try:
        d = json.loads(f.read_text())
    except ValueError:
        return False
    return d.get("hash") == digest and d.get("status") == "completed"


# --------------------------------------------------------------- worker side
#: per worker process: loaded turbines, configurations seen
_WORKER: dict = {"turbines": {}, "configs": set()}


def _files_signature(files) -> tuple:
    sig = []
    for f in sorted({str(f) for f in files}):
        try:
            st = os.stat(f)
            sig.append((f, st.st_mtime_ns, st.st_size))
        except OSError:
            sig.append((f, None, None))
    return tuple(sig)


def _turbine_files(tb) -> list[Path]:
    """The files a loaded turbine comes from: its process file and its folder, the deck's
    main file and the files it names, the rotor performance table."""
    from wtsim.model.process import resolve_path

    pf = tb.process_file
    files = [p for p in pf.parent.iterdir() if p.is_file()]
    deck = tb.deck
    files.append(deck.fst_file)
    for k, v in (deck.raw.get("Fst") or {}).items():
        if str(k).endswith("File") and isinstance(v, str):
            p = deck.file(k)
            if p.is_file():
                files.append(p)
    try:
        files.append(resolve_path(tb.process.rotor_performance, pf.parent, pf, "rotor_performance"))
    except Exception:  # noqa: BLE001 - an unresolvable reference only weakens the check
        pass
    return files


def worker_turbine(name):
    """The turbine ``name``, loaded once per worker process and kept while none of the
    files it comes from changed (size or modification time).  Returns (turbine, cached)."""
    from wtsim.model.turbine import load_turbine

    key = str(name)
    hit = _WORKER["turbines"].get(key)
    if hit is not None and _files_signature(hit[1]) == hit[2]:
        return hit[0], True
    tb = load_turbine(name)
    files = _turbine_files(tb)
    _WORKER["turbines"][key] = (tb, files, _files_signature(files))
    return tb, False


def warm_worker() -> int:
    """Import what a case needs (once per worker process); returns the process id."""
    import wtsim.control.discon_library  # noqa: F401 - the DISCON call of external controllers
    import wtsim.model.run  # noqa: F401
    import wtsim.session  # noqa: F401
    return os.getpid()


try:
    from distributed.diagnostics.plugin import WorkerPlugin as _WorkerPlugin
except ImportError:  # pragma: no cover - dask is a dependency
    _WorkerPlugin = object


class WarmWorker(_WorkerPlugin):
    """dask worker plugin: the imports of a case as the worker joins (also a restarted one)."""

    name = "wtsim-warm-worker"

    def setup(self, worker=None):
        warm_worker()


def _attempts(result_dir: Path, campaign_id: str) -> list[dict]:
    f = result_dir / "attempts.jsonl"
    if not f.is_file():
        return []
    out = []
    for line in f.read_text().splitlines():
        try:
            a = json.loads(line)
        except ValueError:
            continue
        if a.get("campaign") == campaign_id:
            out.append(a)
    return out


def _log_attempt(result_dir: Path, entry: dict) -> None:
    result_dir.mkdir(parents=True, exist_ok=True)
    with open(result_dir / "attempts.jsonl", "a") as f:
        f.write(json.dumps(entry) + "\n")


def run_case(scenario_file: str, result_dir: str, campaign_id: str = "", attempt: int = 1) -> dict:
    """Run one case (executed on a worker); returns its record.  Raises if the run did
    not complete (the campaign then retries it or reports it)."""
    t0 = time.perf_counter()
    warm_worker()
    from wtsim.model.run import load_run
    from wtsim.session import simulate

    scenario_file, result_dir = Path(scenario_file), Path(result_dir)
    try:
        from distributed import get_worker
        worker = get_worker().address
    except Exception:  # noqa: BLE001 - run outside a dask worker
        worker = None
    start = {"campaign": campaign_id, "attempt": attempt, "event": "start", "pid": os.getpid(),
             "host": socket.gethostname(), "worker": worker, "time": time.time()}
    _log_attempt(result_dir, start)
    digest = case_hash(scenario_file)
    run = load_run(scenario_file)
    cfg = config_key(run)
    warm_config = cfg in _WORKER["configs"]
    turbine, turbine_cached = worker_turbine(run.turbine)
    res = simulate(run, result_dir, turbine=turbine, started_s=t0)
    _WORKER["configs"].add(cfg)
    rec = {"case": result_dir.name, "status": res.status, "hash": digest,
           "error": res.summary.get("error"), "sim_time_s": res.sim_time_s,
           "wall_time_s": time.perf_counter() - t0, "stepping_time_s": res.wall_time_s,
           "time_split": res.summary.get("time_split"), "config": cfg,
           "warm_config": warm_config, "turbine_cached": turbine_cached,
           "worker": worker, "pid": os.getpid(), "attempt": attempt}
    (result_dir / "done.json").write_text(json.dumps(rec, indent=2) + "\n")
    _log_attempt(result_dir, {"campaign": campaign_id, "attempt": attempt, "event": "end",
                              "status": res.status, "pid": os.getpid(), "time": time.time()})
    if res.status != "completed":
        raise RuntimeError(f"case {result_dir.name} {res.status}: {res.summary.get('error')}")
    return rec


# --------------------------------------------------------------- client side
class _Dispatcher:
    """Which case a free worker runs next: one of its own configuration while there are
    any, else the largest configuration no other worker is on, else the largest."""

    def __init__(self, todo):
        self.groups: OrderedDict[str, deque] = OrderedDict()
        for item in sorted(todo, key=lambda c: c["config"]):
            self.groups.setdefault(item["config"], deque()).append(item)
        self.on: dict[str, str] = {}            # worker -> configuration it last ran

    def __len__(self):
        return sum(len(q) for q in self.groups.values())

    def push_front(self, item):
        self.groups.setdefault(item["config"], deque()).appendleft(item)

    def pick(self, worker: str, avoid: dict[str, str], busy_cfgs: set[str]):
        live = {k: q for k, q in self.groups.items() if q}
        # a retry goes to another worker when there is one
        cand = lambda k: [c for c in live[k] if avoid.get(c["name"]) != worker]   # noqa: E731
        own = self.on.get(worker)
        order = ([own] if own in live else []) + \
            sorted((k for k in live if k not in busy_cfgs and k != own), key=lambda k: -len(live[k])) + \
            sorted((k for k in live if k in busy_cfgs and k != own), key=lambda k: -len(live[k]))
        for k in order:
            for c in cand(k):
                live[k].remove(c)
                self.on[worker] = k
                return c
        return None

    def any_for(self, worker: str, avoid: dict[str, str]) -> bool:
        return any(avoid.get(c["name"]) != worker for q in self.groups.values() for c in q)

    def take_any(self):
        for q in self.groups.values():
            if q:
                return q.popleft()
        return None


def run_campaign(campaign_dir: str | Path, scheduler: str | None = None, n_workers: int | None = None,
                 progress=None) -> dict:
    """Run (or resume) every case; returns the campaign summary (also written to
    ``campaign_summary.json``): ``completed``, ``skipped``, ``failed`` {case: error},
    ``retried`` {case: [reason of each retry]}, ``cases`` {case: record}, ``workers``,
    ``wall_time_s``, ``sim_time_s``, ``real_time_factor`` (aggregate: simulated seconds of
    the cases run / wall time) and ``stepping_real_time_factor``."""
    from dask.distributed import Client, LocalCluster, as_completed
    from distributed.scheduler import KilledWorker

    t_start = time.perf_counter()
    cdir = Path(campaign_dir).resolve()
    manifest = json.loads((cdir / "manifest.json").read_text())
    from wtsim.model.run import load_run
    todo, skipped = [], []
    for c in manifest["cases"]:
        sf = cdir / c["scenario"]
        rd = cdir / "results" / c["name"]
        if is_done(rd, case_hash(sf)):
            skipped.append(c["name"])
        else:
            todo.append({"name": c["name"], "scenario": str(sf), "dir": str(rd),
                         "config": config_key(load_run(sf)), "attempt": 1, "lost": 0})
    campaign_id = uuid.uuid4().hex[:12]
    out = {"campaign_id": campaign_id, "completed": [], "skipped": skipped, "failed": {}, "retried": {},
           "cases": {}, "workers": 0, "wall_time_s": 0.0, "cluster_start_s": 0.0, "sim_time_s": 0.0,
           "stepping_time_s": 0.0, "real_time_factor": None, "stepping_real_time_factor": None,
           "scheduler": scheduler or "LocalCluster"}
    if not todo:
        _write_summary(cdir, out, t_start)
        return out
    import dask
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        # a worker lost during a case fails that task at once (KilledWorker); the retry is ours.
        # No statistical profiler in the workers: it samples the stepping thread's stack
        # every 10 ms, waiting for the GIL held by the compiled step.  No MALLOC_TRIM_THRESHOLD_
        # (dask's default 64 KiB): set, it turns off glibc's adaptive mmap threshold, and every
        # large numpy temporary of the model build (turbulence synthesis) is mapped and faulted in
        # afresh, several times slower than in a plain process.
        environ = {k: v for k, v in dask.config.get("distributed.nanny.pre-spawn-environ", {}).items()
                   if k != "MALLOC_TRIM_THRESHOLD_"}
        with dask.config.set({"distributed.scheduler.allowed-failures": 0,
                              "distributed.worker.profile.enabled": False,
                              "distributed.nanny.pre-spawn-environ": environ}):
            cluster = LocalCluster(n_workers=n_workers or max(1, os.cpu_count() or 1), threads_per_worker=1,
                                   processes=True, dashboard_address=None)
        client = Client(cluster)
    workers_seen: set[str] = set()
    try:
        client.register_plugin(WarmWorker(), name=WarmWorker.name)
        out["cluster_start_s"] = time.perf_counter() - t_start
        disp = _Dispatcher(todo)
        avoid: dict[str, str] = {}                  # case -> worker its last attempt died on / failed on
        inflight: dict = {}                          # future -> (item, worker)
        ac = as_completed()
        done_n, total = 0, len(todo)

        def fill():
            info = client.scheduler_info(n_workers=-1)["workers"]
            addrs = sorted(info)
            workers_seen.update(addrs)
            busy_cfgs = {it["config"] for it, _ in inflight.values()}
            # one case per worker thread (LocalCluster workers have one)
            slots = [w for w in addrs for _ in range(max(1, int(info[w].get("nthreads") or 1))
                                                     - sum(1 for _, x in inflight.values() if x == w))]
            for w in slots:
                item = disp.pick(w, avoid, busy_cfgs)
                if item is None and len(addrs) == 1:
                    item = disp.take_any()          # the only worker left: no other to prefer
                if item is None:
                    continue
                busy_cfgs.add(item["config"])
                fut = client.submit(run_case, item["scenario"], item["dir"], campaign_id, item["attempt"],
                                    key=f"case-{item['name']}-{campaign_id}-{item['attempt']}-{item['lost']}",
                                    workers=[w], allow_other_workers=True, pure=False, retries=0)
                inflight[fut] = (item, w)
                ac.add(fut)

        while True:
            fill()
            if not inflight:
                if not len(disp):
                    break
                client.wait_for_workers(1, timeout=120)
                continue
            fut = next(ac)
            item, w = inflight.pop(fut)
            name = item["name"]
            try:
                rec = fut.result()
                rec["attempts"] = item["attempt"]
                out["completed"].append(name)
                out["cases"][name] = rec
                finished = True
            except Exception as e:  # noqa: BLE001 - reported per case
                finished = False
                started = [a for a in _attempts(Path(item["dir"]), campaign_id)
                           if a.get("event") == "start" and a.get("attempt") == item["attempt"]]
                if isinstance(e, KilledWorker) and not started and item["lost"] < _MAX_LOST_STARTS:
                    item["lost"] += 1                 # lost before it began: not an attempt
                    disp.push_front(item)
                else:
                    why = (f"worker process died during the case ({w}; KilledWorker)"
                           if isinstance(e, KilledWorker) else f"{type(e).__name__}: {e}")
                    if item["attempt"] < MAX_ATTEMPTS:
                        out["retried"].setdefault(name, []).append(why)
                        avoid[name] = w
                        item["attempt"] += 1
                        disp.push_front(item)
                    else:
                        out["failed"][name] = why
                        out["cases"][name] = _failed_record(Path(item["dir"]), name, why, item["attempt"], w)
                        finished = True
            fut.release()
            del fut
            if finished:
                done_n += 1
                if progress is not None:
                    progress(done_n, total, name, name in out["failed"])
        # a task rescheduled by an external scheduler (its own allowed-failures) shows
        # as an earlier attempt that started and never ended
        for name, rec in out["cases"].items():
            if name in out["retried"] or name in out["failed"]:
                continue
            starts = [a for a in _attempts(cdir / "results" / name, campaign_id) if a.get("event") == "start"]
            if len(starts) > 1:
                out["retried"][name] = [f"worker lost during the case (rerun by the scheduler; "
                                        f"{len(starts) - 1} earlier start(s))"]
    finally:
        out["workers"] = len(workers_seen) if scheduler else (n_workers or max(1, os.cpu_count() or 1))
        client.close()
        if cluster is not None:
            cluster.close()
    _write_summary(cdir, out, t_start)
    return out


def _failed_record(result_dir: Path, name: str, why: str, attempts: int, worker: str) -> dict:
    rec = {"case": name, "status": "failed", "error": why, "attempts": attempts, "worker": worker}
    done = result_dir / "done.json"
    if done.is_file():
        try:
            prev = json.loads(done.read_text())
            for k in ("sim_time_s", "wall_time_s", "stepping_time_s", "time_split"):
                if k in prev:
                    rec[k] = prev[k]
        except ValueError:
            pass
    if not done.is_file() or rec.get("sim_time_s") is None:
        result_dir.mkdir(parents=True, exist_ok=True)
        done.write_text(json.dumps(rec, indent=2) + "\n")
    return rec


def _write_summary(cdir: Path, out: dict, t_start: float) -> None:
    """Totals of the cases run now: the aggregate real-time factor is their simulated
    seconds over the campaign's wall time (cluster start included)."""
    wall = time.perf_counter() - t_start
    recs = [r for r in out["cases"].values() if r.get("sim_time_s") is not None]
    sim = sum(float(r["sim_time_s"]) for r in recs)
    step = sum(float(r.get("stepping_time_s") or 0.0) for r in recs)
    out["wall_time_s"] = wall
    out["sim_time_s"] = sim
    out["stepping_time_s"] = step
    out["real_time_factor"] = sim / wall if recs and wall > 0 else None
    out["stepping_real_time_factor"] = sim / step if step > 0 else None
    if out["real_time_factor"] and out["stepping_real_time_factor"] and out["workers"]:
        # of the ideal: every worker stepping all the time at the cases' own stepping factor
        out["efficiency"] = out["real_time_factor"] / (out["workers"] * out["stepping_real_time_factor"])
    out["wtsim_version"] = __version__
    (cdir / "campaign_summary.json").write_text(json.dumps(out, indent=2, default=str) + "\n")
