// pnpkit for JavaScript: the C ABI compiled to WebAssembly, behind a typed API that takes and gives
// the plain objects of the JSON format.
export * from "./types.js";
export { PnpError } from "./errors.js";
export { C_FUNCTIONS, Pnpkit, loadPnpkit } from "./pnpkit.js";
export { LIMITS, PROBLEM_FIELDS } from "./problem.js";
export type { DefaultOptions, DepthRatioQuartics, LoadOptions, P3PBatch, Pose, RansacDefaults, Triangle } from "./pnpkit.js";
export type { PnpkitModule, Pointer, Status } from "./module.js";
