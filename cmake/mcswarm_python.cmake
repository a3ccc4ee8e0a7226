# Finds what the Python module needs and sets the option MCSWARM_PYTHON (default: on when found).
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
if(Python_FOUND AND pybind11_FOUND)
  set(_mcswarm_python_default ON)
else()
  set(_mcswarm_python_default OFF)
endif()
option(MCSWARM_PYTHON "Build the Python module mcswarm (needs pybind11 and Python development files)"
       ${_mcswarm_python_default})
if(MCSWARM_PYTHON AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "MCSWARM_PYTHON is ON but ${MCSWARM_PYTHON_EXECUTABLE} with its development files or "
                      "pybind11 was not found (Debian: apt-get install python3-dev pybind11-dev python3-pybind11)")
endif()
if(MCSWARM_PYTHON)
  message(STATUS "mcswarm: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "mcswarm: no Python module (pybind11 or ${MCSWARM_PYTHON_EXECUTABLE} development files not found)")
endif()
