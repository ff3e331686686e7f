// Every preset solves in the page and shows its counts, with no console or page errors.
import assert from "node:assert/strict";
import { test } from "node:test";
import { pageFixture, preset, shot, text } from "./helpers.mjs";

let page, errors;
pageFixture((f) => ({ page, errors } = f));

const counts = async () => Promise.all(["count-distance", "count-rotation", "count-orthogonal"].map((id) => text(page, id)));

test("the page loads with no errors and shows the version and the case legend", async () => {
  const ms = await page.evaluate(() => window.__pnpkit.readyMs);
  console.log(`# page ready (wasm and three.js loaded, the first preset solved and drawn) ${ms.toFixed(0)} ms after navigation`);
  assert.match(await text(page, "version"), /^\d+\.\d+\.\d+$/);
  assert.equal(await page.getByTestId("legend-cases").locator("li").count(), 4);
  assert.deepEqual(errors, []);
});

// [preset, distance, rotation, orthogonal, extra check]
const EXPECTED = [
  ["equilateral-h2", "4 / 4", "4 / 4", "8 / 8"],
  ["theorem3-case1", "4 / 4", "4 / 4", "8 / 8"],
  // The right angle at M3 puts ray OM3 perpendicular to M1M2: the true pose is case (ii).
  ["theorem3-case2", "4 / 4", "4 / 4", "8 / 8", async () => assert.match(await text(page, "class-case-ii"), /perpendicular to M1M2/)],
  ["case-iii", "2 / 4", "2 / 4", "4 / 8", async () => assert.match(await text(page, "class-case-iii"), /right angles/)],
  ["case-iv", "1 / 4", "1 / 4", "2 / 8", async () => assert.match(await text(page, "class-case-iv"), /all right angles/)],
  ["coplanar-5", "1 / 1", "1 / 1", "2 / 2", async () => assert.match(await text(page, "class-points"), /coplanar \(n = 5\)/)],
  [
    "collinear-4",
    "1 / 1",
    "∞ (family)",
    "∞ (family)",
    async () => {
      assert.match(await text(page, "family"), /Theorem 6/);
      assert.match(await text(page, "family-pose"), /θ = 0°/);
      assert.match(await text(page, "class-points"), /collinear/);
      assert.match(await text(page, "class-conditioning"), /no condition number on this route/);
    },
  ],
  [
    "mirror-pair-p4p",
    null,
    null,
    null,
    async () => {
      assert.match(await text(page, "mirror-pair"), /Result 3 mirror pair/);
      assert.ok((await page.locator("tr.mirror-pair").count()) >= 2, "the pair's rows are marked");
    },
  ],
  ["p4p-five", "5 / 5", "1 / 4", "5 / 5", async () => assert.match(await text(page, "class-triple"), /^M\d M\d M\d$/)],
  ["p5p", "1 / 4", "1 / 4", "1 / 4"],
  [
    "noisy-20",
    "0 / 4",
    "0 / 4",
    "0 / 4",
    async () => assert.ok((await page.getByTestId("table-least-squares").locator("tbody tr").count()) >= 1, "least-squares poses listed"),
  ],
];

for (const [id, distance, rotation, orthogonal, extra] of EXPECTED)
  test(`preset ${id} shows its counts`, async () => {
    await preset(page, id);
    const [d, r, o] = await counts();
    if (distance) assert.deepEqual([d, r, o], [distance, rotation, orthogonal]);
    await extra?.();
    assert.equal(await page.getByTestId("stale").isHidden(), true);
    assert.equal(await page.getByTestId("solver-error").isHidden(), true);
    if (["theorem3-case2", "collinear-4", "mirror-pair-p4p", "noisy-20"].includes(id)) await shot(page, `laptop-${id}`);
    assert.deepEqual(errors, []);
  });

test("preset ransac-100 shows the RANSAC inliers", async () => {
  await preset(page, "ransac-100");
  assert.equal(await page.getByTestId("solver-error").isHidden(), true);
  const [k, n] = (await text(page, "ransac-inliers")).split(" / ").map(Number);
  assert.equal(n, 100);
  // 70 true inliers; with σ = 1 px, e^-4.5 = 1% of them fall outside a 3 px threshold, and an
  // outlier lands inside it only by chance.
  assert.ok(k >= 65 && k <= 72, `about 69 inliers, got ${k}`);
  await shot(page, "laptop-ransac-100");
  assert.deepEqual(errors, []);
});

test("a solution picked in a table is selected in the 3D view, and the other way round", async () => {
  await preset(page, "equilateral-h2");
  await page.getByTestId("solution-rotation-1").click();
  assert.equal(await page.getByTestId("scene").getAttribute("data-selected"), "rotation:1");
  assert.equal(await page.getByTestId("solution-rotation-1").getAttribute("aria-selected"), "true");
  // The label sits just right of its marker: a click at its left edge is on the marker.
  const marker = page.getByTestId("scene-marker-orthogonal-1");
  await marker.scrollIntoViewIfNeeded();
  const box = await marker.boundingBox();
  await page.mouse.click(box.x - 2, box.y + box.height / 2);
  await page.waitForFunction(() => document.querySelector("[data-testid=scene]").dataset.selected !== "rotation:1");
  const picked = await page.getByTestId("scene").getAttribute("data-selected");
  assert.match(picked, /^orthogonal:\d$/);
  const [, index] = picked.split(":");
  assert.equal(await page.getByTestId(`solution-orthogonal-${index}`).getAttribute("aria-selected"), "true");
  assert.deepEqual(errors, []);
});
