# Google Benchmark programs: micro-benchmarks of the hot phases and whole-run timings.
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS _benches)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE mcswarm benchmark::benchmark benchmark::benchmark_main)
endforeach()
