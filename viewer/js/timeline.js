// Time in the viewer: simulated seconds and ticks, looking things up at a time, interpolating poses
// between recorded frames, the playback clock, and the URL fragment that keeps a view.
//
// A trace covers ticks 0..endTick (1 tick = 10 ms). The viewer's time is in simulated seconds; the
// tick shown at time t is round(100 t). Events (criticality, map, target changes) in force at tick
// k are those with tick <= k, as after the simulation's step k.

import { TICKS_PER_SECOND } from './trace_decoder.js';

export const SPEEDS = [1, 2, 5, 10, 20, 50, 100];

/** The tick shown at `seconds`. */
export function tickAt(seconds) {
  return Math.round(seconds * TICKS_PER_SECOND);
}

/** Index of the last element of the ascending array `ticks` that is <= `tick`, or -1. */
export function lastAtOrBefore(ticks, tick) {
  let lo = 0;
  let hi = ticks.length;
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (ticks[mid] <= tick) lo = mid + 1;
    else hi = mid;
  }
  return lo - 1;
}

/** Index of the first element of the ascending array `ticks` that is >= `tick`. */
export function firstAtOrAfter(ticks, tick) {
  return lastAtOrBefore(ticks, tick - 1) + 1;
}

/** `a` + (`b` - `a`) * `f` along the shorter way round the circle (radians). */
export function interpolateAngle(a, b, f) {
  let d = (b - a) % (2 * Math.PI);
  if (d > Math.PI) d -= 2 * Math.PI;
  if (d < -Math.PI) d += 2 * Math.PI;
  return a + d * f;
}

/**
 * The pose of `robot` at `seconds`: exact at a recorded frame, linear between two frames (the yaw
 * the shorter way round), the first or last frame outside them. Returns {x, y, yaw}.
 */
export function poseAt(trace, robot, seconds) {
  const ticks = trace.poseTicks;
  const n = trace.robotCount;
  const exact = seconds * TICKS_PER_SECOND;
  const f = Math.max(0, lastAtOrBefore(ticks, exact));
  const at = (frame) => (frame * n + robot) * 3;
  const p = trace.poses;
  if (f + 1 >= ticks.length || ticks[f] === exact) {
    const i = at(f);
    return { x: p[i], y: p[i + 1], yaw: p[i + 2] };
  }
  const u = (exact - ticks[f]) / (ticks[f + 1] - ticks[f]);
  const i = at(f);
  const j = at(f + 1);
  return { x: p[i] + (p[j] - p[i]) * u, y: p[i + 1] + (p[j + 1] - p[i + 1]) * u, yaw: interpolateAngle(p[i + 2], p[j + 2], u) };
}

/** The criticality (0 LO, 1 HI) of `robot` after tick `tick`. */
export function levelAt(trace, robot, tick) {
  const changes = trace.levelChanges[robot];
  const i = lastAtOrBefore(changes.ticks, tick);
  return i < 0 ? trace.initialLevels[robot] : changes.levels[i];
}

/** The target cell (linear index) of `robot` after tick `tick`, or -1 before its first. */
export function targetAt(trace, robot, tick) {
  const changes = trace.targets[robot];
  const i = lastAtOrBefore(changes.ticks, tick);
  return i < 0 ? -1 : changes.cells[i];
}

/** Centre (x, y) in metres of the grid cell with linear index `cell`. */
export function cellCentre(grid, cell) {
  const cx = Math.floor(cell / grid.size);
  const cy = cell % grid.size;
  return { x: (cx - grid.offset) * grid.cellSize, y: (cy - grid.offset) * grid.cellSize };
}

/** Index of the per-second sample in force at `seconds` (the latest with time_s <= seconds), or -1. */
export function sampleIndexAt(trace, seconds) {
  const times = trace.metrics.time_s;
  if (!times) return -1;
  let lo = 0;
  let hi = times.length;
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (times[mid] <= seconds + 1e-9) lo = mid + 1;
    else hi = mid;
  }
  return lo - 1;
}

/** The value of metric `name` in force at `seconds`, or null before the first sample. */
export function metricAt(trace, name, seconds) {
  const i = sampleIndexAt(trace, seconds);
  const values = trace.metrics[name];
  return i < 0 || !values ? null : values[i];
}

/** [first, end) indices of the transmissions in ticks (tick - window, tick]. */
export function transmissionRange(trace, tick, window) {
  return [firstAtOrAfter(trace.txTicks, tick - window + 1), lastAtOrBefore(trace.txTicks, tick) + 1];
}

/** Whether robot `receiver` received transmission `i`. */
export function delivered(trace, i, receiver) {
  return ((trace.txReceivers[i * trace.maskBytes + (receiver >> 3)] >> (receiver & 7)) & 1) === 1;
}

/**
 * The playback clock: simulated time that advances with wall time times `speed` while playing,
 * and stops at the end.
 */
export class PlaybackClock {
  constructor(endSeconds) {
    this.end = endSeconds;
    this.time = 0;
    this.speed = 1;
    this.playing = false;
  }
  seek(seconds) {
    this.time = Math.min(this.end, Math.max(0, seconds));
  }
  /** Steps by `ticks` ticks (negative: back), to whole ticks. */
  step(ticks) {
    this.seek((tickAt(this.time) + ticks) / TICKS_PER_SECOND);
  }
  togglePlay() {
    if (!this.playing && this.time >= this.end) this.time = 0;
    this.playing = !this.playing;
  }
  /** Advances by `wallMs` milliseconds of wall time. */
  advance(wallMs) {
    if (!this.playing) return;
    this.seek(this.time + (wallMs / 1000) * this.speed);
    if (this.time >= this.end) this.playing = false;
  }
}

/** The view kept in the URL fragment: `#t=600.00&robot=3&map=robot&speed=10`. */
export function parseFragment(hash) {
  const out = {};
  for (const part of hash.replace(/^#/, '').split('&')) {
    const [key, value] = part.split('=');
    if (key === 't' && Number.isFinite(Number(value))) out.time = Number(value);
    else if (key === 'robot' && /^\d+$/.test(value)) out.robot = Number(value);
    else if (key === 'map' && ['union', 'robot', 'none'].includes(value)) out.map = value;
    else if (key === 'speed' && SPEEDS.includes(Number(value))) out.speed = Number(value);
  }
  return out;
}

export function formatFragment({ time, robot, map, speed }) {
  const parts = [`t=${time.toFixed(2)}`];
  if (robot !== null && robot !== undefined) parts.push(`robot=${robot}`);
  if (map) parts.push(`map=${map}`);
  if (speed && speed !== 1) parts.push(`speed=${speed}`);
  return `#${parts.join('&')}`;
}
