// Decodes an mcswarm trace file (docs/trace-format.md) into typed arrays for the viewer.
//
// Runs in the browser and in node (both have DecompressionStream for the gzip sections). Every
// length and value is checked; a file that is not a valid version-1 trace is a TraceError whose
// message names the section and what is wrong. The result (see decodeTrace) keeps per-robot events
// as parallel typed arrays, ordered by tick, so the viewer can binary-search them.

export const TRACE_FORMAT_VERSION = 1;
export const TICKS_PER_SECOND = 100;
const MAGIC = [0x89, 0x4d, 0x43, 0x53, 0x54, 0x52, 0x43, 0x0a]; // "\x89MCSTRC\n"
const SECTIONS = ['HEAD', 'ARNA', 'POSE', 'SLOT', 'CRIT', 'MAPS', 'GOAL', 'METR'];

export class TraceError extends Error {
  constructor(message) {
    super(message);
    this.name = 'TraceError';
  }
}

if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1) {
  throw new TraceError('the trace decoder needs a little-endian machine');
}

/** Little-endian values from one section, with bounds checks. */
class SectionReader {
  constructor(bytes, tag) {
    this.bytes = bytes;
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.tag = tag;
    this.at = 0;
  }
  corrupt(what) {
    throw new TraceError(`section ${this.tag} is corrupt: ${what}`);
  }
  need(n, what) {
    if (n > this.bytes.length - this.at) {
      this.corrupt(`${what} at byte ${this.at} needs ${n} bytes, but the section has only ${this.bytes.length - this.at} more`);
    }
  }
  u8(what) { this.need(1, what); return this.bytes[this.at++]; }
  u16(what) { this.need(2, what); const v = this.view.getUint16(this.at, true); this.at += 2; return v; }
  u32(what) { this.need(4, what); const v = this.view.getUint32(this.at, true); this.at += 4; return v; }
  i32(what) { this.need(4, what); const v = this.view.getInt32(this.at, true); this.at += 4; return v; }
  f64(what) { this.need(8, what); const v = this.view.getFloat64(this.at, true); this.at += 8; return v; }
  u64(what) {
    this.need(8, what);
    const v = this.view.getBigUint64(this.at, true);
    this.at += 8;
    if (v > BigInt(Number.MAX_SAFE_INTEGER)) this.corrupt(`${what} ${v} is too large`);
    return Number(v);
  }
  varint(what) {
    let value = 0;
    let scale = 1;
    for (let i = 0; i < 8; ++i) { // up to 56 bits: every count and tick of a trace is far below
      const byte = this.u8(what);
      value += (byte & 0x7f) * scale;
      if ((byte & 0x80) === 0) return value;
      scale *= 128;
    }
    this.corrupt(`${what} at byte ${this.at} is too long`);
  }
  string(what) {
    const length = this.u32(what);
    return new TextDecoder().decode(this.take(length, what));
  }
  take(n, what) {
    this.need(n, what);
    const out = this.bytes.subarray(this.at, this.at + n);
    this.at += n;
    return out;
  }
  count(n, minBytes, what) {
    if (n > Math.floor((this.bytes.length - this.at) / Math.max(minBytes, 1))) {
      this.corrupt(`${what} ${n} at byte ${this.at} is more than the rest of the section can hold`);
    }
    return n;
  }
  end() {
    if (this.at !== this.bytes.length) this.corrupt(`${this.bytes.length - this.at} unexpected bytes after the end of its data`);
  }
}

/** Event ticks stored as differences, which must not pass the trace's end tick. */
function tickReader(r, endTick) {
  let tick = 0;
  return (what) => {
    tick += r.varint(what);
    if (tick > endTick) r.corrupt(`${what} goes past the end tick ${endTick}`);
    return tick;
  };
}

async function gunzip(stored, tag) {
  // Written straight into the stream (a Blob would copy the bytes out of the page and back).
  const stream = new DecompressionStream('gzip');
  const writer = stream.writable.getWriter();
  writer.write(stored).catch(() => {});
  writer.close().catch(() => {});
  try {
    return new Uint8Array(await new Response(stream.readable).arrayBuffer());
  } catch (error) {
    throw new TraceError(`section ${tag} is corrupt: its gzip data cannot be read (${error.message})`);
  }
}

function readBox(r) {
  return { id: r.string('box id'), x: r.f64('x'), y: r.f64('y'), sx: r.f64('size x'), sy: r.f64('size y'), yawDeg: r.i32('yaw') };
}

const readers = {
  HEAD(r, t) {
    t.programVersion = r.string('program version');
    t.seed = r.u64('seed');
    t.configText = r.string('config text');
    t.policy = r.string('policy');
    t.linkK = r.f64('link k');
    t.endTick = r.u64('end tick');
    if (t.endTick > 2 ** 31 - 1) r.corrupt(`end tick ${t.endTick} is out of range`);
  },
  ARNA(r, t) {
    t.halfExtent = r.f64('half extent');
    t.robotRadius = r.f64('robot radius');
    t.arenaSeed = r.u64('arena seed');
    t.walls = [];
    for (let i = r.count(r.u32('wall count'), 44, 'wall count'); i > 0; --i) t.walls.push(readBox(r));
    t.obstacles = [];
    const obstacles = r.count(r.u32('obstacle count'), 29, 'obstacle count');
    for (let i = 0; i < obstacles; ++i) {
      const kind = r.u8('obstacle kind');
      if (kind === 0) t.obstacles.push({ kind: 'box', ...readBox(r) });
      else if (kind === 1) t.obstacles.push({ kind: 'cylinder', id: r.string('id'), x: r.f64('x'), y: r.f64('y'), radius: r.f64('radius') });
      else r.corrupt(`obstacle ${i} has unknown kind ${kind}`);
    }
    t.robots = [];
    const robots = r.count(r.u32('robot count'), 22, 'robot count');
    if (robots === 0) r.corrupt('the arena has no robots');
    for (let i = 0; i < robots; ++i) {
      const id = r.u16('robot id');
      if (id !== i) r.corrupt(`robot ${i} has id ${id}`);
      t.robots.push({ id, x: r.f64('x'), y: r.f64('y'), yawDeg: r.i32('yaw') });
    }
    t.robotCount = robots;
  },
  POSE(r, t) {
    const robots = t.robotCount;
    if (r.u32('robot count') !== robots) r.corrupt(`its robot count differs from the arena's (${robots})`);
    const frames = r.count(r.u32('frame count'), 1 + 24 * robots, 'frame count');
    const next = tickReader(r, t.endTick);
    t.poseTicks = new Int32Array(frames);
    for (let f = 0; f < frames; ++f) t.poseTicks[f] = next('frame tick');
    const values = 3 * robots * frames;
    const planes = r.take(8 * values, 'pose planes');
    // Each value's 8 bytes come from the 8 planes; the low and high 32-bit halves of the 64-bit
    // XOR delta are undone series by series and written straight into the frame-major doubles:
    // poses[(frame * robots + robot) * 3 + component].
    const p = [];
    for (let b = 0; b < 8; ++b) p.push(planes.subarray(b * values, (b + 1) * values));
    const [p0, p1, p2, p3, p4, p5, p6, p7] = p;
    t.poses = new Float64Array(values);
    const words = new Uint32Array(t.poses.buffer);
    for (let s = 0; s < 3 * robots; ++s) {
      const robot = Math.floor(s / 3);
      const component = s % 3;
      let lo = 0;
      let hi = 0;
      for (let f = 0, i = s * frames; f < frames; ++f, ++i) {
        lo ^= p0[i] | (p1[i] << 8) | (p2[i] << 16) | (p3[i] << 24);
        hi ^= p4[i] | (p5[i] << 8) | (p6[i] << 16) | (p7[i] << 24);
        const k = 2 * ((f * robots + robot) * 3 + component);
        words[k] = lo;
        words[k + 1] = hi;
      }
    }
  },
  SLOT(r, t) {
    const buffers = r.count(r.u32('buffer count'), 4, 'buffer count');
    t.bufferNames = [];
    for (let i = 0; i < buffers; ++i) t.bufferNames.push(r.string('buffer name'));
    const ticks = r.u64('tick count');
    if (ticks !== t.endTick) r.corrupt(`it covers ${ticks} ticks, but the trace ends at tick ${t.endTick}`);
    r.count(ticks, 1, 'tick count');
    const robots = t.robotCount;
    const maskBytes = Math.ceil(robots / 8);
    const perTick = new Uint32Array(ticks + 1);
    let total = 0;
    for (let tick = 1; tick <= ticks; ++tick) {
      const frames = r.count(r.varint('frames in a tick'), 2 + maskBytes, 'frames in tick');
      if (frames > robots) r.corrupt(`tick ${tick} has ${frames} frames, more than the ${robots} robots`);
      perTick[tick] = frames;
      total += frames;
    }
    r.count(total, 2 + maskBytes, 'transmission count');
    t.txTicks = new Int32Array(total);
    for (let tick = 1, i = 0; tick <= ticks; ++tick) for (let k = 0; k < perTick[tick]; ++k) t.txTicks[i++] = tick;
    t.txSenders = new Uint16Array(total);
    for (let i = 0; i < total; ++i) {
      const sender = r.varint('sender');
      if (sender >= robots) r.corrupt(`tick ${t.txTicks[i]}: sender ${sender} is not a robot`);
      t.txSenders[i] = sender;
    }
    t.txKinds = r.take(total, 'frame kinds').slice();
    for (let i = 0; i < total; ++i) {
      if (t.txKinds[i] > buffers) r.corrupt(`tick ${t.txTicks[i]}: frame kind ${t.txKinds[i]} names no buffer`);
    }
    t.maskBytes = maskBytes;
    t.txReceivers = r.take(total * maskBytes, 'receivers').slice();
    for (let i = 0; i < total; ++i) {
      const sender = t.txSenders[i];
      if ((t.txReceivers[i * maskBytes + (sender >> 3)] >> (sender & 7)) & 1) {
        r.corrupt(`tick ${t.txTicks[i]}: robot ${sender} received its own frame`);
      }
      if (robots % 8 !== 0 && t.txReceivers[(i + 1) * maskBytes - 1] >> (robots % 8)) {
        r.corrupt(`tick ${t.txTicks[i]}: a receiver bit beyond the last robot is set`);
      }
    }
  },
  CRIT(r, t) {
    t.initialLevels = new Uint8Array(t.robotCount);
    t.levelChanges = [];
    for (let robot = 0; robot < t.robotCount; ++robot) {
      t.initialLevels[robot] = readLevel(r, 'initial level');
      const count = r.count(r.varint('change count'), 4, 'change count');
      const next = tickReader(r, t.endTick);
      const changes = { ticks: new Int32Array(count), levels: new Uint8Array(count), busy: new Uint32Array(count), failed: new Uint32Array(count) };
      for (let i = 0; i < count; ++i) {
        changes.ticks[i] = next('change tick');
        changes.levels[i] = readLevel(r, 'level');
        changes.busy[i] = r.varint('busy');
        changes.failed[i] = r.varint('failed');
      }
      t.levelChanges.push(changes);
    }
  },
  MAPS(r, t) {
    const size = r.u32('grid size');
    if (size === 0 || size > 4096) r.corrupt(`grid size ${size} is out of range`);
    t.grid = { size, cellSize: r.f64('cell size'), offset: r.i32('grid offset') };
    const cells = size * size;
    t.mapChanges = [];
    for (let robot = 0; robot < t.robotCount; ++robot) {
      const count = r.count(r.varint('change count'), 2, 'change count');
      const next = tickReader(r, t.endTick);
      const changes = { ticks: new Int32Array(count), cells: new Int32Array(count), statuses: new Uint8Array(count) };
      for (let i = 0; i < count; ++i) {
        changes.ticks[i] = next('change tick');
        const code = r.varint('cell and status');
        const cell = Math.floor(code / 4);
        if (cell >= cells) r.corrupt(`cell ${cell} is outside the grid`);
        changes.cells[i] = cell;
        changes.statuses[i] = code % 4;
      }
      t.mapChanges.push(changes);
    }
  },
  GOAL(r, t) {
    const cells = t.grid.size * t.grid.size;
    t.targets = [];
    for (let robot = 0; robot < t.robotCount; ++robot) {
      const count = r.count(r.varint('target count'), 2, 'target count');
      const next = tickReader(r, t.endTick);
      const changes = { ticks: new Int32Array(count), cells: new Int32Array(count) };
      for (let i = 0; i < count; ++i) {
        changes.ticks[i] = next('target tick');
        changes.cells[i] = r.varint('target cell');
        if (changes.cells[i] >= cells) r.corrupt(`target cell ${changes.cells[i]} is outside the grid`);
      }
      t.targets.push(changes);
    }
  },
  METR(r, t) {
    const columns = [];
    for (let i = r.count(r.u32('column count'), 5, 'column count'); i > 0; --i) {
      const name = r.string('column name');
      const type = r.u8('column type');
      if (type > 1) r.corrupt(`column '${name}' has unknown type ${type}`);
      columns.push({ name, type });
    }
    const rows = r.count(r.u32('row count'), 8 * Math.max(columns.length, 1), 'row count');
    t.metrics = {};
    for (const { name, type } of columns) {
      const values = new Float64Array(rows);
      for (let i = 0; i < rows; ++i) values[i] = type === 0 ? r.f64(name) : r.u64(name);
      t.metrics[name] = values;
    }
  },
};

function readLevel(r, what) {
  const level = r.u8(what);
  if (level > 1) r.corrupt(`${what} ${level} is neither LO (0) nor HI (1)`);
  return level;
}

/**
 * Decodes trace bytes (a Uint8Array). Returns an object with the header (programVersion, seed,
 * configText, policy, linkK, endTick), the arena (halfExtent, robotRadius, walls, obstacles,
 * robots, robotCount), poses (poseTicks, poses frame-major x/y/yaw), transmissions (txTicks,
 * txSenders, txKinds, txReceivers with maskBytes bytes each, bufferNames), per-robot initialLevels
 * and levelChanges, grid and per-robot mapChanges and targets, and metrics by column name.
 * `timings`, if given, receives per section the milliseconds spent inflating and parsing it.
 */
export async function decodeTrace(bytes, timings = null) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length < MAGIC.length || MAGIC.some((b, i) => bytes[i] !== b)) {
    throw new TraceError('not an mcswarm trace (it does not start with the trace magic bytes)');
  }
  if (bytes.length < 16) throw new TraceError('truncated: the file ends inside its 16-byte preamble');
  const version = view.getUint32(8, true);
  if (version !== TRACE_FORMAT_VERSION) {
    throw new TraceError(`format version ${version}: this viewer reads version ${TRACE_FORMAT_VERSION} only`);
  }
  const count = view.getUint32(12, true);
  const trace = { formatVersion: version };
  const seen = new Set();
  let at = 16;
  for (let index = 0; index < count; ++index) {
    if (bytes.length - at < 24) {
      throw new TraceError(`truncated: section ${index + 1} of ${count} should start at byte ${at}, but the file ends at byte ${bytes.length}`);
    }
    const tag = String.fromCharCode(...bytes.subarray(at, at + 4));
    const flags = view.getUint32(at + 4, true);
    const storedSize = Number(view.getBigUint64(at + 8, true));
    const rawSize = Number(view.getBigUint64(at + 16, true));
    at += 24;
    if (storedSize > bytes.length - at) {
      throw new TraceError(`truncated: section ${index + 1} (${tag}) has ${storedSize} bytes at byte ${at}, but the file ends at byte ${bytes.length}`);
    }
    const stored = bytes.subarray(at, at + storedSize);
    at += storedSize;
    if (!SECTIONS.includes(tag)) continue; // a later addition: skipped
    if (flags !== 0) throw new TraceError(`section ${tag} has flags ${flags}, but version 1 defines none`);
    if (seen.has(tag)) throw new TraceError(`section ${tag} appears twice`);
    for (const earlier of SECTIONS.slice(0, SECTIONS.indexOf(tag))) {
      if (!seen.has(earlier)) throw new TraceError(`section ${tag} comes before section ${earlier}, which it needs`);
    }
    seen.add(tag);
    if (rawSize > Math.min(2 ** 31, storedSize * 1032 + 64)) {
      throw new TraceError(`section ${tag} is corrupt: it declares ${rawSize} bytes in ${storedSize} compressed bytes`);
    }
    const started = performance.now();
    const raw = await gunzip(stored, tag);
    const inflated = performance.now();
    if (raw.length !== rawSize) throw new TraceError(`section ${tag} is corrupt: it holds ${raw.length} bytes, not the ${rawSize} it declares`);
    const reader = new SectionReader(raw, tag);
    readers[tag](reader, trace);
    reader.end();
    if (timings) timings[tag] = { inflateMs: inflated - started, parseMs: performance.now() - inflated };
  }
  if (at !== bytes.length) throw new TraceError(`corrupt: ${bytes.length - at} bytes after its last section (byte ${at})`);
  for (const tag of SECTIONS) if (!seen.has(tag)) throw new TraceError(`incomplete: it has no ${tag} section`);
  return trace;
}
