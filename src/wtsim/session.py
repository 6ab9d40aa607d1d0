"""One simulation run into an output folder: build, run, record, summarise.

Shared by the CLI, the benchmarks and the tests.  Whatever happens (normal end,
Ctrl-C, a controller failure, a numerical error), the rows simulated so far are
in ``<out>/wtsim.out`` and ``summary.json`` says how the run ended.

``summary.json`` times the run two ways: the stepping alone (``wall_time_s``,
``real_time_factor``) and end to end (``end_to_end_time_s``,
``end_to_end_real_time_factor``: from the start of the command, or of :func:`simulate`,
to the outputs written), with the split of the end-to-end time in ``time_split``:
``imports_s`` (the command's start up to the run's: its imports and options),
``model_build_s`` (turbine, plant and diagram, the BEM surface and working points
read from their cache or computed), ``compile_s`` (the step functions compiled or
loaded from numba's cache, and the per-block cost calibration, which loads each
block's own kernels), ``stepping_s`` and ``writing_s`` (the out file closed, the
statistics, ``run.yaml``, ``plot.png``).  The parts add up to the whole.
"""
from __future__ import annotations

import contextlib
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wtsim import __version__
from wtsim.io.channels import CHANNELS, select
from wtsim.io.outfile import OutFileWriter
from wtsim.io.summary import channel_stats, write_summary
from wtsim.model.plant import build_plant
from wtsim.model.run import Run, write_run_yaml
from wtsim.model.scenario import OPERATOR_COMMANDS
from wtsim.model.turbine import Turbine, load_turbine
from wtsim.sim.profile import block_costs_us
from wtsim.sim.realtime import OverrunStop, RealtimeStats, run_realtime
from wtsim.sim.runner import DiskRows, Recorder, Simulation, run_batch
from wtsim.sim.scheduler import Diagram


@dataclass
class RunResult:
    out_dir: Path
    out_file: Path
    summary_file: Path
    status: str                       # "completed", "interrupted", "failed", "overrun"
    sim_time_s: float
    wall_time_s: float
    controller_time_s: float
    names: list[str]
    units: list[str]
    data: np.ndarray
    summary: dict = field(default_factory=dict)
    error: BaseException | None = None

    def channel(self, name: str) -> np.ndarray:
        return self.data[:, self.names.index(name)]


def simulate(run: Run, out_dir: str | Path = "runs/latest", turbine: Turbine | None = None,
             progress=None, *, plot: bool = False, started_s: float | None = None,
             operator=None, checkpoint=None) -> RunResult:
    """Run ``run`` into ``out_dir``; see the module docstring.  ``turbine``: the loaded
    turbine of ``run.turbine`` when the caller has it (e.g. with a process section
    replaced), else it is loaded here.  ``run.seed`` seeds every random source.
    ``plot``: also write ``plot.png`` if ``run.output.plot`` asks for it (the CLI's
    runs; matplotlib is imported only then).  ``started_s``: ``time.perf_counter()`` at
    the start of the command, from which the end-to-end time counts (default: now).
    ``operator``: a live operator (:class:`wtsim.ui.operator.LiveOperator`): it may replace
    blocks of the plant before the diagram is built (``prepare``), steps the run itself
    (``drive``, applying its commands at step boundaries), and gives the run as operated
    (its commands and faults added) for ``summary.json`` and ``run.yaml``.  A run whose
    commands include the operator's yaw or wind commands (:data:`OPERATOR_COMMANDS`, e.g.
    ``wtsim run --from`` a session's summary.json) is stepped by a live operator without a
    page, which applies them at their steps as the session did.
    ``checkpoint``: a :class:`wtsim.io.checkpoint.Checkpointing` (``--checkpoint-every``,
    ``--resume``): it writes checkpoints as the run goes, or continues the run from one,
    appending to its outputs."""
    t_start = time.time()
    t_entry = time.perf_counter()
    started_s = t_entry if started_s is None else float(started_s)
    if turbine is None:
        turbine = load_turbine(run.turbine)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    tmax, realtime = run.duration_s, run.realtime.enabled
    np.random.seed(run.seed)  # reserved for stochastic blocks; they take their own Generator
    plant = build_plant(turbine, run, run_dir=out_dir)
    if operator is None and any(c.command in OPERATOR_COMMANDS for c in run.commands):
        from wtsim.ui.operator import LiveOperator    # yaw and wind commands act between steps
        operator = LiveOperator(speed=None)
    if operator is not None:
        operator.prepare(plant, run, out_dir)
    diagram = Diagram(plant.blocks, plant.dt)
    channels = select(CHANNELS, diagram.signals)
    if checkpoint is not None:            # refuses a checkpoint of another plant (exit 2)
        checkpoint.check(diagram, plant, run)
    dt_out = run.output.dt_out_s
    every = 1 if dt_out is None else max(1, int(round(dt_out / plant.dt)))
    out_file = out_dir / "wtsim.out"
    writer = OutFileWriter(out_file, ["Time"] + [c.name for c in channels],
                           ["s"] + [c.unit for c in channels],
                           description=f"wtsim {__version__}: {turbine.process.name}, "
                                       f"{plant.controller_label}, wind {run.wind.spec}",
                           generated=f"for run {run.digest()}",
                           append_at=None if checkpoint is None else checkpoint.out_position)
    # small blocks in real time: each write stays far below one step's budget
    # the rows for the summary and the result live in a mapped scratch file, not in RAM
    rows = (DiskRows if checkpoint is None else checkpoint.rows)(
        out_dir, len(channels) + 1, int(round(tmax / plant.dt)) // every + 2)
    rec = Recorder(diagram, channels, every=every, capacity=25 if realtime else 8192, sink=writer, keep=rows)
    sim = Simulation(diagram, rec)
    if checkpoint is not None:            # the state of the checkpoint; the checkpoints to write
        checkpoint.attach(sim, plant, writer)
    t_costs = time.perf_counter()
    costs = block_costs_us(diagram)
    compile_s = diagram.compile_time_s + (time.perf_counter() - t_costs)
    rt_stats = None
    status, error = "completed", None
    log = out_dir / "controller.log"
    redirect = contextlib.nullcontext()
    if run.controller != "builtin":
        from wtsim.control.discon_library import redirect_fd_stdout
        redirect = redirect_fd_stdout(log)
    t_wall0 = time.perf_counter()
    try:
        with redirect:
            try:
                if operator is not None:
                    operator.drive(sim, progress=progress)
                elif realtime:
                    rt_stats = RealtimeStats(plant.dt)

                    def rt_progress(t, wall, st):
                        nonlocal rt_stats
                        rt_stats = st
                        if progress is not None:
                            progress(t, wall, st)

                    rt_stats = run_realtime(sim, tmax, run.realtime, progress=rt_progress)
                else:
                    run_batch(sim, tmax, progress=progress)
            finally:
                fin = getattr(plant.controller, "finish", None)
                if fin is not None:
                    with contextlib.suppress(Exception):
                        fin()
    except OverrunStop as e:
        status, error = "overrun", e
    except KeyboardInterrupt as e:
        status, error = "interrupted", e
    except Exception as e:  # noqa: BLE001 - recorded, then re-raised by the caller
        status, error = "failed", e
    finally:
        t_stepped = time.perf_counter()
        rec.flush()
        writer.close()
        diagram.close()
    wall = t_stepped - t_wall0
    if operator is not None:          # the run as operated: replayable with --from
        rt_stats = operator.realtime_stats()
        run = operator.operated_run(run)
    data = rec.data()
    if checkpoint is not None:
        checkpoint.close(status)
    names, units = rec.names, rec.units
    sim_t = sim.t
    ctrl_s = float(getattr(plant.controller, "call_time_s", 0.0))
    stats_from = run.output.stats_from_s
    t_from = (tmax / 2.0) if stats_from is None else float(stats_from)
    summary_extra = {
        "wtsim_version": __version__,
        "status": status,
        "error": None if error is None else f"{type(error).__name__}: {error}",
        "turbine": turbine.process.name,
        "controller": plant.controller_label,
        "run": run.record(),
        "run_digest": run.digest(),
        "started": time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(t_start)),
        "wind": run.wind.spec,
        "generator": run.generator or turbine.process.generator.model,
        "aero": plant.aero_model,
        "structure": plant.structure_model,
        "devices": run.devices,
        "seed": run.seed,
        "dt_s": plant.dt,
        "controller_interval_s": plant.dt * plant.controller.rate,
        "tmax_s": tmax,
        "stats_from_s": t_from,
        "sim_time_s": sim_t,
        "wall_time_s": wall,
        "real_time_factor": sim_t / wall if wall > 0 else math.inf,
        "controller_time_s": ctrl_s,
        # warnings the controller returned (DISCON aviFAIL > 0 with its message), the last 100
        "controller_messages": list(getattr(getattr(plant.controller, "controller", None), "messages", [])),
        "plant_real_time_factor": sim_t / (wall - ctrl_s) if wall > ctrl_s else math.inf,
        "block_cost_us_per_step": {k: round(v, 3) for k, v in costs.items()},
        "initial_operating_point": {
            "wind_m_s": plant.operating_point.wind_m_s,
            "rotor_speed_rad_s": plant.operating_point.rotor_speed_rad_s,
            "pitch_rad": plant.operating_point.pitch_rad,
            "gen_torque_n_m": plant.operating_point.gen_torque_n_m,
            "region": plant.operating_point.region,
        },
    }
    events = getattr(getattr(plant.controller, "controller", None), "events", None)
    if events is not None:
        summary_extra["controller_events"] = events.summary()
    if operator is not None:
        summary_extra["operator"] = operator.summary(status)
    if checkpoint is not None:
        summary_extra["checkpoint"] = checkpoint.summary()
    if rt_stats is not None:
        summary_extra["realtime"] = rt_stats.summary()
        period = rt_stats.period_s         # wall-clock time of one base step as paced
        summary_extra["realtime"]["cpu_load_per_block"] = {
            k: round(v / (1e6 * period), 5) for k, v in costs.items()}
        if hasattr(plant.controller, "controller"):
            n = max(1, getattr(plant.controller.controller, "call_count", 1))
            summary_extra["realtime"]["cpu_load_per_block"][plant.controller.name] = round(
                ctrl_s / n / (period * plant.controller.rate), 5)
    stats = {}
    if data.shape[0] and np.any(data[:, 0] >= t_from):
        stats = channel_stats(data[:, 0], data, names, units, t_from)
    elif data.shape[0]:
        stats = channel_stats(data[:, 0], data, names, units, float(data[0, 0]))
        summary_extra["stats_from_s"] = float(data[0, 0])
    late_error = None               # of the other outputs: raised once the summary is written
    try:
        write_run_yaml(run, out_dir / "run.yaml")
        if plot and run.output.plot and data.shape[0] > 1:
            from wtsim.io.plots import plot_main_channels
            plot_main_channels(names, units, data, out_dir / "plot.png",
                               title=f"{turbine.process.name} - {plant.controller_label} - wind {run.wind.spec}")
    except BaseException as e:  # noqa: BLE001 - the summary still says how the run ended
        late_error = e
    t_written = time.perf_counter()
    e2e = t_written - started_s
    summary_extra["end_to_end_time_s"] = e2e
    summary_extra["end_to_end_real_time_factor"] = sim_t / e2e if e2e > 0 else math.inf
    summary_extra["time_split"] = {
        "imports_s": t_entry - started_s, "model_build_s": t_wall0 - t_entry - compile_s, "compile_s": compile_s,
        "stepping_s": wall, "writing_s": t_written - t_stepped}
    summary_file = out_dir / "summary.json"
    write_summary(summary_file, stats, summary_extra)
    if late_error is not None:
        raise late_error
    import json
    summary = json.loads(summary_file.read_text())
    return RunResult(out_dir, out_file, summary_file, status, sim_t, wall, ctrl_s,
                     names, units, data, summary, error)
