// Fuzzes the reader of result stores (experiment/result_store.cpp): the input is the bytes of a
// `.sqlite` file given to `mcswarm export --db` / `mcswarm trace --db`. Any bytes must be refused
// with an mcswarm::Error (not a store, damaged, another schema) or read completely: every run and
// its series, as an export reads them. Seeds in fuzz/corpus/store/ (a small real store).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "fuzz_support.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/result_store.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("mcswarm-fuzz-store-" + std::to_string(::getpid()) + ".sqlite");
  std::filesystem::remove(file.string() + "-wal");
  std::filesystem::remove(file.string() + "-shm");
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  try {
    const mcswarm::ResultStore store = mcswarm::ResultStore::open_existing(file);
    for (const mcswarm::StoredRun& run : store.load_runs()) (void)store.load_series(run.run_id);
  } catch (const mcswarm::Error&) {
  }
  return 0;
}
