// The page fits a phone (no horizontal overflow) and a laptop; screenshots of both go to test-output/.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { LAPTOP, PHONE, launch, open, preset, serve, shot } from "./helpers.mjs";

let server;
before(async () => (server = await serve()));
after(() => server?.stop());

const overflow = (page) => page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);

for (const [name, viewport] of [["phone", PHONE], ["laptop", LAPTOP]])
  test(`${name} (${viewport.width}x${viewport.height}): no horizontal overflow`, async () => {
    const browser = await launch(viewport);
    try {
      const { page, errors } = await open(browser.context, server.url);
      for (const id of ["equilateral-h2", "theorem3-case2", "collinear-4", "noisy-20"]) {
        await preset(page, id);
        assert.equal(await overflow(page), 0, `${id} overflows`);
      }
      await preset(page, "theorem3-case2");
      await shot(page, `${name}-top`);
      await shot(page, `${name}-full`, true);
      // Viewport-sized views of each panel, readable at full size.
      for (const panel of ["view", "class", "results", "atlas"]) {
        await page.locator(`.${panel}-panel`).evaluate((e) => e.scrollIntoView());
        await shot(page, `${name}-${panel}`);
      }
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
