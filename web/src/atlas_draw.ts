// Drawing the atlas: the count heat map (one canvas pixel per cell) and the sharp overlay of axes,
// the triangle, the danger cylinder's trace and the camera marker (device-pixel canvas).
import type { Atlas, Vec3 } from "pnpkit";
import { cellSize, toMap, type MapFrame } from "./atlas_grid";
import { dot, sub, type TriangleFrame } from "./scene_triangle";

export const UNDEFINED = 255;

/** Discrete colours for 0..4 solutions (dark to light, readable in grey too), then "undefined". */
export const PALETTE: { value: number; color: string; label: string }[] = [
  { value: 0, color: "#2b2d42", label: "0" },
  { value: 1, color: "#3d5a98", label: "1" },
  { value: 2, color: "#2a9d8f", label: "2" },
  { value: 3, color: "#e9c46a", label: "3" },
  { value: 4, color: "#f4f1de", label: "4" },
  { value: UNDEFINED, color: "#e5383b", label: "undefined" },
];

const rgb = (hex: string): [number, number, number] => [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16)) as [number, number, number];

export function paintCounts(canvas: HTMLCanvasElement, atlas: Atlas): void {
  canvas.width = atlas.columns;
  canvas.height = atlas.rows;
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const image = ctx.createImageData(atlas.columns, atlas.rows);
  const colors = new Map(PALETTE.map((p) => [p.value, rgb(p.color)]));
  const fallback = rgb(PALETTE[PALETTE.length - 1].color);
  atlas.counts.forEach((count, k) => {
    const [r, g, b] = colors.get(count) ?? fallback;
    image.data.set([r, g, b, 255], 4 * k);
  });
  ctx.putImageData(image, 0, 0);
}

/** How many cells have each count; anything outside 0..4 is "undefined". */
export function histogram(atlas: Atlas): Map<number, number> {
  const h = new Map(PALETTE.map((p) => [p.value, 0]));
  for (const c of atlas.counts) {
    const key = h.has(c) ? c : UNDEFINED;
    h.set(key, (h.get(key) ?? 0) + 1);
  }
  return h;
}

/** Round tick values covering [-extent, extent], about five of them. */
export function ticks(extent: number): number[] {
  const raw = (2 * extent) / 5;
  const power = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw) ?? raw;
  const out: number[] = [];
  for (let t = Math.ceil(-extent / step) * step; t <= extent + 1e-9 * step; t += step) out.push(Math.abs(t) < 1e-9 * step ? 0 : t);
  return out;
}

export interface OverlayInput {
  map: MapFrame;
  triangle: [Vec3, Vec3, Vec3];
  frame: TriangleFrame;
  camera: Vec3 | null;
  /** The map's box inside the overlay, in CSS pixels. */
  box: { x: number; y: number; size: number };
}

const fmt = (t: number) => String(Number(t.toPrecision(3)));

export function drawOverlay(ctx: CanvasRenderingContext2D, input: OverlayInput): void {
  const { map, box } = input;
  const px = (u: number) => box.x + ((u + map.extent) / (2 * map.extent)) * box.size;
  const py = (v: number) => box.y + ((map.extent - v) / (2 * map.extent)) * box.size;
  ctx.font = "11px system-ui, sans-serif";
  ctx.lineWidth = 1;

  // Axes: ticks below and to the left of the map, with their titles.
  ctx.fillStyle = ctx.strokeStyle = "#57606a";
  ctx.strokeRect(box.x - 0.5, box.y - 0.5, box.size + 1, box.size + 1);
  for (const t of ticks(map.extent)) {
    ctx.beginPath();
    ctx.moveTo(px(t), box.y + box.size);
    ctx.lineTo(px(t), box.y + box.size + 4);
    ctx.moveTo(box.x, py(t));
    ctx.lineTo(box.x - 4, py(t));
    ctx.stroke();
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    ctx.fillText(fmt(t), px(t), box.y + box.size + 5);
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    ctx.fillText(fmt(t), box.x - 6, py(t));
  }
  ctx.textAlign = "center";
  ctx.textBaseline = "bottom";
  ctx.fillText(map.kind === "horizontal" ? "u: along M1→M2" : "u: horizontal, at the azimuth", box.x + box.size / 2, box.y + box.size + 33);
  ctx.save();
  ctx.translate(box.x - 33, box.y + box.size / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = "top";
  ctx.fillText(map.kind === "horizontal" ? "v: in the plane, ⊥ M1M2" : "height above M1M2M3", 0, 0);
  ctx.restore();

  ctx.save();
  ctx.beginPath();
  ctx.rect(box.x, box.y, box.size, box.size);
  ctx.clip();
  drawTriangle(ctx, input, px, py);
  drawCamera(ctx, input, px, py);
  ctx.restore();
}

type Axis = (t: number) => number;

/** Dark and light strokes together, so the lines read on every colour of the map. */
function haloStroke(ctx: CanvasRenderingContext2D, path: () => void, dash: number[] = []): void {
  ctx.setLineDash(dash);
  for (const [color, width] of [["rgba(255,255,255,0.85)", 3], ["#111", 1.25]] as const) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    path();
    ctx.stroke();
  }
  ctx.setLineDash([]);
}

function label(ctx: CanvasRenderingContext2D, text: string, x: number, y: number): void {
  ctx.font = "600 11px system-ui, sans-serif";
  ctx.textAlign = "left";
  ctx.textBaseline = "bottom";
  ctx.lineWidth = 3;
  ctx.lineJoin = "round"; // mitred joins spike out of the letters
  ctx.strokeStyle = "rgba(255,255,255,0.9)";
  ctx.strokeText(text, x + 4, y - 3);
  ctx.fillStyle = "#111";
  ctx.fillText(text, x + 4, y - 3);
}

/**
 * Horizontal plane: the triangle seen from above and the circle of the danger cylinder through it.
 * Vertical plane: the triangle's plane is the line v = 0; the cylinder cuts the map in two verticals.
 */
function drawTriangle(ctx: CanvasRenderingContext2D, input: OverlayInput, px: Axis, py: Axis): void {
  const { map, triangle, frame } = input;
  const at = triangle.map((p) => toMap(map, p));
  const cylinder = toMap(map, frame.circumcenter);
  const R = frame.circumradius;
  if (map.kind === "horizontal") {
    const scalePx = px(1) - px(0);
    haloStroke(ctx, () => ctx.arc(px(cylinder.u), py(cylinder.v), R * scalePx, 0, 2 * Math.PI), [5, 4]);
    haloStroke(ctx, () => {
      at.forEach((p, k) => (k ? ctx.lineTo(px(p.u), py(p.v)) : ctx.moveTo(px(p.u), py(p.v))));
      ctx.closePath();
    });
  } else {
    haloStroke(ctx, () => {
      ctx.moveTo(px(-map.extent), py(0));
      ctx.lineTo(px(map.extent), py(0));
    }, [2, 3]);
    const us = at.map((p) => p.u);
    haloStroke(ctx, () => {
      ctx.moveTo(px(Math.min(...us)), py(0));
      ctx.lineTo(px(Math.max(...us)), py(0));
    });
    // |w + u d| = R in the triangle's plane, with w the centroid relative to the circumcentre.
    const w = sub(map.center, frame.circumcenter);
    const b = dot(w, map.u);
    const disc = b * b - (dot(w, w) - R * R);
    if (disc > 0)
      for (const u of [-b - Math.sqrt(disc), -b + Math.sqrt(disc)])
        haloStroke(ctx, () => {
          ctx.moveTo(px(u), py(-map.extent));
          ctx.lineTo(px(u), py(map.extent));
        }, [5, 4]);
  }
  // Points that project onto one spot (seen edge-on in a vertical plane) share one label.
  const spots: { x: number; y: number; names: string[] }[] = [];
  at.forEach((p, k) => {
    const [x, y] = [px(p.u), py(p.v)];
    const spot = spots.find((s) => Math.hypot(s.x - x, s.y - y) < 3);
    if (spot) spot.names.push(`M${k + 1}`);
    else spots.push({ x, y, names: [`M${k + 1}`] });
  });
  for (const { x, y, names } of spots) {
    ctx.fillStyle = "#111";
    ctx.beginPath();
    ctx.arc(x, y, 2.5, 0, 2 * Math.PI);
    ctx.fill();
    label(ctx, names.join(" "), x, y);
  }
}

/** The current optical centre: solid when it lies in the map's plane, dashed when it is off it. */
function drawCamera(ctx: CanvasRenderingContext2D, input: OverlayInput, px: Axis, py: Axis): void {
  if (!input.camera) return;
  const c = toMap(input.map, input.camera);
  const x = px(c.u);
  const y = py(c.v);
  const inPlane = Math.abs(c.off) <= cellSize(input.map);
  haloStroke(ctx, () => ctx.arc(x, y, 7, 0, 2 * Math.PI), inPlane ? [] : [3, 3]);
  haloStroke(ctx, () => {
    ctx.moveTo(x - 11, y);
    ctx.lineTo(x + 11, y);
    ctx.moveTo(x, y - 11);
    ctx.lineTo(x, y + 11);
  });
  label(ctx, "O", x + 5, y);
}
