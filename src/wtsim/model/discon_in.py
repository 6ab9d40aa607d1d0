"""Reading a ROSCO ``DISCON.IN`` parameter file: ``value(s)  ! Key  - description`` lines.

ROSCO (``rosco/controller/src/ReadSetParameters.f90``) reads its file by key; so does
this reader.  A value is a number, a list of numbers (whitespace separated) or a
quoted string.  Used by the any-turbine derivation (``wtsim.model.from_deck``) for the
turbine's operation values (rated power and speeds, torque and pitch limits, the
performance table); the controller itself reads the file through the DISCON library.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from wtsim.errors import ConfigError


@dataclass(frozen=True)
class DisconIn:
    path: Path
    values: dict

    def number(self, key: str, default: float | None = None) -> float:
        v = self.values.get(key)
        if v is None:
            if default is not None:
                return default
            raise ConfigError(self.path, key, "expected a number; missing from the controller's parameter file")
        x = v[0] if isinstance(v, list) and v else v
        if not isinstance(x, (int, float)) or not math.isfinite(x):
            raise ConfigError(self.path, key, f"expected a finite number; got {v!r}")
        return float(x)

    def numbers(self, key: str) -> list[float]:
        v = self.values.get(key)
        if v is None:
            raise ConfigError(self.path, key, "expected numbers; missing from the controller's parameter file")
        vals = v if isinstance(v, list) else [v]
        if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in vals):
            raise ConfigError(self.path, key, f"expected finite numbers; got {v!r}")
        return [float(x) for x in vals]

    def path_value(self, key: str) -> Path | None:
        """A file named by the parameter file, relative to it (ROSCO 2.10), or None if unused."""
        v = self.values.get(key)
        if not isinstance(v, str) or v.strip().lower() in ("", "unused", "none"):
            return None
        p = Path(v)
        return (p if p.is_absolute() else self.path.parent / p).resolve()


def _value(text: str):
    text = text.strip()
    if text.startswith(('"', "'")):
        return text.strip().strip('"').strip("'")
    out = []
    for w in text.split():
        try:
            out.append(int(w))
        except ValueError:
            try:
                out.append(float(w))
            except ValueError:
                return text
    if not out:
        return None
    return out[0] if len(out) == 1 else out


def read_discon_in(path: str | Path) -> DisconIn:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(path, None, "the controller's parameter file (DISCON.IN) is not there")
    values: dict = {}
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.lstrip().startswith("!") or "!" not in line:
            continue
        value, _, comment = line.partition("!")
        words = comment.split()
        if words:
            values[words[0]] = _value(value)
    if "VS_RtPwr" not in values:
        raise ConfigError(path, "VS_RtPwr", "expected a ROSCO DISCON.IN (no VS_RtPwr entry)")
    return DisconIn(path.resolve(), values)
