#pragma once
// One run of a gas scheme at one CFL number on a problem with an exact solution: did it finish,
// how far it ends from the exact solution, how much it oscillates, what it cost. Shared by the
// scheme map (bench/scheme_map.cpp) and the test of its stability limits
// (tests/cfd/test_stability_limits.cpp). Serial: the runs index the whole grid, so they refuse
// more than one MPI rank.

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "support/riemann_problems.hpp"
#include "support/smooth_problems.hpp"

namespace cfd_test {

struct SchemeTrial {
  bool completed = false;
  bool unphysical = false;  // stopped by the solver's unphysical-state check
  std::string failure;      // why not completed (the solver's message), empty if completed
  double l1_rho = std::numeric_limits<double>::quiet_NaN();  // L1(rho - rho_exact) per unit size
  // 1-D only: TV(rho) / TV(rho_exact at the cell centres) - 1; > 0 means spurious oscillations.
  double tv_excess = std::numeric_limits<double>::quiet_NaN();
  long steps = 0;
  double cell_stage_updates = 0.0;
  double seconds = 0.0;
};

namespace detail {

// Advances to t_end. A run whose stable time step falls below 1/20 of its first (the wave
// speeds blowing up) is stopped as failed rather than left to crawl.
inline void advance_to(cfd::GasSolver& solver, double t_end, SchemeTrial& trial) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks != 1) throw std::runtime_error("scheme trials run on one MPI rank");
  const auto start = std::chrono::steady_clock::now();
  const double first_dt = solver.stable_time_step();
  try {
    while (solver.time() < t_end * (1.0 - 1e-14)) {
      const double stable_dt = solver.stable_time_step();
      if (!(stable_dt > first_dt / 20.0)) {
        trial.failure =
            "time step fell below 1/20 of the first at t = " + std::to_string(solver.time());
        break;
      }
      solver.advance(std::min(stable_dt, t_end - solver.time()));
      ++trial.steps;
    }
    trial.completed = trial.failure.empty();
  } catch (const cfd::UnphysicalState& error) {
    trial.unphysical = true;
    trial.failure = error.what();
  }
  trial.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const cfd::Grid& grid = solver.grid();
  trial.cell_stage_updates = static_cast<double>(trial.steps) * grid.nx * grid.ny *
                             static_cast<double>(solver.stages_per_step());
}

inline cfd::GasSolverConfig config_for(const cfd::Grid& grid, double gamma, double R,
                                       const cfd::Numerics& numerics, cfd::BoundaryType sides) {
  cfd::GasSolverConfig config;
  config.grid = grid;
  config.gas = cfd::CaloricallyPerfectGas{gamma, R};
  config.numerics = numerics;
  for (auto& bc : config.boundary) bc.type = sides;
  return config;
}

}  // namespace detail

/// `problem` on nx cells with `numerics` (outflow at both ends).
inline SchemeTrial run_trial(const RiemannProblem& problem, const cfd::Numerics& numerics, int nx) {
  const double dx = (problem.x_max - problem.x_min) / nx;
  cfd::GasSolver solver(
      detail::config_for({nx, 1, problem.x_min, problem.x_max, 0.0, dx}, problem.gamma, problem.R,
                         numerics, cfd::BoundaryType::outflow),
      MPI_COMM_WORLD);
  solver.set_state(
      [&](double x, double) { return x < problem.x_split ? problem.left : problem.right; });
  SchemeTrial trial;
  detail::advance_to(solver, problem.t_end, trial);
  if (!trial.completed) return trial;
  double l1 = 0.0, tv = 0.0, tv_exact = 0.0, previous = 0.0, previous_exact = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double rho = solver.rho()[solver.index(i, 0)];
    const double exact = problem.exact(solver.grid().x_centre(i)).rho;
    l1 += std::abs(rho - exact) * dx;
    if (i > 0) tv += std::abs(rho - previous), tv_exact += std::abs(exact - previous_exact);
    previous = rho, previous_exact = exact;
  }
  trial.l1_rho = l1 / (problem.x_max - problem.x_min);
  trial.tv_excess = tv / tv_exact - 1.0;
  if (!std::isfinite(l1)) trial.completed = false, trial.failure = "non-finite density";
  return trial;
}

/// `problem` on n x n cells with `numerics` (periodic box).
inline SchemeTrial run_trial(const SmoothProblem& problem, const cfd::Numerics& numerics, int n) {
  cfd::GasSolver solver(
      detail::config_for({n, n, problem.x_min, problem.x_max, problem.y_min, problem.y_max},
                         kSmoothGamma, 1.0, numerics, cfd::BoundaryType::periodic),
      MPI_COMM_WORLD);
  solver.set_state(problem.initial);
  SchemeTrial trial;
  detail::advance_to(solver, problem.t_end, trial);
  if (!trial.completed) return trial;
  const cfd::Grid& grid = solver.grid();
  const double area_fraction =
      grid.cell_volume() / ((grid.x_max - grid.x_min) * (grid.y_max - grid.y_min));
  double l1 = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double exact = problem.exact(grid.x_centre(i), grid.y_centre(j)).rho;
      l1 += std::abs(solver.rho()[solver.index(i, j)] - exact) * area_fraction;
    }
  trial.l1_rho = l1;
  if (!std::isfinite(l1)) trial.completed = false, trial.failure = "non-finite density";
  return trial;
}

/// The scheme map's problems on its grids: "sod" and "moving_shock" on 400 cells,
/// "isentropic_vortex" on 40 x 40.
inline SchemeTrial run_map_trial(const std::string& problem, const cfd::Numerics& numerics) {
  if (problem == "sod") return run_trial(sod(), numerics, 400);
  if (problem == "moving_shock") return run_trial(moving_shock(), numerics, 400);
  if (problem == "isentropic_vortex") return run_trial(isentropic_vortex(), numerics, 40);
  throw std::invalid_argument("scheme map: unknown problem '" + problem + "'");
}

}  // namespace cfd_test
