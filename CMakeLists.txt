# mcswarm: a deterministic simulator of Pi-Puck swarms on a mixed-criticality TDMA radio.
#
# The library is built module by module (core <- world <- robot <- radio <- app <- sim <- trace <- experiment,
# see docs/architecture.md). Each module is an object library with its own test executable, so a
# module and its tests build without the modules above it; libmcswarm.a bundles all of them for the
# programs and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(mcswarm VERSION 0.1.0 DESCRIPTION "Mixed-criticality swarm exploration simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MCSWARM_WERROR "Treat compiler warnings as errors" OFF)
option(MCSWARM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MCSWARM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MCSWARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MCSWARM_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (clang; see the sanitize preset)" OFF)
option(MCSWARM_MPI "Build `mcswarm sweep --mpi` when an MPI library is found (OpenMPI: libopenmpi-dev)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)
if(MCSWARM_MPI)
  # The C API from C++, without the deprecated MPI C++ bindings.
  set(MPI_CXX_SKIP_MPICXX TRUE)
  find_package(MPI COMPONENTS CXX)
endif()
# MCSWARM_HAVE_MPI: the mpi module (src/mcswarm/mpi) is built and `mcswarm sweep --mpi` works.
set(MCSWARM_HAVE_MPI ${MPI_CXX_FOUND})

include(cmake/mcswarm_options.cmake)
include(cmake/mcswarm_modules.cmake)
if(MCSWARM_HAVE_MPI)
  message(STATUS "mcswarm: MPI found (${MPIEXEC_EXECUTABLE}): building `mcswarm sweep --mpi` (apps/mcswarm)")
else()
  message(STATUS "mcswarm: no MPI library: `mcswarm sweep --mpi` is not built")
endif()

add_subdirectory(apps/mcswarm)
add_subdirectory(examples)
if(MCSWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module `mcswarm` (python/, docs/python.md): on when Debian's python3 and pybind11 are
# found, so that the normal build and `make test` include it.
include(cmake/mcswarm_python.cmake)
if(MCSWARM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MCSWARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MCSWARM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
