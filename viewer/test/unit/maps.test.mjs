// The map index gives each robot's map at any tick as a full replay of its changes would, and the
// union follows its rule (Free over Occupied over Frontier over Unknown).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { decodeTrace } from '../../js/trace_decoder.js';
import { CHECKPOINT_TICKS, FREE, FRONTIER, MapIndex, OCCUPIED, UNKNOWN } from '../../js/maps.js';
import { expectedAt, fixtureBytes } from './fixtures.mjs';

const trace = await decodeTrace(fixtureBytes());
const index = new MapIndex(trace);
const cells = trace.grid.size ** 2;

function replay(robot, tick) {
  const map = new Uint8Array(cells);
  const { ticks, cells: at, statuses } = trace.mapChanges[robot];
  for (let i = 0; i < ticks.length && ticks[i] <= tick; ++i) map[at[i]] = statuses[i];
  return map;
}

test('maps at any tick, across checkpoints, equal a full replay', () => {
  const out = new Uint8Array(cells);
  for (const tick of [0, 1, CHECKPOINT_TICKS - 1, CHECKPOINT_TICKS, CHECKPOINT_TICKS + 1, 1234, 2999, 3000]) {
    for (let r = 0; r < trace.robotCount; ++r) assert.deepEqual(index.mapAt(r, tick, out), replay(r, tick), `robot ${r} tick ${tick}`);
  }
});

test('maps equal the reference reader at 12.34 s and 30 s', () => {
  const out = new Uint8Array(cells);
  for (const seconds of [12.34, 30]) {
    const expected = expectedAt(seconds);
    for (let r = 0; r < trace.robotCount; ++r) assert.equal(index.mapAt(r, expected.tick, out).join(''), expected.maps[r]);
    assert.equal(index.unionAt(expected.tick, out, new Uint8Array(cells)).join(''), expected.union_map);
  }
});

test('the union rule', () => {
  const fake = {
    endTick: 10,
    robotCount: 3,
    grid: { size: 2, cellSize: 0.1, offset: 0 },
    mapChanges: [
      { ticks: new Int32Array([1, 1, 1]), cells: new Int32Array([0, 1, 2]), statuses: new Uint8Array([FREE, OCCUPIED, FRONTIER]) },
      { ticks: new Int32Array([2, 2]), cells: new Int32Array([0, 1]), statuses: new Uint8Array([OCCUPIED, FRONTIER]) },
      { ticks: new Int32Array([3]), cells: new Int32Array([1]), statuses: new Uint8Array([FREE]) },
    ],
  };
  const union = new MapIndex(fake);
  const out = new Uint8Array(4);
  assert.deepEqual([...union.unionAt(2, out, new Uint8Array(4))], [FREE, OCCUPIED, FRONTIER, UNKNOWN]);
  assert.deepEqual([...union.unionAt(3, out, new Uint8Array(4))], [FREE, FREE, FRONTIER, UNKNOWN]);
});
