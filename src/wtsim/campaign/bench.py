"""Benchmark of a campaign: the quick IEC DLC set on a LocalCluster (``wtsim bench --only
campaign_quick_dlc``).

Issue target: the campaign's aggregate real-time factor (simulated seconds of all cases /
wall time of ``run_campaign``, cluster start included) at least 0.7 x workers x the
single-case stepping factor.  The single-case stepping factor is measured first, in the
same conditions: every case of the set run alone, one after the other in this process
(simulated seconds / stepping seconds, start-up excluded).  Both figures, the ratio and
the load average (the machine may be shared) are returned; nothing here is asserted.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path


def bench_quick_dlc(workers: int = 2, controller: str = "rosco") -> dict:
    from wtsim.campaign.dlc import write_campaign
    from wtsim.campaign.runner import run_campaign
    from wtsim.model.run import load_run
    from wtsim.model.turbine import load_turbine
    from wtsim.session import simulate

    with tempfile.TemporaryDirectory() as tmp:
        single_dir, camp_dir = Path(tmp) / "single", Path(tmp) / "campaign"
        load_single = os.getloadavg()[0]
        paths = write_campaign("iec-basic", single_dir, quick=True, controller=controller)
        tb = load_turbine("nrel5mw")
        sim = step = 0.0
        for p in paths:
            r = simulate(load_run(p), single_dir / "results" / p.stem, turbine=tb)
            sim += r.sim_time_s
            step += r.wall_time_s
        single = sim / step
        load_campaign = os.getloadavg()[0]
        write_campaign("iec-basic", camp_dir, quick=True, controller=controller)
        res = run_campaign(camp_dir, n_workers=workers)
    agg = res["real_time_factor"]
    return {"cases": len(paths), "workers": workers, "sim_time_s": round(res["sim_time_s"], 1),
            "single_case_stepping_real_time_factor": round(single, 1),
            "campaign_wall_s": round(res["wall_time_s"], 2), "cluster_start_s": round(res["cluster_start_s"], 2),
            "aggregate_real_time_factor": round(agg, 1),
            "in_campaign_stepping_real_time_factor": round(res["stepping_real_time_factor"], 1),
            "ratio_to_workers_x_single": round(agg / (workers * single), 3), "target_ratio": 0.7,
            "failed": len(res["failed"]), "retried": len(res["retried"]),
            "load_average_1min": {"single": round(load_single, 2), "campaign": round(load_campaign, 2)}}
