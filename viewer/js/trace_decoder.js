// Decodes an mcswarm trace file (docs/trace-format.md) into typed arrays for the viewer.
//
// Runs in the browser and in node (both have DecompressionStream for the gzip sections). Every
// length and value is checked; a file that is not a valid version-2 trace is a TraceError whose
// message names the section (and its block) and what is wrong. Version 2 comes in blocks of ticks;
// their data is appended into one result (see decodeTrace), as if the run had been written in one
// piece, which keeps per-robot events as parallel typed arrays, ordered by tick, so the viewer can
// binary-search them.

export const TRACE_FORMAT_VERSION = 2;
export const TICKS_PER_SECOND = 100;
const MAGIC = [0x89, 0x4d, 0x43, 0x53, 0x54, 0x52, 0x43, 0x0a]; // "\x89MCSTRC\n"
const HEADER_SECTIONS = ['HEAD', 'ARNA'];
const BLOCK_SECTIONS = ['BLCK', 'POSE', 'SLOT', 'CRIT', 'MAPS', 'GOAL', 'METR']; // one block, in this order
const LEVEL_NAMES = ['LO', 'HI'];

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
  /** A u64 as a BigInt: any value (seeds). */
  bigU64(what) {
    this.need(8, what);
    const v = this.view.getBigUint64(this.at, true);
    this.at += 8;
    return v;
  }
  /** A u64 as a Number: counts and ticks, which a JavaScript number holds exactly up to 2^53. */
  u64(what) {
    const v = this.bigU64(what);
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

/** Block `index` of a trace: the ticks start < t <= end (block 0 also tick 0). */
function traceBlock(trace, index) {
  const start = index * trace.blockLength;
  return { index, start, end: Math.min(start + trace.blockLength, trace.endTick) };
}

function describeBlock(block) {
  return `block ${block.index} (ticks ${block.start}..${block.end})`;
}

/**
 * Event ticks of one list in one block, stored as differences from the block's start tick: none
 * passes the block's end, and in every block but the first they are after its start.
 */
function tickReader(r, block) {
  let tick = block.start;
  return (what) => {
    tick += r.varint(what);
    if (tick > block.end) r.corrupt(`${what} ${tick} goes past the block's end tick ${block.end}`);
    if (block.index > 0 && tick === block.start) r.corrupt(`${what} ${tick} is the block's start tick, which belongs to the block before`);
    return tick;
  };
}

/** The typed-array parts of one array that the blocks append to, joined after the last block. */
class TypedParts {
  constructor(Type) {
    this.Type = Type;
    this.parts = [];
    this.length = 0;
  }
  push(part) {
    this.parts.push(part);
    this.length += part.length;
  }
  join() {
    const out = new this.Type(this.length);
    let at = 0;
    for (const part of this.parts) {
      out.set(part, at);
      at += part.length;
    }
    return out;
  }
}

/** Per robot, the parts of parallel event arrays (field name -> typed array type). */
function eventParts(robots, fields) {
  return Array.from({ length: robots }, () => Object.fromEntries(Object.entries(fields).map(([name, Type]) => [name, new TypedParts(Type)])));
}

function joinEvents(robots) {
  return robots.map((fields) => Object.fromEntries(Object.entries(fields).map(([name, parts]) => [name, parts.join()])));
}

async function gunzip(stored, label) {
  // Written straight into the stream (a Blob would copy the bytes out of the page and back).
  const stream = new DecompressionStream('gzip');
  const writer = stream.writable.getWriter();
  writer.write(stored).catch(() => {});
  writer.close().catch(() => {});
  try {
    return new Uint8Array(await new Response(stream.readable).arrayBuffer());
  } catch (error) {
    throw new TraceError(`section ${label} is corrupt: its gzip data cannot be read (${error.message})`);
  }
}

function readBox(r) {
  return { id: r.string('box id'), x: r.f64('x'), y: r.f64('y'), sx: r.f64('size x'), sy: r.f64('size y'), yawDeg: r.i32('yaw') };
}

function readLevel(r, what) {
  const level = r.u8(what);
  if (level > 1) r.corrupt(`${what} ${level} is neither LO (0) nor HI (1)`);
  return level;
}

/** The samples of a block are those of its ticks (sample t at tick 100 t), in order. */
function checkSampleTimes(r, block, times) {
  const low = block.index === 0 ? -1 : block.start; // block 0 also holds tick 0
  for (let i = 0; i < times.length; ++i) {
    const tick = times[i] * TICKS_PER_SECOND;
    if (!(tick > low && tick <= block.end)) r.corrupt(`the sample at time_s ${times[i]} (tick ${tick}) is outside ${describeBlock(block)}`);
    if (i > 0 && !(times[i] > times[i - 1])) r.corrupt(`the sample at time_s ${times[i]} follows the one at ${times[i - 1]}`);
  }
}

// HEAD and ARNA fill in `t`; the sections of a block append to `acc` (what decodeTrace joins).
const headerReaders = {
  HEAD(r, t) {
    t.programVersion = r.string('program version');
    t.seed = r.bigU64('seed');
    t.configText = r.string('config text');
    t.policy = r.string('policy');
    t.linkK = r.f64('link k');
    t.endTick = r.u64('end tick');
    if (t.endTick > 2 ** 31 - 1) r.corrupt(`end tick ${t.endTick} is out of range`);
    t.blockLength = r.u64('block length');
    if (t.blockLength < 1) r.corrupt('the block length is 0 ticks');
    t.blockCount = Math.max(1, Math.ceil(t.endTick / t.blockLength));
  },
  ARNA(r, t, acc) {
    t.halfExtent = r.f64('half extent');
    t.robotRadius = r.f64('robot radius');
    t.arenaSeed = r.bigU64('arena seed');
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
    Object.assign(acc, {
      poseTicks: new TypedParts(Int32Array),
      poses: new TypedParts(Float64Array),
      txTicks: new TypedParts(Int32Array),
      txSenders: new TypedParts(Uint16Array),
      txKinds: new TypedParts(Uint8Array),
      txReceivers: new TypedParts(Uint8Array),
      levelReached: new Uint8Array(robots), // each robot's level after the blocks read so far
      levelChanges: eventParts(robots, { ticks: Int32Array, levels: Uint8Array, busy: Uint32Array, failed: Uint32Array }),
      mapChanges: eventParts(robots, { ticks: Int32Array, cells: Int32Array, statuses: Uint8Array }),
      targets: eventParts(robots, { ticks: Int32Array, cells: Int32Array }),
      metricColumns: null,
      metrics: {},
    });
  },
};

const blockReaders = {
  BLCK(r, t, acc, block) {
    const start = r.u64('start tick');
    const end = r.u64('end tick');
    if (start !== block.start || end !== block.end) {
      const other = Math.floor(start / t.blockLength);
      const hint = start % t.blockLength === 0 && other !== block.index && other < t.blockCount ? `; that is the start of block ${other}, so blocks are missing or out of order` : '';
      r.corrupt(`it covers ticks ${start}..${end}, but block ${block.index} must cover ticks ${block.start}..${block.end} (block length ${t.blockLength}, end tick ${t.endTick})${hint}`);
    }
  },
  POSE(r, t, acc, block) {
    const robots = t.robotCount;
    if (r.u32('robot count') !== robots) r.corrupt(`its robot count differs from the arena's (${robots})`);
    const frames = r.count(r.u32('frame count'), 1 + 24 * robots, 'frame count');
    const next = tickReader(r, block);
    const ticks = new Int32Array(frames);
    for (let f = 0; f < frames; ++f) ticks[f] = next('frame tick');
    const values = 3 * robots * frames;
    const planes = r.take(8 * values, 'pose planes');
    // Each value's 8 bytes come from the 8 planes; the low and high 32-bit halves of the 64-bit
    // XOR delta are undone series by series (from 0 in each block) and written straight into the
    // frame-major doubles: poses[(frame * robots + robot) * 3 + component].
    const p = [];
    for (let b = 0; b < 8; ++b) p.push(planes.subarray(b * values, (b + 1) * values));
    const [p0, p1, p2, p3, p4, p5, p6, p7] = p;
    const poses = new Float64Array(values);
    const words = new Uint32Array(poses.buffer);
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
    acc.poseTicks.push(ticks);
    acc.poses.push(poses);
  },
  SLOT(r, t, acc, block) {
    const buffers = r.count(r.u32('buffer count'), 4, 'buffer count');
    const names = [];
    for (let i = 0; i < buffers; ++i) names.push(r.string('buffer name'));
    if (block.index === 0) t.bufferNames = names;
    else if (names.join('\n') !== t.bufferNames.join('\n') || names.length !== t.bufferNames.length) {
      r.corrupt(`its buffer names ${JSON.stringify(names)} differ from those of block 0 ${JSON.stringify(t.bufferNames)}`);
    }
    const ticks = r.u64('tick count');
    if (ticks !== block.end - block.start) r.corrupt(`it covers ${ticks} ticks, but ${describeBlock(block)} has ${block.end - block.start}`);
    r.count(ticks, 1, 'tick count');
    const robots = t.robotCount;
    const maskBytes = Math.ceil(robots / 8);
    const perTick = new Uint32Array(ticks); // frames in tick block.start + 1 + i
    let total = 0;
    for (let i = 0; i < ticks; ++i) {
      const frames = r.count(r.varint('frames in a tick'), 2 + maskBytes, 'frames in tick');
      if (frames > robots) r.corrupt(`tick ${block.start + 1 + i} has ${frames} frames, more than the ${robots} robots`);
      perTick[i] = frames;
      total += frames;
    }
    r.count(total, 2 + maskBytes, 'transmission count');
    const txTicks = new Int32Array(total);
    for (let i = 0, k = 0; i < ticks; ++i) txTicks.fill(block.start + 1 + i, k, (k += perTick[i]));
    const txSenders = new Uint16Array(total);
    for (let i = 0; i < total; ++i) {
      const sender = r.varint('sender');
      if (sender >= robots) r.corrupt(`tick ${txTicks[i]}: sender ${sender} is not a robot`);
      txSenders[i] = sender;
    }
    const txKinds = r.take(total, 'frame kinds').slice();
    for (let i = 0; i < total; ++i) {
      if (txKinds[i] > buffers) r.corrupt(`tick ${txTicks[i]}: frame kind ${txKinds[i]} names no buffer`);
    }
    t.maskBytes = maskBytes;
    const txReceivers = r.take(total * maskBytes, 'receivers').slice();
    for (let i = 0; i < total; ++i) {
      const sender = txSenders[i];
      if ((txReceivers[i * maskBytes + (sender >> 3)] >> (sender & 7)) & 1) {
        r.corrupt(`tick ${txTicks[i]}: robot ${sender} received its own frame`);
      }
      if (robots % 8 !== 0 && txReceivers[(i + 1) * maskBytes - 1] >> (robots % 8)) {
        r.corrupt(`tick ${txTicks[i]}: a receiver bit beyond the last robot is set`);
      }
    }
    acc.txTicks.push(txTicks);
    acc.txSenders.push(txSenders);
    acc.txKinds.push(txKinds);
    acc.txReceivers.push(txReceivers);
  },
  CRIT(r, t, acc, block) {
    if (block.index === 0) t.initialLevels = new Uint8Array(t.robotCount);
    for (let robot = 0; robot < t.robotCount; ++robot) {
      const level = readLevel(r, 'start level');
      if (block.index === 0) t.initialLevels[robot] = level;
      else if (level !== acc.levelReached[robot]) {
        r.corrupt(`robot ${robot} starts the block at level ${LEVEL_NAMES[level]}, but its changes up to tick ${block.start} reached ${LEVEL_NAMES[acc.levelReached[robot]]}`);
      }
      acc.levelReached[robot] = level;
      const count = r.count(r.varint('change count'), 4, 'change count');
      const next = tickReader(r, block);
      const changes = { ticks: new Int32Array(count), levels: new Uint8Array(count), busy: new Uint32Array(count), failed: new Uint32Array(count) };
      for (let i = 0; i < count; ++i) {
        changes.ticks[i] = next('change tick');
        changes.levels[i] = readLevel(r, 'level');
        changes.busy[i] = r.varint('busy');
        changes.failed[i] = r.varint('failed');
        acc.levelReached[robot] = changes.levels[i];
      }
      for (const [name, values] of Object.entries(changes)) acc.levelChanges[robot][name].push(values);
    }
  },
  MAPS(r, t, acc, block) {
    const size = r.u32('grid size');
    if (size === 0 || size > 4096) r.corrupt(`grid size ${size} is out of range`);
    const grid = { size, cellSize: r.f64('cell size'), offset: r.i32('grid offset') };
    if (block.index === 0) t.grid = grid;
    else if (grid.size !== t.grid.size || !Object.is(grid.cellSize, t.grid.cellSize) || grid.offset !== t.grid.offset) {
      r.corrupt(`its grid ${JSON.stringify(grid)} differs from that of block 0 ${JSON.stringify(t.grid)}`);
    }
    const cells = size * size;
    for (let robot = 0; robot < t.robotCount; ++robot) {
      const count = r.count(r.varint('change count'), 2, 'change count');
      const next = tickReader(r, block);
      const changes = { ticks: new Int32Array(count), cells: new Int32Array(count), statuses: new Uint8Array(count) };
      for (let i = 0; i < count; ++i) {
        changes.ticks[i] = next('change tick');
        const code = r.varint('cell and status');
        const cell = Math.floor(code / 4);
        if (cell >= cells) r.corrupt(`cell ${cell} is outside the grid`);
        changes.cells[i] = cell;
        changes.statuses[i] = code % 4;
      }
      for (const [name, values] of Object.entries(changes)) acc.mapChanges[robot][name].push(values);
    }
  },
  GOAL(r, t, acc, block) {
    const cells = t.grid.size * t.grid.size;
    for (let robot = 0; robot < t.robotCount; ++robot) {
      const count = r.count(r.varint('target count'), 2, 'target count');
      const next = tickReader(r, block);
      const changes = { ticks: new Int32Array(count), cells: new Int32Array(count) };
      for (let i = 0; i < count; ++i) {
        changes.ticks[i] = next('target tick');
        changes.cells[i] = r.varint('target cell');
        if (changes.cells[i] >= cells) r.corrupt(`target cell ${changes.cells[i]} is outside the grid`);
      }
      for (const [name, values] of Object.entries(changes)) acc.targets[robot][name].push(values);
    }
  },
  METR(r, t, acc, block) {
    const columns = [];
    for (let i = r.count(r.u32('column count'), 5, 'column count'); i > 0; --i) {
      const name = r.string('column name');
      const type = r.u8('column type');
      if (type > 1) r.corrupt(`column '${name}' has unknown type ${type}`);
      if (columns.some((column) => column.name === name)) r.corrupt(`column '${name}' appears twice`);
      columns.push({ name, type });
    }
    const signature = JSON.stringify(columns);
    if (block.index === 0) {
      acc.metricColumns = signature;
      for (const { name } of columns) acc.metrics[name] = new TypedParts(Float64Array);
    } else if (signature !== acc.metricColumns) {
      r.corrupt(`its columns ${signature} differ from those of block 0 ${acc.metricColumns}`);
    }
    const rows = r.count(r.u32('row count'), 8 * Math.max(columns.length, 1), 'row count');
    for (const { name, type } of columns) {
      const values = new Float64Array(rows);
      for (let i = 0; i < rows; ++i) values[i] = type === 0 ? r.f64(name) : r.u64(name);
      if (name === 'time_s') checkSampleTimes(r, block, values);
      acc.metrics[name].push(values);
    }
  },
};

/** The known section due at `position` (0 HEAD, 1 ARNA, then the blocks' sections) and its block (null for HEAD and ARNA); tag null after the last block. */
function expectedSection(trace, position) {
  if (position < HEADER_SECTIONS.length) return { tag: HEADER_SECTIONS[position], block: null };
  const index = Math.floor((position - HEADER_SECTIONS.length) / BLOCK_SECTIONS.length);
  if (index >= trace.blockCount) return { tag: null, block: null };
  return { tag: BLOCK_SECTIONS[(position - HEADER_SECTIONS.length) % BLOCK_SECTIONS.length], block: traceBlock(trace, index) };
}

function describeBlocks(trace) {
  return `${trace.blockCount} blocks of ${trace.blockLength} ticks cover ticks 0..${trace.endTick}`;
}

/**
 * Decodes trace bytes (a Uint8Array). Returns an object with the header (programVersion, seed,
 * configText, policy, linkK, endTick, blockLength, blockCount), the arena (halfExtent,
 * robotRadius, arenaSeed, walls, obstacles, robots, robotCount; the two seeds are BigInts, since
 * a seed may be any integer up to 2^63 - 1 and a Number holds integers exactly only up to 2^53), poses (poseTicks, poses frame-major
 * x/y/yaw), transmissions (txTicks, txSenders, txKinds, txReceivers with maskBytes bytes each,
 * bufferNames), per-robot initialLevels and levelChanges, grid and per-robot mapChanges and
 * targets, and metrics by column name: the whole run, the blocks' data appended in order.
 * `timings`, if given, receives per section tag the milliseconds spent inflating and parsing its
 * sections (summed over the blocks).
 */
export async function decodeTrace(bytes, timings = null) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length < MAGIC.length || MAGIC.some((b, i) => bytes[i] !== b)) {
    throw new TraceError('not an mcswarm trace (it does not start with the trace magic bytes)');
  }
  if (bytes.length < 16) throw new TraceError('truncated: the file ends inside its 16-byte preamble');
  const version = view.getUint32(8, true);
  if (version !== TRACE_FORMAT_VERSION) {
    const older = version === 1 ? ' (version 1 is the format before blocks, no longer read)' : '';
    throw new TraceError(`format version ${version}: this viewer reads version ${TRACE_FORMAT_VERSION} only${older}`);
  }
  const count = view.getUint32(12, true);
  const trace = { formatVersion: version };
  const acc = {};
  let position = 0; // how many known sections have been read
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
    if (!HEADER_SECTIONS.includes(tag) && !BLOCK_SECTIONS.includes(tag)) continue; // a later addition: skipped
    const expected = expectedSection(trace, position);
    if (tag !== expected.tag) {
      if (expected.tag === null) throw new TraceError(`section ${tag} comes after the last block (${describeBlocks(trace)})`);
      if (expected.block === null) throw new TraceError(`section ${tag} comes where section ${expected.tag} should be (a trace starts with HEAD and ARNA)`);
      throw new TraceError(`section ${tag} comes where section ${expected.tag} of ${describeBlock(expected.block)} should be (each block is ${BLOCK_SECTIONS.join(' ')}, in this order)`);
    }
    ++position;
    const label = expected.block === null ? tag : `${tag} of block ${expected.block.index}`;
    if (flags !== 0) throw new TraceError(`section ${label} has flags ${flags}, but version ${TRACE_FORMAT_VERSION} defines none`);
    if (rawSize > Math.min(2 ** 31, storedSize * 1032 + 64)) {
      throw new TraceError(`section ${label} is corrupt: it declares ${rawSize} bytes in ${storedSize} compressed bytes`);
    }
    const started = performance.now();
    const raw = await gunzip(stored, label);
    const inflated = performance.now();
    if (raw.length !== rawSize) throw new TraceError(`section ${label} is corrupt: it holds ${raw.length} bytes, not the ${rawSize} it declares`);
    const reader = new SectionReader(raw, label);
    if (expected.block === null) headerReaders[tag](reader, trace, acc);
    else blockReaders[tag](reader, trace, acc, expected.block);
    reader.end();
    if (timings) {
      const spent = (timings[tag] ??= { inflateMs: 0, parseMs: 0 });
      spent.inflateMs += inflated - started;
      spent.parseMs += performance.now() - inflated;
    }
  }
  if (at !== bytes.length) throw new TraceError(`corrupt: ${bytes.length - at} bytes after its last section (byte ${at})`);
  const missing = expectedSection(trace, position);
  if (missing.block !== null) throw new TraceError(`incomplete: it ends before section ${missing.tag} of ${describeBlock(missing.block)} (${describeBlocks(trace)})`);
  if (missing.tag !== null) throw new TraceError(`incomplete: it has no ${missing.tag} section`);
  for (const name of ['poseTicks', 'poses', 'txTicks', 'txSenders', 'txKinds', 'txReceivers']) trace[name] = acc[name].join();
  trace.levelChanges = joinEvents(acc.levelChanges);
  trace.mapChanges = joinEvents(acc.mapChanges);
  trace.targets = joinEvents(acc.targets);
  trace.metrics = Object.fromEntries(Object.entries(acc.metrics).map(([name, parts]) => [name, parts.join()]));
  return trace;
}
