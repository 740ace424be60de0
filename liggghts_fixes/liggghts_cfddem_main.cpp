// liggghts_cfddem: the LIGGGHTS executable with this project's fix styles registered.
//
// Same command line as LIGGGHTS' own binary (-in, -var, -log, -echo, -screen, ...): the LAMMPS
// constructor parses it, we add our styles, then the input script runs.

#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

// clang-format off
#include "input.h"
#include "lammps.h"
// clang-format on

#include "liggghts_fixes/register_fixes.h"

int main(int argc, char** argv) {
  // LIGGGHTS' screen is stdout: an error it stops with MPI_Abort must not stay in the buffer.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  MPI_Init(&argc, &argv);
  // LIGGGHTS opens a directory as its input script, reads nothing from it and exits with 0.
  for (int k = 1; k + 1 < argc; ++k) {
    std::error_code error;
    if ((std::strcmp(argv[k], "-in") == 0 || std::strcmp(argv[k], "-i") == 0) &&
        std::filesystem::is_directory(argv[k + 1], error)) {
      int rank = 0;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      if (rank == 0)
        std::fprintf(stderr, "ERROR: -in %s: is a directory, not an input script\n", argv[k + 1]);
      MPI_Finalize();
      return 1;
    }
  }
  auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  register_cfddem_fix_styles(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
