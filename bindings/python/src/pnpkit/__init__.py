"""pnpkit: every solution of a Perspective-n-Point problem under the three definitions of Wu & Hu,
"PnP Problem Revisited" (2006), through the C ABI of libpnpkit, loaded with ctypes.

Results are plain dicts and lists shaped like the JSON that `pnpkit solve` prints (json-format.md);
a failing call raises PnpError, whose .code is that JSON's error code. The library is found on
first use (see load_library); LibraryNotFound says what was tried.
"""
from ._api import (C_FUNCTIONS, PROBLEM_FIELDS, case_meaning, case_name, classify, common_depth_ratios,
                   construct_mirror_pair, construct_theorem3, default_options, default_ransac_options,
                   depth_ratio_quartics, depths_from_distances, depths_from_pose, distances_from_depths,
                   family_pose, mirror_pose, p3p, p3p_batch, pose_from_depths, ransac, ransac_options_for_kind, rays,
                   solution_count_atlas, solve, solve_problem, status_name, status_string, version)
from ._library import EXPECTED_MAJOR, LibraryNotFound, load_library
from .errors import (BufferTooSmall, CoincidentPoints, CoincidentRays, DegenerateConfiguration, InternalError,
                     InvalidCount, InvalidInput, InvalidIntrinsics, InvalidTolerance, NotFinite, NullPointer,
                     ParseError, PnpError)

__version__ = "0.1.0"  # equal to core/include/pnpkit/version.h (tests/test_version.py)

__all__ = [
    "BufferTooSmall", "C_FUNCTIONS", "CoincidentPoints", "CoincidentRays", "DegenerateConfiguration", "EXPECTED_MAJOR",
    "InternalError", "InvalidCount", "InvalidInput", "InvalidIntrinsics", "InvalidTolerance", "LibraryNotFound",
    "NotFinite", "NullPointer", "PROBLEM_FIELDS", "ParseError", "PnpError", "case_meaning", "case_name", "classify",
    "common_depth_ratios", "construct_mirror_pair", "construct_theorem3", "default_options", "default_ransac_options",
    "depth_ratio_quartics", "depths_from_distances", "depths_from_pose", "distances_from_depths", "family_pose",
    "load_library", "mirror_pose", "p3p", "p3p_batch", "pose_from_depths", "ransac", "ransac_options_for_kind", "rays",
    "solution_count_atlas", "solve", "solve_problem", "status_name", "status_string", "version",
]
