#!/usr/bin/python3
"""The reference reader of mcswarm trace files (docs/trace-format.md), standard library only.

It is deliberately independent of the C++ reader and of the viewer's JavaScript decoder: the tests
use it to check both against the documented format. Import it (`read_trace(path)` returns a Trace)
or run it:

    read_trace.py run.trace                 summary: header, sections, counts
    read_trace.py run.trace --at 600        JSON of the state at t = 600 s (poses, levels, targets,
                                            maps, metrics, the latest round of transmissions)

It reads format version 2, whose data comes in blocks of ticks; the blocks' data is appended into
one Trace, as if the run had been written in one piece. A file that is not a valid trace raises
TraceError (exit status 2) with a message naming the section (and its block) and what is wrong.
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

FORMAT_VERSION = 2
MAGIC = b"\x89MCSTRC\n"
BLOCK_SECTIONS = ["BLCK", "POSE", "SLOT", "CRIT", "MAPS", "GOAL", "METR"]  # one block, in this order
TICKS_PER_SECOND = 100
UNKNOWN, FRONTIER, FREE, OCCUPIED = 0, 1, 2, 3
STATUS_NAMES = ["Unknown", "Frontier", "Free", "Occupied"]
LEVEL_NAMES = ["LO", "HI"]
MAX_END_TICK = 2**31 - 1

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


class Block:
    """Block `index` of the trace: the ticks start < t <= end (block 0 also tick 0)."""

    def __init__(self, index, start, end):
        self.index, self.start, self.end = index, start, end

    def describe(self):
        return f"block {self.index} (ticks {self.start}..{self.end})"


class Ticks:
    """Event ticks of one list in one block, stored as differences from the block's start tick:
    none passes the block's end, and in every block but the first they are after its start."""

    def __init__(self, reader, block):
        self.reader, self.block, self.tick = reader, block, block.start

    def next(self, what):
        self.tick += self.reader.varint(what)
        if self.tick > self.block.end:
            self.reader.corrupt(f"{what} {self.tick} goes past the block's end tick {self.block.end}")
        if self.block.index > 0 and self.tick == self.block.start:
            self.reader.corrupt(f"{what} {self.tick} is the block's start tick, which belongs to the block before")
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
    if t.end_tick > MAX_END_TICK:
        r.corrupt(f"end tick {t.end_tick} is out of range")
    t.block_length = r.u64("block length")
    if t.block_length < 1:
        r.corrupt("the block length is 0 ticks")
    t.block_count = max(1, -(-t.end_tick // t.block_length))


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
    # What the blocks append to (see Trace).
    robots = t.robot_count()
    t.pose_ticks, t.transmissions = [], []
    t.pose_bits = [array.array("Q") for _ in range(3 * robots)]  # per series, until the last block
    t.initial_levels, t.buffer_names, t.grid, t.metric_columns, t.metrics = None, None, None, None, {}
    t.criticality_changes = [[] for _ in range(robots)]
    t.map_changes = [[] for _ in range(robots)]
    t.target_changes = [[] for _ in range(robots)]


def _block_range(r, t, block):
    start, end = r.u64("start tick"), r.u64("end tick")
    if (start, end) != (block.start, block.end):
        other = start // t.block_length
        hint = ""
        if start % t.block_length == 0 and other != block.index and other < t.block_count:
            hint = f"; that is the start of block {other}, so blocks are missing or out of order"
        r.corrupt(f"it covers ticks {start}..{end}, but block {block.index} must cover ticks {block.start}..{block.end} "
                  f"(block length {t.block_length}, end tick {t.end_tick}){hint}")


def _poses(r, t, block):
    robots = t.robot_count()
    if r.u32("robot count") != robots:
        r.corrupt(f"its robot count differs from the arena's ({robots})")
    frames = r.count(r.u32("frame count"), 1 + 24 * robots, "frame count")
    ticks = Ticks(r, block)
    t.pose_ticks.extend([ticks.next("frame tick") for _ in range(frames)])
    values = 3 * robots * frames
    planes = r.take(8 * values, "pose planes")
    interleaved = bytearray(8 * values)  # the deltas, 8 bytes each, series after series
    for b in range(8):
        interleaved[b::8] = planes[b * values:(b + 1) * values]
    deltas = array.array("Q", bytes(interleaved))
    if sys.byteorder != "little":
        deltas.byteswap()
    for s in range(3 * robots):  # each block's chains start from 0
        t.pose_bits[s].extend(itertools.accumulate(deltas[s * frames:(s + 1) * frames], operator.xor))


def _slots(r, t, block):
    names = [r.string("buffer name") for _ in range(r.count(r.u32("buffer count"), 4, "buffer count"))]
    if t.buffer_names is None:
        t.buffer_names = names
    elif names != t.buffer_names:
        r.corrupt(f"its buffer names {names} differ from those of block 0 {t.buffer_names}")
    ticks = r.u64("tick count")
    if ticks != block.end - block.start:
        r.corrupt(f"it covers {ticks} ticks, but {block.describe()} has {block.end - block.start}")
    robots = t.robot_count()
    mask_bytes = (robots + 7) // 8
    ticks_of = []  # the tick of every transmission, from the per-tick frame counts
    for tick in range(block.start + 1, block.end + 1):
        frames = r.count(r.varint("frames in a tick"), 2 + mask_bytes, "frames in tick")
        if frames > robots:
            r.corrupt(f"tick {tick} has {frames} frames, more than the {robots} robots")
        ticks_of.extend([tick] * frames)
    total = r.count(len(ticks_of), 2 + mask_bytes, "transmission count")
    senders = [r.varint("sender") for _ in range(total)]
    kinds = list(r.take(total, "frame kinds"))
    masks = r.take(total * mask_bytes, "receivers")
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
        t.transmissions.append((tick, sender, kind, receivers))  # (tick, sender, kind, receivers as an int bit set)


def _read_level(r, what):
    level = r.u8(what)
    if level > 1:
        r.corrupt(f"{what} {level} is neither LO (0) nor HI (1)")
    return level


def _levels(r, t, block):
    first = block.index == 0
    if first:
        t.initial_levels = []
    for robot in range(t.robot_count()):
        level = _read_level(r, "start level")
        changes = t.criticality_changes[robot]
        if first:
            t.initial_levels.append(level)
        else:
            reached = changes[-1]["level"] if changes else t.initial_levels[robot]
            if level != reached:
                r.corrupt(f"robot {robot} starts the block at level {LEVEL_NAMES[level]}, but its changes up to tick "
                          f"{block.start} reached {LEVEL_NAMES[reached]}")
        ticks = Ticks(r, block)
        for _ in range(r.count(r.varint("change count"), 4, "change count")):
            changes.append({"tick": ticks.next("change tick"), "level": _read_level(r, "level"),
                            "busy": r.varint("busy"), "failed": r.varint("failed")})


def _maps(r, t, block):
    grid = {"size": r.u32("grid size"), "cell_size": r.f64("cell size"), "offset": r.i32("grid offset")}
    if not 0 < grid["size"] <= 4096:
        r.corrupt(f"grid size {grid['size']} is out of range")
    if t.grid is None:
        t.grid = grid
    elif _grid_bits(grid) != _grid_bits(t.grid):
        r.corrupt(f"its grid {grid} differs from that of block 0 {t.grid}")
    cells = grid["size"] ** 2
    for robot in range(t.robot_count()):
        ticks, changes = Ticks(r, block), t.map_changes[robot]
        for _ in range(r.count(r.varint("change count"), 2, "change count")):
            tick = ticks.next("change tick")
            code = r.varint("cell and status")
            if code // 4 >= cells:
                r.corrupt(f"cell {code // 4} is outside the grid")
            changes.append((tick, code // 4, code % 4))


def _grid_bits(grid):
    return grid["size"], struct.pack("<d", grid["cell_size"]), grid["offset"]


def _goals(r, t, block):
    cells = t.grid["size"] ** 2
    for robot in range(t.robot_count()):
        ticks, changes = Ticks(r, block), t.target_changes[robot]
        for _ in range(r.count(r.varint("target count"), 2, "target count")):
            tick = ticks.next("target tick")
            cell = r.varint("target cell")
            if cell >= cells:
                r.corrupt(f"target cell {cell} is outside the grid")
            changes.append((tick, cell))


def _metrics(r, t, block):
    columns = []
    for _ in range(r.count(r.u32("column count"), 5, "column count")):
        name = r.string("column name")
        kind = r.u8("column type")
        if kind not in (0, 1):
            r.corrupt(f"column '{name}' has unknown type {kind}")
        if name in (column[0] for column in columns):
            r.corrupt(f"column '{name}' appears twice")
        columns.append((name, kind))
    if t.metric_columns is None:
        t.metric_columns = columns
        t.metrics = {name: [] for name, _ in columns}
    elif columns != t.metric_columns:
        r.corrupt(f"its columns {columns} differ from those of block 0 {t.metric_columns}")
    rows = r.count(r.u32("row count"), 8 * max(len(columns), 1), "row count")
    for name, kind in columns:
        values = array.array("d" if kind == 0 else "Q", r.take(8 * rows, name))
        if sys.byteorder != "little":
            values.byteswap()
        if name == "time_s":
            _check_sample_times(r, block, values)
        t.metrics[name].extend(values)


def _check_sample_times(r, block, times):
    """The samples of a block are those of its ticks (sample t at tick 100 t), in order."""
    low = -1 if block.index == 0 else block.start  # block 0 also holds tick 0
    previous = None
    for seconds in times:
        tick = seconds * TICKS_PER_SECOND
        if not low < tick <= block.end:
            r.corrupt(f"the sample at time_s {seconds} (tick {tick:g}) is outside {block.describe()}")
        if previous is not None and not seconds > previous:
            r.corrupt(f"the sample at time_s {seconds} follows the one at {previous}")
        previous = seconds


_HEADER_READERS = {"HEAD": _head, "ARNA": _arena}
_BLOCK_READERS = dict(zip(BLOCK_SECTIONS, [_block_range, _poses, _slots, _levels, _maps, _goals, _metrics]))
BLOCK_LAYOUT = " ".join(BLOCK_SECTIONS)


def _expected(t, position):
    """The known section due at `position` (0 HEAD, 1 ARNA, then the blocks' sections) and its
    block, or (None, None) after the last block."""
    if position < 2:
        return ["HEAD", "ARNA"][position], None
    index, k = divmod(position - 2, len(BLOCK_SECTIONS))
    if index >= t.block_count:
        return None, None
    return BLOCK_SECTIONS[k], Block(index, index * t.block_length, min((index + 1) * t.block_length, t.end_tick))


def _blocks_described(t):
    return f"{t.block_count} blocks of {t.block_length} ticks cover ticks 0..{t.end_tick}"


def _inflate(stored, raw_size, label):
    if raw_size > min(2**31, len(stored) * 1032 + 64):
        raise TraceError(f"section {label} is corrupt: it declares {raw_size} bytes in {len(stored)} compressed bytes")
    inflater = zlib.decompressobj(15 + 16)
    try:
        raw = inflater.decompress(stored, raw_size + 1)
    except zlib.error as error:
        raise TraceError(f"section {label} is corrupt: gzip data error ({error})") from None
    if not inflater.eof:
        raise TraceError(f"section {label} is corrupt: its gzip data ends early (truncated or damaged)"
                         if len(raw) <= raw_size else f"section {label} is corrupt: it holds more than it declares")
    if inflater.unused_data:
        raise TraceError(f"section {label} is corrupt: {len(inflater.unused_data)} bytes after the end of its gzip data")
    if len(raw) != raw_size:
        raise TraceError(f"section {label} is corrupt: it holds {len(raw)} bytes, not the {raw_size} it declares")
    return raw


def decode_trace(data):
    """Parses trace bytes into a Trace (TraceError if they are not a valid trace)."""
    if data[:8] != MAGIC:
        raise TraceError("not an mcswarm trace (it does not start with the trace magic bytes)")
    if len(data) < 16:
        raise TraceError("truncated: the file ends inside its 16-byte preamble")
    version, count = struct.unpack_from("<II", data, 8)
    if version != FORMAT_VERSION:
        older = " (version 1 is the format before blocks, no longer read)" if version == 1 else ""
        raise TraceError(f"format version {version}: this reader reads version {FORMAT_VERSION} only{older}")
    t = Trace()
    t.format_version = version
    t.sections = []  # (tag, stored bytes, raw bytes)
    at, position = 16, 0  # position: how many known sections have been read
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
        if tag not in _HEADER_READERS and tag not in _BLOCK_READERS:
            continue  # a later addition: skipped
        expected, block = _expected(t, position)
        if tag != expected:
            if expected is None:
                raise TraceError(f"section {tag} comes after the last block ({_blocks_described(t)})")
            if block is None:
                raise TraceError(f"section {tag} comes where section {expected} should be (a trace starts with HEAD and ARNA)")
            raise TraceError(f"section {tag} comes where section {expected} of {block.describe()} should be "
                             f"(each block is {BLOCK_LAYOUT}, in this order)")
        position += 1
        label = tag if block is None else f"{tag} of block {block.index}"
        if flags != 0:
            raise TraceError(f"section {label} has flags {flags:#x}, but version {FORMAT_VERSION} defines none")
        reader = Reader(_inflate(stored, raw_size, label), label)
        if block is None:
            _HEADER_READERS[tag](reader, t)
        else:
            _BLOCK_READERS[tag](reader, t, block)
        reader.end()
    if at != len(data):
        raise TraceError(f"corrupt: {len(data) - at} bytes after its last section (byte {at})")
    expected, block = _expected(t, position)
    if block is not None:
        raise TraceError(f"incomplete: it ends before section {expected} of {block.describe()} ({_blocks_described(t)})")
    if expected is not None:
        raise TraceError(f"incomplete: it has no {expected} section")
    bits = array.array("Q")
    for series in t.pose_bits:
        bits.extend(series)
    del t.pose_bits
    t.pose_values = array.array("d", bits.tobytes())  # series-major: (3 robot + component) * frames + frame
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
             f"{t.block_count} blocks of {t.block_length} ticks",
             "sections (tag, count, stored bytes, raw bytes):"]
    totals = {}  # by tag, in the order of first appearance
    for tag, stored, raw in t.sections:
        count, stored_sum, raw_sum = totals.get(tag, (0, 0, 0))
        totals[tag] = (count + 1, stored_sum + stored, raw_sum + raw)
    lines += [f"  {tag} {count} {stored} {raw}" for tag, (count, stored, raw) in totals.items()]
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
