#!/usr/bin/env node
// The pictures of docs/: loads presets of the web calculator in headless Chromium and saves cropped
// PNGs of the panels that the pages talk about to docs/images/.
//
// Usage (from the repository root, after `npm ci` and a build of the page):
//   npm run build -w wasm && npm run build -w web
//   node scripts/docs-screenshots.mjs [--dist DIR] [--out DIR] [--only NAME,...]
// --dist: the built page to serve (default web/dist; it is only read). --out: where the PNGs go
// (default docs/images). --only: take just these shots (names as in SHOTS below, without .png).
//
// Chromium is Debian's /usr/bin/chromium, driven by playwright-core with the flags that
// web/tests/helpers.mjs uses. Each PNG is one element (locator.screenshot), so it stays small.
import { createReadStream, mkdirSync, mkdtempSync, rmSync, statSync } from "node:fs";
import { createServer } from "node:http";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const ROOT = path.dirname(path.dirname(fileURLToPath(import.meta.url)));

function option(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 && process.argv[i + 1] ? process.argv[i + 1] : fallback;
}
const DIST = path.resolve(option("dist", path.join(ROOT, "web", "dist")));
const OUT = path.resolve(option("out", path.join(ROOT, "docs", "images")));
const ONLY = option("only", "").split(",").filter(Boolean);

const TYPES = { ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".css": "text/css; charset=utf-8", ".wasm": "application/wasm" };

/** A read-only static server for DIST on 127.0.0.1 and a free port. */
function serve(root) {
  const server = createServer((req, res) => {
    const pathname = decodeURIComponent(new URL(req.url ?? "/", "http://localhost").pathname);
    let file = path.join(root, path.normalize(pathname));
    if (file.endsWith(path.sep)) file = path.join(file, "index.html");
    let info = null;
    try {
      info = statSync(file);
    } catch {}
    if (!info?.isFile() || !file.startsWith(root)) {
      res.writeHead(404).end("not found\n");
      return;
    }
    res.writeHead(200, { "content-type": TYPES[path.extname(file)] ?? "application/octet-stream", "content-length": info.size });
    createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, "127.0.0.1", () => resolve({ url: `http://127.0.0.1:${server.address().port}/`, server })));
}

/** Picks a preset and waits until the page has solved it and drawn (the 3D view and the atlas draw after the solve). */
async function preset(page, id) {
  const before = await page.evaluate(() => window.__pnpkit.solves);
  await page.getByTestId("preset").selectOption(id);
  await page.waitForFunction((n) => window.__pnpkit.solves > n, before);
  await page.waitForTimeout(1200);
}

/** Scrolls the element into view, waits for a frame, and saves it. */
async function shoot(page, selector, name, fit = false) {
  const locator = page.locator(selector).first();
  await locator.scrollIntoViewIfNeeded();
  await page.waitForTimeout(400);
  const file = path.join(OUT, `${name}.png`);
  if (fit) {
    // A solution table: crop to the heading and the table, without the empty width beside them.
    const box = await locator.boundingBox();
    const right = await locator.evaluate((e) => {
      // The last cell of each row, and the heading's text (the h3 box itself is as wide as the panel).
      const cells = [...e.querySelectorAll("tr > :last-child")].map((c) => c.getBoundingClientRect().right);
      const range = document.createRange();
      range.selectNodeContents(e.querySelector("h3"));
      return Math.max(range.getBoundingClientRect().right, ...cells);
    });
    const clip = { x: box.x, y: box.y, width: Math.min(box.width, right - box.x + 8), height: box.height };
    await page.screenshot({ path: file, clip, animations: "disabled" });
  } else {
    await locator.screenshot({ path: file, animations: "disabled" });
  }
  console.log(`${path.relative(ROOT, file)}  ${(statSync(file).size / 1024).toFixed(0)} KB  (${selector})`);
}

const NORMAL = { width: 1100, height: 860 };
const WIDE = { width: 1400, height: 860 }; // the solution tables are wide

// Each shot: a preset, optionally something to do on the page, and the element to crop.
const SHOTS = [
  // Def 1/2/3 counts and the Def 3 table with its mirror twins (docs/definitions.md).
  { name: "equilateral-counts", preset: "equilateral-h2", selector: ".counts-panel" },
  { name: "equilateral-orthogonal", preset: "equilateral-h2", selector: '[data-testid="table-orthogonal"]', viewport: WIDE, fit: true },
  // The 3D view of the eight optical centres: four above the plane, their mirrors below (Fig. 6).
  { name: "equilateral-view", preset: "equilateral-h2", selector: ".view-panel" },
  // Cases (i) and (ii) in the classification panel (docs/cases.md).
  { name: "theorem3-case2-classification", preset: "theorem3-case2", selector: ".class-panel" },
  { name: "case-iii-classification", preset: "case-iii", selector: ".class-panel" },
  // P4P with five solutions: counts 5/5, 1/4, 5/5 and the Result 3 pair (docs/bounds.md).
  { name: "p4p-five-counts", preset: "p4p-five", selector: ".counts-panel" },
  { name: "p4p-five-orthogonal", preset: "p4p-five", selector: '[data-testid="table-orthogonal"]', viewport: WIDE, fit: true },
  // Collinear points: the family of Theorem 6 (docs/degenerate.md).
  { name: "collinear-family", preset: "collinear-4", selector: '[data-testid="family"]' },
  { name: "collinear-view", preset: "collinear-4", selector: ".view-panel" },
  // Result 3 in the 3D view: O, O' and M4 on one line.
  { name: "mirror-pair-view", preset: "mirror-pair-p4p", selector: ".view-panel" },
  // The solution-count atlas of the equilateral triangle: the danger cylinder and the 4-solution region.
  // A horizontal plane at the true camera's height h = 2, where Theorem 3's four-solution region lies.
  {
    name: "equilateral-atlas",
    preset: "equilateral-h2",
    selector: ".atlas-panel",
    before: async (page) => {
      // Select the true pose, O = (0, 0, 2), so that the atlas marks it.
      const rows = page.locator('[data-testid^="solution-rotation-"]');
      for (let i = 0; i < (await rows.count()); ++i)
        if (/O \(0, 0, 2\)/.test((await rows.nth(i).textContent()) ?? "")) await rows.nth(i).click();
      await page.getByTestId("atlas-height").fill("2");
      await page.getByTestId("atlas-extent").fill("2.5");
      await page.getByTestId("atlas-run").click();
      await page.waitForFunction(() => /ms for/.test(document.querySelector('[data-testid="atlas-time"]')?.textContent ?? ""), null, { timeout: 60000 });
    },
  },
];

async function main() {
  statSync(path.join(DIST, "index.html")); // fails with a clear ENOENT when the page is not built
  mkdirSync(OUT, { recursive: true });
  const { url, server } = await serve(DIST);
  const profile = mkdtempSync(path.join(os.tmpdir(), "pnpkit-docs-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    viewport: NORMAL,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  const errors = [];
  try {
    const page = await context.newPage();
    page.on("console", (m) => m.type() === "error" && errors.push(`console: ${m.text()}`));
    page.on("pageerror", (e) => errors.push(`page: ${e.message}`));
    await page.goto(url);
    await page.waitForFunction(() => window.__pnpkit !== undefined);
    await page.evaluate(() => window.__pnpkit.ready);
    let current = "";
    for (const shot of SHOTS) {
      if (ONLY.length && !ONLY.includes(shot.name)) continue;
      await page.setViewportSize(shot.viewport ?? NORMAL);
      if (shot.preset !== current) {
        await preset(page, shot.preset);
        current = shot.preset;
      }
      if (shot.before) await shot.before(page);
      await shoot(page, shot.selector, shot.name, shot.fit);
    }
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
    server.close();
  }
  if (errors.length) {
    console.error(errors.join("\n"));
    process.exitCode = 1;
  }
}

await main();
