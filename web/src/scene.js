// What the map view draws, from the state: one place for the page's map and the exported
// figure.

import { $ } from './dom.js';
import { kScale } from './legend.js';
import { primaryResult } from './planning.js';
import { drawRadius, state } from './state.js';

/** The scene for MapView.render (see there), with `extra` fields replacing the page's. */
export function currentScene(extra = {}) {
  return {
    results: state.results,
    poses: { start: state.start, goal: state.goal },
    radius: drawRadius(),
    show: state.show,
    compare: state.compare,
    kScale: kScale(),
    preview: state.preview,
    focus: document.activeElement === $('map') ? state.focus : null,
    blocked: primaryResult()?.error?.end ?? null,
    insets: { top: $('overlay-top').offsetHeight + 14, bottom: 40 },
    ...extra,
  };
}
