// The classification panel: what the points and rays are, the failed preconditions in words, the
// conditioning, the triple used for n >= 4, and which P3P case each solution falls in, with its meaning.
import type { Result } from "pnpkit";
import { el, num, pointName } from "./dom";

const SETS = ["distance", "rotation", "orthogonal"] as const;

export function renderClassification(root: HTMLElement, result: Result): void {
  const c = result.configuration;
  const fact = (term: string, value: string | Node, testid: string) => [el("dt", {}, term), el("dd", { "data-testid": testid }, value)];
  const facts = el(
    "dl",
    { class: "facts" },
    ...fact("Points", `${c.points} (n = ${c.n})`, "class-points"),
    ...fact("Rays", c.rays, "class-rays"),
    ...fact(
      "Conditioning",
      el(
        "span",
        { class: c.ill_conditioned ? "warn" : "" },
        // 0 means the route computed none (a collinear family, say): not a perfect 0.
        c.condition_number > 0
          ? `${c.ill_conditioned ? "ill-conditioned" : "well-conditioned"}, condition number ${num(c.condition_number, 4)}`
          : `${c.ill_conditioned ? "ill-conditioned" : "not flagged"}; no condition number on this route`,
      ),
      "class-conditioning",
    ),
    ...(c.triple ? fact("Triple used", c.triple.map(pointName).join(" "), "class-triple") : []),
  );

  // Solutions grouped by case: "case (ii) — meaning: rotation #2, #3; orthogonal #3–#6".
  const byCase = new Map<string, { meaning: string; where: string[] }>();
  for (const set of SETS)
    result[set]?.solutions.forEach((s, i) => {
      const entry = byCase.get(s.case) ?? { meaning: s.case_meaning, where: [] };
      const last = entry.where.at(-1);
      if (last?.startsWith(set)) entry.where[entry.where.length - 1] = `${last}, #${i + 1}`;
      else entry.where.push(`${set} #${i + 1}`);
      byCase.set(s.case, entry);
    });
  const cases = [...byCase].sort(([a], [b]) => a.localeCompare(b)).map(([name, { meaning, where }]) =>
    el("li", { "data-testid": `class-case-${name || "none"}` }, el("strong", {}, name ? `Case (${name})` : "No case"), `: ${meaning}. `, el("span", { class: "where" }, where.join("; "))),
  );
  const notes = c.notes.map((note) => el("li", {}, note));
  root.replaceChildren(
    facts,
    notes.length ? el("ul", { class: "notes", "data-testid": "class-notes" }, ...notes) : el("p", { class: "muted" }, "No failed preconditions: the paper's assumptions hold."),
    cases.length ? el("ul", { class: "cases" }, ...cases) : el("p", { class: "muted" }, "No exact solution, so no P3P case to report."),
  );
}
