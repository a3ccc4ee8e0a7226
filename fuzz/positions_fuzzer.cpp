// Fuzzes the reader of `mcswarm radio --positions FILE` (one "x,y" per node and line): the input
// is the file's contents.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "fuzz_support.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("mcswarm-fuzz-positions-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  try {
    (void)mcswarm::read_positions_csv(file);
  } catch (const mcswarm::Error&) {
  }
  return 0;
}
