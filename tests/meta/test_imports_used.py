"""A command imports what it uses: the CLI alone no plotting, campaign or compiled
packages; the default rigid plant none of the blocks it does not have; a run without a
plot no matplotlib.  Each check runs in a fresh interpreter and reads its ``sys.modules``."""
from __future__ import annotations

import json
import subprocess
import sys

from conftest import REPO

#: never imported unless a plot is written or a campaign is run
PLOT_AND_CAMPAIGN = ("matplotlib", "dask", "distributed")

#: the packages of blocks the default plant (rigid structure, torque lag, no devices, no
#: turbulence, no Modbus server) does not have, scipy's optimiser (an operating point in
#: region 3 only) and its quadrature (none: the BEM's ring integral is in closed form)
NOT_IN_THE_RIGID_PLANT = (
    "wtsim.dynamics.structure.assembly", "wtsim.dynamics.structure.working_points",
    "wtsim.dynamics.structure.structure_block", "wtsim.dynamics.electric.dfig",
    "wtsim.dynamics.electric.dfig_control", "wtsim.dynamics.thermal.generator_thermal",
    "wtsim.devices.hydraulics", "wtsim.devices.pitch_servo_full", "wtsim.devices.yaw",
    "wtsim.external.blade_wind", "wtsim.external.turbulence", "wtsim.dynamics.hydro.morison",
    "pymodbus", "scipy.optimize", "scipy.integrate")


def _modules_after(code: str, cwd=None) -> set[str]:
    """The modules in ``sys.modules`` after ``code`` ran in a fresh interpreter."""
    script = code + "\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))\n"
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=cwd, timeout=600)
    assert r.returncode == 0, r.stderr
    return set(json.loads(r.stdout.strip().splitlines()[-1]))


def test_the_cli_imports_no_plotting_campaign_or_compiled_packages():
    unwanted = _modules_after("import wtsim.cli") & {*PLOT_AND_CAMPAIGN, "numba", "scipy"}
    assert not unwanted, sorted(unwanted)


def test_the_default_rigid_plant_imports_only_its_own_blocks():
    loaded = _modules_after(
        "from wtsim.model.plant import build_plant\n"
        "from wtsim.model.run import run_from_options\n"
        "from wtsim.model.turbine import load_turbine\n"
        "plant = build_plant(load_turbine('nrel5mw'), run_from_options({'controller': 'builtin'}))\n"
        "assert plant.structure_model == 'rigid' and plant.aero_model == 'bem'\n")
    assert "wtsim.dynamics.aero.bem_block" in loaded                 # the check sees the plant's own
    unwanted = {u for u in (*PLOT_AND_CAMPAIGN, *NOT_IN_THE_RIGID_PLANT)
                for m in loaded if m == u or m.startswith(u + ".")}
    assert not unwanted, sorted(unwanted)


def test_a_run_without_a_plot_never_imports_matplotlib(tmp_path):
    out = tmp_path / "run"
    loaded = _modules_after(
        "import sys\n"
        "from wtsim import cli\n"
        f"sys.argv = ['wtsim', 'run', '--controller', 'builtin', '--aero', 'rotor_effective', '--wind', '8',\n"
        f"            '--tmax', '0.5', '--no-plot', '--out', {str(out)!r}]\n"
        "try:\n"
        "    cli.main()\n"
        "except SystemExit as e:\n"
        "    assert not e.code, e.code\n", cwd=REPO)
    assert (out / "summary.json").is_file() and not (out / "plot.png").exists()
    assert not loaded & set(PLOT_AND_CAMPAIGN), sorted(loaded & set(PLOT_AND_CAMPAIGN))
