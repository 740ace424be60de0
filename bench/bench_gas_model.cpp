// Cost of the per-cell thermodynamic work: T from e (done per cell per RK stage) for the
// thermally perfect gas (Newton, warm-started from the previous temperature) against the
// calorically perfect closed form, and the per-particle transport properties.
// The loops run over independent cells, as the solver does, so the numbers are throughput.
// main() comes from benchmark_main.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "cfd/gas_model.hpp"
#include "cfd/transport.hpp"

namespace {

constexpr std::size_t kCells = 4096;

/// Temperatures spread over 250-3000 K (the shock-tube range), e(T) of the gas, and the guesses
/// a solver would pass: the previous temperature, alternately 1 % low and 1 % high.
template <class Gas>
struct Cells {
  std::vector<double> T, e, guess;
  explicit Cells(const Gas& gas) : T(kCells), e(kCells), guess(kCells) {
    for (std::size_t i = 0; i < kCells; ++i) {
      T[i] = 250.0 + 2750.0 * static_cast<double>((i * 2654435761u) % kCells) / kCells;
      e[i] = gas.internal_energy(T[i]);
      guess[i] = T[i] * (i % 2 == 0 ? 0.99 : 1.01);
    }
  }
};

void set_time_per_call(benchmark::State& state) {
  state.counters["time_per_call"] = benchmark::Counter(
      static_cast<double>(kCells),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class Gas>
void temperature_from_energy(benchmark::State& state, const Gas& gas, bool warm_start) {
  const Cells<Gas> cells(gas);
  std::vector<double> T_out(kCells);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCells; ++i)
      T_out[i] =
          gas.temperature_from_internal_energy(cells.e[i], warm_start ? cells.guess[i] : -1.0);
    benchmark::DoNotOptimize(T_out.data());
    benchmark::ClobberMemory();
  }
  set_time_per_call(state);
}

void BM_TemperatureFromEnergy_CaloricallyPerfect(benchmark::State& state) {
  temperature_from_energy(state, cfd::CaloricallyPerfectGas{}, true);
}
void BM_TemperatureFromEnergy_ThermallyPerfect_WarmStart(benchmark::State& state) {
  temperature_from_energy(state, cfd::ThermallyPerfectAir{}, true);
}
void BM_TemperatureFromEnergy_ThermallyPerfect_ColdStart(benchmark::State& state) {
  temperature_from_energy(state, cfd::ThermallyPerfectAir{}, false);
}

/// The solver's vectorised variant: three fixed Newton steps per cell in an `omp simd` loop
/// (warm start, so every cell converges and no cell needs the iterating fall-back).
void BM_TemperatureFromEnergy_ThermallyPerfect_FixedStepsVectorised(benchmark::State& state) {
  const cfd::ThermallyPerfectAir air;
  const Cells<cfd::ThermallyPerfectAir> cells(air);
  std::vector<double> T_out(kCells);
  const int n = static_cast<int>(kCells);
  int unconverged = 0;
  for (auto _ : state) {
#pragma omp simd reduction(+ : unconverged)
    for (int i = 0; i < n; ++i) {
      bool converged = true;
      T_out[i] =
          air.temperature_from_internal_energy_fixed_steps(cells.e[i], cells.guess[i], converged);
      unconverged += !converged;
    }
    benchmark::DoNotOptimize(T_out.data());
    benchmark::ClobberMemory();
  }
  if (unconverged > 0) state.SkipWithError("a warm-started cell did not converge in three steps");
  set_time_per_call(state);
}

/// The forward direction, for scale: one polynomial evaluation.
void BM_InternalEnergy_ThermallyPerfect(benchmark::State& state) {
  const cfd::ThermallyPerfectAir air;
  const Cells<cfd::ThermallyPerfectAir> cells(air);
  std::vector<double> e_out(kCells);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCells; ++i) e_out[i] = air.internal_energy(cells.T[i]);
    benchmark::DoNotOptimize(e_out.data());
    benchmark::ClobberMemory();
  }
  set_time_per_call(state);
}

/// Viscosity and conductivity together, as the drag and heat-transfer laws need them per parcel.
void BM_AirTransport(benchmark::State& state) {
  const Cells<cfd::ThermallyPerfectAir> cells(cfd::ThermallyPerfectAir{});
  std::vector<double> mu_out(kCells), kappa_out(kCells);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCells; ++i) {
      const cfd::AirTransport transport = cfd::air_transport(cells.T[i]);
      mu_out[i] = transport.viscosity;
      kappa_out[i] = transport.thermal_conductivity;
    }
    benchmark::DoNotOptimize(mu_out.data());
    benchmark::DoNotOptimize(kappa_out.data());
    benchmark::ClobberMemory();
  }
  set_time_per_call(state);
}

BENCHMARK(BM_TemperatureFromEnergy_CaloricallyPerfect);
BENCHMARK(BM_TemperatureFromEnergy_ThermallyPerfect_WarmStart);
BENCHMARK(BM_TemperatureFromEnergy_ThermallyPerfect_ColdStart);
BENCHMARK(BM_TemperatureFromEnergy_ThermallyPerfect_FixedStepsVectorised);
BENCHMARK(BM_InternalEnergy_ThermallyPerfect);
BENCHMARK(BM_AirTransport);

}  // namespace
