// The form controls beside the map: map presets and files, the planner settings, the poses'
// number inputs, display toggles and edit tools; each writes the state and asks for a re-plan,
// and `syncControls` shows the state in them.

import { $, flash, normalizeDeg, numberText, readField, showError } from './dom.js';
import { clearWalls, resetMap } from './editing.js';
import { copyLink, exportJson, exportPng } from './export.js';
import { scheduleHash } from './hash.js';
import { commitSoon, resetHistory, step, wireHistory } from './history.js';
import { setTouchAction } from './input.js';
import { updateLegend } from './legend.js';
import { PRESETS, mapFromFiles, useCustomMap, usePreset } from './maps.js';
import { DEFAULT_SHOW, changed, state } from './state.js';

const POSE_INPUTS = {
  'start-x': ['start', 'x', 'Start x', 'm'],
  'start-y': ['start', 'y', 'Start y', 'm'],
  'start-deg': ['start', 'deg', 'Start θ', '°'],
  'goal-x': ['goal', 'x', 'Goal x', 'm'],
  'goal-y': ['goal', 'y', 'Goal y', 'm'],
  'goal-deg': ['goal', 'deg', 'Goal θ', '°'],
};

/** The planner's number fields: the state key and what the page accepts. */
const OPTION_INPUTS = {
  radius: ['radius', { label: 'Robot radius r', unit: 'm', min: 0.01, max: 5, optional: true }],
  spacing: ['spacing', { label: 'Spacing h', unit: 'm', min: 0.01, max: 50, optional: true }],
  cell: ['cellSize', { label: 'Cell size c', unit: 'm', min: 0.01, max: 5, optional: true }],
};
const RESOLUTION = { label: 'Map resolution', unit: 'm/px', min: 0.001, max: 10 };

/** Marks input `id` rejected with `message` (or accepted when it is empty). */
function setInvalid(id, message) {
  if (message) state.invalid[id] = message;
  else delete state.invalid[id];
  $(id).setAttribute('aria-invalid', message ? 'true' : 'false');
  $(id).title = message || '';
}

/** Shows the poses in their inputs (except the one being typed in). */
export function syncPoseInputs() {
  for (const [id, [which, k]] of Object.entries(POSE_INPUTS)) {
    if (document.activeElement === $(id)) continue; // being typed in
    $(id).value = numberText(state[which][k]);
    setInvalid(id, '');
  }
}

/** Shows the whole state in the controls. */
export function syncControls() {
  $('preset').value = state.preset;
  $('method').value = state.method;
  $('compare').checked = state.compare;
  $('radius').placeholder = numberText(state.defaults.robot_radius);
  for (const [id, [key]] of Object.entries(OPTION_INPUTS)) {
    $(id).value = numberText(state[key]);
    setInvalid(id, '');
  }
  for (const k of Object.keys(DEFAULT_SHOW)) $(`show-${k}`).checked = !!state.show[k];
  syncPoseInputs();
  $('brush').value = String(state.brush);
  $('brush-out').textContent = `${state.brush} px`;
  showTool();
}

/** The tool in its buttons, and what a finger does with it. */
function showTool() {
  for (const el of document.querySelectorAll('input[name=tool]')) el.checked = el.value === state.tool;
  $('tool-hint').textContent = state.tool === 'none' ? '— drag S / G; a swipe scrolls' : '';
  setTouchAction();
}

/** After the map or many settings changed: controls, legend, re-plan; a new history. */
export function refresh() {
  state.invalid = {};
  syncControls();
  updateLegend();
  changed();
  resetHistory();
}

/** Loads the user's map files (input or drop); an unusable file is an inline error. */
export async function openFiles(files) {
  const names = [...files].map((f) => f.name).join(' + ');
  const resolution = readField($('resolution'), RESOLUTION);
  if (resolution.error) {
    showError(`${names} not loaded — ${resolution.error}`);
    return;
  }
  try {
    useCustomMap(await mapFromFiles(files, resolution.value));
    refresh();
    flash(`Loaded ${names}: ${state.map.width} × ${state.map.height} px`);
  } catch (e) {
    showError(`${names}: ${e.message}`);
  }
}

const onInput = (id, f) => $(id).addEventListener('input', (e) => f(e.target));

export function wireControls() {
  const preset = $('preset');
  for (const [id, p] of Object.entries(PRESETS)) preset.append(new Option(p.label, id));
  preset.append(new Option('Loaded map', 'custom'));
  preset.lastChild.disabled = true;
  preset.addEventListener('change', async () => {
    await usePreset(preset.value);
    refresh();
  });
  const method = $('method');
  for (const m of state.methods) method.append(new Option(m, m));
  method.addEventListener('change', () =>
    step(() => {
      state.method = method.value;
      changed();
    }),
  );
  $('compare').addEventListener('change', (e) =>
    step(() => {
      state.compare = e.target.checked;
      updateLegend();
      changed();
    }),
  );
  // A rejected text is marked, named in the error and never planned with; the state keeps the
  // last accepted value (empty: the core's default).
  for (const [id, [key, spec]] of Object.entries(OPTION_INPUTS)) {
    onInput(id, (el) => {
      const r = readField(el, spec);
      setInvalid(id, r.error);
      if (!r.error) state[key] = r.value ?? (key === 'radius' ? state.defaults.robot_radius : null);
      if (key === 'radius') updateLegend();
      changed();
      commitSoon();
    });
  }
  for (const [id, [which, k, label, unit]] of Object.entries(POSE_INPUTS)) {
    onInput(id, (el) => {
      const r = readField(el, { label, unit });
      setInvalid(id, r.error);
      if (!r.error) state[which][k] = k === 'deg' ? normalizeDeg(r.value) : r.value;
      changed();
      commitSoon();
    });
    // Once typed, an accepted value shows as the state holds it (a heading in (−180°, 180°]).
    $(id).addEventListener('change', () => {
      if (!state.invalid[id]) $(id).value = numberText(state[which][k]);
    });
  }
  for (const id of Object.keys(OPTION_INPUTS)) {
    $(id).addEventListener('change', () => {
      if (!state.invalid[id]) $(id).value = numberText(state[OPTION_INPUTS[id][0]]);
    });
  }
  $('resolution').addEventListener('input', (e) => {
    const r = readField(e.target, RESOLUTION);
    e.target.setAttribute('aria-invalid', r.error ? 'true' : 'false');
    e.target.title = r.error || '';
  });
  $('swap').addEventListener('click', () =>
    step(() => {
      [state.start, state.goal] = [state.goal, state.start];
      syncPoseInputs();
      changed();
    }),
  );
  for (const k of Object.keys(DEFAULT_SHOW)) {
    $(`show-${k}`).addEventListener('change', (e) =>
      step(() => {
        state.show[k] = e.target.checked;
        changed(false);
        scheduleHash();
      }),
    );
  }
  for (const el of document.querySelectorAll('input[name=tool]')) {
    el.addEventListener('change', () => {
      state.tool = el.value;
      showTool();
    });
  }
  $('sheet-toggle').addEventListener('click', (e) => {
    const open = $('controls').classList.toggle('collapsed') === false;
    e.currentTarget.setAttribute('aria-expanded', String(open));
    changed(false);
  });
  onInput('brush', (el) => {
    state.brush = Number(el.value);
    $('brush-out').textContent = `${state.brush} px`;
  });
  $('clear').addEventListener('click', () => step(clearWalls));
  $('reset').addEventListener('click', () => step(resetMap));
  wireHistory(() => {
    syncControls();
    updateLegend();
  });
  $('file').addEventListener('change', (e) => {
    if (e.target.files.length) openFiles(e.target.files);
    e.target.value = '';
  });
  $('file-button').addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      $('file').click();
    }
  });
  $('export-json').addEventListener('click', exportJson);
  $('export-png').addEventListener('click', exportPng);
  $('copy-link').addEventListener('click', copyLink);
}
