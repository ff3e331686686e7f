// The solution-count atlas: how many rotation (Def 2) P3P solutions the triangle M1M2M3 has as the
// optical centre sweeps a plane, computed by the library in one call and drawn as a heat map.
// Over a plane parallel to the triangle the danger cylinder shows as the circle where the count changes.
import type { Atlas, AtlasGrid, Pnpkit, Vec3 } from "pnpkit";
import { drawOverlay, histogram, PALETTE, paintCounts, UNDEFINED } from "./atlas_draw";
import { atlasGrid, cameraPlacement, cellCenter, mapFrame, toMap, type AtlasPlane, type MapFrame } from "./atlas_grid";
import { triangleFrame, type TriangleFrame } from "./scene_triangle";
import "./view.css";

/** The part of the Pnpkit API the atlas uses (a stand-in for tests needs only this). */
export type AtlasSolver = Pick<Pnpkit, "solutionCountAtlas">;

const RESOLUTIONS = [64, 128, 256, 512];
const round = (x: number) => Number(x.toPrecision(3));
const fmt = (x: number) => String(round(x));

/** A number input that shows a suggested value until the user types their own. */
class FollowedInput {
  readonly input = document.createElement("input");
  private touched = false;

  constructor(testid: string, step: string, onChange: () => void) {
    this.input.type = "number";
    this.input.step = step;
    this.input.dataset.testid = testid;
    this.input.addEventListener("input", () => {
      this.touched = true;
      onChange();
    });
  }

  suggest(value: number): void {
    if (!this.touched) this.input.value = fmt(value);
  }

  release(): void {
    this.touched = false;
  }

  get value(): number {
    return this.input.valueAsNumber;
  }
}

interface Drawn {
  grid: AtlasGrid;
  map: MapFrame;
  frame: TriangleFrame;
  atlas: Atlas;
}

function labelled(text: string, control: HTMLElement): HTMLLabelElement {
  const label = document.createElement("label");
  label.append(text, control);
  return label;
}

export class AtlasPanel {
  private readonly root = document.createElement("div");
  private readonly planeKind = document.createElement("select");
  private readonly height: FollowedInput;
  private readonly azimuth: FollowedInput;
  private readonly extent: FollowedInput;
  private readonly resolution = document.createElement("select");
  private readonly runButton = document.createElement("button");
  private readonly matchButton = document.createElement("button");
  private readonly figure = document.createElement("div");
  private readonly map = document.createElement("canvas");
  private readonly overlay = document.createElement("canvas");
  private readonly legend = document.createElement("ul");
  private readonly hover = document.createElement("div");
  private readonly status = document.createElement("div");
  private readonly time = document.createElement("span");
  private readonly resize = new ResizeObserver(() => this.drawOverlay());
  private triangle: [Vec3, Vec3, Vec3] | null = null;
  private frame: TriangleFrame | null = null;
  private camera: Vec3 | null = null;
  private drawn: Drawn | null = null;
  private overlayFrame = 0;
  private pickListeners: ((center: Vec3) => void)[] = [];

  constructor(
    container: HTMLElement,
    private readonly pnpkit: AtlasSolver,
  ) {
    const refresh = () => this.refresh();
    this.height = new FollowedInput("atlas-height", "any", refresh);
    this.azimuth = new FollowedInput("atlas-azimuth", "15", refresh);
    this.extent = new FollowedInput("atlas-extent", "any", refresh);
    this.root.className = "pk-atlas";
    this.root.dataset.testid = "atlas";

    for (const [value, text] of [["horizontal", "parallel to M1M2M3"], ["vertical", "vertical, through the centroid"]])
      this.planeKind.add(new Option(text, value));
    this.planeKind.dataset.testid = "atlas-plane";
    for (const n of RESOLUTIONS) this.resolution.add(new Option(`${n}×${n}`, String(n), n === 256, n === 256));
    this.resolution.dataset.testid = "atlas-resolution";
    this.planeKind.addEventListener("change", refresh);
    this.resolution.addEventListener("change", refresh);
    this.runButton.type = this.matchButton.type = "button";
    this.runButton.textContent = "Run atlas";
    this.runButton.dataset.testid = "atlas-run";
    this.runButton.addEventListener("click", () => void this.run().catch(() => undefined));
    this.matchButton.textContent = "Follow camera";
    this.matchButton.title = "Put the plane through the current optical centre again, at the default extent";
    this.matchButton.dataset.testid = "atlas-follow";
    this.matchButton.addEventListener("click", () => {
      for (const f of [this.height, this.azimuth, this.extent]) f.release();
      this.suggest();
      this.refresh();
    });

    const controls = document.createElement("div");
    controls.className = "pk-atlas-controls";
    controls.append(
      labelled("Plane", this.planeKind),
      labelled("Height above M1M2M3", this.height.input),
      labelled("Azimuth (°)", this.azimuth.input),
      labelled("Half-width", this.extent.input),
      labelled("Resolution", this.resolution),
      this.runButton,
      this.matchButton,
    );

    this.figure.className = "pk-atlas-figure";
    this.map.className = "pk-atlas-map";
    this.map.dataset.testid = "atlas-canvas";
    this.map.width = this.map.height = 1;
    this.overlay.className = "pk-atlas-overlay";
    this.figure.append(this.map, this.overlay);
    this.map.addEventListener("pointermove", (e) => this.showHover(e));
    this.map.addEventListener("pointerleave", () => (this.hover.textContent = ""));
    this.map.addEventListener("click", (e) => this.pick(e));

    this.legend.className = "pk-atlas-legend";
    this.legend.dataset.testid = "atlas-histogram";
    this.hover.className = this.status.className = "pk-atlas-status";
    this.hover.dataset.testid = "atlas-hover";
    this.status.dataset.testid = "atlas-status";
    this.time.dataset.testid = "atlas-time";
    const timing = document.createElement("div");
    timing.className = "pk-atlas-status";
    this.time.textContent = "not run yet";
    timing.append("Time: ", this.time);

    this.root.append(controls, this.figure, this.legend, this.hover, timing, this.status);
    container.appendChild(this.root);
    this.resize.observe(this.figure);
    this.renderLegend(null);
    this.refresh();
  }

  /**
   * The plane follows the camera until a map of this triangle is drawn; after that only the marker
   * moves, so that picking a cell (which re-solves, and may list another solution first) or choosing
   * another solution does not shift the plane under the map. "Follow camera" moves it again.
   */
  setTriangle(triangle: [Vec3, Vec3, Vec3], center: Vec3 | null): void {
    const mapped = this.drawn !== null && JSON.stringify(this.drawn.grid.triangle) === JSON.stringify(triangle);
    this.triangle = triangle;
    this.frame = triangleFrame(...triangle);
    this.camera = center;
    if (!mapped) this.suggest();
    this.refresh();
  }

  onPick(cb: (center: Vec3) => void): void {
    this.pickListeners.push(cb);
  }

  async run(): Promise<number> {
    const current = this.current();
    if (!current || !this.triangle) throw new Error(this.status.textContent || "The atlas needs a triangle");
    this.runButton.disabled = true;
    this.status.textContent = `Computing ${current.grid.columns * current.grid.rows} cells…`;
    // Let the browser paint the message before the (synchronous) computation starts.
    await new Promise<void>((resolve) => {
      requestAnimationFrame(() => setTimeout(resolve, 0));
      setTimeout(resolve, 100); // rAF does not fire in a hidden tab
    });
    try {
      const start = performance.now();
      const atlas = this.pnpkit.solutionCountAtlas(current.grid);
      paintCounts(this.map, atlas);
      this.drawn = { ...current, atlas };
      this.renderLegend(atlas);
      const ms = performance.now() - start;
      this.time.textContent = `${ms.toFixed(0)} ms for ${atlas.columns}×${atlas.rows} cells`;
      return ms;
    } catch (error) {
      this.status.textContent = `Atlas failed: ${error instanceof Error ? error.message : String(error)}`;
      throw error;
    } finally {
      this.refresh();
    }
  }

  /** Pre-fills the inputs the user has not edited, from the triangle and the camera centre. */
  private suggest(): void {
    if (!this.frame) return;
    const r = this.frame.circumradius;
    this.extent.suggest(3 * r);
    const placement = this.camera ? cameraPlacement(this.frame, this.camera) : null;
    this.height.suggest(placement && Math.abs(placement.height) > 1e-6 * r ? placement.height : 2 * r);
    // A vertical plane at azimuth a is the one at a + 180°: keep the current one then.
    const az = this.azimuth.value;
    const turn = placement && Number.isFinite(az) ? (((placement.azimuthDeg - az) % 180) + 180) % 180 : NaN;
    if (placement && !(Math.min(turn, 180 - turn) <= 1e-6)) this.azimuth.suggest(placement.azimuthDeg);
    else if (Number.isNaN(az)) this.azimuth.suggest(0);
  }

  private plane(): AtlasPlane | null {
    const plane: AtlasPlane = {
      kind: this.planeKind.value === "vertical" ? "vertical" : "horizontal",
      height: this.height.value,
      azimuthDeg: this.azimuth.value,
      extent: this.extent.value,
      resolution: Number(this.resolution.value),
    };
    const finite = [plane.height, plane.azimuthDeg, plane.extent].every(Number.isFinite);
    return finite && plane.extent > 0 ? plane : null;
  }

  /** The grid the current settings describe, and why there is none. */
  private current(): { grid: AtlasGrid; map: MapFrame; frame: TriangleFrame } | null {
    const plane = this.plane();
    if (!this.triangle || !this.frame || !plane) return null;
    const map = mapFrame(this.frame, plane);
    return { grid: atlasGrid(this.triangle, map), map, frame: this.frame };
  }

  private refresh(): void {
    const vertical = this.planeKind.value === "vertical";
    (this.height.input.parentElement as HTMLElement).hidden = vertical;
    (this.azimuth.input.parentElement as HTMLElement).hidden = !vertical;
    const current = this.current();
    this.runButton.disabled = current === null;
    const stale = this.drawn !== null && (!current || JSON.stringify(current.grid) !== JSON.stringify(this.drawn.grid));
    this.map.classList.toggle("pk-stale", stale);
    if (!this.triangle) this.status.textContent = "Enter three control points to map their solution counts.";
    else if (!this.frame) this.status.textContent = "M1, M2, M3 are collinear: they span no plane to map.";
    else if (!current) this.status.textContent = "Give a finite height, azimuth and a positive half-width.";
    else if (!this.drawn) this.status.textContent = "Press “Run atlas” to compute the map.";
    else this.status.textContent = stale ? "The settings or the triangle changed: run the atlas again." : "";
    this.scheduleOverlay();
  }

  /** Draws the overlay at the next frame: its layout reads would otherwise force a reflow on every
   * edit, and several edits in one frame need only one drawing. */
  private scheduleOverlay(): void {
    if (this.overlayFrame) return;
    this.overlayFrame = requestAnimationFrame(() => {
      this.overlayFrame = 0;
      this.drawOverlay();
    });
  }

  private drawOverlay(): void {
    const dpr = window.devicePixelRatio || 1;
    const w = this.figure.clientWidth;
    const h = this.figure.clientHeight;
    this.overlay.width = Math.round(w * dpr);
    this.overlay.height = Math.round(h * dpr);
    const ctx = this.overlay.getContext("2d");
    const shown = this.drawn ?? this.current();
    if (!ctx || !shown || !this.triangle) return;
    ctx.scale(dpr, dpr);
    drawOverlay(ctx, {
      map: shown.map,
      triangle: shown.grid.triangle,
      frame: shown.frame,
      camera: this.camera,
      box: { x: this.map.offsetLeft, y: this.map.offsetTop, size: this.map.clientWidth },
    });
  }

  private renderLegend(atlas: Atlas | null): void {
    const counts = atlas ? histogram(atlas) : null;
    const total = atlas ? atlas.counts.length : 0;
    this.legend.replaceChildren(
      ...PALETTE.map(({ value, color, label }) => {
        const item = document.createElement("li");
        item.dataset.count = value === UNDEFINED ? "undefined" : String(value);
        const swatch = document.createElement("span");
        swatch.className = "pk-swatch";
        swatch.style.setProperty("--c", color);
        const n = counts?.get(value) ?? 0;
        const name = value === UNDEFINED ? label : `${label} solution${value === 1 ? "" : "s"}`;
        item.append(swatch, counts ? `${name}: ${n} (${((100 * n) / total).toFixed(1)}%)` : name);
        item.dataset.cells = String(n);
        return item;
      }),
    );
  }

  /** The drawn cell under a pointer event, or null off the map or before a run. */
  private cellAt(e: MouseEvent): { i: number; j: number; drawn: Drawn } | null {
    const drawn = this.drawn;
    if (!drawn) return null;
    const i = Math.floor((e.offsetX / this.map.clientWidth) * drawn.grid.columns);
    const j = Math.floor((e.offsetY / this.map.clientHeight) * drawn.grid.rows);
    const inside = i >= 0 && j >= 0 && i < drawn.grid.columns && j < drawn.grid.rows;
    return inside ? { i, j, drawn } : null;
  }

  private showHover(e: MouseEvent): void {
    const cell = this.cellAt(e);
    if (!cell) return;
    const center = cellCenter(cell.drawn.grid, cell.i, cell.j);
    const { u, v } = toMap(cell.drawn.map, center);
    const count = cell.drawn.atlas.counts[cell.j * cell.drawn.grid.columns + cell.i];
    const what = count === UNDEFINED ? "undefined (on the plane M1M2M3 or at a point)" : `${count} solution${count === 1 ? "" : "s"}`;
    this.hover.textContent = `u ${fmt(u)}, v ${fmt(v)} → O = (${center.map(fmt).join(", ")}): ${what}`;
  }

  private pick(e: MouseEvent): void {
    const cell = this.cellAt(e);
    if (!cell) return;
    this.showHover(e);
    this.camera = cellCenter(cell.drawn.grid, cell.i, cell.j);
    this.drawOverlay();
    for (const cb of this.pickListeners) cb(this.camera);
  }
}
