"""cffi (ABI mode) binding of libappld_planner's plain-C interface.

The C declarations are read from the library's own header (``appld.h``, between its
cdef markers), so the header is their single definition. The library is found through
the ``APPLD_LIBRARY`` environment variable (a path to the .so, or to the directory
holding it) or else inside this package, where ``pip install python/`` puts it; the
header is looked up next to the library. Loading happens on first use, so pure-Python
parts of ``appld`` work without a built library.
"""

from __future__ import annotations

import functools
import os
import pathlib
import threading

import cffi
import numpy as np

_ffi = cffi.FFI()
_lib = None
_load_lock = threading.Lock()

_LIBRARY_NAME = "libappld_planner.so"


class NativeError(RuntimeError):
    """The C library failed for a reason other than bad input."""


def _library_path() -> pathlib.Path:
    env = os.environ.get("APPLD_LIBRARY")
    if env:
        path = pathlib.Path(env)
        if path.is_dir():
            path = path / _LIBRARY_NAME
        if not path.exists():
            raise ImportError(f"APPLD_LIBRARY points at {env}, where there is no {_LIBRARY_NAME}")
        return path
    here = pathlib.Path(__file__).resolve().parents[1]  # the appld package, where pip puts the library
    candidates = sorted(here.glob(_LIBRARY_NAME + "*"))
    if not candidates:
        raise ImportError(
            f"{_LIBRARY_NAME} is not installed in {here}: install the package with "
            "`pip install python/`, or set APPLD_LIBRARY to a CMake build of the library"
        )
    return candidates[0]


def _declarations(header: pathlib.Path) -> str:
    text = header.read_text()
    begin, end = "/* cdef-begin */", "/* cdef-end */"
    if begin not in text or end not in text:
        raise ImportError(f"{header} has no cdef markers")
    return text.split(begin, 1)[1].split(end, 1)[0]


def lib():
    """The loaded library (loaded once, thread-safely, on first call)."""
    global _lib
    if _lib is None:
        with _load_lock:
            if _lib is None:
                path = _library_path()
                header = path.parent / "appld.h"
                if not header.exists():
                    raise ImportError(f"{header} is missing: it must sit next to {path.name}")
                _ffi.cdef(_declarations(header))
                _lib = _ffi.dlopen(str(path))
    return _lib


class _LoadingFFI:
    """The cffi instance, loading the library (and so its declarations) on first use."""

    def __getattr__(self, name):
        lib()
        return getattr(_ffi, name)


ffi = _LoadingFFI()


def check(status: int) -> None:
    """Raises the Python exception matching a C status code, with the C message."""
    if status == 0:
        return
    message = ffi.string(lib().appld_last_error()).decode("utf-8", "replace")
    if status == lib().APPLD_ERR_INVALID:
        raise ValueError(message)
    raise NativeError(message)


def array_ptr(array, name: str, dtype=np.float64, shape=None):
    """A zero-copy C pointer to a numpy array, after checking dtype, layout and shape.

    Arrays of the wrong dtype or layout are rejected rather than silently copied: the hot
    loops pass large arrays, and a hidden conversion would cost time and hide bugs.
    """
    if not isinstance(array, np.ndarray):
        raise TypeError(f"{name} must be a numpy array, got {type(array).__name__}")
    if array.dtype != np.dtype(dtype):
        raise TypeError(f"{name} must have dtype {np.dtype(dtype).name}, got {array.dtype.name}")
    if not array.flags.c_contiguous:
        raise TypeError(f"{name} must be C-contiguous (use np.ascontiguousarray)")
    if shape is not None and (
        array.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, array.shape))
    ):
        want = "×".join("n" if s is None else str(s) for s in shape)
        raise ValueError(f"{name} must have shape {want}, got {array.shape}")
    ctype = {
        np.dtype(np.float64): "double *",
        np.dtype(np.float32): "float *",
        np.dtype(np.uint8): "uint8_t *",
        np.dtype(np.int64): "int64_t *",
        np.dtype(np.int32): "int32_t *",
    }[np.dtype(dtype)]
    return ffi.cast(ctype, ffi.from_buffer(array))


def robot_arg(robot):
    """A robot as the C library takes it (see ``appld.h``): NULL for the planner kind's
    built-in robot, else a built-in's name or a profile's JSON, as bytes kept alive by the
    caller. `robot` is None, a string (name or JSON), a mapping of the profile's keys, or
    anything with ``to_json()`` (an `appld.robot.RobotProfile`)."""
    if robot is None:
        return ffi.NULL
    if isinstance(robot, str):
        return robot.encode()
    if hasattr(robot, "to_json"):
        return robot.to_json().encode()
    if isinstance(robot, dict):
        import json

        return json.dumps(robot, allow_nan=False).encode()
    raise TypeError(f"robot must be a name, a profile or None, got {type(robot).__name__}")


@functools.cache
def struct_defaults(ctype: str, fill: str) -> dict:
    """The C library's defaults of a settings struct: ``fill`` (an ``appld_*_default``
    function) applied to a fresh ``ctype``, as {field: value}. Python's settings classes
    take their defaults from here, so no Python literal repeats a C default."""
    out = ffi.new(f"{ctype} *")
    getattr(lib(), fill)(out)
    return {name: getattr(out, name) for name, _ in ffi.typeof(ctype).fields}


def c_default(ctype: str, fill: str, name: str):
    """A dataclass field whose default is field `name` of :func:`struct_defaults`."""
    from dataclasses import field

    return field(default_factory=lambda: struct_defaults(ctype, fill)[name])
