// Verification of the gas solver against exact solutions of 1-D Riemann problems (Sod, Lax) and
// a single Mach 1.66 moving shock: L1 errors of rho, u, p on a sequence of grids, observed orders
// of accuracy, and the ranking of the schemes (MUSCL beats first order, every flux converges).
// The measured numbers are tabulated in docs/verification.md.

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "support/exact_riemann.hpp"
#include "support/mpi_rank.hpp"
#include "support/riemann_problems.hpp"

namespace {

using cfd::BoundaryType;
using cfd::FluxScheme;
using cfd::GasPrimitive;
using cfd::Reconstruction;
using cfd::TimeIntegrator;
using cfd_test::lax;
using cfd_test::moving_shock;
using cfd_test::PrimitiveState1D;
using cfd_test::RiemannProblem;
using cfd_test::sod;

struct Scheme {
  FluxScheme flux;
  Reconstruction reconstruction;
  TimeIntegrator time_integrator;
  std::string name;
};

const Scheme kSlau2Minmod{FluxScheme::slau2, Reconstruction::muscl_minmod, TimeIntegrator::rk3,
                          "SLAU2 + MUSCL-minmod + RK3"};
const Scheme kHllcMinmod{FluxScheme::hllc, Reconstruction::muscl_minmod, TimeIntegrator::rk3,
                         "HLLC + MUSCL-minmod + RK3"};
const Scheme kRusanovMinmod{FluxScheme::rusanov, Reconstruction::muscl_minmod, TimeIntegrator::rk3,
                            "Rusanov + MUSCL-minmod + RK3"};
const Scheme kSlau2FirstOrder{FluxScheme::slau2, Reconstruction::first_order, TimeIntegrator::rk3,
                              "SLAU2 + first order + RK3"};

struct L1Error {
  double rho = 0.0, u = 0.0, p = 0.0;
};

/// Runs `problem` with `scheme` on nx cells to t_end and returns the L1 errors
/// sum |q - q_exact(x_i)| dx over the cells.
L1Error run_and_measure(const RiemannProblem& problem, const Scheme& scheme, int nx) {
  cfd::GasSolverConfig config;
  config.grid.nx = nx;
  config.grid.ny = 1;
  config.grid.x_min = problem.x_min;
  config.grid.x_max = problem.x_max;
  config.grid.y_min = 0.0;
  config.grid.y_max = config.grid.dx();
  config.gas = cfd::CaloricallyPerfectGas{problem.gamma, problem.R};
  config.numerics.flux = scheme.flux;
  config.numerics.reconstruction = scheme.reconstruction;
  config.numerics.time_integrator = scheme.time_integrator;
  config.numerics.cfl = 0.5;
  config.boundary[cfd::kXMin] = {BoundaryType::outflow, {}};
  config.boundary[cfd::kXMax] = {BoundaryType::outflow, {}};
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  solver.set_state(
      [&](double x, double) { return x < problem.x_split ? problem.left : problem.right; });
  while (solver.time() < problem.t_end * (1.0 - 1e-14)) {
    const double dt = std::min(solver.stable_time_step(), problem.t_end - solver.time());
    solver.advance(dt);
  }
  EXPECT_NEAR(solver.time(), problem.t_end, 1e-12 * problem.t_end);

  L1Error error;
  const cfd::Grid& grid = solver.grid();
  const double dx = grid.dx();
  for (int i = 0; i < grid.nx; ++i) {
    if (!solver.slab().owns_column(i)) continue;
    const int c = solver.index(i - solver.slab().i_begin, 0);
    const PrimitiveState1D exact = problem.exact(grid.x_centre(i));
    error.rho += std::abs(solver.rho()[c] - exact.rho) * dx;
    error.u += std::abs(solver.u()[c] - exact.u) * dx;
    error.p += std::abs(solver.p()[c] - exact.p) * dx;
  }
  double sums[3] = {error.rho, error.u, error.p};
  MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return {sums[0], sums[1], sums[2]};
}

const std::vector<int> kGrids = {100, 200, 400, 800};

struct Study {
  std::vector<L1Error> errors;  // one per grid of kGrids
  static double order(double coarse, double fine) { return std::log2(coarse / fine); }
  L1Error order_at(size_t fine) const {
    const L1Error& c = errors[fine - 1];
    const L1Error& f = errors[fine];
    return {order(c.rho, f.rho), order(c.u, f.u), order(c.p, f.p)};
  }
  /// Order fitted by least squares over all grids: the slope of log e against log(1/dx).
  L1Error fitted_order() const {
    auto fit = [this](double L1Error::*member) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      const double n = static_cast<double>(errors.size());
      for (size_t k = 0; k < errors.size(); ++k) {
        const double x = std::log(static_cast<double>(kGrids[k]));
        const double y = std::log(errors[k].*member);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
      }
      return -(n * sxy - sx * sy) / (n * sxx - sx * sx);
    };
    return {fit(&L1Error::rho), fit(&L1Error::u), fit(&L1Error::p)};
  }
};

Study convergence_study(const RiemannProblem& problem, const Scheme& scheme) {
  Study study;
  const int rank = cfd_test::world_rank();
  if (rank == 0)
    std::printf("%s, %s\n%6s %13s %6s %13s %6s %13s %6s\n", problem.name.c_str(),
                scheme.name.c_str(), "nx", "L1(rho)", "order", "L1(u)", "order", "L1(p)", "order");
  for (size_t k = 0; k < kGrids.size(); ++k) {
    study.errors.push_back(run_and_measure(problem, scheme, kGrids[k]));
    const L1Error& e = study.errors.back();
    if (rank != 0) continue;
    if (k == 0) {
      std::printf("%6d %13.5e %6s %13.5e %6s %13.5e %6s\n", kGrids[k], e.rho, "", e.u, "", e.p, "");
    } else {
      const L1Error o = study.order_at(k);
      std::printf("%6d %13.5e %6.3f %13.5e %6.3f %13.5e %6.3f\n", kGrids[k], e.rho, o.rho, e.u, o.u,
                  e.p, o.p);
    }
  }
  const L1Error fit = study.fitted_order();
  if (rank == 0)
    std::printf("  least-squares order: rho %.3f, u %.3f, p %.3f\n", fit.rho, fit.u, fit.p);
  return study;
}

/// Every error falls on every refinement, and the fitted orders lie in [low, high].
void expect_converges(const Study& study, double low, double high) {
  for (size_t k = 1; k < study.errors.size(); ++k) {
    EXPECT_LT(study.errors[k].rho, study.errors[k - 1].rho) << "grid " << kGrids[k];
    EXPECT_LT(study.errors[k].u, study.errors[k - 1].u) << "grid " << kGrids[k];
    EXPECT_LT(study.errors[k].p, study.errors[k - 1].p) << "grid " << kGrids[k];
  }
  const L1Error fit = study.fitted_order();
  for (double order : {fit.rho, fit.u, fit.p}) {
    EXPECT_GE(order, low);
    EXPECT_LE(order, high);
  }
}

// The orders alone let a more dissipative scheme through (swapped kappa weights or a fully upwind
// MUSCL keep orders 0.65-1.1, with 13-80 % larger errors), so the finest-grid errors are bounded
// 10 % above the values measured (docs/verification.md).
constexpr double kErrorMargin = 1.1;

/// L1(rho), L1(u), L1(p) on the finest grid below kErrorMargin times the measured values.
void expect_finest_errors_below(const Study& study, const L1Error& measured) {
  const L1Error& finest = study.errors.back();
  EXPECT_LT(finest.rho, kErrorMargin * measured.rho);
  EXPECT_LT(finest.u, kErrorMargin * measured.u);
  EXPECT_LT(finest.p, kErrorMargin * measured.p);
}

TEST(RiemannConvergence, SodSlau2MusclMinmod) {
  const Study study = convergence_study(sod(), kSlau2Minmod);
  expect_converges(study, 0.6, 1.2);
  expect_finest_errors_below(study, {6.80654e-04, 1.20223e-03, 4.01666e-04});
  // The finest grid is already accurate: 1 % of the density jump over the domain length.
  EXPECT_LT(study.errors.back().rho, 0.01 * (1.0 - 0.125));
}

TEST(RiemannConvergence, LaxSlau2MusclMinmod) {
  const Study study = convergence_study(lax(), kSlau2Minmod);
  expect_converges(study, 0.6, 1.2);
  expect_finest_errors_below(study, {2.85757e-03, 1.50829e-03, 1.98078e-03});
}

TEST(RiemannConvergence, MovingShockSlau2MusclMinmod) {
  // A lone shock is captured over a fixed number of cells: first order in L1, exactly.
  const Study study = convergence_study(moving_shock(), kSlau2Minmod);
  expect_converges(study, 0.9, 1.1);
  expect_finest_errors_below(study, {1.02109e-03, 1.97933e-01, 1.27702e+02});
}

TEST(RiemannConvergence, OtherFluxesConverge) {
  struct Run {
    RiemannProblem problem;
    Scheme scheme;
    L1Error finest;  // measured
  };
  for (const Run& run :
       {Run{sod(), kHllcMinmod, {7.03916e-04, 1.23490e-03, 4.29011e-04}},
        Run{sod(), kRusanovMinmod, {9.24182e-04, 1.45776e-03, 5.59292e-04}},
        Run{lax(), kHllcMinmod, {2.89653e-03, 1.58324e-03, 1.97124e-03}},
        Run{lax(), kRusanovMinmod, {3.64461e-03, 1.98132e-03, 2.40650e-03}},
        Run{moving_shock(), kHllcMinmod, {1.17099e-03, 2.25953e-01, 1.45184e+02}},
        Run{moving_shock(), kRusanovMinmod, {1.31816e-03, 2.31070e-01, 1.47318e+02}}}) {
    SCOPED_TRACE(run.problem.name + ", " + run.scheme.name);
    const Study study = convergence_study(run.problem, run.scheme);
    expect_converges(study, 0.55, 1.2);
    expect_finest_errors_below(study, run.finest);
  }
}

TEST(RiemannConvergence, FirstOrderConvergesSlowerThanMuscl) {
  struct Run {
    RiemannProblem problem;
    L1Error first_order_finest;  // measured
  };
  for (const Run& run : {Run{sod(), {4.74312e-03, 6.47296e-03, 3.17103e-03}},
                         Run{lax(), {1.49949e-02, 9.93682e-03, 1.22628e-02}}}) {
    const RiemannProblem& problem = run.problem;
    SCOPED_TRACE(problem.name);
    const Study muscl = convergence_study(problem, kSlau2Minmod);
    const Study first = convergence_study(problem, kSlau2FirstOrder);
    expect_converges(first, 0.45, 1.0);
    expect_finest_errors_below(first, run.first_order_finest);
    // Smearing of the contact dominates: its width grows like sqrt(t dx) at first order and like
    // (t dx^2)^(1/3) at second order, so the density error falls more slowly at first order.
    EXPECT_LT(first.fitted_order().rho, muscl.fitted_order().rho);
    for (size_t k = 0; k < kGrids.size(); ++k) {
      EXPECT_GT(first.errors[k].rho, 1.5 * muscl.errors[k].rho) << "grid " << kGrids[k];
      EXPECT_GT(first.errors[k].u, muscl.errors[k].u) << "grid " << kGrids[k];
      EXPECT_GT(first.errors[k].p, muscl.errors[k].p) << "grid " << kGrids[k];
    }
  }
  // On a lone shock both are first order; MUSCL has the smaller error constant.
  const Study muscl = convergence_study(moving_shock(), kSlau2Minmod);
  const Study first = convergence_study(moving_shock(), kSlau2FirstOrder);
  expect_finest_errors_below(first, {4.08972e-03, 7.59125e-01, 5.10256e+02});
  for (size_t k = 0; k < kGrids.size(); ++k)
    EXPECT_GT(first.errors[k].p, 1.5 * muscl.errors[k].p) << "grid " << kGrids[k];
}

/// The exact solver the errors are measured against reproduces Sod's published star state
/// (Toro, table 4.2: p* = 0.30313, u* = 0.92745), so the reference itself is right.
TEST(RiemannConvergence, ReferenceSolutionIsSodsStarState) {
  const cfd_test::ExactRiemannSolver exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  EXPECT_NEAR(exact.star_pressure(), 0.30313, 1e-5);
  EXPECT_NEAR(exact.star_velocity(), 0.92745, 1e-5);
}

}  // namespace
