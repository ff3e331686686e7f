// The web calculator: loads the wasm build, keeps the typed problem, re-solves on every edit and shows
// the result in the counts, the classification, the solution tables, the 3D view and the atlas.
// A cell that does not parse gets its message, and the last good result stays on screen, marked stale.
import { loadPnpkit, PnpError, type Pnpkit } from "pnpkit";
import type { Intrinsics, Problem, Result, Vec3 } from "pnpkit";
import "../style.css";
import "./view.css"; // the 3D view's styles too: its chunk loads later, and the page needs them from the start
import { AtlasPanel } from "./atlas";
import { centroid, lookAt } from "./camera";
import { renderClassification } from "./classification";
import { norm, sub } from "./scene_triangle";
import { byId, el } from "./dom";
import { check, draftOf, fieldsFrom, intrinsicsOf, placesIn, type Draft, type FieldName, type InputMode, type Issue } from "./draft";
import { generate, observe } from "./generate";
import { fillSpec, readSpec, showCameraKind } from "./generator_form";
import { parseImport } from "./parse";
import { DEFAULT_INTRINSICS, PRESETS } from "./presets";
import { countText, ResultsView } from "./render_results";
import type { SceneView, SolutionRef } from "./scene";
import { download, exportText, hashOf, problemOfHash } from "./share";
import { clearMarks, markInput, PointTable } from "./table";

/** What the browser tests read: when the page is ready, and how long the last solve took. */
interface TestHook {
  ready: Promise<void>;
  /** When it resolved: ms after navigation. */
  readyMs: number;
  /** pnpkit.solve alone, and the whole update (reading the cells, solving, drawing every panel), in milliseconds. */
  lastSolveMs: number;
  lastTotalMs: number;
  /** Where the drawing time went: counts, classification and tables; the 3D view; the atlas. */
  lastPanelsMs: { tables: number; scene: number; atlas: number };
  /** Successful solves, and every check of the typed problem (solved, refused, or with bad cells). */
  solves: number;
  updates: number;
  problem: Problem | null;
  result: Result | null;
}
declare global {
  interface Window {
    __pnpkit: TestHook;
  }
}

const EDIT_DEBOUNCE_MS = 30;
const HASH_DEBOUNCE_MS = 250;
/** pnp_case_t values of the cases (i) to (iv). */
const CASES = [1, 2, 3, 4];

const message = (e: unknown) => (e instanceof Error ? e.message : String(e));

class App {
  private readonly table: PointTable;
  private readonly results: ResultsView;
  private readonly scene: SceneView;
  private readonly atlas: AtlasPanel;
  private readonly mode = byId<HTMLSelectElement>("mode");
  private readonly inputPanel = document.querySelector<HTMLElement>(".input-panel")!;
  private readonly fields = new Map(
    [...document.querySelectorAll<HTMLInputElement>("input[data-field]")].map((i) => [i.dataset.field as FieldName, i]),
  );
  private keep: Draft["keep"] = {};
  private good: { problem: Problem; result: Result } | null = null;
  private selected: SolutionRef | null = null;
  private atlasKey = "";
  private editTimer = 0;
  private hashTimer = 0;
  private shared: Problem | null = null;

  constructor(
    private readonly pnpkit: Pnpkit,
    private readonly hook: TestHook,
    Scene: typeof SceneView,
  ) {
    this.table = new PointTable(byId("table-host"), () => this.edited());
    this.results = new ResultsView(byId("results"), {
      onSelect: (sel) => this.select(sel),
      familyPose: (family, angle) => pnpkit.familyPose(this.good!.problem, family, angle),
    });
    this.scene = new Scene(byId("scene-host"));
    this.scene.onSelect((sel) => this.select(sel));
    this.atlas = new AtlasPanel(byId("atlas-host"), pnpkit);
    this.atlas.onPick((center) => this.moveCamera(center));

    byId("version").textContent = pnpkit.version();
    byId("legend-cases").append(...CASES.map((c) => el("li", {}, el("strong", {}, `(${pnpkit.caseName(c)}) `), pnpkit.caseMeaning(c))));
    const preset = byId<HTMLSelectElement>("preset");
    preset.append(...PRESETS.map((p) => new Option(p.label, p.id)));
    preset.addEventListener("change", () => this.applyPreset(preset.value));
    this.mode.addEventListener("change", () => this.changeMode());
    for (const input of this.fields.values()) input.addEventListener("input", () => this.edited());
    byId("add-row").addEventListener("click", () => this.table.addRow());
    byId("gen-camera").addEventListener("change", showCameraKind);
    byId("generate").addEventListener("click", () => this.runGenerator());
    byId("import").addEventListener("click", () => this.importText());
    byId("export").addEventListener("click", () => this.exportProblem(false));
    byId("download").addEventListener("click", () => this.exportProblem(true));
    window.addEventListener("hashchange", () => void this.openHash(false));
  }

  /** Opens the problem in the link; at start-up, without one (or with a damaged one), the first preset. */
  async openHash(startUp: boolean): Promise<void> {
    let failure = "";
    try {
      const problem = await problemOfHash(location.hash);
      if (problem) return this.load(problem, "");
    } catch (e) {
      failure = `The link's problem could not be read: ${message(e)}`;
    }
    if (startUp) this.applyPreset(PRESETS[0].id);
    if (failure) byId("preset-note").textContent = failure;
  }

  private draft(): Draft {
    const fields = Object.fromEntries([...this.fields].map(([k, input]) => [k, input.value])) as Record<FieldName, string>;
    return { mode: this.mode.value as InputMode, rows: this.table.values, fields, keep: this.keep };
  }

  /** Puts a draft on the page (the only place cell text is written) and solves it at once. */
  private setDraft(draft: Draft, presetId: string): void {
    this.mode.value = draft.mode;
    for (const [k, input] of this.fields) input.value = draft.fields[k];
    this.keep = draft.keep;
    this.table.set(draft.mode, draft.rows);
    byId<HTMLSelectElement>("preset").value = presetId;
    byId("preset-note").textContent = PRESETS.find((p) => p.id === presetId)?.note ?? "";
    this.selected = null;
    this.solve();
  }

  private load(problem: Problem, presetId: string): void {
    this.setDraft(draftOf(problem), presetId);
  }

  private applyPreset(id: string): void {
    const preset = PRESETS.find((p) => p.id === id);
    if (!preset) return;
    try {
      const source = preset.source(this.pnpkit);
      if (source.kind === "problem") return this.load(source.problem, id);
      fillSpec(source.spec);
      const { points, pixels } = generate(source.spec, DEFAULT_INTRINSICS, []);
      const fields = { ...fieldsFrom({ intrinsics: DEFAULT_INTRINSICS }), threshold: String(source.threshold ?? "") };
      this.setDraft({ mode: "pixels", rows: this.rowsOf(points, pixels), fields, keep: { id } }, id);
    } catch (e) {
      byId("preset-note").textContent = `This preset failed: ${message(e)}`;
    }
  }

  private rowsOf(points: Vec3[], image: number[][]): string[][] {
    return points.map((M, i) => [...M, ...image[i], 1].slice(0, 6).map(String));
  }

  private edited(): void {
    const preset = byId<HTMLSelectElement>("preset");
    const from = PRESETS.find((p) => p.id === preset.value);
    if (from) byId("preset-note").textContent = `Edited from the preset “${from.label}”.`;
    preset.value = "";
    window.clearTimeout(this.editTimer);
    this.editTimer = window.setTimeout(() => this.solve(), EDIT_DEBOUNCE_MS);
  }

  private changeMode(): void {
    this.table.set(this.mode.value as InputMode, this.table.values);
    this.edited();
  }

  /** Checks the draft, solves it, and draws everything; on any problem the last good result stays, marked stale. */
  private solve(): void {
    const start = performance.now();
    window.clearTimeout(this.editTimer);
    this.hook.updates += 1;
    byId("intrinsics").hidden = this.mode.value !== "pixels";
    const checked = check(this.draft());
    if (!checked.ok) return this.showIssues(checked.issues, "Fix the marked entries: the results below are for the last good problem.");
    const problem = checked.problem;
    const solving = performance.now();
    let result: Result;
    try {
      result = this.pnpkit.solve(problem);
    } catch (e) {
      if (!(e instanceof PnpError)) throw e;
      const issues = placesIn(e.message).map((place) => ({ place, message: `${e.code}: ${e.message}` }));
      this.showIssues(issues, "The solver refused this problem: the results below are for the last good one.", e);
      this.share(problem);
      return;
    }
    const solved = performance.now();
    this.showIssues([], "");
    this.good = { problem, result };
    this.render(problem, result);
    this.hook.lastSolveMs = solved - solving;
    this.hook.lastTotalMs = performance.now() - start;
    this.hook.solves += 1;
    this.hook.problem = problem;
    this.hook.result = result;
    byId("solve-time").textContent = `Solved in ${this.hook.lastSolveMs.toFixed(2)} ms, shown in ${this.hook.lastTotalMs.toFixed(1)} ms.`;
    this.share(problem);
  }

  private showIssues(issues: Issue[], staleText: string, error?: PnpError): void {
    clearMarks(this.inputPanel);
    this.table.show(issues);
    for (const { place, message } of issues)
      if (place.kind === "field") markInput(this.fields.get(place.name)!, message, `field-error-${place.name}`);
    const stale = byId("stale");
    stale.hidden = staleText === "" || this.good === null;
    stale.textContent = staleText;
    document.body.classList.toggle("is-stale", !stale.hidden);
    const box = byId("solver-error");
    box.hidden = !error;
    box.replaceChildren(...(error ? [el("strong", {}, error.code), ` (status ${error.status}): ${error.message}`] : []));
  }

  private render(problem: Problem, result: Result): void {
    const start = performance.now();
    for (const set of ["distance", "rotation", "orthogonal"] as const) byId(`count-${set}`).textContent = countText(result[set]);
    const extra = [
      result.least_squares?.solutions.length ? `${result.least_squares.solutions.length} least-squares` : "",
      result.ransac ? `RANSAC ${result.ransac.inliers.length} / ${result.configuration.n} inliers` : "",
    ].filter(Boolean);
    byId("count-extra").textContent = extra.join(", ") || "—";
    renderClassification(byId("classification"), result);
    this.results.render(result);
    this.results.select(this.selected);
    const tables = performance.now();
    this.scene.setData(problem, result);
    this.scene.setSelected(this.selected);
    const scene = performance.now();
    this.updateAtlas();
    this.hook.lastPanelsMs = { tables: tables - start, scene: scene - tables, atlas: performance.now() - scene };
  }

  /** One selection for the tables, the 3D view and the atlas's camera marker. */
  private select(sel: SolutionRef | null): void {
    this.selected = sel;
    this.results.select(sel);
    this.scene.setSelected(sel);
    this.updateAtlas();
  }

  /** The atlas follows M1M2M3 and the selected (else the first) optical centre. */
  private updateAtlas(): void {
    if (!this.good) return;
    const { problem, result } = this.good;
    const sel = this.selected;
    const chosen = sel ? (sel.set === "ransac" ? result.ransac : result[sel.set]?.solutions[sel.index]) : undefined;
    const first = result.rotation?.solutions[0] ?? result.least_squares?.solutions[0] ?? result.ransac;
    const M = problem.object_points!;
    const args: [[Vec3, Vec3, Vec3], Vec3 | null] = [[M[0], M[1], M[2]], (chosen ?? first)?.center ?? null];
    // Edits of other rows leave the triangle and the centre alone; the atlas need not redraw then.
    const key = JSON.stringify(args);
    if (key !== this.atlasKey) this.atlas.setTriangle(...args);
    this.atlasKey = key;
  }

  /** An atlas cell: the camera moves there, looking at the centroid of M1M2M3, and the image side is regenerated. */
  private moveCamera(center: Vec3): void {
    if (!this.good) return;
    const { problem } = this.good;
    const points = problem.object_points!;
    const pose = lookAt(center, centroid(points.slice(0, 3)));
    if (!pose) return;
    const draft = this.draft();
    const K: Intrinsics = problem.intrinsics ?? DEFAULT_INTRINSICS;
    const image = points.map((M) => observe(draft.mode, K, pose, M));
    this.setDraft({ ...draft, rows: this.rowsOf(points, image) }, "");
    // The camera placed there is one of the solutions: select it, so the atlas keeps its marker on the pick.
    const centers = this.good.result.rotation?.solutions.map((s) => s.center) ?? [];
    const gap = (c: Vec3) => norm(sub(c, center));
    const nearest = centers.reduce((best, c, i) => (best < 0 || gap(c) < gap(centers[best]) ? i : best), -1);
    if (nearest >= 0) this.select({ set: "rotation", index: nearest });
  }

  private runGenerator(): void {
    const out = byId("gen-msg");
    const spec = readSpec();
    if (typeof spec === "string") return void (out.textContent = spec);
    const issues: Issue[] = [];
    const K = intrinsicsOf(this.draft().fields, issues);
    if (issues.length) return void (out.textContent = "Fix the intrinsics first: the generator projects with them.");
    const checked = check(this.draft());
    const table = checked.ok ? checked.problem.object_points! : [];
    if (spec.layout === "table" && !checked.ok) return void (out.textContent = "Fix the marked cells first: the generator uses the table's points.");
    try {
      const { points, pixels } = generate(spec, K, table);
      out.textContent = `Generated ${points.length} points.`;
      this.setDraft({ ...this.draft(), mode: "pixels", rows: this.rowsOf(points, pixels), keep: { id: "generated" } }, "");
    } catch (e) {
      out.textContent = message(e);
    }
  }

  private importText(): void {
    try {
      this.setDraft(parseImport(byId<HTMLTextAreaElement>("io-text").value, this.draft()), "");
      this.ioMessage("Imported.");
    } catch (e) {
      this.ioMessage(`Import failed: ${message(e)}`);
    }
  }

  private exportProblem(asFile: boolean): void {
    const checked = check(this.draft());
    if (!checked.ok) return this.ioMessage("Fix the marked entries first: only a complete problem can be exported.");
    const json = exportText(checked.problem);
    byId<HTMLTextAreaElement>("io-text").value = json;
    if (asFile) {
      download(checked.problem);
      return this.ioMessage("Downloaded; the JSON is also in the box.");
    }
    this.ioMessage("The problem is in the box, in the interchange format.");
    // The clipboard may be refused (permissions, plain http); the box has the text either way.
    navigator.clipboard?.writeText(json).then(() => this.ioMessage("Copied to the clipboard, and in the box, in the interchange format."), () => undefined);
  }

  private ioMessage(text: string): void {
    byId("io-msg").textContent = text;
  }

  /** Keeps the link in step with the problem, without a history entry per keystroke. */
  private share(problem: Problem): void {
    this.shared = problem;
    window.clearTimeout(this.hashTimer);
    this.hashTimer = window.setTimeout(async () => {
      const hash = await hashOf(problem);
      // A later problem may have been compressed first: an older one must not overwrite its link.
      if (this.shared === problem && hash !== location.hash) history.replaceState(null, "", hash);
    }, HASH_DEBOUNCE_MS);
  }
}

async function loadWasm(): Promise<Pnpkit> {
  const response = await fetch("pnpkit_wasm.wasm");
  if (!response.ok) throw new Error(`pnpkit_wasm.wasm: HTTP ${response.status}`);
  return loadPnpkit({ wasmBinary: new Uint8Array(await response.arrayBuffer()) });
}

/** The wasm and three.js (a separate chunk, most of the download) load side by side. */
async function start(hook: TestHook): Promise<void> {
  const [pnpkit, { SceneView }] = await Promise.all([loadWasm(), import("./scene")]);
  await new App(pnpkit, hook, SceneView).openHash(true);
  hook.readyMs = performance.now();
}

const hook: TestHook = {
  ready: Promise.resolve(),
  readyMs: NaN,
  lastSolveMs: NaN,
  lastTotalMs: NaN,
  lastPanelsMs: { tables: NaN, scene: NaN, atlas: NaN },
  solves: 0,
  updates: 0,
  problem: null,
  result: null,
};
hook.ready = start(hook).catch((e) => {
  byId("solver-error").hidden = false;
  byId("solver-error").textContent = `pnpkit failed to load: ${message(e)}`;
  throw e;
});
window.__pnpkit = hook;
