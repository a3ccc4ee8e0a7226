"""Shared fixtures of the Python module's tests (run by ctest: see python/CMakeLists.txt).

ctest sets PYTHONPATH to the build's package, MCSWARM_CLI to the built command-line program and
MCSWARM_SOURCE_DIR to the repository (for the examples)."""

import os
import pathlib
import sys

import pytest


def _from_env(name):
    value = os.environ.get(name)
    if not value:
        pytest.exit(f"{name} is not set: run these tests through ctest (make test)", returncode=2)
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def cli():
    """The mcswarm command-line program of the same build."""
    return _from_env("MCSWARM_CLI")


@pytest.fixture(scope="session")
def source_dir():
    return _from_env("MCSWARM_SOURCE_DIR")


@pytest.fixture(scope="session")
def examples(source_dir):
    """examples/python on sys.path, for importing the examples' controllers and policies."""
    path = str(source_dir / "examples" / "python")
    if path not in sys.path:
        sys.path.insert(0, path)
    return source_dir / "examples" / "python"
