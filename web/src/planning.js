// Planning: runs the wasm planner on the state's query with the selected method (every method
// when comparing), and derives once per plan the sample columns that drawing and charts read.

import { curvaturePeak } from '../pkg/c2path_wasm.js';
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

/**
 * Plans the query once, untimed, with each method of `list`, so that the first timed plan of
 * the page does not include compiling the wasm code and building the map's obstacle structure
 * (7–22 ms instead of 1–2 ms); keeps what it took in `state.warmupMs`.
 */
function warmUp(planner, s, g, list) {
  const t0 = performance.now();
  for (const method of list) {
    try {
      curvaturePeak(planner.plan(s, g, planOptions(method)).segments);
    } catch {
      // A warm-up plan that fails has still run the code.
    }
  }
  state.warmupMs = performance.now() - t0;
}

/** The fields whose text the page rejected (state.invalid), as one error. */
function invalidFields() {
  const messages = Object.values(state.invalid);
  return messages.length ? { kind: 'input', message: messages.join('; ') } : null;
}

/** Plans the current query into `state.results` (none while a field is rejected). */
export function replan() {
  const { planner } = state.map;
  const list = state.compare ? state.methods : [state.method];
  const s = poseArray(state.start);
  const g = poseArray(state.goal);
  const rejected = invalidFields();
  if (!rejected && state.warmupMs === null) warmUp(planner, s, g, list);
  state.results = list.map((method) => {
    const primary = method === state.method;
    if (rejected) return { method, primary, error: rejected, ms: 0 };
    const t0 = performance.now();
    try {
      const plan = planner.plan(s, g, planOptions(method));
      const ms = performance.now() - t0;
      return { method, primary, plan, columns: columns(plan), peak: curvaturePeak(plan.segments), ms };
    } catch (error) {
      return { method, primary, error, ms: performance.now() - t0 };
    }
  });
  state.planCount++;
  document.body.dataset.planCount = String(state.planCount);
}

/** The selected method's result (the first one if it is missing). */
export const primaryResult = () => state.results.find((r) => r.primary) || state.results[0];
