// The one owner of the page's state: the user's settings (what the URL hash holds), the map
// (its wasm planner holds the only copy of the cells), the latest plans, and the change
// notifications that re-plan and redraw in the next animation frame.

/** Default display toggles. */
export const DEFAULT_SHOW = { waypoints: true, anchors: false, polygon: false, disks: false };

export const state = {
  // The user's settings; `radius` and `method` start as the core's defaults (see init).
  preset: 'maze1',
  start: { x: 0, y: 0, deg: 0 },
  goal: { x: 1, y: 1, deg: 0 },
  radius: NaN,
  spacing: null,
  cellSize: null,
  method: '',
  compare: false,
  show: { ...DEFAULT_SHOW },
  // The map tool: 'none' (markers only; a finger swipe scrolls), 'paint', 'erase', 'rect',
  // 'rect-erase'. Touch screens start with 'none' (see init).
  tool: 'paint',
  brush: 3,
  // The fields whose text the page rejected, by input id: the message naming the field.
  // While any is rejected nothing is planned.
  invalid: {},
  focus: 'start',
  // From the wasm module: its method names and `defaults()` (PlanOptions::default()).
  methods: [],
  defaults: null,
  // The map: { name, planner, width, height, resolution, originX, originY, base, cells };
  // `base` is the occupancy as loaded (for the edit code in the URL), `cells` the planner's
  // occupancy after the last edit (read-only: edits go through the planner).
  map: null,
  // The latest plans: [{ method, primary, plan (the binding's PlanReport), columns, error, ms }].
  results: [],
  planCount: 0,
  // How long the untimed warm-up plan before the first timed one took (ms; null before it).
  warmupMs: null,
  // What the pointer is about to do (a rectangle or the brush outline), drawn over the map.
  preview: null,
};

/** Takes the wasm module's method names and defaults; the settings start from them. */
export function init(methods, defaults) {
  state.methods = methods;
  state.defaults = defaults;
  state.method = defaults.method;
  state.radius = defaults.robot_radius;
  if (touchFirst()) state.tool = 'none';
}

/** Whether the main pointer is a finger (a phone or tablet): no tool draws by default. */
export const touchFirst = () => matchMedia('(pointer: coarse)').matches || (navigator.maxTouchPoints > 0 && !matchMedia('(hover: hover)').matches);

/** The robot radius to draw with: the setting, or the core's default while it is invalid. */
export const drawRadius = () => (Number.isFinite(state.radius) && state.radius > 0 ? state.radius : state.defaults.robot_radius);

const listeners = { map: [], cells: [], plan: [], draw: [] };

/**
 * Calls `fn` on `event`: `map` (a new map), `cells` (an edit; the changed image indices or
 * null for many), `plan` (the query changed: re-plan), `draw` (redraw).
 */
export const on = (event, fn) => listeners[event].push(fn);
const emit = (event, arg) => {
  for (const fn of listeners[event]) fn(arg);
};

/** Makes `loaded` ({ planner, name, … } from maps.js) the map, freeing the previous one. */
export function setMap(loaded) {
  const { planner } = loaded;
  if (state.map && state.map.planner !== planner) state.map.planner.free();
  planner.name = loaded.name;
  const cells = planner.occupancy();
  state.map = {
    name: loaded.name,
    planner,
    width: planner.width,
    height: planner.height,
    resolution: planner.resolution,
    originX: planner.originX,
    originY: planner.originY,
    base: cells,
    cells,
  };
  emit('map', state.map);
  changed();
}

/** After an edit of the planner's grid: re-reads its cells, repaints, re-plans. */
export function cellsEdited(indices = null) {
  state.map.cells = state.map.planner.occupancy();
  emit('cells', indices);
  changed();
}

const pending = { plan: true, draw: true, frame: 0 };

/** Schedules a re-plan (unless `plan` is false) and a redraw for the next animation frame. */
export function changed(plan = true) {
  if (plan) pending.plan = true;
  pending.draw = true;
  if (!pending.frame) pending.frame = requestAnimationFrame(frame);
}

/** Runs what `changed` scheduled, now. */
export function frame() {
  pending.frame = 0;
  if (!state.map) return;
  if (pending.plan) {
    pending.plan = false;
    emit('plan');
  }
  if (pending.draw) {
    pending.draw = false;
    emit('draw');
  }
}
