// Well-balancing: gas at rest with uniform p and T in a closed 2-D box must stay at rest over any
// alpha_g field (DESIGN.md sec. 3, "the classic failure of naive schemes"). Checked for a sharp
// porosity step (a box of alpha_g = 0.6), a smooth Gaussian porosity dip, and a cell-by-cell
// random field, for both gas models, all three fluxes and all three reconstructions, over 200
// time steps. A scheme that discretised alpha_g grad p inconsistently with the flux would
// accelerate the gas by O(dp/dx) in the first step (velocities of order 1 m/s here).

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <variant>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "support/mpi_rank.hpp"

namespace {

using cfd::BoundaryType;
using cfd::FluxScheme;
using cfd::Reconstruction;

constexpr double kPressure = 101325.0;  // Pa
constexpr double kTemperature = 293.0;  // K
constexpr int kSteps = 200;

enum class Field { sharp_box, gaussian, random };
enum class Model { calorically_perfect, thermally_perfect };

std::string field_name(Field f) {
  return f == Field::sharp_box  ? "sharp box alpha_g = 0.6"
         : f == Field::gaussian ? "Gaussian alpha_g dip"
                                : "random alpha_g per cell";
}

std::function<double(double, double)> alpha_field(Field f) {
  switch (f) {
    case Field::sharp_box:
      return [](double x, double y) {
        return (x > 0.1 && x < 0.25 && y > 0.08 && y < 0.2) ? 0.6 : 1.0;
      };
    case Field::gaussian:
      return [](double x, double y) {
        const double r2 = (x - 0.2) * (x - 0.2) + (y - 0.14) * (y - 0.14);
        return 1.0 - 0.5 * std::exp(-r2 / (0.05 * 0.05));
      };
    case Field::random:
      break;
  }
  // Independent values per cell in [0.35, 1]: steps of 0.65 between neighbours.
  auto engine = std::make_shared<std::mt19937>(12345u);
  return [engine](double, double) {
    return std::uniform_real_distribution<double>(0.35, 1.0)(*engine);
  };
}

struct RestDeviation {
  double max_speed = 0.0, max_relative_dp = 0.0, max_relative_dT = 0.0;
};

RestDeviation run_rest_state(Model model, FluxScheme flux, Reconstruction reconstruction,
                             Field field) {
  cfd::GasSolverConfig config;
  config.grid = {40, 30, 0.0, 0.4, 0.0, 0.3};
  if (model == Model::calorically_perfect)
    config.gas = cfd::CaloricallyPerfectGas{1.4, 287.05};
  else
    config.gas = cfd::ThermallyPerfectAir{};
  config.numerics.flux = flux;
  config.numerics.reconstruction = reconstruction;
  config.numerics.cfl = 0.8;
  for (auto& bc : config.boundary) bc.type = BoundaryType::wall;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const double R = std::visit([](const auto& g) { return g.gas_constant(); }, solver.gas());
  const double rho = kPressure / (R * kTemperature);
  solver.set_alpha_g(alpha_field(field));
  solver.set_state([rho](double, double) { return cfd::GasPrimitive{rho, 0.0, 0.0, kPressure}; });
  for (int step = 0; step < kSteps; ++step) solver.advance(solver.stable_time_step());

  RestDeviation d;
  for (int j = 0; j < config.grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) {
      const int c = solver.index(i, j);
      d.max_speed = std::max({d.max_speed, std::abs(solver.u()[c]), std::abs(solver.v()[c])});
      d.max_relative_dp =
          std::max(d.max_relative_dp, std::abs(solver.p()[c] - kPressure) / kPressure);
      d.max_relative_dT =
          std::max(d.max_relative_dT, std::abs(solver.T()[c] - kTemperature) / kTemperature);
    }
  double values[3] = {d.max_speed, d.max_relative_dp, d.max_relative_dT};
  MPI_Allreduce(MPI_IN_PLACE, values, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return {values[0], values[1], values[2]};
}

std::string reconstruction_name(Reconstruction r) {
  return r == Reconstruction::first_order    ? "first order"
         : r == Reconstruction::muscl_minmod ? "MUSCL-minmod"
                                             : "MUSCL-van Leer";
}

// One test per gas model and flux (each ctest entry is a process with its own MPI start-up);
// inside, every reconstruction over every alpha_g field.
using RestCase = std::tuple<Model, FluxScheme>;

class RestState : public ::testing::TestWithParam<RestCase> {};

TEST_P(RestState, StaysAtRestOverAlphaG) {
  const auto [model, flux] = GetParam();
  for (Reconstruction reconstruction :
       {Reconstruction::first_order, Reconstruction::muscl_minmod, Reconstruction::muscl_van_leer})
    for (Field field : {Field::sharp_box, Field::gaussian, Field::random}) {
      const std::string name = reconstruction_name(reconstruction) + ", " + field_name(field);
      SCOPED_TRACE(name);
      const RestDeviation d = run_rest_state(model, flux, reconstruction, field);
      const int rank = cfd_test::world_rank();
      if (rank == 0)
        std::printf(
            "%-30s after %d steps: max |u|,|v| = %.3e m/s, max |dp|/p = %.3e, "
            "max |dT|/T = %.3e\n",
            name.c_str(), kSteps, d.max_speed, d.max_relative_dp, d.max_relative_dT);
      EXPECT_LT(d.max_speed, 1e-10);
      EXPECT_LT(d.max_relative_dp, 1e-12);
      EXPECT_LT(d.max_relative_dT, 1e-12);
    }
}

std::string case_name(const ::testing::TestParamInfo<RestCase>& info) {
  const auto [model, flux] = info.param;
  const std::string m =
      model == Model::calorically_perfect ? "CaloricallyPerfect" : "ThermallyPerfect";
  const std::string f = flux == FluxScheme::slau2  ? "Slau2"
                        : flux == FluxScheme::hllc ? "Hllc"
                                                   : "Rusanov";
  return m + "_" + f;
}

INSTANTIATE_TEST_SUITE_P(
    AllSchemes, RestState,
    ::testing::Combine(::testing::Values(Model::calorically_perfect, Model::thermally_perfect),
                       ::testing::Values(FluxScheme::slau2, FluxScheme::hllc, FluxScheme::rusanov)),
    case_name);

/// The test can fail: the same rest state with a pressure step of 1e-6 relative across the box
/// is not a rest state, and the velocities it drives are far above the tolerance used above.
TEST(RestStateControl, NonUniformPressureIsNotKeptAtRest) {
  cfd::GasSolverConfig config;
  config.grid = {40, 30, 0.0, 0.4, 0.0, 0.3};
  for (auto& bc : config.boundary) bc.type = BoundaryType::wall;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  solver.set_alpha_g(alpha_field(Field::sharp_box));
  const double rho = kPressure / (287.05 * kTemperature);
  solver.set_state([rho](double x, double) {
    return cfd::GasPrimitive{rho, 0.0, 0.0, kPressure * (x < 0.2 ? 1.0 + 1e-6 : 1.0)};
  });
  for (int step = 0; step < 20; ++step) solver.advance(solver.stable_time_step());
  double max_speed = 0.0;
  for (int j = 0; j < config.grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i)
      max_speed = std::max(max_speed, std::abs(solver.u()[solver.index(i, j)]));
  MPI_Allreduce(MPI_IN_PLACE, &max_speed, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_GT(max_speed, 1e-6);
}

}  // namespace
