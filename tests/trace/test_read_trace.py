"""The reference reader (tools/read_trace.py) against the program: a trace of `mcswarm run` holds
exactly the run's per-second metrics (its --out CSV), and damaged or foreign files are refused
with a TraceError, never an exception of another kind."""

import csv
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


class ReadTrace(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.trace_path = os.path.join(cls.dir.name, "run.trace")
        cls.csv_path = os.path.join(cls.dir.name, "run.csv")
        subprocess.run([CLI, "run", "--policy", "mc", "--k", "0.5", "--seed", "7", "--duration", "40", "-q",
                        "--trace", cls.trace_path, "--out", cls.csv_path], check=True)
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
        self.assertIn("[experiment]", t.config_text)
        self.assertEqual(t.robot_count(), 10)
        self.assertEqual(t.pose_ticks, list(range(0, 4001, 10)))
        self.assertEqual(len(t.transmissions), 4000)
        self.assertEqual([x[1] for x in t.transmissions[:12]], [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0, 1])
        self.assertEqual(t.pose(0, 3)[:2], tuple(t.robots[3]["position"]))

    def test_versions_truncation_and_corruption_are_trace_errors(self):
        newer = self.data[:8] + struct.pack("<I", 2) + self.data[12:]
        with self.assertRaisesRegex(read_trace.TraceError, "format version 2"):
            read_trace.decode_trace(newer)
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
        bad = os.path.join(self.dir.name, "bad.trace")
        with open(bad, "wb") as f:
            f.write(self.data[:100])
        result = subprocess.run([sys.executable, os.path.join(SOURCE, "tools", "read_trace.py"), bad],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 2)
        self.assertIn("truncated", result.stderr)


if __name__ == "__main__":
    unittest.main()
