// The robots' maps at any tick, from their change events.
//
// Replaying a robot's changes from the start for every frame would cost up to ~10^4 events per
// robot; instead the index keeps a snapshot of every map every CHECKPOINT_TICKS ticks, and a map
// at tick k is the snapshot before k plus the few changes since. The union of all maps shows, per
// cell, Free if any robot has it Free, else Occupied if any has, else Frontier, else Unknown
// (coverage_union counts the same Free cells).

import { lastAtOrBefore } from './timeline.js';

export const UNKNOWN = 0;
export const FRONTIER = 1;
export const FREE = 2;
export const OCCUPIED = 3;
export const CHECKPOINT_TICKS = 1000;

/** Union rank of a status: the union shows the highest of the robots' statuses. */
const UNION_RANK = new Uint8Array([0, 1, 3, 2]);
const RANKED_STATUS = new Uint8Array([UNKNOWN, FRONTIER, OCCUPIED, FREE]);

export class MapIndex {
  constructor(trace) {
    this.trace = trace;
    this.cells = trace.grid.size * trace.grid.size;
    const checkpoints = Math.floor(trace.endTick / CHECKPOINT_TICKS) + 1;
    // snapshots[robot][c]: the map after tick c * CHECKPOINT_TICKS - 1 (before any change of that tick)
    this.snapshots = [];
    this.firstEvent = [];
    for (let robot = 0; robot < trace.robotCount; ++robot) {
      const { ticks, cells, statuses } = trace.mapChanges[robot];
      const snapshots = new Uint8Array(checkpoints * this.cells);
      const firstEvent = new Int32Array(checkpoints);
      const map = new Uint8Array(this.cells);
      let next = 0;
      for (let c = 0; c < checkpoints; ++c) {
        const start = c * CHECKPOINT_TICKS;
        while (next < ticks.length && ticks[next] < start) {
          map[cells[next]] = statuses[next];
          ++next;
        }
        snapshots.set(map, c * this.cells);
        firstEvent[c] = next;
      }
      this.snapshots.push(snapshots);
      this.firstEvent.push(firstEvent);
    }
  }

  /** Writes the map of `robot` after tick `tick` into `out` (a Uint8Array of grid cells). */
  mapAt(robot, tick, out) {
    const c = Math.min(Math.max(0, Math.floor(tick / CHECKPOINT_TICKS)), this.firstEvent[robot].length - 1);
    out.set(this.snapshots[robot].subarray(c * this.cells, (c + 1) * this.cells));
    const { ticks, cells, statuses } = this.trace.mapChanges[robot];
    const end = lastAtOrBefore(ticks, tick) + 1;
    for (let i = this.firstEvent[robot][c]; i < end; ++i) out[cells[i]] = statuses[i];
    return out;
  }

  /** Writes the union of all maps after tick `tick` into `out`; `scratch` is a second buffer. */
  unionAt(tick, out, scratch) {
    out.fill(0);
    for (let robot = 0; robot < this.trace.robotCount; ++robot) {
      this.mapAt(robot, tick, scratch);
      for (let i = 0; i < this.cells; ++i) {
        const rank = UNION_RANK[scratch[i]];
        if (rank > out[i]) out[i] = rank;
      }
    }
    for (let i = 0; i < this.cells; ++i) out[i] = RANKED_STATUS[out[i]];
    return out;
  }
}
