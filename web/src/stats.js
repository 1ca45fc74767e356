// The numbers under the map: the inline error, the stats of the selected plan, the line of
// details, the compare table (one row per method) and the map's accessible description.

import { $, fmt, showError } from './dom.js';
import { methodColor } from './palette.js';
import { primaryResult } from './planning.js';
import { state } from './state.js';

function setStat(id, text, value) {
  const el = $(id);
  el.textContent = text;
  if (value === undefined || value === null || !Number.isFinite(value)) el.removeAttribute('data-value');
  else el.dataset.value = String(value);
}

/** The planning time to show: the core's (`time_ms`), or the call's when it failed. */
const planMs = (r) => (r.plan ? r.plan.time_ms : r.ms);

/** A turn's sweep (degrees, shortest way, as the map draws it). */
const sweepDeg = (t) => (Math.atan2(Math.sin(t.to - t.from), Math.cos(t.to - t.from)) * 180) / Math.PI;

/** The turns in place as "start 135°" lines. */
const turnsText = (turns) => (turns.length ? turns.map((t) => `${t.at} ${Math.round(sweepDeg(t))}°`).join('\n') : 'none');

/**
 * The cell size line: the one the search used and why — set, safe's taut front end (one cell
 * per map pixel), the default c = r, or finer (the core retries c/2, c/4, … when c = r finds no
 * path; safe's lattice front end may also search c/2 with its margin).
 */
function cellText(plan) {
  const c = fmt(plan.search.cell_size, 3);
  if (state.cellSize !== null) return `${c} m (set)`;
  if (plan.safe?.front_end === 'taut') return `${c} m (safe's taut front end: one cell per map pixel)`;
  if (plan.search.cell_size >= plan.robot_radius - 1e-12) return `${c} m (c = r)`;
  return plan.safe ? `${c} m (finer than c = r: safe's margin lattice or no path at c = r)` : `${c} m (finer: no path at c = r = ${fmt(plan.robot_radius, 3)} m)`;
}

/** Whether the search used a finer cell than c = r because c = r found no path. */
const retriedFiner = (plan) => state.cellSize === null && !plan.safe && plan.search.cell_size < plan.robot_radius - 1e-12;

function details(plan) {
  const { search, clearance, safe } = plan;
  return [
    `${plan.method}: ${plan.waypoints.length} waypoints → ${plan.anchors.length} anchors, ${plan.segments.length} segments`,
    `A* ${search.expanded} expanded (cell ${cellText(plan)}, window ${search.window}×${search.window})`,
    `h ${plan.spacing.toFixed(2)} m`,
    clearance.certified ? 'clearance certified' : `${clearance.violations.length} violation(s)`,
    safe && `safety margin ${safe.margin.toFixed(2)} m, ${safe.rounds} refinement(s)${safe.fallback ? ', fallback' : ''}`,
  ]
    .filter(Boolean)
    .join(' · ');
}

function compareRow(x) {
  const tr = document.createElement('tr');
  if (x.primary) tr.className = 'primary';
  const td = (t, cls) => {
    const c = document.createElement('td');
    c.textContent = t;
    if (cls) c.className = cls;
    return c;
  };
  const name = document.createElement('td');
  name.innerHTML = `<span class="swatch" style="background:${methodColor(x.method)}"></span>`;
  name.append(x.method);
  tr.append(name);
  if (x.plan) {
    const c = x.plan.clearance;
    tr.append(td(fmt(x.plan.length, 3)), td(fmt(x.plan.max_abs_curvature, 2)), td(fmt(c.min_distance, 3), c.collision_free ? '' : 'bad'), td(fmt(planMs(x), 2)));
  } else {
    const c = td(x.error?.kind || 'error', 'bad');
    c.colSpan = 3;
    c.title = x.error?.message || '';
    tr.append(c, td(fmt(x.ms, 2)));
  }
  return tr;
}

/** Shows `state.results`. */
export function showResults() {
  const r = primaryResult();
  showError(r?.error ? r.error.message || String(r.error) : '');
  const plan = r?.plan;
  const none = '—';
  setStat('stat-length', plan ? fmt(plan.length, 3, 'm') : none, plan?.length);
  setStat('stat-max-curvature', plan ? fmt(plan.max_abs_curvature, 2, '1/m') : none, plan?.max_abs_curvature);
  const c = plan?.clearance;
  setStat('stat-min-clearance', c ? fmt(c.min_distance, 3, 'm') : none, c?.min_distance);
  $('stat-min-clearance').classList.toggle('bad', !!c && !c.collision_free);
  $('stat-min-clearance').title = !c
    ? ''
    : c.collision_free
      ? `centre-line distance to the nearest obstacle; ≥ r = ${c.robot_radius} m${c.certified ? ' (certified)' : ''}`
      : `${c.violations.length} stretch(es) closer than r = ${c.robot_radius} m`;
  const tt = plan?.profile.travel_time;
  setStat('stat-travel-time', plan ? fmt(tt, 2, 's') : none, tt);
  const turns = plan?.turns ?? [];
  $('stat-travel-time').title = turns.length ? `including ${turns.map((t) => `the ${t.at} turn's ${t.duration.toFixed(2)} s`).join(' and ')}` : '';
  setStat('stat-turns', plan ? turnsText(turns) : none, plan ? turns.length : null);
  $('stat-turns').title = turns.map((t) => `${t.at}: turn in place ${sweepDeg(t).toFixed(1)}° in ${t.duration.toFixed(2)} s`).join('\n');
  const cell = plan?.search.cell_size;
  setStat('stat-cell', plan ? fmt(cell, 3, 'm') : none, cell);
  $('stat-cell').title = plan ? `A* cell size used: ${cellText(plan)}` : '';
  $('stat-cell').classList.toggle('note', !!plan && retriedFiner(plan));
  setStat('stat-time-ms', r ? fmt(planMs(r), 2, 'ms') : none, r && planMs(r));
  setStat('stat-anchors', plan ? String(plan.anchors.length) : none, plan?.anchors.length);
  $('substats').textContent = plan ? details(plan) : '';

  const table = $('compare-table');
  table.hidden = !state.compare;
  if (state.compare) table.tBodies[0].replaceChildren(...state.results.map(compareRow));
  $('map').setAttribute(
    'aria-description',
    plan ? `Path ${plan.length.toFixed(2)} m long, max curvature ${plan.max_abs_curvature.toFixed(2)} per metre.` : r?.error?.message || '',
  );
}
