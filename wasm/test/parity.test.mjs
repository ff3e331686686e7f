// Binding parity: every PNP_API function of the public header has a method (C_FUNCTIONS), the
// method exists, and the wasm module exports the function.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { test } from "node:test";

import { C_FUNCTIONS, Pnpkit } from "../dist/index.js";
import { REPO, load } from "./helpers.mjs";

/** The functions declared PNP_API in pnpkit.h (the same pattern as wasm/CMakeLists.txt's exports). */
function declaredFunctions() {
  const header = readFileSync(join(REPO, "core/include/pnpkit/pnpkit.h"), "utf8");
  return [...header.matchAll(/PNP_API[^;(#]*[ *](pnp_[a-z0-9_]+)\(/g)].map((m) => m[1]);
}

test("the header declares the C ABI", () => {
  const names = declaredFunctions();
  assert.ok(names.length >= 20, `found only ${names.length}: ${names.join(", ")}`);
  assert.ok(names.includes("pnp_solve") && names.includes("pnp_status_name"));
});

test("every PNP_API function has a method and a wasm export", async () => {
  const pnpkit = await load();
  for (const name of declaredFunctions()) {
    const method = C_FUNCTIONS[name];
    assert.ok(method, `${name} has no entry in C_FUNCTIONS`);
    assert.equal(typeof Pnpkit.prototype[method], "function", `C_FUNCTIONS.${name} = "${method}" is not a Pnpkit method`);
    assert.equal(typeof pnpkit.module[`_${name}`], "function", `the wasm module does not export _${name}`);
  }
  for (const name of ["_malloc", "_free"]) assert.equal(typeof pnpkit.module[name], "function", name);
});
