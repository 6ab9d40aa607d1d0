"""OpenFAST-format text time-series output (``.out``) writer and reader.

Layout (OpenFAST ``FAST_Subs.f90``, ``WrOutputLine``/header code; openfast_io
``FAST_output_reader.load_ascii_output`` with ``headerLines=8``):

====  ===========================================================================
line  content
====  ===========================================================================
1     blank
2     ``Predictions were generated on DD-Mon-YYYY at HH:MM:SS using wtsim <ver>``
      (a simulation run: ``... generated for run <digest> using ...``)
3     `` linked with numpy <ver>, Python <ver>``
4     blank
5     ``Description from the FAST input file: <description>`` (openfast_io stores
      the whole stripped line as ``info['description']``)
6     blank
7     channel names, tab separated
8     units in parentheses, tab separated, e.g. ``(s)``
9...  data rows, tab separated
====  ===========================================================================

openfast_io splits lines 7 and 8 and the data rows on any whitespace, so channel
names and units must not contain whitespace (checked here).  OpenFAST's default
number format ``ES10.3E2`` keeps 4 significant digits, too coarse for analysis;
this writer uses ``%.7g`` (about single precision) for channels and ``%.10g`` for
a leading ``Time`` column so that small time steps stay resolved over long runs.

Every :meth:`OutFileWriter.append` writes whole lines and flushes them to the
operating system, so a run that is interrupted (exception, Ctrl-C, crash of the
Python process) leaves a file that openfast_io can still read up to the last
appended row.  :meth:`OutFileWriter.flush` additionally ``fsync``s the file.
"""
from __future__ import annotations

import os
import platform
import time
from pathlib import Path
from types import TracebackType
from typing import Sequence

import numpy as np

from wtsim import __version__
from wtsim.errors import ConfigError

__all__ = ["OutFileWriter", "read_out", "DEFAULT_FMT", "DEFAULT_TIME_FMT"]

#: printf-style format of channel values (7 significant digits).
DEFAULT_FMT = "%.7g"
#: printf-style format of a leading ``Time`` column (10 significant digits).
DEFAULT_TIME_FMT = "%.10g"

_MONTHS = ("Jan", "Feb", "Mar", "Apr", "May", "Jun",
           "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")


def _check_token(kind: str, index: int, text: str) -> None:
    if not isinstance(text, str):
        raise ValueError(f"{kind} {index} must be a str, got {type(text).__name__}")
    if any(ch.isspace() for ch in text):
        raise ValueError(f"{kind} {index} {text!r} contains whitespace, which the "
                         "OpenFAST .out layout cannot represent")


class OutFileWriter:
    """Write a time series to an OpenFAST-format text ``.out`` file.

    The 8-line header is written (and flushed) when the writer is created.
    Rows are then added with :meth:`append`.  Use as a context manager or call
    :meth:`close` (idempotent).

    Parameters
    ----------
    path:
        Output file.  OpenFAST tools, including ``FASTOutputFile``, expect the
        extension ``.out``.
    names:
        Channel names, conventionally starting with ``Time``.
    units:
        Channel units without parentheses (e.g. ``"s"``, ``"kW"``, ``"-"``).
    description:
        Free text for header line 5 (newlines are replaced by spaces).
    fmt, time_fmt:
        printf-style number formats for the channels and for column 0 when it is
        named ``Time`` (case-insensitive).
    generated:
        What header line 2 says the predictions were generated for, in place of
        OpenFAST's date and time (``on DD-Mon-YYYY at HH:MM:SS``): a simulation run
        writes its run digest there, so that a repeated run gives the same file.
    append_at:
        ``(position, rows)``: continue an existing file (a run resumed from a checkpoint,
        :mod:`wtsim.io.checkpoint`): its header must be the one this writer would write;
        it is cut back to byte ``position`` (:attr:`position` when the checkpoint was
        taken), after ``rows`` data rows, and appended to.
    """

    def __init__(self, path: str | os.PathLike[str], names: Sequence[str],
                 units: Sequence[str], description: str = "", *,
                 fmt: str = DEFAULT_FMT, time_fmt: str = DEFAULT_TIME_FMT,
                 generated: str | None = None, append_at: tuple[int, int] | None = None) -> None:
        names = list(names)
        units = list(units)
        if not names:
            raise ValueError("at least one channel name is required")
        if len(units) != len(names):
            raise ValueError(f"{len(names)} channel names but {len(units)} units")
        for i, name in enumerate(names):
            _check_token("channel name", i, name)
            if not name:
                raise ValueError(f"channel name {i} is empty")
        for i, unit in enumerate(units):
            _check_token("unit", i, unit)
        for f in (fmt, time_fmt):
            try:
                f % 1.0
            except (TypeError, ValueError) as exc:
                raise ValueError(f"bad number format {f!r}: {exc}") from None

        self.path = Path(path)
        self.names: list[str] = names
        self.units: list[str] = units
        self.description = " ".join(str(description).split())
        self.generated = None if generated is None else " ".join(str(generated).split())
        col_fmts = [fmt] * len(names)
        if names[0].lower() == "time":
            col_fmts[0] = time_fmt
        self._line_fmt = "\t".join(col_fmts) + "\n"
        self._rows_written = 0

        if append_at is not None:
            self._continue(*append_at)
            return
        try:
            self._fh = open(self.path, "w", encoding="utf-8", newline="\n")
        except OSError as exc:
            raise ConfigError(str(self.path), None,
                              f"cannot open output file for writing: {exc.strerror or exc}") from None
        try:
            self._fh.write(self._header())
            self._fh.flush()
        except BaseException:
            self._fh.close()
            raise

    def _continue(self, position: int, rows: int) -> None:
        header = self._header().encode("utf-8")
        try:
            with open(self.path, "rb") as fh:
                head = fh.read(len(header))
                size = fh.seek(0, os.SEEK_END)
        except OSError as exc:
            raise ConfigError(str(self.path), None,
                              f"expected the output file of the run to continue; got {exc.strerror or exc}") from None
        if head != header:
            raise ConfigError(str(self.path), "header", "expected the header of the run to continue (its "
                              "channels and run digest); got another one")
        if not len(header) <= int(position) <= size:
            raise ConfigError(str(self.path), "size", f"expected at least {int(position)} bytes (the rows up "
                              f"to the checkpoint); got {size}")
        os.truncate(self.path, int(position))
        self._fh = open(self.path, "a", encoding="utf-8", newline="\n")
        self._rows_written = int(rows)

    # ------------------------------------------------------------------ header
    def _header(self) -> str:
        when = self.generated
        if when is None:
            now = time.localtime()
            date = f"{now.tm_mday:02d}-{_MONTHS[now.tm_mon - 1]}-{now.tm_year:04d}"
            when = f"on {date} at {now.tm_hour:02d}:{now.tm_min:02d}:{now.tm_sec:02d}"
        lines = [
            "",
            f"Predictions were generated {when} using wtsim {__version__}",
            f" linked with numpy {np.__version__}, Python {platform.python_version()}",
            "",
            f"Description from the FAST input file: {self.description}",
            "",
            "\t".join(self.names),
            "\t".join(f"({u})" for u in self.units),
        ]
        return "\n".join(lines) + "\n"

    # ------------------------------------------------------------- properties
    @property
    def closed(self) -> bool:
        """True once :meth:`close` has been called."""
        return self._fh.closed

    @property
    def n_channels(self) -> int:
        return len(self.names)

    @property
    def position(self) -> int:
        """Bytes written so far (header and rows), all handed to the operating system."""
        self._fh.flush()
        return self._fh.tell()

    @property
    def rows_written(self) -> int:
        """Number of data rows appended so far."""
        return self._rows_written

    # ---------------------------------------------------------------- writing
    def append(self, rows: np.ndarray) -> None:
        """Write rows (shape ``(n, n_channels)``; a 1-D array is one row) and
        flush them to the operating system."""
        if self._fh.closed:
            raise ValueError(f"{self.path}: append() on a closed OutFileWriter")
        arr = np.asarray(rows, dtype=float)
        if arr.ndim == 1:
            arr = arr.reshape(1, -1)
        if arr.ndim != 2 or arr.shape[1] != self.n_channels:
            raise ValueError(f"rows must have shape (n, {self.n_channels}), got {np.shape(rows)}")
        if arr.shape[0] == 0:
            return
        line_fmt = self._line_fmt
        text = "".join(line_fmt % tuple(r) for r in arr.tolist())
        self._fh.write(text)
        self._fh.flush()
        self._rows_written += arr.shape[0]

    def flush(self) -> None:
        """Flush buffered text and ``fsync`` the file to the storage device."""
        if self._fh.closed:
            return
        self._fh.flush()
        try:
            os.fsync(self._fh.fileno())
        except OSError:  # e.g. a pipe or a file system without fsync
            pass

    def close(self) -> None:
        """Flush and close the file.  Calling it again does nothing."""
        if self._fh.closed:
            return
        try:
            self.flush()
        finally:
            self._fh.close()

    def __enter__(self) -> "OutFileWriter":
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self.closed else "open"
        return (f"OutFileWriter({str(self.path)!r}, {self.n_channels} channels, "
                f"{self._rows_written} rows, {state})")


def read_out(path: str | os.PathLike[str]) -> tuple[list[str], list[str], np.ndarray]:
    """Read an OpenFAST ``.out`` (text) or ``.outb`` (binary) file with openfast_io.

    Returns ``(names, units, data)`` with units stripped of their parentheses and
    ``data`` of shape ``(n_rows, n_channels)`` (``n_rows`` may be 0).
    Raises :class:`~wtsim.errors.ConfigError` if the file is missing or malformed.
    """
    from openfast_io.FAST_output_reader import load_ascii_output, load_binary_output

    p = Path(path)
    if not p.is_file():
        raise ConfigError(str(p), None, "output file not found")
    try:
        if p.suffix.lower() == ".outb":
            data, info, _pack = load_binary_output(str(p))
        else:
            # FASTOutputFile does exactly this for '.out'; calling the loader
            # directly also accepts other extensions.
            data, info = load_ascii_output(str(p))
    except (ValueError, IndexError, UnicodeDecodeError) as exc:
        raise ConfigError(str(p), None, f"not a readable OpenFAST output file: {exc}") from None
    names = [str(n) for n in info["attribute_names"]]
    units = [str(u) for u in info["attribute_units"]]
    data = np.asarray(data, dtype=float)
    if data.size == 0:
        data = data.reshape(0, len(names))
    if data.ndim != 2 or data.shape[1] != len(names):
        raise ConfigError(str(p), None,
                          f"{len(names)} channel names but data of shape {data.shape}")
    return names, units, data
