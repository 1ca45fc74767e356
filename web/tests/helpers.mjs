// Shared set-up of the browser tests: a static server for web/ on 127.0.0.1 (random free
// port) and headless Chromium through playwright-core, failing on any console error.

import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { after, before } from 'node:test';
import { chromium } from 'playwright-core';

export const WEB = resolve(fileURLToPath(new URL('..', import.meta.url)));
export const ROOT = resolve(WEB, '..');

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.pgm': 'image/x-portable-graymap',
  '.yaml': 'text/yaml',
  '.ts': 'text/plain',
};

/** Serves `dir` on 127.0.0.1; resolves to { url, close }. */
export async function serve(dir = WEB) {
  const server = createServer(async (req, res) => {
    try {
      const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
      let file = normalize(join(dir, path));
      if (!file.startsWith(dir)) throw new Error('outside');
      if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] || 'application/octet-stream', 'cache-control': 'no-store' });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' });
      res.end('not found');
    }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  const { port } = server.address();
  return { url: `http://127.0.0.1:${port}/`, close: () => new Promise((ok) => server.close(ok)) };
}

export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];

export function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: CHROMIUM_ARGS,
  });
}

/**
 * A new page on `url` that records console errors and page errors in `errors`; resolves
 * once the playground has drawn its first plan.
 */
export async function openPage(browser, url, { viewport = { width: 1280, height: 800 }, hasTouch = false, deviceScaleFactor = 1 } = {}) {
  const context = await browser.newContext({ viewport, hasTouch, deviceScaleFactor, acceptDownloads: true });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 20000 });
  return { page, context, errors };
}

/** Waits until the page has re-planned at least once after `count`. */
export async function nextPlan(page, count) {
  await page.waitForFunction((c) => Number(document.body.dataset.planCount) > c, count, { timeout: 10000 });
}

export const planCount = (page) => page.evaluate(() => Number(document.body.dataset.planCount));

/** The `data-value` (full precision) of a stats element, NaN when absent. */
export async function statValue(page, id) {
  const v = await page.getAttribute(`[data-testid="${id}"]`, 'data-value');
  return v === null ? NaN : Number(v);
}

/** Runs `action`, then waits for the re-plan it causes and the frame that draws it. */
export async function replanned(page, action) {
  const n = await planCount(page);
  await action();
  await nextPlan(page, n);
  await page.evaluate(() => new Promise(requestAnimationFrame));
}

/** A binary PGM (P5) of `width` × `height` with luma `f(col, row)` (0 black … 255 white). */
export function pgm(width, height, f) {
  const header = Buffer.from(`P5\n${width} ${height}\n255\n`, 'ascii');
  const body = Buffer.alloc(width * height);
  for (let r = 0; r < height; r++) for (let c = 0; c < width; c++) body[r * width + c] = f(c, r);
  return Buffer.concat([header, body]);
}

/** Sends a touch sequence through CDP: `points` is a list of frames, each [[x, y], …]. */
export async function touchPath(page, frames) {
  const cdp = await page.context().newCDPSession(page);
  const pts = (f) => f.map(([x, y], id) => ({ x, y, id }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: pts(frames[0]) });
  for (const f of frames.slice(1)) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: pts(f) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

/** A checksum of the map's cells (FNV-1a), to compare maps across pages. */
export const cellsHash = (page) =>
  page.evaluate(() => {
    let h = 2166136261;
    for (const v of window.playground.map.cells) h = Math.imul(h ^ v, 16777619) >>> 0;
    return h;
  });

/**
 * Serves web/ and launches Chromium for the file's tests (before / after hooks); returns
 * `withPage(hash, body, options)`: opens the page (optionally with a hash), runs
 * `body(page, context)`, then checks the console was clean.
 */
export function browserSuite() {
  let server;
  let browser;
  before(async () => {
    server = await serve();
    browser = await launch();
  });
  after(async () => {
    await browser?.close();
    await server?.close();
  });
  return async function withPage(hash, body, options) {
    const { page, context, errors } = await openPage(browser, server.url + (hash || ''), options);
    try {
      await body(page, context);
      assert.deepEqual(errors, [], 'console errors');
    } finally {
      await context.close();
    }
  };
}
