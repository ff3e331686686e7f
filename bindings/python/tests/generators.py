"""Seeded problems of every route, as problem dicts of the JSON format (numbers as plain floats).
Test code: the package itself has no maths."""
import numpy as np

K = {"fx": 800.0, "fy": 780.0, "cx": 320.0, "cy": 240.0, "skew": 0.5}
TRIANGLE = [[1.0, 0.0, 0.0], [-0.5, 0.8660254037844386, 0.0], [-0.5, -0.8660254037844386, 0.0]]
NORMALIZED = [[0.5, 0.0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]]


def _unit(v):
    return v / np.linalg.norm(v)


def _look_at(center):
    """A camera at `center` looking at the origin: rows right, down, forward (det +1)."""
    f = _unit(-center)
    r = _unit(np.cross(f, [0, 0, 1] if abs(f[2]) < 0.9 else [0, 1, 0]))
    R = np.array([r, np.cross(f, r), f])
    return R, -R @ center


def scene(rng, id, n, points="general", image="normalized", noise=0.0):
    """n points around the origin ("general" in [-1, 1]^3, "coplanar" z = 0, "collinear"), seen from
    4 to 8 away, as normalized points, pixels (K) or bearings (scaled rays), with Gaussian pixel noise."""
    direction, line = _unit(rng.normal(size=3)), _unit(rng.normal(size=3))
    if points == "collinear":
        M = np.outer(rng.uniform(-1.5, 1.5, n), line)
    else:
        M = rng.uniform(-1, 1, (n, 3))
        if points == "coplanar":
            M[:, 2] = 0
    R, t = _look_at(rng.uniform(4, 8) * direction)
    X = M @ R.T + t
    problem = {"id": id, "object_points": M.tolist()}
    if image == "bearings":
        problem["bearings"] = (X * rng.uniform(0.5, 2, (n, 1))).tolist()
    elif image == "pixels":
        u = K["fx"] * X[:, 0] / X[:, 2] + K["skew"] * X[:, 1] / X[:, 2] + K["cx"] + noise * rng.normal(size=n)
        v = K["fy"] * X[:, 1] / X[:, 2] + K["cy"] + noise * rng.normal(size=n)
        problem["image_points"] = np.stack([u, v], axis=1).tolist()
        problem["intrinsics"] = dict(K)
    else:
        problem["image_points"] = (X[:, :2] / X[:, 2:] + noise / 800 * rng.normal(size=(n, 2))).tolist()
    return problem


def with_outliers(rng, problem, every):
    """The images of every `every`-th point moved far off."""
    side = "bearings" if "bearings" in problem else "image_points"
    scale = 100 if "intrinsics" in problem else 0.2
    x = np.array(problem[side])
    x[::every] += scale * rng.uniform(0.5, 1, x[::every].shape) * np.sign(rng.normal(size=x[::every].shape))
    return {**problem, side: x.tolist()}


def distance_problem(rng, id):
    """A P3P scene posed under Def 1: distances d_ij and ray angles theta_ij."""
    p = scene(rng, id, 3, image="bearings")
    M, m = np.array(p["object_points"]), np.array(p["bearings"])
    d = np.linalg.norm(M[:, None] - M[None], axis=2)
    cross = np.linalg.norm(np.cross(m[:, None], m[None]), axis=2)
    theta = np.arctan2(cross, np.einsum("ik,jk->ij", m, m))
    np.fill_diagonal(theta, 0)
    return {"id": id, "distances": d.tolist(), "ray_angles": theta.tolist()}


def generated(seed=0x5EED):
    """Problems of every route: P3P, P4P and more, coplanar, collinear, noisy, bearings, pixels,
    distances, definitions subsets, RANSAC with outliers."""
    rng = np.random.default_rng(seed)
    out = []
    for image in ("normalized", "pixels", "bearings"):
        out += [scene(rng, f"p3p-{image}-{i}", 3, image=image) for i in range(15)]
        out += [scene(rng, f"exact-{n}-{image}", n, image=image) for n in (4, 5, 6)]
        out.append(scene(rng, f"coplanar-4-{image}", 4, points="coplanar", image=image))
    for i, definitions in enumerate([["distance"], ["rotation"], ["orthogonal"], ["orthogonal", "distance"]]):
        out.append({**scene(rng, f"definitions-{i}", 3), "definitions": definitions, "tolerance": 1e-7})
    for n in (4, 6, 10, 20):
        out += [scene(rng, f"noisy-{n}-{i}", n, image="pixels", noise=1.0) for i in range(3)]
        out.append(scene(rng, f"noisy-{n}-normalized", n, noise=1.0))
    out += [scene(rng, f"coplanar-noisy-{n}", n, points="coplanar", image="pixels", noise=0.5) for n in (5, 8)]
    out += [scene(rng, f"collinear-{n}", n, points="collinear") for n in (3, 4, 5)]
    out += [distance_problem(rng, f"distances-{i}") for i in range(10)]
    for image, threshold in (("pixels", {"threshold_px": 2}), ("normalized", {"threshold": 0.003}),
                             ("bearings", {"threshold": 0.003})):
        for every in (3, 5):
            p = with_outliers(rng, scene(rng, f"ransac-{image}-{every}", 25, image=image, noise=0.5), every)
            out.append({**p, "ransac": {**threshold, "seed": every, "confidence": 0.99, "max_iterations": 500}})
    return out
