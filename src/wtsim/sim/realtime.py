"""Real-time pacing: simulated time held to wall-clock time at the base step.

The real-time runner drives the same :meth:`Simulation.advance` as the batch
runner, one base step at a time.  Step k is *released* at wall time
``t0 + k dt / speed`` (``speed`` 1: real time; 2 or 10: paced faster).  The pacer sleeps until shortly before the release, then spins on
the monotonic clock until it is reached: sleeping alone is too coarse on a
general-purpose kernel, and spinning alone wastes a core.

For each step it records:

* **lateness**: how far after its release the step started (the pacer's jitter
  plus any backlog), in seconds;
* **overrun**: the step finished after the release of the next step, so the
  simulator fell behind wall-clock time.

The first base step (the controller's initial call, which reads its parameter
files) runs before the clock starts, as a real-time target initialises before it
is started.  The recorder writes small blocks (see ``session``) so that writing
the output file never takes a step's budget.

The pacing settings are a :class:`RealtimeSpec`, the ``realtime`` section of a run
description (:mod:`wtsim.model.run`).  The overrun policy is ``warn`` (count it and
carry on; the next steps start late until the backlog is worked off) or ``stop``
(end the run at the first overrun, keeping the outputs).  The clock and the sleep function can be
injected, so the pacing logic is tested with a fake clock.

While it paces, the stepping thread runs at the real-time scheduling priority
``SCHED_FIFO`` :data:`RT_PRIORITY` where the operating system permits it (Linux, as
root or with ``CAP_SYS_NICE`` / an ``RLIMIT_RTPRIO``; environment variable
``WTSIM_RT_PRIORITY``: another priority 1..99, or 0 for none), so that other programs on
the machine (a browser showing the operator view, a compiler) do not delay its steps;
where it is not permitted it runs at the normal priority.  Its former policy is restored
after the paced loop; ``summary.json`` says which it ran at (``realtime.scheduling``).
The kernel's real-time throttling (``/proc/sys/kernel/sched_rt_runtime_us``, 95 % by
default) still leaves the other programs a share of the core if a step never ends.
"""
from __future__ import annotations

import gc
import os
import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field


class RealtimeSpec(BaseModel):
    """How a run is paced (the ``realtime`` section of a run description)."""
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    enabled: bool = Field(False, description="pace simulated time to wall-clock time")
    on_overrun: Literal["warn", "stop"] = Field("warn", description="what an overrun does: count it "
                                                "and carry on, or end the run")
    speed: float = Field(1.0, gt=0, le=100, description="simulated seconds per wall-clock second: 1 is "
                         "real time, 2 or 10 a paced run faster than real time")


#: SCHED_FIFO priority of the paced stepping thread (module docstring)
RT_PRIORITY = 50


def raise_priority() -> tuple[str, tuple | None]:
    """Put the calling thread at SCHED_FIFO (module docstring): (what it runs at, the former
    policy and parameters to restore, or None if unchanged)."""
    env = os.environ.get("WTSIM_RT_PRIORITY", "").strip()
    prio = int(env) if env.isdigit() and int(env) <= 99 else RT_PRIORITY
    if prio == 0:
        return "normal (WTSIM_RT_PRIORITY=0)", None
    try:
        old = (os.sched_getscheduler(0), os.sched_getparam(0))
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(prio))
    except (AttributeError, OSError) as e:        # not Linux, or not permitted
        return f"normal (SCHED_FIFO not permitted: {e})", None
    return f"SCHED_FIFO {prio}", old


def restore_priority(old: tuple | None) -> None:
    if old is not None:
        try:
            os.sched_setscheduler(0, old[0], old[1])
        except OSError:
            pass


class OverrunStop(RuntimeError):
    """Raised with ``--on-overrun stop`` at the first overrun."""


@dataclass
class RealtimeStats:
    period_s: float
    lateness_s: list[float] = field(default_factory=list)
    overruns: int = 0
    steps: int = 0
    wall_s: float = 0.0
    busy_s: float = 0.0
    max_step_s: float = 0.0
    overrun_at_s: list[float] = field(default_factory=list)     # simulated times (first 100)
    scheduling: str = "normal"                                   # the paced thread's policy

    def summary(self) -> dict:
        lat = np.asarray(self.lateness_s) if self.lateness_s else np.zeros(1)
        return {
            "period_ms": 1e3 * self.period_s,
            "steps": self.steps,
            "lateness_p50_ms": float(1e3 * np.percentile(lat, 50)),
            "lateness_p99_ms": float(1e3 * np.percentile(lat, 99)),
            "lateness_max_ms": float(1e3 * lat.max()),
            "overruns": int(self.overruns),
            "overrun_at_s": [round(v, 4) for v in self.overrun_at_s],
            "max_step_ms": 1e3 * self.max_step_s,
            "wall_time_s": self.wall_s,
            "cpu_load": self.busy_s / self.wall_s if self.wall_s > 0 else 0.0,
            "scheduling": self.scheduling,
        }


class Pacer:
    """Sleep-then-spin pacing on a monotonic clock (seconds)."""

    def __init__(self, period_s: float, clock=time.monotonic, sleep=time.sleep,
                 spin_s: float = 0.0015) -> None:
        if period_s <= 0:
            raise ValueError("period must be > 0")
        self.period = float(period_s)
        self.clock = clock
        self.sleep = sleep
        self.spin = float(spin_s)
        self.t0 = None

    def start(self) -> None:
        self.t0 = self.clock()

    def release(self, k: int) -> float:
        return self.t0 + k * self.period

    def wait_for(self, k: int) -> float:
        """Block until step k's release; return the wall time it starts at."""
        target = self.release(k)
        now = self.clock()
        if target - now > self.spin:
            self.sleep(target - now - self.spin)
            now = self.clock()
        while now < target:
            now = self.clock()
        return now


def run_realtime(sim, tmax: float, spec: RealtimeSpec = RealtimeSpec(), progress=None,
                 progress_every_s: float = 1.0, pacer: Pacer | None = None) -> RealtimeStats:
    """Run ``sim`` to ``tmax`` paced to wall-clock time as ``spec`` says (see module docstring)."""
    on_overrun = spec.on_overrun
    dt = sim.d.dt
    pacer = pacer or Pacer(dt / spec.speed)         # the wall-clock period of one base step
    stats = RealtimeStats(pacer.period)
    n_total = int(round(tmax / dt))
    every = max(1, int(round(progress_every_s / dt)))
    clock = pacer.clock
    if sim.k == 0 and n_total > 0:
        sim.advance(1)      # initialisation step (first controller call, file reading), unpaced
    # no cyclic garbage collection inside the paced loop: a full collection can take
    # tens of milliseconds; the loop allocates no reference cycles
    gc_was_enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    stats.scheduling, old_policy = raise_priority()
    pacer.start()
    k0 = sim.k
    try:
        for i in range(n_total - k0):
            start = pacer.wait_for(i)
            stats.lateness_s.append(start - pacer.release(i))
            sim.advance(1)
            end = clock()
            stats.busy_s += end - start
            stats.steps += 1
            if end - start > stats.max_step_s:
                stats.max_step_s = end - start
            if end > pacer.release(i + 1):
                stats.overruns += 1
                if len(stats.overrun_at_s) < 100:
                    stats.overrun_at_s.append(sim.t)
                if on_overrun == "stop":
                    raise OverrunStop(f"real-time overrun at t = {sim.t:.3f} s: step took "
                                      f"{1e3 * (end - start):.2f} ms, period {1e3 * dt:.2f} ms")
            if progress is not None and (i + 1) % every == 0:
                progress(sim.t, clock() - pacer.t0, stats)
    finally:
        stats.wall_s = clock() - pacer.t0
        restore_priority(old_policy)
        if gc_was_enabled:
            gc.enable()
    return stats
