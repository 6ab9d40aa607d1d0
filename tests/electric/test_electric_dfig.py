"""DFIG with converters, DC link, transformer and cable (report 4.5): numerics,
steady state, the acceptance cases of the electric issue (torque step of report
Fig. 4.57, power balance through synchronous speed of Fig. 4.37, the 33 % dip of
Fig. 4.59 and a 70 % dip), reduced vs full model, grid events, diagram wiring."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from numba import njit

from wtsim.dynamics.electric import dfig_network as DN
from wtsim.dynamics.electric.dfig import DFIGenerator, dfig_output, dfig_update
from wtsim.dynamics.electric.dfig_bench import bench_electrical
from wtsim.dynamics.electric.dfig_control import F_CROWBAR, F_NOSYNC
from wtsim.dynamics.electric.dfig_params import ElectricalSpec, derive_dfig_params
from wtsim.external.grid import Grid, grid_output, grid_params_from_spec
from wtsim.io.channels import Channel
from wtsim.numerics.linalg import expm
from wtsim.sim.block import Block, Params, Signal
from wtsim.sim.runner import Recorder, Simulation
from wtsim.sim.scheduler import Diagram

GEARBOX = 97.0
T_STEP = 1.0e6 / GEARBOX                  # 1 MN m on the LSS, as HSS torque
RPM = np.pi / 30.0
W_SUB = 900 * RPM                         # slip +0.1 (synchronous speed 1000 rpm)
W_SUPER = 1100 * RPM                      # slip -0.1
P_RATED = 5.0e6
COL = {}
_pos = 0
for _s in DFIGenerator.outputs:
    COL[_s.name] = _pos
    _pos += _s.size


#: the NREL 5-MW's rated data (the fields without defaults)
RATED = dict(rated_power_w=5.0e6, transformer_rating_va=5.5e6)


def block(torque=0.0, speed=W_SUB, reduced=False, **spec):
    es = ElectricalSpec(reduced=reduced, **(RATED | spec))
    pr = derive_dfig_params(es, max_torque_n_m=47402.91, initial_torque_n_m=torque,
                            initial_gen_speed_rad_s=speed)
    return DFIGenerator("dfig", pr)


def simulate(blk, inputs, tend, dt=0.01):
    """Call the kernels directly; inputs(t) -> u; rows: t, outputs (output at t, then
    the update t -> t + dt, as the scheduler does)."""
    p = blk.pack_params()
    x = blk.initial_state()
    y = np.zeros(blk.n_outputs())
    rows = []
    for k in range(int(round(tend / dt)) + 1):
        t = k * dt
        u = np.asarray(inputs(t), dtype=float)
        dfig_output(t, x, u, y, p)
        rows.append(np.r_[t, y])
        dfig_update(t, dt, x, u, p)
    return np.array(rows)


def col(data, name, k=0):
    return data[:, 1 + COL[name] + k]


def const(torque, speed, v=1.0, f=50.0, ph=0.0, contactor=1.0):
    return lambda t: (torque, speed, contactor, v, f, ph)


# ------------------------------------------------------------------ numerics
def test_matrix_exponential_and_exact_discretisation_match_scipy():
    rng = np.random.default_rng(3)
    for scale in (0.1, 3.0, 40.0):
        M = scale * (rng.normal(size=(9, 9)) / 3 - 0.5 * np.eye(9))
        E = scipy.linalg.expm(M)
        assert expm(M) == pytest.approx(E, rel=1e-10, abs=1e-11 * np.abs(E).max())
    b = block(torque=30e3, speed=W_SUPER)
    p = b.pack_params()
    A, B = np.empty((14, 14)), np.empty((14, 6))
    DN.network_matrices(p, 2 * np.pi * 50, 2 * np.pi * 50 - 3 * W_SUPER, A, B)
    h = 2e-4
    sx, su = DN.state_scales(p)
    Phi, Gam = DN.discretize(A, B, h, sx, su)
    M = np.zeros((20, 20))
    M[:14, :14], M[:14, 14:] = A * h, B * h
    E = scipy.linalg.expm(M)
    assert Phi == pytest.approx(E[:14, :14], rel=1e-9, abs=1e-11)
    assert Gam == pytest.approx(E[:14, 14:], rel=1e-8, abs=1e-12 * np.abs(E[:14, 14:]).max())
    # every network mode is damped (the exact discretisation needs a regular A)
    assert np.max(np.linalg.eigvals(A).real) < 0


@pytest.mark.parametrize("reduced", [False, True])
def test_initial_state_is_a_steady_state(reduced):
    rated_speed = 122.9096
    torque = 43093.55                         # NREL 5-MW rated generator torque
    data = simulate(block(torque, rated_speed, reduced), const(torque, rated_speed), 1.0)
    for name in ("gen_torque_n_m", "elec_power_w", "stator_reactive_power_var", "dc_link_voltage_v",
                 "rotor_current_q_a", "gsc_current_d_a"):
        v = col(data, name)
        assert np.ptp(v) <= 1e-7 * max(abs(v).max(), 1e3), name
    assert col(data, "gen_torque_n_m")[-1] == pytest.approx(torque, rel=1e-9)
    assert col(data, "converter_limit_flag").max() == 0
    assert col(data, "gen_slip")[0] == pytest.approx(1 - 3 * rated_speed / (2 * np.pi * 50), rel=1e-12)


# ------------------------------------------------------------------ acceptance: torque step
class StepP(Params):
    t_step: float
    before: tuple[float, ...]
    after: tuple[float, ...]


@njit(cache=True)
def _step_out(t, x, u, y, p):
    n = y.shape[0]
    for i in range(n):
        y[i] = p[1 + i] if t < p[0] - 1e-9 else p[1 + n + i]


def step_source(name, signals, t_step, before, after):
    cls = type(f"Step_{name}", (Block,), {
        "outputs": tuple(signals), "Params": StepP, "output_kernel": _step_out,
        "pack_params": lambda self: np.array([self.params.t_step, *self.params.before, *self.params.after])})
    return cls(name, StepP(t_step=t_step, before=tuple(before), after=tuple(after)))


def test_torque_step_fig_4_57_in_a_diagram():
    """0 -> 1 MN m (LSS) at constant sub-synchronous speed, with the grid block: the
    torque reaches the set-point within 2 s without more than 5 % overshoot, the stator
    reactive power returns to its set-point within 2 s, the DC link stays within 5 %."""
    src = step_source("demand", [Signal("gen_torque_demand_n_m", "N*m"), Signal("gen_speed_rad_s", "rad/s"),
                                 Signal("gen_contactor", "-")], 1.0, [0.0, W_SUB, 1.0], [T_STEP, W_SUB, 1.0])
    blk = block(0.0, W_SUB)
    d = Diagram([src, Grid("grid", grid_params_from_spec("")), blk], 0.01)
    names = ["gen_torque_n_m", "stator_reactive_power_var", "dc_link_voltage_v", "rotor_power_w",
             "stator_power_w", "rotor_current_d_a", "rotor_current_q_a", "converter_limit_flag"]
    rec = Recorder(d, [Channel(n, "-", n) for n in names], capacity=1000)
    Simulation(d, rec).advance(500)
    data = rec.data()
    t = data[:, 0]
    T, Q, vdc, Pr = data[:, 1], data[:, 2], data[:, 3], data[:, 4]
    after = t >= 1.0 + 2.0
    assert np.all(np.abs(T[after] - T_STEP) < 0.01 * T_STEP)
    assert T.max() <= 1.05 * T_STEP
    assert np.all(np.abs(Q[after]) < 0.005 * P_RATED)
    assert np.all(np.abs(vdc / 1150.0 - 1.0) < 0.05)
    assert data[:, 8].max() == 0                                 # no limit hit
    # sub-synchronous generation: the rotor circuit draws power (report: P_r < 0)
    assert Pr[-1] < 0 and Pr[-1] == pytest.approx(-0.1 * T_STEP * 2 * np.pi * 50 / 3, rel=0.1)
    # the rotor current at zero torque is the magnetising current (report Fig. 4.58)
    assert data[50, 7] == pytest.approx(0.0, abs=1.0) and abs(data[50, 6]) > 100.0


def test_torque_step_response_time_and_overshoot_both_models():
    for reduced in (False, True):
        data = simulate(block(0.0, W_SUB, reduced), lambda t: (T_STEP if t >= 0.1 else 0.0, W_SUB, 1, 1, 50, 0),
                        2.1)
        T = col(data, "gen_torque_n_m")
        t = data[:, 0]
        # first order with the torque-loop time constant (50 ms): 95 % within 0.25 s
        t95 = t[np.argmax(T >= 0.95 * T_STEP)] - 0.1
        assert 0.1 < t95 < 0.25
        assert T.max() <= 1.02 * T_STEP


# ------------------------------------------------------------------ acceptance: power balance
@pytest.mark.parametrize("speed,sign", [(W_SUB, -1.0), (W_SUPER, 1.0)])
@pytest.mark.parametrize("reduced", [False, True])
def test_power_balance_sub_and_super_synchronous(speed, sign, reduced):
    """From one steady state to another: grid power = mechanical power - losses within
    1 %, rotor power negative below and positive above synchronous speed."""
    T1 = 30e3
    data = simulate(block(20e3, speed, reduced), const(T1, speed), 3.0)
    T = col(data, "gen_torque_n_m")[-1]
    assert T == pytest.approx(T1, rel=1e-3)
    p_mech = T * speed
    losses = col(data, "electrical_loss_w")[-1]
    p_grid = col(data, "elec_power_w")[-1]
    assert p_grid == pytest.approx(p_mech - losses, rel=0.01)
    assert 0.005 * p_mech < losses < 0.05 * p_mech                     # copper losses of a few %
    per_phase = sum(col(data, n, k)[-1] for n in ("stator_copper_loss_w", "rotor_copper_loss_w",
                                                   "gsc_filter_loss_w", "transformer_loss_w",
                                                   "cable_loss_w") for k in range(3))
    assert per_phase == pytest.approx(losses, rel=1e-12)
    pr = col(data, "rotor_power_w")[-1]
    ps = col(data, "stator_power_w")[-1]
    assert np.sign(pr) == sign
    # air-gap power T omega_s / p splits into stator and rotor power exactly (steady state)
    p_ag = T * 2 * np.pi * 50 / 3
    s = col(data, "gen_slip")[-1]
    assert ps == pytest.approx(p_ag - 3 * col(data, "stator_copper_loss_w")[-1], rel=1e-6)
    assert pr == pytest.approx(-s * p_ag - 3 * col(data, "rotor_copper_loss_w")[-1], rel=1e-5)
    assert col(data, "gsc_power_w")[-1] == pytest.approx(pr, rel=1e-6)     # DC link balanced


def test_rotor_power_changes_sign_through_synchronous_speed():
    """Fig. 4.37, generator operation: steady states from 700 to 1300 rpm."""
    torque = 25e3
    for rpm in (700, 800, 950, 990, 1010, 1050, 1200, 1300):
        b = block(torque, rpm * RPM)
        x = b.initial_state()
        y = np.zeros(b.n_outputs())
        dfig_output(0.0, x, np.zeros(6), y, b.pack_params())
        s = 1 - rpm / 1000
        assert np.sign(y[COL["rotor_power_w"]]) == -np.sign(s)
        assert y[COL["gen_torque_n_m"]] == pytest.approx(torque, rel=1e-9)


# ------------------------------------------------------------------ acceptance: dips
def dip_run(depth, reduced=False, torque=T_STEP, speed=W_SUB, t0=0.5, dur=0.2, tend=2.5, dt=1e-3):
    blk = block(torque, speed, reduced)
    g = Grid("grid", grid_params_from_spec(f"dip:{depth},{dur}@{t0}"))
    gp = g.pack_params()
    gy = np.zeros(3)

    def inputs(t):
        grid_at(t, gp, gy)
        return (torque, speed, 1.0, gy[0], gy[1], gy[2])
    return simulate(blk, inputs, tend, dt)


def grid_at(t, gp, gy):
    grid_output(t, np.zeros(0), np.zeros(0), gy, gp)


def window_ptp(t, v, a, b):
    m = (t >= a) & (t < b)
    return np.ptp(v[m])


def test_33_percent_dip_oscillates_and_is_damped_within_1_s():
    """Fig. 4.59: 33 % dip of 0.2 s.  Torque and stator power oscillate during the dip
    (the stator's natural flux, seen at the grid frequency in the synchronous frame)
    and are damped within 1 s after the recovery; no crowbar."""
    data = dip_run(0.33)
    t = data[:, 0]
    T = col(data, "gen_torque_n_m")
    Ps = col(data, "stator_power_w")
    assert np.all(np.isfinite(data))
    assert window_ptp(t, T, 0.5, 0.7) > 1.0 * T_STEP                   # violent oscillation
    assert window_ptp(t, Ps, 0.5, 0.7) > 1.0 * T_STEP * W_SUB
    # oscillation at the grid frequency (upward zero crossings of T - T0 in the dip)
    m = (t >= 0.52) & (t < 0.68)
    z = np.diff(np.sign(T[m] - T_STEP)) > 0
    f_osc = (z.sum() - 1) / (t[m][np.nonzero(z)[0][-1]] - t[m][np.nonzero(z)[0][0]])
    assert f_osc == pytest.approx(50.0, rel=0.1)
    # damped: from 1 s after recovery the oscillation is below 1 % and torque is back
    assert window_ptp(t, T, 1.7, 2.5) < 0.01 * T_STEP
    assert window_ptp(t, Ps, 1.7, 2.5) < 0.01 * T_STEP * W_SUB
    assert T[-1] == pytest.approx(T_STEP, rel=1e-3)
    assert col(data, "stator_reactive_power_var")[-1] == pytest.approx(0.0, abs=1e-3 * P_RATED)
    assert np.all(np.abs(col(data, "dc_link_voltage_v") / 1150 - 1) < 0.1)
    assert not (col(data, "converter_limit_flag").astype(int) & F_CROWBAR).any()


@pytest.mark.parametrize("reduced", [False, True])
def test_70_percent_dip_flags_the_converter_limit_without_nan(reduced):
    data = dip_run(0.7, reduced=reduced, torque=30e3)
    t = data[:, 0]
    assert np.all(np.isfinite(data))
    flags = col(data, "converter_limit_flag").astype(int)
    assert flags.max() > 0
    if not reduced:
        assert (flags & F_CROWBAR).any()
        assert col(data, "protection_loss_w").max() > 0
    # back to the set-point after the recovery
    T = col(data, "gen_torque_n_m")
    assert np.all(np.abs(T[t >= 1.7] - 30e3) < 0.01 * 30e3)
    assert flags[t >= 1.7].max() == 0


# ------------------------------------------------------------------ reduced vs full
@pytest.mark.parametrize("speed", [W_SUB, W_SUPER])
def test_reduced_and_full_agree_in_steady_state(speed):
    runs = [simulate(block(10e3, speed, red), const(35e3, speed), 3.0) for red in (False, True)]
    for name in ("gen_torque_n_m", "elec_power_w", "stator_power_w", "rotor_power_w", "gsc_power_w",
                 "rotor_current_q_a", "electrical_loss_w"):
        full, red = col(runs[0], name)[-1], col(runs[1], name)[-1]
        assert red == pytest.approx(full, rel=0.01), name
    for name in ("gen_reactive_power_var", "stator_reactive_power_var"):
        assert col(runs[1], name)[-1] == pytest.approx(col(runs[0], name)[-1], abs=0.01 * P_RATED)
    assert col(runs[1], "dc_link_voltage_v")[-1] == pytest.approx(col(runs[0], "dc_link_voltage_v")[-1],
                                                                  rel=1e-4)


# ------------------------------------------------------------------ grid events, contactor
def test_frequency_step_and_phase_jump_ride_through():
    g = Grid("grid", grid_params_from_spec("phase:10@0.3;freq:49.5@1.0"))
    gp = g.pack_params()
    gy = np.zeros(3)

    def inputs(t):
        grid_at(t, gp, gy)
        return (T_STEP, W_SUB, 1.0, gy[0], gy[1], gy[2])
    data = simulate(block(T_STEP, W_SUB), inputs, 3.0, 1e-3)
    t = data[:, 0]
    T = col(data, "gen_torque_n_m")
    assert np.all(np.isfinite(data))
    assert window_ptp(t, T, 0.3, 0.4) > 0.05 * T_STEP                  # the jump is felt
    assert np.all(np.abs(T[(t > 0.8) & (t < 1.0)] - T_STEP) < 0.01 * T_STEP)
    assert np.all(np.abs(T[t > 2.0] - T_STEP) < 0.01 * T_STEP)
    # at 49.5 Hz the slip is taken against the new synchronous speed
    assert col(data, "gen_slip")[-1] == pytest.approx(1 - 3 * W_SUB / (2 * np.pi * 49.5), rel=1e-9)


def test_contactor_open_disconnects_and_closing_resynchronises():
    demand = lambda t: (T_STEP, W_SUB, 0.0 if 0.5 <= t < 1.0 else 1.0, 1, 50, 0)   # noqa: E731
    data = simulate(block(T_STEP, W_SUB), demand, 2.0)
    t = data[:, 0]
    T, P, conn = col(data, "gen_torque_n_m"), col(data, "elec_power_w"), col(data, "gen_connected")
    off = (t > 0.55) & (t < 1.0)
    assert np.all(T[off] == 0.0) and np.all(P[off] == 0.0) and np.all(conn[off] == 0.0)
    assert np.all(col(data, "dc_link_voltage_v")[off] == pytest.approx(1150.0))
    # closing: synchronised at zero torque, then the torque loop takes the demand again
    assert np.all(conn[t > 1.05] == 1.0)
    assert np.all(np.abs(T[t > 1.5] - T_STEP) < 1e-3 * T_STEP)
    assert col(data, "converter_limit_flag").max() == 0


def test_parked_start_synchronises_when_the_slip_is_in_range():
    """From standstill with the contactor closed: no synchronisation (flag 64) until the
    speed is within the converter's slip range, then connected, no NaN."""
    b = DFIGenerator("dfig", derive_dfig_params(ElectricalSpec(**RATED), max_torque_n_m=47402.91,
                                                initial_gen_speed_rad_s=0.0, initial_connected=False))
    ramp = lambda t: (0.0, 100.0 * t / 4.0, 1.0, 1, 50, 0)                          # noqa: E731
    data = simulate(b, ramp, 4.0)
    t, conn = data[:, 0], col(data, "gen_connected")
    flags = col(data, "converter_limit_flag").astype(int)
    assert np.all(np.isfinite(data))
    k = np.argmax(conn > 0.5)
    w_sync = 100.0 * t[k - 1] / 4.0                   # speed at the synchronising step
    assert 0.55 < w_sync / (2 * np.pi * 50 / 3) < 0.65   # |slip| just below 0.4
    assert np.all(flags[1:k] == F_NOSYNC) and np.all(flags[k + 1:] == 0)
    assert np.all(col(data, "gen_torque_n_m")[:k] == 0.0)
    assert abs(col(data, "gen_torque_n_m")[-1]) < 1.0


def test_parameter_validation_rejects_inconsistent_control_design():
    es = ElectricalSpec(**RATED)
    pr = derive_dfig_params(es, max_torque_n_m=47402.91, initial_gen_speed_rad_s=W_SUB)
    with pytest.raises(ValueError, match="outer loops"):
        type(pr).model_validate({**pr.model_dump(), "torque_loop_time_constant_s": 0.005})
    with pytest.raises(ValueError, match="control"):
        type(pr).model_validate({**pr.model_dump(), "rsc_current_time_constant_s": 0.0005})
    with pytest.raises(ValueError, match="extra"):
        type(pr).model_validate({**pr.model_dump(), "bogus": 1.0})
    with pytest.raises(ValueError, match="voltage limits"):
        block(20e3, 500 * RPM).initial_state()                   # slip 0.5: beyond the converter
    with pytest.raises(ValueError, match="exceeds max_torque"):
        block(80e3, 1100 * RPM)
    with pytest.raises(ValueError, match="current limits"):
        block(40e3, 1100 * RPM, rsc_current_limit_pu=0.6, crowbar_release_current_pu=0.5).initial_state()


def test_bench_electrical_reports_both_models():
    r = bench_electrical(ElectricalSpec(**RATED), rated_gen_speed_rad_s=122.9096, gen_efficiency=0.944,
                         max_torque_n_m=47402.91, seconds=0.2)       # the NREL 5-MW's rated point
    for name in ("full", "reduced"):
        m = r["models"][name]
        assert m["wall_s_per_simulated_s"] > 0 and m["real_time_factor"] > 0
        assert m["elec_power_w"] == pytest.approx(r["models"]["full"]["elec_power_w"], rel=1e-6)
    assert r["models"]["full"]["substep_hz"] == 5000.0 and r["models"]["reduced"]["substep_hz"] == 1000.0


def test_closed_speed_loop_with_the_drivetrain():
    """DFIG on the two-mass drive train (NREL 5-MW data): the torque follows the demand
    while the speed drifts under a 2 % aerodynamic surplus; no algebraic loop (the
    DFIG has no feedthrough), slip follows the speed."""
    from wtsim.dynamics.structure.drivetrain import DrivetrainParams, TwoMassDrivetrain
    w_r = W_SUB / GEARBOX
    dtp = DrivetrainParams(rotor_inertia_kg_m2=38677040.6, gen_inertia_kg_m2=534.116, gearbox_ratio=GEARBOX,
                           shaft_stiffness_n_m_rad=8.67637e8, shaft_damping_n_m_s_rad=6.215e6,
                           initial_rotor_speed_rad_s=w_r, initial_shaft_torque_n_m=T_STEP * GEARBOX)
    # further drive-train inputs (brake, ...) are held at zero
    extra = [s for s in TwoMassDrivetrain.inputs if s.name not in ("aero_torque_n_m", "gen_torque_n_m")]
    src = step_source("aero", [Signal("aero_torque_n_m", "N*m"), Signal("gen_torque_demand_n_m", "N*m"),
                               Signal("gen_contactor", "-"), *extra], 1.0,
                      [T_STEP * GEARBOX, T_STEP, 1.0] + [0.0] * sum(s.size for s in extra),
                      [1.02 * T_STEP * GEARBOX, T_STEP, 1.0] + [0.0] * sum(s.size for s in extra))
    blk = DFIGenerator("dfig", derive_dfig_params(ElectricalSpec(**RATED), max_torque_n_m=47402.91,
                                                  initial_torque_n_m=T_STEP, initial_gen_speed_rad_s=W_SUB))
    d = Diagram([src, TwoMassDrivetrain("drivetrain", dtp), Grid("grid", grid_params_from_spec("")), blk], 0.01)
    rec = Recorder(d, [Channel(n, "-", n) for n in ("gen_torque_n_m", "gen_speed_rad_s", "gen_slip")],
                   capacity=1000)
    Simulation(d, rec).advance(600)
    data = rec.data()
    t, T, w, s = data[:, 0], data[:, 1], data[:, 2], data[:, 3]
    assert np.all(np.abs(T - T_STEP) < 1e-3 * T_STEP)
    assert np.all(np.abs(w[t < 1.0] - W_SUB) < 1e-6 * W_SUB)
    J = 38677040.6 + 534.116 * GEARBOX ** 2
    slope = np.polyfit(t[t > 3], w[t > 3], 1)[0]
    assert slope == pytest.approx(0.02 * T_STEP * GEARBOX / J * GEARBOX, rel=0.02)
    assert s[-1] == pytest.approx(1 - 3 * w[-2] / (2 * np.pi * 50), abs=1e-4)
