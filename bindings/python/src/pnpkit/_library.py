"""Finding and loading libpnpkit: the package ships no compiled code of its own."""
import ctypes
import ctypes.util
import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

from . import _abi

# The C library's major version this package was written against (PNP_VERSION_MAJOR).
EXPECTED_MAJOR = 0

if sys.platform == "darwin":
    _NAMES = ["libpnpkit.dylib", "libpnpkit.0.dylib"]
elif sys.platform == "win32":
    _NAMES = ["pnpkit.dll", "libpnpkit.dll"]
else:
    _NAMES = ["libpnpkit.so", f"libpnpkit.so.{EXPECTED_MAJOR}"]


class LibraryNotFound(ImportError):
    """libpnpkit could not be loaded, or the one found has another major version."""


_lock = threading.Lock()
_lib = None


def _pkg_config_libdir():
    """`pkg-config --variable=libdir pnpkit`, or None where pkg-config or the .pc file is missing."""
    exe = shutil.which("pkg-config")
    if exe is None:
        return None, "pkg-config is not installed"
    try:
        run = subprocess.run([exe, "--variable=libdir", "pnpkit"], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError) as e:
        return None, f"pkg-config failed: {e}"
    libdir = run.stdout.strip()
    if run.returncode != 0 or not libdir:
        return None, "pkg-config does not know pnpkit"
    return Path(libdir), None


def _candidates():
    """(description, what to pass to CDLL, explicit) in lookup order; explicit ones are final."""
    env = os.environ.get("PNPKIT_LIBRARY")
    if env:
        yield f"PNPKIT_LIBRARY={env}", env, True
        return
    here = Path(__file__).resolve().parent
    for name in _NAMES:
        path = here / name
        if path.exists():
            yield f"bundled {path}", str(path), False
    libdir, why = _pkg_config_libdir()
    if libdir is None:
        yield f"pkg-config: {why}", None, False
    else:
        for name in _NAMES:
            yield f"pkg-config libdir {libdir / name}", str(libdir / name), False
    found = ctypes.util.find_library("pnpkit")
    yield (f"find_library('pnpkit') -> {found}", found, False) if found else (
        "find_library('pnpkit'): not found", None, False)
    for name in _NAMES:
        yield f"the default loader: {name}", name, False


def _major(version):
    try:
        return int(version.split(".")[0])
    except ValueError:
        return None


def _open(target):
    lib = ctypes.CDLL(target)
    if not hasattr(lib, "pnp_version"):
        raise OSError("it has no pnp_version: not libpnpkit")
    lib.pnp_version.restype = ctypes.c_char_p
    lib.pnp_version.argtypes = []
    return lib, lib.pnp_version().decode()


def load_library():
    """The loaded libpnpkit, with every prototype declared: found once, then cached.

    Lookup order: the PNPKIT_LIBRARY environment variable (a path; nothing else is tried when it
    is set), a library bundled beside this package, pkg-config's libdir for pnpkit,
    ctypes.util.find_library("pnpkit"), then the default loader (LD_LIBRARY_PATH and the system's
    directories).
    """
    global _lib
    with _lock:
        if _lib is not None:
            return _lib
        tried = []
        for description, target, explicit in _candidates():
            if target is None:
                tried.append(description)
                continue
            try:
                lib, version = _open(target)
            except OSError as e:
                tried.append(f"{description}: {e}")
                if explicit:
                    break
                continue
            if _major(version) != EXPECTED_MAJOR:
                message = (f"{target} is pnpkit {version}, but this Python package needs major version "
                           f"{EXPECTED_MAJOR} (pnp_version() {EXPECTED_MAJOR}.x.y): install the matching "
                           "Python package, or point PNPKIT_LIBRARY at a matching build")
                if explicit:
                    raise LibraryNotFound(message)
                tried.append(message)
                continue
            try:
                _lib = _abi.declare(lib)
            except AttributeError as e:
                raise LibraryNotFound(f"{target} is pnpkit {version} but lacks a function of pnpkit.h: {e}") from e
            return _lib
        raise LibraryNotFound(
            "pnpkit: cannot load the C library libpnpkit. Tried:\n  " + "\n  ".join(tried) +
            "\nBuild it (cmake -S . -B build && cmake --build build) and set "
            "PNPKIT_LIBRARY=$PWD/build/core/libpnpkit.so, or install it where the loader looks "
            "(a directory of ldconfig, or LD_LIBRARY_PATH).")
