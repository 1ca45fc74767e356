// Map edits: the brush (paint and erase), rectangles, clearing the walls and resetting to the
// map as loaded. Every edit goes to the wasm planner's grid, the one copy of the cells.

import { cellsEdited, state } from './state.js';

/** Sets the cells at image indices `indices` to `value` (0 free, 1 wall, 2 unknown). */
export function setCells(indices, value) {
  if (indices.length && state.map.planner.setCells(Uint32Array.from(indices), value)) cellsEdited(indices);
}

/** Sets the image rectangle between the corners to `value` (the planner clips it). */
export function fillRect(c0, r0, c1, r1, value) {
  if (state.map.planner.fillRect(c0, r0, c1, r1, value)) cellsEdited();
}

/** Sets every cell to `codes` (image order), one `setCells` per state that changes. */
export function setAll(codes) {
  const current = state.map.planner.occupancy();
  const byState = [[], [], []];
  for (let i = 0; i < codes.length; i++) if (current[i] !== codes[i]) byState[codes[i]]?.push(i);
  let changed = 0;
  byState.forEach((indices, value) => {
    if (indices.length) changed += state.map.planner.setCells(Uint32Array.from(indices), value);
  });
  if (changed) cellsEdited();
}

/** Removes every wall. */
export const clearWalls = () => fillRect(0, 0, state.map.width, state.map.height, 0);

/** Undoes every edit: the map as loaded. */
export const resetMap = () => setAll(state.map.base);

/** Adds the cells of a brush disk of `radius` px around fractional (col, row) to `out`. */
function brushCells(col, row, radius, out) {
  const { width, height } = state.map;
  const r = radius - 0.5;
  for (let rr = Math.floor(row - r); rr <= Math.floor(row + r); rr++) {
    for (let cc = Math.floor(col - r); cc <= Math.floor(col + r); cc++) {
      if (cc < 0 || rr < 0 || cc >= width || rr >= height) continue;
      if (Math.hypot(cc + 0.5 - col, rr + 0.5 - row) <= Math.max(0.5, r + 0.25)) out.add(rr * width + cc);
    }
  }
}

/**
 * Continues the brush stroke `stroke` ({ value, last: [col, row] | null }) to fractional
 * image position (col, row), painting the brush along the way.
 */
export function strokeTo(stroke, col, row) {
  const cells = new Set();
  const [pc, pr] = stroke.last || [col, row];
  const steps = Math.max(1, Math.ceil(Math.hypot(col - pc, row - pr) / Math.max(0.5, state.brush / 2)));
  for (let k = 1; k <= steps; k++) {
    const t = k / steps;
    brushCells(pc + (col - pc) * t, pr + (row - pr) * t, state.brush, cells);
  }
  if (!stroke.last) brushCells(col, row, state.brush, cells);
  stroke.last = [col, row];
  setCells([...cells], stroke.value);
}
