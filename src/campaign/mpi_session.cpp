// The MPI job of `ismc sweep` (campaign/sweep.hpp). MPI is an optional build dependency (ISMC_HAVE_MPI); it is
// initialised only when a launcher started the process, so that a plain run never loads an MPI environment.
#include <cstdlib>

#include "ismc/campaign/sweep.hpp"

#if ISMC_HAVE_MPI
#include <mpi.h>
#endif

namespace ismc {

namespace {

/// Variables that the launchers in use set in every process they start (Open MPI's mpirun, MPICH's Hydra,
/// PMIx-based launchers, Slurm's srun with --mpi).
bool launched_by_mpi() noexcept {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

}  // namespace

bool MpiSession::available() noexcept { return ISMC_HAVE_MPI != 0; }

MpiSession::MpiSession() {
#if ISMC_HAVE_MPI
  if (!launched_by_mpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised == 0) MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  active_ = true;
#endif
}

MpiSession::~MpiSession() {
#if ISMC_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

void MpiSession::barrier() const {
#if ISMC_HAVE_MPI
  if (active_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void MpiSession::abort(int code) const noexcept {
#if ISMC_HAVE_MPI
  if (active_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::_Exit(code);
}

int MpiSession::max_over_ranks(int value) const {
#if ISMC_HAVE_MPI
  if (active_) {
    int out = value;
    MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out;
  }
#endif
  return value;
}

}  // namespace ismc
