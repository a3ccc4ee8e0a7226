"""Builds the extension mcswarm._mcswarm for `pip install .` by running the project's CMake build.

One build for everything: the same CMakeLists that builds the library, the CLI and the tests builds
the extension (target mcswarm_python) into pip's build directory, with the interpreter pip runs
(MCSWARM_PYTHON_EXECUTABLE) and without tests and benchmarks. Needs cmake, ninja, g++ and the
Debian packages of scripts/ensure-deps.sh; no network.
"""

import os
import pathlib
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        package_dir = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve().parent
        build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
        jobs = os.environ.get("MCSWARM_BUILD_JOBS", "2")
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build_dir), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                        "-DMCSWARM_PYTHON=ON", "-DMCSWARM_BUILD_TESTS=OFF", "-DMCSWARM_BUILD_BENCH=OFF",
                        f"-DMCSWARM_PYTHON_EXECUTABLE={sys.executable}",
                        f"-DMCSWARM_PYTHON_PACKAGE_DIR={package_dir}"], check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "mcswarm_python", "-j", jobs], check=True)


setup(ext_modules=[Extension("mcswarm._mcswarm", sources=[])], cmdclass={"build_ext": CMakeBuild})
