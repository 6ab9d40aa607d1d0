"""Verification of the plant blocks against analytic solutions: each block is run
alone in a diagram with prescribed inputs and compared with the closed-form
response of the equations in its docstring."""
from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from wtsim.devices.pitch import PitchServo, PitchServoParams
from wtsim.dynamics.electric.torque_lag import GeneratorTorqueLag, TorqueLagParams
from wtsim.dynamics.structure.drivetrain import DrivetrainParams, TwoMassDrivetrain
from wtsim.io.channels import Channel
from wtsim.sim.block import Block, Params, Signal
from wtsim.sim.runner import Recorder, Simulation
from wtsim.sim.scheduler import Diagram


class ConstP(Params):
    values: tuple[float, ...]


@njit(cache=True)
def _const_out(t, x, u, y, p):
    for i in range(y.shape[0]):
        y[i] = p[i]


def source(name, signals, values):
    """A block emitting constant signals (test input)."""
    cls = type(f"Src_{name}", (Block,), {"outputs": tuple(signals), "Params": ConstP,
                                         "output_kernel": _const_out,
                                         "pack_params": lambda self: np.array(self.params.values)})
    return cls(name, ConstP(values=tuple(values)))


def run(blocks, dt, n, channels):
    d = Diagram(blocks, dt)
    rec = Recorder(d, channels, capacity=n + 1)
    Simulation(d, rec).advance(n)
    return rec.data()


# ---------------------------------------------------------------- drive train
NREL = dict(rotor_inertia_kg_m2=38677040.6, gen_inertia_kg_m2=534.116, gearbox_ratio=97.0,
            shaft_stiffness_n_m_rad=8.67637e8)


def test_drivetrain_free_free_torsion_frequency_and_damping():
    c = 6.215e6
    p = DrivetrainParams(**NREL, shaft_damping_n_m_s_rad=c, initial_rotor_speed_rad_s=1.0,
                         initial_shaft_torque_n_m=1.0e6)
    src = source("src", [Signal("aero_torque_n_m", "N*m"), Signal("gen_torque_n_m", "N*m"),
                         Signal("hss_brake_torque_n_m", "N*m"), Signal("gbx_loss_torque_n_m", "N*m")], [0.0, 0.0, 0.0, 0.0])
    dt, n = 0.002, 5000
    data = run([src, TwoMassDrivetrain("dt", p)], dt, n, [Channel("Q", "N*m", "lss_torque_n_m")])
    q = data[:, 1]
    Jr, Jg = NREL["rotor_inertia_kg_m2"], NREL["gen_inertia_kg_m2"] * 97.0 ** 2
    k = NREL["shaft_stiffness_n_m_rad"]
    jeq = Jr * Jg / (Jr + Jg)
    wn = np.sqrt(k / jeq)
    zeta = c / (2 * np.sqrt(k * jeq))
    # analytic free response of the twist: q(t) ~ exp(-zeta wn t) cos(wd t + phi)
    up = np.where((q[:-1] < 0) & (q[1:] >= 0))[0]
    period = np.mean(np.diff(up)) * dt
    wd = wn * np.sqrt(1 - zeta ** 2)
    assert 2 * np.pi / period == pytest.approx(wd, rel=2e-3)
    peaks = [np.max(q[a:b]) for a, b in zip(up[:-1], up[1:])]
    measured_decrement = np.log(peaks[0] / peaks[1])
    assert measured_decrement == pytest.approx(2 * np.pi * zeta / np.sqrt(1 - zeta ** 2), rel=0.02)


def test_drivetrain_conserves_angular_momentum_without_external_torque():
    p = DrivetrainParams(**NREL, shaft_damping_n_m_s_rad=6.215e6, initial_rotor_speed_rad_s=1.2,
                         initial_shaft_torque_n_m=3.0e6)
    src = source("src", [Signal("aero_torque_n_m", "N*m"), Signal("gen_torque_n_m", "N*m"),
                         Signal("hss_brake_torque_n_m", "N*m"), Signal("gbx_loss_torque_n_m", "N*m")], [0.0, 0.0, 0.0, 0.0])
    data = run([src, TwoMassDrivetrain("dt", p)], 0.01, 3000,
               [Channel("wr", "rad/s", "rotor_speed_rad_s"), Channel("wg", "rad/s", "gen_speed_rad_s")])
    L = NREL["rotor_inertia_kg_m2"] * data[:, 1] + NREL["gen_inertia_kg_m2"] * 97.0 * data[:, 2]
    assert np.ptp(L) / L[0] < 1e-9
    # and the damper brings both masses to the common speed
    assert data[-1, 2] / 97.0 == pytest.approx(data[-1, 1], rel=1e-6)


def test_drivetrain_spin_up_under_constant_torque():
    """Constant net torque Q on the coupled rigid system: Omega(t) = Omega0 + Q t / J_total."""
    p = DrivetrainParams(**NREL, shaft_damping_n_m_s_rad=6.215e6, initial_rotor_speed_rad_s=1.0,
                         initial_shaft_torque_n_m=0.0)
    Q = 2.0e6
    src = source("src", [Signal("aero_torque_n_m", "N*m"), Signal("gen_torque_n_m", "N*m"),
                         Signal("hss_brake_torque_n_m", "N*m"), Signal("gbx_loss_torque_n_m", "N*m")], [Q, 0.0, 0.0, 0.0])
    data = run([src, TwoMassDrivetrain("dt", p)], 0.01, 2001, [Channel("wr", "rad/s", "rotor_speed_rad_s")])
    J = NREL["rotor_inertia_kg_m2"] + NREL["gen_inertia_kg_m2"] * 97.0 ** 2
    # mean over the last torsion cycles removes the small shaft oscillation
    t = data[:, 0]
    m = t > 15.0
    slope = np.polyfit(t[m], data[m, 1], 1)[0]
    assert slope == pytest.approx(Q / J, rel=2e-3)


def _braked(Q_aero, T_brake, w0, seconds, dt=0.01):
    p = DrivetrainParams(**NREL, shaft_damping_n_m_s_rad=6.215e6, initial_rotor_speed_rad_s=w0,
                         initial_shaft_torque_n_m=0.0)
    src = source("src", [Signal("aero_torque_n_m", "N*m"), Signal("gen_torque_n_m", "N*m"),
                         Signal("hss_brake_torque_n_m", "N*m"), Signal("gbx_loss_torque_n_m", "N*m")],
                 [Q_aero, 0.0, T_brake, 0.0])
    return run([src, TwoMassDrivetrain("dt", p)], dt, int(round(seconds / dt)),
               [Channel("wr", "rad/s", "rotor_speed_rad_s"), Channel("wg", "rad/s", "gen_speed_rad_s"),
                Channel("psi", "rad", "rotor_azimuth_rad"), Channel("Q", "N*m", "lss_torque_n_m")])


def test_drivetrain_brake_stops_at_the_coulomb_rate_then_holds():
    """Shaft brake of capacity T_b on the HSS, no other torque: while the disc slips the
    coupled system decelerates at N T_b / J_total (Coulomb friction), so it stops after
    Omega_0 J_total / (N T_b); then the disc sticks, the generator stands exactly still and
    the rotor's shaft oscillation decays to rest -- no creep."""
    T_b, w0 = 28116.2, 0.5                       # NREL 5-MW HSSBrTqF
    data = _braked(0.0, T_b, w0, 40.0)
    t, wr, wg = data[:, 0], data[:, 1], data[:, 2]
    J = NREL["rotor_inertia_kg_m2"] + NREL["gen_inertia_kg_m2"] * 97.0 ** 2
    t_stop = w0 * J / (97.0 * T_b)
    slip = (t > 2.0) & (t < t_stop - 2.0)
    assert np.polyfit(t[slip], wr[slip], 1)[0] == pytest.approx(-97.0 * T_b / J, rel=5e-3)
    stopped = np.argmax(wg <= 0.0)
    assert t[stopped] == pytest.approx(t_stop, abs=0.3)
    assert np.all(wg[stopped:] == 0.0)
    # the rotor swings on the shaft against the held generator (sqrt(k / J_r) = 4.7 rad/s,
    # 1.7 % damping) about rest: no mean speed, decaying
    early = (t > t_stop + 2.0) & (t < t_stop + 12.0)
    late = t > t_stop + 22.0
    assert abs(wr[early].mean()) < 0.05 * np.abs(wr[early]).max()
    assert np.abs(wr[late]).max() < 0.6 * np.abs(wr[early]).max()
    assert abs(data[late, 3].mean() - data[early, 3].mean()) < 1e-3          # no creep [rad]


@pytest.mark.parametrize("fraction", [0.5, 1.5])
def test_drivetrain_brake_holds_below_its_capacity_and_slips_above(fraction):
    """A parked rotor under an aerodynamic torque Q: below the brake's capacity (Q < N T_b)
    the disc sticks and the rotor stays put (the shaft takes Q); above it the disc slips and
    the rotor accelerates at (Q - N T_b) / J_total.  (The regularised friction this replaced
    let the rotor creep at a steady speed under any torque.)"""
    T_b = 28116.2
    Q = fraction * 97.0 * T_b
    data = _braked(Q, T_b, 0.0, 60.0)
    t, wr, psi, qs = data[:, 0], data[:, 1], data[:, 3], data[:, 4]
    J = NREL["rotor_inertia_kg_m2"] + NREL["gen_inertia_kg_m2"] * 97.0 ** 2
    if fraction < 1.0:
        # the generator stands still; the rotor winds the shaft up to Q / k and swings about
        # that angle (held-generator mode, 1.7 % damping) without drifting
        assert np.all(data[:, 2] == 0.0)
        a, b = (t > 20.0) & (t < 40.0), t >= 40.0
        assert psi[a].mean() == pytest.approx(Q / NREL["shaft_stiffness_n_m_rad"], rel=0.05)
        assert abs(psi[b].mean() - psi[a].mean()) < 0.02 * Q / NREL["shaft_stiffness_n_m_rad"]
        assert qs[t > 20.0].mean() == pytest.approx(Q, rel=0.02)
    else:
        m = t > 10.0
        assert np.polyfit(t[m], wr[m], 1)[0] == pytest.approx((Q - 97.0 * T_b) / J, rel=5e-3)


# ---------------------------------------------------------------- generator
def test_generator_lag_first_order_step():
    tau = 0.05
    p = TorqueLagParams(time_constant_s=tau, max_torque_n_m=5e4, efficiency=0.944, initial_torque_n_m=0.0)
    src = source("src", [Signal("gen_torque_demand_n_m", "N*m"), Signal("gen_speed_rad_s", "rad/s"),
                         Signal("gen_contactor", "-")], [40000.0, 120.0, 1.0])
    data = run([src, GeneratorTorqueLag("g", p)], 0.01, 30,
               [Channel("Q", "N*m", "gen_torque_n_m"), Channel("P", "W", "elec_power_w")])
    t, q = data[:, 0], data[:, 1]
    assert q == pytest.approx(40000.0 * (1 - np.exp(-t / tau)), rel=1e-12, abs=1e-9)
    assert data[:, 2] == pytest.approx(0.944 * q * 120.0)


def test_generator_torque_limit_and_open_contactor():
    p = TorqueLagParams(time_constant_s=0.02, max_torque_n_m=5e4, efficiency=0.944, initial_torque_n_m=1e4)
    for demand, contactor, final in [(9e4, 1.0, 5e4), (3e4, 0.0, 0.0)]:
        src = source("src", [Signal("gen_torque_demand_n_m", "N*m"), Signal("gen_speed_rad_s", "rad/s"),
                             Signal("gen_contactor", "-")], [demand, 100.0, contactor])
        data = run([src, GeneratorTorqueLag("g", p)], 0.01, 200, [Channel("Q", "N*m", "gen_torque_n_m")])
        assert data[-1, 1] == pytest.approx(final, abs=1e-6)


# ---------------------------------------------------------------- pitch servo
def _servo(**kw):
    base = dict(natural_frequency_rad_s=30.0, damping_ratio=0.5, delay_s=0.0, max_rate_rad_s=1.0,
                min_angle_rad=-0.1, max_angle_rad=1.5, step_s=0.01)
    base.update(kw)
    return PitchServo("pitch", PitchServoParams(**base))


def _pitch_run(servo, demand, n, dt=0.01):
    src = source("src", [Signal("pitch_demand_rad", "rad", 3)], [demand] * 3)
    return run([src, servo], dt, n, [Channel("th", "rad", "blade_pitch_rad", 0),
                                     Channel("om", "rad/s", "blade_pitch_rate_rad_s", 0)])


def test_pitch_servo_second_order_step_matches_eq_3_75():
    w, z, a = 30.0, 0.5, 0.02   # small step: peak rate 0.46 rad/s stays below the limit
    data = _pitch_run(_servo(natural_frequency_rad_s=w, damping_ratio=z), a, 100)
    t = data[:, 0]
    wd = w * np.sqrt(1 - z * z)
    exact = a * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z / np.sqrt(1 - z * z) * np.sin(wd * t)))
    # exact zero-order-hold discretisation: matches the continuous solution at the samples
    assert data[:, 1] == pytest.approx(exact, abs=1e-12)
    overshoot = data[:, 1].max() / a - 1
    assert overshoot == pytest.approx(np.exp(-np.pi * z / np.sqrt(1 - z * z)), rel=1e-3)


def test_pitch_servo_rate_limit_position_limit_and_delay():
    data = _pitch_run(_servo(max_rate_rad_s=np.radians(8.0)), 1.0, 300)
    rate = np.diff(data[:, 1]) / 0.01
    assert rate.max() == pytest.approx(np.radians(8.0), rel=1e-12)
    assert data[:, 1] == pytest.approx(data[:, 0] * np.radians(8.0), rel=1e-9, abs=1e-15)
    data = _pitch_run(_servo(max_angle_rad=0.05), 0.2, 200)
    assert data[:, 1].max() == pytest.approx(0.05) and data[-1, 2] == 0.0
    d0 = _pitch_run(_servo(), 0.1, 60)
    d5 = _pitch_run(_servo(delay_s=0.05), 0.1, 60)
    assert d5[5:, 1] == pytest.approx(d0[:-5, 1], abs=1e-15)
    assert np.all(d5[:6, 1] == 0.0)
