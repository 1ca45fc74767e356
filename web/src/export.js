// Sharing: Export JSON (the plans exactly as the wasm binding returned them, the CLI's
// `--json` documents, one per method), Export PNG (a figure that explains itself: title,
// map, legend, stats and both charts, like the CLI's `--png`) and Copy link.

import { version } from '../pkg/c2path_wasm.js';
import { drawCharts } from './charts.js';
import { $, download, flash, fmt } from './dom.js';
import { MAP_LINK_LIMIT, linkState, writeHash } from './hash.js';
import { kScale } from './legend.js';
import { GOAL_COLOR, PEAK_COLOR, START_COLOR, TURN_COLOR, VIOLATION_COLOR, colormap, methodColor } from './palette.js';
import { primaryResult } from './planning.js';
import { currentScene } from './scene.js';
import { drawRadius, state } from './state.js';
import { MapView } from './view.js';

/** The document Export JSON saves. */
export async function exportDocument() {
  const m = state.map;
  return {
    generator: `c2path playground ${version()}`,
    link: location.href.split('#')[0] + (await linkState()).hash,
    map: { name: m.name, preset: state.preset, width: m.width, height: m.height, resolution: m.resolution, origin: [m.originX, m.originY] },
    plans: state.results.map((r) => r.plan ?? { method: r.method, error: r.error?.message || String(r.error), kind: r.error?.kind }),
  };
}

export async function exportJson() {
  const doc = await exportDocument();
  download(`c2path-${state.method}.json`, new Blob([JSON.stringify(doc, null, 1)], { type: 'application/json' }));
}

const FONT = 'system-ui, -apple-system, "Segoe UI", Roboto, sans-serif';
const INK = '#0f172a';
const MUTED = '#475569';
const pose = (p) => `(${fmt(p.x, 2)}, ${fmt(p.y, 2)}, ${fmt(p.deg, 1)}°)`;
const sweep = (t) => (Math.atan2(Math.sin(t.to - t.from), Math.cos(t.to - t.from)) * 180) / Math.PI;

/** The stats lines of result `r` for the figure. */
function statLines(r) {
  if (!r.plan) return [[r.method, r.error?.message || 'no plan']];
  const p = r.plan;
  const c = p.clearance;
  const turns = p.turns.length ? p.turns.map((t) => `${t.at} ${Math.round(sweep(t))}° (${fmt(t.duration, 2)} s)`).join(', ') : 'none';
  return [
    ['Length', fmt(p.length, 3, 'm')],
    ['Max |κ|', `${fmt(p.max_abs_curvature, 2, '1/m')} at s = ${fmt(r.peak.s, 2)} m`],
    ['Min clearance', `${fmt(c.min_distance, 3, 'm')} (r = ${c.robot_radius} m)${c.collision_free ? (c.certified ? ', certified' : '') : `, ${c.violations.length} violation(s)`}`],
    ['Travel time', fmt(p.profile.travel_time, 2, 's')],
    ['Turns in place', turns],
    ['A* cell', `${fmt(p.search.cell_size, 3, 'm')}, spacing h ${fmt(p.spacing, 2, 'm')}`],
    ['Anchors', `${p.anchors.length} (${p.segments.length} segments)`],
    ['Compute', fmt(p.time_ms, 2, 'ms')],
  ];
}

/** Draws the legend (colour key) at (x, y) in width `w`; returns its height. */
function drawLegend(ctx, x, y, w) {
  let yy = y;
  ctx.fillStyle = INK;
  ctx.font = `bold 15px ${FONT}`;
  ctx.textBaseline = 'top';
  ctx.fillText('Legend', x, yy);
  yy += 24;
  ctx.font = `13px ${FONT}`;
  if (!state.compare) {
    ctx.fillStyle = MUTED;
    ctx.fillText(`path colour: |κ| (1/m), 0 to 2/r and above`, x, yy);
    yy += 18;
    const bw = Math.min(w, 300);
    for (let i = 0; i < bw; i++) {
      ctx.fillStyle = colormap(i / (bw - 1));
      ctx.fillRect(x + i, yy, 1, 12);
    }
    yy += 15;
    ctx.fillStyle = MUTED;
    const k = kScale();
    [[0, '0'], [0.5, fmt(k / 2, 1)], [1, `≥ ${fmt(k, 1)}`]].forEach(([f, t]) => {
      ctx.textAlign = f === 0 ? 'left' : f === 1 ? 'right' : 'center';
      ctx.fillText(t, x + f * bw, yy);
    });
    ctx.textAlign = 'left';
    yy += 22;
  }
  const items = [
    ['dot', START_COLOR, 'start (robot disk, heading)'],
    ['dot', GOAL_COLOR, 'goal'],
    ['bar', VIOLATION_COLOR, 'closer than r to a wall'],
    ['ring', PEAK_COLOR, 'max |κ|'],
    ['bar', TURN_COLOR, 'turn in place (angle)'],
    ...(state.compare ? state.methods.map((m) => ['bar', methodColor(m), m]) : []),
  ];
  for (const [kind, color, label] of items) {
    ctx.fillStyle = color;
    ctx.strokeStyle = color;
    if (kind === 'dot') {
      ctx.beginPath();
      ctx.arc(x + 7, yy + 8, 6, 0, 2 * Math.PI);
      ctx.fill();
    } else if (kind === 'ring') {
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(x + 7, yy + 8, 6, 0, 2 * Math.PI);
      ctx.stroke();
    } else ctx.fillRect(x, yy + 6, 16, 4);
    ctx.fillStyle = INK;
    ctx.fillText(label, x + 24, yy + 1);
    yy += 20;
  }
  return yy - y;
}

/** Draws the stats at (x, y) in width `w`; returns their height. */
function drawStats(ctx, x, y, w) {
  let yy = y;
  ctx.textBaseline = 'top';
  const list = state.compare ? state.results : [primaryResult()].filter(Boolean);
  for (const r of list) {
    ctx.fillStyle = state.compare ? methodColor(r.method) : INK;
    ctx.font = `bold 15px ${FONT}`;
    ctx.fillText(state.compare ? r.method : `Stats (${r.method})`, x, yy);
    yy += 22;
    const lines = state.compare ? statLines(r).slice(0, 4) : statLines(r);
    for (const [k, v] of lines) {
      ctx.font = `13px ${FONT}`;
      ctx.fillStyle = MUTED;
      ctx.fillText(k, x, yy);
      ctx.fillStyle = INK;
      ctx.font = `600 13px ${FONT}`;
      let text = v;
      while (ctx.measureText(text).width > w - 112 && text.length > 4) text = text.slice(0, -2) + '…';
      ctx.fillText(text, x + 110, yy);
      yy += 18;
    }
    yy += 8;
  }
  return yy - y;
}

/** Draws a chart title at (x, y). */
function chartTitle(ctx, text, x, y) {
  ctx.textBaseline = 'top';
  ctx.fillStyle = INK;
  ctx.font = `bold 15px ${FONT}`;
  ctx.fillText(text, x, y);
}

/**
 * The figure Export PNG saves: a canvas with the title, the map (its known area, at its own
 * aspect), the legend, the stats and both charts; `parts` names where each is ({ x, y, w, h }).
 */
export function figure() {
  const W = 1400;
  const M = 24;
  const m = state.map;
  const primary = primaryResult();
  // The map part: its window at its own aspect, at most 880 × 880 px.
  const win = new MapView(document.createElement('canvas'));
  win.setMap(m);
  const aspect = win.window.w / win.window.h;
  const mapW = Math.round(Math.min(880, 860 * aspect));
  const mapH = Math.round((mapW - 16) / aspect) + 34; // the view's side margins; the scale bar below
  const title = { x: M, y: 16, w: W - 2 * M, h: 52 };
  const map = { x: M, y: title.y + title.h + 8, w: mapW, h: mapH };
  const side = { x: M + mapW + 28, y: map.y, w: W - M - (M + mapW + 28) };
  // A dry run measures the legend and the stats, so that the charts go below both.
  const scratch = document.createElement('canvas').getContext('2d');
  const sideH = drawLegend(scratch, 0, 0, side.w) + 16 + drawStats(scratch, 0, 0, side.w);
  const kTitleY = Math.max(map.y + mapH, side.y + sideH) + 20;
  const chartW = W - 2 * M;
  const k = { x: M, y: kTitleY + 22, w: chartW, h: 260 };
  const v = { x: M, y: k.y + k.h + 16 + 22, w: chartW, h: 190 };
  const out = document.createElement('canvas');
  out.width = W;
  out.height = v.y + v.h + M;
  const ctx = out.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);

  // Title.
  ctx.fillStyle = INK;
  ctx.textBaseline = 'top';
  ctx.font = `bold 22px ${FONT}`;
  const what = state.compare ? 'all methods' : `method ${state.method}`;
  ctx.fillText(`c2path — ${m.name}: ${what}, robot radius ${fmt(drawRadius(), 3)} m`, title.x, title.y);
  ctx.font = `14px ${FONT}`;
  ctx.fillStyle = MUTED;
  ctx.fillText(
    `start ${pose(state.start)} → goal ${pose(state.goal)} · ${m.width} × ${m.height} px at ${m.resolution} m/px · c2path ${version()} playground`,
    title.x,
    title.y + 30,
  );

  // Map, rendered for the figure (no overlays above it: no empty band).
  win.render(currentScene({ focus: null, preview: null, insets: { top: 2, bottom: 32 }, size: { w: map.w, h: map.h, dpr: 1 } }));
  ctx.drawImage(win.canvas, map.x, map.y);

  // Legend and stats beside it.
  const legend = { x: side.x, y: side.y, w: side.w, h: drawLegend(ctx, side.x, side.y, side.w) };
  const stats = { x: side.x, y: legend.y + legend.h + 16, w: side.w, h: 0 };
  stats.h = drawStats(ctx, stats.x, stats.y, stats.w);

  // Charts at their own size (not stretched).
  const kc = document.createElement('canvas');
  const vc = document.createElement('canvas');
  drawCharts({ k: kc, v: vc, size: { w: k.w, h: k.h, dpr: 1 }, vSize: { w: v.w, h: v.h, dpr: 1 } });
  chartTitle(ctx, 'Curvature κ(s) along the path', M, kTitleY);
  ctx.drawImage(kc, k.x, k.y);
  const hasV = state.results.some((r) => r.plan);
  const travel = state.results.filter((r) => r.plan).map((r) => `${state.compare ? r.method + ' ' : ''}${fmt(r.plan.profile.travel_time, 2)} s`);
  chartTitle(ctx, `Speed v(s), time-optimal${hasV ? `; travel time ${travel.join(', ')}` : ''}`, M, v.y - 22);
  if (hasV) ctx.drawImage(vc, v.x, v.y);
  if (!primary?.plan && !state.compare) {
    ctx.fillStyle = VIOLATION_COLOR;
    ctx.font = `bold 15px ${FONT}`;
    ctx.fillText(primary?.error?.message || 'no plan', side.x, stats.y + stats.h);
  }
  const parts = { title, map, legend, stats, kChart: k, vChart: v };
  return { canvas: out, parts, mapWindow: { ...win.windowRect, aspect } };
}

export function exportPng() {
  const { canvas, parts, mapWindow } = figure();
  window.playground.lastFigure = { width: canvas.width, height: canvas.height, parts, mapWindow };
  canvas.toBlob((blob) => download(`c2path-${state.compare ? 'compare' : state.method}.png`, blob), 'image/png');
}

export async function copyLink() {
  const { dropped } = await writeHash();
  const tooBig = dropped > 0;
  try {
    await navigator.clipboard.writeText(location.href);
    flash(
      tooBig
        ? `The loaded map does not fit in a link (${dropped} characters compressed, the limit is ${MAP_LINK_LIMIT}): the link copied keeps the settings but opens the maze`
        : `Link copied to the clipboard${state.preset === 'custom' ? ' (with the loaded map)' : ''}`,
    );
  } catch {
    flash(tooBig ? `The loaded map does not fit in a link (${dropped} characters compressed, the limit is ${MAP_LINK_LIMIT}); the address bar has the settings only` : 'The link is in the address bar (the clipboard was refused)');
  }
}
