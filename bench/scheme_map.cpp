// The scheme map: every gas scheme (flux x reconstruction x time integrator) at CFL numbers from
// 0.1 to 1.6 on three problems with exact solutions — Sod's shock tube, a Mach 1.66 moving shock
// (1-D, 400 cells) and the isentropic vortex carried once through a periodic box (40 x 40) —
// recording whether each run finishes, its L1 density error, its oscillation (1-D: total
// variation above the exact solution's) and its cost. One CSV row per run; serial.
// bench/scheme_map.py charts it and marks where each scheme stops being stable.
//   build/bench/scheme_map [--out FILE.csv] [--problem sod|moving_shock|isentropic_vortex]

#include <mpi.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "support/scheme_trial.hpp"

namespace {

const std::vector<double> kCfl = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7,
                                  0.8, 0.9, 1.0, 1.1, 1.2, 1.4, 1.6};

// The failure message without commas, quotes and newlines, for one CSV field.
std::string csv_field(std::string text) {
  for (char& c : text)
    if (c == ',' || c == '\n' || c == '"') c = ';';
  return text;
}

// The map; returns the exit code.
int run_map(int argc, char** argv) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  std::string out_path, only;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if ((arg == "--out" || arg == "--problem") && k + 1 < argc) {
      (arg == "--out" ? out_path : only) = argv[++k];
    } else {
      std::fprintf(stderr,
                   "scheme_map: unknown argument '%s'\nusage: %s [--out FILE.csv] "
                   "[--problem sod|moving_shock|isentropic_vortex]\n",
                   arg.c_str(), argv[0]);
      return 1;
    }
  }
  if (ranks != 1) {
    std::fprintf(stderr, "scheme_map: runs serially (got %d MPI ranks)\n", ranks);
    return 1;
  }
  if (!only.empty() && only != "sod" && only != "moving_shock" && only != "isentropic_vortex") {
    std::fprintf(stderr, "scheme_map: --problem: unknown problem '%s'\n", only.c_str());
    return 1;
  }
  FILE* out = out_path.empty() ? stdout : std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "scheme_map: cannot open '%s' for writing\n", out_path.c_str());
    return 1;
  }
  std::fprintf(out,
               "problem,flux,reconstruction,integrator,cfl,completed,l1_rho,tv_excess,steps,"
               "cell_stage_updates,seconds,failure\n");
  for (const char* problem : {"sod", "moving_shock", "isentropic_vortex"}) {
    if (!only.empty() && only != problem) continue;
    for (const auto& flux : cfd::kFluxSchemes)
      for (const auto& reconstruction : cfd::kReconstructions)
        for (const auto& integrator : cfd::kTimeIntegrators)
          for (const double cfl : kCfl) {
            cfd::Numerics numerics;
            numerics.flux = flux.value;
            numerics.reconstruction = reconstruction.value;
            numerics.time_integrator = integrator.value;
            numerics.cfl = cfl;
            const cfd_test::SchemeTrial t = cfd_test::run_map_trial(problem, numerics);
            std::fprintf(out, "%s,%s,%s,%s,%.2f,%d,%.6e,%.6e,%ld,%.6e,%.6e,%s\n", problem,
                         flux.name, reconstruction.name, integrator.name, cfl, t.completed ? 1 : 0,
                         t.l1_rho, t.tv_excess, t.steps, t.cell_stage_updates, t.seconds,
                         csv_field(t.failure).c_str());
            std::fflush(out);
          }
  }
  if (out != stdout) std::fclose(out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int code = 1;
  try {
    code = run_map(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "scheme_map: %s\n", error.what());
  }
  MPI_Finalize();
  return code;
}
