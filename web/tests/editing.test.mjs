// Editing the problem: bad cells get their message and keep their text while the last good result
// stays (marked stale), solver errors land near the row they name, keys move between cells, links
// reopen the problem, and import/export round-trips the interchange format.
import assert from "node:assert/strict";
import { test } from "node:test";
import { edit, open, pageFixture, preset, shot, solvedAfter, solves, text } from "./helpers.mjs";

let page, errors, browser;
pageFixture((f) => ({ page, errors, browser } = f));

const cell = (r, c) => page.getByTestId(`cell-${r}-${c}`);
const counts = () => Promise.all(["count-distance", "count-rotation", "count-orthogonal"].map((id) => text(page, id)));
const focused = () => page.evaluate(() => document.activeElement?.getAttribute("data-testid"));

/** Types into a cell and waits for the message at that cell. */
async function typeBad(r, c, value, message) {
  await edit(page, `cell-${r}-${c}`, value);
  assert.match(await text(page, `cell-error-${r}-${c}`), message);
  assert.equal(await cell(r, c).inputValue(), value, "the typed text is kept");
  assert.equal(await cell(r, c).getAttribute("aria-invalid"), "true");
  assert.equal(await cell(r, c).getAttribute("aria-describedby"), `cell-error-${r}-${c}-msg`);
  assert.deepEqual(await counts(), ["4 / 4", "4 / 4", "8 / 8"], "the last good result stays");
  assert.equal(await page.getByTestId("stale").isVisible(), true);
}

test("bad cells show a message at the cell, keep the text and the last good result", async () => {
  await preset(page, "equilateral-h2");
  await typeBad(1, 0, "", /empty/);
  await typeBad(1, 0, "abc", /not a number/);
  await typeBad(1, 0, "NaN", /NaN/);
  await shot(page, "laptop-bad-cell");
  await edit(page, "cell-1-0", "-0.5");
  assert.deepEqual(await counts(), ["4 / 4", "4 / 4", "8 / 8"]);
  assert.equal(await page.getByTestId("cell-error-1-0").count(), 0);
  assert.equal(await page.getByTestId("stale").isHidden(), true);
  assert.deepEqual(errors, []);
});

test("a duplicate control point is marked at its row", async () => {
  await preset(page, "equilateral-h2");
  await edit(page, "cell-1-0", "1");
  await edit(page, "cell-1-2", "0");
  const good = await counts();
  await edit(page, "cell-1-1", "0");
  assert.match(await text(page, "row-error-1"), /Row 2: same control point as row 1/);
  assert.equal(await cell(1, 1).getAttribute("aria-invalid"), "true");
  assert.deepEqual(await Promise.all([0, 1, 2].map((c) => cell(1, c).inputValue())), ["1", "0", "0"]);
  assert.deepEqual(await counts(), good, "the last good result stays");
  assert.equal(await page.getByTestId("stale").isVisible(), true);
  assert.deepEqual(errors, []);
});

test("a solver error shows its code and message, at the rows it names", async () => {
  await preset(page, "equilateral-h2");
  await edit(page, "cell-1-3", "720");
  const good = await counts();
  await edit(page, "cell-1-4", "240");
  assert.match(await text(page, "solver-error"), /coincident_rays.*image_points\[0\] and image_points\[1\]/);
  assert.match(await text(page, "row-error-0"), /coincident_rays/);
  assert.match(await text(page, "row-error-1"), /coincident_rays/);
  assert.equal(await cell(1, 3).inputValue(), "720");
  assert.equal(await page.getByTestId("stale").isVisible(), true);
  assert.deepEqual(await counts(), good, "the last good result stays");
  await shot(page, "laptop-solver-error");

  // A message naming an intrinsics field goes to that field.
  await preset(page, "equilateral-h2");
  await edit(page, "field-fx", "0");
  assert.match(await text(page, "field-error-fx"), /invalid_intrinsics: intrinsics.fx is 0/);
  await edit(page, "field-fx", "eight hundred");
  assert.match(await text(page, "field-error-fx"), /not a number/);
  assert.equal(await page.getByTestId("field-fx").inputValue(), "eight hundred");
});

test("arrows, Enter and Tab move between cells", async () => {
  await preset(page, "equilateral-h2");
  await cell(0, 0).click();
  const steps = [
    ["ArrowDown", "cell-1-0"],
    ["Enter", "cell-2-0"],
    ["ArrowRight", "cell-2-1"], // a cell entered by the keys is selected whole, so the arrow leaves it
    ["Shift+Enter", "cell-1-1"],
    ["ArrowUp", "cell-0-1"],
    ["ArrowLeft", "cell-0-0"],
    ["Tab", "cell-0-1"],
    ["ArrowLeft", "cell-0-0"],
  ];
  for (const [key, want] of steps) {
    await page.keyboard.press(key);
    assert.equal(await focused(), want, `after ${key}`);
  }
  // Inside a cell's text the arrows move the caret, not the focus.
  await cell(0, 4).click();
  await page.keyboard.press("End");
  await page.keyboard.press("ArrowLeft");
  assert.equal(await focused(), "cell-0-4");
});

test("rows can be added (empty cells are flagged) and removed; n stays at least 3", async () => {
  await preset(page, "p5p");
  let before = await page.evaluate(() => window.__pnpkit.updates);
  await page.getByTestId("add-row").click();
  await page.waitForFunction((n) => window.__pnpkit.updates > n, before);
  assert.equal(await focused(), "cell-5-0", "the new row's first cell has the focus");
  assert.match(await text(page, "cell-error-5-0"), /empty/);
  assert.equal(await page.getByTestId("stale").isVisible(), true);
  for (let r = 5; r > 2; --r) {
    before = await page.evaluate(() => window.__pnpkit.updates);
    await page.getByRole("button", { name: `Remove row ${r + 1}` }).click();
    await page.waitForFunction((n) => window.__pnpkit.updates > n, before);
  }
  assert.equal(await page.evaluate(() => window.__pnpkit.problem.object_points.length), 3);
  assert.equal(await page.getByRole("button", { name: "Remove row 3" }).isDisabled(), true);
  assert.equal(await page.getByTestId("stale").isHidden(), true);
});

test("bearings show bx, by, bz and hide the intrinsics; switching modes keeps the typed text", async () => {
  await preset(page, "theorem3-case1");
  const headers = await page.locator("table.points thead th").allTextContents();
  assert.deepEqual(headers.slice(1, 7), ["X", "Y", "Z", "bx", "by", "bz"]);
  assert.equal(await page.locator("#intrinsics").isHidden(), true);
  const bz = await cell(0, 5).inputValue();
  await page.getByTestId("mode").selectOption("normalized");
  assert.equal(await page.getByTestId("cell-0-5").count(), 0);
  await page.getByTestId("mode").selectOption("bearings");
  assert.equal(await cell(0, 5).inputValue(), bz, "bz survives the round trip");
});

test("the generator builds a problem from an axis-angle pose", async () => {
  await page.locator("#generator summary").click();
  await page.getByTestId("gen-layout").selectOption("general");
  await page.getByTestId("gen-n").fill("6");
  await page.getByTestId("gen-sigma").fill("0");
  await page.getByTestId("gen-camera").selectOption("axis_angle");
  await page.getByTestId("gen-axis").fill("1, 0, 0");
  await page.getByTestId("gen-angle").fill("180");
  await page.getByTestId("gen-t").fill("0.1, -0.2, 5");
  const before = await solves(page);
  await page.getByTestId("generate").click();
  await solvedAfter(page, before);
  assert.equal(await text(page, "count-rotation"), "1 / 4");
  const t = await page.evaluate(() => window.__pnpkit.result.rotation.solutions[0].t);
  assert.ok(Math.hypot(t[0] - 0.1, t[1] + 0.2, t[2] - 5) < 1e-9, `t = ${t}`);
  await page.getByTestId("gen-camera").selectOption("look_at");
  await page.locator("#generator summary").click();
});

/** The hash once it holds the problem now on the page. */
async function settledHash() {
  // Polled with evaluate, which awaits the decompression: waitForFunction may take the pending
  // promise itself for a truthy answer.
  const settled = () => page.evaluate(async () => {
    const problem = window.__pnpkit.problem;
    if (!location.hash.startsWith("#p=") || !problem) return false;
    const bytes = Uint8Array.from(atob(location.hash.slice(3).replace(/-/g, "+").replace(/_/g, "/")), (c) => c.charCodeAt(0));
    const json = await new Response(new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate-raw"))).text();
    return json === JSON.stringify(problem);
  });
  for (let tries = 0; !(await settled()); ++tries) {
    assert.ok(tries < 200, "the link never caught up with the problem on the page");
    await new Promise((resolve) => setTimeout(resolve, 25));
  }
  return page.evaluate(() => location.href); // page.url() can lag behind replaceState
}

async function reopen(url) {
  const other = await open(browser.context, url);
  const got = await Promise.all(["count-distance", "count-rotation", "count-orthogonal"].map((id) => text(other.page, id)));
  const problem = await other.page.evaluate(() => JSON.stringify(window.__pnpkit.problem));
  await other.page.reload();
  await other.page.evaluate(() => window.__pnpkit.ready);
  const reloaded = await other.page.evaluate(() => JSON.stringify(window.__pnpkit.problem));
  assert.deepEqual(other.errors, []);
  await other.page.close();
  return { counts: got, problem, reloaded };
}

test("a link reopens the same problem and counts, also after a reload", async () => {
  await preset(page, "theorem3-case1");
  const url = await settledHash();
  const again = await reopen(url);
  assert.deepEqual(again.counts, await counts());
  assert.equal(again.problem, await page.evaluate(() => JSON.stringify(window.__pnpkit.problem)));
  assert.equal(again.reloaded, again.problem);
});

test("a link holds a 300-point problem", async () => {
  await page.locator("#generator summary").click();
  await page.getByTestId("gen-n").fill("300");
  await page.getByTestId("gen-sigma").fill("0.5");
  const before = await solves(page);
  await page.getByTestId("generate").click();
  await solvedAfter(page, before);
  const url = await settledHash();
  console.log(`# 300-point link: ${url.length} characters`);
  const again = await reopen(url);
  assert.equal(JSON.parse(again.problem).object_points.length, 300);
  assert.deepEqual(again.counts, await counts());
  await page.locator("#generator summary").click();
});

test("a damaged link says so and falls back to the first preset", async () => {
  const other = await open(browser.context, `${page.url().split("#")[0]}#p=not-a-problem`);
  assert.match(await text(other.page, "preset-note"), /could not be read/);
  assert.equal(await text(other.page, "count-rotation"), "4 / 4");
  assert.deepEqual(other.errors, []);
  await other.page.close();
});

test("export and import round-trip the interchange format; CSV imports too", async () => {
  await preset(page, "p5p");
  const want = await counts();
  await page.locator("#io summary").click();
  await page.getByTestId("export").click();
  const exported = await page.getByTestId("io-text").inputValue();
  const problem = JSON.parse(exported);
  assert.equal(problem.object_points.length, 5);
  assert.ok(problem.intrinsics && problem.image_points);

  await preset(page, "equilateral-h2");
  await page.getByTestId("io-text").fill(exported);
  let before = await solves(page);
  await page.getByTestId("import").click();
  await solvedAfter(page, before);
  assert.deepEqual(await counts(), want);
  await page.getByTestId("export").click();
  assert.equal(await page.getByTestId("io-text").inputValue(), exported);

  const csv = "X,Y,Z,u,v\n1,0,0,720,240\n-0.5,0.8660254037844386,0,120,-106.41016151377545\n-0.5,-0.8660254037844386,0,120,586.4101615137754\n";
  await page.getByTestId("io-text").fill(csv);
  before = await solves(page);
  await page.getByTestId("import").click();
  await solvedAfter(page, before);
  assert.deepEqual(await counts(), ["4 / 4", "4 / 4", "8 / 8"]);

  await page.getByTestId("io-text").fill("{not json");
  await page.getByTestId("import").click();
  assert.match(await text(page, "io-message"), /Import failed: not valid JSON/);
  // A misspelt field is refused, not dropped; the problem on the page stays.
  await page.getByTestId("io-text").fill(exported.replace('"object_points"', '"tolerence":1e-6,"object_points"'));
  await page.getByTestId("import").click();
  assert.match(await text(page, "io-message"), /Import failed: unknown field "tolerence"/);
  assert.deepEqual(await counts(), ["4 / 4", "4 / 4", "8 / 8"]);
  await page.locator("#io summary").click();
  assert.deepEqual(errors, []);
});

// ---- Bad input in the middle of a table, across a mode switch, and through links (issue 6) ----

/** The page's cell texts, row by row. */
const cellTexts = () => page.evaluate(() =>
  [...document.querySelectorAll("table.points tbody tr")].map((tr) => [...tr.querySelectorAll("input")].map((i) => i.value)));

test("a bad value in the middle of a table is marked at its cell alone; everything typed stays", async () => {
  await preset(page, "p5p");
  const good = await counts();
  const typed = await cellTexts();
  const cases = [
    [2, 3, "12o.5", /not a number/],
    [2, 1, "NaN", /NaN/],
    [3, 4, "", /empty/],
  ];
  for (const [r, c, value, message] of cases) {
    await edit(page, `cell-${r}-${c}`, value);
    typed[r][c] = value;
    assert.match(await text(page, `cell-error-${r}-${c}`), message, `cell ${r}, ${c}`);
    assert.equal(await cell(r, c).getAttribute("aria-invalid"), "true");
  }
  // Only the bad cells are marked, every cell keeps its text, and the last good result stays.
  assert.equal(await page.locator("[data-testid^=cell-error-]").count(), cases.length);
  assert.deepEqual(await cellTexts(), typed);
  assert.deepEqual(await counts(), good);
  assert.equal(await page.getByTestId("stale").isVisible(), true);
  await shot(page, "laptop-bad-middle-cell");
  assert.deepEqual(errors, []);
});

test("switching the image kind with bad cells keeps their text and their marks", async () => {
  await preset(page, "equilateral-h2");
  const good = await counts();
  await edit(page, "cell-1-4", "x");  // v of row 2, the by slot for bearings
  await edit(page, "cell-2-1", "1e400");  // Y of row 3: too large for a double
  assert.match(await text(page, "cell-error-2-1"), /\S/);
  for (const mode of ["bearings", "pixels", "normalized"]) {
    const before = await page.evaluate(() => window.__pnpkit.updates);
    await page.getByTestId("mode").selectOption(mode);
    await page.waitForFunction((n) => window.__pnpkit.updates > n, before);
    assert.equal(await cell(1, 4).inputValue(), "x", `${mode}: the typed text stays`);
    assert.match(await text(page, "cell-error-1-4"), /not a number/, `${mode}: the mark stays`);
    assert.equal(await cell(2, 1).inputValue(), "1e400");
    assert.match(await text(page, "cell-error-2-1"), /\S/);
    assert.deepEqual(await counts(), good, `${mode}: the last good result stays`);
    assert.equal(await page.getByTestId("stale").isVisible(), true);
  }
  assert.deepEqual(errors, []);
});

/** A link to the page holding `problem` (the format of share.ts: deflate-raw JSON, base64url). */
async function linkOf(problem) {
  const { deflateRawSync } = await import("node:zlib");
  const hash = deflateRawSync(Buffer.from(JSON.stringify(problem))).toString("base64url");
  return `${page.url().split("#")[0]}#p=${hash}`;
}

test("a link or a reload after a bad edit opens the last good problem; a link to a refused problem marks it", async () => {
  await preset(page, "theorem3-case1");
  const goodUrl = await settledHash();
  const good = await counts();
  await edit(page, "cell-1-0", "oops");
  await edit(page, "cell-0-1", "1e999");
  // The link never holds a problem that does not parse: it still opens the last good one.
  assert.equal(await page.evaluate(() => location.href), goodUrl);
  const again = await reopen(await page.evaluate(() => location.href));
  assert.deepEqual(again.counts, good);

  // A link to a problem the solver refuses opens it as it is, with the error at the rows it names.
  const M = [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]];
  const refused = await open(browser.context, await linkOf({ object_points: M, image_points: [[0.5, 0], [0.5, 0], [-0.25, 0.43]] }));
  assert.match(await text(refused.page, "solver-error"), /coincident_rays.*image_points\[0\] and image_points\[1\] coincide/);
  assert.match(await text(refused.page, "row-error-1"), /coincident_rays/);
  assert.equal(await refused.page.getByTestId("cell-1-3").inputValue(), "0.5");
  await refused.page.reload();
  await refused.page.evaluate(() => window.__pnpkit.ready);
  assert.match(await text(refused.page, "solver-error"), /coincident_rays/, "and again after a reload");
  // Duplicate control points in a link are caught by the page's own check, at the row.
  const duplicate = await open(browser.context, await linkOf({ object_points: [M[0], M[0], M[2]], image_points: [[0.5, 0], [-0.25, -0.43], [-0.25, 0.43]] }));
  assert.match(await text(duplicate.page, "row-error-1"), /same control point as row 1/);
  assert.deepEqual(duplicate.errors, []);
  await duplicate.page.close();
  // A link whose problem is of the wrong shape says so, and falls back to the first preset.
  const shapeless = await open(browser.context, await linkOf({ object_points: "x", image_points: [] }));
  assert.match(await text(shapeless.page, "preset-note"), /could not be read|object_points/);
  assert.deepEqual([...refused.errors, ...shapeless.errors], []);
  await refused.page.close();
  await shapeless.page.close();
});
