"""Unit tests of the block kernel and scheduler: wiring checks, ordering, rates,
state store, determinism."""
from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from conftest import make_run
from wtsim.errors import WiringError
from wtsim.sim.block import Block, Params, Signal
from wtsim.sim.runner import DiskRows, Recorder, Simulation
from wtsim.sim.scheduler import Diagram
from wtsim.io.channels import Channel


class GainP(Params):
    gain: float = 1.0


@njit(cache=True)
def _src_out(t, x, u, y, p):
    y[0] = p[0] * t


@njit(cache=True)
def _gain_out(t, x, u, y, p):
    y[0] = p[0] * u[0]


@njit(cache=True)
def _int_out(t, x, u, y, p):
    y[0] = x[0]


@njit(cache=True)
def _int_upd(t, dt, x, u, p):
    x[0] += dt * u[0]


class Ramp(Block):
    outputs = (Signal("a", "-"),)
    Params = GainP
    output_kernel = _src_out

    def pack_params(self):
        return np.array([self.params.gain])


class Gain(Block):
    inputs = (Signal("a", "-"),)
    outputs = (Signal("b", "-"),)
    feedthrough = frozenset({"a"})
    Params = GainP
    output_kernel = _gain_out

    def pack_params(self):
        return np.array([self.params.gain])


class Integrator(Block):
    inputs = (Signal("b", "-"),)
    outputs = (Signal("c", "-"),)
    states = (Signal("c", "-"),)
    Params = GainP
    output_kernel = _int_out
    update_kernel = _int_upd


class LoopGain(Gain):
    inputs = (Signal("b", "-"),)
    outputs = (Signal("a", "-"),)
    feedthrough = frozenset({"b"})


def test_missing_producer_names_block_and_input():
    with pytest.raises(WiringError, match=r"input g\.a is unconnected.*'a'"):
        Diagram([Gain("g", GainP())], 0.01)


def test_two_producers_named():
    with pytest.raises(WiringError, match=r"signal 'a' is driven by two blocks: 'r1' and 'r2'"):
        Diagram([Ramp("r1", GainP()), Ramp("r2", GainP()), Gain("g", GainP())], 0.01)


def test_algebraic_loop_names_blocks():
    with pytest.raises(WiringError, match=r"algebraic loop.*g1 -> g2 -> g1|g2 -> g1 -> g2"):
        Diagram([Gain("g1", GainP()), LoopGain("g2", GainP())], 0.01)


def test_explicit_connection_and_bad_reference():
    # Gain's input 'a' taken explicitly from r2 while r1 drives nothing the gain sees
    class Ramp2(Ramp):
        outputs = (Signal("a2", "-"),)
    d = Diagram([Ramp2("r2", GainP(gain=3.0)), Gain("g", GainP(), connect={"a": "r2.a2"})], 0.5)
    sim = Simulation(d)
    sim.advance(3)       # outputs of the last step were evaluated at t = 1.0
    assert d.sig[d.signal_slice("b")][0] == pytest.approx(3.0 * 1.0)
    with pytest.raises(WiringError, match=r"no output 'zz'"):
        Diagram([Ramp2("r2", GainP()), Gain("g", GainP(), connect={"a": "r2.zz"})], 0.5)


def test_feedthrough_order_independent_of_list_order():
    blocks = [Integrator("i", GainP()), Gain("g", GainP(gain=2.0)), Ramp("r", GainP(gain=1.0))]
    d = Diagram(blocks, 0.1)
    assert [b.name for b in d.order].index("r") < [b.name for b in d.order].index("g")
    sim = Simulation(d)
    sim.advance(10)
    # c(t) = sum_k dt * 2 * t_k over k = 0..9 (explicit, inputs held): 2 * dt^2 * 45
    assert d.store.view("i")[0] == pytest.approx(2 * 0.1 * 0.1 * 45)


def test_multirate_block_holds_its_output():
    d = Diagram([Ramp("r", GainP()), Gain("g", GainP(), rate=4)], 0.25)
    ch = [Channel("B", "-", "b")]
    rec = Recorder(d, ch)
    Simulation(d, rec).advance(8)
    b = rec.data()[:, 1]
    # updated at k = 0, 4 (t = 0, 1), held in between
    assert list(b) == [0, 0, 0, 0, 1, 1, 1, 1]


def test_block_is_immutable_and_rejects_unknown_params():
    g = Gain("g", GainP())
    with pytest.raises(AttributeError):
        g.rate = 3
    with pytest.raises(ValueError):
        GainP(gain=1.0, gian=2.0)


def test_state_store_snapshot_restore_reset():
    d = Diagram([Ramp("r", GainP()), Gain("g", GainP()), Integrator("i", GainP())], 0.1)
    sim = Simulation(d)
    sim.advance(5)
    snap = d.store.snapshot()
    v5 = d.store.view("i")[0]
    sim.advance(5)
    assert d.store.view("i")[0] != v5
    d.store.restore(snap)
    assert d.store.view("i")[0] == v5
    d.store.reset()
    assert d.store.view("i")[0] == 0.0


def test_chunked_and_single_stepping_agree():
    def final(chunk):
        d = Diagram([Ramp("r", GainP()), Gain("g", GainP(gain=0.7)), Integrator("i", GainP())], 0.01)
        sim = Simulation(d, max_chunk=chunk)
        sim.advance(1000)
        return d.store.x.copy()
    assert np.array_equal(final(1), final(100_000))


def test_recorder_without_keep_discards_flushed_rows():
    d = Diagram([Ramp("r", GainP()), Gain("g", GainP())], 0.1)
    rec = Recorder(d, [Channel("B", "-", "b")], capacity=4, keep=False)
    Simulation(d, rec).advance(10)
    rec.flush()
    assert rec.rows_flushed == 10 and rec.data().shape == (0, 2)


def test_disk_rows_keep_what_memory_keeps_and_leave_no_file(tmp_path):
    """The session's row store: a mapped scratch file, unlinked at once, that grows when a
    run records more rows than expected -- the same rows as the in-memory recorder."""
    def run(keep):
        d = Diagram([Ramp("r", GainP()), Gain("g", GainP(gain=0.5)), Integrator("i", GainP())], 0.01)
        rec = Recorder(d, [Channel("B", "-", "b"), Channel("C", "-", "c")], capacity=7, keep=keep)
        Simulation(d, rec).advance(500)
        return rec.data()

    store = DiskRows(tmp_path, 3, 16)           # 16 expected, 500 recorded: grows five times
    on_disk, in_memory = run(store), run(True)
    assert on_disk.shape == in_memory.shape == (500, 3)
    assert np.array_equal(np.asarray(on_disk), in_memory)
    assert on_disk[-1, 1] == pytest.approx(0.5 * 499 * 0.01) and on_disk[-1, 0] == pytest.approx(4.99)
    assert list(tmp_path.iterdir()) == []


def test_session_result_rows_are_not_held_in_memory(tmp_path):
    """simulate() returns the channels as a view of the mapped store (what the summary was
    computed from), not a copy in RAM; the output file has the same rows."""
    from wtsim.io.outfile import read_out
    from wtsim.session import simulate

    res = simulate(make_run(turbine="nrel5mw", controller="builtin", wind="8", tmax=2.0, aero="rotor_effective"), tmp_path)
    assert isinstance(res.data.base, np.memmap) or isinstance(res.data, np.memmap)
    assert res.data.shape[0] == 200 and res.channel("Time")[-1] == pytest.approx(1.99)
    names, _, table = read_out(res.out_file)
    assert np.allclose(table[:, names.index("GenPwr")], res.channel("GenPwr"), rtol=1e-6)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".wtsim-rows")) == []


# ---------------------------------------------------------------- host requests
@njit(cache=True)
def _asker_upd(t, dt, x, u, p):
    # x = [integral of the input, request]; asks the host at the steps k in p
    x[0] += dt * u[0]
    k = int(round(t / dt))
    for j in range(p.shape[0]):
        if k == int(p[j]):
            x[1] = 1.0 + j


class Asker(Block):
    """Integrates its input and asks the host at given steps (``serve`` logs and clears)."""
    inputs = (Signal("a", "-"),)
    outputs = (Signal("c", "-"),)
    states = (Signal("c", "-"), Signal("request", "-"))
    Params = GainP
    output_kernel = _int_out
    update_kernel = _asker_upd
    request_state = "request"

    def __init__(self, name, steps, fail_at=None):
        super().__init__(name, GainP())
        object.__setattr__(self, "steps", tuple(steps))
        object.__setattr__(self, "log", [])
        object.__setattr__(self, "fail_at", fail_at)

    def pack_params(self):
        return np.array(self.steps, float)

    def serve(self, t, x, u):
        self.log.append((round(t, 9), int(x[1]), float(u[0]), float(x[0])))
        if self.fail_at is not None and int(x[1]) == self.fail_at:
            raise RuntimeError("served a failure")
        x[1] = 0.0


def test_host_requests_stop_the_compiled_run_at_their_step():
    """The compiled run stops after the step whose update raised the request; ``serve``
    sees that step's time, inputs and updated state; the trajectory is that of a run
    without requests."""
    dt = 0.1
    ask = Asker("q", steps=(3, 7))
    d = Diagram([Ramp("r", GainP(gain=2.0)), ask], dt)
    rec = Recorder(d, [Channel("C", "-", "c")])
    sim = Simulation(d, rec)
    sim.advance(10)
    # served at steps 3 and 7: input a = 2 t there; state = integral up to t + dt
    assert [(t, j) for t, j, _, _ in ask.log] == [(0.3, 1), (0.7, 2)]
    assert [a for _, _, a, _ in ask.log] == pytest.approx([0.6, 1.4])
    assert [c for _, _, _, c in ask.log] == pytest.approx([dt * 2 * dt * sum(range(k + 1)) for k in (3, 7)])
    plain = Diagram([Ramp("r", GainP(gain=2.0)), Integrator("q", GainP(), connect={"b": "r.a"})], dt)
    rec2 = Recorder(plain, [Channel("C", "-", "c")])
    Simulation(plain, rec2).advance(10)
    assert np.array_equal(rec.data(), rec2.data())
    assert sim.k == 10 and d.store.view("q")[1] == 0.0


def test_failing_request_leaves_the_run_at_its_step():
    ask = Asker("q", steps=(4,), fail_at=1)
    d = Diagram([Ramp("r", GainP()), ask], 0.1)
    sim = Simulation(d)
    with pytest.raises(RuntimeError, match="served a failure"):
        sim.advance(10)
    assert sim.k == 4            # the step of the failure: recorded, not counted as done


@njit(cache=True)
def _sq_out(t, x, u, y, p):
    y[0] = u[0] * u[0]          # an "expensive" evaluation the update reuses


@njit(cache=True)
def _sq_upd(t, dt, x, u, p, y):
    x[0] += dt * y[0]


class SquareIntegrator(Block):
    inputs = (Signal("a", "-"),)
    outputs = (Signal("sq", "-"),)
    states = (Signal("s", "-"),)
    feedthrough = frozenset({"a"})
    Params = GainP
    output_kernel = _sq_out
    update_kernel = _sq_upd
    update_reads_outputs = True


def test_update_reads_the_outputs_of_the_same_step():
    """``update_reads_outputs``: the update gets the block's outputs evaluated at the same
    (t, x, u): integral of (2 t)^2 by explicit Euler."""
    dt = 0.1
    d = Diagram([Ramp("r", GainP(gain=2.0)), SquareIntegrator("s", GainP(), rate=2)], dt)
    Simulation(d).advance(10)
    # updated at k = 0, 2, .., 8 with step 2 dt and the square of a = 2 t_k
    assert d.store.view("s")[0] == pytest.approx(sum(2 * dt * (2 * k * dt) ** 2 for k in range(0, 10, 2)))
