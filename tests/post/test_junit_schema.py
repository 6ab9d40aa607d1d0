"""wtsim's JUnit XML validates against the JUnit schemas that pyEDAA.Reports ships
(tests/post/junit_schema.py): passed, failed and errored checks, text with XML-special
and control characters; and the validator rejects what CI servers reject."""
from __future__ import annotations

import math

from junit_schema import SCHEMAS, assert_valid_junit, junit_errors
from lxml import etree

from wtsim.post.requirements import Verdict
from wtsim.post.verdicts import ScenarioResult, write_junit


def _results():
    ok = ScenarioResult("startup", "/s/startup.yaml", "completed", None, 12.5, "/o/runs/startup", [
        Verdict("no trip", True, math.nan, "no trip", None, "no trip"),
        Verdict("max(GenSpeed) < 1.15 * rated(GenSpeed)", False, 1398.2, "< 1.15 x 1173.7 = 1350", 41.25,
                "max(GenSpeed) = 1398 at t = 41.25 s <&> \"limit\""),
    ])
    # a run that ended in error: its error text carries an ANSI escape and a NUL (a DISCON message)
    err = ScenarioResult("grid_loss", "/s/grid loss.yaml", "failed", "DISCON aviFAIL=-1: \x1b[31mbad\x00 input",
                         3.0, "/o/runs/grid_loss", [])
    return [ok, err]


def test_junit_xml_validates_against_the_shipped_schemas(tmp_path):
    path = write_junit(_results(), tmp_path / "ci" / "j.xml")
    assert_valid_junit(path)
    root = etree.parse(str(path)).getroot()
    assert (root.get("tests"), root.get("failures"), root.get("errors")) == ("3", "1", "1")
    err = root.find("testsuite[@name='grid_loss']/testcase/error")
    assert err.get("message") == "run failed: DISCON aviFAIL=-1: \\x1b[31mbad\\x00 input"
    fail = root.find("testsuite[@name='startup']/testcase/failure")
    assert fail.get("type") == "RequirementFailed" and "<&>" in fail.get("message")
    assert "measured: 1398\n" in fail.text and "at t = 41.25 s" in fail.text


def test_the_schemas_reject_malformed_junit(tmp_path):
    """The validation can fail: a testcase without its classname, a failure outside a
    testcase, a non-numeric time each break every schema that has the element."""
    good = etree.parse(str(write_junit(_results(), tmp_path / "j.xml")))
    assert junit_errors(good) == {n: [] for n in SCHEMAS}
    doc = etree.parse(str(tmp_path / "j.xml"))
    del doc.getroot().find("testsuite/testcase").attrib["classname"]
    assert all(junit_errors(doc)[n] for n in SCHEMAS)
    doc = etree.parse(str(tmp_path / "j.xml"))
    etree.SubElement(doc.getroot().find("testsuite"), "failure", message="x")
    assert all(junit_errors(doc)[n] for n in SCHEMAS)
    doc = etree.parse(str(tmp_path / "j.xml"))
    doc.getroot().find("testsuite").set("time", "12.5 s")
    assert all(junit_errors(doc)[n] for n in SCHEMAS)
