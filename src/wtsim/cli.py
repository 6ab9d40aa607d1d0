"""Command-line interface: ``wtsim run``, ``serve``, ``view``, ``init``, ``wind``, ``cp-table``, ``modes``,
``linearize``, ``dlc``, ``campaign``, ``test`` and ``bench``.

``run`` and ``serve`` build one validated run description (:mod:`wtsim.model.run`) from
their options, on top of a scenario file or an earlier run (``--from``).  Bad input
(unknown turbine, malformed process file, bad ``--wind``) stops with one line naming the
file or option, the key, what was expected and what was given, exit code 2, before
anything runs.  A run whose controller fails, or that is interrupted, still writes what it
simulated (exit code 1, or 130 for Ctrl-C); an error of wtsim's own is one line naming the
log with its traceback, exit code 3.
"""
from __future__ import annotations

import gc
import json
import math
import sys
import time
from pathlib import Path
from typing import Optional

import numpy as np
import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

import wtsim
from wtsim.errors import ConfigError, ControllerError, WiringError

err = Console(stderr=True)


class _Commands(typer.core.TyperGroup):
    """wtsim's commands, with click's own parsing errors (a value of the wrong type, an
    unknown or missing option, an unknown command) as wtsim's one line and exit 2."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        from typer.core import _click
        from wtsim.errors import usage_error_text
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except _click.exceptions.NoArgsIsHelpError as e:   # `wtsim` alone: the help (printed), exit 2
            if not standalone_mode:
                raise
            sys.exit(e.exit_code)
        except _click.exceptions.UsageError as e:
            if not standalone_mode:
                raise
            err.print(f"[bold red]error:[/] {escape(usage_error_text(e))}", highlight=False, soft_wrap=True)
            sys.exit(2)
        except OSError as e:
            import errno
            if e.errno != errno.ENAMETOOLONG:             # a name the user gave that no file can have
                raise
            name = str(e.filename or "")
            err.print(f"[bold red]error:[/] {escape(repr(name[:40] + '...'))}: expected a file name the file system "
                      f"accepts ({e.strerror}); got a name of {len(name)} characters", highlight=False, soft_wrap=True)
            sys.exit(2)
        except typer.Abort:
            if not standalone_mode:
                raise
            err.print("Aborted!")
            sys.exit(1)
        if not standalone_mode:
            return rv
        sys.exit(rv if isinstance(rv, int) and not isinstance(rv, bool) else 0)


app = typer.Typer(add_completion=False, no_args_is_help=True, cls=_Commands,
                  help="wtsim: real-time process simulator of a complete wind turbine.")

#: the start of the ``wtsim`` process's command [s, ``time.perf_counter()``], set by
#: :func:`main`: the package's import, the first thing the process did
_main_started_s: float | None = None


def _command_start() -> float:
    """When this command started (``time.perf_counter()``), from which a run's end-to-end
    time counts: in the ``wtsim`` process (:func:`main`) the package's import, the
    imports being part of the command; a command invoked in another program's process
    (``app`` called by the tests) starts now."""
    return _main_started_s if _main_started_s is not None else time.perf_counter()


def _fail(msg: str, code: int) -> None:
    msg = " ".join(str(msg).splitlines())           # one line, whatever a message carries
    err.print(f"[bold red]error:[/] {escape(msg)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def _number(option: str, value: float | None, lo: float, hi: float, what: str) -> None:
    """A finite number in lo..hi for a command option, else one line and exit 2."""
    if value is not None and not (math.isfinite(value) and lo <= value <= hi):
        _fail(f"{option}: expected a finite number in {lo:g}..{hi:g} ({what}); got {value!r}", 2)


def _out_file(option: str, path: Path) -> None:
    """An output file whose folder exists (or can be made), else one line and exit 2."""
    if Path(path).expanduser().is_dir():
        _fail(f"--{option.lstrip('-')}: expected a file name; got the folder {str(path)!r}", 2)
    folder = Path(path).expanduser().parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        _fail(f"{option}: expected a file in a folder that exists or can be made ({e.strerror}); got "
              f"{str(path)!r}", 2)


def _out_dir(option: str, path: Path) -> None:
    """An output folder that exists or can be made, else one line and exit 2."""
    try:
        Path(path).expanduser().mkdir(parents=True, exist_ok=True)
    except OSError as e:
        _fail(f"{option}: expected a folder that exists or can be made ({e.strerror}); got {str(path)!r}", 2)


def _internal_error(e: BaseException, log: Path, recorded: str = "") -> None:
    """An error that is wtsim's, not the input's: the traceback to ``log``, one line, exit 3."""
    import traceback
    log = Path(log)
    try:
        log.parent.mkdir(parents=True, exist_ok=True)
        log.write_text("".join(traceback.format_exception(e)))
        where = f"traceback in {log}"
    except OSError:
        where = "the traceback could not be written"
    first = (str(e).strip().splitlines() or [""])[0]
    _fail(f"internal error: {type(e).__name__}: {first} ({where}{recorded})", 3)


def error_log_path(command: str) -> Path:
    """Where a command's internal-error traceback goes (``~/.cache/wtsim/logs``)."""
    import os
    base = Path(os.environ.get("WTSIM_LOG_DIR", Path.home() / ".cache" / "wtsim" / "logs"))
    return base / f"{time.strftime('%Y%m%d-%H%M%S')}-{command}-{os.getpid()}.log"


def _build_run(options: dict, file: Path | None = None, defaults: dict | None = None):
    """The validated run of the command: ``file``'s (a scenario, run.yaml or summary.json)
    or the command's defaults, with the options given on top (:mod:`wtsim.model.run`)."""
    from wtsim.model.run import read_run_file, run_from_options
    base = read_run_file(file) if file is not None else None
    return run_from_options(options, base, file, defaults)


def _execute(run_desc, out: Path, started_s: float, file: Path | None = None, checkpoint=None,
             ui: str | None = None) -> None:
    """Run, plot, report; the exit code says how the run ended.  ``started_s``: the
    command's start (:func:`_command_start`); ``checkpoint``: a
    :class:`wtsim.io.checkpoint.Checkpointing` (``--checkpoint-every``, ``--resume``); ``ui``:
    HOST:PORT of the live operator view (:mod:`wtsim.ui`)."""
    from wtsim.session import simulate

    operator = server = None
    if ui is not None:
        from wtsim.ui.operator import LiveOperator
        from wtsim.ui.server import UiServer, parse_ui_address
        try:
            host, port = parse_ui_address(ui, run_desc.allow_remote)
            operator = LiveOperator(speed=run_desc.realtime.speed)
            server = UiServer(operator, host, port, allow_remote=run_desc.allow_remote)
        except ConfigError as e:
            _fail(str(e), 2)
        print(f"operator view: {server.url}" + (f"  (commands need the token {server.token})"
                                                 if server.token else ""), flush=True)

    progress = Progress(TextColumn("[bold]t = {task.completed:7.1f} / {task.total:.0f} s"), BarColumn(),
                        TextColumn("{task.fields[rtf]}"), TimeElapsedColumn(), console=err,
                        transient=False, disable=not err.is_terminal)
    try:
        with progress:
            task = progress.add_task("run", total=run_desc.duration_s, rtf="")

            def cb(t: float, wall: float, rt=None) -> None:
                if rt is None:
                    text = f"{t / wall:8.0f}x real time" if wall > 0 else ""
                else:
                    s = rt.summary()
                    text = (f"late p50 {s['lateness_p50_ms']:.2f} ms p99 {s['lateness_p99_ms']:.2f} ms "
                            f"max {s['lateness_max_ms']:.2f} ms, overruns {s['overruns']}, "
                            f"load {100 * s['cpu_load']:.1f} %")
                progress.update(task, completed=t, rtf=text)

            res = simulate(run_desc, out, progress=cb, plot=True, started_s=started_s, checkpoint=checkpoint,
                           operator=operator)
    except ConfigError as e:
        if e.file is None and file is not None and str(e.key or "").startswith(("faults", "commands")):
            e = ConfigError(file, e.key, e.problem)      # a scenario's entry refused by the plant
        _fail(str(e), 2)
    except WiringError as e:
        _fail(str(e), 2)
    except ControllerError as e:
        _fail(str(e), 1)
    finally:
        if server is not None:
            server.close()
    plot = run_desc.output.plot and res.data.shape[0] > 1
    s = res.summary
    split = ", ".join(f"{k[:-2].replace('_', ' ')} {v:.2f} s" for k, v in s["time_split"].items())
    print(f"{s['status']}: {res.sim_time_s:.2f} s simulated in {res.wall_time_s:.2f} s of stepping "
          f"({s['real_time_factor']:.0f}x real time; controller {res.controller_time_s:.2f} s), "
          f"{s['end_to_end_time_s']:.2f} s end to end ({s['end_to_end_real_time_factor']:.1f}x: {split})")
    print(f"outputs: {res.out_file}  {res.summary_file}" + (f"  {res.out_dir / 'plot.png'}" if plot else ""))
    if "realtime" in s:
        r = s["realtime"]
        print(f"real time: lateness p50 {r['lateness_p50_ms']:.3f} ms, p99 {r['lateness_p99_ms']:.3f} ms, "
              f"max {r['lateness_max_ms']:.3f} ms; overruns {r['overruns']}; "
              f"wall {r['wall_time_s']:.3f} s; CPU load {100 * r['cpu_load']:.1f} %")
        loads = ", ".join(f"{k} {100 * v:.2f} %" for k, v in r["cpu_load_per_block"].items())
        print(f"CPU load per block: {loads}")
    if res.status == "interrupted":
        raise typer.Exit(130)
    if res.status == "failed" and not isinstance(res.error, (ConfigError, ControllerError)):
        _internal_error(res.error, res.out_dir / "error.log",
                        f"; outputs up to t = {res.sim_time_s:.3f} s written to {res.out_file}")
    if res.status == "failed" and isinstance(res.error, ConfigError):
        _fail(f"{res.error} (outputs up to t = {res.sim_time_s:.3f} s written to {res.out_file})", 2)
    if res.status in ("failed", "overrun"):
        _fail(f"run stopped at t = {res.sim_time_s:.3f} s: {s['error']} "
              f"(outputs up to there written to {res.out_file})", 1)


_WIND_HELP = ("11.4 | step:8,14@60 | file.wnd | turbulent:MEAN,CLASS[,seed=N][,model=ntm|etm|ewm]"
              "[,scales=iec_ed3|iec_ed2|report][,reseed=S] | file.bts | eog:V[,IB][@T0] | edc+:V[@T0] | ecd-:V[@T0] | "
              "ews-v+:V[@T0] | ramp:U0,U1@T0,T1")


@app.command()
def run(
    scenario: Optional[Path] = typer.Argument(None, help="scenario file (YAML); the options given replace "
                                              "its values"),
    from_: Optional[Path] = typer.Option(None, "--from", help="repeat a run: its summary.json or run.yaml "
                                         "(the options given replace its values)"),
    turbine: Optional[str] = typer.Option(None, help="turbine name, directory with process.yaml, or process "
                                          "file [default: nrel5mw]"),
    controller: Optional[str] = typer.Option(None, help="builtin | rosco | LIB.so:PARAMFILE | CTRL.fmu | "
                                             "udp://HOST:PORT [default: rosco]"),
    wind: Optional[str] = typer.Option(None, help=_WIND_HELP + " [default: step:8,14@60]"),
    shear: Optional[float] = typer.Option(None, help="power-law shear exponent (reference height = hub height)"),
    yaw_error: Optional[float] = typer.Option(None, help="steady wind direction relative to the rotor axis "
                                              "[deg; default 0]"),
    turbulence: Optional[str] = typer.Option(None, help="IEC turbulence category A+/A/B/C: --wind 16 --turbulence B "
                                             "is --wind turbulent:16,B"),
    tmax: Optional[float] = typer.Option(None, help="simulated time [s; default 120]"),
    out: Path = typer.Option(Path("runs/latest"), help="output folder"),
    seed: Optional[int] = typer.Option(None, help="seed of every random source [default: 0]"),
    stats_from: Optional[float] = typer.Option(None, help="statistics over t >= this [s]; default tmax/2"),
    controller_dt: Optional[float] = typer.Option(None, help="controller interval [s]; default the base step"),
    dt_out: Optional[float] = typer.Option(None, help="output interval [s]; default the base step"),
    plot: Optional[bool] = typer.Option(None, "--plot/--no-plot", help="write plot.png of the main channels "
                                        "[default: plot]"),
    realtime: Optional[bool] = typer.Option(None, "--realtime/--no-realtime", help="pace simulated time to "
                                            "wall-clock time [default: no]"),
    on_overrun: Optional[str] = typer.Option(None, help="real-time overrun policy: warn | stop [default: warn]"),
    speed: Optional[float] = typer.Option(None, help="with --realtime: simulated seconds per wall-clock second "
                                          "(2, 10: paced faster than real time) [default: 1]"),
    allow_remote: Optional[bool] = typer.Option(None, "--allow-remote/--no-allow-remote",
                                                help="allow binding a network bridge to a non-loopback address"),
    modbus: Optional[str] = typer.Option(None, help="serve a Modbus TCP server at HOST:PORT (e.g. 127.0.0.1:5020)"),
    generator: Optional[str] = typer.Option(None, help="torque_lag | dfig | dfig_reduced (default: process file)"),
    grid: Optional[str] = typer.Option(None, help="grid events (DFIG): 'dip:0.33,0.2@5 freq:49.5,2@10 phase:10@3'"),
    aero: Optional[str] = typer.Option(None, help="rotor_effective | bem (default: process file)"),
    structure: Optional[str] = typer.Option(None, help="rigid | linear: flexible blades, tower and drive train "
                                            "(report 4.1; default: process file)"),
    sea: Optional[str] = typer.Option(None, help="sea state (offshore turbine): HS,TP[,DIR][,KEY=VALUE...] | "
                                      "regular:H,T[,DIR] | calm"),
    devices: Optional[bool] = typer.Option(None, "--devices/--no-devices", help="peripheral devices and thermal "
                                           "networks in the plant [default: no]"),
    ambient: Optional[float] = typer.Option(None, help="ambient temperature [degC; default 10] (with --devices)"),
    checkpoint_every: Optional[float] = typer.Option(None, help="write a checkpoint every this many simulated "
                                                     "seconds to OUT/checkpoint (builtin, rosco or an FMU that can save its "
                                                     "state)"),
    resume: Optional[Path] = typer.Option(None, help="continue the run killed in this output folder from its "
                                          "last checkpoint, appending to its outputs"),
    ui: Optional[str] = typer.Option(None, "--ui", help="serve the live operator view at HOST:PORT (bare --ui: "
                                     "127.0.0.1:8050); a batch run is paced at --speed (default 1x), "
                                     "changeable on the page"),
) -> None:
    """Run one closed-loop simulation and write wtsim.out, summary.json, run.yaml and plot.png."""
    started_s = _command_start()
    options = {k: v for k, v in locals().items()
               if k not in ("scenario", "from_", "out", "started_s", "checkpoint_every", "resume", "ui")}
    if scenario is not None and from_ is not None:
        _fail("--from: give a scenario file or --from, not both", 2)
    from wtsim.io.checkpoint import Checkpointing, resume_run
    if resume is not None:
        if scenario is not None or from_ is not None:
            _fail(f"--resume: run: expected the run of the checkpoint alone; got also "
                  f"{scenario if scenario is not None else from_}", 2)
        if out != Path("runs/latest") and Path(out).absolute() != Path(resume).absolute():
            _fail(f"--out: expected no --out with --resume (the resumed run appends to its own folder); "
                  f"got {str(out)!r}", 2)
        if ui is not None:
            _fail(f"--ui: expected no live view with --resume (its commands are not in the checkpoint); got {ui!r}", 2)
        try:
            run_desc, ck = resume_run(resume, options, checkpoint_every)
        except ConfigError as e:
            _fail(str(e), 2)
        _execute(run_desc, resume, started_s, checkpoint=ck)
        return
    if checkpoint_every is not None and ui is not None:
        _fail(f"--checkpoint-every: expected a run without --ui (the live view's commands are not in the "
              f"checkpoint); got --ui {ui}", 2)
    try:
        run_desc = _build_run(options, scenario if scenario is not None else from_)
        ck = None if checkpoint_every is None else Checkpointing.new(out, checkpoint_every, run_desc)
    except ConfigError as e:
        _fail(str(e), 2)
    _execute(run_desc, out, started_s, scenario if scenario is not None else from_, checkpoint=ck, ui=ui)


#: ``wtsim serve``: the simulated turbine for controllers in other processes, in real time
SERVE_DEFAULTS = {"controller": "udp://127.0.0.1:50000", "modbus": "127.0.0.1:5020", "duration_s": 600.0,
                  "wind": {"spec": "step:8,14@60"}, "realtime": {"enabled": True}}


@app.command()
def serve(
    turbine: Optional[str] = typer.Option(None, help="turbine name, directory with process.yaml, or process "
                                          "file [default: nrel5mw]"),
    controller: Optional[str] = typer.Option(None, help="feedback controller: udp://HOST:PORT bridge "
                                             "[default: udp://127.0.0.1:50000], rosco, builtin, LIB:PARAM"),
    modbus: Optional[str] = typer.Option(None, help="Modbus TCP server HOST:PORT for a PLC ('' for none) "
                                         "[default: 127.0.0.1:5020]"),
    wind: Optional[str] = typer.Option(None, help=_WIND_HELP + " [default: step:8,14@60]"),
    tmax: Optional[float] = typer.Option(None, help="simulated time [s; default 600]"),
    out: Path = typer.Option(Path("runs/serve"), help="output folder"),
    realtime: Optional[bool] = typer.Option(None, "--realtime/--no-realtime", help="pace to wall-clock time "
                                            "(as a controller on a PLC expects) [default: realtime]"),
    speed: Optional[float] = typer.Option(None, help="simulated seconds per wall-clock second [default: 1]"),
    controller_dt: Optional[float] = typer.Option(None, help="controller interval [s]"),
    allow_remote: Optional[bool] = typer.Option(None, "--allow-remote/--no-allow-remote",
                                                help="allow binding to a non-loopback address"),
    devices: Optional[bool] = typer.Option(None, "--devices/--no-devices", help="peripheral devices and thermal "
                                           "networks in the plant (their registers on the Modbus server)"),
    plot: Optional[bool] = typer.Option(None, "--plot/--no-plot", help="write plot.png of the main channels "
                                        "[default: plot]"),
    ui: Optional[str] = typer.Option(None, "--ui", help="serve the live operator view at HOST:PORT (bare --ui: "
                                     "127.0.0.1:8050)"),
) -> None:
    """Serve the simulated turbine to controllers in other processes or on a PLC:
    the UDP lockstep bridge for the feedback controller and a Modbus TCP server for
    supervisory logic, in real time by default."""
    started_s = _command_start()
    options = {k: v for k, v in locals().items() if k not in ("out", "started_s", "ui")}
    defaults = dict(SERVE_DEFAULTS)
    if modbus == "":                 # no Modbus server
        defaults["modbus"], options["modbus"] = None, None
    try:
        run_desc = _build_run(options, defaults=defaults)
    except ConfigError as e:
        _fail(str(e), 2)
    _execute(run_desc, out, started_s, ui=ui)


@app.command()
def view(
    folder: Path = typer.Argument(..., help="a run's output folder (with wtsim.out)"),
    ui: Optional[str] = typer.Option(None, "--ui", help="serve the page at HOST:PORT [default: 127.0.0.1:8050]"),
    allow_remote: bool = typer.Option(False, "--allow-remote", help="allow binding to a non-loopback address"),
) -> None:
    """Serve the operator view of a finished run (its wtsim.out and events) with a time slider,
    until Ctrl-C."""
    from wtsim.ui.server import UiServer, parse_ui_address
    from wtsim.ui.view import RunView
    try:
        host, port = parse_ui_address(ui, allow_remote)
        source = RunView(folder)
        server = UiServer(source, host, port, allow_remote=allow_remote)
    except ConfigError as e:
        _fail(str(e), 2)
    print(f"run viewer of {folder}: {server.url}  (Ctrl-C to stop)", flush=True)
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass
    finally:
        server.close()


@app.command()
def wind(
    turbine: str = typer.Option("nrel5mw", help="turbine name, directory with process.yaml, or process file"),
    mean: float = typer.Option(16.0, help="mean hub wind speed [m/s]"),
    turb_class: str = typer.Option("B", "--class", help="IEC turbulence category A+/A/B/C or an intensity"),
    rpm: Optional[float] = typer.Option(None, help="rotor speed [rpm]; default the steady operating point"),
    tmax: float = typer.Option(600.0, help="length of the realisation [s]"),
    seed: int = typer.Option(1, help="random seed"),
    scales: str = typer.Option("iec_ed3", help="length scales: iec_ed3 | iec_ed2 | report (Table 5.1)"),
    out: Path = typer.Option(Path("runs/wind"), help="output folder"),
) -> None:
    """Write blade-effective wind signals (CSV) and realised-vs-design spectra (PNG)."""
    from wtsim.external.wind_report import write_wind_report
    from wtsim.model.operating_point import nominal_rotor_speed
    from wtsim.model.turbine import load_turbine
    _number("--mean", mean, 0.1, 70.0, "mean hub wind speed [m/s]")
    _number("--rpm", rpm, 0.0, 200.0, "rotor speed [rpm]")
    _number("--tmax", tmax, 1.0, 1e5, "length of the realisation [s]")
    _number("--seed", seed, 0, 2 ** 32 - 1, "random seed")
    try:
        _number("--class", float(turb_class), 0.0, 100.0, "turbulence intensity, a fraction or percent")
    except ValueError:
        if turb_class.upper() not in ("A+", "A", "B", "C"):
            _fail(f"--class: expected an IEC turbulence category A+, A, B, C or an intensity; got {turb_class!r}", 2)
    from wtsim.external.turbulence.spectra import turbulence_scales
    try:
        turbulence_scales(scales)
    except ValueError:
        _fail(f"--scales: expected iec_ed3, iec_ed2 or report; got {scales!r}", 2)
    _out_dir("--out", out)
    try:
        tb = load_turbine(turbine)
        res = write_wind_report(tb, mean, turb_class, rpm, tmax, seed, out, scales=scales,
                                rotor_speed=nominal_rotor_speed(tb))
    except (ConfigError, ValueError) as e:
        _fail(str(e), 2)
    print(json.dumps({k: (str(v) if isinstance(v, Path) else v) for k, v in res.items()}, indent=2, default=str))


@app.command()
def warmup(
    turbine: str = typer.Option("nrel5mw", help="turbine name, directory with process.yaml, process file or "
                                                ".fst deck"),
    only: Optional[str] = typer.Option(None, help="comma-separated configurations (default: all; see --list)"),
    workers: Optional[int] = typer.Option(None, help="processes compiling side by side [default: the cores]"),
    list_: bool = typer.Option(False, "--list", help="list the configurations and exit"),
) -> None:
    """Compile a turbine's plants and derive its data ahead of the first run.

    Fills the kernel, step-function and derived-data caches for the default run and the
    complete plant, so the first ``wtsim run`` of them starts in seconds; ``make`` runs it
    once after installing."""
    from wtsim.model.warmup import CONFIGURATIONS, warm
    if list_:
        for name, opts in CONFIGURATIONS.items():
            print(f"{name:18s} " + " ".join(f"--{k.replace('_', '-')}" + ("" if v is True else f" {v}")
                                            for k, v in opts.items()))
        return
    names = None
    if only:
        names = [n.strip() for n in only.split(",") if n.strip()]
        unknown = [n for n in names if n not in CONFIGURATIONS]
        if unknown or not names:
            _fail(f"--only: expected configurations among {', '.join(CONFIGURATIONS)}; got {only}", 2)
    if workers is not None and not 1 <= workers <= 64:
        _fail(f"--workers: expected a whole number from 1 to 64; got {workers}", 2)
    try:
        from wtsim.model.turbine import load_turbine
        load_turbine(turbine)                          # a bad turbine is one line, before any worker
    except ConfigError as e:
        _fail(str(e), 2)
    t0 = time.perf_counter()

    def report(r) -> None:
        print(f"{r.name:18s} {r.wall_s:7.1f} s" + (f"  failed: {r.error}" if r.error else ""), flush=True)

    results = warm(turbine, names, workers, progress=report)
    failed = [r.name for r in results if r.error]
    print(f"warm-up of {turbine}: {len(results) - len(failed)} of {len(results)} configurations in "
          f"{time.perf_counter() - t0:.1f} s wall")
    if failed:
        raise typer.Exit(1)


@app.command()
def init(
    deck: Path = typer.Argument(..., help="the turbine's OpenFAST main input file (.fst)"),
    out: Path = typer.Option(..., help="folder of the new turbine (process.yaml is written there)"),
    force: bool = typer.Option(False, "--force", help="overwrite an existing process.yaml"),
) -> None:
    """Write a complete, commented process file for an OpenFAST deck and its DISCON.IN.

    ``--turbine DECK.fst`` derives the same file in memory; ``--turbine OUT`` then uses the
    written one (edit any value there)."""
    from wtsim.model.from_deck import process_text
    from wtsim.model.turbine import load_turbine
    target = out / "process.yaml"
    if target.exists() and not force:
        _fail(f"--out: {target}: expected a folder without process.yaml (or --force); got an existing file", 2)
    if deck.suffix.lower() != ".fst":
        _fail(f"DECK: expected an OpenFAST main input file (.fst); got {deck}", 2)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        _fail(f"--out: {out}: expected a folder that can be created; got {e.strerror}", 2)
    try:
        text, _ = process_text(deck, out_dir=out.resolve())
        target.write_text(text)
        tb = load_turbine(out)          # the file reads back as written
    except ConfigError as e:
        _fail(str(e), 2)
    op = tb.process.operation
    print(f"wrote {target}: {tb.process.name}, {op.rated_power_w / 1e6:g} MW at "
          f"{op.rated_gen_speed_rad_s * 30 / math.pi:.5g} rpm generator speed, gearbox ratio "
          f"{tb.deck.gearbox_ratio:g}; run it with: wtsim run --turbine {out}")


@app.command("cp-table")
def cp_table(
    turbine: str = typer.Option("nrel5mw", help="turbine name, directory with process.yaml, or process file"),
    tsr: str = typer.Option("2:14:0.25", help="tip-speed ratios START:STOP:STEP (inclusive)"),
    pitch: str = typer.Option("-1:20:0.5", help="pitch angles START:STOP:STEP [deg] (inclusive)"),
    wind: float = typer.Option(11.4, help="wind speed of the surface [m/s]"),
    out: Path = typer.Option(Path("Cp_Ct_Cq.txt"), help="output file (ROSCO's Cp_Ct_Cq format)"),
) -> None:
    """Compute the steady Cp/Ct/Cq surface with the BEM and write it in ROSCO's format."""
    from wtsim.dynamics.aero.cp_table import write_cp_table
    from wtsim.model.turbine import load_turbine
    from wtsim.dynamics.aero.cp_table import parse_range_spec
    _number("--wind", wind, 0.1, 70.0, "wind speed of the surface [m/s]")
    for option, spec, lo, hi in (("--tsr", tsr, 0.0, 100.0), ("--pitch", pitch, -90.0, 90.0)):
        try:
            values = parse_range_spec(spec)
        except ValueError as e:
            why = str(e).split(": ", 1)[-1]
            _fail(f"{option}: expected START:STOP:STEP of finite numbers, STEP > 0, STOP >= START"
                  + (f" ({why})" if why.startswith("too many") else "") + f"; got {spec!r}", 2)
        if not (lo <= values[0] and values[-1] <= hi):
            _fail(f"{option}: expected values in {lo:g}..{hi:g}; got {spec!r}", 2)
    _out_file("--out", out)
    try:
        write_cp_table(load_turbine(turbine), tsr_spec=tsr, pitch_spec=pitch, out=out, wind_m_s=wind)
    except (ConfigError, ValueError) as e:
        _fail(str(e), 2)
    from wtsim.io.rotor_performance import read_rotor_performance
    perf = read_rotor_performance(out)
    cp, lam, th = perf.max_cp()
    print(f"wrote {out}: {perf.tsr.size} TSR x {perf.pitch_rad.size} pitch; max Cp {cp:.4f} at "
          f"TSR {lam:g}, pitch {np.degrees(th):g} deg")


@app.command()
def modes(
    turbine: str = typer.Option("nrel5mw", help="turbine name, directory with process.yaml, or process file"),
    rpm: float = typer.Option(0.0, help="rotor speed [rpm]"),
    pitch: float = typer.Option(0.0, help="blade pitch [deg]"),
    generator: str = typer.Option("locked", help="locked | free"),
    out: Path = typer.Option(Path("modes.csv"), help="CSV: mode, frequency_hz, damping_ratio"),
) -> None:
    """Natural frequencies and damping of the structural model at a working point."""
    from wtsim.dynamics.structure.modes import write_modes_csv
    from wtsim.model.turbine import load_turbine
    if generator not in ("locked", "free"):
        _fail(f"--generator: expected locked or free; got {generator!r}", 2)
    _number("--rpm", rpm, 0.0, 200.0, "rotor speed [rpm]")
    _number("--pitch", pitch, -30.0, 90.0, "blade pitch [deg]")
    _out_file("--out", out)
    try:
        rows = write_modes_csv(out, load_turbine(turbine), rpm, pitch, generator)
    except ConfigError as e:
        _fail(str(e), 2)
    for name, f, z in rows[:14]:
        print(f"{f:8.4f} Hz  {z:7.4f}  {name}")
    print(f"{len(rows)} modes written to {out}")


@app.command()
def linearize(
    turbine: str = typer.Option("nrel5mw", help="turbine name, directory with process.yaml, or process file"),
    out: Path = typer.Option(Path("runs/linear"), help="output folder"),
) -> None:
    """Build (or load from the cache) the structural working-point set and write it out."""
    from wtsim.model.derive import linearize as build
    from wtsim.model.turbine import load_turbine
    _out_dir("--out", out)
    try:
        wps, path = build(load_turbine(turbine), out)
    except ConfigError as e:
        _fail(str(e), 2)
    print(f"working points written to {path}")


@app.command()
def dlc(
    set_name: str = typer.Option("iec-basic", "--set", help="DLC set"),
    out: Path = typer.Option(..., help="campaign folder to write"),
    quick: bool = typer.Option(False, help="reduced set: 3 wind speeds x 2 seeds + one case per event DLC, 60 s"),
    controller: str = typer.Option("rosco", help="controller of every case"),
) -> None:
    """Write a campaign of IEC 61400-1 design load cases (scenario files + manifest)."""
    from wtsim.campaign.dlc import write_campaign
    from wtsim.model.run import Run
    try:
        Run._controller(controller)
    except ValueError as e:
        _fail(f"--controller: {e}" + ("" if "; got " in str(e) else f"; got {controller!r}"), 2)
    _out_dir("--out", out)
    try:
        paths = write_campaign(set_name, out, quick=quick, controller=controller)
    except ConfigError as e:
        _fail(str(e), 2)
    print(f"{len(paths)} cases written to {out}/cases; manifest {out}/manifest.json")


@app.command()
def campaign(
    folder: Path = typer.Argument(..., help="campaign folder (from wtsim dlc)"),
    scheduler: Optional[str] = typer.Option(None, help="dask scheduler address; default a LocalCluster here"),
    workers: Optional[int] = typer.Option(None, help="LocalCluster worker processes (default: one per core)"),
) -> None:
    """Run every case of a campaign on dask.distributed, then write summary.csv and report.html."""
    from wtsim.campaign.runner import run_campaign
    from wtsim.post.report import write_report

    if not (folder / "manifest.json").is_file():
        _fail(f"{folder}: no manifest.json (write one with wtsim dlc)", 2)
    if workers is not None and not 1 <= workers <= 256:
        _fail(f"--workers: expected a whole number from 1 to 256; got {workers}", 2)
    progress = Progress(TextColumn("[bold]cases {task.completed:.0f}/{task.total:.0f}"), BarColumn(),
                        TextColumn("{task.fields[last]}"), TimeElapsedColumn(), console=err,
                        disable=not err.is_terminal)
    with progress:
        task = progress.add_task("campaign", total=None, last="")

        def cb(done, total, name, failed):
            progress.update(task, completed=done, total=total, last=("FAILED " if failed else "") + name)

        try:
            res = run_campaign(folder, scheduler=scheduler, n_workers=workers, progress=cb)
        except ConfigError as e:
            _fail(str(e), 2)
    csv_path, rep = write_report(folder)
    print(f"completed {len(res['completed'])}, skipped (up to date) {len(res['skipped'])}, "
          f"failed {len(res['failed'])}")
    for name, why in res["failed"].items():
        print(f"FAILED {name}: {why}")
    for name, whys in res.get("retried", {}).items():
        print(f"retried {name}: {'; '.join(whys)}")
    if res.get("real_time_factor"):
        print(f"{res['sim_time_s']:.0f} s simulated in {res['wall_time_s']:.1f} s wall on {res['workers']} "
              f"worker(s): aggregate real-time factor {res['real_time_factor']:.1f}x (stepping alone "
              f"{res['stepping_real_time_factor']:.1f}x per case; {res.get('efficiency', 0.0):.0%} of "
              f"workers x stepping)")
    print(f"summary: {csv_path}  report: {rep}  timing: {folder / 'campaign_summary.json'}")
    if res["failed"]:
        raise typer.Exit(1)


@app.command("test")
def test_(
    paths: Optional[list[Path]] = typer.Argument(None, help="scenario files with expect: checks, or folders "
                                                 "of them"),
    suite: Optional[str] = typer.Option(None, help="generate and run a test suite: commissioning"),
    turbine: str = typer.Option("nrel5mw", help="with --suite: turbine name, directory or process file"),
    controller: Optional[str] = typer.Option(None, help="builtin | rosco | LIB.so:PARAMFILE | udp://HOST:PORT "
                                             "(replaces the scenarios'; with --suite default rosco)"),
    out: Path = typer.Option(Path("runs/test"), help="output folder: runs/, report.html, verdicts.json "
                             "(and suite/ with --suite)"),
    junit: Optional[Path] = typer.Option(None, help="write the verdicts as JUnit XML (one testcase per check)"),
    workers: Optional[int] = typer.Option(None, help="LocalCluster worker processes [default: one per core]"),
    list_: bool = typer.Option(False, "--list", help="with --suite: list the scenarios and their checks"),
) -> None:
    """Run scenarios with pass/fail checks (expect:) and give the verdicts: a table, JUnit
    XML and an HTML report; exit 1 when a check fails, 2 on bad input."""
    from wtsim.post import verdicts as vd
    if suite is not None and suite != "commissioning":
        _fail(f"--suite: expected commissioning; got {suite!r}", 2)
    if suite is None and list_:
        _fail("--list: expected with --suite commissioning", 2)
    if suite is None and not paths:
        _fail("PATHS: expected scenario files or folders (or --suite commissioning); got none", 2)
    if suite is not None and paths:
        _fail("--suite: give scenario files or --suite, not both", 2)
    if workers is not None and not 1 <= workers <= 64:
        _fail(f"--workers: expected a whole number from 1 to 64; got {workers}", 2)
    if controller is not None:
        from wtsim.model.run import Run
        try:
            Run._controller(controller)
        except ValueError as e:
            _fail(f"--controller: {e}" + ("" if "; got " in str(e) else f"; got {controller!r}"), 2)
    if junit is not None:
        _out_file("--junit", junit)
    if not list_:
        _out_dir("--out", out)
    try:
        if suite is not None:
            from wtsim.campaign.commissioning import commissioning_cases, write_suite
            cases = commissioning_cases(turbine, controller or "rosco")
            if list_:
                for c in cases:
                    print(f"{c.name}: {c.description}")
                    for chk in c.checks:
                        print(f"    {chk}")
                return
            files = write_suite(cases, out)
            controller = None
            print(f"{len(files)} scenarios written to {out / 'suite'}")
        else:
            files = vd.collect_files(paths)
        loaded = vd.load_scenarios(files, controller)
    except ConfigError as e:
        _fail(str(e), 2)
    progress = Progress(TextColumn("[bold]scenarios {task.completed:.0f}/{task.total:.0f}"), BarColumn(),
                        TextColumn("{task.fields[last]}"), TimeElapsedColumn(), console=err,
                        disable=not err.is_terminal)
    out.mkdir(parents=True, exist_ok=True)
    with progress:
        task = progress.add_task("test", total=len(loaded), last="")

        def cb(done, total, name, failed):
            progress.update(task, completed=done, total=total, last=("FAILED " if failed else "") + name)

        try:
            results = vd.run_scenarios(loaded, out, workers=workers, progress=cb)
        except ConfigError as e:
            _fail(str(e), 2)
    vd.print_table(results, Console(width=None if sys.stdout.isatty() else 160))
    vd.write_json(results, out)
    rep = vd.write_html(results, out)
    extra = ""
    if junit is not None:
        extra = f"  junit: {vd.write_junit(results, junit)}"
    c = vd.counts(results)
    print(f"{c['tests']} checks in {len(results)} scenarios: {c['tests'] - c['failures'] - c['errors']} passed, "
          f"{c['failures']} failed, {c['errors']} errors; report: {rep}{extra}")
    if c["failures"] or c["errors"]:
        raise typer.Exit(1)


@app.command()
def bench(
    tmax: float = typer.Option(600.0, help="simulated time per configuration [s]"),
    out: Path = typer.Option(None, help="also write the JSON here"),
    only: Optional[str] = typer.Option(None, help="comma-separated configuration names (default: all)"),
) -> None:
    """Print the real-time factor of the standard configurations as JSON."""
    from wtsim.bench import run_benchmarks

    _number("--tmax", tmax, 0.1, 1e5, "simulated time per configuration [s]")
    if out is not None:
        _out_file("--out", out)
    try:
        res = run_benchmarks(tmax, only=[n.strip() for n in only.split(",") if n.strip()] if only else None)
    except (ConfigError, WiringError) as e:
        _fail(str(e), 2)
    text = json.dumps(res, indent=2)
    print(text)
    if out:
        Path(out).write_text(text + "\n")


def _bare_ui(argv: list[str]) -> None:
    """``--ui`` without HOST:PORT means the default address (typer options need a value)."""
    import re
    for i in range(len(argv) - 1, 0, -1):
        if argv[i] == "--ui" and (i + 1 >= len(argv) or not re.fullmatch(r"[\w.\-\[\]:]*\d", argv[i + 1])):
            argv.insert(i + 1, "127.0.0.1:8050")


def main() -> None:
    """The ``wtsim`` command: bad input is one line and exit 2 (in the commands); an error of
    wtsim's own is one line naming the log that holds its traceback, exit 3."""
    global _main_started_s
    _main_started_s = wtsim.IMPORTED_AT_S
    _bare_ui(sys.argv)
    try:
        app()
    except KeyboardInterrupt:
        sys.exit(130)
    except Exception as e:  # noqa: BLE001 - anything the commands did not expect
        cmd = next((a for a in sys.argv[1:] if not a.startswith("-")), "wtsim")
        try:
            _internal_error(e, error_log_path(cmd))
        except typer.Exit as ex:
            sys.exit(ex.exit_code)
    finally:
        _main_started_s = None          # a later command in this process (tests) starts anew
        # the command is done: the interpreter's exit would search the million objects
        # of the modules (numba's, pydantic's) for reference cycles, several times over
        # (0.5 s); frozen, they are left to the operating system
        gc.freeze()


if __name__ == "__main__":
    main()
