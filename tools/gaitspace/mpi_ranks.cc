#include "mpi_ranks.h"

#ifdef GAITSPACE_MPI
#include <cstdlib>

#include <mpi.h>
#endif

namespace gaitspace::cli {

#ifdef GAITSPACE_MPI
namespace {

// MPI is started only under a launcher (OpenMPI's mpirun sets OMPI_COMM_WORLD_SIZE, PMIx
// launchers PMIX_RANK, MPICH's PMI_SIZE): a plain `gaitspace check` needs none of it, and a
// singleton MPI_Init would fork OpenMPI's daemon for every command.
bool g_mpi = false;

bool UnderLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_SIZE") != nullptr;
}

}  // namespace

void InitRanks(int* argc, char*** argv) {
  g_mpi = UnderLauncher();
  if (g_mpi) MPI_Init(argc, argv);
}
void FinalizeRanks() {
  if (g_mpi) MPI_Finalize();
}
Ranks CurrentRanks() {
  Ranks r;
  if (!g_mpi) return r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &r.size);
  return r;
}
void BarrierRanks() {
  if (g_mpi) MPI_Barrier(MPI_COMM_WORLD);
}
void SumOverRanks(int* values, int count) {
  if (g_mpi) MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
}
#else
void InitRanks(int*, char***) {}
void FinalizeRanks() {}
Ranks CurrentRanks() { return {}; }
void BarrierRanks() {}
void SumOverRanks(int*, int) {}
#endif

}  // namespace gaitspace::cli
