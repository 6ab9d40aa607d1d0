"""Turbine loading: process file + OpenFAST deck + rotor performance table.

``--turbine`` accepts a process file, a directory holding ``process.yaml``, or the
name of a turbine shipped with wtsim (``turbines/<name>/`` in the source tree, or
under ``$WTSIM_TURBINES``).
"""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wtsim.errors import ConfigError
from wtsim.io.rotor_performance import RotorPerformance, read_rotor_performance
from wtsim.model.deck import DeckData, read_deck
from wtsim.model.process import ProcessFile, load_process_file, load_process_text, resolve_path


@dataclass(frozen=True)
class Turbine:
    process_file: Path
    process: ProcessFile
    deck: DeckData
    performance: RotorPerformance

    @property
    def base(self) -> Path:
        return self.process_file.parent

    def path(self, ref: str, key: str) -> Path:
        return resolve_path(ref, self.base, self.process_file, key)


def builtin_turbine_dirs() -> list[Path]:
    dirs = []
    env = os.environ.get("WTSIM_TURBINES")
    if env:
        dirs.append(Path(env))
    dirs.append(Path(__file__).resolve().parents[3] / "turbines")   # source checkout
    dirs.append(Path.cwd() / "turbines")
    return dirs


def find_process_file(turbine: str | Path) -> Path:
    try:
        return _find_process_file(turbine)
    except OSError as e:              # a name the file system refuses (too long, ...)
        raise ConfigError(None, "--turbine", f"expected a turbine name, a directory or a process file; got "
                          f"{str(turbine)[:80]!r} ({e.strerror or e})") from None


def _find_process_file(turbine: str | Path) -> Path:
    p = Path(turbine).expanduser()
    if p.is_file():
        return p
    if p.is_dir():
        f = p / "process.yaml"
        if not f.is_file():
            raise ConfigError(p, None, "directory has no process.yaml")
        return f
    for d in builtin_turbine_dirs():
        f = d / str(turbine) / "process.yaml"
        if f.is_file():
            return f
    known = sorted({q.parent.name for d in builtin_turbine_dirs() if d.is_dir()
                    for q in d.glob("*/process.yaml")})
    raise ConfigError(None, "--turbine", f"no turbine {str(turbine)!r}: expected a process file, "
                      f"a directory with process.yaml, or one of {known}")


def load_turbine(turbine: str | Path) -> Turbine:
    """The turbine of a process file (or its folder, or a shipped turbine's name), or of an
    OpenFAST deck (``.fst``): its process file is then derived in memory exactly as
    ``wtsim init`` writes it (:mod:`wtsim.model.from_deck`)."""
    p = Path(turbine).expanduser()
    if p.suffix.lower() == ".fst":
        from wtsim.model.from_deck import process_text

        if not p.is_file():
            raise ConfigError("--turbine", None, f"expected an OpenFAST deck; got {p} (not found)")
        pf = p.resolve()
        text, deck = process_text(pf)
        proc = load_process_text(text, pf)
    else:
        pf = find_process_file(turbine)
        proc = load_process_file(pf)
        deck = read_deck(resolve_path(proc.deck, pf.parent, pf, "deck"))
    perf = read_rotor_performance(resolve_path(proc.rotor_performance, pf.parent, pf,
                                               "rotor_performance"))
    op = proc.operation
    if op.min_gen_speed_rad_s >= op.rated_gen_speed_rad_s:
        raise ConfigError(pf, "operation.min_gen_speed_rad_s",
                          f"must be below rated_gen_speed_rad_s ({op.rated_gen_speed_rad_s})")
    if np.degrees(perf.pitch_rad.max()) < proc.pitch_actuator.min_angle_deg:
        raise ConfigError(pf, "rotor_performance", "table pitch range lies below the actuator range")
    return Turbine(pf.resolve(), proc, deck, perf)


def with_process(turbine: Turbine, section: str, **values) -> Turbine:
    """``turbine`` with fields of one process-file section replaced, validated as the file
    is (unknown keys and out-of-range values raise): e.g.
    ``with_process(tb, "aero", layout="aerodyn_nodes")``."""
    from pydantic import ValidationError

    proc = turbine.process
    sec = getattr(proc, section, None)
    if sec is None or not hasattr(sec, "model_dump"):
        raise ConfigError(turbine.process_file, section, "no such section in the process file")
    try:
        new = type(sec).model_validate(sec.model_dump() | values)
    except ValidationError as e:
        err = e.errors()[0]
        key = ".".join([section, *map(str, err["loc"])])
        raise ConfigError(turbine.process_file, key, err["msg"]) from None
    return dataclasses.replace(turbine, process=proc.model_copy(update={section: new}))
