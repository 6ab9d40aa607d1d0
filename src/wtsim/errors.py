"""Typed errors.  The CLI turns :class:`ConfigError` into one clear line and exit
code 2 (no traceback); :class:`ControllerError` stops a run with the controller's
own message after the outputs recorded so far are written.  :func:`problem_text`
words a pydantic error and :func:`usage_error_text` a command-line parsing error
(click's) in wtsim's ``<key>: expected <what>; got <value>`` form."""
from __future__ import annotations


class WtsimError(Exception):
    """Base of all wtsim errors."""


class ConfigError(WtsimError):
    """Bad user input: names the file, the key and what was expected."""

    def __init__(self, file: str | None, key: str | None, problem: str) -> None:
        self.file = None if file is None else str(file)
        f = self.file
        quoted = f is not None and len(f) >= 2 and f[0] == f[-1] and f[0] in "'\""     # re-raised: as it was
        if f is not None and not quoted and (not f.strip() or f.strip() != f or ":" in f or not f.isprintable()):
            self.file = repr(f)            # a blank, padded or odd name, visible and not read as a key
        self.key = key
        self.problem = problem
        where = ": ".join(x for x in (self.file, key) if x)     # an option's error names the option
        super().__init__(f"{where}: {problem}" if where else problem)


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
    return ", ".join(f"{sym} {getattr(m, a):g}" if isinstance(getattr(m, a), float) else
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


def _param_name(param) -> str:
    """``--tmax`` for an option (its long name), ``SCENARIO`` for an argument."""
    opts = list(getattr(param, "opts", None) or [])
    longs = [o for o in opts if o.startswith("--")]
    if longs:
        return longs[0]
    if opts and opts[0].startswith("-"):
        return opts[0]
    return str(getattr(param, "name", None) or "ARGUMENT").upper()


def usage_error_text(e: BaseException) -> str:
    """One line ``<option>: expected <what>; got <value>`` for a command-line parsing error
    (typer's click ``UsageError``: a value of the wrong type, an unknown or missing option,
    a missing value, an unknown command), never click's boxed, multi-line text."""
    import re
    kinds = {c.__name__ for c in type(e).__mro__}
    msg = " ".join(str(getattr(e, "message", "") or e).split())
    param = getattr(e, "param", None)
    if "NoSuchOption" in kinds:
        close = sorted(getattr(e, "possibilities", None) or [])
        close_text = f" (did you mean {', '.join(close)}?)" if close else ""
        return f"{e.option_name}: expected an option of this command (see --help){close_text}; got an unknown option"
    if "BadOptionUsage" in kinds:
        if "requires an argument" in msg:
            return f"{e.option_name}: expected a value after the option; got none"
        return f"{e.option_name}: {msg}"
    if "MissingParameter" in kinds:
        return f"{_param_name(param) if param is not None else 'argument'}: expected a value (it is required); got none"
    if "BadParameter" in kinds:
        name = _param_name(param) if param is not None else str(getattr(e, "param_hint", None) or "value")
        cause = e.__cause__
        if cause is not None and hasattr(cause, "errors"):     # typer's pydantic coercion
            errs = cause.errors()
            if errs:
                return f"{name}: {problem_text(errs[0])}"
        return f"{name}: expected a valid value; got {msg}"
    m = re.match(r"No such command '(?P<v>.*)'", msg)
    if m or msg.startswith("Missing command"):
        ctx = getattr(e, "ctx", None)
        names = sorted(getattr(getattr(ctx, "command", None), "commands", None) or {})
        return f"COMMAND: expected one of {', '.join(names)}; got " + (repr(m.group("v")) if m else "none")
    m = re.match(r"Got unexpected extra argument(?:\(s\)|s)? \((?P<v>.*)\)", msg)
    if m:
        return f"ARGUMENTS: expected no further arguments; got {m.group('v')!r}"
    return msg
