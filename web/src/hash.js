// The page's state in the URL hash, so that a link reproduces the view: the codec, and
// writing the hash after a change and applying one (on load and on `hashchange`).
//
//   #map=maze1&s=0.55,7.925,0&g=9.5,0.575,-90&r=0.2&h=&c=&m=reproduce&cmp=0&show=w&ez=…
//
// `ez` is the map's difference from its preset and `z` a loaded map whole (with `size`, `res`,
// `o`): the cells bit-packed (two bits each), deflated (CompressionStream) and base64url
// coded. A loaded map whose code is still longer than MAP_LINK_LIMIT stays out of the link,
// and Copy link says so. Older links' run-length codes (`edits`, `cells`) still open.

import { flash, normalizeDeg } from './dom.js';
import { setAll } from './editing.js';
import { PRESETS, plannerFromCodes, useCustomMap, usePreset } from './maps.js';
import { DEFAULT_SHOW, state } from './state.js';

/** The longest map code (characters) a link carries. */
export const MAP_LINK_LIMIT = 16000;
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
  return v.length === 3 && v.every(Number.isFinite) ? { x: v[0], y: v[1], deg: normalizeDeg(v[2]) } : null;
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

// --- base64url, and the run-length code of older links ----------------------------------
// Older links code cells as (value, run length) pairs of LEB128 varints, then base64url.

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

/** The cells of an older link's run-length code; null if `text` is not a valid code of `length` cells. */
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

/** `base` with the edits of an older link's `text` applied (a new array), or null if `text` does not fit. */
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

// --- bit-packed, deflated cell codes ------------------------------------------------------

/** `codes` (each 0..3), four to a byte, the first in the low bits. */
export function packCodes(codes) {
  const out = new Uint8Array(Math.ceil(codes.length / 4));
  for (let i = 0; i < codes.length; i++) out[i >> 2] |= (codes[i] & 3) << (2 * (i & 3));
  return out;
}

/** The first `length` codes of `packed`. */
export function unpackCodes(packed, length) {
  const out = new Uint8Array(length);
  for (let i = 0; i < length; i++) out[i] = (packed[i >> 2] >> (2 * (i & 3))) & 3;
  return out;
}

async function through(bytes, stream) {
  return new Uint8Array(await new Response(new Blob([bytes]).stream().pipeThrough(stream)).arrayBuffer());
}

/** The link code of `codes` (0..3 each): packed, deflated, base64url. */
export async function compressCodes(codes) {
  return toBase64Url(await through(packCodes(codes), new CompressionStream('deflate')));
}

/** The `length` codes of a link code, or null if it is not one. */
export async function decompressCodes(text, length) {
  try {
    const packed = await through(fromBase64Url(text), new DecompressionStream('deflate'));
    return packed.length === Math.ceil(length / 4) ? unpackCodes(packed, length) : null;
  } catch {
    return null;
  }
}

/** The edit codes of `cells` against `base` (0 unchanged, else 1 + the new code), or null. */
function editCodes(base, cells) {
  const diff = new Uint8Array(cells.length);
  let any = false;
  for (let i = 0; i < cells.length; i++) {
    if (cells[i] !== base[i]) {
      diff[i] = cells[i] + 1;
      any = true;
    }
  }
  return any ? diff : null;
}

/** `base` with the edit codes `diff` applied (a new array), or null if they do not fit. */
function withEdits(base, diff) {
  if (!diff || diff.length !== base.length) return null;
  const out = base.slice();
  for (let i = 0; i < out.length; i++) if (diff[i] > 0) out[i] = diff[i] - 1;
  return out;
}

// --- the page's hash ---------------------------------------------------------------------

/**
 * The hash of the current state: { hash, dropped } — `dropped` is the length of a loaded
 * map's code when it is too long for the link (the link then opens the default maze).
 */
export async function linkState() {
  const m = state.map;
  const extras = {};
  let dropped = 0;
  if (state.preset === 'custom') {
    const code = await compressCodes(m.cells);
    if (code.length <= MAP_LINK_LIMIT) {
      Object.assign(extras, { size: `${m.width}x${m.height}`, res: String(m.resolution), o: `${m.originX},${m.originY}`, z: code });
    } else dropped = code.length;
  } else {
    const diff = editCodes(m.base, m.cells);
    if (diff) extras.ez = await compressCodes(diff);
  }
  return { hash: encodeState(state, extras), dropped };
}

/** The hash of the current state. */
export const hashText = async () => (await linkState()).hash;

let written = '';
/** Whether `hash` is the one the page wrote last (not the user's). */
export const isOwnHash = (hash) => hash === written;

/** Puts the current state in the address bar (without a history entry); resolves to linkState(). */
export async function writeHash() {
  const link = await linkState();
  written = link.hash;
  if (link.hash !== location.hash) history.replaceState(null, '', link.hash);
  return link;
}

let hashTimer = 0;
/** `writeHash` 200 ms after the last call. */
export function scheduleHash() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(writeHash, 200);
}

/** The map of a link's `z` or `cells` (a loaded map), or null if there is none or it is unusable. */
async function linkedMap(h) {
  const [w, hh] = (h.params.get('size') || '').split('x').map(Number);
  const res = Number(h.params.get('res'));
  const [ox, oy] = (h.params.get('o') || '').split(',').map(Number);
  const ok = w > 0 && hh > 0 && w * hh <= 1 << 24;
  const z = h.params.get('z');
  const cells = !ok ? null : z ? await decompressCodes(z, w * hh) : decodeCells(h.params.get('cells'), w * hh);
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
  const linked = h.preset === 'custom' && (h.params.get('z') || h.params.get('cells')) ? await linkedMap(h) : null;
  if (linked) useCustomMap(linked);
  else {
    if (h.preset === 'custom') flash('The link has no usable map: showing the maze.');
    await usePreset(h.preset && PRESETS[h.preset] ? h.preset : 'maze1', false);
    const ez = h.params.get('ez');
    if (ez || h.edits) {
      const n = state.map.base.length;
      const cells = ez ? withEdits(state.map.base, await decompressCodes(ez, n)) : applyEdits(state.map.base, h.edits);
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
