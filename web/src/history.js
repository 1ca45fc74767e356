// Undo and redo: snapshots of the user's settings (poses, planner options, display toggles)
// and of the map's cells, one per finished change — a stroke, a drag, a typed value once the
// typing pauses. Loading another map starts a new history (its first state cannot be undone).

import { $ } from './dom.js';
import { setAll } from './editing.js';
import { changed, state } from './state.js';

const LIMIT = 200; // snapshots kept
const PAUSE_MS = 400; // typing or key moves that pause this long are one change

const past = [];
const future = [];
let current = null;
let timer = 0;
let gestures = 0; // pointer gestures in progress: their change is committed when they end
let restoreControls = () => {};

const copyPose = (p) => ({ x: p.x, y: p.y, deg: p.deg });

function snapshot() {
  return {
    start: copyPose(state.start),
    goal: copyPose(state.goal),
    radius: state.radius,
    spacing: state.spacing,
    cellSize: state.cellSize,
    method: state.method,
    compare: state.compare,
    show: { ...state.show },
    cells: state.map.cells,
  };
}

const sameNumber = (a, b) => a === b || (Number.isNaN(a) && Number.isNaN(b));

function sameCells(a, b) {
  if (a === b) return true;
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

function same(a, b) {
  const poses = ['start', 'goal'].every((k) => ['x', 'y', 'deg'].every((f) => sameNumber(a[k][f], b[k][f])));
  const settings = ['radius', 'spacing', 'cellSize'].every((k) => sameNumber(a[k], b[k])) && a.method === b.method && a.compare === b.compare;
  const show = Object.keys(a.show).every((k) => a.show[k] === b.show[k]);
  return poses && settings && show && sameCells(a.cells, b.cells);
}

function showButtons() {
  $('undo').disabled = past.length === 0;
  $('redo').disabled = future.length === 0;
  document.body.dataset.undo = String(past.length);
  document.body.dataset.redo = String(future.length);
}

/** Forgets every change: the state now is the first one (after loading a map). */
export function resetHistory() {
  clearTimeout(timer);
  past.length = 0;
  future.length = 0;
  current = snapshot();
  showButtons();
}

/** Records the state as one change if it differs from the last one recorded. */
export function commit() {
  clearTimeout(timer);
  timer = 0;
  if (!current || !state.map) return;
  const now = snapshot();
  if (same(now, current)) {
    current.cells = now.cells; // the same cells: keep the newer array
    return;
  }
  past.push(current);
  if (past.length > LIMIT) past.shift();
  future.length = 0;
  current = now;
  showButtons();
}

/** Commits after a pause (typing, key moves), unless a pointer gesture is still going on. */
export function commitSoon() {
  clearTimeout(timer);
  timer = setTimeout(() => {
    if (!gestures) commit();
  }, PAUSE_MS);
}

/** A pointer gesture (drag, stroke) starts: its changes become one step when it ends. */
export function gestureStart() {
  if (!gestures) commit(); // what was typed before is a step of its own
  gestures++;
}

/** Runs `change` (a discrete action: a menu, a button) as one step of its own. */
export function step(change) {
  commit();
  change();
  commit();
}

/** The gesture ends: commit its change. */
export function gestureEnd() {
  gestures = Math.max(0, gestures - 1);
  if (!gestures) commit();
}

/** Undoes what changed since the last commit (a stroke cut short by a second finger). */
export function revertPending() {
  if (current) restore(current);
}

function restore(snap) {
  clearTimeout(timer);
  timer = 0;
  state.start = copyPose(snap.start);
  state.goal = copyPose(snap.goal);
  for (const k of ['radius', 'spacing', 'cellSize', 'method', 'compare']) state[k] = snap[k];
  state.show = { ...snap.show };
  state.invalid = {};
  setAll(snap.cells);
  snap.cells = state.map.cells;
  restoreControls();
  changed();
}

/** Moves one step from stack `from` (after committing a pending change), `current` onto `to`. */
function travel(from, to) {
  commit();
  if (!from.length) return false;
  to.push(current);
  current = from.pop();
  restore(current);
  showButtons();
  return true;
}

/** Goes back one change. */
export const undo = () => travel(past, future);

/** Goes forward one undone change. */
export const redo = () => travel(future, past);

/**
 * Wires the buttons and Ctrl+Z / Ctrl+Shift+Z (also Ctrl+Y; ⌘ on a Mac) outside text fields;
 * `sync` shows the state in the controls after a step.
 */
export function wireHistory(sync) {
  restoreControls = sync;
  $('undo').addEventListener('click', undo);
  $('redo').addEventListener('click', redo);
  document.addEventListener('keydown', (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.altKey) return;
    const key = e.key.toLowerCase();
    if (key !== 'z' && key !== 'y') return;
    // A text field keeps its own undo of what is being typed.
    const t = e.target;
    if (t instanceof HTMLInputElement && t.type === 'text') return;
    e.preventDefault();
    if (key === 'y' || e.shiftKey) redo();
    else undo();
  });
}
