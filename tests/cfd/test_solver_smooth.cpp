// Order of accuracy of the gas solver on smooth 2-D flows, where a MUSCL + RK3 scheme should be
// second order: a density wave advected diagonally through a periodic box (uniform pressure and
// velocity, so the exact solution is the initial field translated), and an isentropic vortex
// carried diagonally through a periodic box (a smooth flow in which all four equations are
// coupled). The measured numbers are tabulated in docs/verification.md.

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "support/mpi_rank.hpp"
#include "support/smooth_problems.hpp"

namespace {

using cfd::BoundaryType;
using cfd::FluxScheme;
using cfd::GasPrimitive;
using cfd::Reconstruction;
using cfd::TimeIntegrator;
using cfd_test::density_wave;
using cfd_test::isentropic_vortex;
using cfd_test::SmoothProblem;

constexpr double kGamma = cfd_test::kSmoothGamma;

struct Scheme {
  FluxScheme flux;
  Reconstruction reconstruction;
  std::string name;
};

struct Errors {
  double l1_rho = 0.0, linf_rho = 0.0, l1_p = 0.0;
};

Errors run_and_measure(const SmoothProblem& problem, const Scheme& scheme, int n) {
  cfd::GasSolverConfig config;
  config.grid = {n, n, problem.x_min, problem.x_max, problem.y_min, problem.y_max};
  config.gas = cfd::CaloricallyPerfectGas{kGamma, 1.0};
  config.numerics.flux = scheme.flux;
  config.numerics.reconstruction = scheme.reconstruction;
  config.numerics.time_integrator = TimeIntegrator::rk3;
  config.numerics.cfl = 0.5;
  for (auto& bc : config.boundary) bc.type = BoundaryType::periodic;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  solver.set_state(problem.initial);
  while (solver.time() < problem.t_end * (1.0 - 1e-14)) {
    const double dt = std::min(solver.stable_time_step(), problem.t_end - solver.time());
    solver.advance(dt);
  }
  const cfd::Grid& grid = solver.grid();
  const double area = grid.cell_volume() / ((grid.x_max - grid.x_min) * (grid.y_max - grid.y_min));
  Errors e;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) {
      const int c = solver.index(i, j);
      const GasPrimitive exact =
          problem.exact(grid.x_centre(solver.slab().i_begin + i), grid.y_centre(j));
      const double d_rho = std::abs(solver.rho()[c] - exact.rho);
      e.l1_rho += d_rho * area;
      e.linf_rho = std::max(e.linf_rho, d_rho);
      e.l1_p += std::abs(solver.p()[c] - exact.p) * area;
    }
  double sums[2] = {e.l1_rho, e.l1_p};
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &e.linf_rho, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  e.l1_rho = sums[0], e.l1_p = sums[1];
  return e;
}

struct Orders {
  double l1_rho, linf_rho, l1_p;
};

/// The errors on each grid of a study and the orders between consecutive grids.
struct Study {
  std::vector<Errors> errors;
  std::vector<Orders> orders;
};

/// Runs the grids and prints the table.
Study study(const SmoothProblem& problem, const Scheme& scheme, const std::vector<int>& grids) {
  const int rank = cfd_test::world_rank();
  if (rank == 0)
    std::printf("%s, %s + RK3\n%6s %12s %6s %12s %6s %12s %6s\n", problem.name.c_str(),
                scheme.name.c_str(), "n x n", "L1(rho)", "order", "Linf(rho)", "order", "L1(p)",
                "order");
  Study result;
  std::vector<Errors>& errors = result.errors;
  std::vector<Orders>& orders = result.orders;
  for (int n : grids) {
    errors.push_back(run_and_measure(problem, scheme, n));
    const Errors& f = errors.back();
    if (errors.size() == 1) {
      if (rank == 0)
        std::printf("%6d %12.4e %6s %12.4e %6s %12.4e %6s\n", n, f.l1_rho, "", f.linf_rho, "",
                    f.l1_p, "");
      continue;
    }
    const Errors& c = errors[errors.size() - 2];
    orders.push_back({std::log2(c.l1_rho / f.l1_rho), std::log2(c.linf_rho / f.linf_rho),
                      std::log2(c.l1_p / f.l1_p)});
    const Orders& o = orders.back();
    if (rank == 0)
      std::printf("%6d %12.4e %6.3f %12.4e %6.3f %12.4e %6.3f\n", n, f.l1_rho, o.l1_rho, f.linf_rho,
                  o.linf_rho, f.l1_p, o.l1_p);
  }
  return result;
}

const Scheme kSlau2Minmod{FluxScheme::slau2, Reconstruction::muscl_minmod, "SLAU2 + MUSCL-minmod"};
const Scheme kSlau2VanLeer{FluxScheme::slau2, Reconstruction::muscl_van_leer,
                           "SLAU2 + MUSCL-van Leer"};
const Scheme kHllcMinmod{FluxScheme::hllc, Reconstruction::muscl_minmod, "HLLC + MUSCL-minmod"};
const Scheme kSlau2FirstOrder{FluxScheme::slau2, Reconstruction::first_order,
                              "SLAU2 + first order"};

// Observed L1 orders of MUSCL-minmod (kappa = 1/3) rise from 2.13 to 2.39 over these grids: a
// pre-asymptotic value, which shows neither second nor third order. Unlimited, the kappa = 1/3
// scheme measured 3.00 on this wave (an experiment, docs/verification.md); minmod drops it to
// first order at every extremum (Linf order 1.6), and the L1 order lies between. The initial
// point values do not limit it: started from exact cell averages, the errors differ by < 1.3 %.
// The upper bounds only catch a broken measurement.
void expect_second_order(const std::vector<Orders>& orders) {
  EXPECT_GT(orders.back().l1_rho, 1.8);
  EXPECT_LT(orders.back().l1_rho, 3.1);
}

// The orders alone let a more dissipative scheme through (swapped kappa weights or a fully upwind
// MUSCL still measure orders 1.8-1.9 on the density wave, with 1.7-13x the errors), so the errors
// themselves are bounded, grid by grid, 15 % above the values measured (docs/verification.md).
constexpr double kErrorMargin = 1.15;

/// The error `member` of every grid of `study` below kErrorMargin times its measured value.
void expect_errors_below(const Study& study, double Errors::*member,
                         const std::vector<double>& measured) {
  ASSERT_EQ(study.errors.size(), measured.size());
  for (size_t k = 0; k < measured.size(); ++k)
    EXPECT_LT(study.errors[k].*member, kErrorMargin * measured[k]) << "grid " << k;
}

/// With uniform p and velocity, the moving contact keeps the pressure uniform to round-off.
void expect_pressure_stays_uniform(const SmoothProblem& problem, const Scheme& scheme) {
  const Errors e = run_and_measure(problem, scheme, 32);
  EXPECT_LT(e.l1_p, 1e-12);
}

TEST(SmoothConvergence, DensityWaveMusclMinmodIsSecondOrder) {
  const Study result = study(density_wave(), kSlau2Minmod, {16, 32, 64, 128});
  expect_second_order(result.orders);
  expect_errors_below(result, &Errors::l1_rho, {5.0183e-03, 1.1432e-03, 2.4024e-04, 4.5895e-05});
  expect_pressure_stays_uniform(density_wave(), kSlau2Minmod);
}

TEST(SmoothConvergence, DensityWaveMusclVanLeerIsSecondOrder) {
  const Study result = study(density_wave(), kSlau2VanLeer, {16, 32, 64, 128});
  expect_second_order(result.orders);
  expect_errors_below(result, &Errors::l1_rho, {1.0795e-02, 3.6894e-03, 9.5522e-04, 2.3955e-04});
  expect_pressure_stays_uniform(density_wave(), kSlau2VanLeer);
}

TEST(SmoothConvergence, DensityWaveHllcMusclMinmodIsSecondOrder) {
  const Study result = study(density_wave(), kHllcMinmod, {16, 32, 64});
  expect_second_order(result.orders);
  expect_errors_below(result, &Errors::l1_rho, {5.0183e-03, 1.1432e-03, 2.4024e-04});
  expect_pressure_stays_uniform(density_wave(), kHllcMinmod);
}

TEST(SmoothConvergence, DensityWaveFirstOrderIsFirstOrder) {
  const Study result = study(density_wave(), kSlau2FirstOrder, {32, 64, 128});
  EXPECT_GT(result.orders.back().l1_rho, 0.8);
  EXPECT_LT(result.orders.back().l1_rho, 1.2);
  expect_errors_below(result, &Errors::l1_rho, {3.3795e-02, 1.8196e-02, 9.4486e-03});
}

TEST(SmoothConvergence, IsentropicVortexMusclIsSecondOrder) {
  struct Measured {
    Scheme scheme;
    std::vector<double> l1_rho, l1_p;
  };
  for (const Measured& m : {Measured{kSlau2Minmod,
                                     {1.4477e-02, 3.5239e-03, 5.0934e-04},
                                     {2.0134e-02, 5.0822e-03, 7.0093e-04}},
                            Measured{kSlau2VanLeer,
                                     {1.8456e-02, 6.5043e-03, 1.2575e-03},
                                     {2.4908e-02, 9.3209e-03, 1.7723e-03}}}) {
    SCOPED_TRACE(m.scheme.name);
    const Study result = study(isentropic_vortex(), m.scheme, {20, 40, 80});
    EXPECT_GT(result.orders.back().l1_rho, 1.8);
    EXPECT_GT(result.orders.back().l1_p, 1.8);
    expect_errors_below(result, &Errors::l1_rho, m.l1_rho);
    expect_errors_below(result, &Errors::l1_p, m.l1_p);
  }
}

}  // namespace
