// Input on the map: pointer and touch (drag the markers and their heading handles, paint,
// draw rectangles), the cursor readout and brush outline, the keyboard (pick, move and turn a
// marker) and dropping map files.
//
// Touch: with no tool picked (the default on touch screens) a finger on the map scrolls the
// page, except on a marker, which it drags; with a drawing tool one finger draws and two
// fingers scroll the page (a stroke that a second finger joins is taken back).

import { openFiles, syncPoseInputs } from './controls.js';
import { $, flash, normalizeDeg } from './dom.js';
import { fillRect, strokeTo } from './editing.js';
import { commitSoon, gestureEnd, gestureStart, revertPending } from './history.js';
import { changed, drawRadius, state } from './state.js';

const round = (v, d) => +v.toFixed(d);
const poses = () => ({ start: state.start, goal: state.goal });
const slop = (pointerType) => (pointerType === 'touch' ? 24 : 11);

/** (x, y) clamped to the map's extent. */
function clampToMap(x, y) {
  const m = state.map;
  return [
    Math.min(Math.max(x, m.originX), m.originX + m.width * m.resolution),
    Math.min(Math.max(y, m.originY), m.originY + m.height * m.resolution),
  ];
}

/** The pose inputs and a re-plan after a marker moved. */
function posesMoved() {
  syncPoseInputs();
  changed();
}

/** The pointer's position over the canvas (CSS px). */
function pointerPos(e) {
  const rect = $('map').getBoundingClientRect();
  return [e.clientX - rect.left, e.clientY - rect.top];
}

/** The last pointer position over the map (CSS px), for the readout after an edit. */
let lastPointer = null;

/** Shows the world position and the cell under screen (px, py); whether it is on the map. */
function readout(view, px, py) {
  lastPointer = [px, py];
  const [x, y] = view.toWorld(px, py);
  const [col, row] = view.toCell(px, py).map(Math.floor);
  const m = state.map;
  const inside = col >= 0 && row >= 0 && col < m.width && row < m.height;
  $('readout').textContent = inside
    ? `x ${x.toFixed(2)} m · y ${y.toFixed(2)} m · ${['free', 'wall', 'unknown'][m.cells[row * m.width + col]]}`
    : '';
  return inside;
}

/** Updates the readout at the last pointer position (after the cells changed under it). */
export function refreshReadout(view) {
  if (lastPointer && $('readout').textContent) readout(view, ...lastPointer);
}

function hover(view, px, py, pointerType) {
  const inside = readout(view, px, py);
  const hit = view.hitTest(px, py, poses(), drawRadius(), slop(pointerType));
  $('map').style.cursor = hit ? (hit.part === 'handle' ? 'alias' : 'grab') : 'crosshair';
  if (!hit && inside && (state.tool === 'paint' || state.tool === 'erase')) {
    state.preview = { kind: 'brush', px, py, radius: state.brush, erase: state.tool === 'erase' };
    changed(false);
  } else if (state.preview) {
    state.preview = null;
    changed(false);
  }
}

const KEY_MOVES = {
  ArrowLeft: [-1, 0],
  ArrowRight: [1, 0],
  ArrowUp: [0, 1],
  ArrowDown: [0, -1],
};

function onKey(e) {
  const p = state[state.focus];
  const step = (e.shiftKey ? 10 : 1) * state.map.resolution;
  const turn = e.shiftKey ? 15 : 5;
  const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  if (key === 's' || key === 'g') {
    state.focus = key === 's' ? 'start' : 'goal';
    flash(`${key === 's' ? 'Start' : 'Goal'} selected`);
  } else if (KEY_MOVES[key]) {
    const [dx, dy] = KEY_MOVES[key];
    p.x = round(p.x + dx * step, 3);
    p.y = round(p.y + dy * step, 3);
  } else if (key === 'q' || key === 'e') {
    p.deg = normalizeDeg(round(p.deg + (key === 'q' ? turn : -turn), 1));
  } else return;
  e.preventDefault();
  [p.x, p.y] = clampToMap(p.x, p.y).map((v) => round(v, 3));
  posesMoved();
  commitSoon();
}

/** Whether the tool draws on the map. */
const drawing = () => state.tool !== 'none';

/** The browser may scroll from a finger on the map only while no tool draws. */
export function setTouchAction() {
  $('map').style.touchAction = drawing() ? 'none' : 'pan-x pan-y';
}

/** Listens to the map canvas of `view` and the drop zone around it. */
export function wireMap(view) {
  const canvas = $('map');
  let drag = null;
  // Two fingers scrolling the page: { ids, mid: [x, y] } (client px).
  let pan = null;
  const fingers = new Map(); // touch pointers down on the map: id → [clientX, clientY]
  const midpoint = () => {
    const p = [...fingers.values()];
    return [(p[0][0] + p[1][0]) / 2, (p[0][1] + p[1][1]) / 2];
  };
  setTouchAction();
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  // A finger on a marker drags it even while the page may scroll: no scroll for that touch.
  canvas.addEventListener(
    'touchstart',
    (e) => {
      if (!state.map || drawing() || e.touches.length !== 1) return;
      const t = e.touches[0];
      const rect = canvas.getBoundingClientRect();
      if (view.hitTest(t.clientX - rect.left, t.clientY - rect.top, poses(), drawRadius(), slop('touch'))) e.preventDefault();
    },
    { passive: false },
  );
  canvas.addEventListener('pointerdown', (e) => {
    if (!state.map) return;
    if (e.pointerType === 'touch') {
      fingers.set(e.pointerId, [e.clientX, e.clientY]);
      if (fingers.size === 2 && drawing()) {
        // A second finger: scroll, and take back what the first one drew.
        if (drag && (drag.kind === 'paint' || drag.kind === 'rect')) {
          state.preview = null;
          revertPending();
          gestureEnd();
          drag = null;
        }
        pan = { mid: midpoint() };
        return;
      }
    }
    if (drag || pan) return;
    if (e.button !== 0 && e.button !== 2) return;
    const [px, py] = pointerPos(e);
    readout(view, px, py);
    const hit = view.hitTest(px, py, poses(), drawRadius(), slop(e.pointerType));
    // No tool: only the markers react (a finger elsewhere scrolls the page).
    if (!hit && !drawing() && e.button !== 2) return;
    canvas.setPointerCapture(e.pointerId);
    gestureStart();
    e.preventDefault();
    canvas.focus({ preventScroll: true });
    if (hit) {
      state.focus = hit.which;
      const [cx, cy] = view.toScreen(state[hit.which].x, state[hit.which].y);
      drag = { id: e.pointerId, kind: hit.part, which: hit.which, dx: cx - px, dy: cy - py };
      canvas.style.cursor = 'grabbing';
      return;
    }
    const erase = e.button === 2 || state.tool === 'erase' || state.tool === 'rect-erase';
    const [col, row] = view.toCell(px, py);
    if (state.tool === 'rect' || state.tool === 'rect-erase') {
      const [c, r] = [Math.round(col), Math.round(row)];
      drag = { id: e.pointerId, kind: 'rect', erase };
      state.preview = { kind: 'rect', c0: c, r0: r, c1: c, r1: r, erase };
      changed(false);
    } else {
      drag = { id: e.pointerId, kind: 'paint', value: erase ? 0 : 1, last: null };
      strokeTo(drag, col, row);
      readout(view, px, py);
    }
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!state.map) return;
    if (fingers.has(e.pointerId)) fingers.set(e.pointerId, [e.clientX, e.clientY]);
    if (pan) {
      if (fingers.size === 2) {
        const mid = midpoint();
        window.scrollBy(pan.mid[0] - mid[0], pan.mid[1] - mid[1]);
        pan.mid = mid;
      }
      return;
    }
    const [px, py] = pointerPos(e);
    if (!drag) {
      hover(view, px, py, e.pointerType);
      return;
    }
    if (e.pointerId !== drag.id) return;
    readout(view, px, py);
    if (drag.kind === 'body') {
      const [x, y] = clampToMap(...view.toWorld(px + drag.dx, py + drag.dy));
      state[drag.which].x = round(x, 3);
      state[drag.which].y = round(y, 3);
      posesMoved();
    } else if (drag.kind === 'handle') {
      const p = state[drag.which];
      const [wx, wy] = view.toWorld(px, py);
      const deg = (Math.atan2(wy - p.y, wx - p.x) * 180) / Math.PI;
      p.deg = normalizeDeg(e.shiftKey ? Math.round(deg / 15) * 15 : round(deg, 1));
      posesMoved();
    } else if (drag.kind === 'paint') {
      const [col, row] = view.toCell(px, py);
      strokeTo(drag, col, row);
      state.preview = { kind: 'brush', px, py, radius: state.brush, erase: drag.value === 0 };
      readout(view, px, py);
    } else if (drag.kind === 'rect') {
      const [col, row] = view.toCell(px, py);
      state.preview.c1 = Math.round(col);
      state.preview.r1 = Math.round(row);
      changed(false);
    }
  });
  const end = (e) => {
    fingers.delete(e.pointerId);
    if (pan) {
      if (fingers.size === 0) pan = null;
      return;
    }
    if (!drag || e.pointerId !== drag.id) return;
    const d = drag;
    drag = null;
    if (d.kind === 'rect' && e.type === 'pointerup') {
      const p = state.preview;
      fillRect(p.c0, p.r0, p.c1, p.r1, d.erase ? 0 : 1);
    }
    state.preview = null;
    canvas.style.cursor = '';
    changed(false);
    gestureEnd();
    if (e.type === 'pointerup') refreshReadout(view);
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('pointerleave', () => {
    if (drag) return; // the readout follows a drag off the map
    $('readout').textContent = '';
    if (!drag && state.preview) {
      state.preview = null;
      changed(false);
    }
  });
  canvas.addEventListener('keydown', onKey);
  canvas.addEventListener('focus', () => changed(false));
  canvas.addEventListener('blur', () => changed(false));

  // Drag and drop of map files.
  const drop = $('drop');
  drop.addEventListener('dragover', (e) => {
    e.preventDefault();
    drop.classList.add('dragging');
  });
  drop.addEventListener('dragleave', () => drop.classList.remove('dragging'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('dragging');
    const files = e.dataTransfer?.files;
    if (files?.length) openFiles(files);
  });
  new ResizeObserver(() => changed(false)).observe(drop);
}
