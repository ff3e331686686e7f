// The 3D view: control points, the plane M1M2M3, every optical centre with its mirror across that
// plane (Fig. 6 of the paper), rays, frustums and, for collinear points, the circle of centres.
// Rendered on demand: a frame is drawn only when the data, the selection, the size or the orbit change.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import type { Problem, Result, Vec3 } from "pnpkit";
import {
  COLORS,
  controlPoints,
  disposeTree,
  emphasizeRays,
  familyCircle,
  frustum,
  markerMesh,
  mirrorLink,
  planeOf,
  rays,
} from "./scene_build";
import { collectMarkers, sameRef, type Marker, type SolutionRef } from "./scene_markers";
import { triangleFrame } from "./scene_triangle";

export type { SolutionRef } from "./scene_markers";

/** Labels for every control point up to this many; beyond it only M1, M2, M3. */
const MAX_POINT_LABELS = 30;
/** A click within this many CSS pixels of a centre picks it (fingers are not mice). */
const PICK_RADIUS_PX = 16;

interface Drawn {
  marker: Marker;
  mesh: THREE.Mesh;
  radius: number;
  rays: THREE.LineSegments;
  frustum?: THREE.LineSegments;
  label: HTMLElement;
}

interface Label {
  el: HTMLElement;
  at: THREE.Vector3;
  /** Centre labels move aside for others at the same spot; point labels stay put. */
  stack: boolean;
}

/** What the camera was last fitted to, in the object frame. */
interface Framing {
  center: THREE.Vector3;
  radius: number;
}

/** Bounds that moved less than this (relative to their radius) keep the user's orbit. */
function barelyChanged(a: Framing, b: Framing): boolean {
  const ratio = b.radius / a.radius;
  return a.center.distanceTo(b.center) < 0.15 * a.radius && ratio > 0.8 && ratio < 1.25;
}

function el<K extends keyof HTMLElementTagNameMap>(tag: K, className: string, text = ""): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  e.className = className;
  e.textContent = text;
  return e;
}

export class SceneView {
  private readonly root = el("div", "pk-scene");
  private readonly labelLayer = el("div", "pk-scene-labels");
  private readonly legend = el("ul", "pk-scene-legend");
  private readonly message = el("div", "pk-scene-message");
  private readonly renderer: THREE.WebGLRenderer | null;
  private readonly camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
  private readonly controls: OrbitControls | null = null;
  private readonly scene = new THREE.Scene();
  /** The object frame, turned so that the plane M1M2M3 is level on screen. */
  private readonly content = new THREE.Group();
  private readonly resize: ResizeObserver | null = null;
  private drawn: Drawn[] = [];
  private labels: Label[] = [];
  private selected: SolutionRef | null = null;
  private selectListeners: ((sel: SolutionRef | null) => void)[] = [];
  private framing: Framing | null = null;
  private pendingFrame = 0;
  // setData's drawing waits for the next frame: an edit handler returns at once, and several
  // edits within one frame build the scene once.
  private pendingData: { problem: Problem; result: Result | null } | null = null;
  private pointerDown: { x: number; y: number } | null = null;

  constructor(container: HTMLElement) {
    this.root.dataset.testid = "scene";
    container.appendChild(this.root);
    this.renderer = SceneView.makeRenderer();
    if (!this.renderer) {
      this.root.classList.add("pk-scene-nogl");
      const fallback = el("div", "pk-scene-fallback", "3D view needs WebGL");
      fallback.dataset.testid = "scene-fallback";
      this.root.appendChild(fallback);
      return;
    }
    const canvas = this.renderer.domElement;
    canvas.className = "pk-scene-canvas";
    this.root.append(canvas, this.labelLayer, this.legend, this.message);
    this.scene.background = new THREE.Color("#f7f8fa");
    this.scene.add(new THREE.AmbientLight("#ffffff", 1.6));
    const sun = new THREE.DirectionalLight("#ffffff", 1.8);
    sun.position.set(1, 2, 1.5);
    this.scene.add(sun, this.content);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener("change", () => this.requestRender());
    canvas.addEventListener("pointerdown", (e) => (this.pointerDown = { x: e.offsetX, y: e.offsetY }));
    canvas.addEventListener("pointerup", (e) => this.click(e));
    this.resize = new ResizeObserver(() => this.fitCanvas());
    this.resize.observe(this.root);
  }

  private static makeRenderer(): THREE.WebGLRenderer | null {
    try {
      const renderer = new THREE.WebGLRenderer({ antialias: true });
      renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
      return renderer;
    } catch {
      return null; // no WebGL context (blocked, or no GPU and no software fallback)
    }
  }

  setData(problem: Problem, result: Result | null): void {
    if (!this.renderer) return;
    this.pendingData = { problem, result };
    this.requestRender();
  }

  private build(problem: Problem, result: Result | null): void {
    this.clear();
    const points = problem.object_points ?? [];
    this.message.textContent = points.length ? "" : "No object points to draw (a distance-only problem).";
    if (!points.length) {
      this.renderLegend(false, new Set(), false);
      return;
    }
    const pointSphere = new THREE.Sphere().setFromPoints(points.map((p) => new THREE.Vector3(...p)));
    const markers = collectMarkers(result, pointSphere.radius);
    const family = result?.rotation?.family ?? result?.orthogonal?.family;
    const extent: Vec3[] = [...points, ...markers.map((m) => m.center)];
    if (family) {
      const [x, y, z] = family.circle_center;
      const r = family.circle_radius;
      extent.push([x - r, y - r, z - r], [x + r, y + r, z + r]);
    }
    const sphere = new THREE.Sphere().setFromPoints(extent.map((p) => new THREE.Vector3(...p)));
    const size = sphere.radius > 0 ? sphere.radius : 1;
    const frame = points.length >= 3 ? triangleFrame(points[0], points[1], points[2]) : null;
    const next = { center: sphere.center, radius: size };
    if (!this.framing || !barelyChanged(this.framing, next)) this.frameCamera(next, frame?.normal ?? null, markers);

    this.content.add(controlPoints(points));
    points.forEach((p, i) => {
      if (i < 3 || points.length <= MAX_POINT_LABELS) this.addLabel(el("span", "pk-label pk-label-point", `M${i + 1}`), p, false);
    });
    if (frame) this.content.add(planeOf([points[0], points[1], points[2]], frame, sphere.center.toArray(), size));
    if (family) this.content.add(familyCircle(family, points, 0.3 * size));
    for (const marker of markers) this.addMarker(marker, points, size);
    const kinds = new Set(markers.map((m) => m.kind));
    this.renderLegend(frame !== null, kinds, family !== undefined);
    if (!markers.some((m) => sameRef(m.ref, this.selected))) this.selected = null;
    this.applySelection();
  }

  setSelected(sel: SolutionRef | null): void {
    this.selected = sel;
    this.applySelection();
  }

  onSelect(cb: (sel: SolutionRef | null) => void): void {
    this.selectListeners.push(cb);
  }

  dispose(): void {
    cancelAnimationFrame(this.pendingFrame);
    this.resize?.disconnect();
    this.controls?.dispose();
    this.clear();
    this.renderer?.dispose();
    this.root.remove();
    this.selectListeners = [];
  }

  private clear(): void {
    disposeTree(this.content);
    this.drawn = [];
    this.labels = [];
    this.labelLayer.replaceChildren();
  }

  private addLabel(label: HTMLElement, at: Vec3, stack: boolean): void {
    this.labels.push({ el: label, at: new THREE.Vector3(...at), stack });
    this.labelLayer.appendChild(label);
  }

  private addMarker(marker: Marker, points: Vec3[], size: number): void {
    const radius = 0.03 * size;
    const mesh = markerMesh(marker.kind, marker.center, radius);
    const lines = rays(marker.center, points, marker.kind);
    // Mirrors are not cameras: their rays only show when selected, and they get no frustum.
    lines.visible = marker.kind !== "mirror";
    const cone = marker.R ? frustum(marker.R, marker.center, 0.12 * size, COLORS[marker.kind]) : undefined;
    this.content.add(mesh, lines, ...(cone ? [cone] : []));
    if (marker.twin) this.content.add(mirrorLink(marker.center, marker.twin, 0.02 * size));
    const label = el("button", `pk-label pk-label-centre pk-label-${marker.kind}`, marker.label);
    label.type = "button";
    label.title = marker.title;
    label.dataset.testid = `scene-marker-${marker.ref.set}-${marker.ref.index}`;
    label.addEventListener("click", () => this.pick(marker.ref));
    this.addLabel(label, marker.center, true);
    this.drawn.push({ marker, mesh, radius, rays: lines, frustum: cone, label });
  }

  private applySelection(): void {
    for (const d of this.drawn) {
      const on = sameRef(d.marker.ref, this.selected);
      d.mesh.scale.setScalar((on ? 1.7 : 1) * d.radius);
      emphasizeRays(d.rays, d.marker.kind, on);
      if (d.marker.kind === "mirror") d.rays.visible = on;
      if (d.frustum) (d.frustum.material as THREE.LineBasicMaterial).color.set(on ? COLORS.emphasis : COLORS[d.marker.kind]);
      d.label.classList.toggle("pk-selected", on);
    }
    this.root.dataset.selected = this.selected ? `${this.selected.set}:${this.selected.index}` : "";
    this.requestRender();
  }

  private pick(sel: SolutionRef | null): void {
    this.setSelected(sel);
    for (const cb of this.selectListeners) cb(sel);
  }

  /** Picks the centre nearest to the click on screen (a ray cast against tiny spheres misses too often). */
  private click(e: PointerEvent): void {
    const down = this.pointerDown;
    this.pointerDown = null;
    if (!down || Math.hypot(e.offsetX - down.x, e.offsetY - down.y) > 5) return; // an orbit drag
    let best: Drawn | null = null;
    let bestDistance = PICK_RADIUS_PX;
    for (const d of this.drawn) {
      const s = this.toScreen(d.mesh.position);
      const distance = s ? Math.hypot(s.x - e.offsetX, s.y - e.offsetY) : Infinity;
      if (distance <= bestDistance) [best, bestDistance] = [d, distance];
    }
    this.pick(best ? best.marker.ref : null);
  }

  /** CSS-pixel position of an object-frame point on the canvas, or null behind the camera. */
  private toScreen(at: THREE.Vector3): { x: number; y: number } | null {
    const p = at.clone().applyMatrix4(this.content.matrixWorld).project(this.camera);
    if (p.z < -1 || p.z > 1) return null;
    return { x: ((p.x + 1) / 2) * this.root.clientWidth, y: ((1 - p.y) / 2) * this.root.clientHeight };
  }

  /**
   * Fits the camera to the bounds, looking obliquely down on the plane M1M2M3 from the side of the
   * cameras (not their mirrors). The object frame is turned so that this plane's normal is screen-up.
   */
  private frameCamera(framing: Framing, normal: Vec3 | null, markers: Marker[]): void {
    this.framing = { center: framing.center.clone(), radius: framing.radius };
    const up = new THREE.Vector3(...(normal ?? [0, 0, 1]));
    const cameras = markers.filter((m) => m.kind !== "mirror");
    const side = cameras.reduce((s, m) => s + new THREE.Vector3(...m.center).sub(framing.center).dot(up), 0);
    if (side < 0) up.negate();
    this.content.quaternion.setFromUnitVectors(up, new THREE.Vector3(0, 1, 0));
    this.content.updateMatrixWorld();
    const target = framing.center.clone().applyMatrix4(this.content.matrixWorld);
    const halfFov = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const fit = Math.min(halfFov, Math.atan(Math.tan(halfFov) * this.camera.aspect));
    const distance = (1.1 * framing.radius) / Math.sin(fit);
    this.camera.position.copy(target).addScaledVector(new THREE.Vector3(0.55, 0.6, 0.85).normalize(), distance);
    this.camera.near = distance / 200;
    this.camera.far = distance * 50;
    this.camera.updateProjectionMatrix();
    if (this.controls) {
      this.controls.target.copy(target);
      this.controls.maxDistance = distance * 20;
      this.controls.update();
    }
  }

  private renderLegend(plane: boolean, kinds: Set<string>, family: boolean): void {
    const entries: [string, string, string, boolean][] = [
      ["points", "dot", "control points", true],
      ["plane", "tri", "plane M1M2M3", plane],
      ["rotation", "dot", "rotation centres (det +1)", kinds.has("rotation")],
      ["mirror", "diamond", "mirrored centres (det −1)", kinds.has("mirror")],
      ["least_squares", "square", "least squares", kinds.has("least_squares")],
      ["ransac", "tri", "RANSAC", kinds.has("ransac")],
      ["family", "ring", "family circle (Theorem 6)", family],
    ];
    this.legend.dataset.testid = "scene-legend";
    this.legend.replaceChildren(
      ...entries
        .filter((e) => e[3])
        .map(([key, shape, text]) => {
          const item = el("li", "", text);
          const swatch = el("span", `pk-swatch pk-swatch-${shape}`);
          swatch.style.setProperty("--c", COLORS[key as keyof typeof COLORS]);
          item.prepend(swatch);
          return item;
        }),
    );
  }

  private fitCanvas(): void {
    if (!this.renderer) return;
    const w = this.root.clientWidth;
    const h = this.root.clientHeight;
    if (!w || !h) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  private requestRender(): void {
    if (this.pendingFrame || !this.renderer) return;
    this.pendingFrame = requestAnimationFrame(() => {
      const data = this.pendingData;
      this.pendingData = null;
      // Built while this frame is still pending, so that build's own requests are this frame.
      if (data) this.build(data.problem, data.result);
      this.pendingFrame = 0;
      this.renderer?.render(this.scene, this.camera);
      this.placeLabels();
    });
  }

  private placeLabels(): void {
    const placed: { x: number; y: number; w: number; h: number }[] = [];
    for (const label of this.labels) {
      const s = this.toScreen(label.at);
      label.el.hidden = s === null;
      if (!s) continue;
      // Centres close on screen (a rotation solution and its least-squares pose) stack their labels.
      let dy = 0;
      if (label.stack) {
        const box = { x: s.x, y: s.y, w: label.el.offsetWidth, h: label.el.offsetHeight };
        const hits = (b: typeof box) => placed.some((p) => b.x < p.x + p.w && p.x < b.x + b.w && b.y < p.y + p.h && p.y < b.y + b.h);
        while (hits({ ...box, y: s.y + dy })) dy += box.h;
        placed.push({ ...box, y: s.y + dy });
      }
      label.el.style.transform = `translate(${s.x.toFixed(1)}px, ${(s.y + dy).toFixed(1)}px)`;
      // Where the centre itself is on the canvas, for tests that click the marker, not its label.
      label.el.dataset.screenX = s.x.toFixed(1);
      label.el.dataset.screenY = s.y.toFixed(1);
    }
  }
}
