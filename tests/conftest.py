"""Shared test fixtures.  Reference data lives in ../shared/reference (development
only; the product never reads it)."""
from __future__ import annotations

import csv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO.parent / "shared" / "reference"


def reference_file(name: str) -> Path:
    p = REFERENCE / name
    if not p.exists():
        pytest.fail(f"reference file missing: {p} (the repository expects ../shared beside it)")
    return p


def steady_reference() -> dict[float, dict[str, float]]:
    """openfast_nrel5mw_rosco_steady.csv: wind speed -> channel means."""
    rows = {}
    with open(reference_file("openfast_nrel5mw_rosco_steady.csv")) as f:
        for r in csv.DictReader(f):
            rows[float(r["wind_mps"])] = {k: float(v) for k, v in r.items()}
    return rows


@pytest.fixture(scope="session")
def nrel5mw():
    from wtsim.model.turbine import load_turbine
    return load_turbine("nrel5mw")


@pytest.fixture(scope="session")
def nrel5mw_aerodyn_nodes(nrel5mw):
    """The NREL 5-MW with the BEM on the deck's AeroDyn blade nodes (``aero: layout:
    aerodyn_nodes``): the aerodynamic discretisation of the OpenFAST reference runs."""
    from wtsim.model.turbine import with_process
    return with_process(nrel5mw, "aero", layout="aerodyn_nodes")


def make_run(**options):
    """A validated run from the flat option names of ``wtsim run`` (``tmax``, ``wind``,
    ``stats_from``, ...; :data:`wtsim.model.run.OPTIONS`), built as the command line builds it."""
    from wtsim.model.run import run_from_options
    return run_from_options(options)
