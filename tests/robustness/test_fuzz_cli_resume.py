"""Property-based tests of the command-line options test_fuzz_cli.py leaves out: ``wtsim
test`` (its scenario paths, generated and mutated, and its options), ``wtsim view`` (run
folders with a mutated wtsim.out, ``--ui``), ``--ui HOST:PORT`` of ``run`` and ``serve``,
``--checkpoint-every`` (NaN, inf, negative, 0, huge, with every kind of controller) and
``--resume DIR`` (missing folders, folders without a checkpoint, a checkpoint truncated,
overwritten, with its entries replaced or removed, the outputs beside it damaged, a
checkpoint of another run).  The property: exit 0 or 2 (1 only for a resumed run that
stops, with its one ``error:`` line), and for 2 exactly one line ``error: <option or
file>: ...`` without a traceback.

The commands are called in-process (typer's CliRunner).  What would run scenarios, serve
a page or simulate a fresh run is replaced by a stand-in after the command's own checks
(``wtsim.session.simulate`` raises :class:`Accepted`, the page server is not bound); a
``--resume`` that passes every check really continues its (2 s, built-in controller) run."""
from __future__ import annotations

import json
import os
import shutil
import tempfile
import time
from contextlib import ExitStack
from pathlib import Path
from unittest import mock

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from fuzzing import GARBAGE, check_cli_error, fuzz, mutated_text, number_text, yaml_value
from wtsim import cli

SCRATCH = Path(tempfile.gettempdir()) / f"wtsim-fuzz-resume-{os.getpid()}"
HEAD = "turbine: nrel5mw\ncontroller: builtin\naero: rotor_effective\nduration_s: 6\nwind: {spec: '12'}\n"
SCENARIO = HEAD + "expect:\n  - no trip\n  - max(GenSpeed) < 1.2 * rated(GenSpeed)\n"


class Accepted(Exception):
    """Raised by the stand-in of ``simulate``: every check of the command passed."""


def _text(*valid):
    return st.one_of(st.sampled_from(list(valid)), st.sampled_from(GARBAGE), number_text())


UI = _text("127.0.0.1:8050", "localhost:0", "[::1]:8050", "0.0.0.0:80", ":8050", "8050", "127.0.0.1:65536",
           "127.0.0.1:-1", "host:port", "127.0.0.1:8050:1", "http://127.0.0.1:8050", "8.8.8.8:80", "[::1]",
           "127.0.0.1:", "127.0.0.1: 80", "127.0.0.1:0x50", "127.0.0.1:٨٠")
CONTROLLER = _text("builtin", "rosco", "udp://127.0.0.1:50999", "udp://h", "/no/such.fmu", "x.so:y", "garbage")


def _fake_simulate(run, out_dir, *a, **k):
    from wtsim.model.turbine import load_turbine
    load_turbine(run.turbine)                  # a bad turbine is one line, as in the real run
    raise Accepted


class _Page:
    """The page server's stand-in (the address was checked by ``parse_ui_address``)."""
    url, token = "http://127.0.0.1:0/", None

    def __init__(self, *a, **k):
        pass

    def close(self):
        pass


class _Clock:
    """``time`` for ``wtsim view``: its wait-for-Ctrl-C ends at once."""
    def __getattr__(self, name):
        return getattr(time, name)

    @staticmethod
    def sleep(s):
        raise KeyboardInterrupt


def accepted(r) -> bool:
    """The command passed its checks and reached the stand-in of the simulation."""
    return isinstance(r.exception, Accepted)


def invoke(args: list[str], codes=(0, 2)):
    r = CliRunner().invoke(cli.app, args)
    if accepted(r):
        return r
    if r.exception is not None and not isinstance(r.exception, SystemExit):
        raise AssertionError(f"wtsim {' '.join(args)!r} raised") from r.exception
    assert r.exit_code in codes, (args, r.exit_code, r.output)
    if r.exit_code == 2:
        check_cli_error(r.output)
    elif r.exit_code == 1:                      # a resumed run that stopped: its one error line
        errors = [ln for ln in r.output.splitlines() if ln.startswith("error:")]
        assert len(errors) == 1 and "Traceback" not in r.output, r.output
    return r


# ---------------------------------------------------------------- a killed run to resume

def _killed_run(out: Path, *extra: str) -> Path:
    """A 2 s built-in-controller run with checkpoints every 0.5 s, left as a SIGKILL leaves
    it: its last checkpoint (1.5 s), rows.f64, no summary.json."""
    from wtsim.io.checkpoint import Checkpointing
    with mock.patch.object(Checkpointing, "close", lambda self, status: None):
        r = CliRunner().invoke(cli.app, ["run", "--controller", "builtin", "--tmax", "2", "--no-plot",
                                         "--checkpoint-every", "0.5", "--out", str(out), *extra])
    assert r.exit_code == 0, r.output
    (out / "summary.json").unlink()
    return out


@pytest.fixture(scope="module")
def scratch():
    shutil.rmtree(SCRATCH, ignore_errors=True)
    SCRATCH.mkdir()
    (SCRATCH / "a_file").write_text("not a folder")
    (SCRATCH / "empty").mkdir()
    good = SCRATCH / "scen"
    good.mkdir()
    (good / "ok.yaml").write_text(SCENARIO)
    (SCRATCH / "noexpect.yaml").write_text(HEAD)
    (SCRATCH / "broken.yaml").write_text("turbine: [nrel5mw\n")
    cwd = os.getcwd()
    os.chdir(SCRATCH)
    try:
        yield SCRATCH
    finally:
        os.chdir(cwd)
        shutil.rmtree(SCRATCH, ignore_errors=True)


@pytest.fixture(scope="module")
def killed(scratch) -> Path:
    return _killed_run(scratch / "killed")


@pytest.fixture
def stand_ins(scratch):
    with ExitStack() as stack:
        stack.enter_context(mock.patch("wtsim.session.simulate", _fake_simulate))
        stack.enter_context(mock.patch("wtsim.ui.server.UiServer", _Page))
        stack.enter_context(mock.patch("wtsim.ui.operator.LiveOperator", lambda *a, **k: None))
        stack.enter_context(mock.patch("wtsim.post.verdicts.run_scenarios", lambda *a, **k: []))
        stack.enter_context(mock.patch("wtsim.post.verdicts.print_table", lambda *a, **k: None))
        for name in ("write_json", "write_html", "write_junit"):
            stack.enter_context(mock.patch(f"wtsim.post.verdicts.{name}", lambda results, p: Path(p)))
        yield


def _paths(scratch: Path):
    return st.sampled_from([str(scratch / "out"), str(scratch / "a_file" / "below"), "/proc/no/such",
                            str(scratch / "a_file"), str(scratch / "deep" / "er" / "x.xml"), ""])


# ---------------------------------------------------------------- wtsim test

@fuzz(30)
@given(data=st.data())
def test_wtsim_test_generated_paths_and_options(data, scratch, stand_ins):
    """Scenario paths (a good one, one without checks, broken YAML, a mutated scenario,
    folders with and without scenarios, missing paths) and the options of ``wtsim test``."""
    d = scratch
    mutated = d / "mutated.yaml"
    mutated.write_text(data.draw(mutated_text(SCENARIO, 3), "scenario"))
    choices = [str(d / "scen" / "ok.yaml"), str(d / "scen"), str(d / "noexpect.yaml"), str(d / "broken.yaml"),
               str(mutated), str(d / "empty"), str(d / "a_file"), "/no/such.yaml", ""]
    args = ["test", *data.draw(st.lists(st.sampled_from(choices), max_size=3), "paths")]
    opts = {"--suite": _text("commissioning", "acceptance"), "--turbine": _text("nrel5mw", "nosuch", "/no/p.yaml"),
            "--controller": CONTROLLER, "--junit": _paths(d), "--out": _paths(d), "--workers": number_text()}
    for n in data.draw(st.lists(st.sampled_from(sorted(opts)), max_size=3, unique=True), "options"):
        args += [n, data.draw(opts[n], n)]
    if data.draw(st.booleans(), "--list"):
        args.append("--list")
    invoke(args)


def test_wtsim_test_refusals_in_one_line(scratch, stand_ins):
    """The cases the fuzzing found: a bad --controller with --suite --list was accepted, an
    --out that cannot be made ended in a traceback."""
    r = invoke(["test", "--suite", "commissioning", "--controller", "garbage", "--list"])
    assert r.exit_code == 2 and r.output.startswith("error: --controller: expected builtin, rosco")
    r = invoke(["test", str(scratch / "scen"), "--out", str(scratch / "a_file" / "o")])
    assert r.exit_code == 2 and r.output.startswith("error: --out: expected a folder that exists or can be made")
    r = invoke(["test", "--suite", "commissioning", "--out", "/proc/no/such"])
    assert r.exit_code == 2 and "--out" in r.output


# ---------------------------------------------------------------- wtsim view, --ui

@fuzz(30)
@given(data=st.data())
def test_wtsim_view_generated_folders_and_addresses(data, scratch, killed, stand_ins):
    """``wtsim view`` of run folders whose wtsim.out is mutated, and generated ``--ui`` values."""
    folder = scratch / "viewed"
    folder.mkdir(exist_ok=True)
    original = (killed / "wtsim.out").read_text()
    (folder / "wtsim.out").write_text(data.draw(mutated_text(original, 3), "wtsim.out"))
    args = ["view", data.draw(st.sampled_from([str(killed), str(folder), str(scratch / "empty"),
                                               str(scratch / "a_file"), "/no/such/run"]), "folder")]
    if data.draw(st.booleans(), "ui"):
        args += ["--ui", data.draw(UI, "--ui")]
    if data.draw(st.booleans(), "--allow-remote"):
        args.append("--allow-remote")
    with mock.patch.object(cli, "time", _Clock()):
        invoke(args)


@fuzz(40)
@given(command=st.sampled_from(["run", "serve"]), ui=UI, remote=st.booleans())
def test_ui_address_of_run_and_serve(command, ui, remote, scratch, stand_ins):
    args = [command, "--ui", ui, "--tmax", "5", "--out", str(scratch / "ui")] + (["--allow-remote"] if remote
                                                                                 else [])
    r = invoke(args)
    if r.exit_code == 2:
        assert r.output.startswith("error: --ui: ") or "--allow-remote" in r.output, r.output


# ---------------------------------------------------------------- --checkpoint-every

@fuzz(60)
@given(every=number_text(), controller=CONTROLLER, tmax=st.sampled_from(["5", "300", "nan", "1e-3"]),
       ui=st.booleans())
def test_checkpoint_every_generated_values(every, controller, tmax, ui, scratch, stand_ins):
    args = ["run", "--checkpoint-every", every, "--controller", controller, "--tmax", tmax,
            "--out", str(scratch / "ck")] + (["--ui", "127.0.0.1:0"] if ui else [])
    r = invoke(args)
    if accepted(r):                           # a cadence inside the run, a controller that saves its state
        v = float(every)
        assert 0 < v < float(tmax) and controller in ("builtin", "rosco") and not ui, args


@pytest.mark.parametrize("every, why", [
    ("nan", "expected a finite number of simulated seconds > 0; got nan"),
    ("inf", "expected a finite number of simulated seconds > 0; got inf"),
    ("-5", "expected a finite number of simulated seconds > 0; got -5.0"),
    ("0", "expected a finite number of simulated seconds > 0; got 0.0"),
    ("1e308", "expected fewer simulated seconds than the run's 5 s (--tmax), else no checkpoint is written; "
              "got 1e+308"),
    ("5", "expected fewer simulated seconds than the run's 5 s (--tmax)")])
def test_checkpoint_every_refusals(every, why, scratch, stand_ins):
    r = invoke(["run", "--controller", "builtin", "--tmax", "5", "--checkpoint-every", every])
    assert r.exit_code == 2 and r.output.startswith(f"error: --checkpoint-every: {why}"), r.output


def test_checkpoint_every_below_the_base_step_and_with_a_udp_controller(scratch):
    r = invoke(["run", "--controller", "builtin", "--tmax", "1", "--checkpoint-every", "1e-300", "--no-plot",
                "--out", str(scratch / "tiny")])
    assert r.exit_code == 2 and r.output.strip() == ("error: --checkpoint-every: expected at least the base "
                                                     "step 0.01 s (simulated seconds between checkpoints); "
                                                     "got 1e-300")
    assert not (scratch / "tiny" / "wtsim.out").exists()
    r = invoke(["run", "--controller", "udp://127.0.0.1:50999", "--checkpoint-every", "5"])
    assert r.exit_code == 2 and "a UDP controller keeps its state in its own process" in r.output


# ---------------------------------------------------------------- --resume

CK = Path("checkpoint") / "checkpoint.npz"


def _rewrite(folder: Path, edit) -> None:
    """The checkpoint's entries changed by ``edit(meta, arrays)``, written back as a valid npz."""
    with np.load(folder / CK, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays.pop("meta")))
    edit(meta, arrays)
    np.savez(folder / CK, meta=np.array(json.dumps(meta)), **arrays)


def _copy(killed: Path, name: str) -> Path:
    d = SCRATCH / "resume" / name
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(killed, d)
    return d


META_KEYS = ["k", "t", "rows", "out_position", "out_rows", "every_s", "written", "run", "run_digest", "layout",
             "format", "layout.store", "layout.dt", "layout.controller_rate"]
ARRAY_KEYS = ["x", "sig", "scratch", "rng_keys", "rng_int", "rng_gauss"]


def _json_safe(v):
    return json.loads(json.dumps(v))          # NaN and inf stay (Python's json writes them)


@st.composite
def damage(draw):
    """One damage of a killed run's folder: (name, function of the folder)."""
    kind = draw(st.sampled_from(["bytes", "meta", "meta_del", "array", "array_del", "out", "rows", "gone"]))
    if kind == "bytes":                     # truncated, bytes overwritten, or random bytes
        ops = draw(st.lists(st.tuples(st.sampled_from(["truncate", "overwrite"]), st.integers(0, 10 ** 6),
                                      st.binary(min_size=1, max_size=16)), min_size=1, max_size=3))
        noise = draw(st.one_of(st.none(), st.binary(max_size=2000)))

        def f(d):
            b = bytearray((d / CK).read_bytes()) if noise is None else bytearray(noise)
            for op, pos, chunk in ops:
                if op == "truncate":
                    b = b[: pos % (len(b) + 1)]
                elif b:
                    i = pos % len(b)
                    b[i:i + len(chunk)] = chunk
            (d / CK).write_bytes(bytes(b))
        return "bytes", f
    if kind in ("meta", "meta_del"):
        key = draw(st.sampled_from(META_KEYS))
        value = draw(yaml_value())

        def edit(meta, arrays):
            *path, last = key.split(".")
            target = meta
            for p in path:
                target = target[p]
            if kind == "meta_del":
                target.pop(last, None)
            else:
                target[last] = _json_safe(value)
        return f"{kind} {key}", lambda d: _rewrite(d, edit)
    if kind in ("array", "array_del"):
        key = draw(st.sampled_from(ARRAY_KEYS))
        size = draw(st.integers(0, 700))
        dtype = draw(st.sampled_from(["float64", "float32", "uint32", "int64", "uint8"]))

        def edit_array(meta, arrays):
            if kind == "array_del":
                arrays.pop(key)
            else:
                arrays[key] = np.zeros(size, dtype=dtype)
        return f"{kind} {key}", lambda d: _rewrite(d, edit_array)
    if kind == "out":
        head = draw(st.integers(0, 40))
        return "out", lambda d: (d / "wtsim.out").write_text("\n".join(
            (d / "wtsim.out").read_text().splitlines()[:head]))
    if kind == "rows":
        n = draw(st.integers(0, 50000))
        return "rows", lambda d: (d / "checkpoint" / "rows.f64").write_bytes(
            (d / "checkpoint" / "rows.f64").read_bytes()[:n])
    what = draw(st.sampled_from(["checkpoint", "wtsim.out", "checkpoint/rows.f64", "everything"]))

    def gone(d):
        p = d / what
        if what == "everything":
            shutil.rmtree(d)
        elif p.is_dir():
            shutil.rmtree(p)
        else:
            p.unlink()
    return f"gone {what}", gone


@fuzz(25)
@given(dmg=damage(), options=st.lists(st.sampled_from([["--tmax", "3"], ["--seed", "4"], ["--checkpoint-every",
                                                                                      "nan"],
                                                        ["--checkpoint-every", "0.25"], ["--wind", "9"]]),
                                      max_size=1))
def test_resume_of_a_damaged_folder(dmg, options, killed):
    name, f = dmg
    d = _copy(killed, "fuzz")
    f(d)
    args = ["run", "--resume", str(d)] + [x for o in options for x in o]
    before = (d / "wtsim.out").read_bytes() if (d / "wtsim.out").is_file() else None
    r = invoke(args, codes=(0, 1, 2))
    if r.exit_code == 2 and before is not None:          # refused: the killed run's outputs untouched
        assert (d / "wtsim.out").read_bytes() == before, name


def _set(key, value):
    def edit(meta, arrays):
        *path, last = key.split(".")
        t = meta
        for p in path:
            t = t[p]
        t[last] = value
    return edit


def _array(key, value):
    def edit(meta, arrays):
        if value is None:
            arrays.pop(key)
        else:
            arrays[key] = value
    return edit


@pytest.mark.parametrize("name, damage_fn, expected", [
    ("truncated", lambda d: (d / CK).write_bytes((d / CK).read_bytes()[:100]), "checkpoint: expected a wtsim "
     "checkpoint (format 1); got"),
    ("half", lambda d: (d / CK).write_bytes((d / CK).read_bytes()[:8000]), "BadZipFile"),
    ("empty", lambda d: (d / CK).write_bytes(b""), "checkpoint: expected a wtsim checkpoint"),
    ("overwritten", lambda d: (d / CK).write_bytes((d / CK).read_bytes()[:6000] + b"\xff" * 64
                                                   + (d / CK).read_bytes()[6064:]), "checkpoint: expected a wtsim"),
    ("no k", lambda d: _rewrite(d, lambda m, a: m.pop("k")), "k = None, expected a whole number >= 1"),
    ("k text", lambda d: _rewrite(d, _set("k", "x")), "k = 'x'"),
    ("k past the end", lambda d: _rewrite(d, _set("k", 10 ** 9)), "expected a checkpoint inside the run (step "
     "1..199 at 0.01 s); got step 1000000000"),
    ("rows negative", lambda d: _rewrite(d, _set("rows", -5)), "rows = -5"),
    ("every nan", lambda d: _rewrite(d, _set("every_s", float("nan"))), "every_s = nan"),
    ("state short", lambda d: _rewrite(d, _array("x", np.zeros(3))), "array x missing or of another size"),
    ("no state", lambda d: _rewrite(d, _array("x", None)), "array x missing"),
    ("rng short", lambda d: _rewrite(d, _array("rng_keys", np.zeros(10, np.uint32))), "array rng_keys"),
    ("record not its digest", lambda d: _rewrite(d, _set("run.duration_s", 3.0)), "expected a checkpoint whose "
     "run description has its digest"),
])
def test_resume_of_a_damaged_checkpoint_is_one_line(name, damage_fn, expected, killed):
    """The cases the fuzzing found: each ended in a traceback, 'Aborted!' or (past the end)
    a run accepted without a word; now one line, exit 2, the outputs untouched."""
    d = _copy(killed, name.replace(" ", "_"))
    damage_fn(d)
    before = (d / "wtsim.out").read_bytes()
    r = invoke(["run", "--resume", str(d)])
    assert r.exit_code == 2 and r.output.startswith("error: --resume: ") and expected in r.output, r.output
    assert (d / "wtsim.out").read_bytes() == before


def test_resume_with_a_checkpoint_of_another_run(killed, scratch):
    """Another run's checkpoint (another seed) in a killed run's folder: its wtsim.out is not
    that run's; one line, exit 2, the folder untouched.  And --out, --ui with --resume."""
    other = _killed_run(scratch / "other", "--seed", "7")
    d = _copy(killed, "swapped")
    shutil.rmtree(d / "checkpoint")
    shutil.copytree(other / "checkpoint", d / "checkpoint")
    before = (d / "wtsim.out").read_bytes()
    r = invoke(["run", "--resume", str(d)])
    assert r.exit_code == 2 and "wtsim.out: header: expected the header of the run to continue" in r.output
    assert (d / "wtsim.out").read_bytes() == before
    r = invoke(["run", "--resume", str(d), "--out", str(scratch / "elsewhere")])
    assert r.exit_code == 2 and r.output.startswith("error: --out: expected no --out with --resume")
    r = invoke(["run", "--resume", str(d), "--ui", "127.0.0.1:0"])
    assert r.exit_code == 2 and r.output.startswith("error: --ui: expected no live view with --resume")
    r = invoke(["run", "--resume", str(other)])                    # the intact one resumes and completes
    assert r.exit_code == 0, r.output
    assert json.loads((other / "summary.json").read_text())["checkpoint"]["resumed_from_s"] == pytest.approx(1.5)

