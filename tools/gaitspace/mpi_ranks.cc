#include "mpi_ranks.h"

#ifdef GAITSPACE_MPI
#include <mpi.h>
#endif

namespace gaitspace::cli {

#ifdef GAITSPACE_MPI
void InitRanks(int* argc, char*** argv) { MPI_Init(argc, argv); }
void FinalizeRanks() { MPI_Finalize(); }
Ranks CurrentRanks() {
  Ranks r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &r.size);
  return r;
}
void BarrierRanks() { MPI_Barrier(MPI_COMM_WORLD); }
void SumOverRanks(int* values, int count) { MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_INT, MPI_SUM, MPI_COMM_WORLD); }
#else
void InitRanks(int*, char***) {}
void FinalizeRanks() {}
Ranks CurrentRanks() { return {}; }
void BarrierRanks() {}
void SumOverRanks(int*, int) {}
#endif

}  // namespace gaitspace::cli
