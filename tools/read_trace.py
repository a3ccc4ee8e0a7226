#!/usr/bin/python3
"""The reference reader of mcswarm trace files (docs/trace-format.md), standard library only.

It is deliberately independent of the C++ reader and of the viewer's JavaScript decoder: the tests
use it to check both against the documented format. Import it (`read_trace(path)` returns a Trace)
or run it:

    read_trace.py run.trace                 summary: header, sections, counts
    read_trace.py run.trace --at 600        JSON of the state at t = 600 s (poses, levels, targets,
                                            maps, metrics, the latest round of transmissions)

A file that is not a valid trace raises TraceError (exit status 2) with a message naming the
section and what is wrong.
"""

import argparse
import array
import bisect
import itertools
import json
import operator
import struct
import sys
import zlib

FORMAT_VERSION = 1
MAGIC = b"\x89MCSTRC\n"
SECTIONS = ["HEAD", "ARNA", "POSE", "SLOT", "CRIT", "MAPS", "GOAL", "METR"]
TICKS_PER_SECOND = 100
UNKNOWN, FRONTIER, FREE, OCCUPIED = 0, 1, 2, 3
STATUS_NAMES = ["Unknown", "Frontier", "Free", "Occupied"]


class TraceError(Exception):
    """The file is not a trace this reader can read; the message says why."""


class Reader:
    """Little-endian values from one section's bytes, with bounds checks."""

    def __init__(self, data, section):
        self.data = data
        self.section = section
        self.at = 0

    def corrupt(self, what):
        raise TraceError(f"section {self.section} is corrupt: {what}")

    def take(self, n, what):
        if n > len(self.data) - self.at:
            self.corrupt(f"{what} at byte {self.at} needs {n} bytes, but the section has only {len(self.data) - self.at} more")
        out = self.data[self.at:self.at + n]
        self.at += n
        return out

    def fixed(self, fmt, what):
        return struct.unpack("<" + fmt, self.take(struct.calcsize("<" + fmt), what))[0]

    def u8(self, what): return self.fixed("B", what)
    def u16(self, what): return self.fixed("H", what)
    def u32(self, what): return self.fixed("I", what)
    def u64(self, what): return self.fixed("Q", what)
    def i32(self, what): return self.fixed("i", what)
    def f64(self, what): return self.fixed("d", what)

    def varint(self, what):
        value, shift = 0, 0
        while True:
            byte = self.u8(what)
            value |= (byte & 0x7F) << shift
            if not byte & 0x80:
                break
            shift += 7
            if shift > 63:
                self.corrupt(f"{what} at byte {self.at} is longer than 10 bytes")
        if value >= 1 << 64:
            self.corrupt(f"{what} does not fit 64 bits")
        return value

    def string(self, what):
        return self.take(self.u32(what), what).decode("utf-8", errors="replace")

    def count(self, n, min_bytes, what):
        if n > (len(self.data) - self.at) // max(min_bytes, 1):
            self.corrupt(f"{what} {n} at byte {self.at} is more than the rest of the section can hold")
        return n

    def end(self):
        if self.at != len(self.data):
            self.corrupt(f"{len(self.data) - self.at} unexpected bytes after the end of its data")


class Ticks:
    """Event ticks stored as differences, which must not pass the trace's end tick."""

    def __init__(self, reader, end):
        self.reader, self.end, self.tick = reader, end, 0

    def next(self, what):
        self.tick += self.reader.varint(what)
        if self.tick > self.end:
            self.reader.corrupt(f"{what} goes past the end tick {self.end}")
        return self.tick


class Trace:
    """Everything in a trace, as plain Python values (see docs/trace-format.md for each field)."""

    def robot_count(self):
        return len(self.robots)

    def frame_at(self, tick):
        """Index of the last pose frame at or before `tick`."""
        return max(0, bisect.bisect_right(self.pose_ticks, tick) - 1)

    def pose(self, frame, robot):
        """(x, y, yaw) of `robot` in pose frame `frame`."""
        return tuple(self.pose_values[(3 * robot + c) * len(self.pose_ticks) + frame] for c in range(3))

    def level_at(self, robot, tick):
        level = self.initial_levels[robot]
        for change in self.criticality_changes[robot]:
            if change["tick"] > tick:
                break
            level = change["level"]
        return level

    def target_at(self, robot, tick):
        cell = None
        for change in self.target_changes[robot]:
            if change[0] > tick:
                break
            cell = change[1]
        return cell

    def map_at(self, robot, tick):
        """The robot's map after tick `tick`: a list of statuses by linear cell index cx * size + cy."""
        cells = [UNKNOWN] * (self.grid["size"] ** 2)
        for change_tick, cell, status in self.map_changes[robot]:
            if change_tick > tick:
                break
            cells[cell] = status
        return cells

    def union_map_at(self, tick):
        """Per cell: Free if any robot has it Free, else Occupied if any has, else Frontier if any
        has, else Unknown (the viewer's "union of all maps")."""
        rank = {UNKNOWN: 0, FRONTIER: 1, OCCUPIED: 2, FREE: 3}
        maps = [self.map_at(r, tick) for r in range(self.robot_count())]
        return [max(column, key=rank.__getitem__) for column in zip(*maps)]

    def metrics_at(self, tick):
        """The per-second sample in force at `tick` (the latest at or before it), or None."""
        times = self.metrics.get("time_s", [])
        index = bisect.bisect_right(times, tick / TICKS_PER_SECOND) - 1
        if index < 0:
            return None
        return {name: values[index] for name, values in self.metrics.items()}


def _read_box(r):
    return {"id": r.string("box id"), "centre": [r.f64("x"), r.f64("y")], "size": [r.f64("sx"), r.f64("sy")],
            "yaw_deg": r.i32("yaw")}


def _head(r, t):
    t.program_version = r.string("program version")
    t.seed = r.u64("seed")
    t.config_text = r.string("config text")
    t.policy = r.string("policy")
    t.link_k = r.f64("link k")
    t.end_tick = r.u64("end tick")
    if t.end_tick > 2**31 - 1:
        r.corrupt(f"end tick {t.end_tick} is out of range")


def _arena(r, t):
    t.half_extent = r.f64("half extent")
    t.robot_radius = r.f64("robot radius")
    t.arena_seed = r.u64("arena seed")
    t.walls = [_read_box(r) for _ in range(r.count(r.u32("wall count"), 44, "wall count"))]
    t.obstacles = []
    for i in range(r.count(r.u32("obstacle count"), 29, "obstacle count")):
        kind = r.u8("obstacle kind")
        if kind == 0:
            t.obstacles.append(dict(kind="box", **_read_box(r)))
        elif kind == 1:
            t.obstacles.append({"kind": "cylinder", "id": r.string("cylinder id"),
                                "centre": [r.f64("x"), r.f64("y")], "radius": r.f64("radius")})
        else:
            r.corrupt(f"obstacle {i} has unknown kind {kind}")
    t.robots = []
    for i in range(r.count(r.u32("robot count"), 22, "robot count")):
        robot_id = r.u16("robot id")
        if robot_id != i:
            r.corrupt(f"robot {i} has id {robot_id}")
        t.robots.append({"id": robot_id, "position": [r.f64("x"), r.f64("y")], "yaw_deg": r.i32("yaw")})
    if not t.robots:
        r.corrupt("the arena has no robots")


def _poses(r, t):
    robots = t.robot_count()
    if r.u32("robot count") != robots:
        r.corrupt(f"its robot count differs from the arena's ({robots})")
    frames = r.count(r.u32("frame count"), 1 + 24 * robots, "frame count")
    ticks = Ticks(r, t.end_tick)
    t.pose_ticks = [ticks.next("frame tick") for _ in range(frames)]
    values = 3 * robots * frames
    planes = r.take(8 * values, "pose planes")
    interleaved = bytearray(8 * values)  # the deltas, 8 bytes each, series after series
    for b in range(8):
        interleaved[b::8] = planes[b * values:(b + 1) * values]
    deltas = array.array("Q", bytes(interleaved))
    if sys.byteorder != "little":
        deltas.byteswap()
    bits = array.array("Q")
    for s in range(3 * robots):
        bits.extend(itertools.accumulate(deltas[s * frames:(s + 1) * frames], operator.xor))
    t.pose_values = array.array("d", bits.tobytes())  # series-major: (3 robot + component) * frames + frame


def _slots(r, t):
    t.buffer_names = [r.string("buffer name") for _ in range(r.count(r.u32("buffer count"), 4, "buffer count"))]
    ticks = r.u64("tick count")
    if ticks != t.end_tick:
        r.corrupt(f"it covers {ticks} ticks, but the trace ends at tick {t.end_tick}")
    robots = t.robot_count()
    mask_bytes = (robots + 7) // 8
    ticks_of = []  # the tick of every transmission, from the per-tick frame counts
    for tick in range(1, ticks + 1):
        frames = r.count(r.varint("frames in a tick"), 2 + mask_bytes, "frames in tick")
        if frames > robots:
            r.corrupt(f"tick {tick} has {frames} frames, more than the {robots} robots")
        ticks_of.extend([tick] * frames)
    total = r.count(len(ticks_of), 2 + mask_bytes, "transmission count")
    senders = [r.varint("sender") for _ in range(total)]
    kinds = list(r.take(total, "frame kinds"))
    masks = r.take(total * mask_bytes, "receivers")
    t.transmissions = []  # (tick, sender, kind, receivers as an int bit set)
    for i, (tick, sender, kind) in enumerate(zip(ticks_of, senders, kinds)):
        if sender >= robots:
            r.corrupt(f"tick {tick}: sender {sender} is not a robot")
        if kind > len(t.buffer_names):
            r.corrupt(f"tick {tick}: frame kind {kind} names no buffer")
        receivers = int.from_bytes(masks[i * mask_bytes:(i + 1) * mask_bytes], "little")
        if receivers >> robots:
            r.corrupt(f"tick {tick}: a receiver bit beyond the last robot is set")
        if receivers >> sender & 1:
            r.corrupt(f"tick {tick}: robot {sender} received its own frame")
        t.transmissions.append((tick, sender, kind, receivers))


def _levels(r, t):
    t.initial_levels, t.criticality_changes = [], []
    for _ in range(t.robot_count()):
        level = r.u8("initial level")
        if level > 1:
            r.corrupt(f"initial level {level} is neither LO nor HI")
        t.initial_levels.append(level)
        ticks, changes = Ticks(r, t.end_tick), []
        for _ in range(r.count(r.varint("change count"), 4, "change count")):
            change = {"tick": ticks.next("change tick"), "level": r.u8("level"),
                      "busy": r.varint("busy"), "failed": r.varint("failed")}
            if change["level"] > 1:
                r.corrupt(f"level {change['level']} is neither LO nor HI")
            changes.append(change)
        t.criticality_changes.append(changes)


def _maps(r, t):
    t.grid = {"size": r.u32("grid size"), "cell_size": r.f64("cell size"), "offset": r.i32("grid offset")}
    cells = t.grid["size"] ** 2
    if not 0 < t.grid["size"] <= 4096:
        r.corrupt(f"grid size {t.grid['size']} is out of range")
    t.map_changes = []
    for _ in range(t.robot_count()):
        ticks, changes = Ticks(r, t.end_tick), []
        for _ in range(r.count(r.varint("change count"), 2, "change count")):
            tick = ticks.next("change tick")
            code = r.varint("cell and status")
            if code // 4 >= cells:
                r.corrupt(f"cell {code // 4} is outside the grid")
            changes.append((tick, code // 4, code % 4))
        t.map_changes.append(changes)


def _goals(r, t):
    cells = t.grid["size"] ** 2
    t.target_changes = []
    for _ in range(t.robot_count()):
        ticks, changes = Ticks(r, t.end_tick), []
        for _ in range(r.count(r.varint("target count"), 2, "target count")):
            tick = ticks.next("target tick")
            cell = r.varint("target cell")
            if cell >= cells:
                r.corrupt(f"target cell {cell} is outside the grid")
            changes.append((tick, cell))
        t.target_changes.append(changes)


def _metrics(r, t):
    columns = []
    for _ in range(r.count(r.u32("column count"), 5, "column count")):
        name = r.string("column name")
        kind = r.u8("column type")
        if kind not in (0, 1):
            r.corrupt(f"column '{name}' has unknown type {kind}")
        columns.append((name, kind))
    rows = r.count(r.u32("row count"), 8 * max(len(columns), 1), "row count")
    t.metrics = {}
    for name, kind in columns:
        values = array.array("d" if kind == 0 else "Q", r.take(8 * rows, name))
        if sys.byteorder != "little":
            values.byteswap()
        t.metrics[name] = list(values)


_READERS = dict(zip(SECTIONS, [_head, _arena, _poses, _slots, _levels, _maps, _goals, _metrics]))


def decode_trace(data):
    """Parses trace bytes into a Trace (TraceError if they are not a valid trace)."""
    if data[:8] != MAGIC:
        raise TraceError("not an mcswarm trace (it does not start with the trace magic bytes)")
    if len(data) < 16:
        raise TraceError("truncated: the file ends inside its 16-byte preamble")
    version, count = struct.unpack_from("<II", data, 8)
    if version != FORMAT_VERSION:
        raise TraceError(f"format version {version}: this reader reads version {FORMAT_VERSION} only")
    t = Trace()
    t.format_version = version
    t.sections = []  # (tag, stored bytes, raw bytes)
    at, seen = 16, set()
    for index in range(count):
        if len(data) - at < 24:
            raise TraceError(f"truncated: section {index + 1} of {count} should start at byte {at}, but the file ends at byte {len(data)}")
        tag = data[at:at + 4].decode("ascii", errors="backslashreplace")
        flags, stored_size, raw_size = struct.unpack_from("<IQQ", data, at + 4)
        at += 24
        if stored_size > len(data) - at:
            raise TraceError(f"truncated: section {index + 1} ({tag}) has {stored_size} bytes at byte {at}, but the file ends at byte {len(data)}")
        stored = data[at:at + stored_size]
        at += stored_size
        t.sections.append((tag, stored_size, raw_size))
        if tag not in _READERS:
            continue  # a later addition: skipped
        if flags != 0:
            raise TraceError(f"section {tag} has flags {flags:#x}, but version 1 defines none")
        if tag in seen:
            raise TraceError(f"section {tag} appears twice")
        for earlier in SECTIONS[:SECTIONS.index(tag)]:
            if earlier not in seen:
                raise TraceError(f"section {tag} comes before section {earlier}, which it needs")
        seen.add(tag)
        if raw_size > min(2**31, stored_size * 1032 + 64):
            raise TraceError(f"section {tag} is corrupt: it declares {raw_size} bytes in {stored_size} compressed bytes")
        inflater = zlib.decompressobj(15 + 16)
        try:
            raw = inflater.decompress(stored, raw_size + 1)
        except zlib.error as error:
            raise TraceError(f"section {tag} is corrupt: gzip data error ({error})") from None
        if not inflater.eof:
            raise TraceError(f"section {tag} is corrupt: its gzip data ends early (truncated or damaged)"
                             if len(raw) <= raw_size else f"section {tag} is corrupt: it holds more than it declares")
        if inflater.unused_data:
            raise TraceError(f"section {tag} is corrupt: {len(inflater.unused_data)} bytes after the end of its gzip data")
        if len(raw) != raw_size:
            raise TraceError(f"section {tag} is corrupt: it holds {len(raw)} bytes, not the {raw_size} it declares")
        reader = Reader(raw, tag)
        _READERS[tag](reader, t)
        reader.end()
    if at != len(data):
        raise TraceError(f"corrupt: {len(data) - at} bytes after its last section (byte {at})")
    for tag in SECTIONS:
        if tag not in seen:
            raise TraceError(f"incomplete: it has no {tag} section")
    return t


def read_trace(path):
    with open(path, "rb") as f:
        return decode_trace(f.read())


def state_at(t, seconds):
    """The state at `seconds` as JSON-ready values (what the browser test compares with)."""
    tick = round(seconds * TICKS_PER_SECOND)
    frame = t.frame_at(tick)
    robots = t.robot_count()
    round_start = tick - robots + 1
    first = bisect.bisect_left([x[0] for x in t.transmissions], round_start)
    recent = [x for x in t.transmissions[first:] if x[0] <= tick]
    return {
        "tick": tick,
        "pose_tick": t.pose_ticks[frame],
        "poses": [t.pose(frame, r) for r in range(robots)],
        "levels": [t.level_at(r, tick) for r in range(robots)],
        "targets": [t.target_at(r, tick) for r in range(robots)],
        "maps": ["".join(map(str, t.map_at(r, tick))) for r in range(robots)],
        "union_map": "".join(map(str, t.union_map_at(tick))),
        "metrics": t.metrics_at(tick),
        "transmissions": [{"tick": x[0], "sender": x[1], "kind": x[2],
                           "receivers": [r for r in range(robots) if x[3] >> r & 1]} for x in recent],
        "half_extent": t.half_extent,
        "robot_radius": t.robot_radius,
        "grid": t.grid,
        "obstacles": t.obstacles,
        "walls": t.walls,
    }


def summary(t):
    lines = [f"mcswarm trace, format version {t.format_version}, written by mcswarm {t.program_version}",
             f"policy {t.policy}, k {t.link_k}, seed {t.seed}, {t.end_tick / TICKS_PER_SECOND} s ({t.end_tick} ticks), {t.robot_count()} robots",
             f"{len(t.pose_ticks)} pose frames, {len(t.transmissions)} transmissions, "
             f"{sum(map(len, t.criticality_changes))} criticality changes, {sum(map(len, t.map_changes))} map changes, "
             f"{sum(map(len, t.target_changes))} target changes, {len(t.metrics.get('time_s', []))} metric samples",
             "sections (tag, stored bytes, raw bytes):"]
    lines += [f"  {tag} {stored} {raw}" for tag, stored, raw in t.sections]
    return "\n".join(lines)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("trace")
    parser.add_argument("--at", type=float, metavar="SECONDS", help="print the state at this time as JSON")
    args = parser.parse_args(argv)
    try:
        t = read_trace(args.trace)
    except (TraceError, OSError) as error:
        print(f"read_trace.py: {args.trace}: {error}", file=sys.stderr)
        return 2
    if args.at is not None:
        json.dump(state_at(t, args.at), sys.stdout)
        print()
    else:
        print(summary(t))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
