// Discrete conservation and mirror symmetry of the 2-D gas solver.
//  - A blast (high-pressure disc) in a closed box of slip walls: total mass and energy are constant
//    to round-off while the blast wave reflects from the walls, for both gas models and all fluxes.
//  - The same blast drifting through a fully periodic box: momentum too is constant.
//  - With a static alpha_g field (sharp porous box and a random field) in the closed box: mass and
//    energy still constant (the alpha_g grad p term exchanges momentum only).
//  - A blast centred in y, and a shock running over a porous box centred in y, stay mirror
//    symmetric about the mid-height line, to round-off: not bitwise, because a cell sums the
//    fluxes of its lower and upper faces in a fixed order (lower first), which its mirror cell
//    does the other way round, so the two sums round differently.
//  - A problem and its transpose (x and y, u and v, dx and dy swapped) on cells twice as long as
//    high, with a shock coming in through one side, walls, an outflow and a porous patch: the
//    solutions are each other's transpose, to round-off. Nothing else compares the y sweep and
//    the y boundaries with the x ones on cells with dx != dy.

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "cfd/shock_relations.hpp"
#include "support/mpi_rank.hpp"

namespace {

using cfd::BoundaryType;
using cfd::FluxScheme;
using cfd::GasPrimitive;
using cfd::Reconstruction;

constexpr double kPressure = 101325.0;  // Pa
constexpr double kTemperature = 293.0;  // K

cfd::GasSolverConfig box_config(const cfd::GasModel& gas, FluxScheme flux, BoundaryType type) {
  cfd::GasSolverConfig config;
  config.grid = {60, 40, 0.0, 0.6, 0.0, 0.4};
  config.gas = gas;
  config.numerics.flux = flux;
  config.numerics.reconstruction = Reconstruction::muscl_minmod;
  config.numerics.cfl = 0.5;
  for (auto& bc : config.boundary) bc.type = type;
  return config;
}

double gas_constant(const cfd::GasModel& gas) {
  return std::visit([](const auto& g) { return g.gas_constant(); }, gas);
}

/// Ambient air with a disc of radius 0.08 m at (0.22, 0.17) m at 10 times the pressure and 2
/// times the temperature; `drift` is added to the velocity everywhere.
std::function<GasPrimitive(double, double)> blast(const cfd::GasModel& gas, double drift_u = 0.0,
                                                  double drift_v = 0.0) {
  const double R = gas_constant(gas);
  return [=](double x, double y) {
    const bool inside = (x - 0.22) * (x - 0.22) + (y - 0.17) * (y - 0.17) < 0.08 * 0.08;
    const double p = inside ? 10.0 * kPressure : kPressure;
    const double T = inside ? 2.0 * kTemperature : kTemperature;
    return GasPrimitive{p / (R * T), drift_u, drift_v, p};
  };
}

/// Runs `steps` steps; returns the largest relative drift of each total over the run.
struct Drift {
  double mass = 0.0, momentum_x = 0.0, momentum_y = 0.0, energy = 0.0;
};

Drift run_and_track(cfd::GasSolver& solver, int steps, double momentum_scale) {
  const cfd::ConservedTotals start = solver.conserved_totals();
  // Energy scale: the enthalpy content of the gas, mass cp T at 293 K. The total itself is no
  // scale: thermally perfect air counts e from NASA's reference (h = 0 at 298.15 K), so its total
  // energy is negative and can pass through zero.
  const double energy_scale = start.mass * 1004.5 * kTemperature;
  Drift drift;
  for (int step = 0; step < steps; ++step) {
    solver.advance(solver.stable_time_step());
    const cfd::ConservedTotals now = solver.conserved_totals();
    drift.mass = std::max(drift.mass, std::abs(now.mass - start.mass) / start.mass);
    drift.energy = std::max(drift.energy, std::abs(now.energy - start.energy) / energy_scale);
    drift.momentum_x =
        std::max(drift.momentum_x, std::abs(now.momentum_x - start.momentum_x) / momentum_scale);
    drift.momentum_y =
        std::max(drift.momentum_y, std::abs(now.momentum_y - start.momentum_y) / momentum_scale);
  }
  if (cfd_test::world_rank() == 0)
    std::printf(
        "after %d steps (t = %.3e s): relative drift of mass %.2e, energy %.2e, "
        "x-momentum %.2e, y-momentum %.2e\n",
        steps, solver.time(), drift.mass, drift.energy, drift.momentum_x, drift.momentum_y);
  return drift;
}

/// Momentum scale of the blast problems: total mass times the post-blast flow speed (~100 m/s).
double momentum_scale(const cfd::GasSolver& solver) {
  return solver.conserved_totals().mass * 100.0;
}

// 300 steps: the blast wave reaches all four walls and reflects (t ~ 1.3 ms).
constexpr int kSteps = 300;

struct GasAndFlux {
  cfd::GasModel gas;
  FluxScheme flux;
  std::string name;
};

std::vector<GasAndFlux> all_gases_and_fluxes() {
  return {
      {cfd::CaloricallyPerfectGas{1.4, 287.05}, FluxScheme::slau2, "calorically perfect, SLAU2"},
      {cfd::CaloricallyPerfectGas{1.4, 287.05}, FluxScheme::hllc, "calorically perfect, HLLC"},
      {cfd::CaloricallyPerfectGas{1.4, 287.05}, FluxScheme::rusanov,
       "calorically perfect, Rusanov"},
      {cfd::ThermallyPerfectAir{}, FluxScheme::slau2, "thermally perfect, SLAU2"},
      {cfd::ThermallyPerfectAir{}, FluxScheme::hllc, "thermally perfect, HLLC"},
      {cfd::ThermallyPerfectAir{}, FluxScheme::rusanov, "thermally perfect, Rusanov"}};
}

TEST(Conservation, ClosedBoxConservesMassAndEnergy) {
  for (const GasAndFlux& c : all_gases_and_fluxes()) {
    SCOPED_TRACE(c.name);
    if (cfd_test::world_rank() == 0) std::printf("%s, walls: ", c.name.c_str());
    cfd::GasSolver solver(box_config(c.gas, c.flux, BoundaryType::wall), MPI_COMM_WORLD);
    solver.set_state(blast(c.gas));
    const Drift d = run_and_track(solver, kSteps, momentum_scale(solver));
    EXPECT_LT(d.mass, 1e-13);
    EXPECT_LT(d.energy, 1e-13);
  }
}

TEST(Conservation, PeriodicBoxConservesMassMomentumAndEnergy) {
  for (const GasAndFlux& c : all_gases_and_fluxes()) {
    SCOPED_TRACE(c.name);
    if (cfd_test::world_rank() == 0) std::printf("%s, periodic: ", c.name.c_str());
    cfd::GasSolver solver(box_config(c.gas, c.flux, BoundaryType::periodic), MPI_COMM_WORLD);
    solver.set_state(blast(c.gas, 60.0, -35.0));
    const Drift d = run_and_track(solver, kSteps, momentum_scale(solver));
    EXPECT_LT(d.mass, 1e-13);
    EXPECT_LT(d.energy, 1e-13);
    EXPECT_LT(d.momentum_x, 1e-13);
    EXPECT_LT(d.momentum_y, 1e-13);
  }
}

TEST(Conservation, ClosedBoxWithStaticAlphaGConservesMassAndEnergy) {
  const std::function<double(double, double)> porous_box = [](double x, double y) {
    return (x > 0.35 && x < 0.45 && y > 0.1 && y < 0.3) ? 0.55 : 1.0;
  };
  auto engine = std::make_shared<std::mt19937>(2024u);
  const std::function<double(double, double)> random_field = [engine](double, double) {
    return std::uniform_real_distribution<double>(0.4, 1.0)(*engine);
  };
  for (const GasAndFlux& c : all_gases_and_fluxes())
    for (const auto* field : {&porous_box, &random_field}) {
      const std::string name =
          c.name + (field == &porous_box ? ", porous box" : ", random alpha_g");
      SCOPED_TRACE(name);
      if (cfd_test::world_rank() == 0) std::printf("%s, walls: ", name.c_str());
      cfd::GasSolver solver(box_config(c.gas, c.flux, BoundaryType::wall), MPI_COMM_WORLD);
      solver.set_alpha_g(*field);
      solver.set_state(blast(c.gas));
      const Drift d = run_and_track(solver, kSteps, momentum_scale(solver));
      EXPECT_LT(d.mass, 1e-13);
      EXPECT_LT(d.energy, 1e-13);
    }
}

/// Control: momentum is not a conserved total in a closed box (the wall pressure pushes the
/// off-centre blast), so the drift measure does see real changes.
TEST(Conservation, ControlMomentumChangesInClosedBox) {
  const cfd::GasModel gas = cfd::CaloricallyPerfectGas{1.4, 287.05};
  cfd::GasSolver solver(box_config(gas, FluxScheme::slau2, BoundaryType::wall), MPI_COMM_WORLD);
  solver.set_state(blast(gas));
  if (cfd_test::world_rank() == 0) std::printf("control, walls: ");
  const Drift d = run_and_track(solver, kSteps, momentum_scale(solver));
  EXPECT_GT(std::max(d.momentum_x, d.momentum_y), 1e-6);
}

// ---- mirror symmetry about y = (y_min + y_max)/2 ------------------------------------------------

/// Row j and its mirror row ny-1-j see exactly mirrored data if the initial fields are evaluated
/// from the cell's index distance to the mid-line, which is exact in floating point.
double distance_from_midline(const cfd::Grid& grid, double y) {
  const int j = static_cast<int>(std::lround((y - grid.y_min) / grid.dy() - 0.5));
  return std::abs((j + 0.5) - 0.5 * grid.ny) * grid.dy();
}

struct Asymmetry {
  double rho = 0.0, u = 0.0, v = 0.0, p = 0.0;
  double max_abs_v = 0.0;  // to show that v is not trivially zero
};

Asymmetry mirror_asymmetry(const cfd::GasSolver& solver) {
  const cfd::Grid& grid = solver.grid();
  Asymmetry a;
  double rho_scale = 0.0, p_scale = 0.0, speed_scale = 0.0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) {
      const int c = solver.index(i, j), m = solver.index(i, grid.ny - 1 - j);
      a.rho = std::max(a.rho, std::abs(solver.rho()[c] - solver.rho()[m]));
      a.u = std::max(a.u, std::abs(solver.u()[c] - solver.u()[m]));
      a.v = std::max(a.v, std::abs(solver.v()[c] + solver.v()[m]));
      a.p = std::max(a.p, std::abs(solver.p()[c] - solver.p()[m]));
      rho_scale = std::max(rho_scale, solver.rho()[c]);
      p_scale = std::max(p_scale, solver.p()[c]);
      speed_scale = std::max({speed_scale, std::abs(solver.u()[c]), std::abs(solver.v()[c])});
      a.max_abs_v = std::max(a.max_abs_v, std::abs(solver.v()[c]));
    }
  double values[8] = {a.rho, a.u, a.v, a.p, a.max_abs_v, rho_scale, p_scale, speed_scale};
  MPI_Allreduce(MPI_IN_PLACE, values, 8, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  // Relative to the largest value of each field (velocity: the largest speed component).
  return {values[0] / values[5], values[1] / values[7], values[2] / values[7],
          values[3] / values[6], values[4]};
}

void report_and_check(const std::string& name, const Asymmetry& a, double tolerance) {
  if (cfd_test::world_rank() == 0)
    std::printf(
        "%s: relative mirror asymmetry rho %.2e, u %.2e, v %.2e, p %.2e (max |v| = %.1f "
        "m/s)\n",
        name.c_str(), a.rho, a.u, a.v, a.p, a.max_abs_v);
  EXPECT_LT(a.rho, tolerance);
  EXPECT_LT(a.u, tolerance);
  EXPECT_LT(a.v, tolerance);
  EXPECT_LT(a.p, tolerance);
  EXPECT_GT(a.max_abs_v, 10.0);  // a genuinely 2-D flow
}

TEST(Symmetry, BlastCentredInYStaysMirrorSymmetric) {
  for (const GasAndFlux& c : all_gases_and_fluxes()) {
    SCOPED_TRACE(c.name);
    cfd::GasSolverConfig config = box_config(c.gas, c.flux, BoundaryType::wall);
    cfd::GasSolver solver(config, MPI_COMM_WORLD);
    const double R = gas_constant(c.gas);
    const cfd::Grid grid = config.grid;
    solver.set_state([&](double x, double y) {
      const double dy = distance_from_midline(grid, y);
      const bool inside = (x - 0.22) * (x - 0.22) + dy * dy < 0.08 * 0.08;
      const double p = inside ? 10.0 * kPressure : kPressure;
      const double T = inside ? 2.0 * kTemperature : kTemperature;
      return GasPrimitive{p / (R * T), 0.0, 0.0, p};
    });
    for (int step = 0; step < kSteps; ++step) solver.advance(solver.stable_time_step());
    report_and_check("blast, " + c.name, mirror_asymmetry(solver), 1e-13);
  }
}

TEST(Symmetry, ShockOverPorousBoxCentredInYStaysMirrorSymmetric) {
  for (const GasAndFlux& c : all_gases_and_fluxes()) {
    SCOPED_TRACE(c.name);
    cfd::GasSolverConfig config = box_config(c.gas, c.flux, BoundaryType::wall);
    const cfd::NormalShock shock = std::visit(
        [](const auto& g) { return cfd::moving_normal_shock(g, 1.66, kPressure, kTemperature); },
        c.gas);
    const GasPrimitive post{shock.post.rho, shock.post.u, 0.0, shock.post.p};
    const GasPrimitive ahead{kPressure / (gas_constant(c.gas) * kTemperature), 0.0, 0.0, kPressure};
    config.boundary[cfd::kXMin] = {BoundaryType::inflow, post};
    config.boundary[cfd::kXMax] = {BoundaryType::outflow, {}};
    cfd::GasSolver solver(config, MPI_COMM_WORLD);
    const cfd::Grid grid = config.grid;
    solver.set_alpha_g([&](double x, double y) {
      return (x > 0.25 && x < 0.35 && distance_from_midline(grid, y) < 0.1) ? 0.5 : 1.0;
    });
    solver.set_state([&](double x, double) { return x < 0.1 ? post : ahead; });
    for (int step = 0; step < kSteps; ++step) solver.advance(solver.stable_time_step());
    // Measured up to 1.1e-13 (Rusanov) after 300 steps; the shocks amplify round-off somewhat.
    report_and_check("shock over porous box, " + c.name, mirror_asymmetry(solver), 1e-12);
  }
}

/// A field of owned cells gathered from all ranks into one nx * ny array (index i + nx j).
std::vector<double> gather_global(const cfd::GasSolver& solver, const std::vector<double>& field) {
  const cfd::Grid& grid = solver.grid();
  std::vector<double> local;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) local.push_back(field[solver.index(i, j)]);
  std::vector<int> counts(solver.ranks()), offsets(solver.ranks());
  int total = 0;
  for (int r = 0; r < solver.ranks(); ++r) {
    counts[r] = solver.slab_of(r).nx_local * grid.ny;
    offsets[r] = total;
    total += counts[r];
  }
  std::vector<double> all(total), global(static_cast<size_t>(grid.nx) * grid.ny);
  MPI_Allgatherv(local.data(), static_cast<int>(local.size()), MPI_DOUBLE, all.data(),
                 counts.data(), offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  for (int r = 0; r < solver.ranks(); ++r) {
    const cfd::Slab slab = solver.slab_of(r);
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < slab.nx_local; ++i)
        global[slab.i_begin + i + static_cast<size_t>(grid.nx) * j] =
            all[offsets[r] + j * slab.nx_local + i];
  }
  return global;
}

TEST(Symmetry, TransposedProblemGivesTheTransposedSolution) {
  for (const GasAndFlux& c : all_gases_and_fluxes()) {
    SCOPED_TRACE(c.name);
    // Problem A: 30 x 15 cells of 20 mm x 10 mm; the shock comes in at x_min, leaves at x_max,
    // slip walls at y_min and y_max. B is A with x and y swapped.
    cfd::GasSolverConfig a = box_config(c.gas, c.flux, BoundaryType::wall);
    a.grid = {30, 15, 0.0, 0.6, 0.0, 0.15};
    const cfd::NormalShock shock = std::visit(
        [](const auto& g) { return cfd::moving_normal_shock(g, 1.66, kPressure, kTemperature); },
        c.gas);
    const double R = gas_constant(c.gas);
    const GasPrimitive post{shock.post.rho, shock.post.u, 0.0, shock.post.p};
    a.boundary[cfd::kXMin] = {BoundaryType::inflow, post};
    a.boundary[cfd::kXMax] = {BoundaryType::outflow, {}};
    cfd::GasSolverConfig b = a;
    b.grid = {15, 30, 0.0, 0.15, 0.0, 0.6};
    b.boundary[cfd::kXMin] = {BoundaryType::wall, {}};
    b.boundary[cfd::kXMax] = {BoundaryType::wall, {}};
    b.boundary[cfd::kYMin] = {BoundaryType::inflow, {post.rho, 0.0, post.u, post.p}};
    b.boundary[cfd::kYMax] = {BoundaryType::outflow, {}};
    // A's state: post-shock gas for x < 0.1 m, a hot high-pressure disc off the mid-line, and a
    // porous patch (alpha_g = 0.6) the shock runs into, also off the mid-line.
    auto state_a = [&](double x, double y) {
      const bool disc = (x - 0.3) * (x - 0.3) + (y - 0.05) * (y - 0.05) < 0.03 * 0.03;
      if (x < 0.1) return post;
      const double p = disc ? 5.0 * kPressure : kPressure;
      const double T = disc ? 1.5 * kTemperature : kTemperature;
      return GasPrimitive{p / (R * T), 0.0, 0.0, p};
    };
    auto alpha_a = [](double x, double y) {
      return (x > 0.4 && x < 0.5 && y > 0.02 && y < 0.08) ? 0.6 : 1.0;
    };
    cfd::GasSolver solver_a(a, MPI_COMM_WORLD), solver_b(b, MPI_COMM_WORLD);
    solver_a.set_alpha_g(alpha_a);
    solver_a.set_state(state_a);
    solver_b.set_alpha_g([&](double x, double y) { return alpha_a(y, x); });
    solver_b.set_state([&](double x, double y) {
      const GasPrimitive s = state_a(y, x);
      return GasPrimitive{s.rho, s.v, s.u, s.p};
    });
    for (int step = 0; step < 150; ++step) {
      const double dt = solver_a.stable_time_step();  // B's is the same but for round-off
      solver_a.advance(dt);
      solver_b.advance(dt);
    }
    const auto rho_a = gather_global(solver_a, solver_a.rho()),
               rho_b = gather_global(solver_b, solver_b.rho());
    const auto u_a = gather_global(solver_a, solver_a.u()),
               u_b = gather_global(solver_b, solver_b.u());
    const auto v_a = gather_global(solver_a, solver_a.v()),
               v_b = gather_global(solver_b, solver_b.v());
    const auto p_a = gather_global(solver_a, solver_a.p()),
               p_b = gather_global(solver_b, solver_b.p());
    double d_rho = 0.0, d_speed = 0.0, d_p = 0.0, rho_max = 0.0, p_max = 0.0, speed_max = 0.0,
           v_max = 0.0;
    for (int j = 0; j < a.grid.ny; ++j)
      for (int i = 0; i < a.grid.nx; ++i) {
        const size_t ca = i + static_cast<size_t>(a.grid.nx) * j;
        const size_t cb = j + static_cast<size_t>(b.grid.nx) * i;
        d_rho = std::max(d_rho, std::abs(rho_a[ca] - rho_b[cb]));
        d_p = std::max(d_p, std::abs(p_a[ca] - p_b[cb]));
        d_speed = std::max({d_speed, std::abs(u_a[ca] - v_b[cb]), std::abs(v_a[ca] - u_b[cb])});
        rho_max = std::max(rho_max, rho_a[ca]);
        p_max = std::max(p_max, p_a[ca]);
        speed_max = std::max({speed_max, std::abs(u_a[ca]), std::abs(v_a[ca])});
        v_max = std::max(v_max, std::abs(v_a[ca]));
      }
    if (cfd_test::world_rank() == 0)
      std::printf(
          "transpose, %s: relative difference rho %.2e, velocity %.2e, p %.2e (max |v| = "
          "%.1f m/s)\n",
          c.name.c_str(), d_rho / rho_max, d_speed / speed_max, d_p / p_max, v_max);
    EXPECT_GT(v_max, 10.0);  // the y sweep and the y walls did work
    EXPECT_LT(d_rho / rho_max, 1e-12);
    EXPECT_LT(d_speed / speed_max, 1e-12);
    EXPECT_LT(d_p / p_max, 1e-12);
  }
}

}  // namespace
