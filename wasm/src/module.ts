// The raw Emscripten module: the C ABI of pnpkit.h (each PNP_API function as `_` + its name),
// malloc and free, and the heap views. Pointers and size_t are 32-bit numbers on wasm32. The views
// are replaced when memory grows, so read them from the module after every call.

export type Pointer = number;
/** A pnp_status_t. */
export type Status = number;

export interface PnpkitModule {
  HEAPU8: Uint8Array;
  HEAP32: Int32Array;
  HEAPU32: Uint32Array;
  HEAPF64: Float64Array;
  _malloc(bytes: number): Pointer;
  _free(pointer: Pointer): void;

  _pnp_status_string(status: Status): Pointer;
  _pnp_status_name(status: Status): Pointer;
  _pnp_version(): Pointer;
  _pnp_options_default(options: Pointer): void;
  _pnp_case_name(c: number): Pointer;
  _pnp_case_meaning(c: number): Pointer;
  _pnp_solve(problem: Pointer, options: Pointer, result: Pointer): Status;
  _pnp_classify(problem: Pointer, options: Pointer, result: Pointer): Status;
  _pnp_rays(problem: Pointer, rays: Pointer, capacity: number): Status;
  _pnp_distances_from_depths(n: number, rays: Pointer, depths: Pointer, distances: Pointer): Status;
  _pnp_depths_from_distances(n: number, rays: Pointer, distances: Pointer, depths: Pointer): Status;
  _pnp_depths_from_pose(n: number, objectPoints: Pointer, rays: Pointer, R: Pointer, t: Pointer, depths: Pointer): Status;
  _pnp_pose_from_depths(n: number, objectPoints: Pointer, rays: Pointer, depths: Pointer, R: Pointer, t: Pointer): Status;
  _pnp_mirror_pose(triangle: Pointer, R: Pointer, t: Pointer, RMirror: Pointer, tMirror: Pointer): Status;
  _pnp_p3p(objectPoints: Pointer, bearings: Pointer, R: Pointer, t: Pointer, count: Pointer): Status;
  _pnp_p3p_batch(
    problems: number, objectPoints: Pointer, bearings: Pointer, R: Pointer, t: Pointer, counts: Pointer,
    threads: number): Status;
  _pnp_construct_theorem3(triangle: Pointer, height: number, out: Pointer): Status;
  _pnp_family_pose(problem: Pointer, family: Pointer, angle: number, R: Pointer, t: Pointer): Status;
  _pnp_depth_ratio_quartics(
    problem: Pointer, coefficients: Pointer, equations: Pointer, capacityRows: number, rows: Pointer): Status;
  _pnp_common_depth_ratios(coefficients: Pointer, rows: number, roots: Pointer, capacity: number, count: Pointer): Status;
  _pnp_construct_mirror_pair(
    p3p: Pointer, solution: number, lambdas: Pointer, lambdaCount: number, objectPoints: Pointer,
    imagePoints: Pointer, capacityPoints: number, nOut: Pointer): Status;
  _pnp_solution_count_atlas(
    triangle: Pointer, origin: Pointer, stepU: Pointer, stepV: Pointer, columns: number, rows: number,
    tolerance: number, counts: Pointer, capacity: number): Status;
  _pnp_ransac_options_default(options: Pointer): void;
  _pnp_ransac_options_for_kind(kind: number, options: Pointer): Status;
  _pnp_ransac(problem: Pointer, options: Pointer, result: Pointer, inlierMask: Pointer): Status;
}
