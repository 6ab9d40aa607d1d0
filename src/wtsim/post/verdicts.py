"""``wtsim test``: run scenario files with ``expect:`` checks and give their verdicts.

The scenario files (files, or folders of ``*.yaml`` / ``*.yml``) are all read and
validated first (:func:`load_scenarios`): a malformed check stops everything with one
line naming the file, the entry and its line.  The runs then go into ``OUT/runs/NAME/``
(several on a dask ``LocalCluster``, one single-threaded worker process per core, as
campaigns run: :mod:`wtsim.campaign.runner`), and each run's checks are evaluated over
its ``wtsim.out`` (:mod:`wtsim.post.requirements`).  Results:

* a table of scenario x check with the measured value, the limit and the verdict;
* ``--junit FILE``: JUnit XML, one ``testsuite`` per scenario and one ``testcase`` per
  check (``failure`` for a failed check, ``error`` for every check of a run that did not
  complete), the format CI servers (Jenkins, GitLab, GitHub actions) read;
* ``OUT/report.html``: a self-contained page with every verdict and, per failed check,
  a plot of what it compares and the channels it reads around the time it failed, with
  the limit drawn (PNG embedded, no external assets);
* ``OUT/verdicts.json``: the same as data.

A check on a channel the run's plant does not record is bad input
(:class:`wtsim.errors.ConfigError`, the file, entry and line).
"""
from __future__ import annotations

import base64
import html
import io
import json
import math
import os
import re
import socket
import time
import xml.etree.ElementTree as ET
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from wtsim.errors import ConfigError


@dataclass
class ScenarioResult:
    name: str
    file: str
    status: str                          # completed, failed, interrupted, overrun, error
    error: str | None
    wall_time_s: float
    out_dir: str
    verdicts: list = field(default_factory=list)     # requirements.Verdict
    rated: dict = field(default_factory=dict)        # the turbine's rated values (rated(X))

    @property
    def passed(self) -> bool:
        return self.status == "completed" and all(v.passed for v in self.verdicts)


def collect_files(paths) -> list[Path]:
    """The scenario files of ``paths`` (files, or folders searched for ``*.yaml``/``*.yml``)."""
    files: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted(x for x in p.rglob("*") if x.suffix in (".yaml", ".yml") and x.is_file())
            if not found:
                raise ConfigError(p, None, "expected scenario files (*.yaml) in the folder; got none")
            files += found
        elif p.is_file():
            files.append(p)
        else:
            raise ConfigError(p, None, "expected a scenario file or a folder of them; got no such path")
    return list(dict.fromkeys(f.resolve() for f in files))


def load_scenarios(files, controller: str | None = None) -> list[tuple[Path, object]]:
    """(file, validated Run) of each file; every file needs at least one check."""
    from wtsim.model.run import read_run_file, run_from_options
    out = []
    for f in files:
        run = run_from_options({"controller": controller}, read_run_file(f), f)
        if not run.expect:
            raise ConfigError(f, "expect", "expected a list of checks (e.g. '- no trip') in a scenario for "
                              "`wtsim test`; got none")
        out.append((Path(f), run))
    return out


def _names(files) -> list[str]:
    names, seen = [], set()
    for f in files:
        n = Path(f).stem
        if n in seen:
            n = f"{Path(f).parent.name}_{n}"
        k, base = 2, n
        while n in seen:
            n, k = f"{base}_{k}", k + 1
        seen.add(n)
        names.append(n)
    return names


def run_scenario(run_record: dict, out_dir: str) -> dict:
    """Run one scenario (on a worker or here); returns its status record.  A run that
    fails still leaves what it recorded in ``out_dir``."""
    from wtsim.model.run import Run
    from wtsim.session import simulate
    t0 = time.perf_counter()
    try:
        res = simulate(Run.model_validate(run_record), out_dir)
        status, error = res.status, res.summary.get("error")
    except ConfigError as e:
        status, error = "error", str(e)
    except Exception as e:  # noqa: BLE001 - the run's verdict is an error, the others go on
        status, error = "error", f"{type(e).__name__}: {e}"
    return {"status": status, "error": error, "wall_time_s": time.perf_counter() - t0}


def run_scenarios(loaded, out: Path, workers: int | None = None, progress=None) -> list[ScenarioResult]:
    """Run every (file, run) of ``loaded`` into ``out/runs/NAME`` and evaluate its checks."""
    out = Path(out)
    names = _names([f for f, _ in loaded])
    jobs = [(n, f, r, out / "runs" / n) for n, (f, r) in zip(names, loaded)]
    records: dict[str, dict] = {}
    if len(jobs) == 1:
        n, f, r, d = jobs[0]
        records[n] = run_scenario(r.record() | {"expect": list(r.expect)}, str(d))
        if progress is not None:
            progress(1, 1, n, records[n]["status"] != "completed")
    else:
        from dask.distributed import Client, LocalCluster, as_completed
        n_workers = workers or max(1, min(len(jobs), os.cpu_count() or 1))
        cluster = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")
        client = Client(cluster)
        try:
            futs = {client.submit(run_scenario, r.record() | {"expect": list(r.expect)}, str(d), pure=False,
                                  key=f"test-{n}"): n for n, f, r, d in jobs}
            for k, fut in enumerate(as_completed(futs), 1):
                n = futs[fut]
                try:
                    records[n] = fut.result()
                except Exception as e:  # noqa: BLE001 - a lost worker: the scenario's verdict is an error
                    records[n] = {"status": "error", "error": f"{type(e).__name__}: {e}", "wall_time_s": 0.0}
                if progress is not None:
                    progress(k, len(jobs), n, records[n]["status"] != "completed")
        finally:
            client.close()
            cluster.close()
    rated_cache: dict[str, dict] = {}
    results = []
    for n, f, r, d in jobs:
        rec = records[n]
        res = ScenarioResult(n, str(f), rec["status"], rec["error"], rec["wall_time_s"], str(d))
        res.verdicts = evaluate_run(f, r, d, rated_cache) if (d / "wtsim.out").is_file() else []
        res.rated = rated_cache.get(r.turbine, {})
        results.append(res)
    return results


def evaluate_run(file: Path, run, out_dir: Path, rated_cache: dict | None = None) -> list:
    """The verdicts of ``run``'s checks over its recorded ``out_dir/wtsim.out``."""
    from wtsim.io.outfile import read_out
    from wtsim.post.requirements import CheckError, RunData, expect_line, parse_check
    checks = [parse_check(t) for t in run.expect]
    rated: dict = {}
    if any(c.rated_names() for c in checks):
        cache = rated_cache if rated_cache is not None else {}
        if run.turbine not in cache:
            from wtsim.model.turbine import load_turbine
            cache[run.turbine] = rated_values(load_turbine(run.turbine))
        rated = cache[run.turbine]
    names, _, data = read_out(Path(out_dir) / "wtsim.out")
    rd = RunData.from_arrays(names, data, rated=rated, fault_times=tuple(f.at_s for f in run.faults),
                             command_times=tuple(c.at_s for c in run.commands))
    out = []
    for i, c in enumerate(checks):
        try:
            out.append(c.evaluate(rd))
        except CheckError as e:
            line = expect_line(file, i)
            raise ConfigError(file, f"expect.{i}" + (f" (line {line})" if line else ""),
                              f"{e}; got {c.text!r}") from None
    return out


def rated_values(turbine) -> dict[str, float]:
    """The turbine's rated values in wtsim.out units, for ``rated(X)``: generator and rotor
    speed [rpm], electrical power [kW], generator torque [kN-m] (rated power over rated
    speed and generator efficiency) and the rated wind speed [m/s] (the lowest wind of the
    steady operating point's region 3, bisected to 0.01 m/s)."""
    from wtsim.model.operating_point import steady_operating_point
    op, d = turbine.process.operation, turbine.deck
    rpm = 30.0 / math.pi
    lo, hi = op.cut_in_wind_m_s, op.cut_out_wind_m_s
    if steady_operating_point(turbine, hi).region != "3":
        u_r = math.nan
    else:
        while hi - lo > 0.01:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if steady_operating_point(turbine, mid).region == "3" else (mid, hi)
        u_r = hi
    return {"GenSpeed": op.rated_gen_speed_rad_s * rpm,
            "RotSpeed": op.rated_gen_speed_rad_s / d.gearbox_ratio * rpm,
            "GenPwr": op.rated_power_w * 1e-3,
            "GenTq": op.rated_power_w / (op.rated_gen_speed_rad_s * d.gen_efficiency) * 1e-3,
            "Wind1VelX": u_r}


# ---------------------------------------------------------------- outputs

def _fmt(x: float) -> str:
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "-" if x is None or np.isnan(x) else str(x)
    return f"{x:.4g}"


def print_table(results, console) -> None:
    from rich.table import Table
    tab = Table(title="wtsim test", show_lines=False)
    for col in ("scenario", "check", "measured", "limit", "verdict"):
        tab.add_column(col, overflow="fold")
    for r in results:
        if r.status != "completed":
            tab.add_row(r.name, f"(run {r.status}: {r.error})", "", "", "[bold red]ERROR[/]")
        for v in r.verdicts:
            tab.add_row(r.name, v.check, _fmt(v.measured), v.limit,
                        "[green]pass[/]" if v.passed else "[bold red]FAIL[/]")
    console.print(tab)


def counts(results) -> dict:
    n = sum(max(1, len(r.verdicts)) if r.status != "completed" else len(r.verdicts) for r in results)
    errors = sum(max(1, len(r.verdicts)) for r in results if r.status != "completed")
    failures = sum(1 for r in results if r.status == "completed" for v in r.verdicts if not v.passed)
    return {"tests": n, "failures": failures, "errors": errors}


#: characters XML 1.0 does not allow (section 2.2): C0 controls but tab, LF and CR, surrogates, U+FFFE/F
_XML_ILLEGAL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def _xml_safe(text: str) -> str:
    """``text`` with the characters XML 1.0 cannot carry written as ``\\xNN`` / ``\\uNNNN``."""
    return _XML_ILLEGAL.sub(lambda m: f"\\x{ord(m.group()):02x}" if ord(m.group()) < 256
                            else f"\\u{ord(m.group()):04x}", text)


def write_junit(results, path: Path) -> Path:
    """JUnit XML (testsuites / testsuite per scenario / testcase per check)."""
    total = counts(results)
    root = ET.Element("testsuites", name="wtsim test", tests=str(total["tests"]),
                      failures=str(total["failures"]), errors=str(total["errors"]),
                      time=f"{sum(r.wall_time_s for r in results):.3f}")
    stamp = time.strftime("%Y-%m-%dT%H:%M:%S")
    for r in results:
        c = counts([r])
        ts = ET.SubElement(root, "testsuite", name=r.name, tests=str(c["tests"]), failures=str(c["failures"]),
                           errors=str(c["errors"]), skipped="0", time=f"{r.wall_time_s:.3f}",
                           timestamp=stamp, hostname=socket.gethostname())
        ET.SubElement(ET.SubElement(ts, "properties"), "property", name="file", value=r.file)
        cases = r.verdicts or [None]
        per = r.wall_time_s / len(cases)
        for v in cases:
            name = v.check if v is not None else "run"
            tc = ET.SubElement(ts, "testcase", name=name, classname=f"wtsim.{r.name}", time=f"{per:.3f}")
            if r.status != "completed":
                e = ET.SubElement(tc, "error", message=f"run {r.status}: {r.error}", type="RunError")
                e.text = f"the run of {r.file} ended {r.status}: {r.error}"
            elif not v.passed:
                f = ET.SubElement(tc, "failure", message=f"{v.message} (measured {_fmt(v.measured)}, limit "
                                  f"{v.limit})", type="RequirementFailed")
                f.text = (f"{v.check}\nmeasured: {_fmt(v.measured)}\nlimit: {v.limit}\n"
                          f"at t = {_fmt(v.at_s)} s\n{v.message}\nrun: {r.out_dir}")
    for el in root.iter():                  # a run's error text may carry control characters
        el.attrib.update({k: _xml_safe(v) for k, v in el.attrib.items()})
        if el.text:
            el.text = _xml_safe(el.text)
    ET.indent(root)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path


def _failure_plot(r: ScenarioResult, v, run_data) -> str:
    """A PNG (base64) of what a failed check compares and the channels it reads, around
    the time it failed, with the limit drawn."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from wtsim.post.requirements import parse_check
    check = parse_check(v.check)
    t = run_data.time
    at = v.at_s if v.at_s is not None else float(t[-1])
    t0, t1 = max(float(t[0]), at - 30.0), min(float(t[-1]), at + 15.0)
    if t1 - t0 < 5.0:
        t0, t1 = float(t[0]), float(t[-1])
    sel = (t >= t0) & (t <= t1)
    panels = []
    ps = check.plot_series(run_data)
    raw = [c for c in check.channels() if c in run_data.channels]
    if ps is not None and ps[0] not in raw:
        panels.append(ps)
    for c in raw:
        lim = ps[2] if ps is not None and ps[0] == c else None
        panels.append((c, run_data.channels[c], lim))
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.2 * len(panels) + 0.6), sharex=True, squeeze=False)
    for ax, (label, y, lim) in zip(axes[:, 0], panels):
        ax.plot(t[sel], np.asarray(y)[sel], lw=1.0, label=label)
        if lim is not None:
            ax.axhline(lim, color="red", ls="--", lw=1.0, label=f"limit {lim:.4g}")
        ax.axvline(at, color="k", ls=":", lw=0.8)
        ax.set_ylabel(label, fontsize=8)
        ax.legend(loc="best", fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{r.name}: {v.check}", fontsize=9)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def write_html(results, out: Path) -> Path:
    """``out/report.html``: the verdicts, and per failed check its plot."""
    from wtsim.io.outfile import read_out
    from wtsim.post.requirements import RunData
    esc = html.escape
    tot = counts(results)
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>wtsim test</title><style>"
             "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:3px 8px;font-size:13px}.pass{color:#070}"
             ".fail{color:#b00;font-weight:bold}</style></head><body>",
             f"<h1>wtsim test</h1><p>{tot['tests']} checks, {tot['failures']} failed, {tot['errors']} errors "
             f"({time.strftime('%Y-%m-%d %H:%M:%S')})</p>",
             "<table><tr><th>scenario</th><th>check</th><th>measured</th><th>limit</th><th>verdict</th>"
             "<th>detail</th></tr>"]
    for r in results:
        if r.status != "completed":
            parts.append(f"<tr><td>{esc(r.name)}</td><td colspan=3>run {esc(r.status)}</td>"
                         f"<td class='fail'>ERROR</td><td>{esc(str(r.error))}</td></tr>")
        for k, v in enumerate(r.verdicts):
            cls, word = ("pass", "pass") if v.passed else ("fail", "FAIL")
            link = f"<a href='#{esc(r.name)}-{k}'>{esc(v.check)}</a>" if not v.passed else esc(v.check)
            parts.append(f"<tr><td>{esc(r.name)}</td><td>{link}</td><td>{_fmt(v.measured)}</td>"
                         f"<td>{esc(v.limit)}</td><td class='{cls}'>{word}</td><td>{esc(v.message)}</td></tr>")
    parts.append("</table>")
    for r in results:
        failed = [(k, v) for k, v in enumerate(r.verdicts) if not v.passed]
        if not failed:
            continue
        names, _, data = read_out(Path(r.out_dir) / "wtsim.out")
        rd = RunData.from_arrays(names, data, rated=r.rated)
        for k, v in failed:
            png = _failure_plot(r, v, rd)
            parts.append(f"<h2 id='{esc(r.name)}-{k}'>{esc(r.name)}: {esc(v.check)}</h2>"
                         f"<p>{esc(v.message)}; measured {_fmt(v.measured)}, limit {esc(v.limit)} "
                         f"(run: {esc(r.out_dir)})</p><img alt='{esc(v.check)}' src='data:image/png;base64,{png}'>")
    parts.append("</body></html>\n")
    path = Path(out) / "report.html"
    path.write_text("\n".join(parts))
    return path


def write_json(results, out: Path) -> Path:
    path = Path(out) / "verdicts.json"
    path.write_text(json.dumps([{**{k: v for k, v in asdict(r).items() if k not in ("verdicts", "rated")},
                                 "verdicts": [asdict(v) for v in r.verdicts]} for r in results],
                               indent=2, default=str) + "\n")
    return path
