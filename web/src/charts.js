// The charts under the map: κ(s) and v(s) of every plan (the selected one drawn thicker), the
// selected plan's clearance violations shaded, and a legend per chart when comparing.

import { drawChart } from './chart.js';
import { $ } from './dom.js';
import { SERIES_COLOR, methodColor } from './palette.js';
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

/** Draws both charts from `state.results`. */
export function drawCharts() {
  const ok = state.results.filter((r) => r.plan);
  const single = ok.length <= 1;
  const series = (r, y) => ({ x: r.columns.s, y, color: single ? SERIES_COLOR : methodColor(r.method), width: r.primary ? 1.75 : 1.25 });
  const primary = ok.find((r) => r.primary);
  const shade = primary ? primary.plan.clearance.violations.map((v) => [v.s_from, v.s_to]) : [];
  drawChart(
    $('chart-k'),
    ok.map((r) => series(r, r.columns.curvature)),
    {
      xLabel: 's (m)',
      yLabel: 'κ (1/m)',
      symmetric: true,
      shade,
      // Keep the selected method readable when another one spikes far higher (raw waypoints).
      yLimit: !single && primary ? Math.max(1, 1.5 * primary.plan.max_abs_curvature) : undefined,
      empty: primaryResult()?.error ? 'no path' : 'no data',
    },
  );
  legend($('k-legend'), single ? [] : ok);
  $('v-figure').hidden = ok.length === 0;
  if (ok.length) {
    drawChart(
      $('chart-v'),
      ok.map((r) => series(r, r.plan.profile.v)),
      { xLabel: 's (m)', yLabel: 'v (m/s)', yMin: 0, shade },
    );
    legend($('v-legend'), single ? [] : ok);
  }
}
