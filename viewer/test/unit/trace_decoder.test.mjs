// The JavaScript decoder agrees with the reference reader (tools/read_trace.py) on a real trace
// (format 2: three blocks of 1000 ticks), and refuses damaged files (truncated, flipped bytes,
// other versions, blocks missing, out of order or with wrong ranges, levels that do not continue)
// with a TraceError that says what is wrong, never another exception.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { decodeTrace, TraceError } from '../../js/trace_decoder.js';
import { levelAt, targetAt, metricAt, transmissionRange, delivered, tickAt } from '../../js/timeline.js';
import { atBlock, expectedAt, fixtureBytes, joinSections, rawOf, splitSections, withRaw } from './fixtures.mjs';

const trace = await decodeTrace(fixtureBytes());

test('header and arena', () => {
  assert.equal(trace.formatVersion, 2);
  assert.equal(trace.blockLength, 1000);
  assert.equal(trace.blockCount, 3);
  assert.equal(trace.policy, 'mixed');
  assert.equal(trace.linkK, 1);
  assert.equal(trace.seed, 3n);
  assert.equal(trace.endTick, 3000);
  assert.equal(trace.robotCount, 10);
  assert.match(trace.configText, /\[experiment\]/);
  const expected = expectedAt(20);
  assert.equal(trace.halfExtent, expected.half_extent);
  assert.equal(trace.robotRadius, expected.robot_radius);
  assert.equal(trace.obstacles.length, expected.obstacles.length);
  assert.deepEqual(trace.grid, { size: expected.grid.size, cellSize: expected.grid.cell_size, offset: expected.grid.offset });
  assert.deepEqual(trace.bufferNames, ['position', 'coverage']);
});

test('the blocks are appended into one run', () => {
  assert.deepEqual([...trace.poseTicks], Array.from({ length: 301 }, (_, f) => 10 * f));
  assert.equal(trace.poses.length, 301 * 3 * trace.robotCount);
  assert.deepEqual([...trace.txTicks], Array.from({ length: 3000 }, (_, i) => i + 1));
  assert.deepEqual([...trace.metrics.time_s], Array.from({ length: 30 }, (_, i) => i + 1));
  for (let r = 0; r < trace.robotCount; ++r) {
    for (const events of [trace.levelChanges[r], trace.mapChanges[r], trace.targets[r]]) {
      for (let i = 1; i < events.ticks.length; ++i) assert.ok(events.ticks[i] >= events.ticks[i - 1], `robot ${r}: ticks in order`);
    }
    assert.equal(trace.targets[r].ticks[0], 0, `robot ${r}: the start cell at tick 0`);
  }
  // The fixture has events on both sides of the block boundaries.
  const mapTicks = trace.mapChanges.flatMap((events) => [...events.ticks]);
  assert.ok(mapTicks.some((t) => t > 1000 && t <= 2000) && mapTicks.some((t) => t > 2000));
});

for (const seconds of [12.34, 20, 30]) {
  test(`state at ${seconds} s equals the reference reader's`, () => {
    const expected = expectedAt(seconds);
    const tick = tickAt(seconds);
    assert.equal(tick, expected.tick);
    const frame = trace.poseTicks.indexOf(expected.pose_tick);
    assert.ok(frame >= 0);
    for (let r = 0; r < trace.robotCount; ++r) {
      const i = (frame * trace.robotCount + r) * 3;
      assert.deepEqual([trace.poses[i], trace.poses[i + 1], trace.poses[i + 2]], expected.poses[r], `pose of robot ${r}`);
      assert.equal(levelAt(trace, r, tick), expected.levels[r], `level of robot ${r}`);
      assert.equal(targetAt(trace, r, tick), expected.targets[r], `target of robot ${r}`);
    }
    for (const [name, value] of Object.entries(expected.metrics)) assert.equal(metricAt(trace, name, seconds), value, name);
    const [first, end] = transmissionRange(trace, tick, trace.robotCount);
    const shown = [];
    for (let i = first; i < end; ++i) {
      const receivers = [];
      for (let r = 0; r < trace.robotCount; ++r) if (delivered(trace, i, r)) receivers.push(r);
      shown.push({ tick: trace.txTicks[i], sender: trace.txSenders[i], kind: trace.txKinds[i], receivers });
    }
    assert.deepEqual(shown, expected.transmissions);
  });
}

function withU32(bytes, offset, value) {
  const copy = bytes.slice();
  new DataView(copy.buffer).setUint32(offset, value, true);
  return copy;
}

test('other format versions are refused by name', async () => {
  const bytes = fixtureBytes();
  await assert.rejects(decodeTrace(withU32(bytes, 8, 1)), (e) => e instanceof TraceError && /format version 1: this viewer reads version 2 only \(version 1 is the format before blocks/.test(e.message));
  await assert.rejects(decodeTrace(withU32(bytes, 8, 3)), (e) => e instanceof TraceError && /format version 3: this viewer reads version 2 only/.test(e.message));
  await assert.rejects(decodeTrace(withU32(bytes, 8, 0)), /format version 0/);
});

test('not a trace', async () => {
  await assert.rejects(decodeTrace(new TextEncoder().encode('time_s,coverage\n')), /not an mcswarm trace/);
});

test('truncated files say so', async () => {
  const bytes = fixtureBytes();
  for (const length of [8, 15, 16, 30, 1000, bytes.length - 1]) {
    await assert.rejects(decodeTrace(bytes.subarray(0, length)), (e) => e instanceof TraceError && /truncated|not an mcswarm trace/.test(e.message), `length ${length}`);
  }
});

test('corrupted gzip data is caught', async () => {
  const bytes = fixtureBytes();
  for (const at of [200, 5000, 40000, bytes.length - 5]) {
    const damaged = bytes.slice();
    damaged[at] ^= 0x5a;
    await assert.rejects(decodeTrace(damaged), (e) => e instanceof TraceError && /corrupt/.test(e.message), `byte ${at}`);
  }
});

test('every truncation and flipped byte is a TraceError or changes nothing', async () => {
  const bytes = fixtureBytes();
  const step = Math.max(1, Math.floor(bytes.length / 150));
  for (let length = 0; length < bytes.length; length += step) {
    await assert.rejects(decodeTrace(bytes.subarray(0, length)), TraceError, `length ${length}`);
  }
  for (let at = 16; at < bytes.length; at += step) {
    const damaged = bytes.slice();
    damaged[at] ^= 0x5a;
    let same;
    try {
      same = await decodeTrace(damaged);
    } catch (error) {
      assert.ok(error instanceof TraceError, `byte ${at}: ${error}`);
      continue;
    }
    assert.deepEqual(same.poses, trace.poses, `byte ${at} changed the poses silently`);
    assert.deepEqual(same.metrics, trace.metrics, `byte ${at} changed the metrics silently`);
  }
});

const sections = splitSections(fixtureBytes());
const head = sections.slice(0, 2);
const blocks = [0, 1, 2].map((b) => sections.slice(atBlock(b, 'BLCK'), atBlock(b + 1, 'BLCK')));
const joined = (...parts) => joinSections(parts.flat());

async function refused(bytes, pattern) {
  await assert.rejects(decodeTrace(bytes), (e) => e instanceof TraceError && pattern.test(e.message) ? true : assert.fail(`${e.message} does not match ${pattern}`));
}

test('taking the fixture apart and together again gives the same bytes', () => {
  assert.deepEqual(joinSections(sections), fixtureBytes());
  assert.deepEqual(sections.map((s) => s.tag), ['HEAD', 'ARNA', ...Array(3).fill(['BLCK', 'POSE', 'SLOT', 'CRIT', 'MAPS', 'GOAL', 'METR']).flat()]);
});

test('blocks missing, out of order, with wrong ranges or incomplete are refused', async () => {
  await refused(joined(head, blocks[0], blocks[2]),
    /BLCK of block 1 is corrupt: it covers ticks 2000\.\.3000, but block 1 must cover ticks 1000\.\.2000 .*start of block 2, so blocks are missing or out of order/);
  await refused(joined(head, blocks[1], blocks[0], blocks[2]), /block 0 must cover ticks 0\.\.1000 .*start of block 1, so blocks are missing or out of order/);
  await refused(joined(head, blocks[0], blocks[1]), /incomplete: it ends before section BLCK of block 2 \(ticks 2000\.\.3000\) \(3 blocks of 1000 ticks cover ticks 0\.\.3000\)/);
  await refused(joined(head, ...blocks, blocks[2]), /section BLCK comes after the last block/);
  await refused(joined(head.slice(1), ...blocks), /section ARNA comes where section HEAD should be/);
  await refused(joined(head, blocks[0].slice(1), blocks[1], blocks[2]), /section POSE comes where section BLCK of block 0/);
  await refused(joined(head, blocks[0], blocks[1].slice(0, 3), blocks[1].slice(4), blocks[2]), /section MAPS comes where section CRIT of block 1/);
  await refused(joined(head, blocks[0], [...blocks[1].slice(0, 4), blocks[1][5], blocks[1][4], blocks[1][6]], blocks[2]), /section GOAL comes where section MAPS of block 1/);
  const range = new Uint8Array(16);
  new DataView(range.buffer).setBigUint64(0, 1000n, true);
  new DataView(range.buffer).setBigUint64(8, 1999n, true);
  await refused(joined(head, blocks[0], [withRaw(blocks[1][0], range), ...blocks[1].slice(1)], blocks[2]), /covers ticks 1000\.\.1999, but block 1 must cover ticks 1000\.\.2000/);
});

test('a section of a later addition is skipped, between blocks as anywhere', async () => {
  const extra = withRaw({ tag: 'XTRA', flags: 0, stored: new Uint8Array(), rawSize: 0 }, new TextEncoder().encode('later'));
  const same = await decodeTrace(joined(head, [extra], blocks[0], [extra], blocks[1], blocks[2], [extra]));
  assert.deepEqual(same, trace);
});

/** The fixture with section `index`'s raw bytes changed by `change` (a function of a copy). */
function damagedAt(index, change) {
  const raw = rawOf(sections[index]);
  change(raw, new DataView(raw.buffer, raw.byteOffset, raw.byteLength));
  const copy = sections.slice();
  copy[index] = withRaw(sections[index], raw);
  return joinSections(copy);
}

test('seeds beyond 2^53 are read exactly', async () => {
  // experiment.seed takes any integer up to 2^63 - 1; HEAD has it after the program version
  // (u32 length + bytes), ARNA after the half extent and the robot radius.
  const seed = 2n ** 63n - 25n;
  const atSeed = (view) => 4 + view.getUint32(0, true);
  const damaged = splitSections(damagedAt(0, (raw, view) => view.setBigUint64(atSeed(view), seed, true)));
  damaged[1] = withRaw(damaged[1], (() => {
    const raw = rawOf(damaged[1]);
    new DataView(raw.buffer, raw.byteOffset, raw.byteLength).setBigUint64(16, seed, true);
    return raw;
  })());
  const big = await decodeTrace(joinSections(damaged));
  assert.equal(big.seed, seed);
  assert.equal(big.arenaSeed, seed);
  assert.equal(big.robotCount, trace.robotCount);
});

test('block contents must fit their block', async () => {
  const level = rawOf(sections[atBlock(2, 'CRIT')])[0];
  const names = ['LO', 'HI'];
  await refused(damagedAt(atBlock(2, 'CRIT'), (raw) => { raw[0] = 1 - level; }),
    new RegExp(`section CRIT of block 2 is corrupt: robot 0 starts the block at level ${names[1 - level]}, but its changes up to tick 2000 reached ${names[level]}`));
  // POSE: u32 N, u32 F, then the frame ticks' differences from the block's start (10, 10, ...).
  await refused(damagedAt(atBlock(1, 'POSE'), (raw) => { raw[8] = 0; }), /POSE of block 1 is corrupt: frame tick 1000 is the block's start tick/);
  await refused(damagedAt(atBlock(1, 'POSE'), (raw) => { raw[8] = 0x7f; }), /POSE of block 1 is corrupt: frame tick 2\d+ goes past the block's end tick 2000/);
  const blockLength = (value) => (raw, view) => view.setBigUint64(raw.length - 8, BigInt(value), true);
  await refused(damagedAt(0, blockLength(0)), /HEAD is corrupt: the block length is 0 ticks/);
  await refused(damagedAt(0, blockLength(2000)), /block 0 must cover ticks 0\.\.2000/);
  await refused(damagedAt(0, (raw, view) => view.setBigUint64(raw.length - 16, 2500n, true)), /BLCK of block 2 is corrupt: it covers ticks 2000\.\.3000, but block 2 must cover ticks 2000\.\.2500/);
  await refused(damagedAt(atBlock(2, 'MAPS'), (raw, view) => view.setInt32(12, view.getInt32(12, true) + 1, true)), /MAPS of block 2 is corrupt: its grid .* differs from that of block 0/);
  await refused(damagedAt(atBlock(1, 'SLOT'), (raw) => { raw[4 + 4] ^= 1; }), /SLOT of block 1 is corrupt: its buffer names .* differ from those of block 0/);
  const firstSampleTime = (seconds) => (raw, view) => {
    let at = 4;
    for (let c = view.getUint32(0, true); c > 0; --c) at += 4 + view.getUint32(at, true) + 1;
    view.setFloat64(at + 4, seconds, true); // after the row count: the first value of time_s
  };
  await refused(damagedAt(atBlock(1, 'METR'), firstSampleTime(10)), /METR of block 1 is corrupt: the sample at time_s 10 \(tick 1000\) is outside block 1 \(ticks 1000\.\.2000\)/);
  await refused(damagedAt(atBlock(1, 'METR'), firstSampleTime(12)), /the sample at time_s 12 follows the one at 12/);
});
