# The Python module `mcswarm`: the pure-Python package python/mcswarm/ plus the extension
# mcswarm._mcswarm (python/src/, pybind11) linked against libmcswarm.
#
# The build assembles the package in MCSWARM_PYTHON_PACKAGE_DIR (default build/<preset>/python/
# mcswarm), so that `PYTHONPATH=build/<preset>/python /usr/bin/python3 -c "import mcswarm"` works
# straight after a build; `pip install .` (setup.py) runs this same CMake build into its own
# directory. The pytest suite (python/tests/) is registered with ctest, one test per file.
set(MCSWARM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/mcswarm CACHE PATH
    "Where the build assembles the Python package (the extension and the .py files)")

file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(mcswarm_python MODULE NO_EXTRAS ${_sources})
set_target_properties(mcswarm_python PROPERTIES
  OUTPUT_NAME _mcswarm
  LIBRARY_OUTPUT_DIRECTORY ${MCSWARM_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(mcswarm_python PRIVATE mcswarm)

# The .py files, copied next to the extension whenever they change.
file(GLOB _python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mcswarm/*.py)
set(_copied "")
foreach(file IN LISTS _python_files)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${MCSWARM_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${MCSWARM_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${file} VERBATIM)
  list(APPEND _copied ${MCSWARM_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(mcswarm_python_files ALL DEPENDS ${_copied})
add_dependencies(mcswarm_python mcswarm_python_files)

if(MCSWARM_BUILD_TESTS)
  get_filename_component(_package_parent ${MCSWARM_PYTHON_PACKAGE_DIR} DIRECTORY)
  file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file IN LISTS _python_tests)
    get_filename_component(name ${test_file} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${_package_parent};PYTHONDONTWRITEBYTECODE=1;MCSWARM_CLI=$<TARGET_FILE:mcswarm_cli>;MCSWARM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
