"""Real-time pacing logic with a fake clock: releases, lateness, overruns, policy."""
from __future__ import annotations

import pytest

from wtsim.sim.realtime import OverrunStop, Pacer, RealtimeSpec, run_realtime


class FakeClock:
    def __init__(self):
        self.now = 100.0
        self.sleeps = []

    def clock(self):
        self.now += 1e-6          # every reading costs a microsecond (the spin loop ends)
        return self.now

    def sleep(self, s):
        self.sleeps.append(s)
        self.now += s + 0.0002    # the OS wakes us 0.2 ms late


class FakeSim:
    """Stands in for Simulation: each step costs the time given by `cost(k)`."""

    class D:
        dt = 0.01

    def __init__(self, clock, cost):
        self.d = self.D()
        self.k = 0
        self.clock = clock
        self.cost = cost

    @property
    def t(self):
        return self.k * self.d.dt

    def advance(self, n):
        for _ in range(n):
            self.clock.now += self.cost(self.k)
            self.k += 1


def test_pacer_sleeps_then_spins_to_release():
    fc = FakeClock()
    p = Pacer(0.01, clock=fc.clock, sleep=fc.sleep, spin_s=0.001)
    p.start()
    t0 = p.t0
    start = p.wait_for(3)
    assert start >= t0 + 0.03 and start - (t0 + 0.03) < 1e-5
    assert fc.sleeps and fc.sleeps[0] == pytest.approx(0.03 - 0.001, abs=1e-5)


def test_steps_are_paced_and_not_late_when_fast():
    fc = FakeClock()
    sim = FakeSim(fc, lambda k: 0.001)
    st = run_realtime(sim, 1.0, pacer=Pacer(0.01, clock=fc.clock, sleep=fc.sleep))
    assert sim.k == 100 and st.steps == 99          # step 0 initialises before the clock starts
    assert st.overruns == 0
    assert max(st.lateness_s) < 1e-5
    assert st.wall_s == pytest.approx(0.98 + 0.001, abs=1e-4)   # last release 0.98 s + its 1 ms step
    assert st.busy_s / st.wall_s == pytest.approx(0.1, rel=0.05)


def test_overruns_counted_and_backlog_worked_off():
    fc = FakeClock()
    # step 50 takes 35 ms: it overruns, and the next steps start late until caught up
    sim = FakeSim(fc, lambda k: 0.035 if k == 50 else 0.002)
    st = run_realtime(sim, 1.0, pacer=Pacer(0.01, clock=fc.clock, sleep=fc.sleep))
    # backlog 25 ms, worked off at 8 ms per step: steps 50..53 finish after the next release
    assert st.overruns == 4
    late = st.summary()
    assert late["lateness_max_ms"] == pytest.approx(25.0 + 0.0, abs=0.2)
    assert late["overruns"] == 4 and st.lateness_s[-1] < 1e-5


def test_overrun_stop_policy():
    fc = FakeClock()
    sim = FakeSim(fc, lambda k: 0.02 if k == 10 else 0.001)
    with pytest.raises(OverrunStop, match="overrun at t = 0.110"):
        run_realtime(sim, 1.0, RealtimeSpec(on_overrun="stop"), pacer=Pacer(0.01, clock=fc.clock, sleep=fc.sleep))
    assert sim.k == 11


def test_speed_factor_paces_faster_than_real_time(monkeypatch):
    """``--speed 10``: a base step of 10 ms is released every 1 ms of wall time; 1 s simulated
    takes 0.1 s (steps 1..99 paced), the lateness and load are those of the 1 ms period."""
    from wtsim.sim import realtime
    fc = FakeClock()
    monkeypatch.setattr(realtime, "Pacer", lambda period: Pacer(period, clock=fc.clock, sleep=fc.sleep,
                                                                spin_s=0.0001))
    sim = FakeSim(fc, lambda k: 0.0002)
    st = run_realtime(sim, 1.0, RealtimeSpec(enabled=True, speed=10.0))
    assert sim.k == 100 and st.period_s == pytest.approx(0.001)
    assert st.wall_s == pytest.approx(0.098 + 0.0002, abs=5e-4) and st.overruns == 0   # real time: 0.98 s
    assert st.busy_s / st.wall_s == pytest.approx(0.2, rel=0.05)
    with pytest.raises(ValueError):
        RealtimeSpec(speed=0.0)
