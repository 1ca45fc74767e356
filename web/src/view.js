// The map canvas: the occupancy grid, the planned paths coloured by |κ|, clearance
// violations, overlays and the start / goal markers; world ↔ screen transforms; hit tests.
// It draws plans as the binding returns them (points `[x, y]`, segments of four control
// points) with the sample columns of planning.js.

import { fitCanvas } from './chart.js';
import { fmt } from './dom.js';
import { CELL_RGB, GOAL_COLOR, PEAK_COLOR, START_COLOR, TURN_COLOR, VIOLATION_COLOR, colormap, methodColor } from './palette.js';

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
  layout(insets = { top: 8, bottom: 8 }, size = undefined) {
    const { ctx, w, h } = fitCanvas(this.canvas, size);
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

  /** The screen rectangle { x, y, w, h } (CSS px) of the map window. */
  get windowRect() {
    const { c0, r0, w, h } = this.window;
    return { x: this.ox + c0 * this.scale, y: this.oy + r0 * this.scale, w: w * this.scale, h: h * this.scale };
  }

  /**
   * Draws everything. `scene` = { results: [{ method, plan, columns, primary, peak }], poses,
   * radius, show, kScale, compare (every path in its method's colour, else the selected one by
   * |κ|), preview: { kind: 'rect'|'brush', … } | null, focus: 'start'|'goal'|null, blocked,
   * insets, size (draw off the page at { w, h, dpr }) }.
   */
  render(scene) {
    this.layout(scene.insets, scene.size);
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
    // The robot disks of the markers go under the paths, translucent: a hairpin at an end
    // stays visible.
    this.drawMarkerBody(scene.poses.start, scene.radius, START_COLOR, scene.blocked === 'start');
    this.drawMarkerBody(scene.poses.goal, scene.radius, GOAL_COLOR, scene.blocked === 'goal');
    if (scene.compare) {
      // Every path in its legend colour, the first drawn widest, so that where they coincide
      // each still shows as a band round the next (raw under the others is not hidden).
      const n = ok.length;
      ok.forEach((r, i) => this.drawPlain(r, methodColor(r.method), scene, 2.5 + 3.5 * (n - 1 - i), r.primary, i === 0));
    } else if (primary) this.drawPrimary(primary, scene);
    this.drawPreview(scene.preview);
    this.drawScaleBar();
    if (primary) for (const t of primary.plan.turns) this.drawTurn(t, t.at === 'start' ? scene.poses.start : scene.poses.goal, scene.radius);
    this.drawMarker(scene.poses.start, scene.radius, START_COLOR, 'S', scene.focus === 'start');
    this.drawMarker(scene.poses.goal, scene.radius, GOAL_COLOR, 'G', scene.focus === 'goal');
    if (primary?.peak) this.drawPeak(primary.peak);
  }

  /** A turn in place { from, to } (rad) at `pose`: an arc round it with an arrow and its angle. */
  drawTurn(turn, pose, radius) {
    const { ctx } = this;
    const [cx, cy] = this.toScreen(pose.x, pose.y);
    const d = turn.to - turn.from;
    const sweep = Math.atan2(Math.sin(d), Math.cos(d));
    const rad = Math.max(1.6 * radius * this.pxPerM, 16);
    // Screen angles run clockwise (y down): a world angle a is −a on screen.
    ctx.strokeStyle = TURN_COLOR;
    ctx.fillStyle = TURN_COLOR;
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.arc(cx, cy, rad, -turn.from, -(turn.from + sweep), sweep > 0);
    ctx.stroke();
    const end = turn.from + sweep;
    const [ex, ey] = [cx + rad * Math.cos(end), cy - rad * Math.sin(end)];
    // The arrowhead along the turn.
    const sg = Math.sign(sweep) || 1;
    const [tx, ty] = [-Math.sin(end) * sg, -Math.cos(end) * sg];
    const [nx, ny] = [-ty, tx];
    ctx.beginPath();
    ctx.moveTo(ex + tx * 4, ey + ty * 4);
    ctx.lineTo(ex - tx * 7 + nx * 4.5, ey - ty * 7 + ny * 4.5);
    ctx.lineTo(ex - tx * 7 - nx * 4.5, ey - ty * 7 - ny * 4.5);
    ctx.closePath();
    ctx.fill();
    const mid = turn.from + sweep / 2;
    const label = `turn ${Math.round((sweep * 180) / Math.PI)}°`;
    ctx.font = 'bold 11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    const [lx, ly] = [cx + (rad + 16) * Math.cos(mid), cy - (rad + 16) * Math.sin(mid)];
    const tw = ctx.measureText(label).width;
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(lx - tw / 2 - 3, ly - 7, tw + 6, 14);
    ctx.fillStyle = TURN_COLOR;
    ctx.fillText(label, lx, ly);
  }

  /** The point of the largest |κ|: a ring and its value. */
  drawPeak(peak) {
    const { ctx } = this;
    const [px, py] = this.toScreen(peak.x, peak.y);
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 4;
    ctx.beginPath();
    ctx.arc(px, py, 7, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.strokeStyle = PEAK_COLOR;
    ctx.lineWidth = 2;
    ctx.stroke();
    const label = `max |κ| ${fmt(peak.value, 1)}`;
    ctx.font = '11px system-ui, sans-serif';
    const tw = ctx.measureText(label).width;
    // Beside the ring, inside the canvas.
    const lx = px + 10 + tw + 4 <= this.w ? px + 10 : px - 10 - tw;
    const ly = Math.max(8, py - 12);
    ctx.fillStyle = 'rgba(255,255,255,0.85)';
    ctx.fillRect(lx - 2, ly - 7, tw + 4, 14);
    ctx.fillStyle = PEAK_COLOR;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    ctx.fillText(label, lx, ly);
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

  /**
   * A path in one colour, `width` px wide, on a white outline if `halo`; the selected one
   * (`primary`) with its overlays.
   */
  drawPlain(r, color, scene, width = 2.25, primary = false, halo = true) {
    const { ctx } = this;
    const show = primary ? scene.show : { ...scene.show, waypoints: false, polygon: false, disks: false };
    this.drawOverlays(r, { ...scene, show }, color);
    const { x, y } = r.columns;
    this.drawViolations(r, width + 6);
    ctx.lineJoin = 'round';
    this.polyline(x, y);
    if (halo) {
      ctx.strokeStyle = 'rgba(255,255,255,0.9)';
      ctx.lineWidth = width + 2;
      ctx.stroke();
    }
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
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

  /** The robot disk of a marker, translucent (red when that end is blocked). */
  drawMarkerBody(pose, radius, color, blocked) {
    const { ctx } = this;
    const [cx, cy] = this.toScreen(pose.x, pose.y);
    const r = Math.max(radius * this.pxPerM, 7);
    ctx.beginPath();
    ctx.arc(cx, cy, r, 0, 2 * Math.PI);
    ctx.fillStyle = blocked ? VIOLATION_COLOR : color;
    ctx.globalAlpha = 0.55;
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.strokeStyle = blocked ? VIOLATION_COLOR : color;
    ctx.lineWidth = 2;
    ctx.stroke();
  }

  /** A marker's heading arrow, its handle, its letter and the focus ring (over the paths). */
  drawMarker(pose, radius, color, label, focused) {
    const { ctx } = this;
    const [cx, cy] = this.toScreen(pose.x, pose.y);
    const [hx, hy] = this.handleOf(pose, radius);
    const r = Math.max(radius * this.pxPerM, 7);
    // Arrow, from the disk's rim (the disk's inside stays clear for the path).
    const a = Math.atan2(hy - cy, hx - cx);
    ctx.strokeStyle = color;
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.moveTo(cx + r * Math.cos(a), cy + r * Math.sin(a));
    ctx.lineTo(hx, hy);
    ctx.stroke();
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
    if (focused) {
      ctx.beginPath();
      ctx.arc(cx, cy, r + 5, 0, 2 * Math.PI);
      ctx.strokeStyle = '#4f46e5';
      ctx.lineWidth = 2;
      ctx.setLineDash([3, 3]);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    // The letter beside the disk (behind the heading), not over the path in it.
    const size = Math.max(10, Math.min(14, r));
    const [lx, ly] = [cx - (r + size * 0.7) * Math.cos(a), cy - (r + size * 0.7) * Math.sin(a)];
    ctx.font = `bold ${size}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.lineWidth = 3;
    ctx.strokeStyle = '#fff';
    ctx.strokeText(label, lx, ly + 0.5);
    ctx.fillStyle = color;
    ctx.fillText(label, lx, ly + 0.5);
  }
}
