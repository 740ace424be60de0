// Stability limits of the gas schemes against what the theory of each says, on the problems of
// the scheme map (tests/support/scheme_trial.hpp; the map itself is bench/scheme_map.cpp and
// docs/schemes.md):
// - first-order Rusanov/HLLC with forward Euler is monotone up to CFL 1 and Rusanov loses
//   stability just above it (von Neumann limit of a first-order upwind scheme);
// - MUSCL with forward Euler is not stable at CFL 0.5 (its upwind-biased second-order operator has
//   eigenvalues along the imaginary axis, outside the forward-Euler disc), where SSP-RK3 is;
// - SSP-RK3 runs every flux and reconstruction up to the CFL 1 that the case file allows, with the
//   accuracy of small steps.

#include <gtest/gtest.h>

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

// The map's problems and grids.
SchemeTrial trial(const std::string& problem, const cfd::Numerics& n) {
  if (problem == "sod") return cfd_test::run_trial(cfd_test::sod(), n, 400);
  if (problem == "moving_shock") return cfd_test::run_trial(cfd_test::moving_shock(), n, 400);
  return cfd_test::run_trial(cfd_test::isentropic_vortex(), n, 40);
}

void print(const std::string& label, const SchemeTrial& t) {
  std::printf("%-48s %s  L1(rho) %.3e  TV excess %.3f  %s\n", label.c_str(),
              t.completed ? "completed" : "FAILED   ", t.l1_rho, t.tv_excess, t.failure.c_str());
}

const char* const kProblems[] = {"sod", "moving_shock", "isentropic_vortex"};
const char* const k1dProblems[] = {"sod", "moving_shock"};

TEST(FirstOrderForwardEuler, MonotoneFluxesAreStableUpToCflOne) {
  for (const FluxScheme flux : {FluxScheme::rusanov, FluxScheme::hllc})
    for (const char* problem : k1dProblems) {
      const SchemeTrial t =
          trial(problem, numerics(flux, Reconstruction::first_order, TimeIntegrator::euler, 1.0));
      const SchemeTrial small =
          trial(problem, numerics(flux, Reconstruction::first_order, TimeIntegrator::euler, 0.1));
      print(std::string(problem) + (flux == FluxScheme::hllc ? " hllc" : " rusanov") + " CFL 1", t);
      ASSERT_TRUE(t.completed) << problem;
      EXPECT_LT(t.tv_excess, 0.05) << problem;  // no new extrema beyond round-off-level wiggles
      // Less numerical diffusion at larger steps: the error falls towards CFL 1.
      EXPECT_LT(t.l1_rho, small.l1_rho) << problem;
    }
}

TEST(FirstOrderForwardEuler, RusanovLosesStabilityJustAboveCflOne) {
  for (const char* problem : kProblems) {
    const SchemeTrial t = trial(problem, numerics(FluxScheme::rusanov, Reconstruction::first_order,
                                                  TimeIntegrator::euler, 1.1));
    print(std::string(problem) + " rusanov first order euler CFL 1.1", t);
    EXPECT_FALSE(t.completed) << problem;
  }
}

TEST(MusclForwardEuler, IsNotStableAtCflHalfWhereRk3Is) {
  for (const char* problem : kProblems) {
    const auto run = [problem](TimeIntegrator integrator) {
      return trial(problem,
                   numerics(FluxScheme::slau2, Reconstruction::muscl_minmod, integrator, 0.5));
    };
    const SchemeTrial euler = run(TimeIntegrator::euler), rk3 = run(TimeIntegrator::rk3);
    print(std::string(problem) + " slau2 muscl_minmod euler CFL 0.5", euler);
    print(std::string(problem) + " slau2 muscl_minmod rk3 CFL 0.5", rk3);
    ASSERT_TRUE(rk3.completed);
    if (!euler.completed) continue;  // failed outright: unstable
    EXPECT_GT(euler.l1_rho, 3.0 * rk3.l1_rho) << problem;
    if (std::string(problem) != "isentropic_vortex") {
      EXPECT_GT(euler.tv_excess, 1.0) << problem;
      EXPECT_LT(rk3.tv_excess, 0.05) << problem;
    }
  }
}

TEST(SspRk3, EveryFluxAndReconstructionRunsUpToCflOne) {
  for (const FluxScheme flux : {FluxScheme::slau2, FluxScheme::hllc, FluxScheme::rusanov})
    for (const Reconstruction reconstruction :
         {Reconstruction::first_order, Reconstruction::muscl_minmod,
          Reconstruction::muscl_van_leer})
      for (const char* problem : kProblems) {
        const SchemeTrial t =
            trial(problem, numerics(flux, reconstruction, TimeIntegrator::rk3, 1.0));
        const SchemeTrial small =
            trial(problem, numerics(flux, reconstruction, TimeIntegrator::rk3, 0.1));
        print(std::string(problem) + " rk3 CFL 1 (flux " + std::to_string(static_cast<int>(flux)) +
                  ", reconstruction " + std::to_string(static_cast<int>(reconstruction)) + ")",
              t);
        ASSERT_TRUE(t.completed) << problem;
        EXPECT_LT(t.l1_rho, 1.5 * small.l1_rho) << problem;
        if (std::string(problem) != "isentropic_vortex") {
          EXPECT_LT(t.tv_excess, 0.15) << problem;
        }
      }
}

}  // namespace
