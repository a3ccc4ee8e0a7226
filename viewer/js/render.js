// Drawing one view of a trace on a 2-D canvas: the map overlay, the arena to scale, the radio
// traffic of the latest slot round, the robots with heading, id and target, and the curves.
//
// World to canvas: the square [-E, E] x [-E, E] m with E = half extent + 0.1 m fills the canvas,
// +y up; view.extent holds E (the canvas carries it as data-extent for tests and tools).

import { FREE, FRONTIER, OCCUPIED, UNKNOWN } from './maps.js';
import { cellCentre, delivered, levelAt, poseAt, targetAt, tickAt, transmissionRange } from './timeline.js';

/** The map colours of the paper's figures and of the SVG snapshots (sim/map_picture.cpp). */
export const CELL_COLOURS = {
  [UNKNOWN]: '#3a9d3a',
  [FRONTIER]: '#d62728',
  [FREE]: '#dddddd',
  [OCCUPIED]: '#000000',
};
export const ROBOT_COLOURS = ['#1f77b4', '#ff7f0e']; // LO, HI
export const COLOURS = {
  background: '#ffffff',
  wall: '#444444',
  obstacle: '#7f4f24',
  delivered: '#ffd700',
  lost: '#9467bd',
  selection: '#00e5ff',
  label: '#111111',
  coverage: '#1f77b4',
  hi: '#ff7f0e',
  cursor: '#d62728',
};
export const EXTENT_MARGIN = 0.1;

export function hexToRgb(hex) {
  const v = parseInt(hex.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

/** The world-to-canvas mapping of a square canvas of `size` pixels for a trace. */
export function makeTransform(trace, size) {
  const extent = trace.halfExtent + EXTENT_MARGIN;
  const scale = size / (2 * extent);
  return {
    extent,
    scale,
    x: (x) => (x + extent) * scale,
    y: (y) => (extent - y) * scale,
    /** Canvas pixel to world point. */
    world: (px, py) => ({ x: px / scale - extent, y: extent - py / scale }),
  };
}

/** The robot nearest to canvas point (px, py) within `slack` pixels of its body, or null. */
export function robotAtPoint(trace, transform, seconds, px, py, slack = 6) {
  let best = null;
  let bestDistance = Infinity;
  for (let robot = 0; robot < trace.robotCount; ++robot) {
    const pose = poseAt(trace, robot, seconds);
    const d = Math.hypot(transform.x(pose.x) - px, transform.y(pose.y) - py);
    if (d < bestDistance) {
      best = robot;
      bestDistance = d;
    }
  }
  return bestDistance <= Math.max(trace.robotRadius * transform.scale, 5) + slack ? best : null;
}

function drawBox(ctx, t, box, style) {
  ctx.save();
  ctx.translate(t.x(box.x), t.y(box.y));
  ctx.rotate((-box.yawDeg * Math.PI) / 180);
  ctx.fillStyle = style.fill;
  ctx.strokeStyle = style.stroke;
  ctx.lineWidth = style.width;
  const w = box.sx * t.scale;
  const h = box.sy * t.scale;
  if (style.fill) ctx.fillRect(-w / 2, -h / 2, w, h);
  if (style.stroke) ctx.strokeRect(-w / 2, -h / 2, w, h);
  ctx.restore();
}

/** Per-pane drawing state that survives frames (the map image buffers). */
export class MapPainter {
  constructor(grid) {
    this.size = grid.size;
    this.canvas = new OffscreenCanvas(grid.size, grid.size);
    this.image = this.canvas.getContext('2d').createImageData(grid.size, grid.size);
    this.colours = [UNKNOWN, FRONTIER, FREE, OCCUPIED].map((s) => hexToRgb(CELL_COLOURS[s]));
  }
  /** Draws `cells` (linear index cx * size + cy, column cx left to right, row cy bottom to top). */
  draw(ctx, t, grid, cells) {
    const n = this.size;
    const data = this.image.data;
    for (let cx = 0; cx < n; ++cx) {
      for (let cy = 0; cy < n; ++cy) {
        const [r, g, b] = this.colours[cells[cx * n + cy]];
        const p = ((n - 1 - cy) * n + cx) * 4;
        data[p] = r;
        data[p + 1] = g;
        data[p + 2] = b;
        data[p + 3] = 255;
      }
    }
    this.canvas.getContext('2d').putImageData(this.image, 0, 0);
    const left = cellCentre(grid, 0).x - grid.cellSize / 2;
    const top = cellCentre(grid, n - 1).y + grid.cellSize / 2;
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(this.canvas, t.x(left), t.y(top), n * grid.cellSize * t.scale, n * grid.cellSize * t.scale);
  }
}

/**
 * Draws the arena view at `view.time` seconds: view = {trace, time, selected (robot or null),
 * cells (the overlay, or null), showRadio, transform}.
 */
export function drawArena(ctx, painter, view) {
  const { trace, time, transform: t } = view;
  const tick = tickAt(time);
  const size = ctx.canvas.width;
  ctx.fillStyle = COLOURS.background;
  ctx.fillRect(0, 0, size, size);
  if (view.cells) painter.draw(ctx, t, trace.grid, view.cells);

  for (const wall of trace.walls) drawBox(ctx, t, wall, { fill: COLOURS.wall, stroke: null, width: 0 });
  for (const o of trace.obstacles) {
    if (o.kind === 'box') {
      drawBox(ctx, t, o, { fill: null, stroke: COLOURS.obstacle, width: 2 });
    } else {
      ctx.strokeStyle = COLOURS.obstacle;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(t.x(o.x), t.y(o.y), o.radius * t.scale, 0, 2 * Math.PI);
      ctx.stroke();
    }
  }

  const poses = [];
  for (let robot = 0; robot < trace.robotCount; ++robot) poses.push(poseAt(trace, robot, time));

  // Targets: a thin line to the target cell and its outline, in the robot's colour.
  for (let robot = 0; robot < trace.robotCount; ++robot) {
    const cell = targetAt(trace, robot, tick);
    if (cell < 0) continue;
    const c = cellCentre(trace.grid, cell);
    const colour = ROBOT_COLOURS[levelAt(trace, robot, tick)];
    ctx.strokeStyle = colour;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(t.x(poses[robot].x), t.y(poses[robot].y));
    ctx.lineTo(t.x(c.x), t.y(c.y));
    ctx.stroke();
    const half = (trace.grid.cellSize / 2) * t.scale;
    ctx.strokeRect(t.x(c.x) - half, t.y(c.y) - half, 2 * half, 2 * half);
  }

  // Radio: every frame of the last round of slots (one tick per robot), sender to each robot.
  if (view.showRadio) {
    const [first, end] = transmissionRange(trace, tick, trace.robotCount);
    for (let i = first; i < end; ++i) {
      const s = poses[trace.txSenders[i]];
      for (let robot = 0; robot < trace.robotCount; ++robot) {
        if (robot === trace.txSenders[i]) continue;
        const ok = delivered(trace, i, robot);
        ctx.strokeStyle = ok ? COLOURS.delivered : COLOURS.lost;
        ctx.lineWidth = ok ? 2 : 1;
        ctx.setLineDash(ok ? [] : [4, 4]);
        ctx.beginPath();
        ctx.moveTo(t.x(s.x), t.y(s.y));
        ctx.lineTo(t.x(poses[robot].x), t.y(poses[robot].y));
        ctx.stroke();
      }
    }
    ctx.setLineDash([]);
  }

  // Robots: a disc to scale (at least 5 px), a heading mark beyond its rim, its id.
  const radius = Math.max(trace.robotRadius * t.scale, 5);
  ctx.font = '11px sans-serif';
  for (let robot = 0; robot < trace.robotCount; ++robot) {
    const { x, y, yaw } = poses[robot];
    const px = t.x(x);
    const py = t.y(y);
    ctx.fillStyle = ROBOT_COLOURS[levelAt(trace, robot, tick)];
    ctx.beginPath();
    ctx.arc(px, py, radius, 0, 2 * Math.PI);
    ctx.fill();
    ctx.strokeStyle = '#000000';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(px + Math.cos(yaw) * radius * 0.5, py - Math.sin(yaw) * radius * 0.5);
    ctx.lineTo(px + Math.cos(yaw) * radius * 1.8, py - Math.sin(yaw) * radius * 1.8);
    ctx.stroke();
    if (robot === view.selected) {
      ctx.strokeStyle = COLOURS.selection;
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.arc(px, py, radius + 4, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.fillStyle = COLOURS.label;
    ctx.fillText(String(robot), px + radius + 2, py - radius - 2);
  }
}

/** Draws the coverage and HI-fraction curves over the whole run (once; the cursor is separate). */
export function drawCurves(ctx, trace) {
  const { width, height } = ctx.canvas;
  ctx.fillStyle = COLOURS.background;
  ctx.fillRect(0, 0, width, height);
  ctx.strokeStyle = '#cccccc';
  ctx.lineWidth = 1;
  for (const v of [0, 0.25, 0.5, 0.75, 1]) {
    const y = height - 4 - v * (height - 8);
    ctx.beginPath();
    ctx.moveTo(0, y);
    ctx.lineTo(width, y);
    ctx.stroke();
  }
  const end = trace.endTick / 100;
  const times = trace.metrics.time_s;
  for (const [name, colour] of [['coverage', COLOURS.coverage], ['hi_fraction', COLOURS.hi]]) {
    const values = trace.metrics[name];
    if (!values || !times) continue;
    ctx.strokeStyle = colour;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    for (let i = 0; i < values.length; ++i) {
      const x = (times[i] / end) * width;
      const y = height - 4 - values[i] * (height - 8);
      if (i === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    }
    ctx.stroke();
  }
}

/** The curves (from `curves`, an image of drawCurves) with a cursor at `time`. */
export function drawCursor(ctx, curves, trace, time) {
  const { width, height } = ctx.canvas;
  ctx.drawImage(curves, 0, 0);
  const x = (time / (trace.endTick / 100)) * width;
  ctx.strokeStyle = COLOURS.cursor;
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(x, 0);
  ctx.lineTo(x, height);
  ctx.stroke();
}
