"""The commissioning suite catches a bad controller: ROSCO with its generator-speed
low-pass filter corner x 0.1 (a DISCON.IN written into tmp_path) fails the checks named
here, while ROSCO as shipped passes the same scenarios."""
from __future__ import annotations

import re

import pytest
import yaml

from wtsim.campaign.commissioning import commissioning_cases
from wtsim.model.run import load_run
from wtsim.model.turbine import load_turbine
from wtsim.post.verdicts import run_scenarios

#: scenario -> the checks the mistuned controller fails (every other check of the
#: scenario is not asserted for it); ROSCO as shipped passes them all
CASES = {
    # the slow speed filter lets the start-up overshoot past the overspeed trip (1.23 x rated
    # measured; ROSCO as shipped: 1.13), and the tripped turbine ends at standstill
    "startup_rated_wind": {"no trip", "max(GenSpeed) < 1.15 * rated(GenSpeed)", "min(GenSpeed, 110..120) > 0"},
}


def _mistuned_discon(tb, tmp_path) -> str:
    """ROSCO's library and a copy of the turbine's DISCON.IN with F_LPFCornerFreq x 0.1 (its
    relative file names made absolute), as a LIB.so:PARAMFILE controller."""
    lib = tb.path(tb.process.rosco.library, "rosco.library")
    src = tb.path(tb.process.rosco.param_file, "rosco.param_file")
    text = src.read_text()
    m = re.search(r"^(\s*)(\S+)(\s+!\s*F_LPFCornerFreq\b)", text, re.M)
    corner = float(m.group(2))
    text = text[:m.start(2)] + f"{0.1 * corner:.6g}" + text[m.end(2):]
    text = re.sub(r'^"([^"/][^"]*)"(\s+!\s*PerfFileName)', lambda k: f'"{src.parent / k.group(1)}"{k.group(2)}',
                  text, flags=re.M)
    out = tmp_path / "DISCON_mistuned.IN"
    out.write_text(text)
    return f"{lib}:{out}"


@pytest.mark.slow
def test_mistuned_rosco_fails_the_named_checks_shipped_rosco_passes(tmp_path):
    tb = load_turbine("nrel5mw")
    mistuned = _mistuned_discon(tb, tmp_path)
    loaded = []
    for label, controller in (("shipped", "rosco"), ("mistuned", mistuned)):
        for c in commissioning_cases("nrel5mw", controller, tb):
            if c.name in CASES:
                f = tmp_path / f"{label}_{c.name}.yaml"
                f.write_text(yaml.safe_dump(c.scenario, sort_keys=False))
                loaded.append((f, load_run(f)))
    results = {r.name: r for r in run_scenarios(loaded, tmp_path / "out")}
    for name, must_fail in CASES.items():
        shipped, bad = results[f"shipped_{name}"], results[f"mistuned_{name}"]
        assert shipped.status == "completed" and bad.status == "completed", (shipped.error, bad.error)
        assert [v.check for v in shipped.verdicts if not v.passed] == [], name
        failed = {v.check for v in bad.verdicts if not v.passed}
        assert must_fail <= failed, (name, failed)
        assert must_fail <= {v.check for v in shipped.verdicts}
