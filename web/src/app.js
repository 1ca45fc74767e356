// The playground's entry point: loads the wasm module and wires the modules together — the
// state's notifications to planning, the stats, the URL hash and the drawing. All planning
// happens in the wasm module (crates/c2path-wasm).

import init, { defaults, methods, version } from '../pkg/c2path_wasm.js';
import { drawCharts } from './charts.js';
import { refresh, wireControls } from './controls.js';
import { $, showError } from './dom.js';
import { applyHash, hashText, scheduleHash } from './hash.js';
import { exposeForTests } from './hooks.js';
import { wireMap } from './input.js';
import { kScale, updateLegend } from './legend.js';
import { primaryResult, replan } from './planning.js';
import { showResults } from './stats.js';
import { drawRadius, frame, init as initState, on, state } from './state.js';
import { MapView } from './view.js';

const view = new MapView($('map'));

on('map', (map) => {
  view.setMap(map);
  document.documentElement.style.setProperty('--map-aspect', String(view.window.w / view.window.h));
  $('map').setAttribute('aria-label', `Map “${map.name}”, ${map.width} × ${map.height} px at ${map.resolution} m/px, with the planned path.`);
});
on('cells', (indices) => view.paintCells(indices));
on('plan', () => {
  replan();
  showResults();
  scheduleHash();
});
on('draw', () => {
  const r = primaryResult();
  view.render({
    results: state.results,
    poses: { start: state.start, goal: state.goal },
    radius: drawRadius(),
    show: state.show,
    kScale: kScale(),
    preview: state.preview,
    focus: document.activeElement === $('map') ? state.focus : null,
    blocked: r?.error?.end ?? null,
    insets: { top: $('overlay-top').offsetHeight + 14, bottom: 26 },
  });
  drawCharts();
});

async function main() {
  await init();
  initState(methods(), defaults());
  $('version').textContent = version();
  exposeForTests(view);
  wireControls();
  wireMap(view);
  window.addEventListener('hashchange', async () => {
    if (location.hash === hashText()) return;
    await applyHash(location.hash);
    refresh();
  });
  await applyHash(location.hash);
  refresh();
  $('loading').hidden = true;
  frame();
  document.body.dataset.ready = '1';
}

main().catch((e) => {
  showError(`The playground could not start: ${e.message || e}`);
  $('loading').textContent = 'Could not load the WebAssembly module — run web/build.sh first.';
  throw e;
});
