// The charts under the map: κ(s) and v(s) of every plan (the selected one drawn thicker), the
// selected plan's clearance violations shaded, and a legend per chart when comparing. κ(s)
// shows every plan's exact largest |κ| (the samples can step over a narrow spike) and cuts the
// range at a robust scale when one spike would flatten the rest, saying so.

import { drawChart } from './chart.js';
import { $, fmt } from './dom.js';
import { PEAK_COLOR, SERIES_COLOR, methodColor } from './palette.js';
import { primaryResult } from './planning.js';
import { state } from './state.js';

function legend(el, results) {
  el.replaceChildren(
    ...results.map((r) => {
      const s = document.createElement('span');
      s.innerHTML = `<i style="background:${methodColor(r.method)}"></i>`;
      s.append(r.method);
      return s;
    }),
  );
}

/**
 * The κ range of the plans `ok` (results with `plan`, `columns` and `peak`), as the CLI's
 * pictures choose it (render.rs `draw_kappa`): everything, unless a spike would flatten the
 * rest — a peak over three times the 98th percentile of |κ| over every sample, or one plan's
 * peak over twice every other's; then the rest set the scale. Returns { limit (null: no
 * cut), over: the results whose peak is cut, largest first }.
 */
export function kappaRange(ok) {
  const all = [];
  for (const r of ok) for (const k of r.columns.curvature) if (Number.isFinite(k)) all.push(Math.abs(k));
  all.sort((a, b) => a - b);
  const robust = all[Math.floor((all.length * 98) / 100)] ?? 0;
  const peaks = ok.map((r) => r.peak.value).sort((a, b) => b - a);
  const [top = 0, second = 0] = peaks;
  let k = top > 3 * robust && robust > 0 ? 1.25 * robust : top > 2 * second && second > 0 ? 1.25 * second : Infinity;
  if (Number.isFinite(k)) k = Math.max(k, 0.1);
  const over = ok.filter((r) => r.peak.value > k).sort((a, b) => b.peak.value - a.peak.value);
  return { limit: over.length ? k : null, over };
}

/** `columns` with the exact peak `peak` ({ s, curvature }) inserted in s order. */
function withPeak({ s, curvature }, peak) {
  const n = s.length;
  let i = 0;
  while (i < n && s[i] < peak.s) i++;
  const x = new Float64Array(n + 1);
  const y = new Float64Array(n + 1);
  x.set(s.subarray(0, i));
  y.set(curvature.subarray(0, i));
  x[i] = peak.s;
  y[i] = Number.isFinite(peak.curvature) ? peak.curvature : Math.sign(peak.curvature || 1) * 1e300;
  x.set(s.subarray(i), i + 1);
  y.set(curvature.subarray(i), i + 1);
  return [x, y];
}

/** The text that says what the cut hides (`long`: every plan, else the largest). */
function clipNote(range, single, long) {
  if (!range.limit) return '';
  const k = fmt(range.limit, 1);
  const peak = (r) => `${single ? 'max' : r.method} ${fmt(r.peak.value, 1)} at s = ${fmt(r.peak.s, 2)} m`;
  const list = long ? range.over.map(peak).join(', ') : peak(range.over[0]) + (range.over.length > 1 ? ', …' : '');
  return `clipped at ±${k} 1/m; ${list}`;
}

/**
 * Draws both charts from `state.results`; with `target` = { k, v, size } (canvases off the
 * page and their size), draws there instead (the exported figure).
 */
export function drawCharts(target) {
  const ok = state.results.filter((r) => r.plan);
  const single = ok.length <= 1;
  const series = (r, x, y) => ({ x, y, color: single ? SERIES_COLOR : methodColor(r.method), width: r.primary ? 1.75 : 1.25 });
  const primary = ok.find((r) => r.primary);
  const shade = primary ? primary.plan.clearance.violations.map((v) => [v.s_from, v.s_to]) : [];
  const range = kappaRange(ok);
  const note = clipNote(range, single, false);
  drawChart(
    target?.k ?? $('chart-k'),
    ok.map((r) => series(r, ...withPeak(r.columns, r.peak))),
    {
      xLabel: 's (m)',
      yLabel: 'κ (1/m)',
      symmetric: true,
      shade,
      yLimit: range.limit,
      // On the page the note is under the chart (#k-note); the figure has it on the chart.
      note: target ? note : '',
      marks: ok.map((r) => ({ x: r.peak.s, y: r.peak.curvature, color: single ? PEAK_COLOR : methodColor(r.method) })),
      empty: primaryResult()?.error ? 'no path' : 'no data',
      size: target?.size,
    },
  );
  if (!target) {
    legend($('k-legend'), single ? [] : ok);
    $('k-note').textContent = clipNote(range, single, true);
    $('v-figure').hidden = ok.length === 0;
  }
  if (ok.length) {
    drawChart(
      target?.v ?? $('chart-v'),
      ok.map((r) => series(r, r.columns.s, r.plan.profile.v)),
      { xLabel: 's (m)', yLabel: 'v (m/s)', yMin: 0, shade, size: target?.vSize ?? target?.size },
    );
    if (!target) legend($('v-legend'), single ? [] : ok);
  }
}
