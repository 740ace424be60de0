// Stability limits of the gas schemes against what the theory of each leads one to expect, on
// the problems of the scheme map (tests/support/scheme_trial.hpp; the map itself is
// bench/scheme_map.cpp and docs/schemes.md). "Stable" here means one run to the problem's end
// time without failure, growing error or new oscillations: a finite-time, empirical check.
// - first-order Rusanov (local Lax-Friedrichs, monotone for a scalar law up to CFL 1) and HLLC
//   with forward Euler add no oscillations up to CFL 1, and Rusanov fails just above it (the von
//   Neumann limit of a first-order upwind scheme);
// - MUSCL with forward Euler: its upwind-biased second-order operator has eigenvalues near the
//   imaginary axis, outside the forward-Euler disc, so only the limiter holds it, at small steps:
//   stable at CFL 0.2 (the case file's warning threshold), not at 0.5 where RK3 is;
// - RK3 (whose linear stability region reaches further along the imaginary axis) runs every flux
//   and reconstruction up to the CFL 1 the case file allows, with the accuracy of small steps.

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdio>
#include <string>

#include "support/scheme_trial.hpp"

namespace {

using cfd::FluxScheme;
using cfd::Reconstruction;
using cfd::TimeIntegrator;
using cfd_test::SchemeTrial;

cfd::Numerics numerics(FluxScheme flux, Reconstruction reconstruction, TimeIntegrator integrator,
                       double cfl) {
  cfd::Numerics n;
  n.flux = flux;
  n.reconstruction = reconstruction;
  n.time_integrator = integrator;
  n.cfl = cfl;
  return n;
}

SchemeTrial trial(const std::string& problem, const cfd::Numerics& n) {
  return cfd_test::run_map_trial(problem, n);
}

template <typename Enum, std::size_t N>
std::string name_of(const cfd::SchemeName<Enum> (&names)[N], Enum value) {
  for (const auto& named : names)
    if (named.value == value) return named.name;
  return "?";
}

std::string label(const std::string& problem, const cfd::Numerics& n) {
  return problem + " " + name_of(cfd::kFluxSchemes, n.flux) + " " +
         name_of(cfd::kReconstructions, n.reconstruction) + " " +
         name_of(cfd::kTimeIntegrators, n.time_integrator) + " CFL " +
         std::to_string(n.cfl).substr(0, 4);
}

void print(const std::string& label, const SchemeTrial& t) {
  std::printf("%-48s %s  L1(rho) %.3e  TV excess %.3f  %s\n", label.c_str(),
              t.completed ? "completed" : "FAILED   ", t.l1_rho, t.tv_excess, t.failure.c_str());
}

const char* const kProblems[] = {"sod", "moving_shock", "isentropic_vortex"};
const char* const k1dProblems[] = {"sod", "moving_shock"};

// Sod's exact profile is monotone in each wave: a TV above it is a new oscillation. The moving
// shock's TV excess has a floor from the start-up of the initial jump (3-5 % at CFL 0.1), which
// CFL 1 must not raise.
TEST(FirstOrderForwardEuler, NoSpuriousOscillationsUpToCflOne) {
  for (const FluxScheme flux : {FluxScheme::rusanov, FluxScheme::hllc})
    for (const char* problem : k1dProblems) {
      const auto n = [flux](double cfl) {
        return numerics(flux, Reconstruction::first_order, TimeIntegrator::euler, cfl);
      };
      const SchemeTrial t = trial(problem, n(1.0)), small = trial(problem, n(0.1));
      print(label(problem, n(1.0)), t);
      ASSERT_TRUE(t.completed) << problem;
      if (std::string(problem) == "sod") {
        EXPECT_LT(t.tv_excess, 0.01);  // HLLC at CFL 1.1: 0.024
      } else {
        EXPECT_LE(t.tv_excess, small.tv_excess) << problem;
      }
      // Less numerical diffusion at larger steps: the error falls towards CFL 1.
      EXPECT_LT(t.l1_rho, small.l1_rho) << problem;
    }
}

TEST(FirstOrderForwardEuler, RusanovFailsJustAboveCflOne) {
  for (const char* problem : kProblems) {
    const auto n = [](double cfl) {
      return numerics(FluxScheme::rusanov, Reconstruction::first_order, TimeIntegrator::euler, cfl);
    };
    const SchemeTrial at_one = trial(problem, n(1.0)), above = trial(problem, n(1.1));
    print(label(problem, n(1.0)), at_one);
    print(label(problem, n(1.1)), above);
    EXPECT_TRUE(at_one.completed) << problem;
    EXPECT_TRUE(above.unphysical) << problem;  // stopped by the solver's own check, not a crash
  }
}

// Every flux with each of `reconstructions` and `integrator` completes every problem at `cfl`
// with the accuracy of CFL 0.1 (L1 within 1.5x) and a TV excess below `tv_bound` where the
// exact solution has a monotone TV (not the vortex).
template <std::size_t N>
void expect_stable(TimeIntegrator integrator, double cfl,
                   const Reconstruction (&reconstructions)[N], double tv_bound) {
  for (const FluxScheme flux : {FluxScheme::slau2, FluxScheme::hllc, FluxScheme::rusanov})
    for (const Reconstruction reconstruction : reconstructions)
      for (const char* problem : kProblems) {
        const auto n = [&](double c) { return numerics(flux, reconstruction, integrator, c); };
        const SchemeTrial t = trial(problem, n(cfl)), small = trial(problem, n(0.1));
        print(label(problem, n(cfl)), t);
        ASSERT_TRUE(t.completed) << label(problem, n(cfl));
        EXPECT_LT(t.l1_rho, 1.5 * small.l1_rho) << label(problem, n(cfl));
        if (std::string(problem) != "isentropic_vortex") {
          EXPECT_LT(t.tv_excess, tv_bound) << label(problem, n(cfl));
        }
      }
}

// The case file warns about euler + MUSCL above CFL 0.2: every flux and limiter holds there
// (TV excess measured <= 0.052).
TEST(MusclForwardEuler, StableAtCflPointTwoWithEveryFluxAndLimiter) {
  const Reconstruction limiters[] = {Reconstruction::muscl_minmod, Reconstruction::muscl_van_leer};
  expect_stable(TimeIntegrator::euler, 0.2, limiters, 0.1);
}

TEST(MusclForwardEuler, IsNotStableAtCflHalfWhereRk3Is) {
  for (const char* problem : kProblems) {
    const auto n = [](TimeIntegrator integrator) {
      return numerics(FluxScheme::slau2, Reconstruction::muscl_minmod, integrator, 0.5);
    };
    const SchemeTrial euler = trial(problem, n(TimeIntegrator::euler));
    const SchemeTrial rk3 = trial(problem, n(TimeIntegrator::rk3));
    print(label(problem, n(TimeIntegrator::euler)), euler);
    print(label(problem, n(TimeIntegrator::rk3)), rk3);
    ASSERT_TRUE(rk3.completed) << problem;
    if (!euler.completed) continue;  // failed outright: unstable
    EXPECT_GT(euler.l1_rho, 3.0 * rk3.l1_rho) << problem;
    if (std::string(problem) != "isentropic_vortex") {
      EXPECT_GT(euler.tv_excess, 1.0) << problem;
      EXPECT_LT(rk3.tv_excess, 0.05) << problem;
    }
  }
}

// TV excess at most 0.128 (SLAU2 + MUSCL-minmod on the moving shock; 0.33 at CFL 1.1).
TEST(Rk3, EveryFluxAndReconstructionRunsUpToCflOne) {
  const Reconstruction all[] = {Reconstruction::first_order, Reconstruction::muscl_minmod,
                                Reconstruction::muscl_van_leer};
  expect_stable(TimeIntegrator::rk3, 1.0, all, 0.15);
}

}  // namespace
