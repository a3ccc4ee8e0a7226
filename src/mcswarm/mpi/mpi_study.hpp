// A study over MPI: `mpirun -n N mcswarm sweep --mpi --db results.sqlite ...`.
//
// Rank 0 owns the store: it plans the study (experiment/study.hpp), opens the store, claims runs
// like any other sweep (so an MPI job, plain sweeps and other MPI jobs can share one store), hands
// them out one at a time to whichever worker asks (runs differ in cost by up to 2x, so a static
// split would leave ranks idle), stores each result in one transaction as it arrives and draws the
// progress. Ranks 1..N-1 are workers: each computes the study's expansion itself (cheap; rank 0
// only sends a run's position and id, and the worker checks that its own run there has that id),
// runs what it is given on --jobs threads, and sends the records back. With one rank, rank 0 runs
// the study itself like `mcswarm sweep`.
//
// Killing the job at any moment loses at most the runs in progress: every stored run is a
// committed transaction, and the claims of a dead rank 0 are taken over by the next sweep on that
// machine at once (its pid is gone), or after the heartbeat timeout from another machine.
//
// Messages (MPI_COMM_WORLD, MPI_BYTE; the nodes must share a byte order and a double format):
//   worker -> 0  kRequest  (empty)                      a thread wants a run
//   0 -> worker  kWork     position (u64) + run id      compute this run
//   0 -> worker  kRetry    (empty)                      nothing now: only runs claimed elsewhere are left
//   0 -> worker  kStop     (empty)                      nothing left (or stopping)
//   worker -> 0  kResult   a serialized RunRecord       a finished run
//   worker -> 0  kFailure  message                      a run (or the worker) failed
//   worker -> 0  kDone     (empty)                      this worker sends nothing more
// Waiting is by polling with short sleeps, never a blocking call that spins, so that an idle rank 0
// (or a worker waiting for its next run) does not take a core from the workers.
#pragma once

#include <optional>

#include "mcswarm/experiment/study.hpp"

namespace mcswarm {

/// Runs the study of `source` over MPI_COMM_WORLD (initialising and finalising MPI). Returns the
/// outcome on rank 0 and nothing on the other ranks. Throws Error on rank 0 for the study's
/// failures, on a worker only for its own failure to start.
std::optional<StudyOutcome> run_study_mpi(const ConfigSource& source, const StudyOptions& options);

/// The entry point of the MPI module (mcswarm-mpi.so, built from this directory), which the program
/// loads only for `sweep --mpi` (apps/mcswarm/mpi_module.hpp): *outcome = run_study_mpi(*source,
/// *options); Errors propagate as they are. C linkage, so that the program finds it by this name.
extern "C" void mcswarm_run_study_mpi(const ConfigSource* source, const StudyOptions* options,
                                      std::optional<StudyOutcome>* outcome);
inline constexpr const char* kMpiModuleEntryPoint = "mcswarm_run_study_mpi";

}  // namespace mcswarm
