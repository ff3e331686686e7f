"""The Python results equal `pnpkit solve`'s JSON lines key for key, in the same key order.

The CLI and libpnpkit run the same compiled C++ solver on the same doubles, and the CLI prints
round-trip digits, so every number is compared exactly (bit for bit, the sign of zero aside); the
one exception is a NaN or infinity, which JSON prints as null.
"""
import json
import math

import numpy as np
import pytest

import generators as gen
import pnpkit
from conftest import REPO

BAD = [
    {"object_points": gen.TRIANGLE},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "tolerance": 0},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "tolerance": -1e-9},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "tolerance": 2},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "definitions": []},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "definitions": ["rotation", "nope"]},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "intrinsics": {"fx": -800, "fy": 800, "cx": 0,
                                                                                    "cy": 0}},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "intrinsics": {"fx": 800, "fy": 0, "cx": 0,
                                                                                    "cy": 0}},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "intrinsics": {"fx": 800, "fy": 800, "cx": 0}},
    {"object_points": gen.TRIANGLE, "bearings": [[1, 0, 2], [0, 1, 2], [0, 0, 1]], "intrinsics": {"fx": 1}},
    {"object_points": gen.TRIANGLE[:2], "image_points": gen.NORMALIZED[:2]},
    {"object_points": [], "image_points": []},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED[:2]},
    {"object_points": [[0, 0, 0], [0, 0, 0], [1, 1, 0]], "image_points": gen.NORMALIZED},
    {"object_points": gen.TRIANGLE, "image_points": [[0.5, 0], [0.5, 0], [0.1, 0.2]]},
    {"object_points": gen.TRIANGLE, "bearings": [[1, 0, 2], [0, 0, 0], [0, 1, 2]]},
    {"object_points": gen.TRIANGLE, "bearings": [[1, 0, 2], [-2, 0, -4], [0, 1, 2]]},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "bearings": gen.TRIANGLE},
    {"distances": [[0, 1, 1], [1, 0, 1], [1, 1, 0]]},
    {"distances": [[0, 1], [1, 0]], "ray_angles": [[0, 1], [1, 0]]},
    {"distances": [[0, 1, 1], [1, 0, 1], [1, 1, 0]], "ray_angles": [[0, 1, 1], [1, 0, 1], [1, 1, 0]],
     "definitions": ["rotation"]},
    {"distances": [[0, 1, 2], [1, 0, 1], [1, 1, 0]], "ray_angles": [[0, 1, 1], [1, 0, 1], [1, 1, 0]]},
    {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED, "ransac": {"threshold": 0.01}},
] + [{**gen.scene(np.random.default_rng(9), "", 6), "ransac": r} for r in (
    {"threshold": 1, "threshold_px": 1}, {}, {"threshold_px": 2}, {"threshold": 0.01, "tries": 3},
    {"threshold": -1}, {"threshold": 0.01, "confidence": 1}, {"threshold": 0.01, "max_iterations": 0},
    {"threshold": 0.01, "max_iterations": 2 ** 40})]


def examples():
    lines = []
    for f in sorted((REPO / "examples").glob("*.jsonl")):
        lines += [line for line in f.read_text().splitlines() if line.strip()]
    return lines


def problems():
    return examples() + gen.generated() + [{**p, "id": f"bad-{i}"} for i, p in enumerate(BAD)]


def solve_like_cli(problem):
    """What the Python API makes of a problem, in the CLI's terms."""
    try:
        return pnpkit.solve_problem(problem)
    except pnpkit.PnpError as e:
        id = problem.get("id") if isinstance(problem, dict) and isinstance(problem.get("id"), str) else None
        return {"id": id, "error": {"code": e.code, "message": e.message}}


def assert_same(actual, expected, path="$"):
    """Equal key for key in the same key order; numbers bit-identical; JSON null for NaN/infinity."""
    if isinstance(expected, dict):
        assert isinstance(actual, dict), f"{path}: {actual!r} is not a dict"
        assert list(actual) == list(expected), f"{path}: keys {list(actual)} != {list(expected)}"
        for k in expected:
            assert_same(actual[k], expected[k], f"{path}.{k}")
    elif isinstance(expected, list):
        assert isinstance(actual, list), f"{path}: {actual!r} is not a list"
        assert len(actual) == len(expected), f"{path}: length {len(actual)} != {len(expected)}"
        for i, (a, e) in enumerate(zip(actual, expected)):
            assert_same(a, e, f"{path}[{i}]")
    elif expected is None and isinstance(actual, float):
        assert not math.isfinite(actual), f"{path}: {actual!r}, but the CLI prints null"
    else:
        assert type(actual) is type(expected), f"{path}: {actual!r} ({type(actual).__name__}) != {expected!r}"
        assert actual == expected, f"{path}: {actual!r} != {expected!r} (differs by {abs(actual - expected)!r})" \
            if isinstance(expected, float) else f"{path}: {actual!r} != {expected!r}"


# Errors that the CLI's JSON layer finds before the C++ solver sees the problem, in its own words:
# a tolerance not above 0, a literal that overflows a double, a max_iterations beyond an int. The
# C ABI finds the same with the same code; every other message is the solver's, and equal.
JSON_LAYER_MESSAGES = ("tolerance must be a positive finite number", "is too large for a double",
                       "ransac.max_iterations is")

LINES = problems()


@pytest.fixture(scope="module")
def cli_results(cli):
    return cli(LINES)


def _id(i, line):
    try:
        problem = json.loads(line) if isinstance(line, str) else line
        return f"{i}-{problem.get('id')}"
    except (json.JSONDecodeError, AttributeError):
        return f"{i}-unparsed"


@pytest.mark.parametrize("index", range(len(LINES)), ids=[_id(i, line) for i, line in enumerate(LINES)])
def test_the_cli_result(cli_results, index):
    line = LINES[index]
    expected = cli_results[index]
    if isinstance(line, str):
        try:
            problem = json.loads(line)
        except json.JSONDecodeError:
            assert expected["error"]["code"] == "parse_error"  # the CLI's JSON layer alone
            return
    else:
        problem = line
    actual = solve_like_cli(problem)
    if "error" in expected:
        assert "error" in actual, f"the CLI says {expected['error']}, Python solved it"
        assert actual["error"]["code"] == expected["error"]["code"], (actual["error"], expected["error"])
        if not any(m in expected["error"]["message"] for m in JSON_LAYER_MESSAGES):
            assert actual["error"]["message"] == expected["error"]["message"]
    else:
        assert_same(actual, expected)
