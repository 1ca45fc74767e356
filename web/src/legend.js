// The map's overlay key: the |κ| colour scale of the selected path (0 to 2/r) and the
// markers, violations and (when comparing) the methods' colours.

import { $ } from './dom.js';
import { GOAL_COLOR, PEAK_COLOR, START_COLOR, TURN_COLOR, colormapGradient, methodColor } from './palette.js';
import { drawRadius, state } from './state.js';

/** |κ| at the hot end of the path's colour scale (1/m). */
export const kScale = () => 2 / drawRadius();

/** Redraws the key for the current radius and compare setting. */
export function updateLegend() {
  const r = drawRadius();
  $('legend-bar').style.background = colormapGradient();
  $('legend-ticks').replaceChildren(
    ...[0, 1 / r, 2 / r].map((v, i) => {
      const s = document.createElement('span');
      s.textContent = `${i === 2 ? '≥ ' : ''}${+v.toFixed(1)}`;
      return s;
    }),
  );
  $('legend').title = `Colour of the selected method's path: |κ| from 0 to 2/r (a turning radius of half the robot radius) and above.`;
  // Comparing, every path has its method's colour: no |κ| scale.
  $('legend').hidden = state.compare;
  $('map-key').innerHTML =
    `<span><i class="dot" style="background:${START_COLOR}"></i>start</span>` +
    `<span><i class="dot" style="background:${GOAL_COLOR}"></i>goal</span>` +
    `<span><i class="bar red"></i>r violated</span>` +
    `<span><i class="ring" style="border-color:${PEAK_COLOR}"></i>max |κ|</span>` +
    `<span><i class="bar" style="background:${TURN_COLOR}"></i>turn in place</span>` +
    (state.compare ? state.methods.map((m) => `<span><i class="bar" style="background:${methodColor(m)}"></i>${m}</span>`).join('') : '');
}
