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

# Tests of the command-line program itself (tests/cli/*_test.cpp) run the built binary.
file(GLOB _cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
if(_cli_tests)
  add_executable(cli_tests ${_cli_tests})
  target_link_libraries(cli_tests PRIVATE mcswarm GTest::gtest GTest::gmock GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_tests PRIVATE
    MCSWARM_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata"
    MCSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MCSWARM_CLI_PATH="$<TARGET_FILE:mcswarm_cli>")
  add_dependencies(cli_tests mcswarm_cli)
  if(MCSWARM_HAVE_MPI)  # tests/cli/mpi_cli_test.cpp runs `mpirun ... mcswarm sweep --mpi`
    target_compile_definitions(cli_tests PRIVATE MCSWARM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()
