# Finds what the Python module needs and decides MCSWARM_BUILD_PYTHON from the option MCSWARM_PYTHON
# (AUTO by default: on when found).
#
# The interpreter is Debian's /usr/bin/python3 unless MCSWARM_PYTHON_EXECUTABLE says otherwise: a
# python3 earlier on PATH (pyenv, conda) cannot see Debian's numpy and pandas, and an extension
# built for one interpreter does not load in another.
set(MCSWARM_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")

set(Python_EXECUTABLE ${MCSWARM_PYTHON_EXECUTABLE})
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  # pybind11 sees the Python found above and uses it (FindPython mode).
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
set(MCSWARM_PYTHON AUTO CACHE STRING
    "Build the Python module mcswarm: ON, OFF or AUTO (on when Python's development files and pybind11 are found)")
set_property(CACHE MCSWARM_PYTHON PROPERTY STRINGS AUTO ON OFF)
# AUTO is decided at every configure, so a build directory made before the packages were
# installed picks the module up once they are.
if(MCSWARM_PYTHON STREQUAL "AUTO")
  if(Python_FOUND AND pybind11_FOUND)
    set(MCSWARM_BUILD_PYTHON ON)
  else()
    set(MCSWARM_BUILD_PYTHON OFF)
  endif()
elseif(MCSWARM_PYTHON)
  if(NOT (Python_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "MCSWARM_PYTHON is ON but ${MCSWARM_PYTHON_EXECUTABLE} with its development files or "
                        "pybind11 was not found (Debian: apt-get install python3-dev pybind11-dev python3-pybind11)")
  endif()
  set(MCSWARM_BUILD_PYTHON ON)
else()
  set(MCSWARM_BUILD_PYTHON OFF)
endif()
if(MCSWARM_BUILD_PYTHON)
  message(STATUS "mcswarm: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "mcswarm: no Python module (MCSWARM_PYTHON=${MCSWARM_PYTHON}; pybind11 found: ${pybind11_FOUND}, "
                 "${MCSWARM_PYTHON_EXECUTABLE} development files found: ${Python_FOUND})")
endif()
