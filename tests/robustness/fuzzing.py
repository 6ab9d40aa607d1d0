"""Shared pieces of the property-based robustness tests (hypothesis): the one-line error
property, value strategies for options and files, and text/byte mutations of a file.

The property of every input the user gives (an option, a file): the input is accepted,
or it is refused with one line ``error: <file or option>: ...`` that never carries a
traceback nor pydantic's own wording."""
from __future__ import annotations

import math
import re

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

#: the profile of every robustness property: bounded, no deadline (2 busy cores)
FUZZ = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                                  HealthCheck.data_too_large, HealthCheck.filter_too_much])


def fuzz(n: int):
    """``@settings`` of a property with ``n`` examples."""
    return settings(max_examples=n, derandomize=False, **FUZZ)


#: words of pydantic's or Python's own error output that must never reach the user
FOREIGN = ("Traceback", "Input should", "validation error", "errors.pydantic.dev", "pydantic", "For further "
           "information", "Value error,", "Usage:", "Try '")


def check_one_line(text: str, prefix: str = "") -> str:
    """``text`` is one line (``prefix`` + something), without foreign wording; returns it."""
    text = text.strip()
    lines = text.splitlines()
    assert len(lines) == 1, f"expected one line, got {len(lines)}:\n{text}"
    assert text.startswith(prefix) and len(text) > len(prefix), text
    for w in FOREIGN:
        assert w not in text, f"{w!r} in {text!r}"
    return text


#: the shape of the CLI's one line: ``error: <option, argument or file>: <problem>``
ERROR_LINE = re.compile(r"^error: (--[a-z][a-z-]*|[A-Z]+|'[^']*'|\"[^\"]*\"|[^:\s'\"][^:]*): \S")


def check_cli_error(output: str) -> str:
    line = check_one_line(output, "error: ")
    assert ERROR_LINE.match(line), line
    return line


# ---------------------------------------------------------------- values

SPECIAL_NUMBERS = ["nan", "NaN", "inf", "-inf", "+inf", "1e308", "-1e308", "1e999", "-0", "0", "-1", "-5",
                   "1e-320", "4294967296", "99999999999999999999999", "3.5", "-400", "1e6", "0x10", "1_000"]
GARBAGE = ["", " ", "abc", "nan nan", "1,2", "@", ":", "::", "-", "--", "1e", "∞", "\t", "null", "None",
           "true", "[]", "{}", "step:", "step:8,", "@5", "%s", "${x}", "../../etc/passwd", "a" * 300]


def number_text():
    """Text a user might type for a number: special values, finite floats, integers, garbage."""
    return st.one_of(st.sampled_from(SPECIAL_NUMBERS),
                     st.floats(allow_nan=True, allow_infinity=True).map(repr),
                     st.integers(min_value=-2 ** 70, max_value=2 ** 70).map(str),
                     st.sampled_from(GARBAGE),
                     st.text(alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
                             max_size=12))


def yaml_value():
    """A value to put where a file expects something else."""
    weird = st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, -1.0, 0.0, -1e-300, 2 ** 63,
                             -2 ** 63, True, False, None, "", "garbage", "nan", ".inf", [], {}, [1, "a"],
                             {"x": 1}])
    deep = st.integers(1, 60).map(lambda n: _nest(n))
    return st.one_of(weird, st.floats(), st.integers(), st.text(max_size=20), deep)


def _nest(n: int):
    v: object = 1.0
    for i in range(n):
        v = {"k": v} if i % 2 else [v]
    return v


# ---------------------------------------------------------------- mutations of a file

def _mutate_lines(lines: list[str], ops) -> list[str]:
    out = list(lines)
    for kind, pos, arg in ops:
        if not out:
            out = [arg]
            continue
        i = pos % len(out)
        if kind == "truncate":
            out = out[:i]
        elif kind == "delete":
            del out[i]
        elif kind == "duplicate":
            out.insert(i, out[i])
        elif kind == "insert":
            out.insert(i, arg)
        elif kind == "token":                      # one number (or word) of a line replaced
            toks = out[i].split()
            if toks:
                toks[len(arg) % len(toks)] = arg
                out[i] = " ".join(toks)
        elif kind == "cut":                        # a line cut in the middle
            out[i] = out[i][: len(out[i]) * (len(arg) % 4) // 4]
    return out


def mutated_text(original: str, max_ops: int = 3):
    """A strategy of ``original`` with 1..max_ops line mutations: truncation, deleted,
    duplicated or inserted lines, a token replaced by NaN/inf/huge/garbage, a cut line."""
    op = st.tuples(st.sampled_from(["truncate", "delete", "duplicate", "insert", "token", "token", "token",
                                    "cut"]),
                   st.integers(0, 10 ** 6),
                   st.one_of(st.sampled_from(SPECIAL_NUMBERS + GARBAGE), st.text(max_size=30)))
    lines = original.splitlines()
    return st.lists(op, min_size=1, max_size=max_ops).map(lambda ops: "\n".join(_mutate_lines(lines, ops)) + "\n")


def mutated_bytes(original: bytes):
    """A strategy of ``original`` truncated, with bytes overwritten (header fields too), or
    random bytes."""
    def apply(ops):
        b = bytearray(original)
        for kind, pos, chunk in ops:
            if kind == "truncate":
                b = b[: pos % (len(b) + 1)]
            elif kind == "overwrite" and b:
                i = pos % len(b)
                b[i:i + len(chunk)] = chunk
            elif kind == "header" and len(b) > 4:   # the first 64 bytes: counts, steps, scales
                i = pos % min(64, len(b) - 4)
                b[i:i + 4] = chunk[:4].ljust(4, b"\xff")
        return bytes(b)

    op = st.tuples(st.sampled_from(["truncate", "overwrite", "header", "header"]), st.integers(0, 10 ** 7),
                   st.one_of(st.binary(min_size=1, max_size=16),
                             st.sampled_from([b"\x00\x00\xc0\x7f", b"\x00\x00\x80\x7f", b"\xff\xff\xff\x7f",
                                              b"\x00\x00\x00\x80", b"\x00\x00\x00\x00"])))
    return st.one_of(st.lists(op, min_size=1, max_size=3).map(apply), st.binary(max_size=2000))
