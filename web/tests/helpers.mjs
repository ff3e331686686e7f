// Shared by the browser tests: serve dist/ with serve.mjs on a free port, drive Debian's chromium
// headless through playwright-core, and collect console and page errors.
import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, rmSync } from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { after, before } from "node:test";
import { chromium } from "playwright-core";

const WEB = path.dirname(path.dirname(fileURLToPath(import.meta.url)));
const OUTPUT = path.join(WEB, "test-output");
mkdirSync(OUTPUT, { recursive: true });

export const LAPTOP = { width: 1366, height: 768 };
export const PHONE = { width: 390, height: 844 };

/** Starts serve.mjs on port 0 and resolves to its URL and a stop function. */
export function serve() {
  const child = spawn(process.execPath, [path.join(WEB, "serve.mjs"), "0"], { stdio: ["ignore", "pipe", "inherit"] });
  return new Promise((resolve, reject) => {
    let out = "";
    child.once("error", reject);
    child.once("exit", (code) => reject(new Error(`serve.mjs exited with ${code}`)));
    child.stdout.on("data", (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) resolve({ url: m[0], stop: () => child.kill() });
    });
  });
}

/** A fresh headless chromium profile; close() also removes it. */
export async function launch(viewport = LAPTOP) {
  const profile = mkdtempSync(path.join(os.tmpdir(), "pnpkit-web-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    headless: true,
    viewport,
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  return {
    context,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** A page at `url` with its console errors and page errors gathered in `errors`, ready once pnpkit has loaded. */
export async function open(context, url) {
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => errors.push(`page: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => window.__pnpkit !== undefined);
  await page.evaluate(() => window.__pnpkit.ready);
  return { page, errors };
}

export const text = (page, testid) => page.getByTestId(testid).textContent();

/** Waits until the page has solved more times than `before` (hook.solves). */
export const solvedAfter = (page, before) => page.waitForFunction((n) => window.__pnpkit.solves > n, before);
export const solves = (page) => page.evaluate(() => window.__pnpkit.solves);

/** Fills a cell and waits until the page has checked the edit (whether or not it solved). */
export async function edit(page, testid, value) {
  const before = await page.evaluate(() => window.__pnpkit.updates);
  await page.getByTestId(testid).fill(value);
  await page.waitForFunction((n) => window.__pnpkit.updates > n, before);
}

/** Picks a preset and waits for its solve. */
export async function preset(page, id) {
  const before = await solves(page);
  await page.getByTestId("preset").selectOption(id);
  await solvedAfter(page, before);
}

/** Saves test-output/NAME.png: the viewport, or the whole page with fullPage. */
export const shot = (page, name, fullPage = false) => page.screenshot({ path: path.join(OUTPUT, `${name}.png`), fullPage });

/**
 * For a test file: serve dist/, launch chromium and open the page once before its tests (then
 * `ready` gets { server, browser, page, errors }), and close everything after them.
 */
export function pageFixture(ready, viewport = LAPTOP) {
  const fixture = {};
  before(async () => {
    fixture.server = await serve();
    fixture.browser = await launch(viewport);
    Object.assign(fixture, await open(fixture.browser.context, fixture.server.url));
    ready(fixture);
  });
  after(async () => {
    await fixture.browser?.close();
    fixture.server?.stop();
  });
  return fixture;
}
