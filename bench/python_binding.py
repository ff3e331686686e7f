"""What the Python binding costs: per-call times of pnpkit.solve and pnpkit.p3p against the bare
C call on the same problems, in one run (so the ratios hold on a loaded machine).

  PNPKIT_LIBRARY=build/core/libpnpkit.so python bench/python_binding.py [--problems N] [--json FILE]

Rows: pnp_solve called through ctypes on prepared buffers (the C work alone, plus one foreign
call); pnpkit.solve (the checks and conversions of the inputs, the call, the dict of the result);
pnp_p3p through ctypes; pnpkit.p3p; and pnpkit.p3p_batch per problem (one call for all).
"""
import argparse
import ctypes
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bindings" / "python" / "tests"))
import pnpkit  # noqa: E402
from generators import scene  # noqa: E402  (the tests' seeded scenes, with ground truth)
from pnpkit import _abi, _api  # noqa: E402  (the bare rows use the binding's own structs)


def per_call(run, items, passes=3):
    """The fastest of `passes` passes over items, in microseconds per item."""
    best = float("inf")
    for _ in range(passes):
        start = time.perf_counter()
        for item in items:
            run(item)
        best = min(best, time.perf_counter() - start)
    return 1e6 * best / len(items)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--problems", type=int, default=2000)
    parser.add_argument("--json")
    args = parser.parse_args()

    rng = np.random.default_rng(1)
    problems = [scene(rng, f"p{i}", 3) for i in range(args.problems)]
    M = [np.asarray(p["object_points"], dtype=float) for p in problems]
    m = [np.asarray(p["image_points"], dtype=float) for p in problems]
    bearings = [np.hstack([x, np.ones((3, 1))]) for x in m]
    lib = pnpkit.load_library()

    # The bare calls: everything prepared once, outside the timed loop.
    options = _api._options(lib, None, None)
    prepared = []
    for Mi, mi in zip(M, m):
        problem = _api._Problem(Mi, mi, None, None, None, None)
        result = _abi.pnp_result_t()
        sets = _api._Sets(result, 3, [_abi.PNP_MAX_SOLUTIONS] * 4)
        prepared.append((problem, result, sets))

    def bare_solve(item):
        problem, result, _ = item
        assert lib.pnp_solve(ctypes.byref(problem.struct), ctypes.byref(options), ctypes.byref(result)) == 0

    R = np.zeros(9 * _abi.PNP_P3P_MAX_POSES)
    t = np.zeros(3 * _abi.PNP_P3P_MAX_POSES)
    R_out, t_out, count = _api._ptr(R), _api._ptr(t), ctypes.c_size_t()
    bare_p3p_inputs = [(_api._ptr(np.ascontiguousarray(Mi)), _api._ptr(np.ascontiguousarray(b)), Mi, b)
                       for Mi, b in zip(M, bearings)]

    def bare_p3p(item):
        assert lib.pnp_p3p(item[0], item[1], R_out, t_out, ctypes.byref(count)) == 0

    indices = range(len(problems))
    M_all, b_all = np.stack(M), np.stack(bearings)
    rows = [
        ("pnp_solve, bare ctypes call", per_call(bare_solve, prepared)),
        ("pnpkit.solve", per_call(lambda i: pnpkit.solve(M[i], m[i]), indices)),
        ("pnp_p3p, bare ctypes call", per_call(bare_p3p, bare_p3p_inputs)),
        ("pnpkit.p3p", per_call(lambda i: pnpkit.p3p(M[i], bearings[i]), indices)),
        ("pnpkit.p3p_batch, per problem", per_call(lambda _: pnpkit.p3p_batch(M_all, b_all), [0]) / len(problems)),
    ]
    # The binding must not change an answer: the single and the batch call give the same counts.
    batch = pnpkit.p3p_batch(M_all, b_all)
    for i in range(0, len(problems), max(1, len(problems) // 50)):
        assert len(pnpkit.p3p(M[i], bearings[i])) == batch["counts"][i]

    print(f"Python binding, {len(problems)} P3P problems (seed 1), pnpkit {pnpkit.version()}, "
          f"Python {sys.version.split()[0]}, numpy {np.__version__}")
    print("| call | us per call | / bare C call |")
    print("|---|---|---|")
    bare = {"pnpkit.solve": rows[0][1], "pnpkit.p3p": rows[2][1], "pnpkit.p3p_batch, per problem": rows[2][1]}
    for name, us in rows:
        ratio = f"{us / bare[name]:.2f}" if name in bare else "1"
        print(f"| {name} | {us:.2f} | {ratio} |")
    if args.json:
        Path(args.json).write_text(json.dumps({"problems": len(problems), "us_per_call": dict(rows)}, indent=2) + "\n")


if __name__ == "__main__":
    main()
