// What the solver takes from the grid's two directions and from its slip walls.
//  - The CFL step is cfl / max over cells of (|u| + c)/dx + (|v| + c)/dy (docs/gas_solver.md),
//    checked on a grid with dy = dx/4 and a state whose u, v and T vary from cell to cell, for
//    both gas models: a step that took dx for dy, or u for v, is up to 4 times too long.
//  - A slip wall mirrors only the normal velocity: a uniform flow along the walls of a channel
//    (walls at y_min/y_max with periodic x, and walls at x_min/x_max with periodic y) stays
//    uniform to round-off with every flux. A ghost that also mirrored the tangential velocity
//    (a no-slip wall) drags the gas next to it by tens of m/s in a few steps (with HLLC and
//    Rusanov; SLAU2's flux has no tangential dissipation at a face with no normal flow).

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <variant>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"

namespace {

using cfd::BoundaryType;
using cfd::GasPrimitive;
using cfd::Reconstruction;

constexpr double kPressure = 101325.0;  // Pa

double gas_constant(const cfd::GasModel& gas) {
  return std::visit([](const auto& g) { return g.gas_constant(); }, gas);
}
double sound_speed(const cfd::GasModel& gas, double T) {
  return std::visit([T](const auto& g) { return g.sound_speed(T); }, gas);
}

TEST(TimeStep, CflOverTheLargestRateWithDxAndDyApart) {
  const cfd::GasModel models[] = {cfd::CaloricallyPerfectGas{1.4, 287.05},
                                  cfd::ThermallyPerfectAir{}};
  for (const cfd::GasModel& gas : models) {
    cfd::GasSolverConfig config;
    config.grid = {20, 10, 0.0, 0.4, 0.0, 0.05};  // dx = 0.02 m, dy = 0.005 m
    config.gas = gas;
    config.numerics.cfl = 0.7;
    const double R = gas_constant(gas);
    // u from -100 to 300 m/s along x, v from 80 to -40 m/s along y, T from 300 to 500 K.
    const auto u = [](double x) { return -100.0 + 1000.0 * x; };
    const auto v = [](double y) { return 80.0 - 2400.0 * y; };
    const auto T = [](double x) { return 300.0 + 500.0 * x; };
    cfd::GasSolver solver(config, MPI_COMM_WORLD);
    solver.set_state([&](double x, double y) {
      return GasPrimitive{kPressure / (R * T(x)), u(x), v(y), kPressure};
    });
    double largest_rate = 0.0;
    const cfd::Grid& grid = config.grid;
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const double x = grid.x_centre(i), y = grid.y_centre(j), c = sound_speed(gas, T(x));
        largest_rate = std::max(
            largest_rate, (std::abs(u(x)) + c) / grid.dx() + (std::abs(v(y)) + c) / grid.dy());
      }
    const double expected = 0.7 / largest_rate;
    EXPECT_NEAR(solver.stable_time_step(), expected, 1e-12 * expected)
        << (gas.index() == 0 ? "calorically perfect" : "thermally perfect");
  }
}

struct Channel {
  bool walls_in_y;  // walls at y_min and y_max, periodic x; else walls at x_min/x_max, periodic y
  const char* name;
};

TEST(SlipWall, UniformFlowAlongTheWallsStaysUniform) {
  constexpr double kSpeed = 150.0, kDensity = 1.2;
  for (const Channel channel : {Channel{true, "walls in y"}, Channel{false, "walls in x"}})
    for (const auto& flux : cfd::kFluxSchemes) {
      cfd::GasSolverConfig config;
      config.grid = {24, 12, 0.0, 0.24, 0.0, 0.12};
      config.gas = cfd::CaloricallyPerfectGas{1.4, 287.05};
      config.numerics.flux = flux.value;
      config.numerics.reconstruction = Reconstruction::muscl_minmod;
      const BoundaryType x_type = channel.walls_in_y ? BoundaryType::periodic : BoundaryType::wall;
      const BoundaryType y_type = channel.walls_in_y ? BoundaryType::wall : BoundaryType::periodic;
      config.boundary[cfd::kXMin].type = config.boundary[cfd::kXMax].type = x_type;
      config.boundary[cfd::kYMin].type = config.boundary[cfd::kYMax].type = y_type;
      const double u = channel.walls_in_y ? kSpeed : 0.0, v = channel.walls_in_y ? 0.0 : kSpeed;
      cfd::GasSolver solver(config, MPI_COMM_WORLD);
      solver.set_state([&](double, double) { return GasPrimitive{kDensity, u, v, kPressure}; });
      for (int step = 0; step < 20; ++step) solver.advance(solver.stable_time_step());
      double drift[4] = {0.0, 0.0, 0.0, 0.0};  // largest |rho - rho0|, |u - u0|, |v - v0|, |p - p0|
      for (int j = 0; j < config.grid.ny; ++j)
        for (int i = 0; i < solver.slab().nx_local; ++i) {
          const int c = solver.index(i, j);
          drift[0] = std::max(drift[0], std::abs(solver.rho()[c] - kDensity));
          drift[1] = std::max(drift[1], std::abs(solver.u()[c] - u));
          drift[2] = std::max(drift[2], std::abs(solver.v()[c] - v));
          drift[3] = std::max(drift[3], std::abs(solver.p()[c] - kPressure));
        }
      MPI_Allreduce(MPI_IN_PLACE, drift, 4, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
      const std::string label = std::string(channel.name) + ", " + flux.name;
      std::printf("%s: max |drho| %.2e kg/m^3, |du| %.2e, |dv| %.2e m/s, |dp| %.2e Pa\n",
                  label.c_str(), drift[0], drift[1], drift[2], drift[3]);
      EXPECT_LT(drift[0], 1e-12 * kDensity) << label;
      EXPECT_LT(drift[1], 1e-10 * kSpeed) << label;
      EXPECT_LT(drift[2], 1e-10 * kSpeed) << label;
      EXPECT_LT(drift[3], 1e-12 * kPressure) << label;
    }
}

}  // namespace
