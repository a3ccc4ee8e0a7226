// The JavaScript decoder agrees with the reference reader (tools/read_trace.py) on a real trace,
// and refuses damaged files with a TraceError that says what is wrong.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { decodeTrace, TraceError } from '../../js/trace_decoder.js';
import { levelAt, targetAt, metricAt, transmissionRange, delivered, tickAt } from '../../js/timeline.js';
import { expectedAt, fixtureBytes } from './fixtures.mjs';

const trace = await decodeTrace(fixtureBytes());

test('header and arena', () => {
  assert.equal(trace.formatVersion, 1);
  assert.equal(trace.policy, 'mixed');
  assert.equal(trace.linkK, 1);
  assert.equal(trace.seed, 3);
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
  await assert.rejects(decodeTrace(withU32(bytes, 8, 2)), (e) => e instanceof TraceError && /format version 2: this viewer reads version 1 only/.test(e.message));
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
