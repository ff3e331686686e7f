// Reading and writing the wasm heap, and the allocations of one call, freed together.
import type { Mat3, Vec3 } from "./types.js";
import type { PnpkitModule, Pointer } from "./module.js";

const utf8 = new TextDecoder();

/** Typed reads and writes at byte addresses; every access goes through the module's current views. */
export class Heap {
  constructor(readonly m: PnpkitModule) {}

  f64(p: Pointer): number {
    return this.m.HEAPF64[p >> 3];
  }
  i32(p: Pointer): number {
    return this.m.HEAP32[p >> 2];
  }
  /** size_t and unsigned on wasm32. */
  u32(p: Pointer): number {
    return this.m.HEAPU32[p >> 2];
  }
  /** unsigned long long, exact up to 2^53. */
  u64(p: Pointer): number {
    return this.u32(p) + 2 ** 32 * this.u32(p + 4);
  }
  setF64(p: Pointer, x: number): void {
    this.m.HEAPF64[p >> 3] = x;
  }
  setU32(p: Pointer, x: number): void {
    this.m.HEAPU32[p >> 2] = x;
  }
  setI32(p: Pointer, x: number): void {
    this.m.HEAP32[p >> 2] = x;
  }
  /** unsigned long long, as two 32-bit words (little-endian); x is a safe integer >= 0. */
  setU64(p: Pointer, x: number): void {
    this.setU32(p, x % 2 ** 32);
    this.setU32(p + 4, Math.floor(x / 2 ** 32));
  }
  setF64s(p: Pointer, xs: ArrayLike<number>): void {
    this.m.HEAPF64.set(xs, p >> 3);
  }

  f64s(p: Pointer, count: number): number[] {
    const heap = this.m.HEAPF64, first = p >> 3, out: number[] = [];
    for (let k = 0; k < count; ++k) out.push(heap[first + k]);
    return out;
  }
  vec3(p: Pointer): Vec3 {
    return [this.f64(p), this.f64(p + 8), this.f64(p + 16)];
  }
  /** 9 doubles, row-major, as a list of rows. */
  mat3(p: Pointer): Mat3 {
    return [this.vec3(p), this.vec3(p + 24), this.vec3(p + 48)];
  }
  /** `count` consecutive rows of `width` doubles. */
  rows<T extends number[]>(p: Pointer, count: number, width: number): T[] {
    const out: T[] = [];
    for (let k = 0; k < count; ++k) out.push(this.f64s(p + 8 * width * k, width) as T);
    return out;
  }
  /** A NUL-terminated UTF-8 string, reading at most `capacity` bytes. */
  string(p: Pointer, capacity = Infinity): string {
    const bytes = this.m.HEAPU8;
    const limit = Math.min(bytes.length, p + capacity);
    let end = p;
    while (end < limit && bytes[end] !== 0) ++end;
    return utf8.decode(bytes.subarray(p, end));
  }

  /** Runs body with a fresh Frame and frees everything it allocated, whatever happens. */
  frame<T>(body: (frame: Frame) => T): T {
    const frame = new Frame(this);
    try {
      return body(frame);
    } finally {
      frame.free();
    }
  }
}

/** The allocations of one call. */
export class Frame {
  private readonly pointers: Pointer[] = [];

  constructor(readonly heap: Heap) {}

  /** Zeroed bytes, aligned for any C type (malloc's alignment). Never NULL, even for 0 bytes: the
   * C ABI reads NULL as a missing argument, and an empty array is not one. */
  alloc(bytes: number): Pointer {
    const m = this.heap.m;
    const p = m._malloc(Math.max(bytes, 1));
    if (p === 0) throw new RangeError(`pnpkit: out of WebAssembly memory (asked for ${bytes} bytes)`);
    this.pointers.push(p);
    m.HEAPU8.fill(0, p, p + bytes);
    return p;
  }

  /** The numbers as doubles. */
  doubles(xs: ArrayLike<number>): Pointer {
    const p = this.alloc(8 * xs.length);
    this.heap.setF64s(p, xs);
    return p;
  }

  free(): void {
    for (const p of this.pointers) this.heap.m._free(p);
    this.pointers.length = 0;
  }
}
