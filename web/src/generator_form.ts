// The generator's form: reads a GenSpec from the inputs (reporting the first bad field) and fills the
// inputs from one, as the generated presets do so that their settings can be seen and varied.
import type { Vec3 } from "pnpkit";
import { parseNumber } from "./draft";
import { byId } from "./dom";
import type { GenSpec, PointLayout } from "./generate";

const input = (name: string) => byId<HTMLInputElement | HTMLSelectElement>(`gen-${name}`);

/** A bad field, thrown from deep in readSpec and turned into its message there. */
class FormError extends Error {}

function scalar(name: string): number {
  const x = parseNumber(input(name).value);
  if (typeof x === "string") throw new FormError(`${name}: ${x}`);
  return x;
}

function vector(name: string): Vec3 {
  const parts = input(name).value.trim().split(/\s*,\s*|\s+/);
  if (parts.length !== 3) throw new FormError(`${name}: give three numbers, as "1, 2, 3"`);
  return parts.map((text) => {
    const x = parseNumber(text);
    if (typeof x === "string") throw new FormError(`${name}: ${x}`);
    return x;
  }) as Vec3;
}

/** The spec the form describes, or the message for the first field that is wrong. */
export function readSpec(): GenSpec | string {
  try {
    const n = scalar("n"), spread = scalar("spread"), sigmaPx = scalar("sigma"), outlierFraction = scalar("outliers");
    if (!Number.isInteger(n) || n < 3 || n > 2000) return "n: a whole number from 3 to 2000";
    if (!(spread > 0)) return "spread: must be positive";
    if (sigmaPx < 0) return "σ: must not be negative";
    if (outlierFraction < 0 || outlierFraction > 1) return "outliers: a fraction from 0 to 1";
    const camera: GenSpec["camera"] =
      input("camera").value === "axis_angle"
        ? { kind: "axis_angle", axis: vector("axis"), angleDeg: scalar("angle"), t: vector("t") }
        : { kind: "look_at", center: vector("center"), target: vector("target") };
    return { layout: input("layout").value as PointLayout, n, spread, camera, sigmaPx, outlierFraction, seed: scalar("seed") };
  } catch (e) {
    if (e instanceof FormError) return e.message;
    throw e;
  }
}

export function fillSpec(spec: GenSpec): void {
  const set = (name: string, value: number | Vec3) => (input(name).value = Array.isArray(value) ? value.join(", ") : String(value));
  set("n", spec.n);
  set("spread", spec.spread);
  set("sigma", spec.sigmaPx);
  set("outliers", spec.outlierFraction);
  set("seed", spec.seed);
  input("layout").value = spec.layout;
  input("camera").value = spec.camera.kind;
  if (spec.camera.kind === "look_at") {
    set("center", spec.camera.center);
    set("target", spec.camera.target);
  } else {
    set("axis", spec.camera.axis);
    set("angle", spec.camera.angleDeg);
    set("t", spec.camera.t);
  }
  showCameraKind();
}

/** Shows the inputs of the chosen camera description only. */
export function showCameraKind(): void {
  const lookAt = input("camera").value === "look_at";
  for (const e of document.querySelectorAll<HTMLElement>("[data-camera]")) e.hidden = (e.dataset.camera === "look_at") !== lookAt;
}
