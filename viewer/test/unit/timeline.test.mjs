// Time mapping, look-ups, pose interpolation, the playback clock and the URL fragment.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { decodeTrace } from '../../js/trace_decoder.js';
import {
  PlaybackClock, formatFragment, interpolateAngle, lastAtOrBefore, firstAtOrAfter, parseFragment, poseAt, sampleIndexAt, tickAt,
} from '../../js/timeline.js';
import { fixtureBytes } from './fixtures.mjs';

const trace = await decodeTrace(fixtureBytes());

test('seconds to ticks', () => {
  assert.equal(tickAt(0), 0);
  assert.equal(tickAt(600), 60000);
  assert.equal(tickAt(12.34), 1234);
  assert.equal(tickAt(0.004), 0);
  assert.equal(tickAt(0.006), 1);
});

test('binary searches', () => {
  const ticks = new Int32Array([0, 10, 10, 20, 40]);
  assert.equal(lastAtOrBefore(ticks, -1), -1);
  assert.equal(lastAtOrBefore(ticks, 0), 0);
  assert.equal(lastAtOrBefore(ticks, 10), 2);
  assert.equal(lastAtOrBefore(ticks, 39), 3);
  assert.equal(lastAtOrBefore(ticks, 100), 4);
  assert.equal(firstAtOrAfter(ticks, 10), 1);
  assert.equal(firstAtOrAfter(ticks, 11), 3);
  assert.equal(firstAtOrAfter(ticks, 41), 5);
});

test('angles interpolate the shorter way round', () => {
  assert.equal(interpolateAngle(0, 1, 0.5), 0.5);
  const a = 3.0;
  const b = -3.0; // 0.28 rad apart across +-pi
  const mid = interpolateAngle(a, b, 0.5);
  assert.ok(Math.abs(Math.cos(mid) - Math.cos(Math.PI)) < 1e-3, `mid ${mid}`);
  assert.equal(interpolateAngle(a, b, 0), a);
});

test('poses are exact at recorded frames and linear between them', () => {
  const n = trace.robotCount;
  const f = 100; // tick 1000
  assert.equal(trace.poseTicks[f], 1000);
  const at = (frame, robot) => (frame * n + robot) * 3;
  for (let r = 0; r < n; ++r) {
    const exact = poseAt(trace, r, 10);
    assert.equal(exact.x, trace.poses[at(f, r)]);
    assert.equal(exact.y, trace.poses[at(f, r) + 1]);
    assert.equal(exact.yaw, trace.poses[at(f, r) + 2]);
    const mid = poseAt(trace, r, 10.05);
    assert.ok(Math.abs(mid.x - (trace.poses[at(f, r)] + trace.poses[at(f + 1, r)]) / 2) < 1e-12);
    assert.ok(Math.abs(mid.y - (trace.poses[at(f, r) + 1] + trace.poses[at(f + 1, r) + 1]) / 2) < 1e-12);
  }
  const last = trace.poseTicks.length - 1;
  assert.equal(poseAt(trace, 0, 1e9).x, trace.poses[at(last, 0)]);
  assert.equal(poseAt(trace, 0, -5).x, trace.poses[at(0, 0)]);
});

test('the sample in force is the latest at or before the time', () => {
  assert.equal(sampleIndexAt(trace, 0.99), -1);
  assert.equal(sampleIndexAt(trace, 1), 0);
  assert.equal(sampleIndexAt(trace, 20.5), 19);
  assert.equal(sampleIndexAt(trace, 30), 29);
});

test('the playback clock runs at its speed and stops at the end', () => {
  const clock = new PlaybackClock(1200);
  clock.advance(1000);
  assert.equal(clock.time, 0, 'paused: no change');
  clock.togglePlay();
  clock.speed = 100;
  clock.advance(1000);
  assert.equal(clock.time, 100);
  clock.advance(16.7);
  assert.ok(Math.abs(clock.time - 101.67) < 1e-9);
  clock.seek(1199);
  clock.advance(1000);
  assert.equal(clock.time, 1200);
  assert.equal(clock.playing, false);
  clock.togglePlay(); // at the end, play starts again from 0
  assert.equal(clock.time, 0);
  clock.seek(600);
  clock.step(1);
  assert.equal(clock.time, 600.01);
  clock.step(-100);
  assert.equal(clock.time, 599.01);
  clock.seek(-3);
  assert.equal(clock.time, 0);
});

test('the URL fragment keeps time, robot, map and speed', () => {
  const view = { time: 612.5, robot: 3, map: 'robot', speed: 20 };
  const hash = formatFragment(view);
  assert.equal(hash, '#t=612.50&robot=3&map=robot&speed=20');
  assert.deepEqual(parseFragment(hash), view);
  assert.deepEqual(parseFragment('#t=abc&robot=-1&map=x&speed=3'), {});
  assert.deepEqual(parseFragment(''), {});
  assert.equal(formatFragment({ time: 1, robot: null, map: 'union', speed: 1 }), '#t=1.00&map=union');
});
