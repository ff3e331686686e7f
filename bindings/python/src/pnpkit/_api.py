"""The Python API over the C ABI: one function per PNP_API function (C_FUNCTIONS), arguments named
as the JSON format names them, results as plain dicts and lists shaped like `pnpkit solve`'s JSON
(cli/json_io.cpp), PnpError for every failing status. No maths here.
"""
import ctypes
import math
from collections.abc import Mapping

import numpy as np

from . import _abi
from . import _inputs as inp
from ._library import load_library
from .errors import InvalidInput, error

# Each C function of pnpkit.h and the Python function that wraps it.
C_FUNCTIONS = {
    "pnp_status_string": "status_string",
    "pnp_status_name": "status_name",
    "pnp_version": "version",
    "pnp_options_default": "default_options",
    "pnp_case_name": "case_name",
    "pnp_case_meaning": "case_meaning",
    "pnp_solve": "solve",
    "pnp_classify": "classify",
    "pnp_rays": "rays",
    "pnp_distances_from_depths": "distances_from_depths",
    "pnp_depths_from_distances": "depths_from_distances",
    "pnp_depths_from_pose": "depths_from_pose",
    "pnp_pose_from_depths": "pose_from_depths",
    "pnp_mirror_pose": "mirror_pose",
    "pnp_p3p": "p3p",
    "pnp_p3p_batch": "p3p_batch",
    "pnp_construct_theorem3": "construct_theorem3",
    "pnp_family_pose": "family_pose",
    "pnp_depth_ratio_quartics": "depth_ratio_quartics",
    "pnp_common_depth_ratios": "common_depth_ratios",
    "pnp_construct_mirror_pair": "construct_mirror_pair",
    "pnp_solution_count_atlas": "solution_count_atlas",
    "pnp_ransac_options_default": "default_ransac_options",
    "pnp_ransac_options_for_kind": "ransac_options_for_kind",
    "pnp_ransac": "ransac",
}

# The fields of a problem object (json-format.md); "construction" (written by `pnpkit construct`)
# is informational and ignored, as by the CLI.
PROBLEM_FIELDS = ("id", "object_points", "image_points", "intrinsics", "bearings", "distances", "ray_angles",
                  "definitions", "tolerance", "ransac", "construction")
_KINDS = {"normalized": _abi.PNP_IMAGE_NORMALIZED, "pixels": _abi.PNP_IMAGE_PIXELS,
          "bearings": _abi.PNP_IMAGE_BEARINGS}


def _ptr(a, ctype=ctypes.c_double):
    return a.ctypes.data_as(ctypes.POINTER(ctype))


def _text(raw):
    return raw.decode("utf-8", errors="replace")


def _vec(xs):
    return [xs[0], xs[1], xs[2]]


def _mat(xs):
    return [[xs[0], xs[1], xs[2]], [xs[3], xs[4], xs[5]], [xs[6], xs[7], xs[8]]]


def _index(i):
    return None if i < 0 else i


def _check(lib, status, call, message=""):
    """Raises unless PNP_OK, with the call's message, or its status in words where it gives none."""
    if status != _abi.PNP_OK:
        raise error(lib, status, message or f"{call}: {_text(lib.pnp_status_string(status))}")


def _first_not_finite(arrays):
    """'name[i][j] is NaN' for the first NaN or infinity among (name, array) pairs, else ''. For the
    calls that have no message of their own."""
    for name, a in arrays:
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            where = name + "".join(f"[{i}]" for i in bad[0])
            return f"{where} is {'NaN' if math.isnan(a[tuple(bad[0])]) else 'infinite'}"
    return ""


class _Problem:
    """pnp_problem_t and the arrays it points into (kept alive with it), from the arguments of
    solve(), checked in the order of the CLI's problem_from_json."""

    def __init__(self, object_points, image_points, intrinsics, bearings, distances, ray_angles):
        sides = [name for name, v in (("image_points", image_points), ("bearings", bearings)) if v is not None]
        if distances is not None or ray_angles is not None:
            sides.append("distances" if distances is not None else "ray_angles")
        if not sides:
            raise inp.invalid("no image side: give image_points (with or without intrinsics), bearings, or "
                              "distances with ray_angles")
        if len(sides) > 1:
            both = ", ".join(sides[:-1]) + " and " + sides[-1]
            raise inp.invalid(f"{both} {'are both' if len(sides) == 2 else 'are all'} given: give exactly one image "
                              "side (image_points, bearings, or distances with ray_angles)")
        if intrinsics is not None and image_points is None:
            raise inp.invalid("intrinsics is given without image_points")
        p = self.struct = _abi.pnp_problem_t()
        self.has_points = distances is None and ray_angles is None
        if not self.has_points:
            if distances is None:
                raise inp.invalid("distances is missing (ray_angles is given)")
            if ray_angles is None:
                raise inp.invalid("ray_angles is missing (distances is given)")
            if object_points is not None:
                raise inp.invalid("object_points is given with distances and ray_angles: a distance problem "
                                  "leaves it out")
            self.distances, self.ray_angles = inp.square(distances, "distances"), inp.square(ray_angles, "ray_angles")
            self.n = self.distances.shape[0]
            if self.ray_angles.shape[0] != self.n:
                raise inp.invalid(f"ray_angles has {self.ray_angles.shape[0]} rows but distances has {self.n}")
            self.kind = _abi.PNP_IMAGE_NONE
            p.distances, p.ray_angles = _ptr(self.distances), _ptr(self.ray_angles)
        else:
            self.object_points = inp.rows(object_points, "object_points", 3)
            self.n = self.object_points.shape[0]
            if image_points is not None:
                self.image = inp.rows(image_points, "image_points", 2, self.n)
                self.kind = _abi.PNP_IMAGE_NORMALIZED if intrinsics is None else _abi.PNP_IMAGE_PIXELS
                if intrinsics is not None:
                    p.intrinsics = inp.intrinsics(intrinsics)
            else:
                self.image = inp.rows(bearings, "bearings", 3, self.n)
                self.kind = _abi.PNP_IMAGE_BEARINGS
            p.object_points, p.image_points = _ptr(self.object_points), _ptr(self.image)
        p.n = self.n
        p.image_kind = self.kind

    def arrays(self):
        """(name, array) of the inputs, for _first_not_finite."""
        if not self.has_points:
            return [("distances", self.distances), ("ray_angles", self.ray_angles)]
        return [("object_points", self.object_points), ("bearings" if self.kind == _abi.PNP_IMAGE_BEARINGS
                                                         else "image_points", self.image)]


def _options(lib, definitions, tolerance):
    """pnp_options_default, then the definitions and tolerance given."""
    o = _abi.pnp_options_t()
    lib.pnp_options_default(ctypes.byref(o))
    if definitions is not None:
        o.definitions = inp.definitions(definitions)
    if tolerance is not None:
        o.tolerance = inp.number(tolerance, "tolerance")
    return o


def _distance_only(options, definitions, problem):
    """Only distance solutions are asked of a distance problem: the default becomes Def 1 alone,
    and asking for more is refused, as by the CLI."""
    if problem.has_points:
        return
    if definitions is None:
        options.definitions = _abi.PNP_DEF_DISTANCE
    elif options.definitions != _abi.PNP_DEF_DISTANCE:
        asked = "rotation" if options.definitions & _abi.PNP_DEF_ROTATION else "orthogonal"
        raise inp.invalid(f'definitions asks for "{asked}", which needs object_points: a distance problem has '
                          'only "distance" solutions')


def _explain(lib, problem, status):
    """For a call with no message of its own that failed with `status` on `problem`: the message
    pnp_solve gives when it fails the same way (zero capacities: a size query), else ''."""
    if status in (_abi.PNP_OK, _abi.PNP_ERR_BUFFER_TOO_SMALL):
        return ""
    r = _abi.pnp_result_t()
    if lib.pnp_solve(ctypes.byref(problem.struct), None, ctypes.byref(r)) == status:
        return _text(r.message)
    return _first_not_finite(problem.arrays()) if status == _abi.PNP_ERR_NOT_FINITE else ""


# ---- Names ----

def version():
    """pnp_version(): "MAJOR.MINOR.PATCH" of the loaded library."""
    return _text(load_library().pnp_version())


def status_string(status):
    """A pnp_status_t in English."""
    return _text(load_library().pnp_status_string(inp.integer(status, "status", -2 ** 31, 2 ** 31 - 1)))


def status_name(status):
    """A pnp_status_t's JSON code, e.g. "not_finite"."""
    return _text(load_library().pnp_status_name(inp.integer(status, "status", -2 ** 31, 2 ** 31 - 1)))


def case_name(case):
    """"i" to "iv" for a pnp_case_t; "" otherwise."""
    return _text(load_library().pnp_case_name(inp.integer(case, "case", -2 ** 31, 2 ** 31 - 1)))


def case_meaning(case):
    """A case's geometric meaning in words; "" otherwise."""
    return _text(load_library().pnp_case_meaning(inp.integer(case, "case", -2 ** 31, 2 ** 31 - 1)))


def default_options():
    """pnp_options_default: {"tolerance", "definitions"}."""
    o = _abi.pnp_options_t()
    load_library().pnp_options_default(ctypes.byref(o))
    return {"tolerance": o.tolerance, "definitions": [d for d, bit in inp.DEFINITIONS.items() if o.definitions & bit]}


# ---- Solving ----

def _configuration(c):
    out = {
        "n": c.n,
        "points": _abi.POINT_CONFIGURATIONS.get(c.points, ""),
        "rays": _abi.RAY_CONFIGURATIONS.get(c.rays, ""),
        "notes": [_text(c.notes[k].value) for k in range(min(c.note_count, _abi.PNP_MAX_NOTES))],
        "ill_conditioned": bool(c.ill_conditioned),
        "condition_number": c.condition_number,
    }
    if c.n >= 4:
        out["triple"] = list(c.triple)
    return out


def _family(f):
    return {"line_point": _vec(f.line_point), "line_direction": _vec(f.line_direction),
            "circle_center": _vec(f.circle_center), "circle_radius": f.circle_radius}


def _mirror_pair(m):
    return {"orthogonal": [_index(m.orthogonal[0]), _index(m.orthogonal[1])], "rotation": _index(m.rotation),
            "line_distance": m.line_distance, "image_spread": m.image_spread,
            "only_solutions": bool(m.only_solutions)}


class _Sets:
    """The four solution buffers of a pnp_result_t and the arrays behind them."""
    NAMES = ("distance", "rotation", "orthogonal", "least_squares")

    def __init__(self, result, n, capacities):
        self.n, self.keep = n, []
        for name, capacity in zip(self.NAMES, capacities):
            b = getattr(result, name)
            solutions = (_abi.pnp_solution_t * capacity)()
            depths, distances = np.zeros(capacity * n), np.zeros(capacity * n)
            self.keep.append((solutions, depths, distances))
            b.solutions = ctypes.cast(solutions, ctypes.POINTER(_abi.pnp_solution_t))
            b.depths, b.distances, b.capacity = _ptr(depths), _ptr(distances), capacity


def _read_result(r, sets, problem, case_texts):
    n = problem.n

    def ratios_residual_case(s):
        name, meaning = case_texts(s.p3p_case)
        return {"y2": s.y2, "y3": s.y3, "residual": s.residual, "case": name, "case_meaning": meaning}

    def solution_set(k, one, family=None):
        b = getattr(r, _Sets.NAMES[k])
        out = {"count": b.count, "upper_bound": None if b.upper_bound < 0 else b.upper_bound}
        if family is not None:
            out["family"] = _family(family)
        solutions, depths, distances = sets.keep[k]
        out["solutions"] = [one(solutions[j], depths[j * n:(j + 1) * n].tolist(),
                                distances[j * n:(j + 1) * n].tolist()) for j in range(b.count)]
        return out

    def pose(orthogonal):
        def one(s, depths, distances):
            o = {"R": _mat(s.R), "t": _vec(s.t), "center": _vec(s.center)}
            if orthogonal:
                o["det"] = s.det
                o["mirror_of"] = _index(s.mirror_of)
            o["depths"], o["distances"] = depths, distances
            o.update(ratios_residual_case(s))
            return o
        return one

    def least_squares(s, _depths, _distances):
        o = {"R": _mat(s.R), "t": _vec(s.t), "center": _vec(s.center), "residual": s.residual, "cost": s.cost}
        if not math.isnan(s.rms_px):  # NaN without intrinsics: the CLI leaves rms_px out
            o["rms_px"] = s.rms_px
        return o

    out = {"configuration": _configuration(r.configuration)}
    family = r.family if r.family.present else None
    if r.distance.requested:
        out["distance"] = solution_set(0, lambda s, _d, distances: {"distances": distances, **ratios_residual_case(s)})
    if problem.has_points:
        if r.rotation.requested:
            out["rotation"] = solution_set(1, pose(False), family)
        if r.orthogonal.requested:
            out["orthogonal"] = solution_set(2, pose(True), family)
    if r.mirror_pair.present:
        out["mirror_pair"] = _mirror_pair(r.mirror_pair)
    if r.least_squares.requested:
        out["least_squares"] = {"solutions": solution_set(3, least_squares)["solutions"]}
    return out


def _case_texts(lib):
    cache = {}

    def texts(c):
        if c not in cache:
            cache[c] = (_text(lib.pnp_case_name(c)), _text(lib.pnp_case_meaning(c)))
        return cache[c]
    return texts


def solve(object_points=None, image_points=None, *, intrinsics=None, bearings=None, distances=None,
          ray_angles=None, definitions=None, tolerance=None, ransac=None, id=None):
    """Every solution under each requested definition: the dict `pnpkit solve` prints for the same
    problem, key for key, with "ransac" when `ransac` options are given.

    Give the image side in exactly one form: image_points (n x 2) with intrinsics
    ({"fx", "fy", "cx", "cy", "skew"}) for pixels, image_points alone for normalized coordinates,
    bearings (n x 3), or distances and ray_angles (n x n, no object_points) for a problem posed
    under Def 1. definitions: a subset of ("distance", "rotation", "orthogonal"); None means all
    three (only "distance" for a distance problem). tolerance: None means pnp_options_default's
    (1e-9 rad). ransac: {"threshold_px" (with intrinsics) or "threshold" (without), "confidence",
    "max_iterations", "seed"}, as in the JSON format. id is echoed as result["id"].
    """
    lib = load_library()
    if id is not None and not isinstance(id, str):
        raise inp.invalid("id is not a string")
    # The checks in the order of the CLI's problem_from_json, which decides which error a problem
    # with several gets.
    options = _options(lib, definitions, tolerance)
    ransac_fields = None if ransac is None else inp.ransac_options(ransac, intrinsics is not None)
    problem = _Problem(object_points, image_points, intrinsics, bearings, distances, ray_angles)
    _distance_only(options, definitions, problem)
    r = _abi.pnp_result_t()
    # PNP_MAX_SOLUTIONS per set makes one call enough, except for a long least-squares list: then
    # the call says how many, and runs again. Past PNP_MAX_SOLVE_POINTS pnp_solve refuses n before
    # it reads a buffer, so none is allocated for it.
    capacity = _abi.PNP_MAX_SOLUTIONS if problem.n <= _abi.PNP_MAX_SOLVE_POINTS else 0
    sets = _Sets(r, problem.n, [capacity] * 4)
    status = lib.pnp_solve(ctypes.byref(problem.struct), ctypes.byref(options), ctypes.byref(r))
    if status == _abi.PNP_ERR_BUFFER_TOO_SMALL:
        sets = _Sets(r, problem.n, [getattr(r, name).count for name in _Sets.NAMES])
        status = lib.pnp_solve(ctypes.byref(problem.struct), ctypes.byref(options), ctypes.byref(r))
    _check(lib, status, "pnp_solve", _text(r.message))
    out = {"id": id}
    out.update(_read_result(r, sets, problem, _case_texts(lib)))
    if ransac_fields is not None:
        out["ransac"] = _run_ransac(lib, problem, ransac_fields)
    return out


def solve_problem(problem):
    """solve() of a problem object of the JSON format (a dict, as json.loads gives a line of a
    .jsonl file); unknown fields are refused, as by the CLI."""
    if not isinstance(problem, Mapping):
        raise inp.invalid("a problem must be a JSON object")
    if "id" in problem and not isinstance(problem["id"], str):
        raise inp.invalid("id is not a string")
    for k in problem:
        if k not in PROBLEM_FIELDS:
            raise inp.invalid(f'unknown field "{k}"')
    return solve(**{k: v for k, v in problem.items() if k != "construction"})


def classify(object_points=None, image_points=None, *, intrinsics=None, bearings=None, distances=None,
             ray_angles=None, tolerance=None):
    """The configuration alone ("n", "points", "rays", "notes", ...): coincident points and rays
    are classified, not refused."""
    lib = load_library()
    problem = _Problem(object_points, image_points, intrinsics, bearings, distances, ray_angles)
    options = _options(lib, None, tolerance)
    _distance_only(options, None, problem)
    r = _abi.pnp_result_t()
    _check(lib, lib.pnp_classify(ctypes.byref(problem.struct), ctypes.byref(options), ctypes.byref(r)),
           "pnp_classify", _text(r.message))
    return _configuration(r.configuration)


def _ransac_struct(lib, kind, fields):
    """pnp_ransac_options_for_kind(kind), overridden by the fields given."""
    o = _abi.pnp_ransac_options_t()
    if kind == _abi.PNP_IMAGE_NONE:
        lib.pnp_ransac_options_default(ctypes.byref(o))  # pnp_ransac refuses the problem, with its message
    else:
        _check(lib, lib.pnp_ransac_options_for_kind(kind, ctypes.byref(o)), "pnp_ransac_options_for_kind")
    for k, v in fields.items():
        setattr(o, k, v)
    return o


def _run_ransac(lib, problem, fields):
    o = _ransac_struct(lib, problem.kind, fields)
    r = _abi.pnp_ransac_result_t()
    mask = np.zeros(problem.n, dtype=np.uint8)
    _check(lib, lib.pnp_ransac(ctypes.byref(problem.struct), ctypes.byref(o), ctypes.byref(r),
                               _ptr(mask, ctypes.c_ubyte)), "pnp_ransac", _text(r.message))
    out = {"inliers": np.flatnonzero(mask).tolist(), "iterations": r.iterations, "R": _mat(r.R), "t": _vec(r.t),
           "center": _vec(r.center)}
    if problem.kind == _abi.PNP_IMAGE_PIXELS:
        out["rms_px"] = r.rms_px
    out["residual"] = r.residual
    return out


def ransac(object_points=None, image_points=None, *, intrinsics=None, bearings=None, threshold=None,
           confidence=None, max_iterations=None, seed=None):
    """Robust estimation with outliers (n >= 4): the pose most points fit within `threshold`
    (pixels with intrinsics; normalized image units without; radians for bearings), refined on its
    inliers. What solve(..., ransac=...) puts under "ransac". Options left None take
    ransac_options_for_kind's defaults (2 px, or 0.0025; confidence 0.999; 10000; seed 0)."""
    lib = load_library()
    fields = {}
    if threshold is not None:
        fields["threshold"] = inp.number(threshold, "threshold")
    if confidence is not None:
        fields["confidence"] = inp.number(confidence, "confidence")
    if max_iterations is not None:
        fields["max_iterations"] = inp.integer(max_iterations, "max_iterations", 0, _abi.SIZE_MAX)
    if seed is not None:
        fields["seed"] = inp.integer(seed, "seed", 0, 2 ** 64 - 1)
    problem = _Problem(object_points, image_points, intrinsics, bearings, None, None)
    return _run_ransac(lib, problem, fields)


def _ransac_defaults(o):
    return {"threshold": o.threshold, "confidence": o.confidence, "max_iterations": o.max_iterations, "seed": o.seed}


def default_ransac_options():
    """pnp_ransac_options_default: threshold 2 (pixels), confidence 0.999, 10000 iterations, seed 0."""
    o = _abi.pnp_ransac_options_t()
    load_library().pnp_ransac_options_default(ctypes.byref(o))
    return _ransac_defaults(o)


def ransac_options_for_kind(kind):
    """The defaults for "pixels" (threshold 2 px), "normalized" or "bearings" (0.0025): what
    ransac() uses for options left None."""
    if kind not in _KINDS:
        raise inp.invalid(f'kind {kind!r} is not one of "pixels", "normalized", "bearings"')
    lib = load_library()
    o = _abi.pnp_ransac_options_t()
    _check(lib, lib.pnp_ransac_options_for_kind(_KINDS[kind], ctypes.byref(o)), "pnp_ransac_options_for_kind")
    return _ransac_defaults(o)


# ---- Conversions (Result 1, Section 3) ----

def rays(object_points=None, image_points=None, *, intrinsics=None, bearings=None):
    """The rays m_i of a problem (n x 3): (u, v, 1) of normalized points, K^-1 (u, v, 1) of pixels,
    the bearings as given."""
    lib = load_library()
    problem = _Problem(object_points, image_points, intrinsics, bearings, None, None)
    out = np.zeros(3 * problem.n)
    status = lib.pnp_rays(ctypes.byref(problem.struct), _ptr(out), out.size)
    _check(lib, status, "pnp_rays", _explain(lib, problem, status))
    return out.reshape(problem.n, 3).tolist()


def _per_point(call, rays_, values, name):
    lib = load_library()
    m = inp.rows(rays_, "rays", 3)
    x = inp.array(values, name, (m.shape[0],))
    out = np.zeros(m.shape[0])
    status = getattr(lib, call)(m.shape[0], _ptr(m), _ptr(x), _ptr(out))
    _check(lib, status, call, _first_not_finite([("rays", m), (name, x)]))
    return out.tolist()


def distances_from_depths(rays, depths):
    """X_i = |x_i| |m_i|."""
    return _per_point("pnp_distances_from_depths", rays, depths, "depths")


def depths_from_distances(rays, distances):
    """x_i = X_i / |m_i|."""
    return _per_point("pnp_depths_from_distances", rays, distances, "distances")


def _pose_inputs(R, t):
    return inp.array(R, "R", (3, 3)), inp.array(t, "t", (3,))


def depths_from_pose(object_points, rays, R, t):
    """x_i from (3.2) given a pose: X_cam = R M + t."""
    lib = load_library()
    M = inp.rows(object_points, "object_points", 3)
    m = inp.rows(rays, "rays", 3, M.shape[0])
    R_, t_ = _pose_inputs(R, t)
    out = np.zeros(M.shape[0])
    status = lib.pnp_depths_from_pose(M.shape[0], _ptr(M), _ptr(m), _ptr(R_), _ptr(t_), _ptr(out))
    _check(lib, status, "pnp_depths_from_pose",
           _first_not_finite([("object_points", M), ("rays", m), ("R", R_), ("t", t_)]))
    return out.tolist()


def pose_from_depths(object_points, rays, depths):
    """{"R", "t"}, det R = +1, from the depths of the first three points (3.5)."""
    lib = load_library()
    M = inp.rows(object_points, "object_points", 3)
    m = inp.rows(rays, "rays", 3, M.shape[0])
    x = inp.array(depths, "depths", (M.shape[0],))
    R, t = np.zeros(9), np.zeros(3)
    status = lib.pnp_pose_from_depths(M.shape[0], _ptr(M), _ptr(m), _ptr(x), _ptr(R), _ptr(t))
    _check(lib, status, "pnp_pose_from_depths",
           _first_not_finite([("object_points", M), ("rays", m), ("depths", x)]))
    return {"R": _mat(R.tolist()), "t": t.tolist()}


def mirror_pose(triangle, R, t):
    """{"R", "t"} of the pose reflected across the plane of the triangle M1 M2 M3 (the Def 3 twin)."""
    lib = load_library()
    tri = inp.array(triangle, "triangle", (3, 3))
    R_, t_ = _pose_inputs(R, t)
    R_out, t_out = np.zeros(9), np.zeros(3)
    status = lib.pnp_mirror_pose(_ptr(tri), _ptr(R_), _ptr(t_), _ptr(R_out), _ptr(t_out))
    _check(lib, status, "pnp_mirror_pose", _first_not_finite([("triangle", tri), ("R", R_), ("t", t_)]))
    return {"R": _mat(R_out.tolist()), "t": t_out.tolist()}


# ---- Fast P3P ----

def p3p(object_points, bearings):
    """The Def 2 poses of a P3P problem alone, [{"R", "t"}, ...] (at most 4), with no
    classification: bearings are the rays m_i, any nonzero length ((u, v, 1) of normalized image
    points serve)."""
    lib = load_library()
    M = inp.array(object_points, "object_points", (3, 3))
    m = inp.array(bearings, "bearings", (3, 3))
    R, t, count = np.zeros(9 * _abi.PNP_P3P_MAX_POSES), np.zeros(3 * _abi.PNP_P3P_MAX_POSES), ctypes.c_size_t()
    status = lib.pnp_p3p(_ptr(M), _ptr(m), _ptr(R), _ptr(t), ctypes.byref(count))
    if status != _abi.PNP_OK:
        # pnp_p3p has no message: pnp_solve's, on the same points, names what is wrong.
        _check(lib, status, "pnp_p3p", _explain(lib, _Problem(M, None, None, m, None, None), status))
    return [{"R": _mat(R[9 * k:9 * k + 9].tolist()), "t": t[3 * k:3 * k + 3].tolist()} for k in range(count.value)]


def _problems(value, name):
    """k P3P problems' 9 doubles, given as k x 9 or k x 3 x 3."""
    try:
        return inp.array(value, name, (None, 9))
    except InvalidInput:
        return inp.array(value, name, (None, 3, 3)).reshape(-1, 9)


def p3p_batch(object_points, bearings, threads=1):
    """pnp_p3p over many problems: object_points and bearings k x 3 x 3 (or k x 9). NumPy arrays
    out: {"counts": (k,) uint8, "R": (k, 4, 3, 3), "t": (k, 4, 3), "status"}; problem i's poses
    are R[i, :counts[i]]. status is "ok", or the name of the first problem's failing status (its
    count is 0; the others are solved). threads: 0 for the hardware's concurrency."""
    lib = load_library()
    M = _problems(object_points, "object_points")
    m = _problems(bearings, "bearings")
    k = M.shape[0]
    if m.shape[0] != k:
        raise inp.invalid(f"bearings holds {m.shape[0]} problems but object_points holds {k}")
    th = inp.integer(threads, "threads", 0, 2 ** 32 - 1)
    R, t = np.zeros((k, _abi.PNP_P3P_MAX_POSES, 3, 3)), np.zeros((k, _abi.PNP_P3P_MAX_POSES, 3))
    counts = np.zeros(k, dtype=np.uint8)
    status = lib.pnp_p3p_batch(k, _ptr(M), _ptr(m), _ptr(R), _ptr(t), _ptr(counts, ctypes.c_ubyte), th)
    if status in (_abi.PNP_ERR_NULL_POINTER, _abi.PNP_ERR_INVALID_COUNT, _abi.PNP_ERR_INTERNAL):
        _check(lib, status, "pnp_p3p_batch")
    return {"counts": counts, "R": R, "t": t, "status": _text(lib.pnp_status_name(status))}


# ---- Constructors ----

def construct_theorem3(triangle, height):
    """Theorem 3's four-solution configuration over the triangle M1 M2 M3, at height h (Section 4).
    "problem" is what the constructed camera sees, ready for solve_problem()."""
    lib = load_library()
    tri = inp.array(triangle, "triangle", (3, 3))
    out = _abi.pnp_theorem3_t()
    _check(lib, lib.pnp_construct_theorem3(_ptr(tri), inp.number(height, "height"), ctypes.byref(out)),
           "pnp_construct_theorem3", _text(out.message))
    count = min(out.solution_count, 4)
    return {
        "case": out.case_number,
        "right_angle_vertex": _index(out.right_angle_vertex),
        "foot": _vec(out.foot),
        "center": _vec(out.center),
        "camera_R": _mat(out.camera_R),
        "camera_t": _vec(out.camera_t),
        "problem": {"object_points": tri.tolist(), "bearings": [_vec(out.bearings[3 * i:3 * i + 3]) for i in range(3)]},
        "distances": [_vec(out.distances[k]) for k in range(count)],
        "R": [_mat(out.R[k]) for k in range(count)],
        "t": [_vec(out.t[k]) for k in range(count)],
        "geometric_count": out.geometric_count,
    }


def construct_mirror_pair(object_points, image_points=None, *, solution, lambdas, intrinsics=None, bearings=None):
    """Result 3's configuration: the P3P problem plus points M_{3+k} = O + lambda_k (O' - O) on the
    line through rotation solution `solution`'s optical centre O and its mirror O'. A problem dict
    with the same image side."""
    lib = load_library()
    problem = _Problem(object_points, image_points, intrinsics, bearings, None, None)
    index = inp.integer(solution, "solution", -2 ** 31, 2 ** 31 - 1)
    ls = inp.array(lambdas, "lambdas", (None,))
    width = 3 if problem.kind == _abi.PNP_IMAGE_BEARINGS else 2
    n_out = ctypes.c_size_t()
    capacity, M, m = 0, np.zeros(0), np.zeros(0)
    for _ in range(2):  # a size query, then the call
        status = lib.pnp_construct_mirror_pair(ctypes.byref(problem.struct), index, _ptr(ls), ls.size, _ptr(M),
                                               _ptr(m), capacity, ctypes.byref(n_out))
        if status != _abi.PNP_ERR_BUFFER_TOO_SMALL:
            break
        capacity = n_out.value
        M, m = np.zeros(3 * capacity), np.zeros(width * capacity)
    message = _explain(lib, problem, status) or _first_not_finite([("lambdas", ls)])
    _check(lib, status, "pnp_construct_mirror_pair", message)
    n = n_out.value
    out = {"object_points": M[:3 * n].reshape(n, 3).tolist()}
    if width == 3:
        out["bearings"] = m[:3 * n].reshape(n, 3).tolist()
    else:
        out["image_points"] = m[:2 * n].reshape(n, 2).tolist()
        if intrinsics is not None:
            out["intrinsics"] = {f: getattr(problem.struct.intrinsics, f) for f in ("fx", "fy", "cx", "cy", "skew")}
    return out


# ---- n >= 4 ----

def family_pose(object_points, image_points=None, *, family, angle, intrinsics=None, bearings=None):
    """A member of a collinear problem's family (Theorem 6): {"R", "t"} of the pose whose optical
    centre is at `angle` (radians) on the family's circle. family: result["rotation"]["family"]."""
    lib = load_library()
    inp.known_fields(family, "family", ("line_point", "line_direction", "circle_center", "circle_radius"))
    f = _abi.pnp_family_t(present=1)
    for k in ("line_point", "line_direction", "circle_center"):
        getattr(f, k)[:] = inp.array(family.get(k), f"family.{k}", (3,)).tolist()
    f.circle_radius = inp.number(family.get("circle_radius"), "family.circle_radius")
    problem = _Problem(object_points, image_points, intrinsics, bearings, None, None)
    R, t = np.zeros(9), np.zeros(3)
    status = lib.pnp_family_pose(ctypes.byref(problem.struct), ctypes.byref(f), inp.number(angle, "angle"), _ptr(R),
                                 _ptr(t))
    _check(lib, status, "pnp_family_pose", _explain(lib, problem, status))
    return {"R": _mat(R.tolist()), "t": t.tolist()}


def depth_ratio_quartics(object_points=None, image_points=None, *, intrinsics=None, bearings=None, distances=None,
                         ray_angles=None):
    """The (n-1)(n-2)/2 quartics in y2 = x2/x1 of (CN1), Section 5.2 (n >= 4):
    {"coefficients": rows of 5 ascending coefficients, "equations": [[i, j], ...]}."""
    lib = load_library()
    problem = _Problem(object_points, image_points, intrinsics, bearings, distances, ray_angles)
    rows = ctypes.c_size_t()
    capacity, coefficients, equations = 0, np.zeros(0), np.zeros(0, dtype=np.intc)
    for _ in range(2):  # a size query, then the call
        status = lib.pnp_depth_ratio_quartics(ctypes.byref(problem.struct), _ptr(coefficients),
                                              _ptr(equations, ctypes.c_int), capacity, ctypes.byref(rows))
        if status != _abi.PNP_ERR_BUFFER_TOO_SMALL:
            break
        capacity = rows.value
        coefficients, equations = np.zeros(5 * capacity), np.zeros(2 * capacity, dtype=np.intc)
    _check(lib, status, "pnp_depth_ratio_quartics", _explain(lib, problem, status))
    k = rows.value
    return {"coefficients": coefficients[:5 * k].reshape(k, 5).tolist(),
            "equations": equations[:2 * k].reshape(k, 2).tolist()}


def common_depth_ratios(coefficients):
    """The common real roots y2 of quartics (rows of five ascending coefficients), ascending."""
    lib = load_library()
    c = inp.rows(coefficients, "coefficients", 5)
    roots, count = np.zeros(_abi.PNP_MAX_DEPTH_RATIOS), ctypes.c_size_t()  # always enough: no size query
    status = lib.pnp_common_depth_ratios(_ptr(c), c.shape[0], _ptr(roots), roots.size, ctypes.byref(count))
    _check(lib, status, "pnp_common_depth_ratios", _first_not_finite([("coefficients", c)]))
    return roots[:count.value].tolist()


# ---- The solution-count atlas (Section 4) ----

def solution_count_atlas(triangle, origin, step_u, step_v, columns, rows, tolerance=None):
    """The number of Def 2 P3P solutions for the optical centre at origin + i step_u + j step_v:
    {"columns", "rows", "counts": a rows x columns uint8 NumPy array}, PNP_ATLAS_UNDEFINED (255)
    where O lies on the plane M1 M2 M3."""
    lib = load_library()
    vectors = [inp.array(triangle, "triangle", (3, 3))] + [inp.array(v, name, (3,)) for v, name in
                                                           ((origin, "origin"), (step_u, "step_u"), (step_v, "step_v"))]
    cols, rws = inp.integer(columns, "columns", 0, _abi.SIZE_MAX), inp.integer(rows, "rows", 0, _abi.SIZE_MAX)
    tol = default_options()["tolerance"] if tolerance is None else inp.number(tolerance, "tolerance")
    counts, capacity = np.zeros(0, dtype=np.uint8), 0
    for _ in range(2):  # the first call checks the sides before columns * rows bytes are allocated
        status = lib.pnp_solution_count_atlas(*[_ptr(v) for v in vectors], cols, rws, tol,
                                              _ptr(counts, ctypes.c_ubyte), capacity)
        if status != _abi.PNP_ERR_BUFFER_TOO_SMALL:
            break
        capacity = cols * rws
        counts = np.zeros(capacity, dtype=np.uint8)
    names = ("triangle", "origin", "step_u", "step_v")
    _check(lib, status, "pnp_solution_count_atlas", _first_not_finite(list(zip(names, vectors))))
    return {"columns": cols, "rows": rws, "counts": counts.reshape(rws, cols)}
