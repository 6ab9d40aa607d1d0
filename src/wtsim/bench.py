"""Benchmarks: real-time factor of the standard configurations.

For each configuration one run of ``tmax`` simulated seconds without output
files is timed (compilation excluded: the diagram is built and compiled first).
With an external controller the controller's own time (inside the DISCON call) is
reported apart from the plant's.  Figures go into the README; tests never assert
timings.
"""
from __future__ import annotations

import contextlib
import os
import platform
import tempfile
import time
from pathlib import Path

from wtsim.io.channels import CHANNELS, select
from wtsim.model.plant import build_plant
from wtsim.model.run import run_from_options
from wtsim.model.turbine import load_turbine
from wtsim.sim.runner import Recorder, Simulation, run_batch
from wtsim.sim.scheduler import Diagram

CONFIGS = (
    ("table_builtin", "builtin", "step:8,14@60", {"aero": "rotor_effective"}),
    ("table_rosco", "rosco", "step:8,14@60", {"aero": "rotor_effective"}),
    ("rigid_bem_rosco", "rosco", "step:8,14@60", {"aero": "bem"}),
    ("rigid_bem_turbulent_rosco", "rosco", "turbulent:14,B,seed=1", {"aero": "bem"}),
    ("rigid_bem_turbulent_dfig_rosco", "rosco", "turbulent:14,B,seed=1", {"aero": "bem", "generator": "dfig"}),
    ("flexible_bem_turbulent_rosco", "rosco", "turbulent:14,B,seed=1", {"aero": "bem", "structure": "linear"}),
    # the complete plant: every block in (flexible structure, BEM, turbulence, DFIG + grid, devices,
    # thermal networks, auxiliary logic, supervisor)
    ("complete_builtin", "builtin", "turbulent:14,B,seed=1",
     {"aero": "bem", "structure": "linear", "generator": "dfig", "devices": True}),
    ("complete_rosco", "rosco", "turbulent:14,B,seed=1",
     {"aero": "bem", "structure": "linear", "generator": "dfig", "devices": True}),
    # offshore: NREL 5-MW on the OC3 monopile, JONSWAP Hs 6 m, Tp 10 s
    ("monopile_sea_rosco", "rosco", "turbulent:11.4,B,seed=1", {"turbine": "nrel5mw_monopile", "sea": "6,10"}),
    # the other example turbines, each process file written by wtsim init: the complete plant
    ("complete_rosco_nrel2p8_127", "rosco", "turbulent:14,B,seed=1",
     {"turbine": "nrel2p8_127", "aero": "bem", "structure": "linear", "generator": "dfig", "devices": True}),
    ("complete_rosco_iea15mw_monopile", "rosco", "turbulent:14,B,seed=1",
     {"turbine": "iea15mw_monopile", "aero": "bem", "structure": "linear", "devices": True, "sea": "6,10"}),
)

#: the quick IEC DLC campaign on 2 LocalCluster workers (:mod:`wtsim.campaign.bench`)
CAMPAIGN = "campaign_quick_dlc"


def run_benchmarks(tmax: float = 600.0, turbine: str = "nrel5mw", only: list[str] | None = None) -> dict:
    """The figures of :data:`CONFIGS` (``only``: those named) and of the components."""
    names = [c[0] for c in CONFIGS] + [CAMPAIGN]
    unknown = sorted(set(only or ()) - set(names))
    if unknown:
        from wtsim.errors import ConfigError
        raise ConfigError("--only", None, f"expected configurations among {', '.join(names)}; got {', '.join(unknown)}")
    tb = load_turbine(turbine)
    out = {"machine": {"python": platform.python_version(), "cpu": platform.processor() or platform.machine(),
                       "cores_used": 1}, "tmax_s": tmax, "configs": {}}
    for name, ctrl, wind, opts in CONFIGS:
        if only and name not in only:
            continue
        run = run_from_options({"turbine": turbine, **opts, "controller": ctrl, "wind": wind, "tmax": tmax})
        tbc = load_turbine(run.turbine) if run.turbine != turbine else tb
        with tempfile.TemporaryDirectory() as tmp:
            plant = build_plant(tbc, run, run_dir=Path(tmp))
            d = Diagram(plant.blocks, plant.dt)
            rec = Recorder(d, select(CHANNELS, d.signals), capacity=4096, keep=False)
            sim = Simulation(d, rec)
            redirect = contextlib.nullcontext()
            if ctrl != "builtin":
                from wtsim.control.discon_library import redirect_fd_stdout
                redirect = redirect_fd_stdout(Path(tmp) / "controller.log")
            with redirect:
                t0 = time.perf_counter()
                run_batch(sim, tmax)
                wall = time.perf_counter() - t0
                fin = getattr(plant.controller, "finish", None)
                if fin:
                    fin()
            ctrl_s = float(getattr(plant.controller, "call_time_s", 0.0))
            d.close()
            n_calls = int(round(tmax / (plant.dt * plant.controller.rate)))
            out["configs"][name] = {
                "controller": plant.controller_label,
                "wind": wind,
                "options": opts,
                "steps": sim.k,
                "wall_s": round(wall, 4),
                "real_time_factor": round(tmax / wall, 1),
                "plant_real_time_factor": round(tmax / max(wall - ctrl_s, 1e-9), 1),
                "plant_us_per_step": round(1e6 * (wall - ctrl_s) / sim.k, 2),
                "controller_s": round(ctrl_s, 4),
                "controller_us_per_call": round(1e6 * ctrl_s / n_calls, 1) if ctrl_s else 0.0,
            }
    if not only or CAMPAIGN in only:
        from wtsim.campaign.bench import bench_quick_dlc
        out["campaigns"] = {CAMPAIGN: bench_quick_dlc(workers=2)}
    from wtsim.external.blade_wind import bench_sampling, bench_synthesis
    from wtsim.dynamics.aero.bem_block import bench_aero_update
    from wtsim.dynamics.electric.dfig_bench import bench_electrical
    from wtsim.dynamics.hydro.morison import bench_hydro_update
    from wtsim.dynamics.structure.structure_block import bench_structure_update
    from wtsim.model.derive import working_point_set
    from wtsim.model.offshore import hydro_blocks
    nrel5mw = load_turbine("nrel5mw")          # the component figures are the NREL 5-MW's
    out["components"] = {"wind_synthesis_10min_50Hz_6helices": bench_synthesis(nrel5mw),
                         "wind_sampling_per_step": bench_sampling(nrel5mw),
                         "dfig_electrical": bench_electrical(
                             nrel5mw.process.electrical, nrel5mw.process.operation.rated_gen_speed_rad_s,
                             nrel5mw.deck.gen_efficiency, nrel5mw.process.generator.max_torque_n_m),
                         "bem_aero_update_us": bench_aero_update(nrel5mw),
                         "structure_update_us": bench_structure_update(working_point_set(nrel5mw)),
                         "waves_morison_update_us": bench_hydro_update(
                             *hydro_blocks(load_turbine("nrel5mw_monopile"), "6,10", 0.01, 600.0))}
    return out
