"""Controllers as FMUs (wtsim.control.fmu): FMI 2.0 and 3.0 co-simulation FMUs of the
built-in baseline's control law, built here from C (fmu_src/: the law, its FMI 2.0 and
3.0 interfaces in one shared library, their model descriptions; FMPy's FMI headers; one
gcc call), in the loop in place of the built-in baseline: the same run to 1e-9.  And the bad FMUs: one line, exit 2; a failing step (error
or fatal): the run stops as a failing DISCON call stops it, with what it recorded written,
and the FMU is called after it only as the FMI standard allows."""
from __future__ import annotations

import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from tests.conftest import REPO, make_run
from wtsim.cli import app
from wtsim.errors import ConfigError

SRC = Path(__file__).parent / "fmu_src"
BASE_PROCESS = REPO / "turbines" / "nrel5mw" / "process.yaml"


def _zip(fmu: Path, description: Path | str, library: Path | None, platform: str = "linux64") -> Path:
    with zipfile.ZipFile(fmu, "w") as z:
        if isinstance(description, Path):
            z.write(description, "modelDescription.xml")
        else:
            z.writestr("modelDescription.xml", description)
        if library is not None:
            z.write(library, f"binaries/{platform}/wtsim_baseline.so")
    return fmu


@pytest.fixture(scope="session")
def fmu_library(tmp_path_factory) -> Path:
    """The shared library of the baseline law's FMI 2.0 and 3.0 interfaces (built once per session)."""
    import fmpy
    if shutil.which("gcc") is None:
        pytest.fail("the FMU test needs gcc (the platform compiler) on PATH")
    if not fmpy.platform.startswith("linux"):
        pytest.skip(f"the test FMU is built as a Linux shared library, not for {fmpy.platform}")
    d = tmp_path_factory.mktemp("fmu")
    lib = d / "wtsim_baseline.so"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", "-ffp-contract=off", "-Wall", "-Werror",
                    f"-I{headers}", "-o", str(lib), str(SRC / "fmi2_baseline.c"), str(SRC / "fmi3_baseline.c"),
                    "-lm"], check=True)
    return lib


@pytest.fixture(scope="session")
def fmus(fmu_library) -> dict[str, Path]:
    """The baseline law as FMI 2.0 and 3.0 co-simulation FMUs."""
    import fmpy
    d = fmu_library.parent
    return {"2": _zip(d / "baseline.fmu", SRC / "modelDescription2.xml", fmu_library, platform=fmpy.platform),
            "3": _zip(d / "baseline3.fmu", SRC / "modelDescription3.xml", fmu_library, platform=fmpy.platform_tuple)}


@pytest.fixture(scope="session")
def baseline_fmu(fmus) -> Path:
    return fmus["2"]


def _process(tmp_path: Path, section: str) -> Path:
    """The NREL 5-MW's process file with a controller_fmu section."""
    p = tmp_path / "process.yaml"
    p.write_text(f"base: {BASE_PROCESS}\n{section}")
    return p


MAPPING = "controller_fmu:\n  outputs: {gen_torque_demand_n_m: GenTq}\n  baseline_parameters: true\n"


def _cli(*args) -> tuple[int, str]:
    r = CliRunner().invoke(app, ["run", *map(str, args)])
    return r.exit_code, r.output.strip()


def test_fmu_reproduces_the_builtin_baseline(fmus, tmp_path):
    """Closed loop over a wind step from region 2 into region 3: every recorded channel as
    with the built-in baseline, within 1e-9, with the FMI 2.0 and the FMI 3.0 FMU; each
    stepped at its DefaultExperiment stepSize (0.02 s, every 2nd base step)."""
    from wtsim.session import simulate
    turbine = str(_process(tmp_path, MAPPING))
    common = dict(turbine=turbine, wind="step:9,15@3", tmax=8.0)
    ref = simulate(make_run(controller="builtin", controller_dt=0.02, **common), tmp_path / "builtin")
    assert ref.status == "completed" and ref.data.shape[0] > 700
    i = ref.names.index("GenTq")
    j = ref.names.index("BldPitch1")
    assert np.ptp(ref.data[:, j]) > 1.0 and np.ptp(ref.data[:, i]) > 1.0      # pitch [deg] and torque move
    scale = np.maximum(np.abs(ref.data), 1.0)
    for version, path in fmus.items():
        fmu = simulate(make_run(controller=str(path), **common), tmp_path / f"fmu{version}")
        assert fmu.status == "completed"
        assert fmu.summary["controller"] == f"FMU {path.name} (FMI {version}.0 co-simulation)"
        assert fmu.summary["controller_interval_s"] == pytest.approx(0.02)
        assert ref.names == fmu.names and ref.data.shape == fmu.data.shape
        rel = np.abs(fmu.data - ref.data) / scale
        assert rel.max() <= 1e-9, (version, ref.names[int(np.argmax(rel.max(axis=0)))], rel.max())


def test_missing_fmu_file(tmp_path):
    code, out = _cli("--controller", tmp_path / "nothere.fmu", "--tmax", "1", "--out", tmp_path / "o")
    assert code == 2 and out == f"error: --controller: controller: expected an existing FMU file; got " \
                                f"'{tmp_path / 'nothere.fmu'}'"


def test_model_exchange_fmu_is_refused(tmp_path):
    xml = (SRC / "modelDescription2.xml").read_text()
    start = xml.index("<CoSimulation ")
    xml = xml[:start] + '<ModelExchange modelIdentifier="wtsim_baseline"/>' + xml[xml.index("/>", start) + 2:]
    fmu = _zip(tmp_path / "me.fmu", xml, None)
    code, out = _cli("--controller", fmu, "--tmax", "1", "--out", tmp_path / "o")
    assert code == 2 and out == f"error: {fmu}: CoSimulation: expected a co-simulation FMU; got model exchange only"


def test_not_an_fmu(tmp_path):
    fmu = tmp_path / "text.fmu"
    fmu.write_text("not a zip")
    code, out = _cli("--controller", fmu, "--tmax", "1", "--out", tmp_path / "o")
    assert code == 2 and len(out.splitlines()) == 1
    assert out.startswith(f"error: {fmu}: expected an FMU with a valid modelDescription.xml"), out


def test_a_zip_that_is_no_fmu(fmu_library, tmp_path):
    """A ZIP archive without a modelDescription.xml, and one whose description is no FMI
    model description: one line, exit 2, nothing run."""
    fmu = tmp_path / "plain.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(fmu_library, "binaries/linux64/wtsim_baseline.so")
        z.writestr("README.txt", "not an FMU")
    other = _zip(tmp_path / "other.fmu", "<?xml version='1.0'?><project name='x'/>", fmu_library)
    for f in (fmu, other):
        code, out = _cli("--controller", f, "--tmax", "1", "--out", tmp_path / "o")
        assert code == 2 and len(out.splitlines()) == 1 and "Traceback" not in out, out
        assert out.startswith(f"error: {f}: expected an FMU with a valid modelDescription.xml"), out
    assert not (tmp_path / "o" / "wtsim.out").exists()


def test_unmapped_torque_output(baseline_fmu, tmp_path):
    """Without the section the FMU's torque output "GenTq" is not found by name."""
    code, out = _cli("--controller", baseline_fmu, "--tmax", "1", "--out", tmp_path / "o")
    assert code == 2 and len(out.splitlines()) == 1, out
    assert out.startswith(f"error: {baseline_fmu}: output gen_torque_demand_n_m: expected an FMU output for this "
                          "demand"), out
    assert "GenTq" in out


@pytest.mark.parametrize("section, names", [
    ("controller_fmu:\n  outputs: {gen_torque_demand_n_m: NoSuchVar}\n",
     "{p}: controller_fmu.outputs.gen_torque_demand_n_m: expected an output variable of the FMU (outputs: GenTq, "),
    ("controller_fmu:\n  outputs: {gen_torque_demand_n_m: GenTq}\n  inputs: {meas_rotor_speed_rad_s: Speed}\n",
     "{p}: controller_fmu.inputs.meas_rotor_speed_rad_s: expected an input variable of the FMU"),
    ("controller_fmu:\n  outputs: {gen_torque_demand_n_m: GenTq}\n  parameters: {Kp: 1.0}\n",
     "{p}: controller_fmu.parameters.Kp: expected a parameter of the FMU (parameters: corner_freq_rad_s, "),
    ("controller_fmu:\n  outputs: {torque: GenTq}\n",
     "{p}: controller_fmu.outputs: unknown demand 'torque'; expected one of gen_torque_demand_n_m, "),
    ("controller_fmu:\n  output: {gen_torque_demand_n_m: GenTq}\n",
     "{p}: controller_fmu.output: unknown key; allowed here: baseline_parameters, inputs, outputs, parameters"),
    (MAPPING + "  parameters: {pc_kk_rad: -1.0}\n",
     "{f}: the FMU failed to start: FMU baseline.fmu (FMI 2.0 co-simulation): fmi2ExitInitializationMode "
     "returned error: parameter pc_kk_rad must be > 0, got -1"),
], ids=["missing-output", "missing-input", "missing-parameter", "unknown-demand", "unknown-key", "failing-init"])
def test_bad_mapping_is_one_line_and_exit_2(baseline_fmu, tmp_path, section, names):
    p = _process(tmp_path, section)
    code, out = _cli("--controller", baseline_fmu, "--turbine", p, "--tmax", "1", "--out", tmp_path / "o")
    assert code == 2 and len(out.splitlines()) == 1, out
    assert out.startswith("error: " + names.format(p=p, f=baseline_fmu)), out
    assert "Traceback" not in out and not (tmp_path / "o" / "wtsim.out").exists()


@pytest.mark.parametrize("status", ["error", "fatal"])
@pytest.mark.parametrize("version", ["2", "3"])
def test_failing_step_stops_the_run_with_what_it_recorded(fmus, tmp_path, version, status):
    """doStep returns an error (or fatal) from t = 0.5 s on: the run stops there as a failing
    DISCON call stops it (exit 1, one line: the FMU, the FMI call, its status, the time and
    the FMU's message); the outputs up to then are written."""
    fatal = "    fail_fatal: 1\n" if status == "fatal" else ""
    p = _process(tmp_path, MAPPING + "  parameters:\n    fail_at_s: 0.5\n" + fatal)
    out_dir = tmp_path / "o"
    code, out = _cli("--controller", fmus[version], "--turbine", p, "--tmax", "2", "--controller-dt", "0.01",
                     "--out", out_dir, "--no-plot")
    assert code == 1, out
    errors = [ln for ln in out.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "Traceback" not in out, out
    assert errors[0] == (f"error: run stopped at t = 0.500 s: FmuError: FMU {fmus[version].name} (FMI {version}.0 "
                         f"co-simulation): fmi{version}DoStep returned {status} at t = 0.5 s: fail_at_s = 0.5 s "
                         f"reached at t = 0.5 s (outputs up to there written to {out_dir / 'wtsim.out'})"), out
    s = json.loads((out_dir / "summary.json").read_text())
    assert s["status"] == "failed" and s["sim_time_s"] == pytest.approx(0.5, abs=0.011)
    rows = [ln for ln in (out_dir / "wtsim.out").read_text().splitlines() if ln.strip()[:1].isdigit()]
    assert 45 <= len(rows) <= 52


@pytest.mark.parametrize("status", ["error", "fatal"])
@pytest.mark.parametrize("version", ["2", "3"])
def test_after_a_failed_call_only_what_fmi_allows(fmus, version, status):
    """After doStep returned error the FMU is freed without fmiTerminate, after fatal it is
    neither terminated nor freed (FMI 2.0 2.1.3, FMI 3.0 2.2.3): the test FMU logs any such
    call, and none is logged.  The error carries the call, the status and the time."""
    from wtsim.control.fmu import FmuController, FmuError, FmuSection
    from wtsim.control.interface import N_MEAS
    from wtsim.model.turbine import load_turbine
    params = {"fail_at_s": 0.05} | ({"fail_fatal": 1} if status == "fatal" else {})
    c = FmuController(fmus[version], 0.01, FmuSection(outputs={"gen_torque_demand_n_m": "GenTq"}, parameters=params,
                                                      baseline_parameters=True),
                      baseline=load_turbine("nrel5mw").process.baseline_controller)
    u = np.zeros(N_MEAS)
    try:
        c.start(0.0, u)
        for k in range(1, 5):
            c.step(0.01 * k, u)
        with pytest.raises(FmuError) as ei:
            c.step(0.05, u)
        e = ei.value
        assert (e.function, e.status, e.time_s) == (f"fmi{version}DoStep", 3 if status == "error" else 4, 0.05)
        assert e.message == "fail_at_s = 0.05 s reached at t = 0.05 s"
        c.finish(0.05, u)
    finally:
        c.close()
    assert c.call_count == 5
    assert not [m for m in c.messages if "called after" in m], c.messages
    assert [m for m in c.messages if "not terminated and not freed" in m] == (
        ["the FMU returned fatal: not terminated and not freed"] if status == "fatal" else [])


def test_renamed_inputs_and_a_collective_pitch_output(fmus, fmu_library, tmp_path):
    """The section's mapping: an FMU input renamed (GenSpeed), the per-blade pitch demands
    from one collective output (PitchCom, the law's blade-1 demand): the same demands as the
    FMU named by default, sample by sample."""
    from wtsim.control.fmu import DEMAND_ELEMENTS, MEASUREMENT_ELEMENTS, FmuController, FmuSection
    from wtsim.control.interface import N_MEAS
    from wtsim.model.turbine import load_turbine
    xml = (SRC / "modelDescription2.xml").read_text()
    xml = xml.replace('name="meas_gen_speed_rad_s"', 'name="GenSpeed"').replace(
        'name="pitch_demand_rad[1]"', 'name="PitchCom"')
    for b in (2, 3):                    # the blade-2 and -3 demands are no outputs of this FMU
        xml = xml.replace(f'name="pitch_demand_rad[{b}]" valueReference="20{b}" causality="output"',
                          f'name="blade{b}" valueReference="20{b}" causality="local"')
    renamed = _zip(tmp_path / "renamed.fmu", xml, fmu_library)
    bp = load_turbine("nrel5mw").process.baseline_controller
    default = FmuController(fmus["2"], 0.01, FmuSection(outputs={"gen_torque_demand_n_m": "GenTq"},
                                                        baseline_parameters=True), baseline=bp)
    mapped = FmuController(renamed, 0.01, FmuSection(
        inputs={"meas_gen_speed_rad_s": "GenSpeed"},
        outputs={"gen_torque_demand_n_m": "GenTq", "pitch_demand_rad": "PitchCom"}, baseline_parameters=True),
        baseline=bp)
    assert mapped.input_map["GenSpeed"] == "meas_gen_speed_rad_s"
    assert {mapped.output_map[f"pitch_demand_rad[{b}]"] for b in (1, 2, 3)} == {"PitchCom"}
    u = np.zeros(N_MEAS)
    u[MEASUREMENT_ELEMENTS["meas_gen_speed_rad_s"]] = 125.0              # above rated: pitch moves
    for b in (1, 2, 3):
        u[MEASUREMENT_ELEMENTS[f"meas_blade_pitch_rad[{b}]"]] = 0.05
    u[MEASUREMENT_ELEMENTS["meas_gen_torque_n_m"]] = 40000.0
    try:
        a, m = default.start(0.0, u).copy(), mapped.start(0.0, u).copy()
        for k in range(1, 20):
            a, m = default.step(0.01 * k, u), mapped.step(0.01 * k, u)
            assert np.array_equal(a, m)
        assert a[DEMAND_ELEMENTS["pitch_demand_rad[2]"]] > 0.05 + 1e-3     # pitching up, every blade alike
        assert mapped.call_count == 20 and mapped.messages == []
    finally:
        default.close()
        mapped.close()
    with pytest.raises(ConfigError, match=r"FMU input 'GenSpeed' is mapped from both meas_gen_speed_rad_s and "
                                          r"meas_rotor_speed_rad_s"):
        FmuController(renamed, 0.01, FmuSection(inputs={"meas_gen_speed_rad_s": "GenSpeed",
                                                        "meas_rotor_speed_rad_s": "GenSpeed"}))


def test_step_size_not_a_multiple_of_the_base_step(fmus, tmp_path):
    """The FMU's DefaultExperiment stepSize is the interval unless --controller-dt is given."""
    xml = (SRC / "modelDescription2.xml").read_text().replace('stepSize="0.02"', 'stepSize="0.015"')
    with zipfile.ZipFile(fmus["2"]) as z:
        lib = tmp_path / "wtsim_baseline.so"
        lib.write_bytes(z.read(next(n for n in z.namelist() if n.endswith(".so"))))
    fmu = _zip(tmp_path / "odd.fmu", xml, lib)
    p = _process(tmp_path, MAPPING)
    code, out = _cli("--controller", fmu, "--turbine", p, "--tmax", "1", "--out", tmp_path / "o")
    assert code == 2 and out == (f"error: {fmu}: DefaultExperiment.stepSize: controller interval 0.015 s must be "
                                 "an integer multiple of the base step 0.01 s; or give --controller-dt"), out
    code, out = _cli("--controller", fmu, "--turbine", p, "--tmax", "0.2", "--controller-dt", "0.01",
                     "--out", tmp_path / "o", "--no-plot")
    assert code == 0, out
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["controller_interval_s"] == pytest.approx(0.01)


@pytest.mark.slow
@pytest.mark.parametrize("version", ["2", "3"])
def test_fmu_killed_and_resumed_equals_the_uninterrupted_run(fmus, tmp_path, version):
    """``--checkpoint-every`` with an FMU that declares it can save its state: the FMU's
    serialized state (FMI get/serialize FMU state) goes into the checkpoint; the run killed
    (SIGKILL) after its checkpoint at 4 s and resumed (the state deserialized and set) gives
    the uninterrupted run's wtsim.out, every line."""
    from tests.sim.test_checkpoint import _kill_after_checkpoint
    from wtsim.io.checkpoint import read_checkpoint_meta
    p = _process(tmp_path, MAPPING)
    args = ["run", "--controller", str(fmus[version]), "--turbine", str(p), "--tmax", "8", "--wind",
            "step:9,15@3", "--no-plot", "--realtime", "--speed", "6"]
    killed = tmp_path / "killed"
    t_ck = _kill_after_checkpoint(args + ["--checkpoint-every", "2"], killed, 3.5)
    assert round(t_ck, 6) in (4.0, 6.0)             # the first past 3.5 s (the next, on a busy machine)
    meta, arrays = read_checkpoint_meta(killed / "checkpoint" / "checkpoint.npz")
    assert arrays["fmu_state"].size > 100 and meta["fmu"]["call_count"] == round(t_ck / 0.02)  # 0.02 s steps
    assert not (killed / "summary.json").exists()
    code, out = _cli("--resume", killed)
    assert code == 0, out
    code, out = _cli(*args[1:], "--out", tmp_path / "ref")
    assert code == 0, out
    joined = (killed / "wtsim.out").read_text().splitlines()
    ref = (tmp_path / "ref" / "wtsim.out").read_text().splitlines()
    assert len(joined) == len(ref) == 8 + 800
    assert joined == ref
    s = json.loads((killed / "summary.json").read_text())
    assert s["status"] == "completed" and s["checkpoint"]["resumed_from_s"] == pytest.approx(t_ck)


@pytest.mark.parametrize("version", ["2", "3"])
def test_checkpoints_of_an_fmu_that_cannot_save_its_state_are_refused(fmu_library, tmp_path, version):
    """An FMU whose model description declares no state capability: --checkpoint-every is
    one line and exit 2 at the start, nothing run."""
    import fmpy
    s = "s" if version == "2" else "S"
    xml = (SRC / f"modelDescription{version}.xml").read_text().replace(
        f'canGetAndSetFMU{s}tate="true"', f'canGetAndSetFMU{s}tate="false"')
    fmu = _zip(tmp_path / "nostate.fmu", xml, fmu_library,
               platform=fmpy.platform if version == "2" else fmpy.platform_tuple)
    code, out = _cli("--controller", fmu, "--turbine", _process(tmp_path, MAPPING), "--tmax", "5",
                     "--checkpoint-every", "1", "--out", tmp_path / "o")
    assert code == 2 and out == (f"error: --checkpoint-every: controller: the FMU cannot save its state: expected "
                                 f"an FMU declaring canGetAndSetFMU{s}tate and canSerializeFMU{s}tate; got "
                                 f"{str(fmu)!r}"), out
    assert not (tmp_path / "o" / "wtsim.out").exists()
