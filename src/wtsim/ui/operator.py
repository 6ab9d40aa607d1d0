"""The live operator of a running simulation: commands, faults and wind changes applied
at step boundaries, and the decimated data for the page.

:class:`LiveOperator` is handed to :func:`wtsim.session.simulate`.  It

* replaces the plant's idle operator panel by one whose command code it sets between
  steps (with a Modbus bridge in the plant it writes the bridge's held code and its
  holding register, as a PLC would), and pads the wind's breakpoint table
  (:mod:`.plantio`) before the diagram is built;
* steps the run itself: in real time through :func:`wtsim.sim.realtime.run_realtime`
  (one base step at a time, the same pacer and statistics), or in a batch run paced at
  a speed factor (1x, 2x, 10x of real time, or as fast as possible) with pause, resume
  and single steps;
* takes the page's messages from the server process (:mod:`.bridge`: a non-blocking look
  at its socket between two steps), validates them (:meth:`submit`: an unknown command or
  a bad value is answered with a message; the run goes on), and applies the accepted ones
  at the next step boundary: an operator command as the supervisor's network command code
  for one step (the supervisor acts in that step's update, as for a scheduled command at
  that step's time), a fault as the scenario fault at that time (:mod:`.plantio`), a wind
  change in the wind's table or its turbulence switch, a yaw target (below);
* records each action with its simulated time, so that the run as operated
  (:meth:`operated_run`: the scenario's faults and commands with the operator's added)
  repeats with ``wtsim run --from`` its ``summary.json`` or ``run.yaml``; the actions, the
  state and trip changes are in ``summary.json`` (``operator``) and in
  ``operator_events.json``.  The yaw and wind actions are recorded as the commands of
  :data:`wtsim.model.scenario.OPERATOR_COMMANDS`; a run that has such commands is stepped
  by a LiveOperator without a page (:func:`wtsim.session.simulate`), which applies each at
  its step exactly as the session did, so the replay gives the same ``wtsim.out``.

The yaw target (``yaw``, degrees, clockwise positive as ``NacYaw``): with the devices the
yaw system's wind-vane filter is held at the target direction before every step, so its
misalignment output (what the yaw logic yaws on) is target - nacelle yaw, and the
automatic yaw sequence drives the nacelle there through the yaw drive model (brakes
released, motors CW or CCW, stopped within the stop band, brakes applied) and keeps it
there; while a target is held the yaw logic starts at once (start delay 0) on an error of
twice its stop band (instead of its start level).  ``yaw_auto`` gives the yaw logic its own
levels back and lets the vane follow the wind again (the yaw follows after its filter and
start delay).  Without the devices the plant has no yaw drive: the nacelle yaw (a
constant of the plant) is set to the target from the next step (an ideal yaw drive);
``yaw_auto`` is refused there.

The page's data are published every 0.05 s of simulated time in real time, at most every
0.05 s of wall time otherwise (10-20 Hz), into the shared-memory ring of :mod:`.bridge`
(the simulation never waits on the server or a socket); the status (lateness, overruns)
goes twice a second.
"""
from __future__ import annotations

import json
import math
import select
import time
from pathlib import Path

import numpy as np

from wtsim.control.supervisor import COMMAND_CODES, STATE_NAMES
from wtsim.model.scenario import COMMAND_NAMES, FAULT_DEVICES, FAULT_KINDS, OPERATOR_COMMANDS, Command, Fault
from wtsim.sim.block import Block, Params
from wtsim.ui import plantio

TRIP_NAMES = {0: "none", 1: "generator overspeed", 2: "high wind", 3: "gearbox oil hot",
              4: "generator winding hot", 5: "low gearbox oil pressure", 6: "grid fault", 7: "low wind",
              8: "converter fault"}
SPEEDS = {"1": 1.0, "2": 2.0, "10": 10.0, "max": None}
PUBLISH_S = 0.05                 # 20 Hz
STATUS_EVERY = 10                # publications per status message (2 Hz)
#: the page's wind messages as the operator commands that record them
WIND_COMMANDS = {"mean": "wind_mean", "gust": "wind_gust", "turbulence": "turbulence"}


class PanelParams(Params):
    pass


class LivePanel(Block):
    """The operator panel of a live run: Python-side, its outputs are its states, which the
    operator sets between steps (it is never due after step 0)."""

    python_update = True
    Params = PanelParams

    def py_update(self, t, dt, x, u) -> None:
        pass


def live_panel(original: Block) -> Block:
    cls = type("LiveOperatorPanel", (LivePanel,), {"outputs": original.outputs, "states": original.outputs})
    return cls(original.name, PanelParams(), rate=1 << 40)


class Rejected(ValueError):
    """An operator message that cannot be applied: its text goes back to the page."""


class _PacedSim:
    """What :func:`run_realtime` drives: the simulation, with the operator's work at each
    step boundary."""

    def __init__(self, sim, op: "LiveOperator") -> None:
        self.sim, self.d, self.op = sim, sim.d, op

    @property
    def k(self) -> int:
        return self.sim.k

    @property
    def t(self) -> float:
        return self.sim.t

    def advance(self, n: int) -> None:
        op = self.op
        if op.chan is not None:
            op._poll()
        if op._pending or op._code_on or op._yaw_vane is not None or (op._script and op._script[0][0] <= self.sim.k):
            op._boundary(self.sim)
        self.sim.advance(n)
        op._after(self.sim, every_step=True)


class LiveOperator:
    """See the module docstring.  ``speed``: of a batch run, simulated seconds per wall
    second (None: as fast as possible)."""

    def __init__(self, speed: float | None = 1.0, paused: bool = False) -> None:
        self.speed = speed
        self.paused = paused
        self._steps = 0
        self.chan = None                       # the server process's socket (.bridge), if any
        self.ring = None
        self._pending: list[tuple[int, dict]] = []
        self._code_on, self._code_k = False, -1
        self.actions: list[dict] = []          # applied operator actions (simulated time)
        self.events: list[dict] = []           # state / trip changes seen live
        self._n_pub = 0
        self.rt_stats = None
        self.status = "starting"
        self.sim = None
        self.t = 0.0
        self._faults: list[Fault] = []
        self._commands: list[Command] = []
        self._wind_rows = None
        self._script: list[tuple[int, Command]] = []   # the run's own operator commands, by step
        self._yaw_vane = None                  # (cos, sin) of the held yaw target (devices)
        self._msg_id = 0

    # ------------------------------------------------------------------ build
    def prepare(self, plant, run, out_dir) -> None:
        self.run, self.out_dir, self.dt = run, Path(out_dir), plant.dt
        self.realtime = run.realtime.enabled
        self.devices = run.devices
        blocks = plant.blocks
        for i, b in enumerate(blocks):
            if b.name == "operator":
                blocks[i] = live_panel(b)
            if b.name == "wind" and plantio.wind_kind(b) is not None:
                self._wind_rows = plantio.wind_table(b)
                blocks[i] = plantio.padded_wind(b, self._wind_rows, run.duration_s)
        self.blocks = {b.name: b for b in blocks}
        self.panel = self.blocks.get("operator") or self.blocks.get("modbus")
        self.wind_kind = plantio.wind_kind(self.blocks["wind"]) if "wind" in self.blocks else None
        self.turbulent = (self.wind_kind == "blade" and self.blocks["wind"].params.helices is not None)
        self.yaw_kind = "drive" if "yaw" in self.blocks else "ideal" if any(
            s.name == "nacelle_yaw_rad" for s in getattr(self.blocks.get("no_devices"), "outputs", ())) else None
        self._script = sorted(((int(round(c.at_s / self.dt)), c) for c in run.commands
                               if c.command in OPERATOR_COMMANDS), key=lambda kc: kc[0])
        self._check_script()

    def _check_script(self) -> None:
        """The run's own operator commands, each checked against the plant before it runs."""
        for _, c in self._script:
            msg = ({"cmd": "wind", "wind": {next(k for k, v in WIND_COMMANDS.items() if v == c.command):
                                            bool(c.value) if c.command == "turbulence" else c.value}}
                   if c.command in WIND_COMMANDS.values() else {"cmd": c.command, "value": c.value})
            try:
                self._check(msg if c.value is not None else {"cmd": c.command})
            except Rejected as e:
                from wtsim.errors import ConfigError
                raise ConfigError(None, "commands", f"{c.command} at {c.at_s:g} s: {e}") from None

    def connect(self, chan) -> None:
        """The server process's end of the socket (:class:`wtsim.ui.server.UiServer`)."""
        self.chan = chan

    def _attach(self, sim) -> None:
        d = self.sim_d = sim.d
        self.rows = plantio.page_signals(d)
        self.keys = [r[0] for r in self.rows]
        self._ix = plantio.signal_index(d, self.rows)
        self._scale = np.array([r[3] for r in self.rows])
        self._offset = np.array([r[4] for r in self.rows])
        self._p_off = plantio.param_offsets(d)
        x0, _ = d.store.offsets[self.panel.name]
        self._code_ix = x0                          # operator_command_code: the panel's first state
        self._i_state = d.signal_slice("supervisor_state").start
        self._i_trip = d.signal_slice("trip_code").start
        self._last = None
        self._every = max(1, int(round(PUBLISH_S / self.dt)))
        self._last_pub_wall = 0.0
        self.tmax = self.run.duration_s
        if self.yaw_kind == "drive":
            from wtsim.devices.yaw import S_VC, S_VS
            y0, _ = d.store.offsets["yaw"]
            self._vane_ix = (y0 + S_VC, y0 + S_VS)
        elif self.yaw_kind == "ideal":
            outs = self.blocks["no_devices"].outputs
            j = sum(o.size for o in outs[:[o.name for o in outs].index("nacelle_yaw_rad")])
            self._yaw_param = self._p_off["no_devices"][0] + j
        self.sim = sim                               # ready: meta() answers from here on
        if self.chan is not None:
            from wtsim.ui.bridge import SampleRing
            self.ring = SampleRing(1 + len(self.keys))
            self.chan.send({**self.meta(), "ring": self.ring.path})

    def meta(self) -> dict:
        """What the page needs first: the channels and what the plant offers."""
        if self.sim is None:
            return {"type": "meta", "mode": "live", "ready": False}
        faults = {k: sorted(FAULT_DEVICES.get(k, {})) for k in FAULT_KINDS}
        from wtsim.control.interface import MEAS
        return {"type": "meta", "mode": "live", "ready": True, "keys": self.keys,
                "units": [r[5] for r in self.rows], "groups": [r[6] for r in self.rows],
                "tmax": self.tmax, "dt": self.dt, "realtime": self.realtime, "devices": self.devices,
                "states": list(STATE_NAMES), "trips": {str(k): v for k, v in TRIP_NAMES.items()},
                "commands": list(COMMAND_NAMES), "fault_kinds": list(FAULT_KINDS), "fault_devices": faults,
                "sensor_signals": list(MEAS), "wind": {"kind": self.wind_kind, "turbulent": self.turbulent},
                "yaw": self.yaw_kind, "turbine": self.run.turbine, "controller": self.run.controller}

    # ------------------------------------------------------------------ drive
    def drive(self, sim, progress=None) -> None:
        self._attach(sim)
        self.status = "running"
        self._publish(sim)
        try:
            if self.realtime:
                from wtsim.sim.realtime import run_realtime

                def cb(t, wall, st):
                    self.rt_stats = st
                    if progress is not None:
                        progress(t, wall, st)

                self.rt_stats = run_realtime(_PacedSim(sim, self), self.tmax, self.run.realtime, progress=cb)
            else:
                self._drive_batch(sim, progress)
            self.status = "completed"
        except BaseException as e:
            self.status = f"{type(e).__name__}: {e}"
            raise
        finally:
            self._publish(sim, status=True)
            if self.chan is not None:
                self.chan.flush()
            if self.ring is not None:
                self.ring.close()

    def _wait(self, timeout: float) -> None:
        """Sleep up to ``timeout``, woken by a message from the page."""
        if self.chan is not None and not self.chan.closed:
            select.select([self.chan.sock], [], [], timeout)
            self._poll()
        else:
            time.sleep(timeout)

    def _poll(self) -> None:
        """The page's messages arrived so far (between two steps): validated, queued, answered."""
        for m in self.chan.poll():
            if isinstance(m, dict) and m.get("op") == "msg":
                self.chan.send(self.submit(m.get("msg")))

    def _drive_batch(self, sim, progress) -> None:
        dt = self.dt
        n_total = int(round(self.tmax / dt))
        clock = time.perf_counter
        anchor_w, anchor_k, speed = clock(), sim.k, self.speed
        chunk = max(1, int(round(0.01 / dt)))
        last_progress = clock()
        while sim.k < n_total:
            if self.chan is not None:
                self._poll()
            self._boundary(sim)
            if self.paused and self._steps <= 0:
                self._publish(sim)
                self._wait(0.05)
                anchor_w, anchor_k = clock(), sim.k
                continue
            if speed != self.speed:
                anchor_w, anchor_k, speed = clock(), sim.k, self.speed
            if self.paused:
                n = 1
                self._steps -= 1
                anchor_w, anchor_k = clock(), sim.k + 1
            elif speed is None:
                n = chunk
            else:
                ahead = (sim.k - anchor_k) * dt / speed - (clock() - anchor_w)
                if ahead > 0:
                    self._wait(min(ahead, 0.02))
                    continue
                n = max(1, int(round(0.02 * speed / dt)))
            n = min(n, n_total - sim.k)
            if self._script:                  # the run's own operator commands at their steps
                n = max(1, min(n, self._script[0][0] - sim.k))
            if self._yaw_vane is not None:    # a held yaw target: written before every step
                n = 1
            w0 = clock()
            sim.advance(n)
            if speed is None and not self.paused:      # chunks of about 20 ms of wall time
                per = (clock() - w0) / n
                chunk = int(min(max(1, 0.02 / per if per > 0 else chunk * 2), 2 * chunk + 1, 1e5))
            self._after(sim)
            if progress is not None and clock() - last_progress > 0.2:
                last_progress = clock()
                progress(sim.t, sim.timing.wall_s)

    # ----------------------------------------------------- step boundaries
    def _boundary(self, sim) -> None:
        """Between two steps: hold the yaw target, apply the run's own operator commands due,
        clear last step's command code, apply what is pending."""
        x = sim.d.store.x
        if self._yaw_vane is not None:
            x[self._vane_ix[0]], x[self._vane_ix[1]] = self._yaw_vane
        while self._script and self._script[0][0] <= sim.k:
            _, c = self._script.pop(0)
            try:
                text = self._operate(sim, c.command, c.value, c.at_s)
            except Rejected as e:
                from wtsim.errors import ConfigError
                raise ConfigError(None, "commands", f"{c.command} at {c.at_s:g} s: {e}") from None
            self.actions.append({"t": c.at_s, "action": c.command, "detail": text, "scheduled": True})
        cleared = False
        if self._code_on:
            if sim.k <= self._code_k:           # not stepped yet (paused): the code stays
                return
            x[self._code_ix] = 0.0
            self._code_on, cleared = False, True   # one step of 0 before the next command
        if not self._pending:
            return
        todo, self._pending = self._pending, []
        t = sim.k * self.dt
        for i, (mid, msg) in enumerate(todo):
            if msg["cmd"] in COMMAND_CODES and (self._code_on or cleared):
                self._pending = todo[i:] + self._pending     # one command per boundary: the rest waits
                break
            try:
                text = self._apply(sim, msg, t)
                self.actions.append({"t": t, "action": msg["cmd"], "detail": text})
                self._reply(mid, True, f"t = {t:.2f} s: {text}", t)
            except Rejected as e:
                self._reply(mid, False, str(e), t)

    def _apply(self, sim, msg: dict, t: float) -> str:
        cmd = msg["cmd"]
        x = sim.d.store.x
        if cmd in COMMAND_CODES:
            code = float(COMMAND_CODES[cmd])
            x[self._code_ix] = code
            if self.panel.name != "operator":           # a Modbus bridge: as a PLC's write
                srv = self.panel.server
                with srv._lock:
                    srv._holding[0] = int(code)
            else:
                self._code_on, self._code_k = True, sim.k
            self._commands.append(Command(at_s=t, command=cmd))
            return cmd.replace("_", " ")
        if cmd == "fault":
            f = Fault(**{**msg["fault"], "at_s": t})
            self._set_faults(sim, self._faults + [f])
            self._faults.append(f)
            return _fault_text(f)
        if cmd == "wind":
            (key, v), = msg["wind"].items()
            name, value = WIND_COMMANDS[key], float(v)
        elif cmd in ("yaw", "yaw_auto"):
            name, value = cmd, (None if cmd == "yaw_auto" else float(msg["value"]))
        else:
            raise Rejected(f"unknown command {cmd!r}")
        text = self._operate(sim, name, value, t)
        self._commands.append(Command(at_s=t, command=name, value=value))
        return text

    def _manual_yaw(self, sim, on: bool) -> None:
        """A held yaw target: the yaw logic starts at once (start delay 0) and at twice its
        stop band (instead of its start level); ``on`` False: its own levels again."""
        if "aux" not in self._p_off:
            return
        from wtsim.devices.auxiliary_logic import A_Y_DELAY, A_Y_START, A_Y_STOP
        p0 = self._p_off["aux"][0]
        own = np.asarray(self.blocks["aux"].pack_params(), dtype=np.float64)
        sim.d.params[p0 + A_Y_START] = 2.0 * own[A_Y_STOP] if on else own[A_Y_START]
        sim.d.params[p0 + A_Y_DELAY] = 0.0 if on else own[A_Y_DELAY]

    def _operate(self, sim, name: str, value, t: float) -> str:
        """An operator command of :data:`OPERATOR_COMMANDS` at ``t`` (this step)."""
        if name == "yaw":
            return self._yaw(sim, value)
        if name == "yaw_auto":
            if self.yaw_kind != "drive":
                raise Rejected("yaw_auto: this plant has no yaw drive to yaw automatically (start it with --devices)")
            self._yaw_vane = None
            self._manual_yaw(sim, False)
            return "yaw automatic (following the wind vane)"
        key = {v: k for k, v in WIND_COMMANDS.items()}[name]
        return self._wind(sim, {"wind": {key: bool(value) if key == "turbulence" else value}}, t)

    def _yaw(self, sim, deg: float) -> str:
        rad = math.radians(deg)
        if self.yaw_kind == "drive":
            self._yaw_vane = (math.cos(rad), math.sin(rad))
            x = sim.d.store.x
            x[self._vane_ix[0]], x[self._vane_ix[1]] = self._yaw_vane
            self._manual_yaw(sim, True)
            return f"yaw target {deg:g} deg (the yaw drives)"
        if self.yaw_kind == "ideal":
            sim.d.params[self._yaw_param] = rad
            return f"yaw {deg:g} deg (no yaw drive in this plant: an ideal yaw)"
        raise Rejected("yaw: this plant has no nacelle yaw to command")

    def _set_faults(self, sim, faults) -> None:
        from wtsim.model.plant import fault_parameters
        fx = fault_parameters(faults, self.devices)
        for name, upd in plantio.fault_updates(fx, self.blocks).items():
            self._repack(sim, plantio.with_params(self.blocks[name], **upd))

    def _repack(self, sim, block) -> None:
        p0, p1 = self._p_off[block.name]
        v = np.asarray(block.pack_params(), dtype=np.float64).ravel()
        if v.size != p1 - p0:
            raise Rejected(f"block {block.name}: the change does not fit its parameters")
        sim.d.params[p0:p1] = v
        self.blocks[block.name] = block

    def _wind(self, sim, msg: dict, t: float) -> str:
        w = msg["wind"]
        blk = self.blocks["wind"]
        if "turbulence" in w:
            on = bool(w["turbulence"])
            p0, _ = self._p_off["wind"]
            sim.d.params[p0 + plantio._BW_TURB] = 1.0 if on else 0.0
            return f"turbulence {'on' if on else 'off'}"
        if "mean" in w:
            rows, text = plantio.mean_change(self._wind_rows, t, w["mean"]), f"mean wind {w['mean']:g} m/s"
        else:
            rows, text = plantio.gust(self._wind_rows, t, w["gust"]), f"gust +{w['gust']:g} m/s"
        try:
            new = plantio.padded_wind(blk, rows, self.tmax)
        except ValueError as e:
            raise Rejected(str(e)) from None
        self._repack(sim, new)
        self._wind_rows = rows
        return text

    def _after(self, sim, every_step: bool = False) -> None:
        sig = sim.d.sig
        now = (sig[self._i_state], sig[self._i_trip])
        if self._last is None:                   # the first step's outputs: the initial state
            self._last = (float(now[0]), float(now[1]))
        elif now[0] != self._last[0] or now[1] != self._last[1]:
            self._event(sim.t, now)
        if every_step:
            if sim.k % self._every == 0:
                self._publish(sim)
        elif time.perf_counter() - self._last_pub_wall >= PUBLISH_S:
            self._publish(sim)

    def _event(self, t: float, now) -> None:
        st, tr = int(now[0]), int(now[1])
        n0 = len(self.events)
        if st != int(self._last[0]):
            self.events.append({"t": round(t, 4), "kind": "state", "code": st,
                                "text": f"state {STATE_NAMES[st] if 0 <= st < len(STATE_NAMES) else st}"})
        if tr != int(self._last[1]):
            self.events.append({"t": round(t, 4), "kind": "trip" if tr else "trip cleared", "code": tr,
                                "text": f"trip {tr}: {TRIP_NAMES.get(tr, '?')}" if tr else "trip cleared"})
        self._last = (float(now[0]), float(now[1]))
        if self.chan is not None and self.sim is not None and len(self.events) != n0:
            self.chan.send({"type": "events", "events": self.events})

    def _publish(self, sim, status: bool = False) -> None:
        self._last_pub_wall = time.perf_counter()
        self.t = sim.t
        if self.ring is None:
            return
        row = np.empty(1 + self._ix.size)
        row[0] = sim.t
        row[1:] = sim.d.sig[self._ix] * self._scale + self._offset
        self.ring.write(row)
        self._n_pub += 1
        if status or self._n_pub % STATUS_EVERY == 0:
            self.chan.send(self.status_msg())

    def _reply(self, mid, ok: bool, message: str, t: float | None = None) -> None:
        if self.chan is not None:
            self.chan.send({"type": "reply", "id": mid, "ok": ok, "message": message, "t": t})

    # ------------------------------------------------------- the page's messages
    def submit(self, msg) -> dict:
        """Validate an operator message (between two steps); queue it if it acts on the
        plant.  Returns the immediate reply (``ok`` False with the reason if rejected)."""
        self._msg_id += 1
        mid = msg.get("id", self._msg_id) if isinstance(msg, dict) else self._msg_id
        try:
            m = self._check(msg)
        except Rejected as e:
            return {"type": "reply", "id": mid, "ok": False, "message": str(e)}
        cmd = m["cmd"]
        if cmd in ("pause", "resume", "step", "speed"):
            return {"type": "reply", "id": mid, "ok": True, "message": self._pacing(m)}
        if self.status != "running":
            return {"type": "reply", "id": mid, "ok": False, "message": f"the run is {self.status}"}
        self._pending.append((mid, m))
        return {"type": "reply", "id": mid, "ok": True, "message": f"{cmd} queued for the next step", "queued": True}

    def _pacing(self, m) -> str:
        cmd = m["cmd"]
        if cmd == "pause":
            self.paused = True
        elif cmd == "resume":
            self.paused, self._steps = False, 0
        elif cmd == "step":
            self.paused = True
            self._steps += m.get("n", 1)
        else:
            self.speed = SPEEDS[str(m["value"])]
        return f"{cmd} {m.get('value', m.get('n', ''))}".strip()

    def _check(self, msg) -> dict:
        """The message, checked: one of the known commands with valid values, else Rejected."""
        if not isinstance(msg, dict):
            raise Rejected(f"expected a JSON object with a 'cmd'; got {type(msg).__name__}")
        cmd = msg.get("cmd")
        known = (*COMMAND_NAMES, "fault", "wind", "yaw", "yaw_auto", "pause", "resume", "step", "speed")
        if cmd not in known:
            raise Rejected(f"cmd: expected one of {', '.join(known)}; got {cmd!r}")
        if cmd in ("pause", "resume", "step", "speed") and self.realtime:
            raise Rejected(f"{cmd}: this run is paced in real time (pause, step and speed act on batch runs)")
        if cmd == "speed" and str(msg.get("value")) not in SPEEDS:
            raise Rejected(f"speed: expected value one of {', '.join(SPEEDS)}; got {msg.get('value')!r}")
        if cmd == "step":
            n = msg.get("n", 1)
            if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 100000:
                raise Rejected(f"step: expected n a whole number of base steps 1..100000; got {n!r}")
        if cmd == "fault":
            self._check_fault(msg.get("fault"))
        if cmd == "wind":
            self._check_wind(msg.get("wind"))
        if cmd == "yaw":
            v = msg.get("value")
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or not -180 <= v <= 180:
                raise Rejected(f"yaw: expected value a nacelle yaw target in -180..180 deg; got {v!r}")
            if self.yaw_kind is None:
                raise Rejected("yaw: this plant has no nacelle yaw to command")
        if cmd == "yaw_auto" and self.yaw_kind != "drive":
            raise Rejected("yaw_auto: this plant has no yaw drive to yaw automatically (start it with --devices)")
        return msg

    def _check_fault(self, f) -> None:
        from pydantic import ValidationError
        from wtsim.errors import ConfigError
        from wtsim.model.plant import fault_parameters
        if not isinstance(f, dict) or "at_s" in f:
            raise Rejected("fault: expected an object with kind and its values (no at_s: it acts now)")
        try:
            fault = Fault(**{**f, "at_s": 0.0})
        except (ValidationError, TypeError) as e:
            errs = e.errors() if isinstance(e, ValidationError) else [{"msg": str(e)}]
            raise Rejected(f"fault: {errs[0]['msg']}") from None
        try:
            fx = fault_parameters(self._faults + [fault], self.devices)
        except ConfigError as e:
            raise Rejected(f"fault: {e.problem}") from None
        if fault.kind in FAULT_DEVICES or fault.kind == "filter_pollution":
            upd = plantio.fault_updates(fx, self.blocks)
            target = {"gearbox_oil_pump": "gbx_oil", "gearbox_oil_pump_motor": "gbx_oil"}.get(fault.device or "", "")
            if (fault.kind == "filter_pollution" or target) and "gbx_oil" not in upd:
                raise Rejected("fault: this turbine has no gearbox oil system (a direct drive)")

    def _check_wind(self, w) -> None:
        if not isinstance(w, dict) or len(w) != 1 or next(iter(w)) not in ("mean", "turbulence", "gust"):
            raise Rejected("wind: expected one of {mean: m/s}, {turbulence: true|false}, {gust: m/s}")
        key, v = next(iter(w.items()))
        if self.wind_kind is None:
            raise Rejected("wind: this plant's wind cannot be changed during the run")
        if key == "turbulence":
            if not isinstance(v, bool):
                raise Rejected(f"wind.turbulence: expected true or false; got {v!r}")
            if not self.turbulent:
                raise Rejected("wind.turbulence: this run's wind has no turbulence to switch "
                               "(start it with --wind turbulent:MEAN,CLASS)")
            return
        lo, hi = (0.0, 60.0) if key == "mean" else (0.1, 20.0)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or not lo <= v <= hi:
            raise Rejected(f"wind.{key}: expected a number in {lo:g}..{hi:g} m/s; got {v!r}")

    def status_msg(self) -> dict:
        s = {"type": "status", "status": self.status, "t": self.t, "paused": self.paused,
             "speed": "max" if self.speed is None else self.speed, "realtime": self.realtime,
             "actions": self.actions[-50:]}
        st = self.rt_stats
        if st is not None and st.lateness_s:
            lat = np.asarray(st.lateness_s[-2000:])
            s.update(lateness_ms=1e3 * float(lat[-1]), lateness_p99_ms=1e3 * float(np.percentile(lat, 99)),
                     overruns=int(st.overruns))
        return s

    # ------------------------------------------------------------ the end
    def realtime_stats(self):
        return self.rt_stats

    def operated_run(self, run):
        upd = {}
        if self._faults:
            upd["faults"] = tuple(run.faults) + tuple(self._faults)
        if self._commands:
            upd["commands"] = tuple(run.commands) + tuple(self._commands)
        return run.model_copy(update=upd) if upd else run

    def _exact_events(self) -> list[dict]:
        """The state and trip changes at their recorded steps (``wtsim.out``'s rows)."""
        rec = getattr(self.sim, "rec", None)
        if rec is None or "SupState" not in rec.names:
            return list(self.events)
        data = rec.data()
        if data.shape[0] < 2:
            return list(self.events)
        t, st, tr = data[:, 0], data[:, rec.names.index("SupState")], data[:, rec.names.index("SupTrip")]
        saved, self.events, self._last, chan, self.chan = self.events, [], (st[0], tr[0]), self.chan, None
        for i in np.flatnonzero((np.diff(st) != 0) | (np.diff(tr) != 0)) + 1:
            self._event(float(t[i]), (st[i], tr[i]))
        exact, self.events, self.chan = self.events, saved, chan
        return exact

    def summary(self, status: str) -> dict:
        s = {"actions": list(self.actions), "events": self._exact_events(), "replayable": True,
             "note": "the actions are in the run's faults and commands: wtsim run --from this file repeats "
                     "the session"}
        try:
            (self.out_dir / "operator_events.json").write_text(json.dumps(s, indent=1) + "\n")
        except OSError:
            pass
        return s


def _fault_text(f: Fault) -> str:
    where = (f"blade {f.blade}" if f.blade else f"{f.signal}[{f.element}]" if f.signal else f.device or "")
    return f"fault {f.kind}" + (f" on {where}" if where else "") + (f", value {f.value:g}" if f.value is not None else "")
