// The solution sets of a Result as tables: Def 1 distances, Def 2 rotations, Def 3 orthogonal
// transformations (mirror twins side by side), the Result 3 mirror pair, the least-squares poses and
// the RANSAC pose. Rows are clickable and stay in step with the selection in the 3D view.
import type { Family, Mat3, PoseSolution, Result, SolutionSet, Vec3 } from "pnpkit";
import { axisAngle, type Pose } from "./camera";
import { cleaned, el, list, num, vec } from "./dom";
import type { SolutionRef } from "./scene";

type Cell = Node | string;
type SetName = "distance" | "rotation" | "orthogonal";

export interface ResultsHooks {
  onSelect(sel: SolutionRef | null): void;
  /** The family member at `angle` radians (Theorem 6), for the collinear slider. */
  familyPose(family: Family, angle: number): Pose;
}

/** "4 / 4", "∞ (family)" for an infinite set, "—" when the definition was not asked for. */
export function countText(set: SolutionSet<unknown> | undefined): string {
  if (!set) return "—";
  if (set.upper_bound === null) return set.family ? "∞ (family)" : String(set.count);
  return `${set.count} / ${set.upper_bound}`;
}

/** R as three lines of right-aligned text: one text node lays out far faster than a grid of nine. */
function matrix(R: Mat3): HTMLElement {
  const entries = cleaned(R.flat()).map((x) => num(x, 4));
  const width = Math.max(...entries.map((e) => e.length));
  const lines = [0, 3, 6].map((k) => entries.slice(k, k + 3).map((e) => e.padStart(width)).join("  "));
  return el("span", { class: "matrix", "aria-label": `R = ${R.map((r) => vec(r)).join(", ")}` }, lines.join("\n"));
}

/** The axis-angle of R; a reflection is shown through -R, which is a rotation. */
function rotationText(R: Mat3, det = 1): [string, string] {
  const { axis, angle } = axisAngle(R);
  return [`${det < 0 ? "−R: " : ""}${num((angle * 180) / Math.PI, 5)}°`, `about ${vec(axis, 3)}`];
}

/** Lines stacked in one cell, to keep the wide tables narrow. */
const stack = (lines: string[]): HTMLElement => el("span", { class: "stack" }, lines.join("\n"));

/** The axis-angle and the t / centre cells of any pose. */
const poseCells = (p: { R: Mat3; t: Vec3; center: Vec3 }, det?: number): Cell[] => [
  stack(rotationText(p.R, det)),
  stack([`t ${vec(p.t, 4)}`, `O ${vec(p.center, 4)}`]),
];

const rms = (p: { rms_px?: number }): string => (p.rms_px === undefined ? "—" : num(p.rms_px, 4));

function caseCell(s: { case: string; case_meaning: string }): HTMLElement {
  return el("abbr", { title: s.case_meaning, class: "case" }, s.case ? `(${s.case})` : "—");
}

/** A titled table (the title outside its scroll box, so a phone shows it whole); an empty set gets a line saying so. */
function table(title: string, testid: string, headers: string[], rows: HTMLTableRowElement[]): HTMLElement {
  const heading = el("h3", { id: `${testid}-title` }, title);
  if (!rows.length) return el("section", { "data-testid": testid }, heading, el("p", { class: "muted empty" }, "None within the tolerance."));
  const head = el("thead", {}, el("tr", {}, ...headers.map((h) => el("th", { scope: "col" }, h))));
  const grid = el("table", { class: "solutions", "aria-labelledby": heading.id }, head, el("tbody", {}, ...rows));
  return el("section", { "data-testid": testid }, heading, el("div", { class: "table-wrap" }, grid));
}

export class ResultsView {
  private selected: SolutionRef | null = null;

  constructor(
    private readonly root: HTMLElement,
    private readonly hooks: ResultsHooks,
  ) {
    root.addEventListener("click", (e) => this.clicked(e));
    root.addEventListener("keydown", (e) => {
      if (e.key === "Enter" || e.key === " ") this.clicked(e);
    });
  }

  render(result: Result): void {
    const n = result.configuration.n;
    const pair = result.mirror_pair;
    const inPair = (set: SetName, i: number) =>
      pair !== undefined && (set === "rotation" ? pair.rotation === i : set === "orthogonal" && pair.orthogonal.includes(i));
    const parts: HTMLElement[] = [];
    if (pair) parts.push(this.mirrorPair(result));
    if (result.distance)
      parts.push(
        table(
          `Def 1 — distances X_i: ${countText(result.distance)}`,
          "table-distance",
          ["#", "X_i", "y2", "y3", "residual", "case"],
          result.distance.solutions.map((s, i) =>
            this.row("distance", i, [`#${i + 1}`, list(s.distances), num(s.y2), num(s.y3), num(s.residual), caseCell(s)], false),
          ),
        ),
      );
    for (const set of ["rotation", "orthogonal"] as const) {
      const sols = result[set];
      if (!sols) continue;
      const headers = ["#", ...(set === "orthogonal" ? ["det", "twin"] : []), "R", "axis-angle", "t / centre", "depths x / distances X", "residual", "case"];
      const rows = this.order(set, sols.solutions).map(({ s, i, pairNo }) => {
        const twin = s.mirror_of === null || s.mirror_of === undefined ? "none" : `#${s.mirror_of + 1}`;
        const head = [`#${i + 1}`, ...(set === "orthogonal" ? [s.det === -1 ? "−1" : "+1", twin] : [])];
        const depths = stack([`x ${list(s.depths)}`, `X ${list(s.distances)}`]);
        const tr = this.row(set, i, [...head, matrix(s.R), ...poseCells(s, s.det), depths, num(s.residual), caseCell(s)], inPair(set, i));
        if (pairNo !== null && pairNo % 2 === 0) tr.classList.add("pair-even"); // every other pair shaded
        return tr;
      });
      const title = set === "rotation" ? "Def 2 — rotations (det +1)" : "Def 3 — orthogonal, incl. reflections (det −1)";
      parts.push(table(`${title}: ${countText(sols)}`, `table-${set}`, headers, rows));
    }
    const family = result.rotation?.family ?? result.orthogonal?.family;
    if (family) parts.push(this.familyPart(family));
    const ls = result.least_squares?.solutions;
    if (ls?.length)
      parts.push(
        table(
          `Least squares — local minima of the reprojection error, best first: ${ls.length}`,
          "table-least-squares",
          ["rank", "rms px", "cost", "residual", "axis-angle", "t / centre"],
          ls.map((s, i) =>
            this.row("least_squares", i, [`${i + 1}`, rms(s), num(s.cost, 4), num(s.residual), ...poseCells(s)], false),
          ),
        ),
      );
    const rs = result.ransac;
    if (rs)
      parts.push(
        table(
          `RANSAC — ${rs.inliers.length} / ${n} inliers`,
          "table-ransac",
          ["inliers", "iterations", "rms px", "axis-angle", "t / centre", "inlier points"],
          [
            this.row("ransac", 0, [
              el("span", { "data-testid": "ransac-inliers" }, `${rs.inliers.length} / ${n}`),
              String(rs.iterations),
              rms(rs),
              ...poseCells(rs),
              list(rs.inliers.map((k) => k + 1), 12),
            ], false),
          ],
        ),
      );
    this.root.replaceChildren(...parts);
  }

  /** Highlights the row of `sel` (from a click here, the 3D view or the atlas). */
  select(sel: SolutionRef | null): void {
    this.selected = sel;
    for (const tr of this.root.querySelectorAll<HTMLElement>("tr[data-set]")) {
      const on = sel !== null && tr.dataset.set === sel.set && Number(tr.dataset.index) === sel.index;
      tr.setAttribute("aria-selected", String(on));
    }
  }

  private row(set: SolutionRef["set"] | "distance", index: number, cells: Cell[], marked: boolean): HTMLTableRowElement {
    const tr = el("tr", { "data-testid": `solution-${set}-${index}` }, ...cells.map((c) => el("td", {}, c)));
    if (set !== "distance") {
      tr.dataset.set = set;
      tr.dataset.index = String(index);
      tr.tabIndex = 0;
    }
    if (marked) {
      tr.classList.add("mirror-pair");
      (tr.firstElementChild as HTMLElement).append(el("span", { class: "badge", title: "Result 3 mirror pair" }, "R3"));
    }
    return tr;
  }

  /** Solutions in order, each orthogonal one followed by its twin; twins share a pair number for shading. */
  private order(set: SetName, sols: PoseSolution[]): { s: PoseSolution; i: number; pairNo: number | null }[] {
    if (set !== "orthogonal") return sols.map((s, i) => ({ s, i, pairNo: null }));
    const out: { s: PoseSolution; i: number; pairNo: number | null }[] = [];
    const placed = new Set<number>();
    let pairs = 0;
    sols.forEach((s, i) => {
      if (placed.has(i)) return;
      placed.add(i);
      const j = s.mirror_of;
      if (j === null || j === undefined || placed.has(j) || !sols[j]) {
        out.push({ s, i, pairNo: null });
        return;
      }
      placed.add(j);
      out.push({ s, i, pairNo: pairs }, { s: sols[j], i: j, pairNo: pairs });
      ++pairs;
    });
    return out;
  }

  private mirrorPair(result: Result): HTMLElement {
    const p = result.mirror_pair!;
    const o = p.orthogonal.filter((k): k is number => k !== null).map((k) => `#${k + 1}`).join(" and ");
    const rotation = p.rotation === null ? "" : `rotation #${p.rotation + 1}, `;
    return el(
      "p",
      { class: "note", "data-testid": "mirror-pair" },
      el("strong", {}, "Result 3 mirror pair: "),
      `${rotation}orthogonal ${o} (marked R3) both fit every point. O, O′ and the extra points are collinear (distance ${num(p.line_distance, 3)}); `,
      `their images coincide (spread ${num(p.image_spread, 3)}).`,
      p.only_solutions ? " They are the only solutions." : "",
    );
  }

  /** The circle of centres (Theorem 6) with a slider for the member at an angle. */
  private familyPart(family: Family): HTMLElement {
    const output = el("output", { "data-testid": "family-pose" });
    const slider = el("input", { type: "range", min: "0", max: "360", step: "1", value: "0", "aria-label": "Angle on the family circle (degrees)" });
    const show = () => {
      const pose = this.hooks.familyPose(family, (Number(slider.value) * Math.PI) / 180);
      output.textContent = `θ = ${slider.value}°: ${rotationText(pose.R).join(" ")}, t = ${vec(pose.t)}`;
    };
    slider.addEventListener("input", show);
    show();
    const c: Vec3 = family.circle_center;
    return el(
      "div",
      { class: "note family", "data-testid": "family" },
      el("strong", {}, "∞ solutions: a one-parameter family (Theorem 6). "),
      `The optical centres fill the circle of radius ${num(family.circle_radius)} about ${vec(c)}, in the plane orthogonal to the line through ${vec(family.line_point)} along ${vec(family.line_direction, 4)}.`,
      el("label", { class: "family-slider" }, "Member at angle ", slider),
      output,
    );
  }

  private clicked(e: Event): void {
    const tr = (e.target as HTMLElement).closest<HTMLElement>("tr[data-set]");
    if (!tr || (e.target as HTMLElement).closest("input")) return;
    e.preventDefault();
    const sel = { set: tr.dataset.set as SolutionRef["set"], index: Number(tr.dataset.index) };
    const same = this.selected?.set === sel.set && this.selected.index === sel.index;
    this.select(same ? null : sel);
    this.hooks.onSelect(this.selected);
  }
}
