// Cost of one numerical-flux evaluation (SLAU2, HLLC, Rusanov) over an array of 1e5 face-state
// pairs of a calorically perfect gas. Two data sets: "random" (independent, mixed sub- and
// supersonic pairs: worst case for branch prediction) and "smooth" (R close to L and the states
// varying slowly along the array, as in a resolved flow field). Reported: ns_per_flux.

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "cfd/flux/face_state.hpp"
#include "cfd/flux/hllc.hpp"
#include "cfd/flux/rusanov.hpp"
#include "cfd/flux/slau2.hpp"

namespace {

constexpr int kFaces = 100000;
constexpr double kGamma = 1.4;

struct Face {
  cfd::FaceState left, right;
  double nx, ny;
};

// The faces as the solver's face-line kernel holds them: one contiguous array per quantity.
struct FaceArrays {
  std::array<std::vector<double>, 6> left, right;  // rho, u, v, p, c, H
  std::vector<double> nx, ny;
  std::array<std::vector<double>, 4> flux;

  explicit FaceArrays(const std::vector<Face>& faces) {
    const auto fields = [](const cfd::FaceState& s) {
      return std::array<double, 6>{s.rho, s.u, s.v, s.p, s.c, s.H};
    };
    for (const Face& face : faces) {
      const auto l = fields(face.left), r = fields(face.right);
      for (int q = 0; q < 6; ++q) left[q].push_back(l[q]), right[q].push_back(r[q]);
      nx.push_back(face.nx), ny.push_back(face.ny);
    }
    for (auto& f : flux) f.resize(faces.size());
  }
  cfd::FaceState left_state(int i) const {
    return {left[0][i], left[1][i], left[2][i], left[3][i], left[4][i], left[5][i]};
  }
  cfd::FaceState right_state(int i) const {
    return {right[0][i], right[1][i], right[2][i], right[3][i], right[4][i], right[5][i]};
  }
};

cfd::FaceState perfect_gas_state(double rho, double u, double v, double p) {
  return {rho,
          u,
          v,
          p,
          std::sqrt(kGamma * p / rho),
          kGamma / (kGamma - 1.0) * p / rho + 0.5 * (u * u + v * v)};
}

// Air-like states of a shock-tube run: rho 0.1-10 kg/m^3, p 1e4-1e6 Pa, |u|, |v| < 600 m/s.
std::vector<Face> make_faces(bool smooth) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto random_state = [&] {
    return perfect_gas_state(std::pow(10.0, -1.0 + 2.0 * unit(rng)), 1200.0 * (unit(rng) - 0.5),
                             1200.0 * (unit(rng) - 0.5), std::pow(10.0, 4.0 + 2.0 * unit(rng)));
  };
  const auto nudged = [&](const cfd::FaceState& s, double amount) {
    const auto factor = [&] { return 1.0 + amount * (unit(rng) - 0.5); };
    return perfect_gas_state(s.rho * factor(), s.u * factor() + amount * 10.0 * (unit(rng) - 0.5),
                             s.v * factor(), s.p * factor());
  };
  std::vector<Face> faces;
  faces.reserve(kFaces);
  cfd::FaceState drifting = random_state();
  for (int i = 0; i < kFaces; ++i) {
    const double angle = 6.283185307179586 * unit(rng);
    if (smooth) {
      drifting = nudged(drifting, 0.002);
      faces.push_back({drifting, nudged(drifting, 0.02), std::cos(angle), std::sin(angle)});
    } else {
      faces.push_back({random_state(), random_state(), std::cos(angle), std::sin(angle)});
    }
  }
  return faces;
}

template <cfd::Flux (*FluxFunction)(const cfd::FaceState&, const cfd::FaceState&, double, double)>
void bench_flux(benchmark::State& state) {
  FaceArrays faces(make_faces(state.range(0) != 0));
  const int n = static_cast<int>(faces.nx.size());
  for (auto _ : state) {
    // One loop over many faces, vectorised as in the solver's face-line kernel.
#pragma omp simd
    for (int i = 0; i < n; ++i) {
      const cfd::Flux f =
          FluxFunction(faces.left_state(i), faces.right_state(i), faces.nx[i], faces.ny[i]);
      faces.flux[0][i] = f.mass, faces.flux[1][i] = f.mom_x;
      faces.flux[2][i] = f.mom_y, faces.flux[3][i] = f.energy;
    }
    benchmark::ClobberMemory();
  }
  // Seconds per flux (shown with an SI prefix, e.g. "7.1n" = 7.1 ns).
  state.counters["ns_per_flux"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

void data_sets(benchmark::internal::Benchmark* b) {
  b->ArgName("smooth")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
}

BENCHMARK(bench_flux<cfd::slau2_flux>)->Name("slau2")->Apply(data_sets);
BENCHMARK(bench_flux<cfd::hllc_flux>)->Name("hllc")->Apply(data_sets);
BENCHMARK(bench_flux<cfd::rusanov_flux>)->Name("rusanov")->Apply(data_sets);

}  // namespace
