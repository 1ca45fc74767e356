// The maps: the presets and the user's map files, each loaded straight from its bytes into a
// wasm planner (which holds the cells from then on), a planner from cell codes (a generated
// floor, a map in a link), and poses for maps that bring none.
//
// A loaded map is { planner, name, start, goal: { x, y, deg } | null, radius: number | null };
// state.setMap makes it the page's map.

import { Planner } from '../pkg/c2path_wasm.js';
import { drawRadius, setMap, state } from './state.js';

const ASSETS = new URL('../pkg/assets/', import.meta.url);

/** The presets, by the id used in the URL hash. */
export const PRESETS = {
  maze1: { label: 'Maze — setting 1', load: () => maze(0) },
  maze2: { label: 'Maze — setting 2', load: () => maze(1) },
  rooms: { label: 'Rooms (4 × 3)', load: async () => rooms() },
  turtlebot: { label: 'TurtleBot3 world (ROS)', load: () => turtlebot() },
};

async function fetchOk(name) {
  const res = await fetch(new URL(name, ASSETS));
  if (!res.ok) throw new Error(`cannot load ${name}: HTTP ${res.status}`);
  return res;
}

/**
 * A planner of `width` × `height` cells given as codes in image order (0 free, 1 wall,
 * 2 unknown): a free map, then one `setCells` per other state.
 */
export function plannerFromCodes(width, height, resolution, originX, originY, codes) {
  const planner = Planner.fromLuma(width, height, new Uint8Array(width * height).fill(255), resolution, originX, originY);
  for (const value of [1, 2]) {
    const indices = [];
    for (let i = 0; i < codes.length; i++) if (codes[i] === value) indices.push(i);
    if (indices.length) planner.setCells(Uint32Array.from(indices), value);
  }
  return planner;
}

let mazeCache = null;

async function maze(setting) {
  if (!mazeCache) {
    const [png, json] = await Promise.all([
      fetchOk('maze.png').then((r) => r.arrayBuffer()),
      fetchOk('maze.json').then((r) => r.json()),
    ]);
    mazeCache = { png: new Uint8Array(png), json };
  }
  const { png, json } = mazeCache;
  const s = json.settings[setting];
  const pose = (v) => ({ x: v[0], y: v[1], deg: v[2] });
  return {
    planner: Planner.fromImage(png, json.resolution, json.origin[0], json.origin[1]),
    name: `maze, ${s.name}`,
    start: pose(s.start),
    goal: pose(s.goal),
    radius: json.robot_radius,
  };
}

/** A deterministic office floor: 4 × 3 rooms with doors and some furniture. */
function rooms() {
  const room = 60; // px per room (3 m at 5 cm/px)
  const wall = 4;
  const cols = 4;
  const rows = 3;
  const width = cols * room + wall;
  const height = rows * room + wall;
  const cells = new Uint8Array(width * height);
  const block = (c0, r0, c1, r1, v = 1) => {
    for (let r = Math.max(0, r0); r < Math.min(height, r1); r++) {
      cells.fill(v, r * width + Math.max(0, c0), r * width + Math.min(width, c1));
    }
  };
  // Walls on the room grid.
  for (let i = 0; i <= cols; i++) block(i * room, 0, i * room + wall, height);
  for (let j = 0; j <= rows; j++) block(0, j * room, width, j * room + wall);
  // Doors (1 m wide) in interior walls: [wall index, room index, offset 0..1 along the wall].
  let seed = 7;
  const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const door = 20;
  const open = (horizontal, i, j) => {
    const off = wall + 4 + Math.floor(rand() * (room - wall - door - 8));
    if (horizontal) block(j * room + off, i * room, j * room + off + door, i * room + wall, 0);
    else block(i * room, j * room + off, i * room + wall, j * room + off + door, 0);
  };
  // Vertical walls between rooms (columns 1..3) and horizontal ones (rows 1..2); a few are
  // left closed so the floor has corridors of rooms and loops.
  const closedV = new Set(['2,0', '1,2']);
  const closedH = new Set(['1,1', '2,3', '1,2']);
  for (let i = 1; i < cols; i++) for (let j = 0; j < rows; j++) if (!closedV.has(`${i},${j}`)) open(false, i, j);
  for (let i = 1; i < rows; i++) for (let j = 0; j < cols; j++) if (!closedH.has(`${i},${j}`)) open(true, i, j);
  // Furniture: a table or a cabinet in some rooms.
  const furniture = [
    [0, 1, 18, 22, 26, 14],
    [1, 0, 30, 34, 16, 16],
    [2, 2, 22, 20, 18, 26],
    [3, 1, 36, 10, 12, 30],
    [1, 1, 10, 36, 30, 10],
    [3, 0, 14, 24, 20, 14],
  ];
  for (const [cx, cy, x, y, w, h] of furniture) {
    const c0 = cx * room + wall + x;
    const r0 = cy * room + wall + y;
    block(c0, r0, c0 + w, r0 + h);
  }
  const resolution = 0.05;
  const size = (n) => n * resolution;
  return {
    planner: plannerFromCodes(width, height, resolution, 0, 0, cells),
    name: 'rooms',
    // Bottom-left room heading east, to the top-right room heading north.
    start: { x: size(wall + 10), y: size(wall + 10), deg: 0 },
    goal: { x: size(width - wall - 14), y: size(height - wall - 12), deg: 90 },
    radius: null,
  };
}

/**
 * The metadata of a ROS map_server YAML file (flat `key: value` lines, `origin: [x, y, yaw]`)
 * as Planner.fromRosImage takes it (the YAML's keys, `origin` without the yaw); the core
 * validates the values.
 */
export function parseRosYaml(text) {
  const fields = {};
  for (const line of text.split(/\r?\n/)) {
    const m = line.replace(/\s+#.*$/, '').match(/^([A-Za-z_]+)\s*:\s*(.*?)\s*$/);
    if (m) fields[m[1]] = m[2].replace(/^(["'])(.*)\1$/, '$2');
  }
  const need = (k) => {
    if (!(k in fields)) throw new Error(`bad map file: the ROS map YAML has no \`${k}\``);
    return fields[k];
  };
  const origin = need('origin').replace(/^\[|\]$/g, '').split(',').map((v) => Number(v.trim()));
  if (origin.length !== 3) throw new Error('bad map file: `origin` must be [x, y, yaw]');
  if (Math.abs(origin[2]) > 1e-9) throw new Error(`bad map file: origin yaw ${origin[2]} — rotated maps are not supported`);
  const negate = need('negate');
  const meta = {
    resolution: Number(need('resolution')),
    origin: origin.slice(0, 2),
    negate: negate === '1' || negate === 'true',
    occupied_thresh: Number(need('occupied_thresh')),
    free_thresh: Number(need('free_thresh')),
  };
  return fields.mode ? { ...meta, mode: fields.mode } : meta;
}

async function turtlebot() {
  const [yaml, pgm] = await Promise.all([
    fetchOk('ros/turtlebot3_world.yaml').then((r) => r.text()),
    fetchOk('ros/turtlebot3_world.pgm').then((r) => r.arrayBuffer()),
  ]);
  return {
    planner: Planner.fromRosImage(new Uint8Array(pgm), parseRosYaml(yaml)),
    name: 'TurtleBot3 world',
    start: { x: -1.95, y: -0.5, deg: 0 },
    goal: { x: 1.95, y: 0.5, deg: 0 },
    radius: 0.12,
  };
}

/** 8-bit luma of an image the browser decodes (JPEG, WebP, …), transparency as white. */
async function browserLuma(bytes) {
  const bitmap = await createImageBitmap(new Blob([bytes]));
  const { width, height } = bitmap;
  const ctx = new OffscreenCanvas(width, height).getContext('2d');
  ctx.drawImage(bitmap, 0, 0);
  const rgba = ctx.getImageData(0, 0, width, height).data;
  const luma = new Uint8Array(width * height);
  for (let i = 0; i < luma.length; i++) {
    const a = rgba[4 * i + 3] / 255;
    const y = 0.299 * rgba[4 * i] + 0.587 * rgba[4 * i + 1] + 0.114 * rgba[4 * i + 2];
    luma[i] = Math.round(y * a + 255 * (1 - a));
  }
  return { width, height, luma };
}

/**
 * A map from the user's files: a ROS map (a `.yaml` and its image) through the core's
 * map_server loader; a PNG / PGM image through the core's decoder (resolution `resolution`,
 * origin 0, 0); any other image the browser can decode (JPEG, WebP, …) as 8-bit luma.
 */
export async function mapFromFiles(files, resolution) {
  const list = [...files];
  const yamlFile = list.find((f) => /\.ya?ml$/i.test(f.name));
  const image = list.find((f) => f !== yamlFile);
  if (!image) throw new Error('a ROS map needs its image too: select or drop the .yaml and the image together');
  const bytes = new Uint8Array(await image.arrayBuffer());
  const loaded = (planner) => ({ planner, name: image.name, start: null, goal: null, radius: null });
  if (yamlFile) return loaded(Planner.fromRosImage(bytes, parseRosYaml(await yamlFile.text())));
  try {
    return loaded(Planner.fromImage(bytes, resolution, 0, 0));
  } catch (coreError) {
    let decoded;
    try {
      decoded = await browserLuma(bytes);
    } catch {
      throw coreError;
    }
    return loaded(Planner.fromLuma(decoded.width, decoded.height, decoded.luma, resolution, 0, 0));
  }
}

/** Switches to preset `id` (maze1 if unknown) with its poses and radius unless `keepPoses`. */
export async function usePreset(id, keepPoses = false) {
  const known = id in PRESETS ? id : 'maze1';
  const loaded = await PRESETS[known].load();
  state.preset = known;
  setMap(loaded);
  if (!keepPoses) {
    state.start = { ...loaded.start };
    state.goal = { ...loaded.goal };
    state.radius = loaded.radius ?? state.defaults.robot_radius;
  }
}

/**
 * Switches to a loaded map; poses of its own are taken, else the current ones are kept if
 * the robot fits there on it (inside, on free cells), else free spots near its corners are
 * chosen.
 */
export function useCustomMap(loaded) {
  state.preset = 'custom';
  setMap(loaded);
  const map = state.map;
  if (loaded.start) {
    state.start = loaded.start;
    state.goal = loaded.goal;
    return;
  }
  const radius = drawRadius();
  if (!poseFits(map, state.start, radius) || !poseFits(map, state.goal, radius)) {
    const poses = defaultPoses(map, radius);
    state.start = poses.start;
    state.goal = poses.goal;
  }
}

/** The image cells' test: a robot of `radius` at cell (c, r) has only free cells around it. */
function cellFits({ width, height, cells, resolution }, c, r, radius) {
  const k = Math.ceil(radius / resolution) + 1;
  for (let dr = -k; dr <= k; dr++) {
    for (let dc = -k; dc <= k; dc++) {
      const cc = c + dc;
      const rr = r + dr;
      if (cc < 0 || rr < 0 || cc >= width || rr >= height || cells[rr * width + cc] !== 0) return false;
    }
  }
  return true;
}

/**
 * Whether a robot disk of `radius` at `pose` lies on `map` and touches only free cells (each
 * cell a square: the disk touches it when its centre is within `radius` of the square).
 */
export function poseFits(map, pose, radius) {
  const { width, height, cells, resolution: res } = map;
  // Image coordinates (px) of the centre; rows grow downwards.
  const cx = (pose.x - map.originX) / res;
  const cy = height - (pose.y - map.originY) / res;
  const k = radius / res;
  if (!(cx - k >= 0 && cy - k >= 0 && cx + k <= width && cy + k <= height)) return false;
  for (let r = Math.floor(cy - k); r <= Math.floor(cy + k); r++) {
    for (let c = Math.floor(cx - k); c <= Math.floor(cx + k); c++) {
      if (c < 0 || r < 0 || c >= width || r >= height || cells[r * width + c] === 0) continue;
      const dx = Math.max(c - cx, 0, cx - c - 1);
      const dy = Math.max(r - cy, 0, cy - r - 1);
      if (dx * dx + dy * dy < k * k) return false;
    }
  }
  return true;
}

/**
 * Free spots for a robot of radius `radius` near the bottom-left and top-right corners of a
 * map without poses of its own (a convenience of the page: the planner may still reject them).
 */
export function defaultPoses(map, radius) {
  const { width, height, resolution } = map;
  const fits = (c, r) => cellFits(map, c, r, radius);
  const search = (fromBottomLeft) => {
    const n = width + height;
    for (let d = 0; d < n; d++) {
      for (let i = 0; i <= d; i++) {
        const c = fromBottomLeft ? i : width - 1 - i;
        const r = fromBottomLeft ? height - 1 - (d - i) : d - i;
        if (c >= 0 && c < width && r >= 0 && r < height && fits(c, r)) return [c, r];
      }
    }
    return [Math.floor(width / 2), Math.floor(height / 2)];
  };
  const toWorld = ([c, r], deg) => ({
    x: +(map.originX + (c + 0.5) * resolution).toFixed(3),
    y: +(map.originY + (height - r - 0.5) * resolution).toFixed(3),
    deg,
  });
  return { start: toWorld(search(true), 0), goal: toWorld(search(false), 0) };
}
