"""mcswarm.run gives the numbers of `mcswarm run --out` to the last digit, for every built-in policy."""

import csv
import subprocess

import numpy as np
import pytest

import mcswarm

K = 0.5
SEED = 3


def cli_series(cli, tmp_path, policy):
    out = tmp_path / f"{policy}.csv"
    subprocess.run([str(cli), "run", "--policy", policy, "--k", str(K), "--seed", str(SEED), "--out", str(out), "-q"],
                   check=True)
    with open(out, newline="") as file:
        rows = list(csv.reader(file))
    return rows[0], rows[1:]


@pytest.mark.parametrize("policy", ["none", "constant", "half", "mixed"])
def test_run_equals_the_cli_csv_to_the_last_digit(cli, tmp_path, policy):
    header, rows = cli_series(cli, tmp_path, policy)
    frame = mcswarm.run(policy=policy, k=K, seed=SEED)
    assert list(frame.columns) == header
    assert len(frame) == len(rows) == 1200
    for column_index, name in enumerate(header):
        column = frame[name].to_numpy()
        if np.issubdtype(column.dtype, np.integer):
            expected = np.array([int(row[column_index]) for row in rows], dtype=np.int64)
        else:
            # float() of the CLI's shortest round-trip text is the exact double it printed.
            expected = np.array([float(row[column_index]) for row in rows])
        mismatches = np.flatnonzero(column != expected)
        assert mismatches.size == 0, f"{name} differs first at row {mismatches[:1]}: {column[mismatches[:1]]} vs {expected[mismatches[:1]]}"
    assert frame.attrs == {"policy": policy, "k": K, "seed": SEED}


def test_run_takes_a_config_with_overrides_and_the_keyword_overrides_win():
    config = mcswarm.Config.paper().set("experiment.duration_s", 30).set("explorer.cohesion", "constant")
    assert mcswarm.run(config).attrs["policy"] == "constant"
    frame = mcswarm.run(config, policy="none", duration=20)
    assert frame.attrs["policy"] == "none"
    assert len(frame) == 20


def test_a_config_file_is_read_like_the_cli_reads_it(tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(mcswarm.Config.paper().text + "\n[experiment]\nduration_s = 15\n")
    assert len(mcswarm.run(path)) == 15
    assert len(mcswarm.run(mcswarm.Config.load(path))) == 15
