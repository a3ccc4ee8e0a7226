"""The reference reader (tools/read_trace.py) against the program: a trace of `mcswarm run` holds
exactly the run's per-second metrics (its --out CSV) in the blocks the format prescribes, and
damaged or foreign files (truncated, flipped bytes, other versions, blocks missing, out of order or
with wrong ranges, levels that do not continue) are refused with a TraceError, never an exception
of another kind."""

import csv
import gzip
import os
import struct
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ["MCSWARM_SOURCE_DIR"]
CLI = os.environ["MCSWARM_CLI"]
sys.path.insert(0, os.path.join(SOURCE, "tools"))
import read_trace  # noqa: E402

BLOCK = read_trace.BLOCK_SECTIONS


def split_sections(data):
    """[tag, flags, stored gzip bytes, raw size] of every section of a trace."""
    at, sections = 16, []
    for _ in range(struct.unpack_from("<I", data, 12)[0]):
        flags, stored, raw = struct.unpack_from("<IQQ", data, at + 4)
        sections.append([data[at:at + 4].decode(), flags, data[at + 24:at + 24 + stored], raw])
        at += 24 + stored
    return sections


def join_sections(sections, version=2):
    return read_trace.MAGIC + struct.pack("<II", version, len(sections)) + b"".join(
        tag.encode() + struct.pack("<IQQ", flags, len(stored), raw) + stored for tag, flags, stored, raw in sections)


def raw_of(section):
    return gzip.decompress(section[2])


def with_raw(section, raw):
    return [section[0], section[1], gzip.compress(raw, mtime=0), len(raw)]


def at_block(block, tag):
    """Index of section `tag` of block `block` in a trace written as the format prescribes."""
    return 2 + len(BLOCK) * block + BLOCK.index(tag)


class ReadTrace(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.trace_path = os.path.join(cls.dir.name, "run.trace")
        cls.csv_path = os.path.join(cls.dir.name, "run.csv")
        subprocess.run([CLI, "run", "--policy", "mc", "--k", "0.5", "--seed", "7", "--duration", "40", "-q",
                        "--trace", cls.trace_path, "--trace-block", "10", "--out", cls.csv_path], check=True)
        with open(cls.trace_path, "rb") as f:
            cls.data = f.read()
        cls.trace = read_trace.decode_trace(cls.data)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_metrics_equal_the_runs_csv(self):
        with open(self.csv_path) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 40)
        self.assertEqual(list(rows[0].keys()), list(self.trace.metrics.keys()))
        for name, values in self.trace.metrics.items():
            self.assertEqual(values, [float(row[name]) for row in rows], name)

    def test_header_and_counts(self):
        t = self.trace
        self.assertEqual((t.policy, t.link_k, t.seed, t.end_tick), ("mixed", 0.5, 7, 4000))
        self.assertEqual((t.block_length, t.block_count), (1000, 4))
        self.assertEqual([s[0] for s in t.sections], ["HEAD", "ARNA"] + BLOCK * 4)
        self.assertIn("[experiment]", t.config_text)
        self.assertEqual(t.robot_count(), 10)
        self.assertEqual(t.pose_ticks, list(range(0, 4001, 10)))
        self.assertEqual(len(t.transmissions), 4000)
        self.assertEqual([x[0] for x in t.transmissions], list(range(1, 4001)))
        self.assertEqual([x[1] for x in t.transmissions[:12]], [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 1])
        self.assertEqual(t.pose(0, 3)[:2], tuple(t.robots[3]["position"]))

    def test_blocks_hold_their_ticks(self):
        sections = split_sections(self.data)
        self.assertEqual(join_sections(sections), self.data)
        for block in range(4):
            start, end = struct.unpack("<QQ", raw_of(sections[at_block(block, "BLCK")]))
            self.assertEqual((start, end), (1000 * block, 1000 * block + 1000))
            one = read_trace.Reader(raw_of(sections[at_block(block, "SLOT")]), "SLOT")
            names = [one.string("name") for _ in range(one.u32("buffer count"))]
            self.assertEqual((names, one.u64("tick count")), (self.trace.buffer_names, 1000))
            one = read_trace.Reader(raw_of(sections[at_block(block, "METR")]), "METR")
            columns = [(one.string("name"), one.u8("type")) for _ in range(one.u32("column count"))]
            self.assertEqual(one.u32("row count"), 10, f"block {block} holds the samples at {10 * block + 1}..{10 * block + 10} s")
            self.assertEqual(columns[0], ("time_s", 0))

    def assertRefused(self, data, pattern):
        with self.assertRaisesRegex(read_trace.TraceError, pattern):
            read_trace.decode_trace(data)

    def test_missing_reordered_and_misplaced_blocks_are_trace_errors(self):
        sections = split_sections(self.data)
        blocks = [sections[at_block(b, "BLCK"):at_block(b + 1, "BLCK")] for b in range(4)]
        head = sections[:2]
        join = lambda *parts: join_sections([s for part in parts for s in part])  # noqa: E731
        self.assertRefused(join(head, blocks[0], blocks[2], blocks[3]),
                           r"BLCK of block 1 is corrupt: it covers ticks 2000..3000, but block 1 must cover ticks "
                           r"1000..2000 .*start of block 2, so blocks are missing or out of order")
        self.assertRefused(join(head, blocks[0], blocks[2], blocks[1], blocks[3]), "blocks are missing or out of order")
        self.assertRefused(join(head, *blocks[:3]), r"incomplete: it ends before section BLCK of block 3 \(ticks 3000..4000\)")
        self.assertRefused(join(head, *blocks, blocks[3]), "section BLCK comes after the last block")
        self.assertRefused(join(head[1:], *blocks), "section ARNA comes where section HEAD should be")
        self.assertRefused(join(head, blocks[0][1:], *blocks[1:]), "section POSE comes where section BLCK of block 0")
        self.assertRefused(join(head, *blocks[:2], blocks[2][:3] + blocks[2][4:], blocks[3]),
                           "section MAPS comes where section CRIT of block 2")
        swapped = blocks[1][:4] + [blocks[1][5], blocks[1][4]] + blocks[1][6:]
        self.assertRefused(join(head, blocks[0], swapped, *blocks[2:]), "section GOAL comes where section MAPS of block 1")
        wrong_end = with_raw(blocks[1][0], struct.pack("<QQ", 1000, 1999))
        self.assertRefused(join(head, blocks[0], [wrong_end] + blocks[1][1:], *blocks[2:]),
                           "covers ticks 1000..1999, but block 1 must cover ticks 1000..2000")
        # A section of a later addition is skipped, between blocks as anywhere.
        extra = with_raw(["XTRA", 0, b"", 0], b"later")
        same = read_trace.decode_trace(join(head, blocks[0], [extra], *blocks[1:]))
        self.assertEqual((same.pose_ticks, same.transmissions, same.metrics),
                         (self.trace.pose_ticks, self.trace.transmissions, self.trace.metrics))

    def damaged(self, index, change):
        """The trace with section `index`'s raw bytes replaced by change(bytearray of them)."""
        sections = split_sections(self.data)
        raw = bytearray(raw_of(sections[index]))
        change(raw)
        sections[index] = with_raw(sections[index], bytes(raw))
        return join_sections(sections)

    def test_block_contents_must_fit_their_block(self):
        def set_byte(offset, value):
            def change(raw):
                raw[offset] = value
            return change

        crit = raw_of(split_sections(self.data)[at_block(2, "CRIT")])
        self.assertRefused(self.damaged(at_block(2, "CRIT"), set_byte(0, 1 - crit[0])),
                           f"section CRIT of block 2 is corrupt: robot 0 starts the block at level {'HI' if crit[0] == 0 else 'LO'}, "
                           f"but its changes up to tick 2000 reached {'LO' if crit[0] == 0 else 'HI'}")
        # POSE: u32 N, u32 F, then the frame ticks' differences from the block's start (10, 10, ...).
        self.assertRefused(self.damaged(at_block(1, "POSE"), set_byte(8, 0)),
                           "POSE of block 1 is corrupt: frame tick 1000 is the block's start tick")
        self.assertRefused(self.damaged(at_block(1, "POSE"), set_byte(8, 0x7F)),
                           "POSE of block 1 is corrupt: frame tick 2[0-9]+ goes past the block's end tick 2000")

        def end_tick(value):
            def change(raw):
                raw[-16:-8] = struct.pack("<Q", value)
            return change

        def block_length(value):
            def change(raw):
                raw[-8:] = struct.pack("<Q", value)
            return change

        self.assertRefused(self.damaged(0, block_length(0)), "HEAD is corrupt: the block length is 0 ticks")
        self.assertRefused(self.damaged(0, block_length(2000)), "block 0 must cover ticks 0..2000")
        self.assertRefused(self.damaged(0, block_length(1)), "block 0 must cover ticks 0..1")
        self.assertRefused(self.damaged(0, end_tick(3500)), r"BLCK of block 3 is corrupt: it covers ticks 3000..4000, but block 3 must cover ticks 3000..3500")

        def grid_offset(raw):
            raw[12:16] = struct.pack("<i", struct.unpack_from("<i", raw, 12)[0] + 1)
        self.assertRefused(self.damaged(at_block(3, "MAPS"), grid_offset), "MAPS of block 3 is corrupt: its grid .* differs from that of block 0")

        def first_sample_time(seconds):
            def change(raw):
                one = read_trace.Reader(bytes(raw), "METR")
                for _ in range(one.u32("column count")):
                    one.string("name")
                    one.u8("type")
                one.u32("row count")
                raw[one.at:one.at + 8] = struct.pack("<d", seconds)  # the first column is time_s
            return change
        self.assertRefused(self.damaged(at_block(1, "METR"), first_sample_time(10)),
                           r"METR of block 1 is corrupt: the sample at time_s 10.0 \(tick 1000\) is outside block 1 \(ticks 1000..2000\)")
        self.assertRefused(self.damaged(at_block(1, "METR"), first_sample_time(12)), "the sample at time_s 12.0 follows the one at 12.0")

    def test_versions_truncation_and_corruption_are_trace_errors(self):
        for version in (1, 3):
            other = self.data[:8] + struct.pack("<I", version) + self.data[12:]
            with self.assertRaisesRegex(read_trace.TraceError, f"format version {version}: this reader reads version 2 only"):
                read_trace.decode_trace(other)
        for length in range(0, len(self.data), max(1, len(self.data) // 300)):
            with self.assertRaises(read_trace.TraceError, msg=f"length {length}"):
                read_trace.decode_trace(self.data[:length])
        for at in range(16, len(self.data), max(1, len(self.data) // 300)):
            damaged = bytearray(self.data)
            damaged[at] ^= 0x5A
            try:
                same = read_trace.decode_trace(bytes(damaged))
            except read_trace.TraceError:
                continue
            self.assertEqual(same.metrics, self.trace.metrics, f"byte {at} changed the trace silently")
            self.assertEqual(list(same.pose_values), list(self.trace.pose_values), f"byte {at} changed the poses silently")

    def test_command_line(self):
        out = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "read_trace.py"), self.trace_path],
                             capture_output=True, text=True, check=True).stdout
        self.assertIn("policy mixed, k 0.5, seed 7", out)
        self.assertIn("4 blocks of 1000 ticks", out)
        bad = os.path.join(self.dir.name, "bad.trace")
        with open(bad, "wb") as f:
            f.write(self.data[:100])
        result = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "read_trace.py"), bad],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("truncated", result.stderr)


if __name__ == "__main__":
    unittest.main()
