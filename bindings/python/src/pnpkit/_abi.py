"""pnpkit.h in ctypes: the constants, the structs field for field, and the prototypes.

Every struct mirrors the header in field order and C type, so that ctypes lays it out as the
platform's C compiler does; tests/test_layout.py compiles the header and holds each size and
offset to it.
"""
import ctypes
from ctypes import (POINTER, Structure, c_char, c_char_p, c_double, c_int, c_size_t, c_ubyte, c_uint,
                    c_ulonglong)

# ---- pnp_status_t ----
PNP_OK = 0
PNP_ERR_NULL_POINTER = 1
PNP_ERR_INVALID_COUNT = 2
PNP_ERR_NOT_FINITE = 3
PNP_ERR_INVALID_INTRINSICS = 4
PNP_ERR_INVALID_TOLERANCE = 5
PNP_ERR_COINCIDENT_POINTS = 6
PNP_ERR_COINCIDENT_RAYS = 7
PNP_ERR_BUFFER_TOO_SMALL = 8
PNP_ERR_INVALID_INPUT = 9
PNP_ERR_PARSE = 10
PNP_ERR_DEGENERATE_CONFIGURATION = 11
PNP_ERR_INTERNAL = 12
PNP_STATUS_COUNT = 13

# ---- Bounds and limits ----
PNP_MAX_SOLUTIONS = 8
PNP_MESSAGE_CAPACITY = 256
PNP_MAX_NOTES = 8
PNP_MAX_DEPTH_RATIOS = 4
PNP_MAX_POINTS = 1000000
PNP_MAX_SOLVE_POINTS = 4096
PNP_MAX_DISTANCE_POINTS = 1000
PNP_P3P_MAX_POSES = 4
SIZE_MAX = 2 ** (8 * ctypes.sizeof(c_size_t)) - 1  # the most a size_t argument holds
PNP_P3P_MAX_BATCH = SIZE_MAX // (36 * 8)
PNP_ATLAS_UNDEFINED = 255
PNP_MAX_ATLAS_SIDE = 4096
PNP_RANSAC_THRESHOLD_PX = 2.0
PNP_RANSAC_THRESHOLD_NORMALIZED = 0.0025

# ---- pnp_image_kind_t ----
PNP_IMAGE_NORMALIZED = 0
PNP_IMAGE_PIXELS = 1
PNP_IMAGE_BEARINGS = 2
PNP_IMAGE_NONE = 3

# ---- pnp_options_t.definitions ----
PNP_DEF_DISTANCE = 1
PNP_DEF_ROTATION = 2
PNP_DEF_ORTHOGONAL = 4
PNP_DEF_ALL = 7

# ---- pnp_case_t ----
PNP_CASE_I = 1
PNP_CASE_II = 2
PNP_CASE_III = 3
PNP_CASE_IV = 4

# The JSON names of pnp_point_configuration_t and pnp_ray_configuration_t, by value (the C ABI
# exports no name function for them; cli/json_io.cpp prints these).
POINT_CONFIGURATIONS = {0: "general", 1: "collinear", 2: "coincident", 3: "coplanar"}
RAY_CONFIGURATIONS = {0: "general", 1: "coplanar", 2: "coincident"}

# C enums are int-sized on every platform pnpkit builds for (c_api.cpp asserts it).
c_enum = c_int
c_double_p = POINTER(c_double)


class pnp_intrinsics_t(Structure):
    _fields_ = [("fx", c_double), ("fy", c_double), ("cx", c_double), ("cy", c_double), ("skew", c_double)]


class pnp_problem_t(Structure):
    _fields_ = [
        ("n", c_size_t),
        ("object_points", c_double_p),
        ("image_kind", c_enum),
        ("image_points", c_double_p),
        ("intrinsics", pnp_intrinsics_t),
        ("distances", c_double_p),
        ("ray_angles", c_double_p),
    ]


class pnp_options_t(Structure):
    _fields_ = [("tolerance", c_double), ("definitions", c_uint)]


class pnp_configuration_t(Structure):
    _fields_ = [
        ("n", c_size_t),
        ("points", c_enum),
        ("rays", c_enum),
        ("note_count", c_size_t),
        ("notes", (c_char * PNP_MESSAGE_CAPACITY) * PNP_MAX_NOTES),
        ("ill_conditioned", c_int),
        ("condition_number", c_double),
        ("triple", c_size_t * 3),
    ]


class pnp_solution_t(Structure):
    _fields_ = [
        ("R", c_double * 9),
        ("t", c_double * 3),
        ("center", c_double * 3),
        ("y2", c_double),
        ("y3", c_double),
        ("residual", c_double),
        ("det", c_int),
        ("mirror_of", c_int),
        ("p3p_case", c_enum),
        ("cost", c_double),
        ("rms_px", c_double),
    ]


class pnp_solution_buffer_t(Structure):
    _fields_ = [
        ("solutions", POINTER(pnp_solution_t)),
        ("depths", c_double_p),
        ("distances", c_double_p),
        ("capacity", c_size_t),
        ("count", c_size_t),
        ("upper_bound", c_int),
        ("requested", c_int),
    ]


class pnp_mirror_pair_t(Structure):
    _fields_ = [
        ("present", c_int),
        ("orthogonal", c_int * 2),
        ("rotation", c_int),
        ("line_distance", c_double),
        ("image_spread", c_double),
        ("only_solutions", c_int),
    ]


class pnp_family_t(Structure):
    _fields_ = [
        ("present", c_int),
        ("line_point", c_double * 3),
        ("line_direction", c_double * 3),
        ("circle_center", c_double * 3),
        ("circle_radius", c_double),
    ]


class pnp_result_t(Structure):
    _fields_ = [
        ("configuration", pnp_configuration_t),
        ("distance", pnp_solution_buffer_t),
        ("rotation", pnp_solution_buffer_t),
        ("orthogonal", pnp_solution_buffer_t),
        ("message", c_char * PNP_MESSAGE_CAPACITY),
        ("least_squares", pnp_solution_buffer_t),
        ("mirror_pair", pnp_mirror_pair_t),
        ("family", pnp_family_t),
    ]


class pnp_theorem3_t(Structure):
    _fields_ = [
        ("case_number", c_int),
        ("right_angle_vertex", c_int),
        ("foot", c_double * 3),
        ("center", c_double * 3),
        ("camera_R", c_double * 9),
        ("camera_t", c_double * 3),
        ("bearings", c_double * 9),
        ("solution_count", c_size_t),
        ("distances", (c_double * 3) * 4),
        ("R", (c_double * 9) * 4),
        ("t", (c_double * 3) * 4),
        ("geometric_count", c_int),
        ("message", c_char * PNP_MESSAGE_CAPACITY),
    ]


class pnp_ransac_options_t(Structure):
    _fields_ = [
        ("threshold", c_double),
        ("confidence", c_double),
        ("max_iterations", c_size_t),
        ("seed", c_ulonglong),
    ]


class pnp_ransac_result_t(Structure):
    _fields_ = [
        ("R", c_double * 9),
        ("t", c_double * 3),
        ("center", c_double * 3),
        ("inlier_count", c_size_t),
        ("iterations", c_size_t),
        ("rms_px", c_double),
        ("residual", c_double),
        ("message", c_char * PNP_MESSAGE_CAPACITY),
    ]


STRUCTS = {
    "pnp_intrinsics_t": pnp_intrinsics_t,
    "pnp_problem_t": pnp_problem_t,
    "pnp_options_t": pnp_options_t,
    "pnp_configuration_t": pnp_configuration_t,
    "pnp_solution_t": pnp_solution_t,
    "pnp_solution_buffer_t": pnp_solution_buffer_t,
    "pnp_mirror_pair_t": pnp_mirror_pair_t,
    "pnp_family_t": pnp_family_t,
    "pnp_result_t": pnp_result_t,
    "pnp_theorem3_t": pnp_theorem3_t,
    "pnp_ransac_options_t": pnp_ransac_options_t,
    "pnp_ransac_result_t": pnp_ransac_result_t,
}

_status = c_enum
_problem_p = POINTER(pnp_problem_t)
_size_p = POINTER(c_size_t)
_ubyte_p = POINTER(c_ubyte)

# Every PNP_API function: (restype, argtypes). tests/test_api.py fails when the header has one
# that is missing here.
PROTOTYPES = {
    "pnp_status_string": (c_char_p, [_status]),
    "pnp_status_name": (c_char_p, [_status]),
    "pnp_version": (c_char_p, []),
    "pnp_options_default": (None, [POINTER(pnp_options_t)]),
    "pnp_case_name": (c_char_p, [c_enum]),
    "pnp_case_meaning": (c_char_p, [c_enum]),
    "pnp_solve": (_status, [_problem_p, POINTER(pnp_options_t), POINTER(pnp_result_t)]),
    "pnp_classify": (_status, [_problem_p, POINTER(pnp_options_t), POINTER(pnp_result_t)]),
    "pnp_rays": (_status, [_problem_p, c_double_p, c_size_t]),
    "pnp_distances_from_depths": (_status, [c_size_t, c_double_p, c_double_p, c_double_p]),
    "pnp_depths_from_distances": (_status, [c_size_t, c_double_p, c_double_p, c_double_p]),
    "pnp_depths_from_pose": (_status, [c_size_t, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p]),
    "pnp_pose_from_depths": (_status, [c_size_t, c_double_p, c_double_p, c_double_p, c_double_p, c_double_p]),
    "pnp_mirror_pose": (_status, [c_double_p, c_double_p, c_double_p, c_double_p, c_double_p]),
    "pnp_p3p": (_status, [c_double_p, c_double_p, c_double_p, c_double_p, _size_p]),
    "pnp_p3p_batch": (_status, [c_size_t, c_double_p, c_double_p, c_double_p, c_double_p, _ubyte_p, c_uint]),
    "pnp_construct_theorem3": (_status, [c_double_p, c_double, POINTER(pnp_theorem3_t)]),
    "pnp_family_pose": (_status, [_problem_p, POINTER(pnp_family_t), c_double, c_double_p, c_double_p]),
    "pnp_depth_ratio_quartics": (_status, [_problem_p, c_double_p, POINTER(c_int), c_size_t, _size_p]),
    "pnp_common_depth_ratios": (_status, [c_double_p, c_size_t, c_double_p, c_size_t, _size_p]),
    "pnp_construct_mirror_pair": (_status, [_problem_p, c_int, c_double_p, c_size_t, c_double_p, c_double_p,
                                            c_size_t, _size_p]),
    "pnp_solution_count_atlas": (_status, [c_double_p, c_double_p, c_double_p, c_double_p, c_size_t, c_size_t,
                                           c_double, _ubyte_p, c_size_t]),
    "pnp_ransac_options_default": (None, [POINTER(pnp_ransac_options_t)]),
    "pnp_ransac_options_for_kind": (_status, [c_enum, POINTER(pnp_ransac_options_t)]),
    "pnp_ransac": (_status, [_problem_p, POINTER(pnp_ransac_options_t), POINTER(pnp_ransac_result_t), _ubyte_p]),
}


def declare(lib):
    """Sets restype and argtypes of every function on a loaded CDLL; AttributeError if one is missing."""
    for name, (restype, argtypes) in PROTOTYPES.items():
        f = getattr(lib, name)
        f.restype = restype
        f.argtypes = argtypes
    return lib
