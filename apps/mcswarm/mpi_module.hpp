// `mcswarm sweep --mpi` without OpenMPI in every other command: the MPI study (src/mcswarm/mpi) is
// a module next to the program (MCSWARM_MPI_MODULE, mcswarm-mpi.so), loaded only when a sweep asks
// for MPI. A plain run thus maps none of OpenMPI's seven libraries (libmpi, open-rte, open-pal,
// hwloc, libevent twice, libudev: about 1 MB of its resident memory) and spends nothing on loading
// them. Built only with MPI (MCSWARM_HAVE_MPI).
#pragma once

#include <optional>

#include "mcswarm/experiment/study.hpp"

namespace mcswarm::cli {

/// run_study_mpi (mcswarm/mpi/mpi_study.hpp) through the module: loads it (once) and calls it. A
/// module that is missing or cannot be loaded is a runtime Error that names it and says why.
std::optional<StudyOutcome> run_study_with_mpi_module(const ConfigSource& source, const StudyOptions& options);

}  // namespace mcswarm::cli
