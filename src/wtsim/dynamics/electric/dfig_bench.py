"""Wall-time benchmark of the DFIG block alone (electric conversion system ECS, report
section 4.5): the full and the reduced model at a turbine's rated point (its process
file's ``electrical:`` section, :mod:`wtsim.dynamics.electric.dfig_params`), kernels of
:mod:`wtsim.dynamics.electric.dfig` called directly.
"""
from __future__ import annotations

import time

import numpy as np

from wtsim.dynamics.electric.dfig import DFIGenerator, dfig_output, dfig_update
from wtsim.dynamics.electric.dfig_params import ElectricalSpec, derive_dfig_params


def bench_electrical(spec: ElectricalSpec, rated_gen_speed_rad_s: float, gen_efficiency: float,
                     max_torque_n_m: float, seconds: float = 10.0, dt: float = 0.01) -> dict:
    """Wall time per simulated second of the DFIG block alone (full and reduced), at the
    rated point of ``spec`` (the turbine's ``electrical:`` section), kernels called directly
    with a base step dt.  Compilation is excluded (one warm-up step first)."""
    out = {"seconds": seconds, "base_step_s": dt, "models": {}}
    rated_speed = rated_gen_speed_rad_s
    torque = spec.rated_power_w / gen_efficiency / rated_speed
    for name, reduced in (("full", False), ("reduced", True)):
        pr = derive_dfig_params(spec.model_copy(update={"reduced": reduced}), max_torque_n_m=max_torque_n_m,
                                initial_torque_n_m=torque, initial_gen_speed_rad_s=rated_speed)
        blk = DFIGenerator("dfig", pr)
        p = blk.pack_params()
        x = blk.initial_state()
        u = np.array([torque, rated_speed, 1.0, 1.0, pr.nominal_frequency_hz, 0.0])
        y = np.zeros(blk.n_outputs())
        dfig_update(0.0, dt, x, u, p)
        dfig_output(0.0, x, u, y, p)
        n = int(round(seconds / dt))
        t0 = time.perf_counter()
        for k in range(n):
            dfig_output(k * dt, x, u, y, p)
            dfig_update(k * dt, dt, x, u, p)
        wall = time.perf_counter() - t0
        out["models"][name] = {
            "substep_hz": pr.substep_hz,
            "wall_s_per_simulated_s": round(wall / seconds, 6),
            "real_time_factor": round(seconds / wall, 1),
            "us_per_base_step": round(1e6 * wall / n, 2),
            "elec_power_w": round(float(y[1]), 1),
        }
    return out
