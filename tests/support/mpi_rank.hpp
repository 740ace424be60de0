#pragma once
// This process's rank in MPI_COMM_WORLD: the tests print their tables on rank 0 only.

#include <mpi.h>

namespace cfd_test {

inline int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

}  // namespace cfd_test
