// The atlas runs and a clicked cell moves the camera; the re-solve time after an edit and the atlas
// time are printed (not asserted).
import assert from "node:assert/strict";
import { test } from "node:test";
import { pageFixture, preset, shot, solvedAfter, solves, text } from "./helpers.mjs";

let page, errors;
pageFixture((f) => ({ page, errors } = f));

test("the atlas runs at 256x256 and a clicked cell moves the camera there", async () => {
  await preset(page, "equilateral-h2");
  assert.equal(await page.getByTestId("atlas-resolution").inputValue(), "256");
  await page.getByTestId("atlas-run").click();
  await page.waitForFunction(() => /ms for/.test(document.querySelector("[data-testid=atlas-time]").textContent));
  console.log(`# atlas: ${await text(page, "atlas-time")}`);
  const cells = await page.getByTestId("atlas-histogram").locator("li").evaluateAll((li) => li.reduce((s, e) => s + Number(e.dataset.cells), 0));
  assert.equal(cells, 256 * 256);
  await page.getByTestId("atlas").scrollIntoViewIfNeeded();
  await shot(page, "atlas-equilateral-h2");

  const canvas = page.getByTestId("atlas-canvas");
  await canvas.scrollIntoViewIfNeeded();
  const box = await canvas.boundingBox();
  const before = await solves(page);
  const oldImage = await page.evaluate(() => JSON.stringify(window.__pnpkit.problem.image_points));
  await page.mouse.click(box.x + box.width * 0.7, box.y + box.height * 0.3);
  await solvedAfter(page, before);
  const hover = await text(page, "atlas-hover");
  const O = hover.match(/O = \(([^)]*)\)/)[1].split(", ").map(Number);
  const result = await page.evaluate(() => ({ image: JSON.stringify(window.__pnpkit.problem.image_points), centers: window.__pnpkit.result.rotation.solutions.map((s) => s.center) }));
  assert.notEqual(result.image, oldImage, "the image points were regenerated");
  const near = result.centers.some((c) => Math.hypot(c[0] - O[0], c[1] - O[1], c[2] - O[2]) < 0.02 * Math.hypot(...O));
  assert.ok(near, `a rotation solution sits at the picked centre ${O}: ${JSON.stringify(result.centers)}`);
  await page.getByTestId("atlas").scrollIntoViewIfNeeded();
  await shot(page, "atlas-after-pick");
  assert.deepEqual(errors, []);
});

/** Edits one cell back and forth and takes the median of the page's own solve and solve+render times. */
async function editTimes(id, edits = 30) {
  await preset(page, id);
  const cell = page.getByTestId("cell-0-0");
  const original = await cell.inputValue();
  const solveMs = [], totalMs = [], parts = { tables: [], scene: [], atlas: [] };
  for (let k = 0; k < edits; ++k) {
    const before = await solves(page);
    await cell.fill(k % 2 ? original : String(Number(original) + 1e-3));
    await solvedAfter(page, before);
    const { lastSolveMs, lastTotalMs, lastPanelsMs } = await page.evaluate(() => window.__pnpkit);
    solveMs.push(lastSolveMs);
    totalMs.push(lastTotalMs);
    for (const k in parts) parts[k].push(lastPanelsMs[k]);
  }
  // The median of all but the first two (warm-up): steadier than the mean on a busy machine.
  const mean = (xs) => xs.slice(2).sort((a, b) => a - b)[Math.floor((xs.length - 2) / 2)];
  const n = await page.evaluate(() => window.__pnpkit.problem.object_points.length);
  const split = Object.entries(parts).map(([k, xs]) => `${k} ${mean(xs).toFixed(2)}`).join(", ");
  console.log(`# re-solve after an edit, n = ${n} (${id}): solve ${mean(solveMs).toFixed(3)} ms, solve + render ${mean(totalMs).toFixed(2)} ms [${split}] (median of ${edits - 2})`);
}

test("timings: re-solve after an edit for n <= 20 (printed)", async () => {
  for (const id of ["equilateral-h2", "p5p", "noisy-20"]) await editTimes(id);
  assert.deepEqual(errors, []);
});
