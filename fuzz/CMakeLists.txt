# libFuzzer harnesses (clang only; the `sanitize` preset builds them with -fsanitize=fuzzer,address,
# undefined). Adding a harness: write fuzz/<name>_fuzzer.cpp (see fuzz_support.hpp), put a few seed
# inputs in fuzz/corpus/<name>/, and add `mcswarm_add_fuzzer(<name>)` below; `make fuzz` runs it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "The fuzz harnesses need clang (cmake --preset sanitize)")
endif()

add_library(mcswarm_fuzz_support OBJECT fuzz_support.cpp)
target_link_libraries(mcswarm_fuzz_support PUBLIC mcswarm_options)

function(mcswarm_add_fuzzer name)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE mcswarm_fuzz_support mcswarm ${ARGN})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY MCSWARM_FUZZERS ${name})
endfunction()

mcswarm_add_fuzzer(config)
mcswarm_add_fuzzer(cli mcswarm_cli_objects)
mcswarm_add_fuzzer(positions)
mcswarm_add_fuzzer(trace_reader)
mcswarm_add_fuzzer(store)
