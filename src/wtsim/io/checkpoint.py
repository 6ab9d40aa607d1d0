"""Checkpoint and restart of a run: ``wtsim run ... --checkpoint-every S`` and
``wtsim run --resume DIR``.

Every ``S`` simulated seconds the run writes ``OUT/checkpoint/checkpoint.npz``: one file,
written to a temporary file, ``fsync``-ed and renamed over the previous one, so a run killed
at any instant (SIGKILL) leaves its last complete checkpoint.  It holds

* the base-step counter and the scheduler's state store, signal buffer and input scratch
  (:mod:`wtsim.sim.store`, :mod:`wtsim.sim.scheduler`): the state of every compiled block,
  so of the plant, the devices, the supervisor, the scenario's progress (its faults and
  commands are timed parameters of the blocks) and the built-in controller;
* the random generators' state: numpy's global one (``np.random.seed(run.seed)``); the
  stochastic sources draw their realisations (turbulence, waves) from the seed when the
  plant is built and the sensor noise is counter based, so the rebuilt plant has them;
* the runner's own: the output writer's byte position and row count, the recorder's rows,
  the run description (its record and digest) and the plant's layout.  The rows the run
  recorded, from which ``summary.json``'s statistics come, are kept as float64 in
  ``OUT/checkpoint/rows.f64`` (memory-mapped, cut back to the checkpoint's rows on resume),
  so the statistics of a resumed run are those of the uninterrupted one;
* a DISCON controller's host side (the swap array, host vector, last measurements, call
  count, messages) and the controller's own state through the Bladed interface: called with
  iStatus -8 the controller saves its state, with -9 it restores it.  ROSCO 2.10 implements
  both (``DISCON.F90``; ``ROSCO_IO.f90`` ``WriteRestartFile`` / ``ReadRestartFile``) in the
  file ``<root><n>.RO.chkp``, root = avcOUTNAME without its extension, n =
  NINT(time / DT) of the call's swap records 2 and 3; both calls are also time steps.  The
  controller sample at a checkpoint is made with -8 in place of 1, so a run that writes
  checkpoints is the run that writes none; the file's bytes go into the checkpoint.  The
  resumed run writes them back and makes its first sample with -9.  ROSCO saves in the
  middle of its call, after reading the swap array and filtering the measurements, so the
  -9 call filters that sample's measurements a second time: a ROSCO restart is close to,
  not bit for bit, the uninterrupted run (ROSCO's own restart test, ``test_checkpoint.py``,
  compares GenPwr in relative L2 norm).  ROSCO 2.10 also closes its debug files at any
  call with iStatus < 0 (``Debug``) and gfortran would write the rest to ``fort.N`` in the
  working folder, so a checkpointed run sets ``LoggingLevel`` 0 in the run's copy of
  ``DISCON.IN``.

``--resume DIR`` rebuilds the run of the checkpoint (any run option given must leave it
unchanged), restores the state, cuts ``wtsim.out`` back to the checkpoint's position and
appends: the joined file of a built-in-controller run is byte for byte the uninterrupted
run's.  The checkpoint is checked whole (its entries' kinds and sizes, its step inside the
run, the plant's layout, the controller's state) before the outputs are touched: a
truncated, damaged or foreign file is one line and exit code 2, the killed run's files
left as they were.

An FMU controller (:mod:`wtsim.control.fmu`) that declares it can get, set and serialize
its state (FMI 2.0 ``canGetAndSetFMUstate`` and ``canSerializeFMUstate``, FMI 3.0
``canGetAndSetFMUState`` and ``canSerializeFMUState``; FMI 2.0 standard section 2.1.8, FMI
3.0 section 2.2.7) has that state, as the bytes of ``fmi2SerializeFMUstate`` /
``fmi3SerializeFMUState``, in the checkpoint: taken before the checkpoint step's controller
sample (after the FMU's last ``doStep``), deserialized and set on resume before the run's
outputs are opened, so the resumed run steps it on from where it was: the joined
``wtsim.out`` is the uninterrupted run's.  An FMU that does not declare both is refused at
the start.  A network controller (UDP bridge) keeps its state in another process (the
bridge's protocol has no save or restore) and a DISCON library other than ROSCO names its
restart file its own way: both are refused too.  A Modbus client's register writes are not
saved.
"""
from __future__ import annotations

import json
import math
import os
import threading
import time
from pathlib import Path

import numpy as np

from wtsim.derived_cache import save_npz
from wtsim.errors import ConfigError, ControllerError
from wtsim.sim.runner import DiskRows

__all__ = ["Checkpointing", "resume_run", "CHECKPOINT_DIR", "CHECKPOINT_FILE", "read_checkpoint_meta"]

CHECKPOINT_DIR = "checkpoint"
CHECKPOINT_FILE = "checkpoint.npz"
ROWS_FILE = "rows.f64"
FORMAT = 1
_NEVER = 1 << 62
#: ROSCO 2.10 builds its restart file name in a CHARACTER(128) (ROSCO_IO.f90)
ROSCO_NAME_CHARS = 128


class PersistentRows(DiskRows):
    """:class:`~wtsim.sim.runner.DiskRows` in a file that stays: ``OUT/checkpoint/rows.f64``,
    float64 rows of ``n_cols``; a resumed run maps it again from row ``rows`` on."""

    def __init__(self, path: Path, n_cols: int, max_rows: int, rows: int = 0) -> None:
        self.path = Path(path)
        if rows == 0:
            self.path.unlink(missing_ok=True)
        super().__init__(self.path.parent, n_cols, max(int(max_rows), int(rows)))
        self.rows = int(rows)

    def _map(self, n_rows: int) -> np.ndarray:
        need = n_rows * self.n_cols * 8
        mode = "r+b" if self.path.exists() else "w+b"
        with open(self.path, mode) as fh:
            if os.fstat(fh.fileno()).st_size < need:
                fh.truncate(need)
        return np.memmap(self.path, dtype=np.float64, mode="r+", shape=(n_rows, self.n_cols))

    def sync(self) -> None:
        self._mm.flush()


def _rosco_root(outname: str) -> str:
    """ROSCO's RootName: avcOUTNAME without its extension (``GetRoot``)."""
    dot, sep = outname.rfind("."), outname.rfind("/")
    return outname[:dot] if dot > sep else outname


def _rosco_step(t: float, dt_controller: float) -> int:
    """n of ROSCO's restart file name: NINT(time / DT) of swap records 2 and 3 (float32)."""
    return int(np.rint(float(np.float32(t)) / float(np.float32(dt_controller))))


def rosco_restart_file(outname: str, t: float, dt_controller: float) -> Path:
    """The file ROSCO 2.10 saves its state to at a -8 call at time ``t`` and reads at -9."""
    return Path(f"{_rosco_root(outname)}{_rosco_step(t, dt_controller)}.RO.chkp")


def rosco_logging_off(param_file: Path) -> bool:
    """Set ``LoggingLevel`` to 0 in a (the run's own copy of) ROSCO DISCON.IN; True if it was on."""
    lines = Path(param_file).read_text(encoding="utf-8", errors="replace").splitlines(keepends=True)
    changed = False
    for i, line in enumerate(lines):
        value, bang, comment = line.partition("!")
        if bang and comment.split()[:1] == ["LoggingLevel"]:
            if value.strip() not in ("0", ""):
                lines[i] = "0" + " " * max(1, len(value) - 1) + bang + comment
                changed = True
    if changed:
        Path(param_file).write_text("".join(lines), encoding="utf-8")
    return changed


def read_checkpoint_meta(path: Path) -> tuple[dict, dict]:
    """(meta, arrays) of a checkpoint file; ConfigError if it is not one."""
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
        meta = json.loads(str(arrays.pop("meta")))
        if not isinstance(meta, dict) or meta.get("format") != FORMAT:
            raise ValueError(f"format {meta.get('format') if isinstance(meta, dict) else meta!r}")
        _validate(meta, arrays)
    except Exception as e:  # noqa: BLE001 - a truncated, corrupted or foreign file (zip, zlib, EOF, JSON)
        first = (str(e).strip().splitlines() or [""])[0][:200]
        raise ConfigError("--resume", "checkpoint", f"expected a wtsim checkpoint (format {FORMAT}); got "
                          f"{path} ({type(e).__name__}: {first})") from None
    return meta, arrays


def _validate(meta: dict, arrays: dict) -> None:
    """A checkpoint's entries are of the kinds and sizes :meth:`Checkpointing._take` writes
    (a damaged file is refused before anything of the run is touched); ValueError if not."""
    def whole(key, lo):
        v = meta.get(key)
        if not (isinstance(v, int) and not isinstance(v, bool) and v >= lo):
            raise ValueError(f"{key} = {v!r}, expected a whole number >= {lo}")
        return v

    def number(d, key, positive):
        v = d.get(key)
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                and (v > 0 if positive else v >= 0)):
            raise ValueError(f"{key} = {v!r}, expected a finite number {'> 0' if positive else '>= 0'}")

    for key, lo in (("k", 1), ("rows", 0), ("out_position", 0), ("out_rows", 0), ("written", 1)):
        whole(key, lo)
    number(meta, "t", False)
    number(meta, "every_s", True)
    if not isinstance(meta.get("run"), dict) or not isinstance(meta.get("run_digest"), str):
        raise ValueError("no run description")
    lay = meta.get("layout")
    if not isinstance(lay, dict):
        raise ValueError("no plant layout")
    for key in ("store", "signals", "scratch", "controller_rate"):
        v = lay.get(key)
        if not (isinstance(v, int) and not isinstance(v, bool) and v >= 0):
            raise ValueError(f"layout {key} = {v!r}")
    number(lay, "dt", True)
    sizes = {"x": (lay["store"], np.float64), "sig": (lay["signals"], np.float64),
             "scratch": (lay["scratch"], np.float64), "rng_keys": (624, np.uint32), "rng_int": (2, np.int64),
             "rng_gauss": (1, np.float64)}
    if "discon" in meta:
        if not isinstance(meta["discon"], dict) or not {"messages", "log_channels", "started"} <= set(meta["discon"]):
            raise ValueError("the DISCON host state incomplete")
        sizes |= {k: (None, None) for k in ("swap", "hv", "last_meas", "stats", "rosco")}
    if "fmu" in meta:
        sizes["fmu_state"] = (None, np.uint8)
    for name, (size, dtype) in sizes.items():
        a = arrays.get(name)
        if a is None or a.ndim != 1 or (size is not None and a.size != size) or (dtype is not None and
                                                                               a.dtype != dtype):
            raise ValueError(f"array {name} missing or of another size or kind"
                             + ("" if a is None else f" ({a.dtype}[{a.size}])"))


def _flat(d, prefix=""):
    out = {}
    if isinstance(d, dict):
        for k, v in d.items():
            out.update(_flat(v, f"{prefix}{k}."))
    else:
        out[prefix[:-1]] = d
    return out


class Checkpointing:
    """Checkpoints of one run (:func:`wtsim.session.simulate`'s ``checkpoint``): made by
    :meth:`new` (``--checkpoint-every``) or :func:`resume_run` (``--resume``)."""

    def __init__(self, out_dir: Path, every_s: float, run, resumed: tuple[dict, dict] | None = None) -> None:
        self.out_dir = Path(out_dir)
        self.dir = self.out_dir / CHECKPOINT_DIR
        self.file = self.dir / CHECKPOINT_FILE
        self.every_s = float(every_s)
        self.run = run
        self.meta, self.arrays = resumed if resumed is not None else (None, None)
        self.written = 0 if self.meta is None else int(self.meta.get("written", 0))
        self.last_at_s = None if self.meta is None else float(self.meta["t"])
        self.write_s = 0.0
        self._dc = None               # the DisconController (ROSCO), if any
        self._fmu = None              # the FmuController, if any (its FMI state saved and restored)
        self._pending = None          # a checkpoint waiting for ROSCO's file (the step after its -8 call)
        self._post_k = None
        self._restored_k = None       # the step the run resumed at
        self._check_restore = False   # ROSCO's -9 call to check at the next post step
        self._thread = None           # the file written beside the stepping (a paced run keeps its pace)
        self._error = None

    # ------------------------------------------------------------------ making
    @classmethod
    def new(cls, out_dir: Path, every_s: float, run) -> Checkpointing:
        """Checkpoints every ``every_s`` simulated seconds of ``run`` into ``out_dir``."""
        check_every(every_s, run)
        return cls(out_dir, every_s, run)

    @property
    def resuming(self) -> bool:
        return self.meta is not None

    @property
    def out_position(self) -> tuple[int, int] | None:
        """Where ``wtsim.out`` continues (:class:`~wtsim.io.outfile.OutFileWriter` ``append_at``)."""
        return None if self.meta is None else (int(self.meta["out_position"]), int(self.meta["out_rows"]))

    # ------------------------------------------------------------- session hooks
    def check(self, diagram, plant, run) -> None:
        """Before anything is written: the plant is the checkpoint's; ROSCO can name its file."""
        from wtsim.control.discon import DisconController
        from wtsim.control.fmu import FmuController
        ctrl = getattr(plant.controller, "controller", None)
        self._dc = ctrl if isinstance(ctrl, DisconController) else None
        self._fmu = ctrl if isinstance(ctrl, FmuController) else None
        self.dt = float(diagram.dt)
        if self.every_s < self.dt:
            raise ConfigError("--checkpoint-every", None, f"expected at least the base step {self.dt:g} s "
                              f"(simulated seconds between checkpoints); got {self.every_s!r}")
        self.rate = int(plant.controller.rate)
        steps = max(1, int(round(self.every_s / self.dt)))
        self.every = max(1, int(round(steps / self.rate))) * self.rate      # at controller samples
        self.n_total = int(round(run.duration_s / self.dt))
        layout = {"store": int(diagram.store.x.size), "signals": int(diagram.sig.size),
                  "scratch": int(diagram.scratch.size), "dt": self.dt, "controller_rate": self.rate}
        self.layout = layout
        self._run_record, self._run_digest = run.record(), run.digest()     # once, not in the step
        if self._dc is not None:
            root = _rosco_root(self._dc.outname)
            longest = len(f"{root}{_rosco_step(run.duration_s, self._dc.dt_controller)}.RO.chkp")
            if longest > ROSCO_NAME_CHARS:
                raise ConfigError("--out", "checkpoint", f"expected an output folder whose path ROSCO 2.10 can "
                                  f"name its restart files in ({ROSCO_NAME_CHARS} characters, "
                                  f"{ROSCO_NAME_CHARS - longest + len(str(self.out_dir.absolute()))} for the "
                                  f"folder); got {str(self.out_dir.absolute())!r}")
        if self.meta is not None:
            if self.meta["layout"] != layout:
                raise ConfigError("--resume", "checkpoint", f"expected a checkpoint of this plant ({layout}); "
                                  f"got one of {self.meta['layout']} (written by another wtsim?)")
            self._check_resumed()
        else:
            from wtsim.model.run import write_run_yaml
            self.dir.mkdir(parents=True, exist_ok=True)
            self.file.unlink(missing_ok=True)        # a stale checkpoint of an earlier run here
            write_run_yaml(run, self.dir / "run.yaml")
        for stale in self.dir.glob(".checkpoint.*.tmp"):
            stale.unlink(missing_ok=True)

    def _check_resumed(self) -> None:
        """The checkpoint's step inside this run, its controller state of this controller (the
        FMU's restored here, before any output is touched)."""
        m, a = self.meta, self.arrays
        if not (0 < int(m["k"]) < self.n_total and math.isclose(float(m["t"]), int(m["k"]) * self.dt,
                                                                  rel_tol=1e-9, abs_tol=1e-9)):
            raise ConfigError("--resume", "checkpoint", f"expected a checkpoint inside the run (step 1.."
                              f"{self.n_total - 1} at {self.dt:g} s); got step {m['k']} at t = {m['t']!r} s")
        if not int(m["rows"]) == int(m["out_rows"]) <= int(m["k"]) + 1:
            raise ConfigError("--resume", "checkpoint", f"expected as many recorded rows as output rows, at most "
                              f"one a step ({int(m['k']) + 1}); got {m['rows']} and {m['out_rows']}")
        if self._dc is not None:
            hs = self._dc.host_state()
            bad = [k for k in ("swap", "hv", "last_meas", "stats")
                   if "discon" not in m or a[k].shape != hs[k].shape]
            if bad:
                raise ConfigError("--resume", "checkpoint", f"expected the DISCON host state of this controller "
                                  f"({self._dc.library.path.name}); got {', '.join(bad)} missing or of another size")
        if self._fmu is not None:
            if "fmu" not in m or "fmu_state" not in a:
                raise ConfigError("--resume", "checkpoint", f"expected the state of {self._fmu.label}; got a "
                                  "checkpoint without one")
            try:
                self._fmu.restore_state(a["fmu_state"].tobytes())
            except ControllerError as e:
                raise ConfigError("--resume", "checkpoint", f"expected an FMU state that {self._fmu.path.name} "
                                  f"restores; got {e}") from None
            self._fmu.call_count = int(m["fmu"].get("call_count", 0))

    def rows(self, directory, n_cols: int, max_rows: int) -> PersistentRows:
        """The recorder's rows store (in place of a scratch :class:`DiskRows`)."""
        return PersistentRows(self.dir / ROWS_FILE, n_cols, max_rows,
                              0 if self.meta is None else int(self.meta["rows"]))

    def attach(self, sim, plant, writer) -> None:
        """Restore the checkpoint's state into ``sim`` (resuming) and hook the checkpoints in."""
        self.sim, self.writer = sim, writer
        if self._dc is not None:
            self.rosco_logging_was_on = rosco_logging_off(self._dc.param_file)
            root = Path(_rosco_root(self._dc.outname))
            for stale in root.parent.glob(f"{root.name}*.RO.chkp"):
                stale.unlink(missing_ok=True)
        if self.meta is None:
            sim.hook, sim.hook_k = self._hook, self._next_checkpoint(1)
            return
        m, a, d = self.meta, self.arrays, sim.d
        k = int(m["k"])
        d.store.x[:] = a["x"]
        d.sig[:] = a["sig"]
        d.scratch[:] = a["scratch"]
        sim.k = k
        sim.rec.rows_flushed = int(m["rows"])
        sim.rec.row = 0
        np.random.set_state(("MT19937", a["rng_keys"], int(a["rng_int"][0]), int(a["rng_int"][1]),
                             float(a["rng_gauss"][0])))
        if self._dc is not None:
            self._dc.restore_host_state({"swap": a["swap"], "hv": a["hv"], "last_meas": a["last_meas"],
                                         "stats": a["stats"], **m["discon"]})
            path = rosco_restart_file(self._dc.outname, k * self.dt, self._dc.dt_controller)
            path.write_bytes(a["rosco"].tobytes())
            self._dc.request_status(-9)
            self._check_restore = True
            self._post_k = k + 1
        self._restored_k = k
        sim.hook = self._hook
        sim.hook_k = min(self._next_checkpoint(k + 1), self._post_k or _NEVER)

    def close(self, status: str) -> None:
        """At the end of the run: the last checkpoint on disk; a completed run's rows file goes
        (nothing left to resume)."""
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        if status == "completed":
            (self.dir / ROWS_FILE).unlink(missing_ok=True)

    def summary(self) -> dict:
        out = {"every_s": getattr(self, "every", 0) * getattr(self, "dt", 0.0), "written": self.written,
               "last_at_s": self.last_at_s, "file": str(self.file),
               "write_time_s": round(self.write_s, 4),
               "resumed_from_s": None if self.meta is None else float(self.meta["t"])}
        if self._error is not None:
            out["error"] = f"{type(self._error).__name__}: {self._error}"
        if self._dc is not None:
            out["rosco_logging"] = ("LoggingLevel set to 0: ROSCO 2.10 closes its debug files at its save "
                                    "call (iStatus -8)")
        return out

    # ------------------------------------------------------------------ stepping
    def _next_checkpoint(self, k: int) -> int:
        nxt = -(-int(k) // self.every) * self.every
        return nxt if nxt < self.n_total else _NEVER

    def _hook(self, sim) -> int:
        k = sim.k
        if self._post_k is not None and k >= self._post_k:
            self._post_k = None
            if self._check_restore:
                self._check_restore = False
                self._after_restore()
            if self._pending is not None:
                self._complete()
        if k % self.every == 0 and 0 < k < self.n_total and k != self._restored_k:
            self._take(sim)
        return min(self._next_checkpoint(k + 1), self._post_k or _NEVER)

    def _take(self, sim) -> None:
        t0 = time.perf_counter()
        d, rec = sim.d, sim.rec
        rec.flush()           # the rows so far to wtsim.out and rows.f64, handed to the operating system
        k = sim.k             # (a killed process loses nothing of them; no fsync in the step)
        state = np.random.get_state()
        meta = {"format": FORMAT, "wtsim_version": _version(), "run_digest": self._run_digest,
                "run": self._run_record, "layout": self.layout, "k": k, "t": k * self.dt,
                "every_s": self.every * self.dt, "rows": int(rec.rows_flushed),
                "out_position": int(self.writer.position), "out_rows": int(self.writer.rows_written),
                "written": self.written + 1, "written_at": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        arrays = {"x": d.store.x.copy(), "sig": d.sig.copy(), "scratch": d.scratch.copy(),
                  "rng_keys": np.asarray(state[1], dtype=np.uint32),
                  "rng_int": np.array([state[2], state[3]], dtype=np.int64),
                  "rng_gauss": np.array([state[4]], dtype=np.float64)}
        if self._fmu is not None:            # the FMU's state after its last step: the next one starts from it
            arrays["fmu_state"] = np.frombuffer(self._fmu.save_state(), dtype=np.uint8)
            meta["fmu"] = {"call_count": int(self._fmu.call_count)}
        if self._dc is None:
            self._write(meta, arrays)
        else:
            hs = self._dc.host_state()
            arrays.update(swap=hs.pop("swap"), hv=hs.pop("hv"), last_meas=hs.pop("last_meas"),
                          stats=hs.pop("stats"))
            meta["discon"] = hs
            self._dc.request_status(-8)          # this sample saves the controller's state
            self._pending = (meta, arrays)
            self._post_k = k + 1
        self.write_s += time.perf_counter() - t0

    def _complete(self) -> None:
        """The step after a -8 call: ROSCO's file into the checkpoint."""
        t0 = time.perf_counter()
        meta, arrays = self._pending
        self._pending = None
        path = rosco_restart_file(self._dc.outname, meta["t"], self._dc.dt_controller)
        if not path.is_file():
            said = "; ".join(self._dc.messages[-3:]) or "no message"
            raise ControllerError(f"{self._dc.library.path.name} wrote no restart file {path} at its save call "
                                  f"(iStatus -8, t = {meta['t']:g} s): {said}")
        arrays["rosco"] = np.frombuffer(path.read_bytes(), dtype=np.uint8)
        self._write(meta, arrays)
        path.unlink(missing_ok=True)
        self.write_s += time.perf_counter() - t0

    def _after_restore(self) -> None:
        """The step after the -9 call: the controller read its file (else it warned)."""
        k = self._restored_k
        path = rosco_restart_file(self._dc.outname, k * self.dt, self._dc.dt_controller)
        path.unlink(missing_ok=True)
        bad = [m for m in self._dc.messages if "checkpoint" in m.lower() and "ROSCO_IO" in m]
        if bad:
            raise ControllerError(f"{self._dc.library.path.name} did not restore its state at t = "
                                  f"{k * self.dt:g} s (iStatus -9): {bad[-1]}")

    def _write(self, meta: dict, arrays: dict) -> None:
        """The checkpoint file, written in a thread beside the stepping (numpy's file writing and
        fsync release the interpreter); the previous one is complete first."""
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        if self._error is not None:
            raise OSError(f"checkpoint {self.file} could not be written: {self._error}") from self._error
        arrays = dict(arrays, meta=np.array(json.dumps(meta)))
        self._thread = threading.Thread(target=self._write_now, args=(arrays,), name="wtsim-checkpoint",
                                        daemon=True)
        self._thread.start()
        self.written = meta["written"]
        self.last_at_s = meta["t"]

    def _write_now(self, arrays: dict) -> None:
        try:
            save_npz(self.file, arrays, compress=False, durable=True)
        except Exception as e:  # noqa: BLE001 - raised by the next checkpoint, noted in the summary
            self._error = e


def _version() -> str:
    from wtsim import __version__
    return __version__


def check_every(every_s, run) -> None:
    """``--checkpoint-every``: a finite number of simulated seconds, a controller that can be saved."""
    if not (isinstance(every_s, (int, float)) and math.isfinite(every_s) and every_s > 0):
        raise ConfigError("--checkpoint-every", None, f"expected a finite number of simulated seconds > 0; "
                          f"got {every_s!r}")
    if not every_s < run.duration_s:
        raise ConfigError("--checkpoint-every", None, f"expected fewer simulated seconds than the run's "
                          f"{run.duration_s:g} s (--tmax), else no checkpoint is written; got {every_s!r}")
    c = run.controller
    if c.startswith("udp://"):
        raise ConfigError("--checkpoint-every", "controller", "expected a controller whose state can be saved "
                          "(builtin, rosco, an FMU that can save its state): a UDP controller keeps its state in "
                          f"its own process; got {c!r}")
    if c.endswith(".fmu"):
        from wtsim.control.fmu import fmu_can_save_state, read_fmu
        md = read_fmu(c)
        if not fmu_can_save_state(md):
            s3 = "S" if md.fmiVersion.startswith("3") else "s"
            raise ConfigError("--checkpoint-every", "controller", f"the FMU cannot save its state: expected an "
                              f"FMU declaring canGetAndSetFMU{s3}tate and canSerializeFMU{s3}tate; got {c!r}")
        return
    if c not in ("builtin", "rosco"):
        raise ConfigError("--checkpoint-every", "controller", "expected --controller builtin or rosco (their "
                          "state can be saved: ROSCO's through the Bladed -8/-9 calls) or an FMU that can save "
                          f"its state; got {c!r}")


def resume_run(folder: Path, options: dict, every_s: float | None = None):
    """(run, :class:`Checkpointing`) to continue the run killed in ``folder`` (``--resume``):
    its checkpoint's run description, with ``options`` (the run options given) leaving it
    unchanged.  ConfigError (exit 2) for a folder without a usable checkpoint."""
    from wtsim.model.run import run_from_options
    folder = Path(folder)
    path = folder / CHECKPOINT_DIR / CHECKPOINT_FILE
    if not path.is_file():
        raise ConfigError("--resume", "checkpoint", f"expected a run folder with {CHECKPOINT_DIR}/"
                          f"{CHECKPOINT_FILE} (a run with --checkpoint-every); got {str(folder)!r}")
    meta, arrays = read_checkpoint_meta(path)
    run = run_from_options(options, meta["run"], path)
    if run.digest() != meta["run_digest"]:
        was, now = _flat(meta["run"]), _flat(run.record())
        changed = sorted(k for k in set(was) | set(now) if was.get(k) != now.get(k))
        if not changed:
            raise ConfigError("--resume", "checkpoint", f"expected a checkpoint whose run description has its "
                              f"digest {meta['run_digest']}; got one of digest {run.digest()} (a damaged file?)")
        raise ConfigError("--resume", "run", f"expected the checkpointed run unchanged (digest "
                          f"{meta['run_digest']}; give --resume without run options); got "
                          f"{', '.join(changed)} changed (digest {run.digest()})")
    rows = folder / CHECKPOINT_DIR / ROWS_FILE
    n_cols = None
    try:
        n_cols = len((folder / "wtsim.out").read_text(encoding="utf-8", errors="replace")
                     .split("\n", 7)[6].split("\t"))
    except (OSError, IndexError):
        pass
    if n_cols is None:
        raise ConfigError("--resume", "wtsim.out", f"expected the run's output file; got none in {str(folder)!r}")
    if not rows.is_file() or rows.stat().st_size < int(meta["rows"]) * n_cols * 8:
        summary = folder / "summary.json"
        status = None
        if summary.is_file():
            try:
                status = json.loads(summary.read_text()).get("status")
            except (OSError, ValueError):
                status = None
        if status == "completed":
            raise ConfigError("--resume", "status", f"expected a run that did not complete; got a completed "
                              f"run in {str(folder)!r} (nothing to resume)")
        raise ConfigError("--resume", ROWS_FILE, f"expected the recorded rows up to the checkpoint "
                          f"({int(meta['rows'])} rows of {n_cols} channels); got "
                          f"{rows.stat().st_size if rows.is_file() else 'no'} bytes")
    if every_s is not None:
        check_every(every_s, run)
    return run, Checkpointing(folder, meta["every_s"] if every_s is None else every_s, run, (meta, arrays))
