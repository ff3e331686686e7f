"""Each status pnp_solve (and the other calls) can return from Python raises its PnpError
subclass, with the code and message the CLI prints for the same problem."""
import numpy as np
import pytest

import generators as gen
import pnpkit
from pnpkit import _abi
from pnpkit.errors import ERRORS

GOOD = {"object_points": gen.TRIANGLE, "image_points": gen.NORMALIZED}
K = {"fx": 800, "fy": 800, "cx": 320, "cy": 240}

# (expected class, the problem for Python, the same problem for the CLI where JSON differs)
CASES = {
    "invalid_count": (pnpkit.InvalidCount, {"object_points": gen.TRIANGLE[:2], "image_points": gen.NORMALIZED[:2]},
                      None),
    "invalid_count_distances": (pnpkit.InvalidCount, {"distances": [[0, 1], [1, 0]],
                                                      "ray_angles": [[0, 1], [1, 0]]}, None),
    "not_finite": (pnpkit.NotFinite, {**GOOD, "object_points": [[1, 0, 0], [0, float("nan"), 0], [0, 0, 1]]},
                   '{"object_points": [[1, 0, 0], [0, 1e400, 0], [0, 0, 1]], "image_points": '
                   '[[0.5, 0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]]}'),
    "invalid_intrinsics": (pnpkit.InvalidIntrinsics, {**GOOD, "intrinsics": {**K, "fy": 0}}, None),
    "invalid_tolerance": (pnpkit.InvalidTolerance, {**GOOD, "tolerance": 1.5}, None),
    "coincident_points": (pnpkit.CoincidentPoints, {**GOOD, "object_points": [[0, 0, 0], [0, 0, 0], [1, 1, 0]]}, None),
    "coincident_rays": (pnpkit.CoincidentRays, {**GOOD, "image_points": [[0.5, 0], [0.5, 0], [0.1, 0.2]]}, None),
    "invalid_input_zero_bearing": (pnpkit.InvalidInput, {"object_points": gen.TRIANGLE,
                                                         "bearings": [[1, 0, 2], [0, 0, 0], [0, 1, 2]]}, None),
    "invalid_input_asymmetric": (pnpkit.InvalidInput, {"distances": [[0, 1, 2], [1, 0, 1], [1, 1, 0]],
                                                       "ray_angles": [[0, 1, 1], [1, 0, 1], [1, 1, 0]]}, None),
    "invalid_input_ransac": (pnpkit.InvalidInput, {**gen.scene(np.random.default_rng(3), "r", 6),
                                                   "ransac": {"threshold": 0.01, "confidence": 1.5}}, None),
    "invalid_count_ransac": (pnpkit.InvalidCount, {**GOOD, "ransac": {"threshold": 0.01}}, None),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_status_and_the_cli(cli, name):
    cls, problem, line = CASES[name]
    with pytest.raises(cls) as caught:
        pnpkit.solve(**problem)
    e = caught.value
    assert isinstance(e, pnpkit.PnpError) and isinstance(e, ValueError)
    expected = cli([line or problem])[0]["error"]
    assert e.code == expected["code"] and name.startswith(e.code)
    assert e.status == getattr(_abi, "PNP_ERR_" + e.code.upper())
    assert e.message and e.message == str(e)
    if name != "not_finite":  # the CLI's parser names the overflowing literal instead
        assert e.message == expected["message"]
    else:
        assert e.message == "object_points[1][1] is NaN"


def test_each_class_is_named_for_its_status():
    for status in range(1, _abi.PNP_STATUS_COUNT):
        name = pnpkit.status_name(status)
        assert ERRORS[status].__name__ == "".join(w.capitalize() for w in name.split("_")), (status, name)
    assert pnpkit.status_name(_abi.PNP_OK) == "ok"
    assert pnpkit.status_string(99) == "unknown status"


def test_degenerate_configuration_from_p3p():
    with pytest.raises(pnpkit.DegenerateConfiguration) as caught:
        pnpkit.p3p([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, 1], [0.1, 0, 1], [0.2, 0, 1]])
    assert caught.value.code == "degenerate_configuration"


def test_p3p_errors_carry_pnp_solves_message():
    with pytest.raises(pnpkit.CoincidentPoints, match=r"object_points\[0\] and object_points\[1\] coincide"):
        pnpkit.p3p([[0, 0, 0], [0, 0, 0], [1, 1, 0]], [[0, 0, 1], [0.1, 0, 1], [0.2, 0.1, 1]])


def test_messageless_calls_name_the_entry():
    with pytest.raises(pnpkit.NotFinite, match=r"depths\[1\] is infinite"):
        pnpkit.distances_from_depths([[0, 0, 1]] * 3, [1, np.inf, 2])
    with pytest.raises(pnpkit.InvalidInput, match="pnp_depths_from_distances"):
        pnpkit.depths_from_distances([[0, 0, 1], [0, 0, 0]], [1, 2])  # a zero ray


def test_too_many_points_is_refused_before_any_buffer():
    n = _abi.PNP_MAX_SOLVE_POINTS + 1
    rng = np.random.default_rng(1)
    with pytest.raises(pnpkit.InvalidCount):
        pnpkit.solve(rng.uniform(-1, 1, (n, 3)), rng.uniform(-1, 1, (n, 2)))


def test_a_failed_atlas_side():
    with pytest.raises(pnpkit.InvalidCount):
        pnpkit.solution_count_atlas(gen.TRIANGLE, [0, 0, 2], [0.1, 0, 0], [0, 0.1, 0], 0, 3)
