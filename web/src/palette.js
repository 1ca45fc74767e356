// The page's colours, in one place: each method's colour is the CLI's (method_colour in
// crates/c2path-cli/src/render.rs, Okabe–Ito hues; a test there fails if the two drift).

/** Each method's colour, in comparisons and legends. */
export const METHOD_COLORS = {
  raw: '#e69f00',
  regression: '#0072b2',
  reproduce: '#009e73',
  safe: '#cc79a7',
};
/** The colour of a method the palette does not know. */
export const OTHER_METHOD_COLOR = '#56b4e9';
export const methodColor = (m) => METHOD_COLORS[m] || OTHER_METHOD_COLOR;

/** The single plan's series on the charts. */
export const SERIES_COLOR = '#4f46e5';
export const START_COLOR = '#16a34a';
export const GOAL_COLOR = '#2563eb';
export const VIOLATION_COLOR = '#ef4444';
/** Turns in place at the ends: the pictures' TURN (render.rs; its test checks this line). */
export const TURN_COLOR = '#e67800';
/** The point of the selected plan's largest |κ| on the map and the chart. */
export const PEAK_COLOR = '#7c3aed';

/** Map cells by code: free, occupied, unknown. */
export const CELL_RGB = [
  [255, 255, 255],
  [38, 44, 56],
  [203, 210, 220],
];

// The |κ| scale: calm blue for straight stretches to hot orange for tight turns (kept clear of
// the red of clearance violations).
const SCALE = ['#1d4ed8', '#2563eb', '#0891b2', '#0d9488', '#16a34a', '#65a30d', '#ca8a04', '#ea580c', '#c2410c'];
const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));
const SCALE_RGB = SCALE.map(hex);

/** The colour of t ∈ [0, 1] on the |κ| scale. */
export function colormap(t) {
  const x = Math.min(1, Math.max(0, t)) * (SCALE_RGB.length - 1);
  const i = Math.min(SCALE_RGB.length - 2, Math.floor(x));
  const f = x - i;
  const a = SCALE_RGB[i];
  const b = SCALE_RGB[i + 1];
  const c = [0, 1, 2].map((k) => Math.round(a[k] + (b[k] - a[k]) * f));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}

/** A CSS linear-gradient of the |κ| scale (for the legend). */
export const colormapGradient = () => `linear-gradient(to right, ${SCALE.join(', ')})`;
