"""Loading a DISCON shared library (the raw ctypes layer of the Bladed-style controller
interface) and the helpers around a foreign controller: ROSCO's packaged library and
parameter file, and the redirection of what foreign code prints.

:class:`DisconLibrary` loads its *own copy* of the shared library (ROSCO keeps its state
in module variables of the loaded library and refuses a second first call), after
preloading any vendored runtime libraries of a wheel (``<pkg>.libs``, e.g. ROSCO's
libgfortran) with RTLD_GLOBAL.  :func:`rosco_paths` and :func:`prepare_rosco_param_file`
locate ROSCO and make its ``DISCON.IN`` usable from a run folder;
:func:`redirect_fd_stdout` sends file descriptor 1 to a file (ROSCO prints through
Fortran unit 6 = fd 1), flushing the Fortran runtime buffers of the loaded libraries.
The adapter that calls the library: :class:`wtsim.control.discon.DisconController`.
"""
from __future__ import annotations

import contextlib
import ctypes
import importlib.util
import io
import os
import shutil
import sys
import tempfile
import weakref
from collections.abc import Callable, Iterator
from pathlib import Path

from wtsim.errors import ControllerError


# --------------------------------------------------------------------------------------
# errors

class DisconLoadError(ControllerError):
    """The library file is missing, cannot be loaded, or has no ``DISCON`` symbol."""


# --------------------------------------------------------------------------------------
# loading

_PRELOADED: dict[Path, list[ctypes.CDLL]] = {}
_FOREIGN_FLUSHERS: list[Callable[[], None]] = []
_SHLIB_SUFFIXES = (".so", ".dylib", ".dll")


def _is_shared_lib(p: Path) -> bool:
    return p.is_file() and any(suf in p.name for suf in _SHLIB_SUFFIXES)


def vendored_lib_dirs(library: Path, depth: int = 4) -> list[Path]:
    """Wheel-vendored runtime folders for ``library``: ``<parent>/<name>.libs`` for
    each of the library's first ``depth`` ancestor folders (auditwheel puts the
    runtime of package ``pkg`` in ``site-packages/pkg.libs``; for
    ``site-packages/rosco/lib/libdiscon.so`` that is ``site-packages/rosco.libs``)."""
    out: list[Path] = []
    for anc in list(library.parents)[:depth]:
        if anc.parent == anc:
            break
        cand = anc.parent / f"{anc.name}.libs"
        if cand.is_dir():
            out.append(cand)
    return out


def _preload_order(paths: list[Path]) -> list[Path]:
    def rank(p: Path) -> int:
        n = p.name
        if "quadmath" in n:
            return 0
        if "gfortran" in n:
            return 2
        return 1
    return sorted(paths, key=lambda p: (rank(p), p.name))


def preload_vendored_libs(library: Path) -> list[Path]:
    """Load every shared library in the vendored folders of ``library`` with
    RTLD_GLOBAL (once per process), so a *copy* of ``library`` placed elsewhere
    resolves its dependencies although its relative RPATH no longer points there.
    Order: libquadmath, others, libgfortran; then retried until all load (their
    own dependencies among each other decide).  Returns the folders used."""
    dirs = vendored_lib_dirs(library)
    real = library.resolve()
    if real != library:  # a symlinked install: the RPATH ($ORIGIN) is relative to the real file
        dirs += [d for d in vendored_lib_dirs(real) if d not in dirs]
    for d in dirs:
        if d in _PRELOADED:
            continue
        pending = _preload_order([p for p in d.iterdir() if _is_shared_lib(p)])
        loaded: list[ctypes.CDLL] = []
        errors: dict[Path, str] = {}
        while pending:
            progress = False
            for p in list(pending):
                try:
                    loaded.append(ctypes.CDLL(str(p), mode=ctypes.RTLD_GLOBAL))
                except OSError as exc:
                    errors[p] = str(exc)
                else:
                    pending.remove(p)
                    errors.pop(p, None)
                    progress = True
            if not progress:
                detail = "; ".join(f"{p.name}: {errors[p]}" for p in pending)
                raise DisconLoadError(f"cannot preload the vendored runtime of {library} from {d}: {detail}")
        _PRELOADED[d] = loaded
    return dirs


def _dlclose(handle: int) -> None:
    try:
        import _ctypes
        closer = getattr(_ctypes, "dlclose", None) or getattr(_ctypes, "FreeLibrary", None)
    except ImportError:  # pragma: no cover
        return
    if closer is not None:
        closer(handle)


class DisconLibrary:
    """One private copy of a DISCON shared library, loaded with ctypes.

    The file at ``path`` is copied into a fresh temporary folder
    (:func:`tempfile.mkdtemp`) and that copy is loaded, so every instance has its own
    static state.  :meth:`close` unloads it and deletes the copy (also done at
    interpreter exit if forgotten).  ``fn`` is the ``DISCON`` entry point with
    argtypes ``(float*, int*, char*, char*, char*)`` and no result."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path).expanduser().absolute()
        if not self.path.is_file():
            raise DisconLoadError(f"DISCON library not found: {self.path}")
        preload_vendored_libs(self.path)
        tmpdir = tempfile.mkdtemp(prefix="wtsim-discon-")
        self._cleanup = weakref.finalize(self, shutil.rmtree, tmpdir, True)
        self.tmpdir = Path(tmpdir)
        self.loaded_path = self.tmpdir / self.path.name
        self._dll: ctypes.CDLL | None = None
        self.fn = None
        self._gf_flush: list[Callable[[None], None]] = []
        try:
            shutil.copy2(self.path, self.loaded_path)
            self._dll = ctypes.CDLL(str(self.loaded_path), mode=getattr(ctypes, "RTLD_LOCAL", 0))
        except OSError as exc:
            self._cleanup()
            raise DisconLoadError(f"cannot load DISCON library {self.path}: {exc}") from exc
        try:
            fn = self._dll["DISCON"]
        except AttributeError:
            self.close()
            raise DisconLoadError(
                f"DISCON library {self.path} has no symbol 'DISCON' "
                f"(a Bladed-style controller must export void DISCON(float*, int*, char*, char*, char*))"
            ) from None
        fn.argtypes = [ctypes.POINTER(ctypes.c_float), ctypes.POINTER(ctypes.c_int),
                       ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p]
        fn.restype = None
        self.fn = fn
        # gfortran buffers unit 6 when fd 1 is not a terminal: find its flush so
        # redirect_fd_stdout can empty the buffer before restoring fd 1
        self._gf_flush = self._fortran_flushers()
        if self._gf_flush:
            _FOREIGN_FLUSHERS.append(self.flush_stdout)

    def _fortran_flushers(self) -> list[Callable[[None], None]]:
        """``_gfortran_flush_i4`` of every libgfortran this library may write through.
        Its references bind to the global scope first (e.g. a vendored runtime
        preloaded RTLD_GLOBAL) and to its own dependency tree otherwise; when
        another wheel loaded a libgfortran of the same soname first, the two are
        different copies, so both are flushed."""
        assert self._dll is not None
        try:
            own = self._dll["_gfortran_flush_i4"]
        except AttributeError:
            return []  # not a gfortran library
        candidates = [own]
        with contextlib.suppress(OSError, AttributeError):
            candidates.insert(0, ctypes.CDLL(None)["_gfortran_flush_i4"])  # global scope
        found: list[Callable[[None], None]] = []
        seen: set[int | None] = set()
        for fn in candidates:
            addr = ctypes.cast(fn, ctypes.c_void_p).value
            if addr in seen:
                continue
            seen.add(addr)
            fn.argtypes = [ctypes.c_void_p]
            fn.restype = None
            found.append(fn)
        return found

    @property
    def loaded(self) -> bool:
        return self._dll is not None

    def symbol(self, name: str) -> ctypes._CFuncPtr:  # type: ignore[name-defined]
        """Another exported function of this copy (e.g. a test hook)."""
        if self._dll is None:
            raise ControllerError(f"DISCON library {self.path} is closed")
        try:
            return self._dll[name]
        except AttributeError:
            raise ControllerError(f"DISCON library {self.path} has no symbol {name!r}") from None

    def flush_stdout(self) -> None:
        """Flush the library's Fortran runtime units (no-op for a C library)."""
        if self._dll is not None:
            for flush in self._gf_flush:
                flush(None)

    def close(self) -> None:
        """Unload the copy and delete it; idempotent."""
        if self.flush_stdout in _FOREIGN_FLUSHERS:
            self.flush_stdout()
            _FOREIGN_FLUSHERS.remove(self.flush_stdout)
        if self._dll is not None:
            handle = self._dll._handle
            self._dll = None
            self.fn = None  # type: ignore[assignment]
            self._gf_flush = []
            _dlclose(handle)
        self._cleanup()

    def __repr__(self) -> str:
        return f"DisconLibrary({str(self.path)!r}, copy={str(self.loaded_path)!r}, loaded={self.loaded})"


# --------------------------------------------------------------------------------------
# ROSCO helpers

ROSCO_PATH_KEYS = ("PerfFileName", "OL_Filename", "DLL_FileName", "DLL_InFile")
"""DISCON.IN entries holding file paths (ROSCO 2.10: relative to the DISCON.IN)."""

_UNUSED_PATH_VALUES = frozenset({"", "unused", "none"})


def rosco_paths() -> tuple[Path, Path]:
    """(ROSCO's packaged DISCON library, its NREL-5MW ``DISCON.IN``) of the
    installed ``rosco`` distribution, located without importing it."""
    spec = importlib.util.find_spec("rosco")
    if spec is None or not spec.submodule_search_locations:
        raise ControllerError("ROSCO is not installed (pip install --no-deps rosco==2.10.6); "
                              "it provides the DISCON library and the NREL-5MW DISCON.IN")
    pkg = Path(next(iter(spec.submodule_search_locations)))
    libs = sorted(p for p in (pkg / "lib").glob("libdiscon*") if _is_shared_lib(p))
    if not libs:
        raise ControllerError(f"ROSCO is installed at {pkg} but has no DISCON library in {pkg / 'lib'}")
    deck = pkg.parent / "Examples" / "Test_Cases" / "NREL-5MW" / "DISCON.IN"
    if not deck.is_file():
        raise ControllerError(f"ROSCO is installed at {pkg} but its NREL-5MW parameter file is missing: {deck}")
    return libs[0], deck


def prepare_rosco_param_file(src_discon_in: str | os.PathLike[str], run_dir: str | os.PathLike[str],
                             perf_file: str | os.PathLike[str] | None = None) -> Path:
    """Copy a ROSCO ``DISCON.IN`` into ``run_dir`` with every relative file path
    (:data:`ROSCO_PATH_KEYS`, e.g. the Cp/Ct/Cq ``PerfFileName``) made absolute,
    resolved against the source file's folder.  ``perf_file``: the performance table to
    name instead of a ``PerfFileName`` that is not there (the turbine's own, computed by
    ``wtsim cp-table`` when its deck has none).  Returns the new file's path."""
    src = Path(src_discon_in).expanduser().absolute()
    if not src.is_file():
        raise ControllerError(f"ROSCO parameter file not found: {src}")
    run = Path(run_dir).expanduser().absolute()
    run.mkdir(parents=True, exist_ok=True)
    dst = run / src.name
    if dst.resolve() == src.resolve():
        raise ControllerError(f"run_dir {run} is the parameter file's own folder")
    lines = src.read_text(encoding="utf-8", errors="replace").splitlines(keepends=True)
    found: set[str] = set()
    out: list[str] = []
    for line in lines:
        value_part, bang, comment = line.partition("!")
        words = comment.split()
        key = words[0] if bang and words else ""
        if key not in ROSCO_PATH_KEYS:
            out.append(line)
            continue
        found.add(key)
        value = value_part.strip().strip('"').strip("'")
        if value.lower() in _UNUSED_PATH_VALUES or Path(value).is_absolute():
            out.append(line)
            continue
        target = (src.parent / value).resolve()
        if key == "PerfFileName" and not target.is_file() and perf_file is not None:
            target = Path(perf_file).resolve()
        if key == "PerfFileName" and not target.is_file():
            raise ControllerError(f"{src}: PerfFileName: file not found: {target}")
        if '"' in str(target):
            raise ControllerError(f"{src}: {key}: path contains a double quote: {target}")
        eol = line[len(line.rstrip("\r\n")):]
        out.append(f'"{target}"    !{comment.rstrip(chr(13) + chr(10))}{eol}')
    if "PerfFileName" not in found:
        raise ControllerError(f"{src}: no PerfFileName entry; is this a ROSCO DISCON.IN?")
    dst.write_text("".join(out), encoding="utf-8")
    return dst

# --------------------------------------------------------------------------------------
# stdout of foreign code

def _flush_stdout_everywhere() -> None:
    for stream in (sys.stdout, sys.__stdout__):
        if stream is not None:
            with contextlib.suppress(Exception):
                stream.flush()
    for flush in list(_FOREIGN_FLUSHERS):
        with contextlib.suppress(Exception):
            flush()
    with contextlib.suppress(Exception):
        ctypes.CDLL(None).fflush(None)


@contextlib.contextmanager
def redirect_fd_stdout(path: str | os.PathLike[str], keep_python_stdout: bool = True) -> Iterator[Path]:
    """Send everything written to file descriptor 1 (C ``printf``, Fortran
    ``WRITE(*,*)``) to ``path`` (appended) for the duration of the block; fd 1 is
    restored on exit, also after an exception.  Python-level and foreign buffers
    are flushed before and after.  With ``keep_python_stdout`` and ``sys.stdout``
    writing to fd 1, Python's own prints (the simulator's progress display) keep
    going to the original stdout."""
    target = Path(path).expanduser().absolute()
    target.parent.mkdir(parents=True, exist_ok=True)
    _flush_stdout_everywhere()
    saved = os.dup(1)
    old_stdout = sys.stdout
    replaced = False
    try:
        with open(target, "ab") as log:
            os.dup2(log.fileno(), 1)
            try:
                try:
                    python_on_fd1 = keep_python_stdout and old_stdout is not None and old_stdout.fileno() == 1
                except (AttributeError, OSError, ValueError):
                    python_on_fd1 = False
                if python_on_fd1:
                    sys.stdout = io.TextIOWrapper(io.FileIO(saved, "w", closefd=False),
                                                  encoding=getattr(old_stdout, "encoding", None) or "utf-8",
                                                  errors=getattr(old_stdout, "errors", None) or "strict",
                                                  line_buffering=True)
                    replaced = True
                yield target
            finally:
                if replaced:
                    with contextlib.suppress(Exception):
                        sys.stdout.flush()
                    sys.stdout = old_stdout
                _flush_stdout_everywhere()
                os.dup2(saved, 1)
    finally:
        os.close(saved)
