"""Shape and type checks of the arguments, and their conversion to contiguous float64 arrays.

Every failure is the PnpError of PNP_ERR_INVALID_INPUT (InvalidInput) with a message naming the
argument, in the words of the CLI's JSON layer (cli/json_io.cpp) where there is a counterpart.
Value checks (NaN and infinity, focal lengths, coincident points or rays, n) are the C ABI's.
"""
import numbers
from collections.abc import Mapping

import numpy as np

from . import _abi
from .errors import InvalidInput

DEFINITIONS = {"distance": _abi.PNP_DEF_DISTANCE, "rotation": _abi.PNP_DEF_ROTATION,
               "orthogonal": _abi.PNP_DEF_ORTHOGONAL}
_DEFINITION_LIST = '"distance", "rotation", "orthogonal"'
_INTRINSICS = ("fx", "fy", "cx", "cy", "skew")
_RANSAC = ("threshold_px", "threshold", "confidence", "max_iterations", "seed")


def invalid(message):
    return InvalidInput("invalid_input", _abi.PNP_ERR_INVALID_INPUT, message)


def array(value, name, shape):
    """value as a C-contiguous float64 array of `shape`, whose None entries take any length
    (e.g. (None, 3) for n x 3). Nested lists, tuples and any real (not bool) NumPy dtype serve."""
    wanted = "(" + ", ".join("n" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
    if value is None:
        raise invalid(f"{name} is missing")
    try:
        a = np.asarray(value)
    except (ValueError, TypeError) as e:
        raise invalid(f"{name} is not an array of shape {wanted} (rows of unequal length?): {e}") from None
    if a.size == 0 and a.ndim == 1 and len(shape) == 2 and shape[1] is not None:
        a = a.reshape(0, shape[1])  # [] is an empty list of rows
    if a.dtype.kind not in "iuf":
        raise invalid(f"{name} holds {a.dtype} values, not real numbers")
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
        raise invalid(f"{name} has shape {a.shape}, expected {wanted}")
    return np.ascontiguousarray(a, dtype=np.float64)


def rows(value, name, width, n=None, n_name="object_points"):
    """An n x width array; with n, its row count must be n (the CLI's check_row_count)."""
    a = array(value, name, (None, width))
    if n is not None and a.shape[0] != n:
        raise invalid(f"{name} has {a.shape[0]} rows but {n_name} has {n}")
    return a


def square(value, name):
    a = array(value, name, (None, None))
    if a.shape[0] != a.shape[1]:
        raise invalid(f"{name} has shape {a.shape}: it must be n x n")
    return a


def number(value, name):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise invalid(f"{name} is not a number")
    return float(value)


def integer(value, name, lo=0, hi=None):
    """An integer in [lo, hi] (hi None: no upper bound)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise invalid(f"{name} is not an integer")
    v = int(value)
    if v < lo or (hi is not None and v > hi):
        raise invalid(f"{name} is {v}, out of range [{lo}, {'inf' if hi is None else hi}]")
    return v


def definitions(value):
    """PNP_DEF_* bits of a non-empty list of "distance", "rotation", "orthogonal"."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise invalid("definitions is not a list")
    names = list(value)
    if not names:
        raise invalid(f"definitions is empty: give one or more of {_DEFINITION_LIST}")
    bits = 0
    for i, d in enumerate(names):
        if not isinstance(d, str):
            raise invalid(f"definitions[{i}] is not a string")
        if d not in DEFINITIONS:
            raise invalid(f'definitions[{i}] "{d}" is not one of {_DEFINITION_LIST}')
        bits |= DEFINITIONS[d]
    return bits


def known_fields(value, name, known):
    if not isinstance(value, Mapping):
        raise invalid(f"{name} is not a mapping (dict)")
    for k in value:
        if k not in known:
            raise invalid(f'unknown field "{name}.{k}"')


def intrinsics(value):
    """pnp_intrinsics_t of {"fx", "fy", "cx", "cy", "skew" (optional, 0)}."""
    known_fields(value, "intrinsics", _INTRINSICS)
    k = _abi.pnp_intrinsics_t()
    for field in _INTRINSICS:
        if field in value:
            setattr(k, field, number(value[field], f"intrinsics.{field}"))
        elif field != "skew":
            raise invalid(f"intrinsics.{field} is missing")
    return k


def ransac_options(value, has_intrinsics):
    """The problem's ransac object, read as the CLI reads it (read_ransac): threshold_px with
    intrinsics, threshold without; the rest optional. A dict of the fields given."""
    known_fields(value, "ransac", _RANSAC)
    px, plain = "threshold_px" in value, "threshold" in value
    if px and plain:
        raise invalid("ransac.threshold_px and ransac.threshold are both given: give threshold_px (pixels) with "
                      "intrinsics, threshold (normalized image units, radians for bearings) without")
    if has_intrinsics and plain:
        raise invalid("ransac.threshold is given with intrinsics: give ransac.threshold_px, in pixels")
    if not has_intrinsics and px:
        raise invalid("ransac.threshold_px is given without intrinsics: give ransac.threshold, in normalized image "
                      "units (radians for bearings)")
    field = "threshold_px" if has_intrinsics else "threshold"
    if field not in value:
        raise invalid(f"ransac.{field} is missing: the inlier threshold in " +
                      ("pixels" if has_intrinsics else "normalized image units (radians for bearings)"))
    out = {"threshold": number(value[field], f"ransac.{field}")}
    if "confidence" in value:
        out["confidence"] = number(value["confidence"], "ransac.confidence")
    if "max_iterations" in value:
        # A size_t in the C struct; pnp_ransac refuses 0 and more than INT_MAX with its own message.
        out["max_iterations"] = integer(value["max_iterations"], "ransac.max_iterations", 0, _abi.SIZE_MAX)
    if "seed" in value:
        out["seed"] = integer(value["seed"], "ransac.seed", 0, 2 ** 64 - 1)
    return out
