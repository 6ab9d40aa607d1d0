"""Typed errors.  The CLI turns :class:`ConfigError` into one clear line and exit
code 2 (no traceback); :class:`ControllerError` stops a run with the controller's
own message after the outputs recorded so far are written."""
from __future__ import annotations


class WtsimError(Exception):
    """Base of all wtsim errors."""


class ConfigError(WtsimError):
    """Bad user input: names the file, the key and what was expected."""

    def __init__(self, file: str | None, key: str | None, problem: str) -> None:
        self.file = None if file is None else str(file)
        self.key = key
        self.problem = problem
        where = self.file or "<input>"
        if key:
            where += f": {key}"
        super().__init__(f"{where}: {problem}")


class WiringError(WtsimError):
    """The block diagram cannot be built (unconnected, doubly driven, algebraic loop)."""


class ControllerError(WtsimError):
    """The external controller could not be loaded or reported a failure."""


#: what a value of each pydantic error type should have been, in wtsim's words
_EXPECTED = {
    "float_parsing": "a number", "float_type": "a number", "int_parsing": "an integer",
    "int_type": "an integer", "int_from_float": "an integer", "bool_parsing": "true or false",
    "bool_type": "true or false", "string_type": "text", "finite_number": "a finite number",
    "tuple_type": "a list", "list_type": "a list", "model_type": "a mapping of keys",
    "dict_type": "a mapping of keys", "model_attributes_type": "a mapping of keys",
    "none_required": "nothing (null)",
}
_BOUND_TYPES = ("greater_than", "greater_than_equal", "less_than", "less_than_equal", "finite_number")


def bounds_text(field) -> str:
    """The bounds of a declared field (``Field(gt=0, le=1e6)``) as ``> 0, <= 1e+06``."""
    if field is None:
        return ""
    return ", ".join(f"{sym} {getattr(m, a):g}" if isinstance(getattr(m, a), (int, float)) else
                     f"{sym} {getattr(m, a)}" for m in field.metadata
                     for a, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")) if hasattr(m, a))


def problem_text(err: dict, field=None) -> str:
    """``expected <what> (<description>); got <value>`` for one pydantic error (a dict of
    ``ValidationError.errors()``) on the declared ``field`` (its FieldInfo, if known): the
    field's own bounds and description, never pydantic's wording."""
    kind = err.get("type", "")
    got = err.get("input")
    tail = "" if isinstance(got, dict) else f"; got {got!r}"
    if kind == "value_error":        # our own validators' messages: the value only when they lack it
        msg = err["msg"].removeprefix("Value error, ")
        return msg if repr(got) in msg or str(got) in msg else msg + tail
    if kind == "missing":
        return "required key is missing"
    if kind == "literal_error":
        expected = "one of " + str(err.get("ctx", {}).get("expected", "")).replace("'", "")
    elif kind in _BOUND_TYPES:
        b = bounds_text(field)
        expected = ", ".join(x for x in ("a finite number" if kind == "finite_number" else "", b) if x)
        if not expected:
            ctx = err.get("ctx", {})
            expected = ", ".join(f"{sym} {ctx[a]}" for a, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"),
                                                                   ("le", "<=")) if a in ctx)
    else:
        expected = _EXPECTED.get(kind) or err.get("msg", kind).lower()
    if field is not None and getattr(field, "description", None):
        expected += f" ({field.description})"
    return f"expected {expected}{tail}"
