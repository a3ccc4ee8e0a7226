# One GoogleTest executable per library module (tests/M/*_test.cpp), linked against that module and
# the modules below it only. Test data from ../shared/testdata is copied into tests/testdata.
find_package(GTest REQUIRED)
include(GoogleTest)

foreach(module IN LISTS MCSWARM_MODULES)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(_tests)
    add_executable(${module}_tests ${_tests})
    mcswarm_link_module(${module}_tests ${module})
    target_link_libraries(${module}_tests PRIVATE GTest::gtest GTest::gmock GTest::gtest_main nlohmann_json::nlohmann_json)
    target_compile_definitions(${module}_tests PRIVATE
      MCSWARM_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata"
      MCSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      MCSWARM_CLI_PATH="$<TARGET_FILE:mcswarm_cli>")
    gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
  endif()
endforeach()

# Tests of the command-line program itself (tests/cli/*_test.cpp) run the built binary, or its parser.
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
if(_cli_tests)
  add_executable(cli_tests ${_cli_tests} cli/scratch_cleanup.cpp)
  # The program's own objects too, for the tests that call its parser in-process (run_cli).
  target_link_libraries(cli_tests PRIVATE mcswarm_cli_objects GTest::gtest GTest::gmock GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_tests PRIVATE
    MCSWARM_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata"
    MCSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MCSWARM_CLI_PATH="$<TARGET_FILE:mcswarm_cli>")
  add_dependencies(cli_tests mcswarm_cli)
  if(MCSWARM_HAVE_MPI)  # tests/cli/mpi_cli_test.cpp runs `mpirun ... mcswarm sweep --mpi`
    target_compile_definitions(cli_tests PRIVATE MCSWARM_MPIEXEC="${MPIEXEC_EXECUTABLE}"
                                                 MCSWARM_MPI_MODULE_PATH="$<TARGET_FILE:mcswarm_mpi>"
                                                 MCSWARM_SANITIZED=$<BOOL:${MCSWARM_SANITIZE}>)
  endif()
  gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()

# The trace format's reference reader in Python (tools/read_trace.py) against the program's output.
add_test(NAME trace_python_reader COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/trace/test_read_trace.py -v)
set_tests_properties(trace_python_reader PROPERTIES LABELS trace
  ENVIRONMENT "MCSWARM_CLI=$<TARGET_FILE:mcswarm_cli>;MCSWARM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The viewer (viewer/): its JavaScript unit tests with node's test runner, and the real-browser
# test (playwright-core driving Debian's Chromium, headless). The npm packages come from
# scripts/ensure-viewer-deps.sh, run as a test fixture (and by `make test` before ctest).
add_test(NAME viewer_npm_deps COMMAND ${PROJECT_SOURCE_DIR}/scripts/ensure-viewer-deps.sh)
set_tests_properties(viewer_npm_deps PROPERTIES FIXTURES_SETUP viewer_npm LABELS viewer)
add_test(NAME viewer_js_unit COMMAND node --test ${PROJECT_SOURCE_DIR}/viewer/test/unit)
set_tests_properties(viewer_js_unit PROPERTIES LABELS viewer)
add_test(NAME viewer_browser COMMAND node --test ${PROJECT_SOURCE_DIR}/viewer/test/browser)
set_tests_properties(viewer_browser PROPERTIES LABELS viewer FIXTURES_REQUIRED viewer_npm RUN_SERIAL TRUE TIMEOUT 900
  ENVIRONMENT "MCSWARM_CLI=$<TARGET_FILE:mcswarm_cli>;MCSWARM_ARTIFACTS=${PROJECT_BINARY_DIR}/test-artifacts/viewer")
