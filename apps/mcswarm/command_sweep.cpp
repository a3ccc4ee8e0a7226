// `mcswarm sweep`: every run of a config's sweep into a result store, in parallel, resumably, by
// any number of processes at once (they share the work through claims in the store), as one shard
// of a job array (--shard), or over MPI (--mpi, when built with MPI).
#include <fmt/format.h>

#include <memory>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/core/error.hpp"
#include "sweep_options.hpp"
#ifdef MCSWARM_HAVE_MPI
#include "mpi_module.hpp"
#endif

namespace mcswarm::cli {
namespace {

struct SweepCommandOptions {
  ConfigOptions config;
  StudyCliOptions study;
  std::string database;
  bool mpi = false;
};

void run_sweep_command(const SweepCommandOptions& options) {
  if (!options.mpi) {
    report_study(run_study_with_progress(options.config.source(), options.study, options.database), options.database);
    return;
  }
#ifdef MCSWARM_HAVE_MPI
  const auto outcome =
      run_study_with_mpi_module(options.study.apply(options.config.source()), options.study.study_options(options.database));
  if (outcome) report_study(*outcome, options.database);  // rank 0
#else
  fail("--mpi: this mcswarm was built without MPI; install OpenMPI (scripts/ensure-deps.sh installs libopenmpi-dev "
       "and openmpi-bin) and rebuild");
#endif
}

void add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "sweep",
      "Run the runs of the config's sweep axes (by default the paper's 4 policies x 4 k x 100 arenas) that the "
      "SQLite result store does not hold yet; run it again after an interruption to finish the rest, or with a larger "
      "sweep to grow the study. Several sweeps on one store share the work");
  options->config.add_to(*command, /*run_overrides=*/false);
  command->add_option("--db", options->database, "The result store (SQLite); created if missing")->required();
  options->study.add_to(*command);
  command->add_flag("--mpi", options->mpi,
                    "Run under MPI (mpirun -n N mcswarm sweep --mpi ...): rank 0 owns the store and hands runs out, "
                    "the other ranks compute them with --jobs threads each");
  command->callback([options] { run_sweep_command(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(30, mcswarm::cli::add_sweep_command)
