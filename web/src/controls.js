// The form controls beside the map: map presets and files, the planner settings, the poses'
// number inputs, display toggles and edit tools; each writes the state and asks for a re-plan,
// and `syncControls` shows the state in them.

import { $, flash, numberText, readNumber, showError } from './dom.js';
import { clearWalls, resetMap } from './editing.js';
import { copyLink, exportJson, exportPng } from './export.js';
import { scheduleHash } from './hash.js';
import { updateLegend } from './legend.js';
import { PRESETS, mapFromFiles, useCustomMap, usePreset } from './maps.js';
import { DEFAULT_SHOW, changed, state } from './state.js';

const POSE_INPUTS = {
  'start-x': ['start', 'x'],
  'start-y': ['start', 'y'],
  'start-deg': ['start', 'deg'],
  'goal-x': ['goal', 'x'],
  'goal-y': ['goal', 'y'],
  'goal-deg': ['goal', 'deg'],
};

/** Shows the poses in their inputs (except the one being typed in). */
export function syncPoseInputs() {
  for (const [id, [which, k]] of Object.entries(POSE_INPUTS)) {
    if (document.activeElement !== $(id)) $(id).value = numberText(state[which][k]);
  }
}

/** Shows the whole state in the controls. */
export function syncControls() {
  $('preset').value = state.preset;
  $('method').value = state.method;
  $('compare').checked = state.compare;
  $('radius').placeholder = numberText(state.defaults.robot_radius);
  for (const [id, key] of [['radius', 'radius'], ['spacing', 'spacing'], ['cell', 'cellSize']]) {
    if (document.activeElement !== $(id)) $(id).value = numberText(state[key]);
  }
  for (const k of Object.keys(DEFAULT_SHOW)) $(`show-${k}`).checked = !!state.show[k];
  syncPoseInputs();
  $('brush').value = String(state.brush);
  $('brush-out').textContent = `${state.brush} px`;
  for (const el of document.querySelectorAll('input[name=tool]')) el.checked = el.value === state.tool;
}

/** After the map or many settings changed: controls, legend, re-plan. */
export function refresh() {
  syncControls();
  updateLegend();
  changed();
}

/** Loads the user's map files (input or drop); an unusable file is an inline error. */
export async function openFiles(files) {
  const names = [...files].map((f) => f.name).join(' + ');
  try {
    useCustomMap(await mapFromFiles(files, readNumber($('resolution'), false)));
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
  method.addEventListener('change', () => {
    state.method = method.value;
    changed();
  });
  $('compare').addEventListener('change', (e) => {
    state.compare = e.target.checked;
    updateLegend();
    changed();
  });
  onInput('radius', (el) => {
    state.radius = readNumber(el, false);
    updateLegend();
    changed();
  });
  for (const [id, key] of [['spacing', 'spacing'], ['cell', 'cellSize']]) {
    onInput(id, (el) => {
      state[key] = readNumber(el, true);
      changed();
    });
  }
  for (const [id, [which, k]] of Object.entries(POSE_INPUTS)) {
    onInput(id, (el) => {
      const v = readNumber(el, false);
      if (Number.isFinite(v)) {
        state[which][k] = v;
        changed();
      }
    });
    $(id).addEventListener('change', syncPoseInputs);
  }
  $('swap').addEventListener('click', () => {
    [state.start, state.goal] = [state.goal, state.start];
    syncPoseInputs();
    changed();
  });
  for (const k of Object.keys(DEFAULT_SHOW)) {
    $(`show-${k}`).addEventListener('change', (e) => {
      state.show[k] = e.target.checked;
      changed(false);
      scheduleHash();
    });
  }
  for (const el of document.querySelectorAll('input[name=tool]')) {
    el.addEventListener('change', () => (state.tool = el.value));
  }
  onInput('brush', (el) => {
    state.brush = Number(el.value);
    $('brush-out').textContent = `${state.brush} px`;
  });
  $('clear').addEventListener('click', clearWalls);
  $('reset').addEventListener('click', resetMap);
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
