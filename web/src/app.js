// The playground's entry point: loads the wasm module and wires the modules together — the
// state's notifications to planning, the stats, the URL hash and the drawing. All planning
// happens in the wasm module (crates/c2path-wasm).

import init, { defaults, methods, version } from '../pkg/c2path_wasm.js';
import { drawCharts } from './charts.js';
import { refresh, wireControls } from './controls.js';
import { $, showError } from './dom.js';
import { applyHash, isOwnHash, scheduleHash } from './hash.js';
import { commitSoon } from './history.js';
import { exposeForTests } from './hooks.js';
import { refreshReadout, wireMap } from './input.js';
import { replan } from './planning.js';
import { currentScene } from './scene.js';
import { showResults } from './stats.js';
import { frame, init as initState, on } from './state.js';
import { MapView } from './view.js';

const view = new MapView($('map'));

on('map', (map) => {
  view.setMap(map);
  document.documentElement.style.setProperty('--map-aspect', String(view.window.w / view.window.h));
  $('map').setAttribute('aria-label', `Map “${map.name}”, ${map.width} × ${map.height} px at ${map.resolution} m/px, with the planned path.`);
});
on('cells', (indices) => {
  view.paintCells(indices);
  refreshReadout(view);
});
on('plan', () => {
  replan();
  showResults();
  scheduleHash();
  commitSoon();
});
on('draw', () => {
  view.render(currentScene());
  drawCharts();
});

async function main() {
  await init();
  initState(methods(), defaults());
  $('version').textContent = version();
  exposeForTests(view);
  // The header's height, for the map's height on the first screen (style.css).
  const header = document.querySelector('.topbar');
  new ResizeObserver(() => document.documentElement.style.setProperty('--header-h', `${header.offsetHeight}px`)).observe(header);
  wireControls();
  wireMap(view);
  window.addEventListener('hashchange', async () => {
    if (isOwnHash(location.hash)) return;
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
