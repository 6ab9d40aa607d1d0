"""Built-in baseline controller: the NREL 5-MW baseline (Jonkman et al. 2009, ch. 7).

The variable-speed, variable-pitch baseline of NREL/TP-500-38060 as its
``DISCON.F90`` implements it:

* generator speed measured through a first-order low-pass filter,
  alpha = exp(-dt * f_c) (corner ``CornerFreq``);
* torque law by regions on the filtered speed w: 0 below cut-in (region 1); a
  linear ramp to the region-2 curve (1.5); K w^2 (2); a linear slip line toward
  rated through the synchronous speed w_sync = w_rated / (1 + SlPc/100) (2.5);
  constant power P_rated / w in region 3 (entered when w >= w_rated or the pitch
  command >= ``VS_Rgn3MP``); torque limited to ``VS_MaxTq`` and rate-limited to
  ``VS_MaxRat``;
* gain-scheduled PI on the speed error for collective pitch,
  GK = 1 / (1 + theta / theta_K), integrator saturated to the pitch limits,
  pitch command rate-limited to ``PC_MaxRat`` relative to the measured pitch.

It is a sampled block (rate = controller interval / base step) with no direct
feedthrough: its commands are held states, computed at each sample from that
instant's measurements and seen by the plant from the next step on, as with a
DISCON library.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from pydantic import Field

from wtsim.control.interface import CMD, FEEDBACK, MEAS, MEASUREMENTS, N_CMD
from wtsim.sim.block import Block, Params, Signal


class BaselineParams(Params):
    """The baseline's constants (DISCON.F90's names).  The turbine's own values come from its
    process file; ``wtsim init`` tunes them from the turbine's ROSCO DISCON.IN
    (:func:`wtsim.model.from_deck.baseline_section`); the NREL 5-MW's are Jonkman et al. 2009
    ch. 7 (``turbines/nrel5mw/process.yaml``).  The defaults are DISCON.F90's generic ones."""

    corner_freq_rad_s: float = Field(1.570796, gt=0, description="speed-filter corner [rad/s] (0.25 Hz)")
    pc_kp_s: float = Field(gt=0, description="pitch PI proportional gain at 0 pitch [s]")
    pc_ki: float = Field(gt=0, description="pitch PI integral gain at 0 pitch [-]")
    pc_kk_rad: float = Field(gt=0, description="pitch at which the gain halves [rad]")
    pc_ref_speed_rad_s: float = Field(gt=0, description="pitch-control speed set-point (HSS) [rad/s]")
    pc_min_pitch_rad: float = Field(0.0, ge=-0.2, le=0.5)
    pc_max_pitch_rad: float = Field(1.570796, gt=0, le=1.7)
    pc_max_rate_rad_s: float = Field(gt=0, le=1.0, description="pitch rate limit [rad/s]")
    vs_rated_gen_speed_rad_s: float = Field(gt=0, description="start of region 3 (HSS) [rad/s]")
    vs_rated_power_w: float = Field(gt=0, description="rated mechanical power [W]")
    vs_max_torque_n_m: float = Field(gt=0, description="generator torque limit [N m]")
    vs_rgn2_k: float = Field(gt=0, description="region-2 gain [N m/(rad/s)^2]")
    vs_cut_in_speed_rad_s: float = Field(gt=0, description="start of region 1.5 (HSS) [rad/s]")
    vs_rgn2_speed_rad_s: float = Field(gt=0, description="start of region 2 (HSS) [rad/s]")
    vs_slip_pc: float = Field(10.0, gt=0, le=50)
    vs_max_rate_n_m_s: float = Field(gt=0, description="torque rate limit [N m/s]")
    vs_rgn3_min_pitch_rad: float = Field(0.01745, ge=0)


@njit(cache=True)
def baseline_output(t, x, u, y, p):
    for i in range(y.shape[0]):
        y[i] = x[i]


@njit(cache=True)
def baseline_update(t, dt, x, u, p):
    # p layout: see BaselineController.pack_params
    (fc, kp, ki, kk, ref, pmin, pmax, prate, vs_rt, vs_pwr, vs_max, k2, vs_ci,
     vs_r2, vs_sy, s15, s25, vs_tr, vs_rate, r3mp) = (
        p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11],
        p[12], p[13], p[14], p[15], p[16], p[17], p[18], p[19])
    nc = int(p[20])
    # state layout: commands[nc], speed filter, integral of speed error, initialised
    i_f = nc
    i_int = nc + 1
    i_init = nc + 2
    gen_speed = u[0]
    pitch_meas = u[2:5]
    if x[i_init] < 0.5:
        x[i_f] = gen_speed
        pit0 = (pitch_meas[0] + pitch_meas[1] + pitch_meas[2]) / 3.0
        gk0 = 1.0 / (1.0 + pit0 / kk)
        x[i_int] = pit0 / (gk0 * ki)
        x[i_init] = 1.0
    alpha = np.exp(-dt * fc)
    w = (1.0 - alpha) * gen_speed + alpha * x[i_f]
    x[i_f] = w
    # ---- torque
    pit_com_prev = (x[1] + x[2] + x[3]) / 3.0
    if w >= vs_rt or pit_com_prev >= r3mp:
        # (feathered at standstill DISCON.F90 divides by zero: +Inf, clipped to the maximum)
        q = vs_pwr / w if w > 1e-6 else vs_max
    elif w <= vs_ci:
        q = 0.0
    elif w < vs_r2:
        q = s15 * (w - vs_ci)
    elif w < vs_tr:
        q = k2 * w * w
    else:
        q = s25 * (w - vs_sy)
    q = min(q, vs_max)
    dq = min(max(q - x[0], -vs_rate * dt), vs_rate * dt)
    x[0] = x[0] + dq
    # ---- pitch
    gk = 1.0 / (1.0 + pit_com_prev / kk)
    err = w - ref
    x[i_int] = x[i_int] + err * dt
    x[i_int] = min(max(x[i_int], pmin / (gk * ki)), pmax / (gk * ki))
    com = gk * kp * err + gk * ki * x[i_int]
    com = min(max(com, pmin), pmax)
    for b in range(3):
        r = min(max((com - pitch_meas[b]) / dt, -prate), prate)
        x[1 + b] = min(max(pitch_meas[b] + r * dt, pmin), pmax)
    x[4] = 0.0   # yaw rate
    x[5] = 1.0   # generator contactor
    x[6] = 0.0   # shaft brake


class BaselineController(Block):
    """NREL 5-MW baseline torque and collective-pitch controller."""

    inputs = MEASUREMENTS
    outputs = FEEDBACK
    states = FEEDBACK + (
        Signal("gen_speed_filtered_rad_s", "rad/s", 1, "low-pass filtered generator speed"),
        Signal("speed_error_integral_rad", "rad", 1, "integral of the speed error"),
        Signal("initialised", "-", 1, "1 after the first sample"),
    )
    Params = BaselineParams
    output_kernel = baseline_output
    update_kernel = baseline_update

    def __init__(self, name, params, rate=1, connect=None, initial_torque_n_m=0.0,
                 initial_pitch_rad=0.0):
        super().__init__(name, params, rate, connect)
        object.__setattr__(self, "_x0", (float(initial_torque_n_m), float(initial_pitch_rad)))

    def derived(self) -> dict[str, float]:
        """Region boundaries derived as DISCON.F90 does."""
        p = self.params
        sy = p.vs_rated_gen_speed_rad_s / (1.0 + 0.01 * p.vs_slip_pc)
        s15 = p.vs_rgn2_k * p.vs_rgn2_speed_rad_s ** 2 / (p.vs_rgn2_speed_rad_s - p.vs_cut_in_speed_rad_s)
        s25 = (p.vs_rated_power_w / p.vs_rated_gen_speed_rad_s) / (p.vs_rated_gen_speed_rad_s - sy)
        if p.vs_rgn2_k == 0:
            tr = sy
        else:
            tr = (s25 - np.sqrt(s25 * (s25 - 4.0 * p.vs_rgn2_k * sy))) / (2.0 * p.vs_rgn2_k)
        return {"sync_speed": sy, "slope15": s15, "slope25": s25, "trans_speed": tr}

    def pack_params(self) -> np.ndarray:
        p = self.params
        d = self.derived()
        return np.array([
            p.corner_freq_rad_s, p.pc_kp_s, p.pc_ki, p.pc_kk_rad, p.pc_ref_speed_rad_s,
            p.pc_min_pitch_rad, p.pc_max_pitch_rad, p.pc_max_rate_rad_s,
            p.vs_rated_gen_speed_rad_s, p.vs_rated_power_w, p.vs_max_torque_n_m, p.vs_rgn2_k,
            p.vs_cut_in_speed_rad_s, p.vs_rgn2_speed_rad_s, d["sync_speed"], d["slope15"],
            d["slope25"], d["trans_speed"], p.vs_max_rate_n_m_s, p.vs_rgn3_min_pitch_rad,
            N_CMD])

    def initial_state(self) -> np.ndarray:
        q, th = self._x0
        x = np.zeros(self.n_states())
        x[CMD["gen_torque_demand_n_m"]] = q
        x[CMD["pitch_demand_rad"]] = th
        x[CMD["gen_contactor"]] = 1.0
        return x


assert MEAS["meas_gen_speed_rad_s"] == slice(0, 1) and MEAS["meas_blade_pitch_rad"] == slice(2, 5)
assert CMD["gen_torque_demand_n_m"] == slice(0, 1) and CMD["pitch_demand_rad"] == slice(1, 4)
