// Planning: runs the wasm planner on the state's query with the selected method (every method
// when comparing), and derives once per plan the sample columns that drawing and charts read.

import { state } from './state.js';

// Exactly Rust's f64::to_radians (x · (π / 180)), so poses match the CLI's bit for bit.
const DEG = Math.PI / 180;

/** `[x, y, heading (rad)]` of a page pose `{ x, y, deg }`. */
export const poseArray = (p) => [p.x, p.y, p.deg * DEG];

/**
 * The binding's options (the CLI JSON's keys) for `method`: the page's settings; an empty
 * spacing or cell size is null, the core's default (4 r, r).
 */
export const planOptions = (method) => ({
  robot_radius: state.radius,
  cell_size: state.cellSize,
  spacing: state.spacing,
  method,
});

/**
 * The plan's samples (rows `[s, x, y, heading, curvature]`) as columns of Float64Arrays, for
 * loops that read one quantity along the path.
 */
export function columns(plan) {
  const n = plan.samples.length;
  const out = { s: new Float64Array(n), x: new Float64Array(n), y: new Float64Array(n), heading: new Float64Array(n), curvature: new Float64Array(n) };
  const cols = [out.s, out.x, out.y, out.heading, out.curvature];
  plan.samples.forEach((row, i) => {
    for (let k = 0; k < 5; k++) cols[k][i] = row[k];
  });
  return out;
}

/** Plans the current query into `state.results`. */
export function replan() {
  const { planner } = state.map;
  const list = state.compare ? state.methods : [state.method];
  const s = poseArray(state.start);
  const g = poseArray(state.goal);
  state.results = list.map((method) => {
    const primary = method === state.method;
    const t0 = performance.now();
    try {
      const plan = planner.plan(s, g, planOptions(method));
      return { method, primary, plan, columns: columns(plan), ms: performance.now() - t0 };
    } catch (error) {
      return { method, primary, error, ms: performance.now() - t0 };
    }
  });
  state.planCount++;
  document.body.dataset.planCount = String(state.planCount);
}

/** The selected method's result (the first one if it is missing). */
export const primaryResult = () => state.results.find((r) => r.primary) || state.results[0];
