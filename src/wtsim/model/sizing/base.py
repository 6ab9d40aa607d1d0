"""The sized value, its sections, and their two renderings: plain values and commented YAML.

A *section* is a mapping of keys to :class:`Sized` leaves, nested sections or lists of
sections (the sensor channels).  Every leaf carries the note of where its value comes
from -- a report equation or example, a scaling law with its exponent and anchor, a
catalogue class, an assumption -- so that a generated process file explains itself.

* :func:`plain` gives the values only (Python floats, ints, bools, strings, lists),
  ready for the pydantic schemas of :mod:`wtsim.devices.params` and
  :mod:`wtsim.dynamics.electric.dfig_params`.
* :func:`render_yaml` writes the sections as YAML with each note as the end-of-line
  comment of its value.

Numbers are rounded to six significant digits when a :class:`Sized` is made (an
engineering value needs no more), so that the YAML, written with ``%.6g``, reads
back to exactly the values :func:`plain` gives; a value taken over from the deck
unchanged (:func:`given`) keeps ten digits.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from typing import Any, Union

DIGITS = 6
GIVEN_DIGITS = 10


def round_sig(x: float, digits: int = DIGITS) -> float:
    """``x`` rounded to ``digits`` significant digits (a plain Python float)."""
    x = float(x)
    if x == 0.0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits}g}")


def _normal(v: Any, digits: int = DIGITS) -> Any:
    """A leaf value as a plain Python scalar (numpy scalars converted, floats rounded)."""
    if isinstance(v, (list, tuple)):
        return tuple(_normal(x, digits) for x in v)
    if v is None or isinstance(v, (bool, str)):
        return v
    if hasattr(v, "item") and not isinstance(v, (int, float)):      # numpy scalar
        v = v.item()
    if isinstance(v, bool):
        return v
    if isinstance(v, int):
        return int(v)
    if isinstance(v, float):
        return round_sig(v, digits)
    raise TypeError(f"a sized value must be a number, bool, string or tuple of them, got {type(v).__name__}")


@dataclass(frozen=True)
class Sized:
    """One sized leaf: its value and a short note on where it comes from."""

    value: Any
    note: str
    digits: int = field(default=DIGITS, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "value", _normal(self.value, self.digits))
        if not isinstance(self.note, str) or not self.note.strip():
            raise ValueError(f"a sized value needs a note (value {self.value!r})")

    @property
    def v(self) -> Any:
        return self.value


def given(value: Any, note: str) -> Sized:
    """A value taken over unchanged from the rated data (kept to ten digits)."""
    return Sized(value, note, GIVEN_DIGITS)


class Group(dict):
    """A nested section (a ``dict`` of leaves and sections) with an optional note for
    its key line (e.g. the report equations of the device)."""

    def __init__(self, note: str = "", /, **items):
        super().__init__(**items)
        self.note = note


Section = Union[Group, dict]


def plain(section: Any) -> Any:
    """Values only, for the pydantic schemas (tuples become lists)."""
    if isinstance(section, Sized):
        v = section.value
        return list(v) if isinstance(v, tuple) else v
    if isinstance(section, dict):
        return {k: plain(v) for k, v in section.items()}
    if isinstance(section, (list, tuple)):
        return [plain(x) for x in section]
    if section is None:
        return None
    raise TypeError(f"not a section or sized value: {section!r}")


def leaves(section: Any, prefix: str = ""):
    """``(dotted key, Sized)`` for every leaf of a section (list items as ``key.i``)."""
    if isinstance(section, Sized):
        yield prefix, section
    elif isinstance(section, dict):
        for k, v in section.items():
            yield from leaves(v, f"{prefix}.{k}" if prefix else str(k))
    elif isinstance(section, (list, tuple)):
        for i, v in enumerate(section):
            yield from leaves(v, f"{prefix}.{i}")


# --------------------------------------------------------------------------- YAML

_PLAIN_STR = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-/]*")
_YAML_WORDS = {"true", "false", "yes", "no", "on", "off", "null", "none", "y", "n", "~"}
COMMENT_COLUMN = 48


def format_number(v: float, digits: int = DIGITS) -> str:
    """``%.6g`` that YAML 1.1 (PyYAML) reads back as the same float: a float always
    has a dot, also in its exponent form (``5.0e+06``, not ``5e+06``)."""
    if math.isnan(v) or math.isinf(v):
        raise ValueError(f"cannot write {v} into a process file")
    s = f"{v:.{digits}g}"
    mant, e, exp = s.partition("e")
    if "." not in mant:
        mant += ".0"
    return mant + (e + exp if e else "")


def format_scalar(v: Any, digits: int = DIGITS) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return format_number(v, digits)
    if v is None:
        return "null"
    if isinstance(v, str):
        if _PLAIN_STR.fullmatch(v) and v.lower() not in _YAML_WORDS:
            return v
        return json.dumps(v)
    if isinstance(v, tuple):
        return "[" + ", ".join(format_scalar(x, digits) for x in v) + "]"
    raise TypeError(f"cannot write {v!r}")


def _comment(text: str, note: str) -> str:
    note = " ".join(note.split())
    return f"{text.ljust(COMMENT_COLUMN - 1)} # {note}" if note else text


def _render(section: dict, indent: int, out: list[str], first_prefix: str | None = None) -> None:
    pad = " " * indent
    for i, (k, v) in enumerate(section.items()):
        lead = first_prefix if (first_prefix is not None and i == 0) else pad
        if isinstance(v, Sized):
            out.append(_comment(f"{lead}{k}: {format_scalar(v.value, v.digits)}", v.note))
        elif isinstance(v, dict):
            out.append(_comment(f"{lead}{k}:", getattr(v, "note", "")))
            _render(v, indent + 2, out)
        elif isinstance(v, (list, tuple)):
            out.append(f"{lead}{k}:")
            for item in v:
                if not isinstance(item, dict) or not item:
                    raise TypeError(f"{k}: a list in a section holds sections")
                _render(item, indent + 4, out, first_prefix=" " * (indent + 2) + "- ")
        elif v is None:
            continue
        else:
            raise TypeError(f"{k}: not a sized value or a section: {v!r}")


def render_yaml(sections: dict[str, Any], header: str = "") -> str:
    """The sections as YAML, each value with its note as an end-of-line comment.

    ``sections``: top-level key -> section (``None`` sections are left out);
    ``header``: text written first as ``#`` comment lines.  The result parses with
    ``yaml.safe_load`` to :func:`plain` of the sections."""
    out = [f"# {line}".rstrip() for line in header.splitlines()] if header else []
    for name, sec in sections.items():
        if sec is None:
            continue
        if out:
            out.append("")
        if isinstance(sec, Sized):
            out.append(_comment(f"{name}: {format_scalar(sec.value, sec.digits)}", sec.note))
            continue
        out.append(_comment(f"{name}:", getattr(sec, "note", "")))
        _render(sec, 2, out)
    return "\n".join(out) + "\n"
