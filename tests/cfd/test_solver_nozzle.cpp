// The alpha_g-weighted fluxes against an exact solution: steady subsonic flow through a smooth
// dip of alpha_g is quasi-1-D nozzle flow with alpha_g as the area (the equations of
// cfd/gas_solver.hpp with no particle sources and d(alpha_g)/dt = 0 are the quasi-1-D Euler
// equations with A = alpha_g). Exact: isentropic, total enthalpy constant, mass flux
// alpha_g rho u constant, and the Mach number given by the area-Mach relation
//   A / A* = (1 / M) [2 / (gamma + 1) (1 + (gamma - 1) / 2 M^2)]^((gamma + 1) / (2 (gamma - 1)))
// on its subsonic branch. The measured numbers are tabulated in docs/verification.md.

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "support/mpi_rank.hpp"

namespace {

using cfd::BoundaryType;

constexpr double kGamma = 1.4;
constexpr double kGasConstant = 287.05;       // J/(kg K)
constexpr double kInflowPressure = 101325.0;  // Pa
constexpr double kInflowTemperature = 293.0;  // K
constexpr double kInflowMach = 0.3;
constexpr double kThroatX = 0.5, kDipWidth = 0.1, kDipDepth = 0.3;  // m, m, -

/// alpha_g = 1 - 0.3 exp(-((x - 0.5) / 0.1)^2): 1 to 1e-11 at both ends of the unit tube.
double alpha_g(double x) {
  const double s = (x - kThroatX) / kDipWidth;
  return 1.0 - kDipDepth * std::exp(-s * s);
}

/// A / A* of isentropic flow at Mach M.
double area_ratio(double mach) {
  const double exponent = (kGamma + 1.0) / (2.0 * (kGamma - 1.0));
  return std::pow(2.0 / (kGamma + 1.0) * (1.0 + 0.5 * (kGamma - 1.0) * mach * mach), exponent) /
         mach;
}

/// The subsonic M with area_ratio(M) = ratio >= 1 (area_ratio falls monotonically on (0, 1]).
double subsonic_mach(double ratio) {
  double low = 1e-6, high = 1.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (low + high);
    (area_ratio(mid) > ratio ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

/// p / p_total of isentropic flow at Mach M.
double pressure_ratio(double mach) {
  return std::pow(1.0 + 0.5 * (kGamma - 1.0) * mach * mach, -kGamma / (kGamma - 1.0));
}

struct NozzleErrors {
  int steps = 0;
  double final_relative_change = 0.0;                 // max |dp| / p over the last check interval
  double throat_mach = 0.0, throat_mach_exact = 0.0;  // in the cell next to x = 0.5
  double max_mach_error = 0.0;                        // max over cells of |M - M_exact(alpha_g)|
  double max_pressure_error = 0.0;  // max over cells of |p - p_exact(alpha_g)| / p_exact
  double mass_flux_spread = 0.0;    // (max - min) / mean over cells of alpha_g rho u
};

/// Runs the nozzle on nx cells from the uniform inflow state until p changes by less than
/// 1e-10 relative over 500 steps (at most 20000 steps), and measures it against the exact
/// solution. SLAU2 + MUSCL-van Leer + RK3 at CFL 0.8. Both ends hold the inflow state in their
/// ghost cells (type inflow; alpha_g is 1 there, so the exact outlet state is the inflow state):
/// the x_max ghosts fix the one characteristic entering there, the subsonic back pressure, which
/// makes the steady state unique. (With a zero-gradient outflow the steady states form a
/// one-parameter family and the run drifts along it for over 100000 steps; with MUSCL-minmod the
/// residual stalls at |dp|/p ~ 5e-7 per 500 steps on 200 cells, minmod switching at the throat.)
NozzleErrors run_nozzle(int nx) {
  const double rho = kInflowPressure / (kGasConstant * kInflowTemperature);
  const double u = kInflowMach * std::sqrt(kGamma * kGasConstant * kInflowTemperature);
  const cfd::GasPrimitive inflow{rho, u, 0.0, kInflowPressure};
  cfd::GasSolverConfig config;
  config.grid = {nx, 1, 0.0, 1.0, 0.0, 1.0 / nx};
  config.gas = cfd::CaloricallyPerfectGas{kGamma, kGasConstant};
  config.numerics.cfl = 0.8;
  config.numerics.reconstruction = cfd::Reconstruction::muscl_van_leer;
  config.boundary[cfd::kXMin] = {BoundaryType::inflow, inflow};
  config.boundary[cfd::kXMax] = {BoundaryType::inflow, inflow};
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  solver.set_alpha_g([](double x, double) { return alpha_g(x); });
  solver.set_state([&](double, double) { return inflow; });

  const int nxl = solver.slab().nx_local;
  NozzleErrors e;
  constexpr int kCheckInterval = 500, kMaxSteps = 20000;
  std::vector<double> p_before(nxl);
  for (e.steps = 0; e.steps < kMaxSteps;) {
    for (int i = 0; i < nxl; ++i) p_before[i] = solver.p()[solver.index(i, 0)];
    for (int k = 0; k < kCheckInterval; ++k) solver.advance(solver.stable_time_step());
    e.steps += kCheckInterval;
    double change = 0.0;
    for (int i = 0; i < nxl; ++i)
      change = std::max(change, std::abs(solver.p()[solver.index(i, 0)] / p_before[i] - 1.0));
    MPI_Allreduce(MPI_IN_PLACE, &change, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    e.final_relative_change = change;
    if (change < 1e-10) break;
  }

  const double throat_area = 1.0 / area_ratio(kInflowMach);  // A* / A_inflow, A_inflow = 1
  const double total_pressure = kInflowPressure / pressure_ratio(kInflowMach);
  double min_flux = 1e300, max_flux = -1e300, sum_flux = 0.0;
  double throat[2] = {0.0, 0.0};  // M and exact M in the cell whose centre is 0.5 + dx / 2
  for (int i = 0; i < nxl; ++i) {
    const int global = solver.slab().i_begin + i, c = solver.index(i, 0);
    const double mach = solver.u()[c] / std::sqrt(kGamma * kGasConstant * solver.T()[c]);
    const double mach_exact = subsonic_mach(solver.alpha_g()[c] / throat_area);
    const double p_exact = total_pressure * pressure_ratio(mach_exact);
    e.max_mach_error = std::max(e.max_mach_error, std::abs(mach - mach_exact));
    e.max_pressure_error =
        std::max(e.max_pressure_error, std::abs(solver.p()[c] - p_exact) / p_exact);
    const double flux = solver.alpha_g()[c] * solver.rho()[c] * solver.u()[c];
    min_flux = std::min(min_flux, flux), max_flux = std::max(max_flux, flux), sum_flux += flux;
    if (global == nx / 2) throat[0] = mach, throat[1] = mach_exact;
  }
  double maxima[2] = {e.max_mach_error, e.max_pressure_error};
  MPI_Allreduce(MPI_IN_PLACE, maxima, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &min_flux, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &max_flux, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &sum_flux, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, throat, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  e.max_mach_error = maxima[0], e.max_pressure_error = maxima[1];
  e.mass_flux_spread = (max_flux - min_flux) / (sum_flux / nx);
  e.throat_mach = throat[0], e.throat_mach_exact = throat[1];
  return e;
}

void print(int nx, const NozzleErrors& e) {
  const int rank = cfd_test::world_rank();
  if (rank != 0) return;
  std::printf(
      "nx = %d: steady after %d steps (last |dp|/p %.1e); throat M %.5f, exact %.5f; "
      "max |M - M_exact| %.3e, max |p - p_exact|/p %.3e, spread of alpha rho u %.3e\n",
      nx, e.steps, e.final_relative_change, e.throat_mach, e.throat_mach_exact, e.max_mach_error,
      e.max_pressure_error, e.mass_flux_spread);
}

TEST(AlphaGNozzle, SubsonicDipMatchesAreaMachRelation) {
  const NozzleErrors coarse = run_nozzle(100);
  print(100, coarse);
  const NozzleErrors fine = run_nozzle(200);
  print(200, fine);
  for (const NozzleErrors* e : {&coarse, &fine})
    EXPECT_LT(e->final_relative_change, 1e-10);  // steady: the loop's own criterion was reached
  // Bounds about 1.7x the errors measured on 200 cells (throat M error 1.0e-4, M 4.6e-4, p
  // 4.8e-4, alpha_g rho u 9.9e-4); dropping alpha_g from the face weight gives errors > 0.1.
  EXPECT_NEAR(fine.throat_mach, fine.throat_mach_exact, 2e-4);
  EXPECT_LT(fine.max_mach_error, 8e-4);
  EXPECT_LT(fine.max_pressure_error, 8e-4);
  EXPECT_LT(fine.mass_flux_spread, 1.7e-3);
  // Second order: measured 1.92 (M), 1.99 (p), 1.91 (alpha_g rho u) between 100 and 200 cells.
  EXPECT_GT(std::log2(coarse.max_mach_error / fine.max_mach_error), 1.8);
  EXPECT_GT(std::log2(coarse.max_pressure_error / fine.max_pressure_error), 1.8);
  EXPECT_GT(std::log2(coarse.mass_flux_spread / fine.mass_flux_spread), 1.8);
}

}  // namespace
