// Small DOM helpers shared by the page's modules: elements by id, number formatting and
// inputs, the toast / screen-reader announcement, file downloads.

export const $ = (id) => document.getElementById(id);

/** `v` with `digits` decimals, fewer for large values (at most ~6 significant digits). */
export function fmt(v, digits, unit) {
  if (!Number.isFinite(v)) return '—';
  const a = Math.abs(v);
  const text = a >= 1e6 ? v.toExponential(2) : v.toFixed(a >= 1e4 ? 0 : a >= 1e3 ? Math.min(digits, 1) : digits);
  return `${text}${unit ? ' ' + unit : ''}`;
}

/** A number input's text for `v` (empty for null / NaN). */
export const numberText = (v) => (v === null || v === undefined || !Number.isFinite(v) ? '' : String(+v.toFixed(4)));

/** The number in input `el`: NaN if not a number; empty is null if `optional`, else NaN. */
export function readNumber(el, optional) {
  const text = el.value.trim();
  if (text === '') return optional ? null : NaN;
  const v = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(text) ? Number(text) : NaN;
  return Number.isFinite(v) ? v : NaN;
}

/**
 * Reads input `el` as the field `spec` = { label, unit, min, max, optional }: { value } (null
 * for an empty optional field) or { error } — a message that names the field.
 */
export function readField(el, spec) {
  const v = readNumber(el, spec.optional);
  const unit = spec.unit ? ` ${spec.unit}` : '';
  const text = el.value.trim();
  if (v === null) return { value: null };
  if (Number.isNaN(v)) return { error: text === '' ? `${spec.label}: enter a number` : `${spec.label}: “${text}” is not a number` };
  if (spec.min !== undefined && v < spec.min) return { error: `${spec.label}: ${text} is below its minimum ${spec.min}${unit}` };
  if (spec.max !== undefined && v > spec.max) return { error: `${spec.label}: ${text} is above its maximum ${spec.max}${unit}` };
  return { value: v };
}

/** `deg` as the same heading in (−180°, 180°]. */
export function normalizeDeg(deg) {
  if (!Number.isFinite(deg)) return deg;
  let r = ((deg % 360) + 360) % 360;
  if (r > 180) r -= 360;
  return +r.toFixed(9) || 0;
}

/** Shows `text` in a toast and tells screen readers. */
export function flash(text) {
  $('announce').textContent = text;
  const toast = document.createElement('div');
  toast.className = 'toast';
  toast.textContent = text;
  document.body.append(toast);
  setTimeout(() => toast.remove(), 2600);
}

/** Shows `text` in the inline error box (hides it when empty). */
export function showError(text) {
  const err = $('error');
  err.textContent = text || '';
  err.hidden = !text;
}

/** Saves `blob` as the file `name`. */
export function download(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
