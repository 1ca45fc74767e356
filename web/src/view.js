// The map canvas: the occupancy grid, the planned paths coloured by |κ|, clearance
// violations, overlays and the start / goal markers; world ↔ screen transforms; hit tests.
// It draws plans as the binding returns them (points `[x, y]`, segments of four control
// points) with the sample columns of planning.js.

import { fitCanvas } from './chart.js';
import { CELL_RGB, GOAL_COLOR, START_COLOR, VIOLATION_COLOR, colormap, methodColor } from './palette.js';

/**
 * The image window `{ c0, r0, w, h }` shown of a map: the bounding box of its known (free or
 * occupied) cells plus `margin` pixels, so that a map that is mostly unknown space (a ROS
 * map around a small arena) shows the arena; the whole map when nothing is known.
 */
export function knownWindow({ width, height, cells }, margin = 6) {
  let [c0, c1, r0, r1] = [width, -1, height, -1];
  for (let r = 0; r < height; r++) {
    for (let c = 0; c < width; c++) {
      if (cells[r * width + c] !== 2) {
        c0 = Math.min(c0, c);
        c1 = Math.max(c1, c);
        r0 = Math.min(r0, r);
        r1 = Math.max(r1, r);
      }
    }
  }
  if (c1 < 0) return { c0: 0, r0: 0, w: width, h: height };
  [c0, r0] = [Math.max(0, c0 - margin), Math.max(0, r0 - margin)];
  [c1, r1] = [Math.min(width - 1, c1 + margin), Math.min(height - 1, r1 + margin)];
  return { c0, r0, w: c1 - c0 + 1, h: r1 - r0 + 1 };
}

export class MapView {
  constructor(canvas) {
    this.canvas = canvas;
    this.map = null;
    this.bitmap = document.createElement('canvas');
    this.image = null;
    this.scale = 1;
    this.ox = 0;
    this.oy = 0;
  }

  /** Uses `map` (state.map: reads its `cells` when painting) and paints all its cells. */
  setMap(map) {
    this.map = map;
    this.window = knownWindow(map);
    this.bitmap.width = map.width;
    this.bitmap.height = map.height;
    this.image = new ImageData(map.width, map.height);
    this.paintCells(null);
  }

  /** Repaints the given cell indices (all when null) from map.cells. */
  paintCells(indices) {
    const { cells } = this.map;
    const d = this.image.data;
    const put = (i) => {
      const c = CELL_RGB[cells[i]] || CELL_RGB[2];
      d[4 * i] = c[0];
      d[4 * i + 1] = c[1];
      d[4 * i + 2] = c[2];
      d[4 * i + 3] = 255;
    };
    if (indices) for (const i of indices) put(i);
    else for (let i = 0; i < cells.length; i++) put(i);
    this.bitmap.getContext('2d').putImageData(this.image, 0, 0);
  }

  /**
   * Fits the map into the canvas, below `insets.top` and above `insets.bottom` CSS px (room
   * for the overlays); call before drawing and after a resize.
   */
  layout(insets = { top: 8, bottom: 8 }) {
    const { ctx, w, h } = fitCanvas(this.canvas);
    this.ctx = ctx;
    this.w = w;
    this.h = h;
    if (!this.map) return;
    const m = 8;
    const win = this.window;
    const avail = Math.max(20, h - insets.top - insets.bottom);
    this.scale = Math.max(0.05, Math.min((w - 2 * m) / win.w, avail / win.h));
    // Screen position of image pixel (0, 0), so that the window is centred.
    this.ox = (w - this.scale * win.w) / 2 - win.c0 * this.scale;
    this.oy = insets.top + (avail - this.scale * win.h) / 2 - win.r0 * this.scale;
  }

  /** Screen (CSS px) of world (x, y). */
  toScreen(x, y) {
    const { map } = this;
    const col = (x - map.originX) / map.resolution;
    const row = map.height - (y - map.originY) / map.resolution;
    return [this.ox + col * this.scale, this.oy + row * this.scale];
  }

  /** World of screen (px, py). */
  toWorld(px, py) {
    const { map } = this;
    const col = (px - this.ox) / this.scale;
    const row = (py - this.oy) / this.scale;
    return [map.originX + col * map.resolution, map.originY + (map.height - row) * map.resolution];
  }

  /** Fractional image column / row of screen (px, py). */
  toCell(px, py) {
    return [(px - this.ox) / this.scale, (py - this.oy) / this.scale];
  }

  /** Screen pixels per metre. */
  get pxPerM() {
    return this.scale / this.map.resolution;
  }

  /** Where the heading handle of `pose` is drawn. */
  handleOf(pose, radius) {
    const [cx, cy] = this.toScreen(pose.x, pose.y);
    const len = Math.max(radius * this.pxPerM * 2.2, 30);
    const a = (pose.deg * Math.PI) / 180;
    return [cx + len * Math.cos(a), cy - len * Math.sin(a)];
  }

  /** Which marker part is under screen (px, py): { which, part: 'handle' | 'body' } or null. */
  hitTest(px, py, poses, radius, slop) {
    for (const which of ['start', 'goal']) {
      const [hx, hy] = this.handleOf(poses[which], radius);
      if (Math.hypot(px - hx, py - hy) <= slop) return { which, part: 'handle' };
    }
    for (const which of ['start', 'goal']) {
      const [cx, cy] = this.toScreen(poses[which].x, poses[which].y);
      const rr = Math.max(radius * this.pxPerM, slop);
      if (Math.hypot(px - cx, py - cy) <= rr) return { which, part: 'body' };
    }
    return null;
  }

  /**
   * Draws everything. `scene` = { results: [{ method, plan, columns, primary }], poses, radius,
   * show, kScale, preview: { kind: 'rect'|'brush', … } | null, focus: 'start'|'goal'|null }.
   */
  render(scene) {
    this.layout(scene.insets);
    const { ctx, map } = this;
    ctx.clearRect(0, 0, this.w, this.h);
    if (!map) return;
    ctx.imageSmoothingEnabled = false;
    const { c0, r0, w, h } = this.window;
    const [x0, y0] = [this.ox + c0 * this.scale, this.oy + r0 * this.scale];
    ctx.drawImage(this.bitmap, c0, r0, w, h, x0, y0, w * this.scale, h * this.scale);
    ctx.strokeStyle = '#94a3b8';
    ctx.lineWidth = 1;
    ctx.strokeRect(x0 - 0.5, y0 - 0.5, w * this.scale + 1, h * this.scale + 1);

    const ok = scene.results.filter((r) => r.plan);
    const primary = ok.find((r) => r.primary);
    // Other methods first, the primary on top.
    for (const r of ok) if (!r.primary) this.drawPlain(r, methodColor(r.method), scene);
    if (primary) this.drawPrimary(primary, scene);
    this.drawPreview(scene.preview);
    this.drawScaleBar();
    this.drawMarker(scene.poses.start, scene.radius, START_COLOR, 'S', scene.focus === 'start', scene.blocked === 'start');
    this.drawMarker(scene.poses.goal, scene.radius, GOAL_COLOR, 'G', scene.focus === 'goal', scene.blocked === 'goal');
  }

  polyline(xs, ys, from = 0, to = xs.length) {
    const { ctx } = this;
    ctx.beginPath();
    for (let i = from; i < to; i++) {
      const [px, py] = this.toScreen(xs[i], ys[i]);
      if (i === from) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    }
  }

  /** A path through `points` (`[x, y]` each), for stroking. */
  pointPath(points) {
    const { ctx } = this;
    ctx.beginPath();
    points.forEach(([x, y], i) => {
      const [px, py] = this.toScreen(x, y);
      if (i === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    });
  }

  /** The indices of samples with s in [a, b]. */
  static sampleRange(s, a, b) {
    let i = 0;
    while (i < s.length && s[i] < a) i++;
    let j = i;
    while (j < s.length && s[j] <= b) j++;
    return [Math.max(0, i - 1), Math.min(s.length, j + 1)];
  }

  drawOverlays(r, scene, color) {
    const { ctx } = this;
    const { show } = scene;
    const { plan } = r;
    if (show.disks) this.drawDisks(r, scene.radius, color);
    if (show.polygon) {
      ctx.strokeStyle = 'rgba(71, 85, 105, 0.8)';
      ctx.lineWidth = 1;
      ctx.setLineDash([4, 3]);
      for (const segment of plan.segments) {
        this.pointPath(segment);
        ctx.stroke();
      }
      ctx.setLineDash([]);
      ctx.fillStyle = '#fff';
      ctx.strokeStyle = '#475569';
      for (const segment of plan.segments) {
        for (const [x, y] of [segment[1], segment[2]]) {
          const [px, py] = this.toScreen(x, y);
          ctx.beginPath();
          ctx.rect(px - 2.5, py - 2.5, 5, 5);
          ctx.fill();
          ctx.stroke();
        }
      }
    }
    if (show.waypoints) {
      ctx.strokeStyle = 'rgba(100, 116, 139, 0.7)';
      ctx.lineWidth = 1;
      this.pointPath(plan.waypoints);
      ctx.stroke();
      ctx.fillStyle = '#64748b';
      for (const [x, y] of plan.waypoints) {
        const [px, py] = this.toScreen(x, y);
        ctx.fillRect(px - 1.5, py - 1.5, 3, 3);
      }
    }
  }

  drawAnchors(plan, color) {
    const { ctx } = this;
    ctx.lineWidth = 1.5;
    for (const [x, y] of plan.anchors) {
      const [px, py] = this.toScreen(x, y);
      ctx.beginPath();
      ctx.arc(px, py, 3.5, 0, 2 * Math.PI);
      ctx.fillStyle = '#fff';
      ctx.fill();
      ctx.strokeStyle = color;
      ctx.stroke();
    }
  }

  drawDisks({ plan, columns }, radius, color) {
    const { ctx } = this;
    const { s, x, y } = columns;
    const n = s.length;
    if (!n) return;
    const total = s[n - 1];
    const step = Math.max(radius, total / 80);
    const bad = plan.clearance.violations;
    const inViolation = (v) => bad.some((b) => v >= b.s_from && v <= b.s_to);
    const rpx = radius * this.pxPerM;
    let next = 0;
    for (let i = 0; i < n; i++) {
      if (s[i] + 1e-9 < next && i !== n - 1) continue;
      next = s[i] + step;
      const [px, py] = this.toScreen(x[i], y[i]);
      const red = inViolation(s[i]);
      ctx.beginPath();
      ctx.arc(px, py, rpx, 0, 2 * Math.PI);
      ctx.fillStyle = red ? 'rgba(239, 68, 68, 0.22)' : 'rgba(14, 165, 233, 0.08)';
      ctx.fill();
      ctx.strokeStyle = red ? 'rgba(239, 68, 68, 0.8)' : color;
      ctx.globalAlpha = red ? 1 : 0.35;
      ctx.lineWidth = 1;
      ctx.stroke();
      ctx.globalAlpha = 1;
    }
  }

  drawViolations({ plan, columns }, width) {
    const { ctx } = this;
    const { s, x, y } = columns;
    ctx.strokeStyle = VIOLATION_COLOR;
    ctx.lineWidth = width;
    ctx.lineCap = 'round';
    ctx.globalAlpha = 0.75;
    for (const v of plan.clearance.violations) {
      const [i, j] = MapView.sampleRange(s, v.s_from, v.s_to);
      this.polyline(x, y, i, j);
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    ctx.lineCap = 'butt';
  }

  drawPlain(r, color, scene) {
    const { ctx } = this;
    this.drawOverlays(r, { ...scene, show: { ...scene.show, waypoints: false, polygon: false, disks: false } }, color);
    const { x, y } = r.columns;
    this.drawViolations(r, 8);
    ctx.lineJoin = 'round';
    this.polyline(x, y);
    ctx.strokeStyle = 'rgba(255,255,255,0.9)';
    ctx.lineWidth = 4;
    ctx.stroke();
    ctx.strokeStyle = color;
    ctx.lineWidth = 2.25;
    ctx.stroke();
    if (scene.show.anchors) this.drawAnchors(r.plan, color);
  }

  drawPrimary(r, scene) {
    const { ctx } = this;
    const { s, x, y, curvature } = r.columns;
    const n = s.length;
    this.drawOverlays(r, scene, '#0ea5e9');
    this.drawViolations(r, 10);
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';
    this.polyline(x, y);
    ctx.strokeStyle = 'rgba(255,255,255,0.95)';
    ctx.lineWidth = 7;
    ctx.stroke();
    // Runs of samples in the same colour bucket, one stroke each.
    const buckets = 48;
    const bucket = (i) => Math.min(buckets - 1, Math.floor((Math.abs(curvature[i]) / scene.kScale) * buckets));
    ctx.lineWidth = 4;
    let i = 0;
    while (i < n - 1) {
      const b = bucket(i);
      let j = i + 1;
      while (j < n - 1 && bucket(j) === b) j++;
      this.polyline(x, y, i, j + 1);
      ctx.strokeStyle = colormap((b + 0.5) / buckets);
      ctx.stroke();
      i = j;
    }
    ctx.lineCap = 'butt';
    if (scene.show.anchors) this.drawAnchors(r.plan, '#0f172a');
  }

  drawPreview(p) {
    if (!p) return;
    const { ctx } = this;
    if (p.kind === 'rect') {
      const x0 = this.ox + Math.min(p.c0, p.c1) * this.scale;
      const y0 = this.oy + Math.min(p.r0, p.r1) * this.scale;
      const w = Math.abs(p.c1 - p.c0) * this.scale;
      const h = Math.abs(p.r1 - p.r0) * this.scale;
      ctx.fillStyle = p.erase ? 'rgba(255,255,255,0.6)' : 'rgba(38,44,56,0.45)';
      ctx.fillRect(x0, y0, w, h);
      ctx.strokeStyle = '#4f46e5';
      ctx.setLineDash([5, 4]);
      ctx.lineWidth = 1.5;
      ctx.strokeRect(x0, y0, w, h);
      ctx.setLineDash([]);
    } else if (p.kind === 'brush') {
      ctx.beginPath();
      ctx.arc(p.px, p.py, Math.max(2, p.radius * this.scale), 0, 2 * Math.PI);
      ctx.strokeStyle = p.erase ? '#ef4444' : '#4f46e5';
      ctx.lineWidth = 1.25;
      ctx.stroke();
    }
  }

  drawScaleBar() {
    const { ctx } = this;
    const ppm = this.pxPerM;
    let m = 1;
    for (const c of [0.5, 1, 2, 5, 10, 20, 50]) if (c * ppm <= 140) m = c;
    // Under the map's bottom-left corner when there is room, else inside it.
    const { c0, r0, h } = this.window;
    const bottom = this.oy + (r0 + h) * this.scale;
    const below = bottom + 22 <= this.h;
    const x0 = this.ox + c0 * this.scale + (below ? 2 : 12);
    const y0 = bottom + (below ? 20 : -14);
    const len = m * ppm;
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(x0 - 6, y0 - 16, len + 12, 24);
    ctx.strokeStyle = '#0f172a';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x0, y0 - 4);
    ctx.lineTo(x0, y0);
    ctx.lineTo(x0 + len, y0);
    ctx.lineTo(x0 + len, y0 - 4);
    ctx.stroke();
    ctx.fillStyle = '#0f172a';
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    ctx.fillText(`${m} m`, x0 + len / 2, y0 - 3);
  }

  drawMarker(pose, radius, color, label, focused, blocked) {
    const { ctx } = this;
    const [cx, cy] = this.toScreen(pose.x, pose.y);
    const [hx, hy] = this.handleOf(pose, radius);
    const r = Math.max(radius * this.pxPerM, 7);
    // Arrow.
    ctx.strokeStyle = color;
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(hx, hy);
    ctx.stroke();
    const a = Math.atan2(hy - cy, hx - cx);
    ctx.fillStyle = color;
    ctx.beginPath();
    ctx.moveTo(hx + 3 * Math.cos(a), hy + 3 * Math.sin(a));
    ctx.lineTo(hx - 9 * Math.cos(a - 0.45), hy - 9 * Math.sin(a - 0.45));
    ctx.lineTo(hx - 9 * Math.cos(a + 0.45), hy - 9 * Math.sin(a + 0.45));
    ctx.closePath();
    ctx.fill();
    // Handle.
    ctx.beginPath();
    ctx.arc(hx, hy, 5, 0, 2 * Math.PI);
    ctx.fillStyle = '#fff';
    ctx.fill();
    ctx.lineWidth = 2;
    ctx.stroke();
    // Body: the robot disk.
    if (focused) {
      ctx.beginPath();
      ctx.arc(cx, cy, r + 5, 0, 2 * Math.PI);
      ctx.strokeStyle = '#4f46e5';
      ctx.lineWidth = 2;
      ctx.setLineDash([3, 3]);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.beginPath();
    ctx.arc(cx, cy, r, 0, 2 * Math.PI);
    ctx.fillStyle = blocked ? VIOLATION_COLOR : color;
    ctx.globalAlpha = 0.9;
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 2;
    ctx.stroke();
    ctx.fillStyle = '#fff';
    ctx.font = `bold ${Math.max(9, Math.min(14, r))}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(label, cx, cy + 0.5);
  }
}
