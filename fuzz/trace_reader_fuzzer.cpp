// Fuzzes the trace reader (src/mcswarm/trace/trace_format.cpp): any bytes must give a Trace or an
// mcswarm::Error, never a crash, a hang, a leak or undefined behaviour. Seeds in
// fuzz/corpus/trace_reader/ (short real traces); `make fuzz` runs it. A found input becomes a
// regression test in tests/trace/trace_format_test.cpp.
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
