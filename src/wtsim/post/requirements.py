"""Requirements of a scenario: the ``expect:`` checks, their grammar and their evaluation.

A scenario file may list pass/fail checks over the run's output channels, the
supervisor's state and trip code (``SupState``, ``SupTrip``) and the scenario's events
(its faults and commands)::

    expect:
      - max(RotSpeed) < 1.15 * rated(RotSpeed)
      - state == parked within 60 s after fault
      - trip == overspeed within 2 s after t=30
      - no trip
      - mean(GenPwr, 100..150) within 2 % of 5000
      - max(abs(rate(BldPitch1))) <= 8
      - abs(YawMis) < 5 within 120 s
      - min(GbxOilP) > 0.5 while state == production

Grammar (a hand-written tokenizer and recursive-descent parser; nothing is ``eval``-ed)::

    check      := body qualifier*
    body       := 'no' 'trip'
                | ('state' | 'trip') ('==' | '!=') NAME
                | expr CMP expr
                | expr 'within' NUMBER '%' 'of' expr
    qualifier  := 'within' NUMBER 's' ['after' event]
                | 'while' 'state' ('==' | '!=') NAME
    event      := 'fault' | 'command' | 'trip' | 't' '=' NUMBER
    expr       := term (('+' | '-') term)*
    term       := unary (('*' | '/') unary)*
    unary      := '-' unary | atom
    atom       := NUMBER | CHANNEL | '(' expr ')'
                | ('abs' | 'rate') '(' expr ')'                          (a time series)
                | ('max' | 'min' | 'mean' | 'std') '(' expr [',' A '..' B] ')' (a number)
                | 'rated' '(' CHANNEL ')'                               (the turbine's rated value)
    CMP        := '<' | '<=' | '>' | '>=' | '==' | '!='

Channels are the OpenFAST-style names of ``wtsim.out`` (docs/channels.md), in their
units (rpm, kW, deg, bar ...); ``rate`` is the time derivative (unit/s); ``A..B`` limits an
aggregate to A <= t <= B [s].  ``rated(X)`` is the turbine's rated value of GenSpeed,
RotSpeed (rpm), GenPwr (kW), GenTq (kN-m) or Wind1VelX (rated wind speed, m/s).

Meaning:

* a comparison of numbers (aggregates) is one verdict; a comparison involving a time
  series must hold at every sample of the check's domain;
* the domain is the whole run, narrowed by ``within T s [after E]`` to t >= t_E + T
  (the condition holds from T after the event on; E defaults to t = 0) and by
  ``while state == S`` to the samples in state S; aggregates are taken over the domain
  (and their own ``A..B`` window);
* ``state == S within T s after E`` / ``trip == CODE within T s after E``: the state (the
  latched trip code) is reached at some sample in t_E .. t_E + T.  Without ``within`` they
  must hold over the whole domain.  ``no trip``: the trip code stays 0 over the domain;
* events: ``fault`` / ``command`` the scenario's first fault / operator command,
  ``trip`` the first sample with a trip code, ``t=30`` a time.

States: parked, startup, production, normal_stop, emergency_stop (or emergency),
standby.  Trip codes: overspeed 1, high_wind 2, gearbox_oil_hot 3, winding_hot 4,
low_oil_pressure 5, grid 6, low_wind 7, converter 8 (control/supervisor.py,
control/protection.py), or the number.

:func:`parse_check` turns one entry into a :class:`Check` (a :class:`RequirementError`
naming the column and what was expected otherwise); :meth:`Check.evaluate` gives its
:class:`Verdict` over a finished run's :class:`RunData`.
"""
from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass, field

import numpy as np

from wtsim.io.channels import CHANNELS

CHANNEL_NAMES = tuple(c.name for c in CHANNELS)
#: supervisor states by the names a check uses (control/supervisor.py STATE_NAMES)
STATES = {"parked": 0, "startup": 1, "start_up": 1, "production": 2, "normal_stop": 3,
          "emergency_stop": 4, "emergency": 4, "standby": 5}
STATE_LABELS = ("parked", "startup", "production", "normal_stop", "emergency_stop", "standby")
#: trip codes by name (control/supervisor.py, control/protection.py)
TRIPS = {"none": 0, "overspeed": 1, "high_wind": 2, "gearbox_oil_hot": 3, "winding_hot": 4,
         "low_oil_pressure": 5, "grid": 6, "low_wind": 7, "converter": 8}
TRIP_LABELS = {v: k for k, v in TRIPS.items()}
#: channels whose rated value ``rated(X)`` gives (see :func:`rated_values`)
RATED_CHANNELS = ("GenSpeed", "RotSpeed", "GenPwr", "GenTq", "Wind1VelX")
SERIES_FUNCS = ("abs", "rate")
AGGREGATES = ("max", "min", "mean", "std")
CMPS = ("<", "<=", ">", ">=", "==", "!=")


class RequirementError(ValueError):
    """A malformed check: what was expected, where (column) and what was given."""


# ---------------------------------------------------------------- tokenizer

_TOKEN = re.compile(r"\s*(?:(?P<num>\d+(?:\.\d+)?(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)"
                    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
                    r"|(?P<op>\.\.|<=|>=|==|!=|[<>+\-*/(),%=]))")


@dataclass(frozen=True)
class Token:
    kind: str          # num, name, op, end
    text: str
    col: int           # 1-based column in the check's text


def tokenize(text: str) -> list[Token]:
    out, pos = [], 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            col = pos + len(text[pos:]) - len(text[pos:].lstrip()) + 1
            raise RequirementError(f"column {col}: expected a number, a name or one of < <= > >= == != + - * / "
                                   f"( ) , % = ..; got {text[col - 1:col]!r} in {text!r}")
        kind = m.lastgroup
        out.append(Token(kind, m.group(kind), m.start(kind) + 1))
        pos = m.end()
    out.append(Token("end", "", len(text) + 1))
    return out


# ---------------------------------------------------------------- syntax tree

@dataclass(frozen=True)
class Num:
    value: float


@dataclass(frozen=True)
class Chan:
    name: str


@dataclass(frozen=True)
class Rated:
    name: str


@dataclass(frozen=True)
class Neg:
    arg: object


@dataclass(frozen=True)
class BinOp:
    op: str
    a: object
    b: object


@dataclass(frozen=True)
class Func:
    name: str
    arg: object
    window: tuple[float, float] | None = None


@dataclass(frozen=True)
class Event:
    kind: str                  # fault, command, trip, time
    time_s: float | None = None

    def text(self) -> str:
        return f"t={self.time_s:g}" if self.kind == "time" else self.kind


@dataclass(frozen=True)
class Deadline:
    time_s: float
    event: Event


@dataclass(frozen=True)
class WhileState:
    op: str
    state: int


def _is_series(node) -> bool:
    if isinstance(node, Chan):
        return True
    if isinstance(node, (Num, Rated)):
        return False
    if isinstance(node, Neg):
        return _is_series(node.arg)
    if isinstance(node, BinOp):
        return _is_series(node.a) or _is_series(node.b)
    return node.name in SERIES_FUNCS


def _channels(node) -> list[str]:
    if isinstance(node, Chan):
        return [node.name]
    if isinstance(node, Neg):
        return _channels(node.arg)
    if isinstance(node, BinOp):
        return _channels(node.a) + _channels(node.b)
    if isinstance(node, Func):
        return _channels(node.arg)
    return []


def _rated_names(node) -> list[str]:
    if isinstance(node, Rated):
        return [node.name]
    if isinstance(node, Neg):
        return _rated_names(node.arg)
    if isinstance(node, BinOp):
        return _rated_names(node.a) + _rated_names(node.b)
    if isinstance(node, Func):
        return _rated_names(node.arg)
    return []


def _text(node) -> str:
    if isinstance(node, Num):
        return f"{node.value:g}"
    if isinstance(node, Chan):
        return node.name
    if isinstance(node, Rated):
        return f"rated({node.name})"
    if isinstance(node, Neg):
        return f"-{_text(node.arg)}"
    if isinstance(node, BinOp):
        return f"({_text(node.a)} {node.op} {_text(node.b)})"
    w = f", {node.window[0]:g}..{node.window[1]:g}" if node.window else ""
    return f"{node.name}({_text(node.arg)}{w})"


# ---------------------------------------------------------------- parser

class _Parser:
    def __init__(self, text: str):
        self.text = text
        self.toks = tokenize(text)
        self.i = 0

    @property
    def tok(self) -> Token:
        return self.toks[self.i]

    def fail(self, expected: str, tok: Token | None = None):
        tok = tok or self.tok
        got = "the end of the check" if tok.kind == "end" else repr(tok.text)
        raise RequirementError(f"column {tok.col}: expected {expected}; got {got} in {self.text!r}")

    def take(self) -> Token:
        t = self.tok
        self.i += 1
        return t

    def accept(self, text: str) -> bool:
        if self.tok.kind != "num" and self.tok.text == text:
            self.i += 1
            return True
        return False

    def expect(self, text: str, what: str | None = None) -> Token:
        if self.tok.kind == "num" or self.tok.text != text:
            self.fail(what or repr(text))
        return self.take()

    def number(self, what: str) -> float:
        neg = self.accept("-")
        if self.tok.kind != "num":
            self.fail(what)
        v = float(self.take().text)
        return -v if neg else v

    # -- checks
    def check(self) -> "Check":
        if self.tok.kind == "end":
            self.fail("a check such as 'max(RotSpeed) < 1.15 * rated(RotSpeed)' or 'no trip'")
        if self.tok.text == "no":
            self.take()
            self.expect("trip", "'trip' (the check 'no trip')")
            body = ("no_trip",)
        elif self.tok.text in ("state", "trip") and self.tok.kind == "name":
            which = self.take().text
            if self.tok.text not in ("==", "!="):
                self.fail(f"== or != after '{which}'")
            op = self.take().text
            body = (which, op, self.state() if which == "state" else self.trip())
        else:
            lhs = self.expr()
            if self.tok.text in CMPS:
                op = self.take().text
                body = ("cmp", lhs, op, self.expr())
            elif self.tok.text == "within" and self.toks[self.i + 1].kind == "num" \
                    and self.toks[self.i + 2].text == "%":
                self.take()
                pct = self.number("a percentage")
                self.expect("%")
                self.expect("of", "'of' (within X % of VALUE)")
                body = ("pct", lhs, pct, self.expr())
            else:
                self.fail("a comparison (< <= > >= == !=) or 'within X % of VALUE'")
        deadline = while_ = None
        while self.tok.kind != "end":
            if self.accept("within"):
                if deadline is not None:
                    self.fail("one 'within T s' qualifier at most", self.toks[self.i - 1])
                tt = self.number("a time [s] after 'within'")
                if not tt >= 0:
                    self.fail("a time >= 0 s", self.toks[self.i - 1])
                self.expect("s", "'s' (the unit of the time after 'within')")
                ev = Event("time", 0.0)
                if self.accept("after"):
                    ev = self.event()
                deadline = Deadline(tt, ev)
            elif self.accept("while"):
                if while_ is not None:
                    self.fail("one 'while' qualifier at most", self.toks[self.i - 1])
                self.expect("state", "'state' (while state == S)")
                if self.tok.text not in ("==", "!="):
                    self.fail("== or != after 'while state'")
                op = self.take().text
                while_ = WhileState(op, self.state())
            else:
                self.fail("the end of the check, 'within T s [after EVENT]' or 'while state == S'")
        return Check(self.text, body, deadline, while_)

    def event(self) -> Event:
        t = self.tok
        if t.text in ("fault", "command", "trip") and t.kind == "name":
            self.take()
            return Event(t.text)
        if t.text == "t" and t.kind == "name":
            self.take()
            self.expect("=", "'=' (after t=TIME)")
            v = self.number("a time [s] (after t=)")
            if v < 0:
                self.fail("a time >= 0 s", self.toks[self.i - 1])
            return Event("time", v)
        self.fail("an event: fault, command, trip or t=TIME")

    def state(self) -> int:
        t = self.tok
        if t.kind == "name" and t.text in STATES:
            self.take()
            return STATES[t.text]
        if t.kind == "num" and float(t.text) in range(6):
            self.take()
            return int(float(t.text))
        self.fail(f"a supervisor state ({', '.join(STATES)})")

    def trip(self) -> int:
        t = self.tok
        if t.kind == "name" and t.text in TRIPS:
            self.take()
            return TRIPS[t.text]
        if t.kind == "num" and float(t.text) in range(9):
            self.take()
            return int(float(t.text))
        self.fail(f"a trip code ({', '.join(TRIPS)} or 0..8)")

    # -- expressions
    def expr(self):
        node = self.term()
        while self.tok.text in ("+", "-") and self.tok.kind == "op":
            op = self.take().text
            node = BinOp(op, node, self.term())
        return node

    def term(self):
        node = self.unary()
        while self.tok.text in ("*", "/") and self.tok.kind == "op":
            op = self.take().text
            node = BinOp(op, node, self.unary())
        return node

    def unary(self):
        if self.tok.kind == "op" and self.tok.text == "-":
            self.take()
            return Neg(self.unary())
        return self.atom()

    def atom(self):
        t = self.tok
        if t.kind == "num":
            self.take()
            return Num(float(t.text))
        if t.kind == "op" and t.text == "(":
            self.take()
            node = self.expr()
            self.expect(")", "')'")
            return node
        if t.kind != "name":
            self.fail("a number, a channel, '(' or a function (max min mean std abs rate rated)")
        name = t.text
        if name in SERIES_FUNCS + AGGREGATES + ("rated",) and self.toks[self.i + 1].text == "(":
            self.take()
            self.take()
            if name == "rated":
                c = self.tok
                if c.kind != "name" or c.text not in RATED_CHANNELS:
                    self.fail(f"a channel with a rated value ({', '.join(RATED_CHANNELS)})")
                self.take()
                self.expect(")", "')'")
                return Rated(c.text)
            arg = self.expr()
            if not _is_series(arg):
                self.fail(f"a time series (a channel) as the argument of {name}", t)
            window = None
            if name in AGGREGATES and self.accept(","):
                start = self.tok
                a = self.number("the window's start time A [s] (A..B)")
                self.expect("..", "'..' (the window A..B [s])")
                b = self.number("the window's end time B [s] (A..B)")
                if not (0 <= a < b):
                    raise RequirementError(f"column {start.col}: expected a window A..B with 0 <= A < B; got "
                                           f"{a:g}..{b:g} in {self.text!r}")
                window = (a, b)
            self.expect(")", "')'" if name in SERIES_FUNCS else "')' or ', A..B'")
            return Func(name, arg, window)
        if name in CHANNEL_NAMES:
            self.take()
            return Chan(name)
        close = difflib.get_close_matches(name, CHANNEL_NAMES, n=3)
        hint = f" (did you mean {', '.join(close)}?)" if close else " (docs/channels.md lists them)"
        raise RequirementError(f"column {t.col}: expected a channel of wtsim.out{hint}; got unknown channel "
                               f"{name!r} in {self.text!r}")


def parse_check(text) -> "Check":
    """One ``expect:`` entry as a :class:`Check`; :class:`RequirementError` if malformed."""
    if not isinstance(text, str):
        raise RequirementError(f"expected a check as text (e.g. 'no trip'); got {text!r}")
    return _Parser(text).check()


# ---------------------------------------------------------------- evaluation

@dataclass
class RunData:
    """What checks read of a finished run: time, channels (name -> array, wtsim.out
    units), the turbine's rated values and the scenario's fault and command times."""
    time: np.ndarray
    channels: dict[str, np.ndarray]
    rated: dict[str, float] = field(default_factory=dict)
    fault_times: tuple[float, ...] = ()
    command_times: tuple[float, ...] = ()

    @classmethod
    def from_arrays(cls, names, data, **kw) -> "RunData":
        names = list(names)
        data = np.asarray(data, dtype=float)
        return cls(data[:, names.index("Time")], {n: data[:, i] for i, n in enumerate(names) if n != "Time"}, **kw)


@dataclass
class Verdict:
    check: str
    passed: bool
    measured: float          # the value the check compared (nan if none)
    limit: str               # the limit as text
    at_s: float | None       # the time it failed (or of the measured value)
    message: str             # one line: what was found
    channels: tuple[str, ...] = ()
    lines: tuple[tuple[str, float], ...] = ()   # (channel, limit value) to draw


class CheckError(ValueError):
    """A check that cannot be evaluated on this run (a channel the plant does not record)."""


@dataclass(frozen=True)
class Scalar:
    value: float
    at: float | None = None


@dataclass(frozen=True)
class Check:
    text: str
    body: tuple
    deadline: Deadline | None = None
    while_state: WhileState | None = None

    # -- what the check reads
    def channels(self) -> tuple[str, ...]:
        kind = self.body[0]
        names: list[str] = []
        if kind in ("cmp", "pct"):
            names = _channels(self.body[1]) + _channels(self.body[3])
        elif kind == "state":
            names = ["SupState"]
        else:
            names = ["SupTrip"]
        if self.while_state is not None:
            names.append("SupState")
        if self.deadline is not None and self.deadline.event.kind == "trip":
            names.append("SupTrip")
        return tuple(dict.fromkeys(names))

    def rated_names(self) -> tuple[str, ...]:
        if self.body[0] in ("cmp", "pct"):
            return tuple(dict.fromkeys(_rated_names(self.body[1]) + _rated_names(self.body[3])))
        return ()

    def events(self) -> tuple[Event, ...]:
        return () if self.deadline is None else (self.deadline.event,)

    # -- evaluation
    def evaluate(self, run: RunData) -> Verdict:
        missing = [c for c in self.channels() if c not in run.channels]
        if missing:
            raise CheckError(f"channel {missing[0]} is not recorded by this plant (devices, generator or "
                             f"structure model decide which channels a run has)")
        t = run.time
        if t.size == 0:
            return Verdict(self.text, False, math.nan, "", None, "the run recorded no samples", self.channels())
        mask = np.ones(t.size, dtype=bool)
        if self.while_state is not None:
            st = np.rint(run.channels["SupState"])
            mask &= (st == self.while_state.state) if self.while_state.op == "==" else \
                (st != self.while_state.state)
        kind = self.body[0]
        t_e = self._event_time(run) if self.deadline is not None else 0.0
        if t_e is None:
            return Verdict(self.text, False, math.nan, "", None,
                           f"the event '{self.deadline.event.text()}' did not happen", self.channels())
        if kind in ("state", "trip") and self.deadline is not None:
            return self._reached(run, mask, t_e)
        if self.deadline is not None:
            mask &= t >= t_e + self.deadline.time_s - 1e-9
        if not mask.any():
            return Verdict(self.text, False, math.nan, "", None, "no samples in the check's domain "
                           "(its 'within' or 'while' leaves none)", self.channels())
        if kind == "no_trip":
            code = np.rint(run.channels["SupTrip"])
            bad = np.flatnonzero(mask & (code != 0))
            if bad.size:
                i = bad[0]
                return Verdict(self.text, False, float(code[i]), "0", float(t[i]),
                               f"trip {TRIP_LABELS.get(int(code[i]), int(code[i]))} at t = {t[i]:.2f} s",
                               self.channels())
            return Verdict(self.text, True, 0.0, "0", None, "no trip", self.channels())
        if kind in ("state", "trip"):
            labels = STATE_LABELS if kind == "state" else [TRIP_LABELS.get(k, str(k)) for k in range(9)]
            x = np.rint(run.channels["SupState" if kind == "state" else "SupTrip"])
            _, op, want = self.body
            ok = (x == want) if op == "==" else (x != want)
            bad = np.flatnonzero(mask & ~ok)
            name = labels[want]
            if bad.size:
                i = bad[0]
                return Verdict(self.text, False, float(x[i]), f"{op} {name}", float(t[i]),
                               f"{kind} {labels[int(x[i])] if 0 <= x[i] < len(labels) else x[i]} at "
                               f"t = {t[i]:.2f} s", self.channels())
            return Verdict(self.text, True, float(want), f"{op} {name}", None, f"{kind} {op} {name} throughout",
                           self.channels())
        env = _Env(run, mask)
        lhs = env.value(self.body[1])
        rhs = env.value(self.body[3])
        if kind == "pct":
            pct = self.body[2]
            return self._percent(env, lhs, pct, rhs)
        return self._compare(env, lhs, self.body[2], rhs)

    def plot_series(self, run: RunData) -> tuple[str, np.ndarray, float | None] | None:
        """(label, time series, limit) of what the check compares, for a plot: the left side
        with its aggregates taken off (``max(abs(rate(X)))`` plots ``abs(rate(X))``) and the
        right side when it is a number; None for state, trip and no-trip checks."""
        if self.body[0] not in ("cmp", "pct"):
            return None
        node = self.body[1]
        while isinstance(node, Func) and node.name in AGGREGATES:
            node = node.arg
        env = _Env(run, np.ones(run.time.size, dtype=bool))
        try:
            series = env.series(env.value(node))
            rhs = env.value(self.body[3])
        except CheckError:
            return None
        return _text(node), series, rhs.value if isinstance(rhs, Scalar) else None

    def _event_time(self, run: RunData) -> float | None:
        ev = self.deadline.event
        if ev.kind == "time":
            return ev.time_s
        if ev.kind == "fault":
            return min(run.fault_times) if run.fault_times else None
        if ev.kind == "command":
            return min(run.command_times) if run.command_times else None
        code = np.flatnonzero(np.rint(run.channels["SupTrip"]) != 0)
        return float(run.time[code[0]]) if code.size else None

    def _reached(self, run: RunData, mask: np.ndarray, t_e: float) -> Verdict:
        kind, op, want = self.body
        t = run.time
        x = np.rint(run.channels["SupState" if kind == "state" else "SupTrip"])
        labels = STATE_LABELS if kind == "state" else [TRIP_LABELS.get(k, str(k)) for k in range(9)]
        name = labels[want]
        T = self.deadline.time_s
        ok = ((x == want) if op == "==" else (x != want)) & mask & (t >= t_e - 1e-9)
        idx = np.flatnonzero(ok)
        lim = f"{op} {name} within {T:g} s"
        ev = self.deadline.event.text()
        if idx.size and t[idx[0]] <= t_e + T + 1e-9:
            dt = float(t[idx[0]] - t_e)
            return Verdict(self.text, True, dt, lim, float(t[idx[0]]),
                           f"{kind} {name} {dt:.2f} s after {ev}", self.channels())
        j = min(int(np.searchsorted(t, t_e + T)), t.size - 1)
        now = labels[int(x[j])] if 0 <= x[j] < len(labels) else str(x[j])
        if idx.size:
            dt = float(t[idx[0]] - t_e)
            msg = f"{kind} {name} only {dt:.2f} s after {ev} ({now} at the deadline)"
        else:
            dt = math.inf
            msg = f"{kind} {name} never reached after {ev} ({now} at the deadline t = {t[j]:.2f} s)"
        return Verdict(self.text, False, dt, lim, float(min(t_e + T, t[-1])), msg, self.channels())

    def _limit_lines(self, rhs, env) -> tuple:
        """(channel, value) lines to draw: the limit on the channel the lhs reads, when the
        lhs is a channel (or a function of one) and the limit a number."""
        lhs_ch = _channels(self.body[1])
        if len(lhs_ch) == 1 and isinstance(rhs, Scalar) and self.body[0] == "cmp" and \
                isinstance(self.body[1], (Chan, Func)):
            node = self.body[1]
            while isinstance(node, Func) and node.name in AGGREGATES:
                node = node.arg
            if isinstance(node, Chan):
                return ((node.name, rhs.value),)
        return ()

    def _compare(self, env, lhs, op, rhs) -> Verdict:
        t = env.run.time
        fn = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal,
              "==": np.equal, "!=": np.not_equal}[op]
        lines = self._limit_lines(rhs, env)
        if isinstance(lhs, Scalar) and isinstance(rhs, Scalar):
            ok = bool(fn(lhs.value, rhs.value))
            return Verdict(self.text, ok, lhs.value, f"{op} {rhs.value:.6g}", lhs.at,
                           f"{lhs.value:.6g} {'' if ok else 'not '}{op} {rhs.value:.6g}", self.channels(), lines)
        a = env.series(lhs)
        b = env.series(rhs)
        m = env.mask
        ok = fn(a, b) | ~m
        with np.errstate(invalid="ignore"):
            margin = np.where(m, a - b, np.nan)
        if op in ("<", "<="):
            i = int(np.nanargmax(margin))
        elif op in (">", ">="):
            i = int(np.nanargmin(margin))
        else:
            i = int(np.flatnonzero(m)[0])
        bad = np.flatnonzero(~ok)
        passed = bad.size == 0
        if not passed and op in ("==", "!="):
            i = int(bad[0])
        at = float(t[bad[0]]) if not passed else float(t[i])
        msg = (f"holds at every sample (worst {a[i]:.6g} at t = {t[i]:.2f} s)" if passed else
               f"{a[bad[0]]:.6g} {op} {b[bad[0]]:.6g} fails at t = {t[bad[0]]:.2f} s (worst {a[i]:.6g} at "
               f"t = {t[i]:.2f} s)")
        return Verdict(self.text, passed, float(a[i]), f"{op} {b[i]:.6g}", at, msg, self.channels(), lines)

    def _percent(self, env, lhs, pct, rhs) -> Verdict:
        t = env.run.time
        if isinstance(lhs, Scalar) and isinstance(rhs, Scalar):
            tol = abs(rhs.value) * pct / 100.0
            ok = abs(lhs.value - rhs.value) <= tol
            dev = 100.0 * (lhs.value - rhs.value) / rhs.value if rhs.value else math.inf
            return Verdict(self.text, ok, lhs.value, f"{rhs.value:.6g} +/- {pct:g} %", lhs.at,
                           f"{lhs.value:.6g}: {dev:+.2f} % of {rhs.value:.6g}", self.channels())
        a, b, m = env.series(lhs), env.series(rhs), env.mask
        dev = np.where(m, np.abs(a - b) - np.abs(b) * pct / 100.0, -np.inf)
        i = int(np.argmax(dev))
        ok = bool(dev[i] <= 0)
        return Verdict(self.text, ok, float(a[i]), f"{b[i]:.6g} +/- {pct:g} %", float(t[i]),
                       f"worst {a[i]:.6g} at t = {t[i]:.2f} s ({'within' if ok else 'outside'} "
                       f"{pct:g} % of {b[i]:.6g})", self.channels())


class _Env:
    """Expression values over a run: time series (arrays) or :class:`Scalar` numbers."""

    def __init__(self, run: RunData, mask: np.ndarray):
        self.run, self.mask = run, mask

    def series(self, v) -> np.ndarray:
        return v if isinstance(v, np.ndarray) else np.full(self.run.time.size, v.value)

    def value(self, node):
        if isinstance(node, Num):
            return Scalar(node.value)
        if isinstance(node, Chan):
            return self.run.channels[node.name]
        if isinstance(node, Rated):
            if node.name not in self.run.rated:
                raise CheckError(f"rated({node.name}): the turbine's rated value is not known")
            return Scalar(float(self.run.rated[node.name]))
        if isinstance(node, Neg):
            v = self.value(node.arg)
            return -v if isinstance(v, np.ndarray) else Scalar(-v.value, v.at)
        if isinstance(node, BinOp):
            a, b = self.value(node.a), self.value(node.b)
            op = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide}[node.op]
            if isinstance(a, Scalar) and isinstance(b, Scalar):
                with np.errstate(divide="ignore", invalid="ignore"):
                    return Scalar(float(op(a.value, b.value)), a.at if a.at is not None else b.at)
            with np.errstate(divide="ignore", invalid="ignore"):
                return op(self.series(a), self.series(b))
        arg = self.value(node.arg)
        if node.name == "abs":
            return np.abs(arg)
        if node.name == "rate":
            t = self.run.time
            return np.gradient(arg, t) if t.size > 1 else np.zeros_like(arg)
        m = self.mask
        t = self.run.time
        if node.window is not None:
            m = m & (t >= node.window[0] - 1e-9) & (t <= node.window[1] + 1e-9)
        idx = np.flatnonzero(m)
        if idx.size == 0:
            raise CheckError(f"{_text(node)}: no samples in its window")
        x = arg[idx]
        if node.name == "max":
            j = int(np.argmax(x))
            return Scalar(float(x[j]), float(t[idx[j]]))
        if node.name == "min":
            j = int(np.argmin(x))
            return Scalar(float(x[j]), float(t[idx[j]]))
        mid = float(t[idx[idx.size // 2]])
        return Scalar(float(np.mean(x) if node.name == "mean" else np.std(x)), mid)


# ---------------------------------------------------------------- helpers

def check_against_run(check: Check, duration_s: float, n_faults: int, n_commands: int) -> str | None:
    """What is wrong with ``check`` for a scenario (an event it lacks, a time past its end),
    else None."""
    for ev in check.events():
        if ev.kind == "fault" and not n_faults:
            return "'after fault' needs a fault in the scenario (faults:)"
        if ev.kind == "command" and not n_commands:
            return "'after command' needs an operator command in the scenario (commands:)"
        if ev.kind == "time" and ev.time_s >= duration_s:
            return f"'after t={ev.time_s:g}' lies beyond the duration {duration_s:g} s"
    for node in _aggregates(check):
        if node.window is not None and node.window[0] >= duration_s:
            return f"the window {node.window[0]:g}..{node.window[1]:g} s starts beyond the duration {duration_s:g} s"
    return None


def _aggregates(check: Check):
    def walk(node):
        if isinstance(node, Func):
            yield node
            yield from walk(node.arg)
        elif isinstance(node, BinOp):
            yield from walk(node.a)
            yield from walk(node.b)
        elif isinstance(node, Neg):
            yield from walk(node.arg)
    if check.body[0] in ("cmp", "pct"):
        yield from walk(check.body[1])
        yield from walk(check.body[3])


def expect_line(path, index: int) -> int | None:
    """The line (1-based) of entry ``index`` of a YAML file's ``expect:`` list, or None."""
    from pathlib import Path

    import yaml
    try:
        root = yaml.compose(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return None
    if not isinstance(root, yaml.MappingNode):
        return None
    for k, v in root.value:
        if getattr(k, "value", None) == "expect":
            if isinstance(v, yaml.SequenceNode) and 0 <= index < len(v.value):
                return v.value[index].start_mark.line + 1
            return v.start_mark.line + 1
    return None
