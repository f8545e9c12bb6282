// The ranks of an MPI run (`mpirun -n N gaitspace sweep ...`, built with -DGAITSPACE_MPI=ON):
// each rank judges one shard of the sweep (id % N == rank) into its own CSV, and rank 0 merges
// the shards into OUT.csv (experiments/results_merge.h), so the result is the file one process
// writes. Without GAITSPACE_MPI, or run without mpirun, there is one rank and these do nothing.
#pragma once

namespace gaitspace::cli {

struct Ranks {
  int rank = 0;
  int size = 1;
};

void InitRanks(int* argc, char*** argv);  // once, first thing in main
void FinalizeRanks();                      // once, last
Ranks CurrentRanks();
void BarrierRanks();
// values[i] = sum over ranks of values[i] (every rank gets the sums).
void SumOverRanks(int* values, int count);

}  // namespace gaitspace::cli
