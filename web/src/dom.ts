// Small DOM and number-display helpers shared by the page's modules.

type Child = Node | string | null | undefined | false;

/** An element with attributes (set as given; "class" and data-* included) and children. */
export function el<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Record<string, string> = {},
  ...children: Child[]
): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  for (const c of children) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}

/** The element with this id; the page's markup guarantees it exists. */
export function byId<T extends HTMLElement = HTMLElement>(id: string): T {
  const e = document.getElementById(id);
  if (!e) throw new Error(`index.html has no #${id}`);
  return e as T;
}

/** A number for reading: 6 significant digits, tiny and huge magnitudes in exponent form. */
export function num(x: number, digits = 6): string {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a < 1e-4 || a >= 1e7) return x.toExponential(2);
  return String(Number(x.toPrecision(digits)));
}

/** Entries below 1e-12 of the largest shown as 0: rounding noise in a pose, not information. */
export function cleaned(v: readonly number[]): number[] {
  const top = Math.max(...v.map(Math.abs));
  return v.map((x) => (Math.abs(x) < 1e-12 * top ? 0 : x));
}

export const vec = (v: readonly number[], digits?: number): string => `(${cleaned(v).map((x) => num(x, digits)).join(", ")})`;

/** A list of numbers, cut after `max` entries with the count of the rest. */
export function list(v: readonly number[], max = 8): string {
  const shown = v.slice(0, max).map((x) => num(x, 5)).join(", ");
  return v.length > max ? `${shown}, … (${v.length - max} more)` : shown;
}

/** The 1-based label of a control point, M1, M2, ... */
export const pointName = (index: number): string => `M${index + 1}`;
