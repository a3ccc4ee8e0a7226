#include "mpi_module.hpp"

#include <dlfcn.h>

#include <bit>
#include <filesystem>
#include <string>
#include <system_error>

#include "mcswarm/core/error.hpp"
#include "mcswarm/mpi/mpi_study.hpp"

namespace mcswarm::cli {
namespace {

using EntryPoint = decltype(&mcswarm_run_study_mpi);

/// The module's path: next to the running program, wherever it was started from.
std::filesystem::path module_path() {
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) fail_runtime("--mpi: cannot find the directory of the program (/proc/self/exe: {})", error.message());
  return program.parent_path() / MCSWARM_MPI_MODULE;
}

EntryPoint load_entry_point() {
  const std::filesystem::path path = module_path();
  // RTLD_GLOBAL: OpenMPI loads its own components later, and they look for its symbols in the
  // global scope. The module stays loaded until the program ends (MPI's libraries register exit
  // handlers).
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (module == nullptr) {
    const char* why = dlerror();
    fail_runtime("--mpi: cannot load mcswarm's MPI module {}: {} (it is built next to the program when MPI is found)",
                 path.string(), why != nullptr ? why : "unknown reason");
  }
  void* symbol = dlsym(module, kMpiModuleEntryPoint);
  if (symbol == nullptr) fail_runtime("--mpi: {} has no entry point {}: it is not this mcswarm's MPI module", path.string(), kMpiModuleEntryPoint);
  return std::bit_cast<EntryPoint>(symbol);
}

}  // namespace

std::optional<StudyOutcome> run_study_with_mpi_module(const ConfigSource& source, const StudyOptions& options) {
  static const EntryPoint entry = load_entry_point();
  std::optional<StudyOutcome> outcome;
  entry(&source, &options, &outcome);
  return outcome;
}

}  // namespace mcswarm::cli
