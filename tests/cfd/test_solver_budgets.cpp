// The budgets summary.json reports (docs/outputs.md) close: over a run, the change of the gas's
// totals of mass, momentum and energy is the sum over the four sides of boundary_inflow() plus
// source_integral(), to round-off, and not just on average. Checked every 10 steps while a
// shock enters through an inflow at x_min, leaves through an outflow at x_max and drives gas out
// through an outflow at y_max (a wall at y_min), over a static alpha_g dip (whose alpha_g grad p
// momentum goes into source_integral) with uniform momentum and energy sources and a uniform
// alpha_g rate (-p d(alpha_g)/dt). For RK3 this needs the stage weights 1/6, 1/6, 2/3 of the
// step's net flux; for forward Euler the weight 1; and every side counted with its sign.

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"

namespace {

using cfd::BoundaryType;
using cfd::GasPrimitive;
using cfd::TimeIntegrator;

constexpr double kPressure = 1.0e5, kDensity = 1.2;

struct Budget {
  double change[4], accounted[4];
};

Budget budget(const cfd::GasSolver& solver, const cfd::ConservedTotals& start) {
  const cfd::ConservedTotals end = solver.conserved_totals();
  const std::array<cfd::ConservedTotals, 4> inflow = solver.boundary_inflow();
  const cfd::ConservedTotals sources = solver.source_integral();
  Budget b{{end.mass - start.mass, end.momentum_x - start.momentum_x,
            end.momentum_y - start.momentum_y, end.energy - start.energy},
           {sources.mass, sources.momentum_x, sources.momentum_y, sources.energy}};
  for (const cfd::ConservedTotals& side : inflow) {
    b.accounted[0] += side.mass;
    b.accounted[1] += side.momentum_x;
    b.accounted[2] += side.momentum_y;
    b.accounted[3] += side.energy;
  }
  return b;
}

TEST(Budget, TotalsChangeByTheBoundaryInflowAndSourcesToRoundOff) {
  for (const auto& integrator : cfd::kTimeIntegrators)
    for (const auto& flux : cfd::kFluxSchemes) {
      cfd::GasSolverConfig config;
      config.grid = {40, 20, 0.0, 0.4, 0.0, 0.2};
      config.gas = cfd::CaloricallyPerfectGas{1.4, 287.05};
      config.numerics.flux = flux.value;
      config.numerics.time_integrator = integrator.value;
      config.numerics.cfl = integrator.value == TimeIntegrator::rk3 ? 0.5 : 0.2;
      config.boundary[cfd::kXMin] = {BoundaryType::inflow, GasPrimitive{2.0, 200.0, 20.0, 2.5e5}};
      config.boundary[cfd::kXMax].type = BoundaryType::outflow;
      config.boundary[cfd::kYMin].type = BoundaryType::wall;
      config.boundary[cfd::kYMax].type = BoundaryType::outflow;
      cfd::GasSolver solver(config, MPI_COMM_WORLD);
      solver.set_alpha_g([](double x, double y) {
        return 1.0 - 0.4 * std::exp(-((x - 0.15) * (x - 0.15) + (y - 0.08) * (y - 0.08)) / 0.003);
      });
      solver.set_state([](double x, double) {
        return x < 0.05 ? GasPrimitive{2.0, 200.0, 20.0, 2.5e5}
                        : GasPrimitive{kDensity, 0.0, 0.0, kPressure};
      });
      for (double& s : solver.momentum_source_x()) s = 2.0e3;   // N/m^3
      for (double& s : solver.momentum_source_y()) s = -1.0e3;  // N/m^3
      for (double& s : solver.energy_source()) s = 5.0e6;       // W/m^3
      for (double& r : solver.alpha_g_rate()) r = -20.0;        // 1/s
      const cfd::ConservedTotals start = solver.conserved_totals();
      // Scales: the totals at the start, momentum as the mass moving at 400 m/s.
      const double scale[4] = {start.mass, 400.0 * start.mass, 400.0 * start.mass, start.energy};
      const std::string label = std::string(integrator.name) + ", " + flux.name;
      const char* names[] = {"mass", "momentum_x", "momentum_y", "energy"};
      double worst[4] = {0.0, 0.0, 0.0, 0.0};  // largest |change - accounted| / scale
      for (int step = 1; step <= 60; ++step) {
        solver.advance(solver.stable_time_step());
        if (step % 10 != 0) continue;
        const Budget b = budget(solver, start);
        for (int k = 0; k < 4; ++k) {
          worst[k] = std::max(worst[k], std::abs(b.change[k] - b.accounted[k]) / scale[k]);
          // The flow must move each total, so that the budget means something.
          ASSERT_GT(std::abs(b.change[k]), 1e-4 * scale[k]) << names[k] << ", " << label;
          EXPECT_NEAR(b.change[k], b.accounted[k], 1e-12 * scale[k])
              << names[k] << " after " << step << " steps, " << label;
        }
      }
      std::printf("%-14s budget residual / scale: mass %.1e, momentum %.1e %.1e, energy %.1e\n",
                  label.c_str(), worst[0], worst[1], worst[2], worst[3]);
    }
}

}  // namespace
