// The Emscripten glue, dist/pnpkit_wasm.cjs (scripts/build-wasm.sh): a factory that instantiates
// the module. What the module holds is typed in module.ts.
declare function createPnpkitModule(options: { wasmBinary: ArrayBuffer | Uint8Array }): Promise<object>;
export = createPnpkitModule;
