# The library's modules, lowest first. Each module M is the object library mcswarm_M built from
# src/mcswarm/M/*.cpp; it may use every module listed before it and none after it.
set(MCSWARM_MODULES core world robot radio analysis app sim trace experiment)

set(_mcswarm_below "")
foreach(module IN LISTS MCSWARM_MODULES)
  file(GLOB _sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/mcswarm/${module}/*.cpp)
  if(_sources)
    add_library(mcswarm_${module} OBJECT ${_sources})
    # Position-independent, so that the same objects link into the Python extension (a shared
    # object) as well as into the programs. Without -fPIC's assumption that a global function may
    # be replaced at load time, which would keep GCC from inlining it within its own file: nothing
    # here is interposed. (README, "Python": the CLI's run costs the same as before.)
    set_target_properties(mcswarm_${module} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(mcswarm_${module} PRIVATE -fno-semantic-interposition)
    target_include_directories(mcswarm_${module} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(mcswarm_${module} PUBLIC mcswarm_options fmt::fmt ${_mcswarm_below})
    list(APPEND MCSWARM_OBJECT_MODULES ${module})
  else()  # a module that is (so far) headers only
    add_library(mcswarm_${module} INTERFACE)
    target_include_directories(mcswarm_${module} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(mcswarm_${module} INTERFACE mcswarm_options fmt::fmt ${_mcswarm_below})
  endif()
  # The objects of this module and of every module below it, for linking a module's tests alone.
  set(MCSWARM_OBJECTS_${module} ${_mcswarm_below} mcswarm_${module})
  list(APPEND _mcswarm_below mcswarm_${module})
endforeach()
# zlib writes and reads the trace format's gzip sections (docs/trace-format.md).
target_link_libraries(mcswarm_trace PUBLIC ZLIB::ZLIB)
# toml++ from Debian's shared library; for fuzzing, header-only, so that its parser is compiled
# with the fuzzer's coverage and the sanitizers like the rest.
if(MCSWARM_BUILD_FUZZERS)
  get_target_property(_toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
  add_library(mcswarm_toml INTERFACE)
  target_include_directories(mcswarm_toml SYSTEM INTERFACE ${_toml_includes})
  target_compile_definitions(mcswarm_toml INTERFACE TOML_HEADER_ONLY=1)
else()
  add_library(mcswarm_toml INTERFACE)
  target_link_libraries(mcswarm_toml INTERFACE tomlplusplus::tomlplusplus)
endif()
# The program version (core/version.hpp): `git describe` of the sources, re-read on every build so
# that it follows HEAD and the working tree; the header changes (and version.cpp recompiles) only
# when the version does.
set(_git_version_header ${PROJECT_BINARY_DIR}/generated/mcswarm_git_version.hpp)
add_custom_target(mcswarm_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_git_version_header}
          -DFALLBACK=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${_git_version_header}
  COMMENT "Reading the program version (git describe)" VERBATIM)
add_dependencies(mcswarm_core mcswarm_git_version)
target_include_directories(mcswarm_core PRIVATE ${PROJECT_BINARY_DIR}/generated)

get_target_property(_experiment_type mcswarm_experiment TYPE)
if(_experiment_type STREQUAL "INTERFACE_LIBRARY")
  target_link_libraries(mcswarm_experiment INTERFACE mcswarm_toml SQLite::SQLite3)
else()
  target_link_libraries(mcswarm_experiment PUBLIC mcswarm_toml SQLite::SQLite3)
endif()

# libmcswarm: every module in one archive, for the programs and benchmarks.
add_library(mcswarm STATIC)
foreach(module IN LISTS MCSWARM_OBJECT_MODULES)
  target_sources(mcswarm PRIVATE $<TARGET_OBJECTS:mcswarm_${module}>)
endforeach()
target_link_libraries(mcswarm PUBLIC mcswarm_experiment)
add_library(mcswarm::mcswarm ALIAS mcswarm)

# Linking a module's tests: the module's objects plus everything below it.
function(mcswarm_link_module target module)
  foreach(lib IN LISTS MCSWARM_OBJECTS_${module})
    target_link_libraries(${target} PRIVATE ${lib})
  endforeach()
endfunction()

# The built-in config: configs/paper.toml compiled into the experiment module, so that the main job
# needs no file. Re-configures when the file changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/paper.toml)
file(READ ${PROJECT_SOURCE_DIR}/configs/paper.toml MCSWARM_BUILTIN_CONFIG)
configure_file(${PROJECT_SOURCE_DIR}/cmake/builtin_config.cpp.in ${PROJECT_BINARY_DIR}/generated/builtin_config.cpp @ONLY)
target_sources(mcswarm_experiment PRIVATE ${PROJECT_BINARY_DIR}/generated/builtin_config.cpp)
