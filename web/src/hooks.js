// `window.playground`: hooks for the browser tests and the console (`playground.bench(100)`).

import { $ } from './dom.js';
import { planOptions, poseArray } from './planning.js';
import { state } from './state.js';

/**
 * Median and quartiles (ms per plan, conversion to JavaScript included) of `n` re-plans of
 * the current query with the selected method, and the median of the core's own time
 * (`core_median`: the plans' `time_ms`, batch means of a 0.1 ms clock); with `edit`, each plan follows a one-cell map
 * edit (toggled back and forth in a corner), so it includes rebuilding the obstacle structure.
 */
function bench(n = 100, { edit = false } = {}) {
  const { planner } = state.map;
  const s = poseArray(state.start);
  const g = poseArray(state.goal);
  const o = planOptions(state.method);
  const corner = new Uint32Array([0]);
  const original = state.map.cells[0];
  let flip = 0;
  // The core's own time of each plan (its `time_ms`), without the conversion to JavaScript.
  let core = 0;
  const plan = () => {
    if (edit) planner.setCells(corner, (flip ^= 1) ? (original === 1 ? 0 : 1) : original);
    core += planner.plan(s, g, o).time_ms;
  };
  planner.prepare();
  // performance.now() is coarsened to 0.1 ms here: time batches of `batch` plans.
  const batch = 5;
  const t = [];
  const c = [];
  for (let i = 0; i < Math.ceil(n / batch); i++) {
    core = 0;
    const t0 = performance.now();
    for (let k = 0; k < batch; k++) plan();
    t.push((performance.now() - t0) / batch);
    c.push(core / batch);
  }
  if (edit && flip) planner.setCells(corner, original);
  t.sort((a, b) => a - b);
  c.sort((a, b) => a - b);
  const m = t.length;
  const q = (f) => t[Math.min(m - 1, Math.floor(f * m))];
  const core_median = c[Math.min(m - 1, Math.floor(0.5 * m))];
  return { n: m * batch, batch, median: q(0.5), p25: q(0.25), p75: q(0.75), min: t[0], max: t[m - 1], core_median };
}

/** Installs `window.playground`; `view` is the map's MapView. */
export function exposeForTests(view) {
  window.playground = {
    state,
    get warmupMs() {
      return state.warmupMs;
    },
    view,
    get results() {
      return state.results;
    },
    get map() {
      return state.map;
    },
    /** Page position (px) of world (x, y). */
    toScreen: (x, y) => {
      const [px, py] = view.toScreen(x, y);
      const rect = $('map').getBoundingClientRect();
      return [px + rect.left, py + rect.top];
    },
    bench,
  };
}
