"""Validation of wtsim's JUnit XML against published JUnit schemas (test helper).

The schemas are not copied into this repository: they are the XSD files that the
``pyEDAA.Reports`` package (edaa-org, Apache-2.0, pinned in the ``test`` extra and
requirements.lock) ships in ``pyEDAA/Reports/Resources/``, located through the installed
distribution's file list (the package itself is not imported):

* ``Any-JUnit.xsd``: a ``<testsuites>`` document of the common JUnit dialect, as pyEDAA
  reverse-engineered it from the producers' files (Jenkins' JUnit plugin, GitLab and GitHub
  test reporters read this dialect and publish no schema of their own; the Jenkins xunit
  plugin's junit-10.xsd ships in no Python package we found);
* ``PyTest-JUnit.xsd``: pytest's dialect (``--junitxml``, which pytest bases on the Jenkins
  xunit plugin's junit-10.xsd), the one CI servers showing Python test results read;
* ``Ant-JUnit4.xsd``: Apache Ant's JUnit report, one ``<testsuite>`` per document: each
  of wtsim's testsuites is validated on its own against it.

Validation is with lxml (libxml2's XML Schema 1.0 validator).
"""
from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

from lxml import etree

DIST = "pyEDAA.Reports"
SCHEMAS = ("Any-JUnit", "PyTest-JUnit", "Ant-JUnit4")


def schema_path(name: str) -> Path:
    dist = importlib.metadata.distribution(DIST)
    rel = f"pyEDAA/Reports/Resources/{name}.xsd"
    assert any(str(f) == rel for f in dist.files), f"{DIST} {dist.version} ships no {rel}"
    return Path(dist.locate_file(rel))


@cache
def schema(name: str) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(schema_path(name))))


def junit_errors(doc: etree._ElementTree) -> dict[str, list[str]]:
    """Per schema, the validation errors of ``doc`` (empty lists: valid)."""
    out = {}
    for name in SCHEMAS:
        if name == "Ant-JUnit4":
            errs = []
            for ts in doc.getroot().iter("testsuite"):
                s = schema(name)
                if not s.validate(etree.ElementTree(ts)):
                    errs += [f"testsuite {ts.get('name')}: {e.message} (line {e.line})" for e in s.error_log]
        else:
            s = schema(name)
            errs = [] if s.validate(doc) else [f"{e.message} (line {e.line})" for e in s.error_log]
        out[name] = errs
    return out


def assert_valid_junit(path) -> None:
    """``path`` parses as XML and validates against every schema of :data:`SCHEMAS`."""
    doc = etree.parse(str(path))
    errors = junit_errors(doc)
    assert errors == {n: [] for n in SCHEMAS}, errors
