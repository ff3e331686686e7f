// The problem as the user typed it (every cell kept as text, so nothing typed is ever rewritten),
// its check into an interchange-format Problem, and where a message about it belongs on the page.
import type { Intrinsics, Problem, RansacOptions, Vec2, Vec3 } from "pnpkit";

export type InputMode = "pixels" | "normalized" | "bearings";
const INTRINSIC_KEYS = ["fx", "fy", "cx", "cy", "skew"] as const;
export type IntrinsicKey = (typeof INTRINSIC_KEYS)[number];
/** Single-value fields outside the table: the intrinsics and the options. */
export type FieldName = IntrinsicKey | "tolerance" | "threshold";

/**
 * A row holds X, Y, Z and three image slots: u, v in pixels or normalized, bx, by, bz for bearings.
 * Switching modes only relabels the slots, so bz survives a trip through pixels and back.
 */
export interface Draft {
  mode: InputMode;
  rows: string[][];
  fields: Record<FieldName, string>;
  /** Fields of an imported problem the page has no inputs for; exported unchanged. */
  keep: Pick<Problem, "id" | "definitions"> & { ransac?: Omit<RansacOptions, "threshold_px" | "threshold"> };
}

const OBJECT_COLUMNS = ["X", "Y", "Z"] as const;
const imageColumns = (mode: InputMode): string[] => (mode === "bearings" ? ["bx", "by", "bz"] : ["u", "v"]);
export const columnsOf = (mode: InputMode): string[] => [...OBJECT_COLUMNS, ...imageColumns(mode)];

/** Where a message goes: a table cell, a whole row, or a named field. */
export type Place =
  | { kind: "cell"; row: number; col: number }
  | { kind: "row"; row: number }
  | { kind: "field"; name: FieldName }
  | { kind: "table" };
export interface Issue {
  place: Place;
  message: string;
}

type Checked = { ok: true; problem: Problem } | { ok: false; issues: Issue[] };

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/** A typed number, or what is wrong with it in a few words. */
export function parseNumber(text: string): number | string {
  const s = text.trim();
  if (s === "") return "empty";
  if (/^[+-]?nan$/i.test(s)) return "NaN is not a number";
  if (/^[+-]?inf(inity)?$/i.test(s)) return "must be finite";
  if (!NUMBER.test(s)) return "not a number";
  const x = Number(s);
  return Number.isFinite(x) ? x : "too large for a double";
}

/** A fresh row: empty object cells, and bz = 1 so normalized (x, y) reads as the bearing (x, y, 1). */
export const emptyRow = (): string[] => ["", "", "", "", "", "1"];

export function fieldsFrom(problem: Problem): Record<FieldName, string> {
  const K = problem.intrinsics;
  const text = (x: number | undefined) => (x === undefined ? "" : String(x));
  return {
    fx: text(K?.fx ?? 800),
    fy: text(K?.fy ?? 800),
    cx: text(K?.cx ?? 320),
    cy: text(K?.cy ?? 240),
    skew: text(K?.skew ?? 0),
    tolerance: text(problem.tolerance),
    threshold: text(problem.ransac?.threshold_px ?? problem.ransac?.threshold),
  };
}

/** A problem in the editor's terms. Distance-only problems have no table to show them in. */
export function draftOf(problem: Problem): Draft {
  const M = problem.object_points;
  if (!M) throw new Error("this page edits problems with object_points; a distance-only problem (distances, ray_angles) is solved by `pnpkit solve`");
  const mode: InputMode = problem.bearings ? "bearings" : problem.intrinsics ? "pixels" : "normalized";
  const image: number[][] = problem.bearings ?? problem.image_points ?? [];
  // Wrong numbers land in cells, where they are marked; only a shape with no cells to show is refused.
  for (const [name, rows] of [["object_points", M], [mode === "bearings" ? "bearings" : "image_points", image]] as const)
    if (!Array.isArray(rows) || !rows.every(Array.isArray)) throw new Error(`${name} must be a list of rows`);
  const rows = M.map((p, i) => {
    const row = emptyRow();
    [...p, ...(image[i] ?? [])].forEach((x, k) => (row[k] = String(x)));
    return row;
  });
  const { threshold_px: _px, threshold: _normalized, ...ransac } = problem.ransac ?? {};
  const keep: Draft["keep"] = { id: problem.id, definitions: problem.definitions };
  if (problem.ransac) keep.ransac = ransac;
  return { mode, rows, fields: fieldsFrom(problem), keep };
}

/** Checks every cell and field; a problem only when all of them are good. */
export function check(draft: Draft): Checked {
  const issues: Issue[] = [];
  const width = columnsOf(draft.mode).length;
  const values = draft.rows.map((row, r) =>
    row.slice(0, width).map((text, col) => {
      const x = parseNumber(text);
      if (typeof x === "string") issues.push({ place: { kind: "cell", row: r, col }, message: x });
      return typeof x === "number" ? x : NaN;
    }),
  );
  if (draft.rows.length < 3) issues.push({ place: { kind: "table" }, message: "at least 3 points are needed" });
  duplicates(values).forEach((first, r) =>
    issues.push({ place: { kind: "row", row: r }, message: `same control point as row ${first + 1}` }),
  );

  const problem: Problem = {};
  if (draft.keep.id !== undefined) problem.id = draft.keep.id;
  problem.object_points = values.map((v) => [v[0], v[1], v[2]] as Vec3);
  if (draft.mode === "bearings") problem.bearings = values.map((v) => [v[3], v[4], v[5]] as Vec3);
  else problem.image_points = values.map((v) => [v[3], v[4]] as Vec2);
  if (draft.mode === "pixels") problem.intrinsics = intrinsicsOf(draft.fields, issues);
  if (draft.keep.definitions) problem.definitions = draft.keep.definitions;
  const tolerance = field(draft.fields, "tolerance", true, issues);
  if (tolerance !== undefined) problem.tolerance = tolerance;
  // The threshold is in pixels with intrinsics, else in normalized units (the format's two names).
  const threshold = field(draft.fields, "threshold", true, issues);
  if (threshold !== undefined)
    problem.ransac = { ...draft.keep.ransac, [draft.mode === "pixels" ? "threshold_px" : "threshold"]: threshold };
  return issues.length ? { ok: false, issues } : { ok: true, problem };
}

/** A field's number; undefined when it is bad (with an issue added) or optional and left empty. */
function field(fields: Draft["fields"], name: FieldName, optional: boolean, issues: Issue[]): number | undefined {
  const text = fields[name];
  if (optional && text.trim() === "") return undefined;
  const x = parseNumber(text);
  if (typeof x === "number") return x;
  issues.push({ place: { kind: "field", name }, message: x });
  return undefined;
}

/** The intrinsics fields (skew may be left empty); a bad one adds an issue and reads as 0. */
export function intrinsicsOf(fields: Draft["fields"], issues: Issue[]): Intrinsics {
  const K = Object.fromEntries(INTRINSIC_KEYS.map((k) => [k, field(fields, k, k === "skew", issues) ?? 0]));
  return K as Record<IntrinsicKey, number>;
}

/** Rows whose control point repeats an earlier row's, mapped to that earlier row. */
function duplicates(values: number[][]): Map<number, number> {
  const seen = new Map<string, number>();
  const found = new Map<number, number>();
  values.forEach((v, r) => {
    if (!v.slice(0, 3).every(Number.isFinite)) return;
    const key = v.slice(0, 3).join(",");
    const first = seen.get(key);
    if (first === undefined) seen.set(key, r);
    else found.set(r, first);
  });
  return found;
}

/**
 * The places a solver message names: "object_points[2][1]" is row 3's Y cell, "image_points[0]" and
 * "points 0 and 1" name rows, "intrinsics.fx" a field. Messages index from 0; rows show from 1.
 */
export function placesIn(message: string): Place[] {
  const places: Place[] = [];
  for (const m of message.matchAll(/\b(object_points|image_points|bearings)\[(\d+)\](?:\[(\d+)\])?/g)) {
    const row = Number(m[2]);
    places.push(m[3] === undefined ? { kind: "row", row } : { kind: "cell", row, col: (m[1] === "object_points" ? 0 : 3) + Number(m[3]) });
  }
  for (const m of message.matchAll(/\bpoints (\d+) and (\d+)\b/g)) places.push({ kind: "row", row: Number(m[1]) }, { kind: "row", row: Number(m[2]) });
  for (const m of message.matchAll(/\bintrinsics\.(fx|fy|cx|cy|skew)\b/g)) places.push({ kind: "field", name: m[1] as IntrinsicKey });
  if (/\btolerance\b/.test(message)) places.push({ kind: "field", name: "tolerance" });
  if (/\bthreshold(_px)?\b/.test(message)) places.push({ kind: "field", name: "threshold" });
  return places;
}
