// Throughput of the gas solver: cell-stage updates per second on one core, 2-D grid of 10^5
// cells (500 x 200), MUSCL-minmod + RK3, for each flux and both gas models. The flow is a Mach
// 1.66 shock crossing a porous box, so every branch of the schemes is exercised.
//   build/bench/bench_gas_solver [--benchmark_filter=...]

#include <benchmark/benchmark.h>
#include <mpi.h>

#include "cfd/gas_solver.hpp"
#include "cfd/shock_relations.hpp"

namespace {

cfd::GasSolver make_solver(cfd::GasModel gas, cfd::FluxScheme flux) {
  cfd::GasSolverConfig config;
  config.grid = cfd::Grid{500, 200, -0.5, 0.5, 0.0, 0.4};
  config.gas = gas;
  config.numerics.flux = flux;
  for (auto& bc : config.boundary) bc.type = cfd::BoundaryType::wall;
  config.boundary[cfd::kXMax].type = cfd::BoundaryType::outflow;
  cfd::GasSolver solver(config, MPI_COMM_WORLD);
  const cfd::NormalShock shock =
      cfd::moving_normal_shock(cfd::CaloricallyPerfectGas{}, 1.66, 101325.0, 293.0);
  const cfd::GasPrimitive ambient{101325.0 / (287.05 * 293.0), 0.0, 0.0, 101325.0};
  const cfd::GasPrimitive post{shock.post.rho, shock.post.u, 0.0, shock.post.p};
  solver.set_alpha_g(
      [](double x, double y) { return (x > 0.0 && x < 0.05 && y < 0.3) ? 0.6 : 1.0; });
  solver.set_state([&](double x, double) { return x < -0.05 ? post : ambient; });
  return solver;
}

void run(benchmark::State& state, cfd::GasModel gas, cfd::FluxScheme flux) {
  cfd::GasSolver solver = make_solver(gas, flux);
  const double dt = solver.stable_time_step();
  for (auto _ : state) solver.advance(dt);
  const double cells = static_cast<double>(solver.grid().nx) * solver.grid().ny;
  state.counters["cell_stage_updates_per_s"] =
      benchmark::Counter(cells * static_cast<double>(solver.stages_per_step()),
                         benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK_CAPTURE(run, calorically_perfect_slau2, cfd::CaloricallyPerfectGas{},
                  cfd::FluxScheme::slau2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, calorically_perfect_hllc, cfd::CaloricallyPerfectGas{},
                  cfd::FluxScheme::hllc)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, calorically_perfect_rusanov, cfd::CaloricallyPerfectGas{},
                  cfd::FluxScheme::rusanov)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, thermally_perfect_slau2, cfd::ThermallyPerfectAir{}, cfd::FluxScheme::slau2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, thermally_perfect_hllc, cfd::ThermallyPerfectAir{}, cfd::FluxScheme::hllc)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run, thermally_perfect_rusanov, cfd::ThermallyPerfectAir{},
                  cfd::FluxScheme::rusanov)
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  MPI_Finalize();
  return 0;
}
