"""The rest of the API: one Python function per C function, and each agrees with pnp_solve or the
CLI on the same problem."""
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import generators as gen
import pnpkit
from conftest import CLI, REPO
from pnpkit import _abi

HEADER = (REPO / "core" / "include" / "pnpkit" / "pnpkit.h").read_text()


def close(a, b, tol=1e-9):
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=tol, atol=tol)


def test_every_c_function_has_a_python_function():
    declared = set(re.findall(r"PNP_API[^;(#]*?[ *](pnp_[a-z0-9_]+)\(", HEADER))
    assert declared == set(pnpkit.C_FUNCTIONS) == set(_abi.PROTOTYPES)
    for python_name in pnpkit.C_FUNCTIONS.values():
        assert callable(getattr(pnpkit, python_name)), python_name


def test_version_is_the_headers():
    version_h = (REPO / "core" / "include" / "pnpkit" / "version.h").read_text()
    parts = [re.search(rf"#define PNP_VERSION_{p} (\d+)", version_h).group(1) for p in ("MAJOR", "MINOR", "PATCH")]
    assert pnpkit.version() == ".".join(parts)
    assert int(parts[0]) == pnpkit.EXPECTED_MAJOR


def test_defaults():
    assert pnpkit.default_options() == {"tolerance": 1e-9, "definitions": ["distance", "rotation", "orthogonal"]}
    assert pnpkit.default_ransac_options() == {"threshold": 2.0, "confidence": 0.999, "max_iterations": 10000,
                                               "seed": 0}
    assert pnpkit.ransac_options_for_kind("bearings")["threshold"] == _abi.PNP_RANSAC_THRESHOLD_NORMALIZED
    assert [pnpkit.case_name(c) for c in range(6)] == ["", "i", "ii", "iii", "iv", ""]
    assert pnpkit.case_meaning(2) and pnpkit.case_meaning(0) == ""


def test_classify_is_solves_configuration():
    p = gen.scene(np.random.default_rng(4), "c", 5, points="coplanar", image="bearings")
    configuration = pnpkit.solve(p["object_points"], bearings=p["bearings"])["configuration"]
    del configuration["triple"]  # the route's choice, which classification alone does not make
    assert pnpkit.classify(p["object_points"], bearings=p["bearings"]) == {**configuration, "triple": [0, 1, 2]}
    coincident = pnpkit.classify([[0, 0, 0], [0, 0, 0], [1, 1, 0]], gen.NORMALIZED)  # classified, not refused
    assert coincident["points"] == "coincident"


@pytest.mark.parametrize("image", ["normalized", "pixels", "bearings"])
def test_conversions_agree_with_solve(image):
    p = gen.scene(np.random.default_rng(5), "conv", 5, image=image)
    side = {k: p[k] for k in ("image_points", "intrinsics", "bearings") if k in p}
    M = p["object_points"]
    m = pnpkit.rays(M, **side)
    if image == "bearings":
        assert m == p["bearings"]
    elif image == "normalized":
        assert m == [[u, v, 1.0] for u, v in p["image_points"]]
    result = pnpkit.solve(M, **side)
    for s in result["rotation"]["solutions"]:
        assert close(pnpkit.depths_from_pose(M, m, s["R"], s["t"]), s["depths"])
        assert close(pnpkit.distances_from_depths(m, s["depths"]), s["distances"])
        assert close(pnpkit.depths_from_distances(m, s["distances"]), s["depths"])
        pose = pnpkit.pose_from_depths(M, m, s["depths"])
        assert close(pose["R"], s["R"], 1e-7) and close(pose["t"], s["t"], 1e-7)


def test_mirror_pose_gives_the_orthogonal_twin():
    result = pnpkit.solve(gen.TRIANGLE, gen.NORMALIZED)
    solutions = result["orthogonal"]["solutions"]
    for s in solutions:
        twin = solutions[s["mirror_of"]]
        mirrored = pnpkit.mirror_pose(gen.TRIANGLE, s["R"], s["t"])
        assert close(mirrored["R"], twin["R"]) and close(mirrored["t"], twin["t"])


def test_p3p_and_its_batch_agree_with_solve():
    rng = np.random.default_rng(6)
    problems = [gen.scene(rng, f"p{i}", 3, image="bearings") for i in range(20)]
    poses = [pnpkit.p3p(p["object_points"], p["bearings"]) for p in problems]
    for p, ps in zip(problems, poses):
        rotation = pnpkit.solve(p["object_points"], bearings=p["bearings"])["rotation"]["solutions"]
        assert len(ps) == len(rotation)
        for a, b in zip(ps, rotation):
            assert close(a["R"], b["R"], 1e-7) and close(a["t"], b["t"], 1e-7)
    M = np.array([p["object_points"] for p in problems])
    m = np.array([p["bearings"] for p in problems])
    for threads in (1, 0):
        batch = pnpkit.p3p_batch(M, m, threads)
        assert batch["status"] == "ok" and batch["counts"].tolist() == [len(ps) for ps in poses]
        for i, ps in enumerate(poses):
            assert [{"R": R.tolist(), "t": t.tolist()} for R, t in zip(batch["R"][i], batch["t"][i])][:len(ps)] == ps
    M[3, 1] = M[3, 0]  # a failing problem: the others are still solved
    batch = pnpkit.p3p_batch(M.reshape(-1, 9), m.reshape(-1, 9))
    assert batch["status"] == "coincident_points" and batch["counts"][3] == 0 and batch["counts"][4] == len(poses[4])


def test_theorem3_is_the_clis_construct():
    c = pnpkit.construct_theorem3([[0, 0, 0], [3, 0, 0], [1, 2, 0]], 3)
    line = subprocess.run([str(CLI), "construct", "--triangle", *"0 0 0 3 0 0 1 2 0".split(), "--height", "3"],
                          capture_output=True, text=True, check=True).stdout
    expected = json.loads(line)
    assert c["problem"] == {"object_points": expected["object_points"], "bearings": expected["bearings"]}
    for k in ("case", "right_angle_vertex", "foot", "center", "distances", "geometric_count"):
        assert c[k] == expected["construction"][k], k
    assert pnpkit.solve_problem(c["problem"])["rotation"]["count"] == 4 == len(c["R"])


def test_mirror_pair_construction_gives_results_pair():
    problem = pnpkit.construct_mirror_pair(gen.TRIANGLE, gen.NORMALIZED, solution=0, lambdas=[0.3, 0.8])
    assert len(problem["object_points"]) == 5 and len(problem["image_points"]) == 5
    result = pnpkit.solve_problem(problem)
    assert result["mirror_pair"]["only_solutions"] is True


def test_family_pose_of_collinear_points():
    p = gen.scene(np.random.default_rng(7), "line", 4, points="collinear")
    result = pnpkit.solve(p["object_points"], p["image_points"])
    family = result["rotation"]["family"]
    assert result["rotation"]["upper_bound"] is None
    for angle in (0.0, 1.0, 4.0):
        pose = pnpkit.family_pose(p["object_points"], p["image_points"], family=family, angle=angle)
        depths = pnpkit.depths_from_pose(p["object_points"], pnpkit.rays(p["object_points"], p["image_points"]),
                                         pose["R"], pose["t"])
        assert min(depths) > 0


def test_depth_ratio_quartics_share_the_true_ratio():
    p = gen.scene(np.random.default_rng(8), "cn1", 5)
    system = pnpkit.depth_ratio_quartics(p["object_points"], p["image_points"])
    assert len(system["coefficients"]) == 6 and len(system["equations"]) == 6
    roots = pnpkit.common_depth_ratios(system["coefficients"])
    y2 = pnpkit.solve(p["object_points"], p["image_points"])["rotation"]["solutions"][0]["y2"]
    assert any(abs(r - y2) < 1e-6 * max(1, abs(y2)) for r in roots), (roots, y2)


def test_solution_count_atlas():
    atlas = pnpkit.solution_count_atlas(gen.TRIANGLE, [-2, -2, 2], [0.5, 0, 0], [0, 0.5, 0], 9, 7)
    assert atlas["counts"].shape == (7, 9) and atlas["counts"].dtype == np.uint8
    assert atlas["counts"][4, 4] == pnpkit.solve(gen.TRIANGLE, gen.NORMALIZED)["rotation"]["count"]  # O = (0, 0, 2)


def test_ransac_alone_is_solves_ransac():
    rng = np.random.default_rng(10)
    p = gen.with_outliers(rng, gen.scene(rng, "r", 30, image="pixels", noise=0.5), 4)
    options = {"threshold_px": 2.0, "seed": 3, "max_iterations": 300}
    in_solve = pnpkit.solve(p["object_points"], p["image_points"], intrinsics=p["intrinsics"], ransac=options)
    alone = pnpkit.ransac(p["object_points"], p["image_points"], intrinsics=p["intrinsics"], threshold=2.0, seed=3,
                          max_iterations=300)
    assert alone == in_solve["ransac"]
    assert not set(range(0, 30, 4)) & set(alone["inliers"])


def test_a_buffer_too_small_is_grown_and_asked_again(monkeypatch):
    # With no room at all the first pnp_solve reports the counts; the second fills them.
    p = gen.scene(np.random.default_rng(12), "ls", 6, image="pixels", noise=1.0)
    expected = pnpkit.solve(p["object_points"], p["image_points"], intrinsics=p["intrinsics"])
    monkeypatch.setattr(_abi, "PNP_MAX_SOLUTIONS", 0)
    assert pnpkit.solve(p["object_points"], p["image_points"], intrinsics=p["intrinsics"]) == expected


def run_python(code, **env):
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          env={**os.environ, **env})


def test_a_missing_library_says_what_was_tried():
    run = run_python("""
        import pnpkit
        try:
            pnpkit.version()
        except pnpkit.LibraryNotFound as e:
            assert isinstance(e, ImportError)
            print(e)
    """, PNPKIT_LIBRARY="/nonexistent/libpnpkit.so")
    assert run.returncode == 0, run.stderr
    assert "PNPKIT_LIBRARY=/nonexistent/libpnpkit.so" in run.stdout and "cmake" in run.stdout


def test_another_major_version_is_refused(tmp_path):
    cc = shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler")
    (tmp_path / "fake.c").write_text('const char* pnp_version(void) { return "99.0.0"; }\n')
    subprocess.run([cc, "-shared", "-fPIC", "-o", str(tmp_path / "libpnpkit.so"), str(tmp_path / "fake.c")], check=True)
    run = run_python("""
        import pnpkit
        try:
            pnpkit.version()
        except pnpkit.LibraryNotFound as e:
            print(e)
    """, PNPKIT_LIBRARY=str(tmp_path / "libpnpkit.so"))
    assert "99.0.0" in run.stdout and "major version 0" in run.stdout, run.stdout + run.stderr
