// The page's state in the URL hash, so that a link reproduces the view: the codec, and
// writing the hash after a change and applying one (on load and on `hashchange`).
//
//   #map=maze1&s=0.55,7.925,0&g=9.5,0.575,-90&r=0.2&h=&c=&m=reproduce&cmp=0&show=w&edits=…
//
// `edits` is the map's difference from its preset, run-length encoded (see encodeCells); a
// loaded map small enough is in the link whole (`size`, `res`, `o`, `cells`).

import { flash } from './dom.js';
import { setAll } from './editing.js';
import { PRESETS, plannerFromCodes, useCustomMap, usePreset } from './maps.js';
import { DEFAULT_SHOW, state } from './state.js';

const CUSTOM_HASH_LIMIT = 16000; // longest cell code of a loaded map kept in the link
const SHOW_KEYS = { waypoints: 'w', anchors: 'a', polygon: 'p', disks: 'd' };

const num = (v) => {
  if (v === null || v === undefined || v === '') return null;
  const x = Number(v);
  return Number.isFinite(x) ? x : null;
};
const fmt = (x) => (x === null || x === undefined ? '' : String(+x.toFixed(6)));

function pose(text) {
  if (!text) return null;
  const v = text.split(',').map(Number);
  return v.length === 3 && v.every(Number.isFinite) ? { x: v[0], y: v[1], deg: v[2] } : null;
}

/** The hash of `settings` (state.js; see the module comment), plus the `extras` parameters. */
export function encodeState(settings, extras = {}) {
  const p = new URLSearchParams();
  p.set('map', settings.preset);
  p.set('s', [settings.start.x, settings.start.y, settings.start.deg].map(fmt).join(','));
  p.set('g', [settings.goal.x, settings.goal.y, settings.goal.deg].map(fmt).join(','));
  p.set('r', fmt(settings.radius));
  p.set('h', fmt(settings.spacing));
  p.set('c', fmt(settings.cellSize));
  p.set('m', settings.method);
  p.set('cmp', settings.compare ? '1' : '0');
  p.set(
    'show',
    Object.entries(SHOW_KEYS)
      .filter(([k]) => settings.show[k])
      .map(([, v]) => v)
      .join(''),
  );
  for (const [k, v] of Object.entries(extras)) p.set(k, v);
  return '#' + p.toString();
}

/** The state stored in `hash`; fields that are absent or malformed are left out. */
export function decodeState(hash) {
  const p = new URLSearchParams(hash.replace(/^#/, ''));
  const out = {};
  if (p.has('map')) out.preset = p.get('map');
  const s = pose(p.get('s'));
  const g = pose(p.get('g'));
  if (s) out.start = s;
  if (g) out.goal = g;
  if (num(p.get('r')) !== null) out.radius = num(p.get('r'));
  if (p.has('h')) out.spacing = num(p.get('h'));
  if (p.has('c')) out.cellSize = num(p.get('c'));
  if (p.has('m')) out.method = p.get('m');
  if (p.has('cmp')) out.compare = p.get('cmp') === '1';
  if (p.has('show')) {
    const v = p.get('show');
    out.show = Object.fromEntries(Object.entries(SHOW_KEYS).map(([k, c]) => [k, v.includes(c)]));
  }
  if (p.has('edits')) out.edits = p.get('edits');
  out.params = p;
  return out;
}

// --- run-length coding of a cell array -------------------------------------------------------
// A sequence of (value, run length) pairs as LEB128 varints, then base64url. Maps differ from
// their preset in a few strokes, so the runs are long and the text short.

function pushVarint(bytes, n) {
  while (n >= 0x80) {
    bytes.push((n & 0x7f) | 0x80);
    n >>>= 7;
  }
  bytes.push(n);
}

function toBase64Url(bytes) {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) {
    s += String.fromCharCode(...bytes.slice(i, i + 0x8000));
  }
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const s = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

/** Run-length code of `cells` (small non-negative integers). */
export function encodeCells(cells) {
  const bytes = [];
  let i = 0;
  while (i < cells.length) {
    const v = cells[i];
    let j = i + 1;
    while (j < cells.length && cells[j] === v) j++;
    pushVarint(bytes, v);
    pushVarint(bytes, j - i);
    i = j;
  }
  return toBase64Url(bytes);
}

/** Inverse of encodeCells; null if `text` is not a valid code of `length` cells. */
export function decodeCells(text, length) {
  let bytes;
  try {
    bytes = fromBase64Url(text);
  } catch {
    return null;
  }
  const out = new Uint8Array(length);
  let pos = 0;
  let k = 0;
  const varint = () => {
    let n = 0;
    let shift = 0;
    for (;;) {
      if (k >= bytes.length || shift > 28) return -1;
      const b = bytes[k++];
      n += (b & 0x7f) * 2 ** shift;
      if (b < 0x80) return n;
      shift += 7;
    }
  };
  while (k < bytes.length) {
    const v = varint();
    const run = varint();
    if (v < 0 || run <= 0 || pos + run > length) return null;
    out.fill(v, pos, pos + run);
    pos += run;
  }
  return pos === length ? out : null;
}

/** The edit code of `cells` against `base`: 0 unchanged, else 1 + the new code. */
export function encodeEdits(base, cells) {
  const diff = new Uint8Array(cells.length);
  let any = false;
  for (let i = 0; i < cells.length; i++) {
    if (cells[i] !== base[i]) {
      diff[i] = cells[i] + 1;
      any = true;
    }
  }
  return any ? encodeCells(diff) : '';
}

/** `base` with the edits of `text` applied (a new array), or null if `text` does not fit. */
export function applyEdits(base, text) {
  const diff = decodeCells(text, base.length);
  if (!diff) return null;
  const out = base.slice();
  for (let i = 0; i < out.length; i++) {
    if (diff[i] > 0) {
      if (diff[i] > 3) return null;
      out[i] = diff[i] - 1;
    }
  }
  return out;
}

// --- the page's hash ---------------------------------------------------------------------

/** The hash of the current state. */
export function hashText() {
  const m = state.map;
  const extras = {};
  if (state.preset === 'custom') {
    const code = encodeCells(m.cells);
    if (code.length <= CUSTOM_HASH_LIMIT) {
      Object.assign(extras, { size: `${m.width}x${m.height}`, res: String(m.resolution), o: `${m.originX},${m.originY}`, cells: code });
    }
  } else {
    const edits = encodeEdits(m.base, m.cells);
    if (edits) extras.edits = edits;
  }
  return encodeState(state, extras);
}

/** Puts the current state in the address bar (without a history entry). */
export function writeHash() {
  const h = hashText();
  if (h !== location.hash) history.replaceState(null, '', h);
}

let hashTimer = 0;
/** `writeHash` 200 ms after the last call. */
export function scheduleHash() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(writeHash, 200);
}

/** The map of a link's `cells` (a loaded map), or null if there is none or it is unusable. */
function linkedMap(h) {
  const [w, hh] = (h.params.get('size') || '').split('x').map(Number);
  const res = Number(h.params.get('res'));
  const [ox, oy] = (h.params.get('o') || '').split(',').map(Number);
  const cells = w > 0 && hh > 0 && w * hh <= 1 << 24 ? decodeCells(h.params.get('cells'), w * hh) : null;
  if (!cells || !(res > 0) || !Number.isFinite(ox) || !Number.isFinite(oy)) return null;
  try {
    return { planner: plannerFromCodes(w, hh, res, ox, oy, cells), name: 'map from link', start: h.start, goal: h.goal, radius: null };
  } catch (e) {
    flash(`The map in the link is unusable: ${e.message}`);
    return null;
  }
}

/** Applies the state in `hash`: the map (and its edits), then the settings. */
export async function applyHash(hash) {
  const h = decodeState(hash);
  const linked = h.preset === 'custom' && h.params.get('cells') ? linkedMap(h) : null;
  if (linked) useCustomMap(linked);
  else {
    await usePreset(h.preset && PRESETS[h.preset] ? h.preset : 'maze1', false);
    if (h.edits) {
      const cells = applyEdits(state.map.base, h.edits);
      if (cells) setAll(cells);
      else flash('The map edits in the link do not fit this map; ignored.');
    }
  }
  // After the map: a preset brings its own poses and robot radius, the link overrides them.
  for (const k of ['radius', 'spacing', 'cellSize', 'compare']) if (k in h) state[k] = h[k];
  if (h.show) state.show = { ...DEFAULT_SHOW, ...h.show };
  if (h.method && state.methods.includes(h.method)) state.method = h.method;
  if (h.start) state.start = h.start;
  if (h.goal) state.goal = h.goal;
}
