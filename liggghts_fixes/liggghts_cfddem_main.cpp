// liggghts_cfddem: the LIGGGHTS executable with this project's fix styles registered.
//
// Same command line as LIGGGHTS' own binary (-in, -var, -log, -echo, -screen, ...): the LAMMPS
// constructor parses it, we add our styles, then the input script runs.

#include <mpi.h>

#include <cstdio>

// clang-format off
#include "input.h"
#include "lammps.h"
// clang-format on

#include "liggghts_fixes/register_fixes.h"

int main(int argc, char** argv) {
  // LIGGGHTS' screen is stdout: an error it stops with MPI_Abort must not stay in the buffer.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  MPI_Init(&argc, &argv);
  auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  register_cfddem_fix_styles(lmp);
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
