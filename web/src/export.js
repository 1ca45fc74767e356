// Sharing: Export JSON (the plans exactly as the wasm binding returned them, the CLI's
// `--json` documents, one per method), Export PNG (the map view and the charts) and Copy link.

import { version } from '../pkg/c2path_wasm.js';
import { $, download, flash } from './dom.js';
import { hashText, writeHash } from './hash.js';
import { state } from './state.js';

/** The document Export JSON saves. */
export function exportDocument() {
  const m = state.map;
  return {
    generator: `c2path playground ${version()}`,
    link: location.href.split('#')[0] + hashText(),
    map: { name: m.name, preset: state.preset, width: m.width, height: m.height, resolution: m.resolution, origin: [m.originX, m.originY] },
    plans: state.results.map((r) => r.plan ?? { method: r.method, error: r.error?.message || String(r.error), kind: r.error?.kind }),
  };
}

export function exportJson() {
  download(`c2path-${state.method}.json`, new Blob([JSON.stringify(exportDocument(), null, 1)], { type: 'application/json' }));
}

export function exportPng() {
  const mapC = $('map');
  const charts = [$('chart-k'), ...(!$('v-figure').hidden ? [$('chart-v')] : [])];
  const w = mapC.width;
  const heights = charts.map((c) => Math.round((c.height * w) / c.width));
  const out = document.createElement('canvas');
  out.width = w;
  out.height = mapC.height + heights.reduce((a, b) => a + b, 0);
  const ctx = out.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(mapC, 0, 0);
  let y = mapC.height;
  charts.forEach((c, i) => {
    ctx.drawImage(c, 0, y, w, heights[i]);
    y += heights[i];
  });
  out.toBlob((blob) => download('c2path-view.png', blob), 'image/png');
}

export async function copyLink() {
  writeHash();
  try {
    await navigator.clipboard.writeText(location.href);
    flash('Link copied to the clipboard');
  } catch {
    flash('The link is in the address bar');
  }
}
