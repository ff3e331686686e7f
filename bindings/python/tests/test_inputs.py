"""Shape and type errors: InvalidInput (a PnpError and a ValueError), code "invalid_input", with a
message naming the argument; and the array forms that are accepted give the same answer."""
import numpy as np
import pytest

import generators as gen
import pnpkit

M, m = gen.TRIANGLE, gen.NORMALIZED
K = {"fx": 800, "fy": 800, "cx": 320, "cy": 240}

BAD = [
    ("object_points", dict(object_points=[[0, 0], [1, 0], [0, 1]], image_points=m)),
    ("object_points", dict(object_points=[0, 0, 0], image_points=m)),
    ("object_points", dict(object_points=[[0, 0, 0], [1, 0, 0], [0, 1]], image_points=m)),
    ("object_points", dict(object_points=[[0, 0, 0], [1, "0", 0], [0, 1, 0]], image_points=m)),
    ("object_points", dict(object_points=np.ones((3, 3), dtype=complex), image_points=m)),
    ("object_points", dict(object_points=np.ones((3, 3), dtype=bool), image_points=m)),
    ("object_points", dict(object_points=np.ones((3, 3, 1)), image_points=m)),
    ("object_points", dict(object_points=None, image_points=m)),
    ("object_points", dict(object_points=[[0, 0, 0], [1, None, 0], [0, 1, 0]], image_points=m)),
    ("image_points", dict(object_points=M, image_points=[[0.5, 0, 1]] * 3)),
    ("image_points", dict(object_points=M, image_points=m[:2])),
    ("bearings", dict(object_points=M, bearings=m)),
    ("no image side", dict(object_points=M)),
    ("image_points and bearings", dict(object_points=M, image_points=m, bearings=M)),
    ("intrinsics", dict(object_points=M, image_points=m, intrinsics=[800, 800, 320, 240])),
    ("intrinsics.cy", dict(object_points=M, image_points=m, intrinsics={"fx": 800, "fy": 800, "cx": 320})),
    ("intrinsics.focal", dict(object_points=M, image_points=m, intrinsics={**K, "focal": 1})),
    ("intrinsics.fx", dict(object_points=M, image_points=m, intrinsics={**K, "fx": "800"})),
    ("intrinsics", dict(object_points=M, bearings=M, intrinsics=K)),
    ("definitions", dict(object_points=M, image_points=m, definitions="rotation")),
    ("definitions", dict(object_points=M, image_points=m, definitions=[])),
    ("definitions[0]", dict(object_points=M, image_points=m, definitions=[2])),
    ("tolerance", dict(object_points=M, image_points=m, tolerance="small")),
    ("tolerance", dict(object_points=M, image_points=m, tolerance=True)),
    ("ransac", dict(object_points=M, image_points=m, ransac=0.01)),
    ("ransac.seed", dict(object_points=M, image_points=m, ransac={"threshold": 0.01, "seed": -1})),
    ("ransac.max_iterations", dict(object_points=M, image_points=m, ransac={"threshold": 0.01, "max_iterations": 2.5})),
    ("distances", dict(distances=[[0, 1, 1], [1, 0, 1]], ray_angles=[[0, 1, 1], [1, 0, 1]])),
    ("ray_angles", dict(distances=np.ones((3, 3)), ray_angles=np.ones((4, 4)))),
    ("object_points", dict(object_points=M, distances=np.ones((3, 3)), ray_angles=np.ones((3, 3)))),
    ("id", dict(object_points=M, image_points=m, id=7)),
]


@pytest.mark.parametrize("name,kwargs", BAD, ids=[f"{i}-{n}" for i, (n, _) in enumerate(BAD)])
def test_shape_and_type_errors(name, kwargs):
    with pytest.raises(pnpkit.InvalidInput) as caught:
        pnpkit.solve(**kwargs)
    e = caught.value
    assert isinstance(e, pnpkit.PnpError) and isinstance(e, ValueError)
    assert (e.code, e.status) == ("invalid_input", 9)
    assert name in e.message, e.message


def test_solve_problem_refuses_unknown_fields_and_non_objects():
    with pytest.raises(pnpkit.InvalidInput, match='unknown field "tolerence"'):
        pnpkit.solve_problem({"object_points": M, "image_points": m, "tolerence": 1e-6})
    with pytest.raises(pnpkit.InvalidInput, match="JSON object"):
        pnpkit.solve_problem([M, m])


def test_the_other_calls_check_their_arguments():
    for call, args, name in [
        (pnpkit.p3p, (M[:2], M), "object_points"),
        (pnpkit.mirror_pose, (M, np.eye(3), [0, 0]), "t"),
        (pnpkit.pose_from_depths, (M, [[0, 0, 1]] * 3, [1, 2]), "depths"),
        (pnpkit.depths_from_pose, (M, [[0, 0, 1]] * 2, np.eye(3), [0, 0, 1]), "rays"),
        (pnpkit.common_depth_ratios, ([[1, 2, 3]],), "coefficients"),
        (pnpkit.construct_theorem3, (M, "2"), "height"),
        (pnpkit.ransac_options_for_kind, ("none",), "kind"),
    ]:
        with pytest.raises(pnpkit.InvalidInput, match=name):
            call(*args)


def test_array_forms_give_the_same_result():
    p = gen.scene(np.random.default_rng(11), "forms", 6, image="pixels")
    expected = pnpkit.solve(p["object_points"], p["image_points"], intrinsics=p["intrinsics"])
    M64 = np.array(p["object_points"])
    forms = [tuple(map(tuple, p["object_points"])), M64, np.asfortranarray(M64),
             np.concatenate([M64, M64], axis=1)[:, :3]]  # non-contiguous
    for points in forms:
        assert pnpkit.solve(points, np.array(p["image_points"]), intrinsics=p["intrinsics"]) == expected
    ints = pnpkit.solve([[0, 0, 0], [3, 0, 0], [1, 2, 0]], [[0, 0], [1, 0], [0, 1]])
    assert ints == pnpkit.solve(np.array([[0, 0, 0], [3, 0, 0], [1, 2, 0]], dtype=np.int32),
                                np.array([[0, 0], [1, 0], [0, 1]], dtype=np.float32))
