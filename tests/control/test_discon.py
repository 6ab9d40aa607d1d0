"""Tests of the Bladed-style DISCON interface (wtsim.control.swap, wtsim.control.discon).

Small C controllers are compiled at test time with ``cc`` into a temporary folder;
ROSCO's packaged library and NREL-5MW DISCON.IN are used for the real controller.
"""
from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wtsim.control import swap
from wtsim.control.discon import DisconController, DisconFailure, DisconProtocolError, check_controller_interval
from wtsim.control.discon_library import (
    DisconLibrary,
    DisconLoadError,
    prepare_rosco_param_file,
    redirect_fd_stdout,
    rosco_paths,
    vendored_lib_dirs,
)
from wtsim.control.discon_records import MEASUREMENT_RECORDS, measurement_slice, nint, quantity
from wtsim.control.interface import CMD, MEASUREMENTS, N_CMD, N_MEAS
from wtsim.errors import ControllerError

# ------------------------------------------------------------------------------------
# C test controllers (0-based C indices = record - 1)

COUNTER_C = r"""
static int n_calls = 0;
int n_calls_made(void) { return n_calls; }
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    n_calls++;
    avr[46] = 2.0f * avr[19];            /* 47 torque demand = 2 * 20 gen speed */
    avr[44] = avr[3] + 0.1f;             /* 45 collective pitch = 4 + 0.1 */
    avr[41] = avr[3] + 0.1f;             /* 42..44 individual = 4/33/34 + 0.1 */
    avr[42] = avr[32] + 0.1f;
    avr[43] = avr[33] + 0.1f;
    avr[47] = (float) n_calls;           /* 48 yaw rate = call counter */
    *fail = 0;
}
"""

# copies the records listed in INFILE into the logging block and reports what it
# received as INFILE/OUTNAME/record 49-51 in a warning message on the first call
MIRROR_C = r"""
#include <stdio.h>
#include <string.h>
static int recs[64];
static int n_recs = 0;
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    int status = (int) avr[0];
    int msg_size = (int) avr[48];
    *fail = 0;
    if (status == 0) {
        FILE *f = fopen(infile, "r");
        if (!f) { *fail = -1; snprintf(msg, msg_size, "cannot open %s", infile); return; }
        n_recs = 0;
        while (n_recs < 64 && fscanf(f, "%d", &recs[n_recs]) == 1) n_recs++;
        fclose(f);
        snprintf(msg, msg_size, "infile=%s|outname=%s|r49=%d|r50=%d|r51=%d|r64=%d",
                 infile, outname, (int) avr[48], (int) avr[49], (int) avr[50], (int) avr[63]);
        *fail = 1;
        /* logging channel names, "name:unit;" */
        outname[0] = 0;
        for (int k = 0; k < n_recs; k++) {
            char item[32];
            snprintf(item, sizeof item, "rec%d:-;", recs[k]);
            strcat(outname, item);
        }
    }
    int start = (int) avr[62];                 /* 63: first logging record */
    for (int k = 0; k < n_recs; k++) avr[start - 1 + k] = avr[recs[k] - 1];
    avr[64] = (float) n_recs;                  /* 65 */
    avr[46] = avr[19];                         /* 47 torque = 20 */
    avr[41] = avr[3] + 1.0f;                   /* 42..44 = 4/33/34 + 1 */
    avr[42] = avr[32] + 1.0f;
    avr[43] = avr[33] + 1.0f;
    avr[44] = avr[3] + 0.5f;                   /* 45 = 4 + 0.5 */
    avr[47] = avr[23];                         /* 48 yaw rate = 24 yaw error */
    avr[34] = 1.0f;                            /* 35 contactor */
    avr[35] = 0.0f;                            /* 36 brake */
}
"""

NOSYM_C = r"""
void NOT_DISCON(float *avr, int *fail, const char *a, char *b, char *c) { *fail = 0; }
"""

FAILING_C = r"""
#include <stdio.h>
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    *fail = 0;
    avr[46] = 1000.0f;
    if (avr[1] >= 0.05f - 1e-6f) {
        *fail = -1;
        snprintf(msg, (int) avr[48], "test failure at t=%.3f", avr[1]);
    }
}
"""

# writes "RECORD VALUE" pairs read from INFILE on every call
SETREC_C = r"""
#include <stdio.h>
static int rec[16]; static float val[16]; static int n = 0;
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    *fail = 0;
    if ((int) avr[0] == 0) {
        FILE *f = fopen(infile, "r");
        n = 0;
        if (f) { while (n < 16 && fscanf(f, "%d %f", &rec[n], &val[n]) == 2) n++; fclose(f); }
    }
    for (int k = 0; k < n; k++) avr[rec[k] - 1] = val[k];
}
"""

# prints to stdout (fd 1) from C
PRINTER_C = r"""
#include <stdio.h>
void DISCON(float *avr, int *fail, const char *infile, char *outname, char *msg) {
    printf("controller says t=%.2f\n", avr[1]);
    *fail = 0;
}
"""


def _compile(src: str, out: Path) -> Path:
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler")
    c_file = out.with_suffix(".c")
    c_file.write_text(src)
    subprocess.run([cc, "-shared", "-fPIC", "-O1", "-o", str(out), str(c_file)], check=True,
                   capture_output=True)
    return out


@pytest.fixture(scope="session")
def libs(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("discon_libs")
    srcs = {"counter": COUNTER_C, "mirror": MIRROR_C, "nosym": NOSYM_C, "failing": FAILING_C,
            "setrec": SETREC_C, "printer": PRINTER_C}
    return {k: _compile(v, d / f"lib{k}.so") for k, v in srcs.items()}


@pytest.fixture
def param(tmp_path) -> Path:
    p = tmp_path / "params.in"
    p.write_text("unused\n")
    return p


def meas_vector(**values: float | tuple[float, ...]) -> np.ndarray:
    m = np.zeros(N_MEAS)
    for k, v in values.items():
        m[measurement_slice(k)] = v
    return m


def make(lib: Path, param: Path, tmp_path: Path, **kw) -> DisconController:
    kw.setdefault("dt_controller", 0.01)
    kw.setdefault("dt_sim", 0.01)
    return DisconController(lib, param, out_root=tmp_path / "out" / "wtsim", **kw)


# ------------------------------------------------------------------------------------
# the record table

def test_record_table_numbers_and_lookup():
    assert swap.SWAP_SIZE == 3300
    assert swap.number("gen_speed") == 20 and swap.index("gen_speed") == 19
    assert swap.number("rotor_speed") == 21
    assert swap.number("gen_torque_demand") == 47
    assert swap.number("collective_pitch_demand") == 45
    assert [swap.number(f"blade{k}_pitch_demand") for k in (1, 2, 3)] == [42, 43, 44]
    assert [swap.number(n) for n in ("blade1_pitch", "blade2_pitch", "blade3_pitch")] == [4, 33, 34]
    assert swap.number("swap_size") == 129
    assert swap.number("platform_surge_displacement") == 1001
    assert swap.number("platform_yaw_acceleration") == 1018
    assert swap.by_number(36).name == "shaft_brake" and swap.by_number(36).direction == "inout"
    with pytest.raises(KeyError, match="gen_sped"):
        swap.record("gen_sped")
    # every record ServoDyn's Fill_avrSWAP fills or Retrieve_avrSWAP reads is tabulated
    servodyn = (list(range(1, 38)) + list(range(41, 52)) + [53, 54, 55, 56] + list(range(60, 67))
                + list(range(69, 85)) + [92, 93, 94, 95, 96, 98, 102, 103, 104, 107, 108, 109, 110, 111, 112,
                                          117, 120, 121, 122, 129])
    for n in servodyn:
        swap.by_number(n)
    md = swap.to_markdown()
    assert md.splitlines()[0].startswith("| Record |")
    assert "| 47 | ← DLL | `gen_torque_demand` | N*m |" in md
    assert len(md.splitlines()) == len(swap.RECORDS) + 2


def test_measurement_map_covers_interface():
    assert sorted(MEASUREMENT_RECORDS) == sorted(quantity(s.name) for s in MEASUREMENTS)
    expected = {"gen_speed_rad_s": [20], "rotor_speed_rad_s": [21], "blade_pitch_rad": [4, 33, 34],
                "gen_torque_n_m": [23], "elec_power_w": [15], "shaft_power_w": [14],
                "hub_wind_speed_m_s": [27], "yaw_error_rad": [24], "nacelle_yaw_rad": [37],
                "rotor_azimuth_rad": [60], "tower_top_acc_fa_m_s2": [53], "tower_top_acc_ss_m_s2": [54],
                "blade_root_moop_n_m": [30, 31, 32], "blade_root_moip_n_m": [69, 70, 71],
                "lss_torque_n_m": [109]}
    assert {k: [swap.number(r) for r in v] for k, v in MEASUREMENT_RECORDS.items()} == expected


# ------------------------------------------------------------------------------------
# loading and checks

def test_missing_library_names_path(tmp_path, param):
    missing = tmp_path / "nope" / "libmissing.so"
    with pytest.raises(ControllerError, match="libmissing.so") as ei:
        make(missing, param, tmp_path)
    assert str(missing) in str(ei.value)
    assert isinstance(ei.value, DisconLoadError)


def test_not_a_library(tmp_path, param):
    bogus = tmp_path / "libbogus.so"
    bogus.write_text("not an ELF file")
    with pytest.raises(DisconLoadError, match="cannot load"):
        DisconLibrary(bogus)


def test_missing_symbol(libs, tmp_path, param):
    with pytest.raises(ControllerError, match="no symbol 'DISCON'") as ei:
        make(libs["nosym"], param, tmp_path)
    assert str(libs["nosym"]) in str(ei.value)


def test_missing_param_file(libs, tmp_path):
    with pytest.raises(ControllerError, match="parameter file not found"):
        make(libs["counter"], tmp_path / "absent.in", tmp_path)


@pytest.mark.parametrize("dt_c, dt_s", [(0.015, 0.01), (0.0, 0.01), (-0.01, 0.01), (0.01, 0.0),
                                        (0.005, 0.01), (float("nan"), 0.01)])
def test_controller_interval_must_be_multiple(libs, tmp_path, param, dt_c, dt_s):
    with pytest.raises(ControllerError, match="dt_"):
        make(libs["counter"], param, tmp_path, dt_controller=dt_c, dt_sim=dt_s)


def test_nint_is_fortran_rounding():
    assert [nint(x) for x in (0.5, 1.5, 2.5, -0.5, 1.4, -1.6, 0.0)] == [1, 2, 3, -1, 1, -2, 0]


def test_controller_interval_ok():
    assert check_controller_interval(0.01, 0.01) == 1
    assert check_controller_interval(0.05, 0.01) == 5
    assert check_controller_interval(0.03, 0.01) == 3  # 0.03 / 0.01 = 2.9999999999999996


def test_extra_records_validation(libs, tmp_path, param):
    with pytest.raises(ControllerError, match="not a setting"):
        make(libs["counter"], param, tmp_path, extra_records={20: 1.0})
    with pytest.raises(ControllerError, match="not in the wtsim record table"):
        make(libs["counter"], param, tmp_path, extra_records={52: 1.0})
    with pytest.raises(ControllerError, match="must be 0 or 1"):
        make(libs["counter"], param, tmp_path, extra_records={28: 2})


# ------------------------------------------------------------------------------------
# calls, mapping, checks

def test_counter_values_timing_and_trace(libs, tmp_path, param):
    c = make(libs["counter"], param, tmp_path, trace=True)
    copy = c.library.loaded_path
    assert copy.is_file() and copy != libs["counter"]
    m = meas_vector(gen_speed_rad_s=100.0, blade_pitch_rad=(0.2, 0.3, 0.4))
    cmd = c.start(0.0, m)
    assert cmd.shape == (N_CMD,) and cmd.dtype == np.float64
    assert cmd[CMD["gen_torque_demand_n_m"]][0] == pytest.approx(200.0)
    # collective (record 28 = 0): record 45 = record 4 + 0.1 to every blade
    assert cmd[CMD["pitch_demand_rad"]] == pytest.approx([0.3, 0.3, 0.3], abs=1e-6)
    assert cmd[CMD["gen_contactor"]][0] == 1.0  # host sends 1 (ServoDyn GenState init)
    assert cmd[CMD["shaft_brake"]][0] == 0.0
    for k in range(1, 5):
        cmd = c.step(0.01 * k, meas_vector(gen_speed_rad_s=100.0 + k))
        assert cmd[CMD["gen_torque_demand_n_m"]][0] == pytest.approx(2 * (100.0 + k), rel=1e-6)
        assert cmd[CMD["yaw_rate_demand_rad_s"]][0] == k + 1  # call counter
    out = np.full(N_CMD, np.nan)
    assert c.step(0.05, m, out=out) is out
    assert c.call_count == 6
    assert c.library.symbol("n_calls_made")() == 6
    assert c.call_time_s > 0.0 and c.call_time_ns > 0
    c.finish(0.06, m)
    c.finish(0.07, m)  # second final call: no-op
    assert c.call_count == 7
    assert [s for _, s, _ in c.trace] == [0, 1, 1, 1, 1, 1, -1]
    assert [t for t, _, _ in c.trace][:2] == [0.0, 0.01]
    with pytest.raises(ControllerError, match="after the final call"):
        c.step(0.08, m)
    c.close()
    c.close()
    assert not copy.exists()
    assert not c.library.loaded


def test_individual_pitch(libs, tmp_path, param):
    with make(libs["counter"], param, tmp_path, individual_pitch=True) as c:
        cmd = c.start(0.0, meas_vector(blade_pitch_rad=(0.2, 0.3, 0.4)))
        assert c.swap[swap.index("pitch_control_mode")] == 1.0
        assert cmd[CMD["pitch_demand_rad"]] == pytest.approx([0.3, 0.4, 0.5], abs=1e-6)
    with make(libs["counter"], param, tmp_path, extra_records={28: 1}) as c:
        cmd = c.start(0.0, meas_vector(blade_pitch_rad=(0.2, 0.3, 0.4)))
        assert cmd[CMD["pitch_demand_rad"]] == pytest.approx([0.3, 0.4, 0.5], abs=1e-6)


def test_instances_are_isolated(libs, tmp_path, param):
    a = make(libs["counter"], param, tmp_path / "a")
    b = make(libs["counter"], param, tmp_path / "b")
    try:
        m = meas_vector(gen_speed_rad_s=50.0)
        a.start(0.0, m)
        b.start(0.0, m)
        for k in range(1, 6):
            cmd_a = a.step(0.01 * k, m)
        cmd_b = b.step(0.01, m)
        assert a.library.symbol("n_calls_made")() == 6
        assert b.library.symbol("n_calls_made")() == 2
        assert cmd_a[CMD["yaw_rate_demand_rad_s"]][0] == 6.0
        assert cmd_b[CMD["yaw_rate_demand_rad_s"]][0] == 2.0
        assert a.library.loaded_path != b.library.loaded_path
    finally:
        a.close()
        b.close()


def test_every_measurement_reaches_its_record(libs, tmp_path):
    records = [swap.number(r) for s in MEASUREMENTS for r in MEASUREMENT_RECORDS[quantity(s.name)]]
    param = tmp_path / "mirror.in"
    param.write_text(" ".join(str(r) for r in records) + "\n")
    m = np.arange(1.0, N_MEAS + 1.0) * 1.5  # distinct, exactly representable in float32
    with make(libs["mirror"], param, tmp_path, extra_records={"min_pitch": 0.01, 7: 1.5}) as c:
        cmd = c.start(0.0, m)
        # each element of the measurement vector came back from the record it was mapped to
        np.testing.assert_array_equal(c.log_values(), m)
        assert c.log_channels == [(f"rec{r}", "-") for r in records]
        cmd = c.step(0.01, m * 2)
        np.testing.assert_array_equal(c.log_values(), m * 2)
        pitch = (m * 2)[measurement_slice("blade_pitch_rad")]
        assert cmd[CMD["gen_torque_demand_n_m"]][0] == (m * 2)[measurement_slice("gen_speed_rad_s")][0]
        assert cmd[CMD["pitch_demand_rad"]] == pytest.approx([pitch[0] + 0.5] * 3)
        assert cmd[CMD["yaw_rate_demand_rad_s"]][0] == (m * 2)[measurement_slice("yaw_error_rad")][0]
        # the constants as OpenFAST sends them
        s = c.swap
        assert s[swap.index("communication_interval")] == np.float32(0.01)
        assert s[swap.index("current_time")] == np.float32(0.01)
        assert s[swap.index("n_blades")] == 3
        assert s[swap.index("max_log_channels")] == 300
        assert s[swap.index("log_start_record")] == 165
        assert s[swap.index("platform_motion_start_record")] == 1001
        assert s[swap.index("swap_size")] == 3300
        assert s[swap.index("pitch_control_mode")] == 0
        assert s[swap.index("yaw_control_mode")] == 0
        assert s[swap.index("pitch_actuator_type")] == 0
        assert s[swap.index("min_pitch")] == np.float32(0.01)
        assert s[swap.index("max_pitch")] == np.float32(1.5)
        # previous pitch demand of blade 1 (ServoDyn record 11)
        assert s[swap.index("current_pitch_demand")] == np.float32(m[measurement_slice("blade_pitch_rad")][0] + 0.5)
        # the strings: absolute, NUL-terminated, lengths in records 49-51 and 64
        warning = c.messages[0]
        assert f"infile={param}|" in warning
        assert f"outname={tmp_path / 'out' / 'wtsim'}.SrvD|" in warning
        assert f"r50={len(str(param)) + 1}|" in warning
        assert f"r51={len(str(tmp_path / 'out' / 'wtsim') + '.SrvD') + 1}|" in warning
        assert "r49=1025|" in warning and "r64=12601" in warning


def test_individual_pitch_mapping(libs, tmp_path):
    param = tmp_path / "mirror.in"
    param.write_text("4 33 34\n")
    with make(libs["mirror"], param, tmp_path, individual_pitch=True) as c:
        cmd = c.start(0.0, meas_vector(blade_pitch_rad=(0.25, 0.5, 0.75)))
        assert cmd[CMD["pitch_demand_rad"]] == pytest.approx([1.25, 1.5, 1.75])


def test_two_blades_leave_third_records_zero(libs, tmp_path):
    param = tmp_path / "mirror.in"
    param.write_text("4 33 34 30 31 32 61\n")
    with make(libs["mirror"], param, tmp_path, n_blades=2, individual_pitch=True) as c:
        cmd = c.start(0.0, meas_vector(blade_pitch_rad=(0.25, 0.5, 0.75), blade_root_moop_n_m=(1.0, 2.0, 3.0)))
        np.testing.assert_array_equal(c.log_values(), [0.25, 0.5, 0.0, 1.0, 2.0, 0.0, 2.0])
        assert cmd[CMD["pitch_demand_rad"]] == pytest.approx([1.25, 1.5, 1.25])


def test_failure_carries_controller_message(libs, tmp_path, param):
    c = make(libs["failing"], param, tmp_path)
    m = meas_vector()
    c.start(0.0, m)
    for k in range(1, 5):
        c.step(0.01 * k, m)
    with pytest.raises(DisconFailure, match=r"test failure at t=0\.050") as ei:
        c.step(0.05, m)
    err = ei.value
    assert isinstance(err, ControllerError)
    assert err.message == "test failure at t=0.050"
    assert err.status == 1 and err.time_s == pytest.approx(0.05)
    c.close()  # the final call fails too: recorded, not raised
    assert "final call failed" in c.messages[-1]
    c.close()


@pytest.mark.parametrize("record, value, problem", [
    (55, 1.0, "pitch override"),
    (56, 1.0, "torque override"),
    (65, 301.0, "logging values"),
    (35, 2.0, "contactor"),
    (36, 5.0, "shaft brake"),
    (102, 3.0, "yaw control flag"),
])
def test_host_side_checks(libs, tmp_path, record, value, problem):
    param = tmp_path / "setrec.in"
    param.write_text(f"{record} {value}\n")
    with make(libs["setrec"], param, tmp_path) as c:
        with pytest.raises(DisconProtocolError, match=problem) as ei:
            c.start(0.0, meas_vector())
        assert f"avrSWAP({record})" in str(ei.value)


@pytest.mark.parametrize("record, value", [(36, 16.0), (36, 1.0), (102, 4.0), (35, 0.0), (65, 300.0)])
def test_host_side_checks_accept_valid(libs, tmp_path, record, value):
    param = tmp_path / "setrec.in"
    param.write_text(f"{record} {value}\n107 12345\n")
    with make(libs["setrec"], param, tmp_path) as c:
        cmd = c.start(0.0, meas_vector())
        cmd = c.step(0.01, meas_vector())
        if record == 36:
            assert cmd[CMD["shaft_brake"]][0] == value
            assert c.brake_torque_demand_n_m == (12345.0 if value == 16 else 0.0)
        if record == 35:
            assert cmd[CMD["gen_contactor"]][0] == 0.0
            assert c.swap[swap.index("gen_contactor")] == 0.0  # sent back as the DLL left it


def test_lifecycle_errors(libs, tmp_path, param):
    c = make(libs["counter"], param, tmp_path)
    with pytest.raises(ControllerError, match="before start"):
        c.step(0.0, meas_vector())
    with pytest.raises(ValueError, match="shape"):
        c.start(0.0, np.zeros(N_MEAS - 1))
    c.start(0.0, meas_vector())
    with pytest.raises(ControllerError, match="already started"):
        c.start(0.0, meas_vector())
    c.close()
    assert c.call_count == 2  # start + the final call made by close()


def test_redirect_fd_stdout(libs, tmp_path, param, capfd):
    log = tmp_path / "logs" / "controller.log"
    with make(libs["printer"], param, tmp_path) as c:
        with redirect_fd_stdout(log):
            c.start(0.0, meas_vector())
            c.step(0.25, meas_vector())
        os.write(1, b"after\n")
        with pytest.raises(RuntimeError):
            with redirect_fd_stdout(log):
                c.step(0.5, meas_vector())
                raise RuntimeError("boom")
        os.write(1, b"restored\n")
        c.finish(0.75)  # outside any redirection: goes to the real stdout
        ctypes.CDLL(None).fflush(None)  # C stdio is fully buffered unless PYTHONUNBUFFERED
    text = log.read_text()
    assert "controller says t=0.00" in text and "controller says t=0.25" in text
    assert "controller says t=0.50" in text
    out = capfd.readouterr().out
    assert out.splitlines() == ["after", "restored", "controller says t=0.75"]


# ------------------------------------------------------------------------------------
# ROSCO

RATED = dict(gen_speed_rad_s=122.9, rotor_speed_rad_s=1.267, hub_wind_speed_m_s=15.0,
             blade_pitch_rad=0.17, gen_torque_n_m=43093.0, elec_power_w=5.0e6, shaft_power_w=5.3e6,
             lss_torque_n_m=43093.0 * 97.0)


@pytest.fixture(scope="module")
def rosco():
    try:
        return rosco_paths()
    except ControllerError as exc:  # pragma: no cover
        pytest.skip(str(exc))


def test_rosco_paths_and_vendored_libs(rosco):
    lib, deck = rosco
    assert lib.is_file() and deck.is_file() and deck.name == "DISCON.IN"
    dirs = vendored_lib_dirs(lib)
    assert [d.name for d in dirs] == ["rosco.libs"]


def test_prepare_rosco_param_file(rosco, tmp_path):
    _, deck = rosco
    p = prepare_rosco_param_file(deck, tmp_path / "run")
    assert p == tmp_path / "run" / "DISCON.IN"
    lines = p.read_text().splitlines()
    assert len(lines) == len(deck.read_text().splitlines())
    perf = [ln for ln in lines if "PerfFileName" in ln.split("!", 1)[-1].split()[:1]]
    assert len(perf) == 1
    value = perf[0].split("!")[0].strip().strip('"')
    assert Path(value).is_absolute() and Path(value).is_file()
    assert Path(value) == (deck.parent / "Cp_Ct_Cq.NREL5MW.txt").resolve()
    assert any(ln.startswith('"unused"') and "OL_Filename" in ln for ln in lines)


def run_rosco(lib, param, out_root, feed, n_steps=200, dt=0.01, extra_instance=None):
    c = DisconController(lib, param, dt, dt, out_root)
    cmds = [c.start(0.0, feed(0)).copy()]
    for k in range(1, n_steps + 1):
        cmds.append(c.step(k * dt, feed(k)).copy())
        if extra_instance is not None:
            extra_instance(k)
    c.finish(n_steps * dt + dt, feed(n_steps))
    c.close()
    return np.array(cmds), c


def test_rosco_rated_operation(rosco, tmp_path):
    lib, deck = rosco
    param = prepare_rosco_param_file(deck, tmp_path)
    m = meas_vector(**RATED)
    with redirect_fd_stdout(tmp_path / "rosco.log"):
        cmds, c = run_rosco(lib, param, tmp_path / "wtsim", lambda k: m)
    torque = cmds[:, CMD["gen_torque_demand_n_m"]][:, 0]
    pitch = cmds[:, CMD["pitch_demand_rad"]]
    assert np.all((torque > 30e3) & (torque < 50e3))
    assert np.all((pitch > 0.0) & (pitch < 0.5))
    assert np.all(cmds[:, CMD["gen_contactor"]] == 1.0)
    assert np.all(cmds[:, CMD["shaft_brake"]] == 0.0)
    assert c.call_count == 202 and 0.0 < c.call_time_s < 2.0
    assert "Running ROSCO" in (tmp_path / "rosco.log").read_text()
    assert (tmp_path / "wtsim.RO.dbg").is_file()
    assert not c.library.loaded_path.exists()


def test_rosco_instances_independent(rosco, tmp_path):
    lib, deck = rosco
    param = prepare_rosco_param_file(deck, tmp_path)

    def feed_x(k):
        return meas_vector(**{**RATED, "gen_speed_rad_s": 122.9 + 0.5 * np.sin(0.1 * k)})

    def feed_y(k):
        return meas_vector(**{**RATED, "gen_speed_rad_s": 110.0 + 3.0 * np.cos(0.05 * k),
                              "hub_wind_speed_m_s": 9.0, "rotor_speed_rad_s": 1.13,
                              "blade_pitch_rad": 0.0})

    with redirect_fd_stdout(tmp_path / "rosco.log"):
        other = DisconController(lib, param, 0.01, 0.01, tmp_path / "y")
        other_cmds = [other.start(0.0, feed_y(0)).copy()]

        def step_other(k):
            other_cmds.append(other.step(k * 0.01, feed_y(k)).copy())

        with_other, _ = run_rosco(lib, param, tmp_path / "x1", feed_x, n_steps=150, extra_instance=step_other)
        other.close()
        alone, _ = run_rosco(lib, param, tmp_path / "x2", feed_x, n_steps=150)
    other_cmds = np.array(other_cmds)
    np.testing.assert_array_equal(with_other, alone)
    assert not np.allclose(other_cmds[-1], with_other[-1])
    torque_y = other_cmds[:, CMD["gen_torque_demand_n_m"]][:, 0]
    assert torque_y.max() < 40e3  # 110 rad/s, 9 m/s: below rated torque (43.09 kN*m)
    assert abs(torque_y[-1] - with_other[-1, CMD["gen_torque_demand_n_m"]][0]) > 1e3


ROSCO_SUBPROCESS = r"""
import sys, numpy as np
from pathlib import Path
import scipy.linalg  # loads scipy.libs/libgfortran: same soname as ROSCO's vendored one
from wtsim.control.discon import DisconController
from wtsim.control.discon_library import prepare_rosco_param_file, redirect_fd_stdout, rosco_paths
from wtsim.control.discon_records import measurement_slice
from wtsim.control.interface import N_MEAS
run = Path(sys.argv[1])
lib, deck = rosco_paths()
param = prepare_rosco_param_file(deck, run)
m = np.zeros(N_MEAS)
m[measurement_slice("gen_speed_rad_s")] = 122.9
m[measurement_slice("rotor_speed_rad_s")] = 1.267
m[measurement_slice("hub_wind_speed_m_s")] = 15.0
with redirect_fd_stdout(run / "rosco.log"):
    with DisconController(lib, param, 0.01, 0.01, run / "wtsim") as c:
        c.start(0.0, m)
        for k in range(1, 11):
            cmd = c.step(0.01 * k, m)
print("torque", cmd[0])
"""


def test_rosco_output_stays_in_log_with_scipy_gfortran(rosco, tmp_path):
    """With another wheel's libgfortran of the same soname loaded first, ROSCO
    writes through the preloaded copy; its unit-6 buffer must be flushed into the
    log before fd 1 is restored (otherwise it appears on the terminal at exit)."""
    script = tmp_path / "run.py"
    script.write_text(ROSCO_SUBPROCESS)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    proc = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True,
                          env=env, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0].startswith("torque ")
    assert "ROSCO" not in proc.stdout and "Generator speed" not in proc.stdout
    log = (tmp_path / "rosco.log").read_text()
    assert "Running ROSCO" in log


def test_rosco_reload_cycles(rosco, tmp_path):
    """Load/unload several private copies in turn: each takes a fresh first call."""
    lib, deck = rosco
    param = prepare_rosco_param_file(deck, tmp_path)
    m = meas_vector(**RATED)
    firsts = []
    with redirect_fd_stdout(tmp_path / "rosco.log"):
        for i in range(4):
            with DisconController(lib, param, 0.01, 0.01, tmp_path / f"r{i}") as c:
                firsts.append(c.start(0.0, m).copy())
                c.step(0.01, m)
    for f in firsts[1:]:
        np.testing.assert_array_equal(f, firsts[0])


if __name__ == "__main__":  # pragma: no cover
    sys.exit(pytest.main([__file__, "-q"]))
