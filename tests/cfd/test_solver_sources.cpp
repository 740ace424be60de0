// The terms through which the particles act on the gas (eqs. 1-3 of the paper): the
// non-conservative -p d(alpha_g)/dt in the energy equation, driven by alpha_g_rate(), and the
// momentum and energy sources f_gp, s_gp + q_gp.
//  - Gas at rest whose alpha_g shrinks uniformly (the particles take up room) is compressed
//    isentropically: with m = alpha_g rho fixed, de = -p d(1/rho). The solver must follow the
//    exact path, p = p0 (alpha_0/alpha)^gamma for a calorically perfect gas, and the ODE
//    cv(T) dT/d(alpha) = -R T/alpha for thermally perfect air, converging at third order in dt
//    (RK3).
//  - Uniform momentum and energy sources in a periodic box change the totals at exactly the
//    prescribed rates (per unit volume: d(alpha rho u)/dt = f).

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "support/mpi_rank.hpp"

namespace {

using cfd::BoundaryType;

constexpr double kPressure = 101325.0;  // Pa
constexpr double kTemperature = 293.0;  // K

cfd::GasSolverConfig small_box(const cfd::GasModel& gas, BoundaryType type) {
  cfd::GasSolverConfig config;
  config.grid = {8, 6, 0.0, 0.08, 0.0, 0.06};
  config.gas = gas;
  for (auto& bc : config.boundary) bc.type = type;
  return config;
}

/// Temperature after isentropic compression from alpha = 1 (at T0) to alpha_end: RK4 on
/// dT/d(alpha) = -R T / (alpha cv(T)) with many small steps.
template <class Gas>
double isentropic_temperature(const Gas& gas, double T0, double alpha_end) {
  constexpr int kSteps = 20000;
  const double h = (alpha_end - 1.0) / kSteps;
  auto rate = [&](double alpha, double T) { return -gas.gas_constant() * T / (alpha * gas.cv(T)); };
  double T = T0, alpha = 1.0;
  for (int k = 0; k < kSteps; ++k) {
    const double k1 = rate(alpha, T);
    const double k2 = rate(alpha + 0.5 * h, T + 0.5 * h * k1);
    const double k3 = rate(alpha + 0.5 * h, T + 0.5 * h * k2);
    const double k4 = rate(alpha + h, T + h * k3);
    T += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    alpha += h;
  }
  return T;
}

struct CompressionResult {
  double p, T, alpha, max_speed;
};

/// alpha_g from 1 to alpha_end at a uniform rate over `steps` equal steps of the rest gas.
CompressionResult compress(const cfd::GasModel& gas, double alpha_end, int steps) {
  cfd::GasSolver solver(small_box(gas, BoundaryType::wall), MPI_COMM_WORLD);
  const double R = std::visit([](const auto& g) { return g.gas_constant(); }, gas);
  solver.set_state([R](double, double) {
    return cfd::GasPrimitive{kPressure / (R * kTemperature), 0, 0, kPressure};
  });
  const double duration = 1e-3;  // s
  const double dt = duration / steps;
  std::fill(solver.alpha_g_rate().begin(), solver.alpha_g_rate().end(),
            (alpha_end - 1.0) / duration);
  for (int step = 0; step < steps; ++step) solver.advance(dt);
  const int c = solver.index(0, 0);
  double max_speed = 0.0;
  for (int j = 0; j < solver.grid().ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i)
      max_speed = std::max({max_speed, std::abs(solver.u()[solver.index(i, j)]),
                            std::abs(solver.v()[solver.index(i, j)])});
  return {solver.p()[c], solver.T()[c], solver.alpha_g()[c], max_speed};
}

template <class Gas>
void check_isentropic_compression(const Gas& gas, const char* name) {
  constexpr double kAlphaEnd = 0.6;
  const double T_exact = isentropic_temperature(gas, kTemperature, kAlphaEnd);
  const double rho_exact = kPressure / (gas.gas_constant() * kTemperature) / kAlphaEnd;
  const double p_exact = rho_exact * gas.gas_constant() * T_exact;
  double previous_error = 0.0;
  for (int steps : {5, 10, 20, 40}) {
    const CompressionResult r = compress(gas, kAlphaEnd, steps);
    const double error = std::abs(r.p - p_exact) / p_exact;
    if (cfd_test::world_rank() == 0)
      std::printf(
          "%s, %2d steps: alpha_g = %.15f, p = %.6f Pa (exact %.6f), relative error "
          "%.3e%s\n",
          name, steps, r.alpha, r.p, p_exact, error,
          previous_error > 0.0
              ? (", order " + std::to_string(std::log2(previous_error / error))).c_str()
              : "");
    EXPECT_NEAR(r.alpha, kAlphaEnd, 1e-14);
    EXPECT_LT(r.max_speed, 1e-9);  // uniform compression: no flow
    if (steps == 40) {
      EXPECT_LT(error, 1e-6);
    }
    if (previous_error > 0.0) {
      EXPECT_GT(std::log2(previous_error / error), 2.7);  // RK3: third order
    }
    previous_error = error;
  }
}

TEST(AlphaGRate, UniformShrinkCompressesCaloricallyPerfectGasIsentropically) {
  const cfd::CaloricallyPerfectGas air{1.4, 287.05};
  // The ODE reference reproduces the closed form p/p0 = (alpha_0/alpha)^gamma.
  const double T = isentropic_temperature(air, kTemperature, 0.6);
  EXPECT_NEAR(T / kTemperature, std::pow(1.0 / 0.6, 0.4), 1e-12);
  check_isentropic_compression(air, "calorically perfect");
}

TEST(AlphaGRate, UniformShrinkCompressesThermallyPerfectAirIsentropically) {
  check_isentropic_compression(cfd::ThermallyPerfectAir{}, "thermally perfect");
}

// The conserved variables hold alpha_g rho, ...: an alpha_g set after the state would rescale
// the gas silently, so it is refused; a state set again afterwards is fine.
TEST(Sources, AlphaGCannotBeSetAfterTheState) {
  cfd::GasSolver solver(small_box(cfd::CaloricallyPerfectGas{1.4, 287.05}, BoundaryType::periodic),
                        MPI_COMM_WORLD);
  solver.set_alpha_g([](double, double) { return 0.5; });
  const auto at_rest = [](double, double) { return cfd::GasPrimitive{1.0, 0.0, 0.0, kPressure}; };
  solver.set_state(at_rest);
  EXPECT_THROW(solver.set_alpha_g([](double, double) { return 0.8; }), std::logic_error);
  EXPECT_NO_THROW(solver.set_state(at_rest));
  EXPECT_NEAR(solver.conserved_totals().mass, 0.5 * 1.0 * 0.08 * 0.06, 1e-17);  // alpha_g rho area
}

// set_alpha_g from a field indexed like the solver's (what the coupling hands over each step)
// takes every owned cell's own value, on cells of any aspect ratio: here dy = dx / 2 and every
// cell's value is different, so a row found with dx instead of dy would take another row's.
TEST(Sources, AlphaGFromAFieldIsTakenCellByCell) {
  cfd::GasSolverConfig config =
      small_box(cfd::CaloricallyPerfectGas{1.4, 287.05}, BoundaryType::periodic);
  config.grid = {8, 12, 0.0, 0.08, 0.0, 0.06};
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const cfd::Grid& grid = solver.grid();
  auto value = [&](int i_global, int j) {
    return 0.2 + 0.6 * (i_global + grid.nx * j) / (grid.nx * grid.ny);
  };
  std::vector<double> field(solver.alpha_g().size(), 1.0);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i)
      field[solver.index(i, j)] = value(solver.slab().i_begin + i, j);
  solver.set_alpha_g(field);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i)
      EXPECT_EQ(solver.alpha_g()[solver.index(i, j)], value(solver.slab().i_begin + i, j))
          << "cell (" << solver.slab().i_begin + i << ", " << j << ")";
}

// Heating thermally perfect air beyond the largest internal energy its polynomial reaches
// (8.7e6 J/kg, ≈ 9970 K) must stop the run as unphysical, naming the cause: the temperature
// inversion once returned an unconverged T there and the cell was accepted.
TEST(Sources, AirHeatedBeyondThePolynomialStopsTheRun) {
  cfd::GasSolver solver(small_box(cfd::ThermallyPerfectAir{}, BoundaryType::periodic),
                        MPI_COMM_WORLD);
  const double rho = kPressure / (cfd::ThermallyPerfectAir{}.gas_constant() * kTemperature);
  solver.set_state([rho](double, double) { return cfd::GasPrimitive{rho, 0.0, 0.0, kPressure}; });
  std::fill(solver.energy_source().begin(), solver.energy_source().end(), 1e12);  // W/m^3
  std::string message;
  try {
    for (int step = 0; step < 3000; ++step) solver.advance(1e-8);  // 1e4 J/m^3 per step
  } catch (const cfd::UnphysicalState& stop) {
    message = stop.what();
  }
  EXPECT_NE(message.find("no temperature for this cell's internal energy"), std::string::npos)
      << message;
  EXPECT_GT(solver.time(), 0.0);
}

TEST(Sources, UniformSourcesChangeTotalsAtThePrescribedRates) {
  for (const cfd::GasModel& gas : {cfd::GasModel{cfd::CaloricallyPerfectGas{1.4, 287.05}},
                                   cfd::GasModel{cfd::ThermallyPerfectAir{}}}) {
    cfd::GasSolver solver(small_box(gas, BoundaryType::periodic), MPI_COMM_WORLD);
    const double R = std::visit([](const auto& g) { return g.gas_constant(); }, gas);
    const double rho = kPressure / (R * kTemperature);
    constexpr double kAlpha = 0.5;
    solver.set_alpha_g([](double, double) { return kAlpha; });
    solver.set_state([rho](double, double) {
      return cfd::GasPrimitive{rho, 10.0, -5.0, kPressure};
    });
    const cfd::ConservedTotals start = solver.conserved_totals();
    const double fx = 2.0e3, fy = -1.0e3, s = 5.0e6;  // N/m^3 and W/m^3
    std::fill(solver.momentum_source_x().begin(), solver.momentum_source_x().end(), fx);
    std::fill(solver.momentum_source_y().begin(), solver.momentum_source_y().end(), fy);
    std::fill(solver.energy_source().begin(), solver.energy_source().end(), s);
    constexpr int kSteps = 50;
    for (int step = 0; step < kSteps; ++step) solver.advance(solver.stable_time_step());
    const double t = solver.time();
    const cfd::ConservedTotals end = solver.conserved_totals();
    const double area =
        (solver.grid().x_max - solver.grid().x_min) * (solver.grid().y_max - solver.grid().y_min);
    if (cfd_test::world_rank() == 0)
      std::printf(
          "t = %.4e s: d(mass) %.3e kg, d(mom_x) %.12e (exact %.12e), d(mom_y) %.12e "
          "(exact %.12e), d(energy) %.12e (exact %.12e)\n",
          t, end.mass - start.mass, end.momentum_x - start.momentum_x, fx * area * t,
          end.momentum_y - start.momentum_y, fy * area * t, end.energy - start.energy,
          s * area * t);
    EXPECT_NEAR(end.mass, start.mass, 1e-14 * start.mass);
    EXPECT_NEAR(end.momentum_x - start.momentum_x, fx * area * t, 1e-10 * std::abs(fx * area * t));
    EXPECT_NEAR(end.momentum_y - start.momentum_y, fy * area * t, 1e-10 * std::abs(fy * area * t));
    EXPECT_NEAR(end.energy - start.energy, s * area * t, 1e-9 * s * area * t);
    // Per unit volume of space: the gas (a fraction alpha_g of it) is accelerated by f/alpha_g.
    const int c = solver.index(solver.slab().nx_local / 2, 2);
    EXPECT_NEAR(solver.u()[c], 10.0 + fx * t / (kAlpha * rho), 1e-9);
    EXPECT_NEAR(solver.v()[c], -5.0 + fy * t / (kAlpha * rho), 1e-9);
  }
}

}  // namespace
