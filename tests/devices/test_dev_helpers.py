"""Test inputs for the device tests: constant and piecewise-constant source blocks,
a ramp source, the NREL 5-MW device file, and a diagram runner.  The sources are
checked here so that the device tests can rely on them."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from numba import njit

from conftest import REPO
from wtsim.io.channels import Channel
from wtsim.model.process import DevicesFile
from wtsim.sim.block import Block, Params, Signal
from wtsim.sim.runner import Recorder, Simulation
from wtsim.sim.scheduler import Diagram


def _sections(raw):
    return {k: raw[k] for k in ("devices", "thermal", "sensors")}


RAW = _sections(yaml.safe_load((REPO / "turbines/nrel5mw/process.yaml").read_text()))
NREL = DevicesFile.model_validate(RAW)
DEV, TH = NREL.devices, NREL.thermal


class SchedP(Params):
    times: tuple[float, ...] = ()
    values: tuple[tuple[float, ...], ...]


@njit(cache=True)
def _sched_out(t, x, u, y, p):
    n = y.shape[0]
    m = int(p[0])
    seg = 0
    for j in range(m):
        if t >= p[1 + j] - 1e-9:
            seg = j + 1
    base = 1 + m + seg * n
    for i in range(n):
        y[i] = p[base + i]


def schedule(name, signals, values, times=()):
    """Outputs ``values[k]`` from ``times[k-1]`` on (piecewise constant)."""
    cls = type(f"Sched_{name}", (Block,), {
        "outputs": tuple(signals), "Params": SchedP, "output_kernel": _sched_out,
        "pack_params": lambda self: np.array([len(self.params.times), *self.params.times,
                                              *np.ravel(self.params.values)], float)})
    return cls(name, SchedP(times=tuple(times), values=tuple(tuple(v) for v in values)))


def source(name, signals, values):
    return schedule(name, signals, [values])


class RampP(Params):
    q0: float
    t_end: float


@njit(cache=True)
def _ramp_out(t, x, u, y, p):
    y[0] = p[0] * (1.0 - t / p[1]) if t < p[1] else 0.0


class Ramp(Block):
    outputs = (Signal("hss_brake_heat_w", "W"),)
    Params = RampP
    output_kernel = _ramp_out

    def pack_params(self):
        return np.array([self.params.q0, self.params.t_end])


def sig(name, n=1):
    return Signal(name, "", n)


def run(blocks, dt, n, names, every=1):
    d = Diagram(blocks, dt)
    rec = Recorder(d, [Channel(f"{s}[{e}]", "", s, e) for s, e in names], every=every,
                   capacity=n // every + 2)
    Simulation(d, rec).advance(n)
    data = rec.data()
    return data[:, 0], {key: data[:, i + 1] for i, key in enumerate(names)}


def test_schedule_and_ramp_sources():
    s = schedule("s", [sig("a"), sig("b")], [(1.0, 2.0), (3.0, 4.0)], times=(0.05,))
    t, y = run([s, Ramp("r", RampP(q0=10.0, t_end=0.1))], 0.01, 20,
               [("a", 0), ("b", 0), ("hss_brake_heat_w", 0)])
    assert list(y[("a", 0)][:7]) == [1, 1, 1, 1, 1, 3, 3]
    assert y[("b", 0)][-1] == 4.0
    assert y[("hss_brake_heat_w", 0)][:3] == pytest.approx([10.0, 9.0, 8.0])
    assert y[("hss_brake_heat_w", 0)][15] == 0.0
