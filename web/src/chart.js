// A small line chart on a canvas: axes with ticks and labels, several series, shaded ranges.

/** "Nice" tick step for a range of `span` with about `count` ticks. */
export function niceStep(span, count) {
  if (!(span > 0)) return 1;
  const raw = span / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
}

const tickText = (v, step) => {
  const d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(Math.min(d, 3));
};

/**
 * Sizes the canvas backing store to its CSS box × devicePixelRatio (or to `size` = { w, h,
 * dpr }, for a canvas off the page); returns the CSS size.
 */
export function fitCanvas(canvas, size) {
  const dpr = size?.dpr ?? (window.devicePixelRatio || 1);
  const w = Math.max(1, Math.round(size?.w ?? canvas.clientWidth));
  const h = Math.max(1, Math.round(size?.h ?? canvas.clientHeight));
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { ctx, w, h };
}

/**
 * Draws `series` = [{ x: Float64Array, y: Float64Array, color, width, label }] with the
 * options { xLabel, yLabel, symmetric (y range ±max), yLimit (cut the range at ±yLimit),
 * note (text in the plot's top right, e.g. what the cut hides), marks ([{ x, y, color }]:
 * points marked with a triangle, at the cut when beyond it), yMin, shade: [[x0, x1]],
 * shadeColor, empty (text when there is nothing to show), size ({ w, h, dpr }: draw off the
 * page at that size) }. Sets `data-y-top` on the canvas: the top of the y range drawn.
 */
export function drawChart(canvas, series, opts = {}) {
  const { ctx, w, h } = fitCanvas(canvas, opts.size);
  const css = getComputedStyle(canvas);
  const ink = css.getPropertyValue('--chart-ink').trim() || '#334155';
  const grid = css.getPropertyValue('--chart-grid').trim() || '#e2e8f0';
  const font = '11px system-ui, sans-serif';
  ctx.clearRect(0, 0, w, h);
  const pad = { l: 46, r: 12, t: 10, b: 32 };
  const pw = w - pad.l - pad.r;
  const ph = h - pad.t - pad.b;
  if (pw < 20 || ph < 20) return;

  let xMax = 0;
  let yAbs = 0;
  let yMax = -Infinity;
  let yMin = Infinity;
  let clipped = false;
  for (const s of series) {
    const n = s.x.length;
    if (n) xMax = Math.max(xMax, s.x[n - 1]);
    for (let i = 0; i < n; i++) {
      const v = s.y[i];
      yAbs = Math.max(yAbs, Math.abs(v));
      yMax = Math.max(yMax, v);
      yMin = Math.min(yMin, v);
    }
  }
  const empty = series.length === 0 || xMax <= 0;
  if (empty) {
    xMax = 1;
    yMin = opts.symmetric ? -1 : 0;
    yMax = 1;
  } else if (opts.symmetric) {
    if (opts.yLimit && yAbs > opts.yLimit) {
      yAbs = opts.yLimit;
      clipped = true;
    } else yAbs = yAbs > 0 ? yAbs * 1.05 : 1;
    yMin = -yAbs;
    yMax = yAbs;
  } else {
    yMin = Math.min(opts.yMin ?? yMin, yMin);
    yMax = yMax > yMin ? yMax * 1.05 : yMin + 1;
  }
  const xs = niceStep(xMax, Math.max(2, Math.floor(pw / 70)));
  const ys = niceStep(yMax - yMin, Math.max(2, Math.floor(ph / 32)));
  xMax = Math.ceil(xMax / xs - 1e-9) * xs;
  if (!opts.symmetric) {
    yMax = Math.ceil(yMax / ys - 1e-9) * ys;
    yMin = Math.floor(yMin / ys + 1e-9) * ys;
  }
  const X = (x) => pad.l + (x / xMax) * pw;
  const Y = (y) => pad.t + (1 - (y - yMin) / (yMax - yMin)) * ph;

  // Shaded ranges (clearance violations).
  if (opts.shade && !empty) {
    ctx.fillStyle = opts.shadeColor || 'rgba(239, 68, 68, 0.15)';
    for (const [a, b] of opts.shade) ctx.fillRect(X(a), pad.t, Math.max(1, X(b) - X(a)), ph);
  }

  // Grid and ticks.
  ctx.font = font;
  ctx.lineWidth = 1;
  ctx.strokeStyle = grid;
  ctx.fillStyle = ink;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (let x = 0; x <= xMax + 1e-9; x += xs) {
    const px = Math.round(X(x)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(px, pad.t);
    ctx.lineTo(px, pad.t + ph);
    ctx.stroke();
    ctx.fillText(tickText(x, xs), px, pad.t + ph + 4);
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  const y0 = Math.ceil(yMin / ys - 1e-9) * ys;
  for (let y = y0; y <= yMax + 1e-9; y += ys) {
    const py = Math.round(Y(y)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(pad.l, py);
    ctx.lineTo(pad.l + pw, py);
    ctx.stroke();
    ctx.fillText(tickText(Math.abs(y) < ys * 1e-6 ? 0 : y, ys), pad.l - 5, py);
  }
  // Axes.
  ctx.strokeStyle = ink;
  ctx.beginPath();
  ctx.moveTo(pad.l + 0.5, pad.t);
  ctx.lineTo(pad.l + 0.5, pad.t + ph + 0.5);
  ctx.lineTo(pad.l + pw, pad.t + ph + 0.5);
  ctx.stroke();
  if (yMin < 0 && yMax > 0) {
    ctx.strokeStyle = ink;
    ctx.globalAlpha = 0.5;
    ctx.beginPath();
    ctx.moveTo(pad.l, Math.round(Y(0)) + 0.5);
    ctx.lineTo(pad.l + pw, Math.round(Y(0)) + 0.5);
    ctx.stroke();
    ctx.globalAlpha = 1;
  }
  // Labels.
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.fillText(opts.xLabel || '', pad.l + pw / 2, h - 1);
  ctx.save();
  ctx.translate(11, pad.t + ph / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textBaseline = 'middle';
  ctx.fillText(opts.yLabel || '', 0, 0);
  ctx.restore();
  canvas.dataset.yTop = String(yMax);

  if (empty) {
    ctx.fillStyle = ink;
    ctx.globalAlpha = 0.6;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(opts.empty || 'no data', pad.l + pw / 2, pad.t + ph / 2);
    ctx.globalAlpha = 1;
    return;
  }

  // Series, clipped to the plot.
  ctx.save();
  ctx.beginPath();
  ctx.rect(pad.l, pad.t, pw, ph);
  ctx.clip();
  ctx.lineJoin = 'round';
  for (const s of series) {
    ctx.strokeStyle = s.color;
    ctx.lineWidth = s.width || 1.5;
    ctx.beginPath();
    // At most ~2 points per pixel column: keep each column's extremes.
    const n = s.x.length;
    const step = Math.max(1, Math.floor(n / (pw * 2)));
    for (let i = 0; i < n; i += step) {
      let lo = s.y[i];
      let hi = s.y[i];
      for (let j = i + 1; j < Math.min(n, i + step); j++) {
        lo = Math.min(lo, s.y[j]);
        hi = Math.max(hi, s.y[j]);
      }
      const px = X(s.x[i]);
      if (i === 0) ctx.moveTo(px, Y(s.y[i]));
      if (step > 1) {
        ctx.lineTo(px, Y(lo));
        ctx.lineTo(px, Y(hi));
      } else ctx.lineTo(px, Y(s.y[i]));
    }
    ctx.lineTo(X(s.x[n - 1]), Y(s.y[n - 1]));
    ctx.stroke();
  }
  ctx.restore();
  if (clipped) {
    // The cut: dashed lines at ±yLimit.
    ctx.strokeStyle = ink;
    ctx.globalAlpha = 0.6;
    ctx.setLineDash([4, 3]);
    for (const y of [yMin, yMax]) {
      ctx.beginPath();
      ctx.moveTo(pad.l, Math.round(Y(y)) + 0.5);
      ctx.lineTo(pad.l + pw, Math.round(Y(y)) + 0.5);
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }
  for (const m of opts.marks || []) {
    // A triangle at the point, pointing out of the plot when the point is beyond the cut.
    const out = m.y > yMax ? -1 : m.y < yMin ? 1 : 0;
    const px = X(m.x);
    const py = Y(Math.min(yMax, Math.max(yMin, m.y)));
    const dir = out || (m.y >= 0 ? -1 : 1);
    ctx.fillStyle = m.color;
    ctx.beginPath();
    ctx.moveTo(px, py + dir * 1);
    ctx.lineTo(px - 5, py - dir * 8);
    ctx.lineTo(px + 5, py - dir * 8);
    ctx.closePath();
    ctx.fill();
  }
  if (opts.note) {
    ctx.font = font;
    const tw = ctx.measureText(opts.note).width;
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(pad.l + pw - tw - 8, pad.t + 2, tw + 6, 15);
    ctx.fillStyle = ink;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'top';
    ctx.fillText(opts.note, pad.l + pw - 5, pad.t + 4);
  }
}
