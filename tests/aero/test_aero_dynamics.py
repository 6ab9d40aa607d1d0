"""Dynamic inflow and yawed flow of the BEM block, run in small diagrams
(constant sources, an azimuth ramp, a pitch step) through the scheduler."""
from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from wtsim.dynamics.aero import bem as K
from wtsim.dynamics.aero import bem_layout as L
from wtsim.dynamics.aero.bem_block import BEMAero
from wtsim.io.channels import Channel
from wtsim.sim.block import Block, Params, Signal
from wtsim.sim.runner import Recorder, Simulation
from wtsim.sim.scheduler import Diagram

RPM = np.pi / 30.0
R_TIP = 63.0


class ConstP(Params):
    values: tuple[float, ...]


@njit(cache=True)
def _const_out(t, x, u, y, p):
    for i in range(y.shape[0]):
        y[i] = p[i]


@njit(cache=True)
def _ramp_out(t, x, u, y, p):
    # azimuth of a rotor turning at p[0] rad/s
    y[0] = (p[0] * t) % (2.0 * np.pi)


@njit(cache=True)
def _step_out(t, x, u, y, p):
    # p = t_step, before, after: the same value on all outputs
    v = p[2] if t >= p[0] - 1e-9 else p[1]
    for i in range(y.shape[0]):
        y[i] = v


def _block(name, signals, values, kernel):
    cls = type(f"Src_{name}", (Block,), {"outputs": tuple(signals), "Params": ConstP,
                                         "output_kernel": kernel,
                                         "pack_params": lambda self: np.array(self.params.values, float)})
    return cls(name, ConstP(values=tuple(float(v) for v in values)))


def source(name, signals, values):
    """Constant signals (test input)."""
    return _block(name, signals, values, _const_out)


def plant(aero, wind, omega, yaw, pitch_before, pitch_after=None, t_step=1e9):
    pa = pitch_before if pitch_after is None else pitch_after
    return [
        source("wind", [Signal("hub_wind_speed_m_s", "m/s")], [wind]),
        source("speed", [Signal("rotor_speed_rad_s", "rad/s"), Signal("yaw_error_rad", "rad")], [omega, yaw]),
        _block("azimuth", [Signal("rotor_azimuth_rad", "rad")], [omega], _ramp_out),
        _block("pitch", [Signal("blade_pitch_rad", "rad", 3)], [t_step, pitch_before, pa], _step_out),
        aero,
    ]


def run(blocks, dt, n, channels):
    d = Diagram(blocks, dt)
    rec = Recorder(d, channels, capacity=n + 1)
    Simulation(d, rec).advance(n)
    return rec.data()


# ------------------------------------------------------------ dynamic inflow
@pytest.mark.parametrize("ua", [False, True], ids=["quasi-steady-airfoil", "unsteady-airfoil"])
def test_pitch_step_thrust_undershoot_and_recovery(nrel5mw, ua):
    """+2 deg collective pitch at 11.4 m/s, 12.1 rpm: the thrust drops at once below
    its new equilibrium (the induction is still that of the heavier loading) and
    recovers to the new equilibrium-BEM value with a time constant of the order of
    R/U; after 5 R/U it is within 1 %.  With the unsteady airfoil model the drop itself
    takes the airfoils' circulatory time (up to c/(2W b1), under 1 s at the root), then
    the same dynamic-inflow recovery follows."""
    U, om = 11.4, 12.1 * RPM
    t_step, dt = 1.0, 0.01
    aero = BEMAero.from_turbine(nrel5mw, initial_wind=U, initial_rotor_speed=om, initial_pitch=0.0,
                                unsteady_airfoil=ua)
    R_U = R_TIP / U
    n = int(round((t_step + 6 * R_U) / dt))
    data = run(plant(aero, U, om, 0.0, 0.0, np.radians(2.0), t_step), dt, n,
               [Channel("T", "N", "aero_thrust_n"), Channel("P", "W", "aero_power_w"),
                Channel("Az", "rad", "rotor_azimuth_rad")])
    t, T, P, az = data[:, 0], data[:, 1], data[:, 2], data[:, 3]
    k0 = int(round(t_step / dt))
    # the run starts in equilibrium: nothing moves before the step
    assert np.ptp(T[:k0]) / T[0] < 2e-4
    # equilibrium-BEM thrust at the new pitch, at the azimuths of the record
    new = BEMAero.from_turbine(nrel5mw, initial_wind=U, initial_rotor_speed=om, initial_pitch=np.radians(2.0),
                               unsteady_airfoil=ua)
    p_new = new.pack_params()
    x_new = new.initial_state()

    def t_eq(i):
        return new.evaluate(new.input_vector(U, om, np.radians(2.0), 0.0, az[i]), x_new, p_new)["aero_thrust_n"]

    T0 = T[k0 - 1]
    T_eq = t_eq(k0)
    drop = T0 - T_eq
    # 748 -> 647 kN (unsteady airfoil: 720 -> 625 kN, the steady lift of the DU sections
    # being capped at C_nalpha (alpha - alpha0), see bem.py)
    assert drop / T0 == pytest.approx(0.134, abs=0.01)
    k1 = k0
    if ua:
        # the airfoils' lag: only part of the drop in the first step, all of it well within R/U
        # (the slow Kelvin-chain term, b1 = 0.14, takes c/(2 W b1) ~ 0.8 s at the root)
        assert T0 - T[k0] < 0.9 * (T0 - T[k0:].min())
        k1 = k0 + int(np.argmin(T[k0:k0 + int(round(R_U / dt))]))
        assert 0.0 < t[k1] - t_step < 0.2 * R_U
    # below the new equilibrium: the undershoot is more than a third of the drop
    assert T[k1] < T_eq - 0.35 * drop
    assert T[k1:].min() == pytest.approx(T[k1], rel=1e-3)
    # recovery: monotone (apart from the 3P ripple of the tilted rotor) and of order R/U
    rev3 = int(round(2 * np.pi / 3 / om / dt))
    smooth = np.convolve(T[k1:], np.ones(rev3) / rev3, mode="valid")
    assert np.all(np.diff(smooth) > -1e-6 * T0)
    gap0 = T_eq - T[k1]
    i63 = k1 + int(np.argmax(T_eq - T[k1:] <= np.exp(-1.0) * gap0))
    tau = t[i63] - t[k1]
    assert 0.2 * R_U < tau < 2.0 * R_U
    i5 = k0 + int(round(5 * R_U / dt))
    assert abs(T[i5] - t_eq(i5)) / t_eq(i5) < 0.01
    assert abs(T[-1] - t_eq(len(T) - 1)) / t_eq(len(T) - 1) < 2e-3
    assert np.all(np.isfinite(P))


def test_time_step_convergence_of_the_induction_ode(nrel5mw):
    """The exponential Euler step: halving and quartering dt changes the response
    to a pitch step by far less than the response itself."""
    U, om = 11.4, 12.1 * RPM
    blk = BEMAero.from_turbine(nrel5mw, initial_wind=U, initial_rotor_speed=om)
    p = blk.pack_params()
    res = {}
    for dt in (0.04, 0.01, 0.0025):
        x = blk.initial_state()
        u = blk.input_vector(U, om, np.radians(2.0), 0.0, 0.0)
        y = np.zeros(blk.n_outputs())
        out = []
        for k in range(int(round(8.0 / dt))):
            t = k * dt
            u[2] = (om * t) % (2 * np.pi)
            K.bem_output(t, x, u, y, p)
            if abs(t - round(t)) < 1e-9:
                out.append(y[L.Y_THRUST])
            K.bem_update(t, dt, x, u, p, y)
        res[dt] = np.array(out)
    span = res[0.0025].max() - res[0.0025].min()
    assert span > 3e4
    assert np.max(np.abs(res[0.01] - res[0.0025])) < 0.01 * span
    assert np.max(np.abs(res[0.04] - res[0.0025])) < 0.04 * span


# ---------------------------------------------------------------- yawed flow
def _yaw_run(nrel5mw, yaw_deg, U=8.0, rpm=8.97705, t_end=50.0, t_avg=20.0):
    om = rpm * RPM
    aero = BEMAero.from_turbine(nrel5mw, initial_wind=U, initial_rotor_speed=om, initial_pitch=0.0,
                                initial_yaw_error=np.radians(yaw_deg), unsteady_airfoil=False)
    dt = 0.01
    n = int(round(t_end / dt))
    N = aero.params.n_elements
    k70 = int(np.argmin(np.abs(aero.params.element_s_m / R_TIP - 0.7)))
    data = run(plant(aero, U, om, np.radians(yaw_deg), 0.0), dt, n,
               [Channel("P", "W", "aero_power_w"), Channel("Az", "rad", "rotor_azimuth_rad"),
                Channel("Fn70", "N/m", "elem_normal_force_n_m", k70),
                Channel("Fn70b2", "N/m", "elem_normal_force_n_m", N + k70),
                Channel("Myc1", "N*m", "blade_root_moop_n_m", 0),
                Channel("Mxc1", "N*m", "blade_root_moip_n_m", 0)])
    rev = 2 * np.pi / om
    nrev = int((t_end - t_avg) / rev)
    sel = (data[:, 0] >= t_end - nrev * rev - 1e-9) & (data[:, 0] < t_end - 1e-9)
    d = data[sel]
    az = d[:, 2]

    def first_harmonic(v):
        return 2 * np.mean(v * np.exp(-1j * az))

    return dict(P=d[:, 1].mean(), fn=first_harmonic(d[:, 3]), fn_b2=first_harmonic(d[:, 4]),
                myc=first_harmonic(d[:, 5]), mxc=first_harmonic(d[:, 6]), fn_mean=d[:, 3].mean())


@pytest.fixture(scope="module")
def yawed(nrel5mw):
    return {y: _yaw_run(nrel5mw, y) for y in (0.0, 30.0, -30.0)}


def test_yawed_flow_one_p_loads_and_phase(yawed):
    r0, rp, rm = yawed[0.0], yawed[30.0], yawed[-30.0]
    for key in ("fn", "myc"):
        # the 1P variation appears (without yaw only the 5 deg tilt drives it) ...
        assert abs(rp[key]) > 4 * abs(r0[key])
        assert abs(rm[key]) > 4 * abs(r0[key])
        # ... and its phase reverses with the sign of the yaw error
        dphase = np.degrees(np.angle(rp[key] / rm[key]))
        assert abs(dphase) > 150.0
        # the yaw-driven part dominates the tilt-driven one
        assert abs(rp[key] - rm[key]) > 4 * abs(rp[key] + rm[key]) / 2
    assert abs(rp["mxc"]) > 2 * abs(r0["mxc"])
    # blade 2 (at azimuth + 120 deg) sees the same 1P: its phasor on blade 1's azimuth is turned by +120 deg
    assert abs(rp["fn_b2"]) == pytest.approx(abs(rp["fn"]), rel=0.02)
    lag = np.degrees(np.angle(rp["fn_b2"] / rp["fn"]))
    assert (lag - 120.0 + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=3.0)


def test_yawed_flow_mean_power(yawed):
    """Mean power at 8 m/s (fixed rotor speed 8.98 rpm, OpenFAST's 8 m/s operating
    point, ../shared/reference/openfast_nrel5mw_rosco_steady.csv row 8) drops at
    30 deg yaw error by between cos^3 and cos^1.5 of the yaw angle."""
    c = np.cos(np.radians(30.0))
    for y in (30.0, -30.0):
        ratio = yawed[y]["P"] / yawed[0.0]["P"]
        assert c ** 3 <= ratio <= c ** 1.5
        assert ratio == pytest.approx(0.654, abs=0.003)
    assert yawed[30.0]["P"] == pytest.approx(yawed[-30.0]["P"], rel=1e-3)
    assert yawed[30.0]["fn_mean"] < yawed[0.0]["fn_mean"]


def test_glauert_transport_weakens_the_yaw_loss(nrel5mw):
    """Report eq. 4.29 as printed (in-plane wind in the transport speed) lets the
    induction fall with yaw so that the power drops by only about cos^1.3: why the
    default follows AeroDyn's axial transport (see bem.py)."""
    U, om = 8.0, 8.97705 * RPM
    ratios = []
    for mom in ("axial", "glauert"):
        p0 = p30 = None
        for yaw in (0.0, 30.0):
            blk = BEMAero.from_turbine(nrel5mw, initial_wind=U, initial_rotor_speed=om,
                                       initial_yaw_error=np.radians(yaw), skewed_momentum=mom)
            pk = blk.pack_params()
            P = np.mean([blk.evaluate(blk.input_vector(U, om, 0.0, np.radians(yaw), a), None, pk)["aero_power_w"]
                         for a in np.linspace(0, 2 * np.pi / 3, 4)[:-1]])
            if yaw == 0.0:
                p0 = P
            else:
                p30 = P
        ratios.append(p30 / p0)
    c = np.cos(np.radians(30.0))
    assert np.log(ratios[0]) / np.log(c) == pytest.approx(2.95, abs=0.1)
    assert np.log(ratios[1]) / np.log(c) == pytest.approx(1.32, abs=0.1)
