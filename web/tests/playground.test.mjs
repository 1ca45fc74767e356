// Browser tests of the playground in real headless Chromium (playwright-core, Debian's
// /usr/bin/chromium). They build nothing: run web/build.sh first. Every test fails on any
// console error or uncaught exception of the page.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { loadavg } from 'node:os';
import { gzipSync } from 'node:zlib';
import { ROOT, WEB, browserSuite, replanned, statValue } from './helpers.mjs';

const run = promisify(execFile);

const withPage = browserSuite();

const stats = (page) =>
  page.evaluate(() => ({
    length: Number(document.querySelector('[data-testid="stat-length"]').dataset.value ?? NaN),
    maxK: Number(document.querySelector('[data-testid="stat-max-curvature"]').dataset.value ?? NaN),
    minClearance: Number(document.querySelector('[data-testid="stat-min-clearance"]').dataset.value ?? NaN),
    ms: Number(document.querySelector('[data-testid="stat-time-ms"]').dataset.value ?? NaN),
    error: document.querySelector('[data-testid="error"]').hidden ? '' : document.querySelector('[data-testid="error"]').textContent,
  }));

/** Screen position (page px) of the primary plan's sample at fraction `f` of its length. */
const pathPoint = (page, f) =>
  page.evaluate((f) => {
    const { samples } = window.playground.results.find((x) => x.primary).plan;
    const [, x, y, heading] = samples[Math.floor(f * (samples.length - 1))];
    return { screen: window.playground.toScreen(x, y), x, y, heading };
  }, f);

describe('playground', () => {
  test('loads without console errors, draws the initial path and fills the stats', async () => {
    await withPage('', async (page) => {
      const s = await stats(page);
      assert.equal(s.error, '');
      assert.ok(s.length > 5 && s.length < 60, `length ${s.length}`);
      assert.ok(s.maxK > 0, `max κ ${s.maxK}`);
      assert.ok(s.ms > 0, `time ${s.ms}`);
      assert.ok(Number.isFinite(s.minClearance), 'the clearance stat is filled');
      for (const id of ['stat-length', 'stat-max-curvature', 'stat-min-clearance', 'stat-time-ms']) {
        assert.notEqual((await page.textContent(`[data-testid="${id}"]`)).trim(), '—', id);
      }
      // Pixels: along the path the canvas shows the |κ| colours (saturated), not the white
      // floor or the grey walls.
      const coloured = await page.evaluate(() => {
        const canvas = document.getElementById('map');
        const ctx = canvas.getContext('2d');
        const rect = canvas.getBoundingClientRect();
        const dpr = canvas.width / rect.width;
        const { samples } = window.playground.results.find((x) => x.primary).plan;
        let hits = 0;
        const probes = 20;
        for (let k = 1; k <= probes; k++) {
          const [, x, y] = samples[Math.floor((k / (probes + 1)) * (samples.length - 1))];
          const [px, py] = window.playground.toScreen(x, y);
          const d = ctx.getImageData(Math.round((px - rect.left) * dpr), Math.round((py - rect.top) * dpr), 1, 1).data;
          if (Math.max(d[0], d[1], d[2]) - Math.min(d[0], d[1], d[2]) > 60) hits++;
        }
        return hits;
      });
      assert.ok(coloured >= 16, `${coloured}/20 probes on the path are coloured`);
      // The chart has ink.
      const chartInk = await page.evaluate(() => {
        const c = document.getElementById('chart-k');
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let i = 3; i < d.length; i += 4) if (d[i] > 0) n++;
        return n;
      });
      assert.ok(chartInk > 2000, `chart pixels ${chartInk}`);
    });
  });

  test('painting a wall across the path changes the length; dragging the start changes it again', async () => {
    await withPage('', async (page) => {
      const before = await stats(page);
      const ppm = await page.evaluate(() => window.playground.toScreen(1, 0)[0] - window.playground.toScreen(0, 0)[0]);
      // A stroke across the path, perpendicular to it, closing the corridor. Where the
      // corridor is a bottleneck of the maze there is no way round: reset and try further on.
      let painted;
      for (const f of [0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8]) {
        const p = await pathPoint(page, f);
        const [cx, cy] = p.screen;
        const nx = -Math.sin(p.heading);
        const ny = -Math.cos(p.heading); // screen y points down
        const half = 0.6 * ppm;
        await replanned(page, async () => {
          await page.mouse.move(cx - nx * half, cy - ny * half);
          await page.mouse.down();
          await page.mouse.move(cx + nx * half, cy + ny * half, { steps: 12 });
          await page.mouse.up();
        });
        painted = await stats(page);
        if (painted.error === '') break;
        assert.match(painted.error, /no path/);
        await replanned(page, () => page.click('#reset'));
        assert.equal((await stats(page)).length, before.length);
      }
      assert.equal(painted.error, '', 'a corridor with a way round');
      assert.ok(Math.abs(painted.length - before.length) > 1e-6, `length ${before.length} → ${painted.length}`);
      await page.waitForFunction(() => /[#&]ez=/.test(location.hash));

      // Drag the start disk 0.4 m east along its corridor.
      const start = await page.evaluate(() => window.playground.state.start);
      const [sx, sy] = await page.evaluate(({ x, y }) => window.playground.toScreen(x, y), start);
      const [tx, ty] = await page.evaluate(({ x, y }) => window.playground.toScreen(x + 0.4, y), start);
      await replanned(page, async () => {
        await page.mouse.move(sx, sy);
        await page.mouse.down();
        await page.mouse.move(tx, ty, { steps: 8 });
        await page.mouse.up();
      });
      const dragged = await stats(page);
      assert.equal(dragged.error, '');
      assert.ok(Math.abs(dragged.length - painted.length) > 1e-6, `length ${painted.length} → ${dragged.length}`);
      const x = Number(await page.inputValue('#start-x'));
      assert.ok(Math.abs(x - (start.x + 0.4)) < 0.03, `start x input follows the drag: ${x}`);
    });
  });

  test('a goal inside a wall shows the error inline and the next valid edit recovers', async () => {
    await withPage('', async (page) => {
      const good = await stats(page);
      await replanned(page, () => page.fill('#goal-y', '0.02')); // the outer wall
      const bad = await stats(page);
      assert.match(bad.error, /goal/i);
      assert.ok(Number.isNaN(bad.length), 'no length while there is no path');
      assert.equal((await page.textContent('[data-testid="stat-length"]')).trim(), '—');
      assert.ok(await page.isVisible('[data-testid="error"]'));
      await replanned(page, () => page.fill('#goal-y', '0.575'));
      const back = await stats(page);
      assert.equal(back.error, '');
      assert.equal(back.length, good.length, 'same query, same length');
      assert.ok(!(await page.isVisible('[data-testid="error"]')));
    });
  });

  test('an unreachable goal is an inline "no path" error; clearing the wall recovers', async () => {
    await withPage('#map=maze1', async (page) => {
      const good = await stats(page);
      // Close the goal's dead-end cell (bottom right, open to the north) above the goal.
      await page.check('input[name=tool][value=rect]', { force: true });
      const goal = await page.evaluate(() => window.playground.state.goal);
      const a = await page.evaluate(({ x, y }) => window.playground.toScreen(x - 0.7, y + 0.3), goal);
      const b = await page.evaluate(({ x, y }) => window.playground.toScreen(x + 0.7, y + 0.45), goal);
      await replanned(page, async () => {
        await page.mouse.move(...a);
        await page.mouse.down();
        await page.mouse.move(...b, { steps: 4 });
        await page.mouse.up();
      });
      const bad = await stats(page);
      assert.match(bad.error, /no path: the goal is not reachable/);
      assert.ok(Number.isNaN(bad.length));
      await page.check('input[name=tool][value=rect-erase]', { force: true });
      await replanned(page, async () => {
        await page.mouse.move(...a);
        await page.mouse.down();
        await page.mouse.move(...b, { steps: 4 });
        await page.mouse.up();
      });
      const back = await stats(page);
      assert.equal(back.error, '');
      assert.ok(Math.abs(back.length - good.length) < 0.5, `${back.length} vs ${good.length}`);
    });
  });

  test('clearance violations are drawn in red on the map and shaded on the chart', async () => {
    await withPage('#map=maze1&m=reproduce', async (page) => {
      const v = await page.evaluate(() => window.playground.results[0].plan.clearance.violations.length);
      assert.ok(v > 0, 'the paper\'s reproduce curve cuts corners on this maze');
      assert.ok(await page.$eval('[data-testid="stat-min-clearance"]', (el) => el.classList.contains('bad')));
      const red = (id) =>
        page.evaluate((id) => {
          const c = document.getElementById(id);
          const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
          let n = 0;
          for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 0 && d[i] > 200 && d[i + 1] < 140 && d[i + 2] < 140) n++;
          return n;
        }, id);
      assert.ok((await red('map')) > 100, 'red stretches on the map');
      assert.ok((await red('chart-k')) > 100, 'red shading on the chart');
    });
  });

  test('bad inputs are errors naming the field (the page\'s limits) or the core\'s message, never a crash', async () => {
    await withPage('', async (page) => {
      const good = await stats(page);
      // Empty is the core's default radius (the placeholder).
      await replanned(page, () => page.fill('#radius', ''));
      assert.equal((await stats(page)).length, good.length);
      await replanned(page, () => page.fill('#radius', '-1'));
      assert.equal((await stats(page)).error, 'Robot radius r: -1 is below its minimum 0.01 m');
      // Within the page's limits, the core decides: a 3 m robot does not fit at the start.
      await replanned(page, () => page.fill('#radius', '3'));
      assert.match((await stats(page)).error, /start/);
      await replanned(page, () => page.fill('#radius', '0.2'));
      assert.equal((await stats(page)).error, '');
      // Straight at the binding: each call throws a JS Error with the core's message.
      const thrown = await page.evaluate(async () => {
        const { Planner } = await import('./pkg/c2path_wasm.js');
        const out = {};
        const attempt = (name, f) => {
          try {
            f();
            out[name] = 'no error';
          } catch (e) {
            out[name] = `${e instanceof Error}|${e.kind}|${e.end ?? ''}|${e.message}`;
          }
        };
        attempt('huge', () => Planner.fromLuma(100000, 100000, new Uint8Array(4), 0.05, 0, 0));
        attempt('short', () => Planner.fromLuma(10, 10, new Uint8Array(99), 0.05, 0, 0));
        attempt('png', () => Planner.fromImage(new Uint8Array([1, 2, 3]), 0.05, 0, 0));
        const p = Planner.fromLuma(40, 30, new Uint8Array(1200).fill(255), 0.05, 0, 0);
        attempt('pose', () => p.plan([1, 1], [1.5, 1, 0], {}));
        attempt('nan', () => p.plan([0.5, 0.5, NaN], [1.5, 1, 0], {}));
        attempt('method', () => p.plan([0.5, 0.5, 0], [1.5, 1, 0], { method: 'spline' }));
        attempt('option', () => p.plan([0.5, 0.5, 0], [1.5, 1, 0], { robot_radius: 'big' }));
        attempt('key', () => p.plan([0.5, 0.5, 0], [1.5, 1, 0], { robotRadius: 0.2 }));
        attempt('options', () => p.plan([0.5, 0.5, 0], [1.5, 1, 0], 'safe'));
        attempt('meta', () => Planner.fromRosImage(new Uint8Array([1]), { resolution: 0.05 }));
        attempt('outside', () => p.plan([0.5, 0.5, 0], [5, 1, 0], {}));
        attempt('same', () => p.plan([0.5, 0.5, 0], [0.5, 0.5, 0], {}));
        attempt('index', () => p.setCells(new Uint32Array([5000]), 1));
        attempt('state', () => p.fillRect(0, 0, 5, 5, 7));
        out.stillWorks = p.plan([0.5, 0.5, 0], [1.5, 1, 0], {}).length > 0;
        p.free();
        return out;
      });
      assert.match(thrown.huge, /^true\|map-too-large\|\|map too large/);
      assert.match(thrown.short, /^true\|bad-map\|\|bad map file: 99 pixels/);
      assert.match(thrown.png, /^true\|bad-map\|/);
      assert.match(thrown.pose, /^true\|input\|\|start must be \[x, y, heading\]/);
      assert.match(thrown.nan, /^true\|non-finite\|\|start heading must be a finite number/);
      // Options are read with serde: a method name it does not know is a bad value of `method`.
      assert.match(thrown.method, /^true\|input\|\|options.method: unknown variant `spline`, expected one of `raw`/);
      assert.match(thrown.option, /^true\|input\|\|options.robot_radius: invalid type: string "big", expected f64/);
      assert.match(thrown.key, /^true\|input\|\|options.robotRadius: unknown field `robotRadius`, expected one of `robot_radius`/);
      assert.match(thrown.options, /^true\|input\|\|options must be an object/);
      assert.match(thrown.meta, /^true\|input\|\|meta: missing field `origin`/);
      assert.match(thrown.outside, /^true\|outside-map\|goal\|goal \(5, 1\) is outside the map/);
      assert.match(thrown.same, /^true\|start-equals-goal\|/);
      assert.match(thrown.index, /^true\|input\|\|cell index 5000 is outside/);
      assert.match(thrown.state, /^true\|input\|\|cell state must be/);
      assert.equal(thrown.stillWorks, true);
    });
  });

  test('every method gives the max |κ| and length the CLI computes for the same inputs', async () => {
    const methods = await withMethods();
    assert.ok(methods.length >= 3, `methods: ${methods}`);
    const cli = await cliPlans(methods);
    await withPage('', async (page) => {
      const seen = new Set();
      for (const m of methods) {
        await replanned(page, () => page.selectOption('#method', m));
        const s = await stats(page);
        assert.equal(s.error, '', m);
        const want = cli[m];
        assert.equal(want.method, m);
        assert.ok(Math.abs(s.maxK - want.max_abs_curvature) <= 1e-9, `${m}: max κ ${s.maxK} vs CLI ${want.max_abs_curvature}`);
        assert.ok(Math.abs(s.length - want.length) <= 1e-9, `${m}: length ${s.length} vs CLI ${want.length}`);
        if (want.clearance) {
          assert.ok(Math.abs(s.minClearance - want.clearance.min_distance) <= 1e-9, `${m}: min clearance ${s.minClearance} vs CLI ${want.clearance.min_distance}`);
        }
        if (want.profile) {
          const tt = await statValue(page, 'stat-travel-time');
          assert.ok(Math.abs(tt - want.profile.travel_time) <= 1e-9, `${m}: travel time ${tt} vs CLI ${want.profile.travel_time}`);
        }
        const anchors = await page.evaluate(() => window.playground.results[0].plan.anchors.length);
        assert.equal(anchors, want.anchors.length, `${m}: anchors`);
        seen.add(s.maxK.toFixed(9));
      }
      assert.equal(seen.size, methods.length, 'the methods differ in max |κ|');
    });
  });

  test('the binding returns the CLI\'s JSON document, key for key, and Export JSON writes it', async () => {
    const methods = await withMethods();
    const cli = await cliPlans(methods);
    await withPage('', async (page) => {
      for (const m of methods) {
        await replanned(page, () => page.selectOption('#method', m));
        const plan = await page.evaluate(() => window.playground.results[0].plan);
        assert.deepEqual(keys(plan), keys(cli[m]), `${m}: the keys of the plan object and of the CLI's JSON`);
        const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
        const doc = JSON.parse(readFileSync(await download.path(), 'utf8'));
        assert.deepEqual(keys(doc.plans[0]), keys(cli[m]), `${m}: the keys of Export JSON and of the CLI's JSON`);
        assert.ok('safe' in doc.plans[0], `${m}: Export JSON has safe`);
        if (m === 'safe') {
          assert.equal(typeof doc.plans[0].safe.margin, 'number', 'the safe method says what it changed');
          assert.deepEqual(doc.plans[0].safe, cli[m].safe);
        } else assert.equal(doc.plans[0].safe, null);
      }
    });
  });

  test('compare-all overlays every method with a table row each', async () => {
    await withPage('', async (page) => {
      await replanned(page, () => page.check('#compare'));
      const rows = await page.$$eval('#compare-table tbody tr', (trs) => trs.map((tr) => tr.textContent));
      const methods = await page.$$eval('#method option', (o) => o.map((x) => x.value));
      assert.equal(rows.length, methods.length);
      for (const m of methods) assert.ok(rows.some((r) => r.includes(m)), m);
      await page.waitForFunction(() => location.hash.includes('cmp=1'));
    });
  });

  test('the rectangle tool, reset and clear edit the map', async () => {
    await withPage('', async (page) => {
      const before = await stats(page);
      await page.check('input[name=tool][value=rect]', { force: true });
      const p = await pathPoint(page, 0.35);
      const [cx, cy] = p.screen;
      const ppm = await page.evaluate(() => window.playground.toScreen(1, 0)[0] - window.playground.toScreen(0, 0)[0]);
      await replanned(page, async () => {
        await page.mouse.move(cx - 0.3 * ppm, cy - 0.3 * ppm);
        await page.mouse.down();
        await page.mouse.move(cx + 0.3 * ppm, cy + 0.3 * ppm, { steps: 5 });
        await page.mouse.up();
      });
      const walled = await stats(page);
      assert.ok(walled.error !== '' || Math.abs(walled.length - before.length) > 1e-6, 'the rectangle changed the plan');
      await replanned(page, () => page.click('#reset'));
      assert.equal((await stats(page)).length, before.length, 'reset restores the preset');
      await replanned(page, () => page.click('#clear'));
      const cleared = await stats(page);
      assert.equal(cleared.error, '');
      assert.ok(cleared.length < before.length - 5, `open floor is shorter: ${cleared.length}`);
    });
  });

  test('the URL hash restores the view (shareable link)', async () => {
    let hash;
    let want;
    await withPage('', async (page) => {
      await replanned(page, () => page.selectOption('#method', 'reproduce'));
      await replanned(page, () => page.fill('#radius', '0.22'));
      await replanned(page, () => page.fill('#goal-deg', '-45'));
      const p = await pathPoint(page, 0.6);
      await replanned(page, async () => {
        await page.mouse.move(...p.screen);
        await page.mouse.down();
        await page.mouse.up();
      });
      await page.waitForFunction(() => /[#&]ez=/.test(location.hash));
      await page.waitForTimeout(300); // the hash is written 200 ms after the last change
      hash = await page.evaluate(() => location.hash);
      want = await stats(page);
    });
    await withPage(hash, async (page) => {
      const got = await stats(page);
      assert.equal(got.length, want.length);
      assert.equal(got.maxK, want.maxK);
      assert.equal(await page.inputValue('#radius'), '0.22');
      assert.equal(await page.inputValue('#goal-deg'), '-45');
      assert.equal(await page.inputValue('#method'), 'reproduce');
    });
  });

  test('export JSON carries the plan, export PNG an image', async () => {
    await withPage('', async (page) => {
      const s = await stats(page);
      const [json] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
      const doc = JSON.parse(readFileSync(await json.path(), 'utf8'));
      assert.equal(doc.plans[0].length, s.length);
      assert.equal(doc.plans[0].max_abs_curvature, s.maxK);
      assert.ok(doc.plans[0].samples.length > 100);
      assert.equal(doc.plans[0].segments[0].length, 4);
      assert.match(doc.link, /#map=maze1/);
      const [png] = await Promise.all([page.waitForEvent('download'), page.click('#export-png')]);
      const bytes = readFileSync(await png.path());
      assert.deepEqual([...bytes.subarray(1, 4)], [0x50, 0x4e, 0x47], 'PNG signature');
      assert.ok(bytes.length > 10000, `PNG of ${bytes.length} bytes`);
      // Copy link: the clipboard may be refused headless; either way a note, no error.
      await page.click('#copy-link');
      await page.waitForSelector('.toast');
      assert.match(await page.textContent('.toast'), /link/i);
    });
  });

  test('maps load from a file input and by drag-and-drop; presets switch', async () => {
    await withPage('', async (page) => {
      const maze = await stats(page);
      // Drag and drop the maze PNG itself: the same map, so the same plan.
      const b64 = readFileSync(join(ROOT, 'assets/maze.png')).toString('base64');
      await replanned(page, () =>
        page.evaluate((b64) => {
          const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
          const dt = new DataTransfer();
          dt.items.add(new File([bytes], 'maze.png', { type: 'image/png' }));
          document.getElementById('drop').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
        }, b64),
      );
      assert.equal(await page.inputValue('#preset'), 'custom');
      assert.equal((await stats(page)).length, maze.length);
      // A ROS map through the file input: 384 × 384 px, poses placed automatically.
      await replanned(page, () => page.setInputFiles('#file', join(ROOT, 'assets/ros/turtlebot3_world.pgm')));
      assert.deepEqual(await page.evaluate(() => [window.playground.map.width, window.playground.map.originX]), [384, 0]);
      // The same with its YAML: the map_server origin (-10, -10) is honoured.
      await replanned(page, () =>
        page.setInputFiles('#file', [join(ROOT, 'assets/ros/turtlebot3_world.yaml'), join(ROOT, 'assets/ros/turtlebot3_world.pgm')]),
      );
      assert.deepEqual(await page.evaluate(() => [window.playground.map.width, window.playground.map.originX, window.playground.map.originY]), [384, -10, -10]);
      for (const id of ['rooms', 'turtlebot', 'maze2']) {
        await replanned(page, () => page.selectOption('#preset', id));
        const s = await stats(page);
        assert.equal(s.error, '', id);
        assert.ok(s.length > 1, `${id}: ${s.length}`);
      }
    });
  });

  test('touch: a finger drags the goal marker', async () => {
    await withPage(
      '',
      async (page) => {
        const before = await stats(page);
        const goal = await page.evaluate(() => window.playground.state.goal);
        const [gx, gy] = await page.evaluate(({ x, y }) => window.playground.toScreen(x, y), goal);
        const [tx, ty] = await page.evaluate(({ x, y }) => window.playground.toScreen(x, y + 0.5), goal);
        const cdp = await page.context().newCDPSession(page);
        const touch = (type, x, y) =>
          cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x, y, id: 1 }] });
        await replanned(page, async () => {
          await touch('touchStart', gx, gy);
          for (let k = 1; k <= 8; k++) await touch('touchMove', gx + ((tx - gx) * k) / 8, gy + ((ty - gy) * k) / 8);
          await touch('touchEnd');
        });
        const y = Number(await page.inputValue('#goal-y'));
        assert.ok(Math.abs(y - (goal.y + 0.5)) < 0.05, `goal y follows the finger: ${y}`);
        const after = await stats(page);
        assert.equal(after.error, '');
        assert.notEqual(after.length, before.length);
      },
      { viewport: { width: 390, height: 844 }, hasTouch: true, deviceScaleFactor: 2 },
    );
  });

  test('usable on a phone (390 × 844) and at 1280 × 800', async () => {
    for (const viewport of [
      { width: 390, height: 844 },
      { width: 1280, height: 800 },
    ]) {
      await withPage(
        '',
        async (page) => {
          const layout = await page.evaluate(() => {
            const box = (id) => document.getElementById(id).getBoundingClientRect();
            return { scroll: document.documentElement.scrollWidth, map: box('map'), stats: box('stat-length'), chart: box('chart-k') };
          });
          assert.ok(layout.scroll <= viewport.width, `no horizontal scroll at ${viewport.width}: ${layout.scroll}`);
          assert.ok(layout.map.width >= Math.min(340, viewport.width - 40), `map width ${layout.map.width}`);
          assert.ok(layout.map.height >= 250, `map height ${layout.map.height}`);
          assert.ok(layout.stats.width > 0 && layout.chart.width > 200);
          if (viewport.width === 1280) {
            // Everything important is on the first screen.
            for (const b of [layout.map, layout.stats, layout.chart]) assert.ok(b.bottom <= 800, `below the fold: ${JSON.stringify(b)}`);
          }
        },
        { viewport },
      );
    }
  });

  test('keyboard: every control is labelled and the map moves the selected marker', async () => {
    await withPage('', async (page) => {
      const unlabelled = await page.evaluate(() =>
        [...document.querySelectorAll('input, select, button, canvas[tabindex]')]
          .filter((el) => el.type !== 'file')
          .filter((el) => !(el.labels?.length || el.getAttribute('aria-label') || el.textContent.trim()))
          .map((el) => el.id || el.outerHTML.slice(0, 60)),
      );
      assert.deepEqual(unlabelled, []);
      await page.focus('#map');
      const x0 = Number(await page.inputValue('#goal-x'));
      await page.keyboard.press('g');
      await replanned(page, () => page.keyboard.press('ArrowLeft'));
      await replanned(page, () => page.keyboard.press('Shift+ArrowLeft'));
      assert.ok(Math.abs(Number(await page.inputValue('#goal-x')) - (x0 - 0.55)) < 1e-9);
      await replanned(page, () => page.keyboard.press('q'));
      assert.equal(await page.inputValue('#goal-deg'), '-85');
      // Tab reaches the method menu from the map's neighbours.
      await page.focus('#compare');
      await page.keyboard.press('Shift+Tab');
      assert.equal(await page.evaluate(() => document.activeElement.id), 'method');
    });
  });

  test('performance: re-plans on the maze (r = 0.2 m) measured for every method (logged; a 50 ms guard); the wasm size', async () => {
    // Targets are measured, not asserted (a timed test fails on a loaded machine and passes
    // a slow build on a fast one): these medians go to the log and docs/performance.md, with
    // the core's own time beside them (the rest is the report's conversion to JavaScript).
    // The guard only catches a pathological regression: 50 ms, ~14× today's slowest method
    // (raw and safe 3.6 ms, the core alone 2.7 and 3.1 ms, on a 2.0 GHz EPYC at load 1.5;
    // see docs/performance.md).
    const budget = Number(process.env.C2PATH_REPLAN_BUDGET_MS || 50);
    const budgetOf = () => budget;
    const wasm = readFileSync(join(WEB, 'pkg/c2path_wasm_bg.wasm'));
    const raw = statSync(join(WEB, 'pkg/c2path_wasm_bg.wasm')).size;
    const gz = gzipSync(wasm, { level: 9 }).length;
    console.log(`# wasm: ${(raw / 1024).toFixed(1)} KiB raw, ${(gz / 1024).toFixed(1)} KiB gzipped`);
    assert.ok(gz <= 300 * 1024, `gzipped wasm ${gz} B > 300 KiB`);
    await withPage('', async (page) => {
      const methods = await page.$$eval('#method option', (o) => o.map((x) => x.value));
      const initial = await page.inputValue('#method');
      const results = {};
      for (const m of methods) {
        await replanned(page, () => page.selectOption('#method', m));
        await page.evaluate(() => window.playground.bench(20)); // warm up (tier-up to optimised code)
        // Three rounds of 100, keep the round with the lowest median: the other processes
        // of a shared machine slow some rounds down, never speed one up.
        const rounds = [];
        for (let k = 0; k < 3; k++) rounds.push(await page.evaluate(() => window.playground.bench(100)));
        const r = rounds.reduce((a, b) => (b.median < a.median ? b : a));
        results[m] = r;
        console.log(
          `# re-plan ${m}: median ${r.median.toFixed(3)} ms (p25 ${r.p25.toFixed(3)}, p75 ${r.p75.toFixed(3)}, min ${r.min.toFixed(3)}) ` +
            `over ${r.n}; round medians ${rounds.map((x) => x.median.toFixed(2)).join(' / ')} ms; ` +
            `the core alone ${r.core_median.toFixed(3)} ms; load ${loadavg()[0].toFixed(1)}`,
        );
      }
      // An edit before every plan: the obstacle structure is rebuilt each time.
      await replanned(page, () => page.selectOption('#method', initial));
      const edited = await page.evaluate(() => window.playground.bench(100, { edit: true }));
      console.log(`# edit + re-plan ${initial}: median ${edited.median.toFixed(3)} ms (min ${edited.min.toFixed(3)}) over ${edited.n}`);
      assert.ok(edited.median <= 2 * budgetOf(initial), `edit + re-plan: median ${edited.median} ms`);
      // Every method, the raw baseline too: the certified check proves a grazing stretch of
      // its curve colliding in one piece, so its many near-collisions no longer cost ~6 ms.
      for (const m of methods) {
        assert.ok(results[m].median <= budgetOf(m), `${m}: median ${results[m].median} ms > ${budgetOf(m)} ms`);
      }
    });
  });
});

/** The CLI's `plan --method M --json -` document of each method (run once per method). */
const cliRuns = new Map();
async function cliPlans(methods) {
  const out = {};
  for (const m of methods) {
    if (!cliRuns.has(m)) {
      cliRuns.set(
        m,
        run('cargo', ['run', '-q', '-p', 'c2path-cli', '--', 'plan', '--method', m, '--json', '-'], {
          cwd: ROOT,
          maxBuffer: 1 << 28,
          timeout: 20 * 60 * 1000,
        }).then(({ stdout }) => JSON.parse(stdout)),
      );
    }
    out[m] = await cliRuns.get(m);
  }
  return out;
}

/** The keys of `v`, recursively: an object's sorted keys with theirs, an array's elements'. */
function keys(v) {
  if (Array.isArray(v)) return v.map(keys);
  if (v !== null && typeof v === 'object') return Object.fromEntries(Object.keys(v).sort().map((k) => [k, keys(v[k])]));
  return '·';
}

/** The methods the wasm module offers, asked in a throwaway page. */
async function withMethods() {
  let list = [];
  await withPage('', async (page) => {
    list = await page.$$eval('#method option', (o) => o.map((x) => x.value));
  });
  return list;
}
