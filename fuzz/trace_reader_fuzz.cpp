// libFuzzer harness of the trace reader (src/mcswarm/trace/trace_format.cpp): any bytes must give
// a Trace or an mcswarm::Error, never a crash, a hang, a leak or undefined behaviour. Seeds in
// fuzz/corpus/trace_reader/ (short real traces). Build and run, from the repository root:
//
//   clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -Isrc -DMCSWARM_VERSION='"fuzz"' \
//     fuzz/trace_reader_fuzz.cpp src/mcswarm/trace/trace_format.cpp src/mcswarm/core/assert.cpp \
//     -lfmt -lz -o build/trace_reader_fuzz
//   build/trace_reader_fuzz -max_total_time=60 -timeout=5 fuzz/corpus/trace_reader
//
// A found input goes into tests/trace/trace_format_test.cpp as a regression test.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mcswarm/core/error.hpp"
#include "mcswarm/trace/trace_format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const mcswarm::Trace trace = mcswarm::decode_trace({reinterpret_cast<const char*>(data), size}, "fuzz");
    (void)trace;
  } catch (const mcswarm::Error&) {
  }
  return 0;
}
