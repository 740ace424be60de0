// Tests of the exact Riemann solver used as reference data (tests/support/exact_riemann.hpp).
// Star values: Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed.,
// Table 4.2 (tests 1-5, gamma = 1.4). The Lax-problem values were derived independently by
// bisection on the same pressure function in 40-digit arithmetic (mpmath), not by this code.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "support/exact_riemann.hpp"

namespace {

using cfd_test::ExactRiemannSolver;
using cfd_test::PrimitiveState1D;

constexpr double kGamma = 1.4;

double sound_speed(const PrimitiveState1D& s) { return std::sqrt(kGamma * s.p / s.rho); }
double total_energy(const PrimitiveState1D& s) {
  return s.p / (kGamma - 1.0) + 0.5 * s.rho * s.u * s.u;
}

// Star densities as seen by sampling just either side of the contact (x/t = u*).
double star_density_left(const ExactRiemannSolver& solver) {
  return solver.sample(solver.star_velocity() - 1e-9).rho;
}
double star_density_right(const ExactRiemannSolver& solver) {
  return solver.sample(solver.star_velocity() + 1e-9).rho;
}

struct ToroCase {
  const char* name;
  PrimitiveState1D left, right;
  double p_star, u_star, rho_star_left, rho_star_right;  // Toro Table 4.2
};

// Toro's Table 4.2 prints 5-6 significant digits; 1e-5 relative covers its rounding (test 5's
// p* = 1691.64 and u* = 8.68975 are truncated: the root is 1691.647, 8.689774).
const ToroCase kToroCases[] = {
    {"test1_sod", {1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 0.30313, 0.92745, 0.42632, 0.26557},
    {"test2_123", {1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 0.00189, 0.0, 0.02185, 0.02185},
    {"test3", {1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 460.894, 19.5975, 0.57506, 5.99924},
    {"test4", {1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, 46.0950, -6.19633, 5.99242, 0.57511},
    {"test5",
     {5.99924, 19.5975, 460.894},
     {5.99242, -6.19633, 46.0950},
     1691.64,
     8.68975,
     14.2823,
     31.0426},
};

// Tolerance for a value printed with a few significant digits: 1e-5 relative, but at least half
// a unit in the 5th decimal (test 2's p* = 0.00189 has only 3 significant digits).
double table_tolerance(double printed) { return std::max(1e-5 * std::fabs(printed), 5e-6); }

TEST(ExactRiemann, ToroTable42StarValues) {
  for (const ToroCase& tc : kToroCases) {
    SCOPED_TRACE(tc.name);
    const ExactRiemannSolver solver(tc.left, tc.right, kGamma);
    EXPECT_NEAR(solver.star_pressure(), tc.p_star, table_tolerance(tc.p_star));
    EXPECT_NEAR(solver.star_velocity(), tc.u_star, table_tolerance(tc.u_star));
    EXPECT_NEAR(star_density_left(solver), tc.rho_star_left, table_tolerance(tc.rho_star_left));
    EXPECT_NEAR(star_density_right(solver), tc.rho_star_right, table_tolerance(tc.rho_star_right));
  }
}

TEST(ExactRiemann, SodStarStateToFiveDecimals) {
  const ExactRiemannSolver solver({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, kGamma);
  EXPECT_NEAR(solver.star_pressure(), 0.30313, 1e-5);
  EXPECT_NEAR(solver.star_velocity(), 0.92745, 1e-5);
}

TEST(ExactRiemann, LaxStarState) {
  // Derived values (40-digit bisection): p* = 2.46609791921, u* = 1.52872302663,
  // rho*_L = 0.34456847419 (behind the left rarefaction), rho*_R = 1.30408453203 (behind the
  // right shock).
  const ExactRiemannSolver solver({0.445, 0.698, 3.528}, {0.5, 0.0, 0.571}, kGamma);
  EXPECT_NEAR(solver.star_pressure(), 2.46609791921, 1e-10);
  EXPECT_NEAR(solver.star_velocity(), 1.52872302663, 1e-10);
  EXPECT_NEAR(star_density_left(solver), 0.34456847419, 1e-10);
  EXPECT_NEAR(star_density_right(solver), 1.30408453203, 1e-10);
}

TEST(ExactRiemann, FarFieldRecoversInitialStates) {
  for (const ToroCase& tc : kToroCases) {
    SCOPED_TRACE(tc.name);
    const ExactRiemannSolver solver(tc.left, tc.right, kGamma);
    const PrimitiveState1D far_left = solver.sample(-1e4);
    const PrimitiveState1D far_right = solver.sample(1e4);
    EXPECT_EQ(far_left.rho, tc.left.rho);
    EXPECT_EQ(far_left.u, tc.left.u);
    EXPECT_EQ(far_left.p, tc.left.p);
    EXPECT_EQ(far_right.rho, tc.right.rho);
    EXPECT_EQ(far_right.u, tc.right.u);
    EXPECT_EQ(far_right.p, tc.right.p);
  }
}

// A shock found from the sampled profile must satisfy all three Rankine-Hugoniot conditions and
// sit exactly where the profile jumps. The speed is taken from the mass jump; the momentum and
// energy jumps then test p* and rho* independently.
void expect_rankine_hugoniot(const ExactRiemannSolver& solver, const PrimitiveState1D& outer,
                             bool right_facing) {
  const double side = right_facing ? 1.0 : -1.0;
  const PrimitiveState1D star = solver.sample(solver.star_velocity() + side * 1e-9);
  const double S = (star.rho * star.u - outer.rho * outer.u) / (star.rho - outer.rho);
  const double speed_scale = std::fabs(S) + std::fabs(star.u) + std::fabs(outer.u);
  const double momentum_star = star.rho * star.u * (star.u - S) + star.p;
  const double momentum_outer = outer.rho * outer.u * (outer.u - S) + outer.p;
  const double momentum_scale = (star.rho + outer.rho) * speed_scale * speed_scale + star.p;
  EXPECT_NEAR(momentum_star, momentum_outer, 1e-12 * momentum_scale);
  const double energy_star = total_energy(star) * (star.u - S) + star.p * star.u;
  const double energy_outer = total_energy(outer) * (outer.u - S) + outer.p * outer.u;
  const double energy_scale = (total_energy(star) + star.p) * speed_scale;
  EXPECT_NEAR(energy_star, energy_outer, 1e-12 * energy_scale);
  // The sampled profile jumps at S.
  const double eps = 1e-9 * std::max(1.0, std::fabs(S));
  const PrimitiveState1D behind = solver.sample(S - side * eps);
  const PrimitiveState1D ahead = solver.sample(S + side * eps);
  EXPECT_DOUBLE_EQ(behind.rho, star.rho);
  EXPECT_DOUBLE_EQ(ahead.rho, outer.rho);
}

TEST(ExactRiemann, ShocksSatisfyRankineHugoniot) {
  {
    SCOPED_TRACE("Sod right shock");
    const PrimitiveState1D left{1.0, 0.0, 1.0}, right{0.125, 0.0, 0.1};
    expect_rankine_hugoniot(ExactRiemannSolver(left, right, kGamma), right, true);
  }
  {
    SCOPED_TRACE("Lax right shock");
    const PrimitiveState1D left{0.445, 0.698, 3.528}, right{0.5, 0.0, 0.571};
    expect_rankine_hugoniot(ExactRiemannSolver(left, right, kGamma), right, true);
  }
  {
    SCOPED_TRACE("Toro test 5: shocks on both sides");
    const PrimitiveState1D left{5.99924, 19.5975, 460.894}, right{5.99242, -6.19633, 46.0950};
    const ExactRiemannSolver solver(left, right, kGamma);
    expect_rankine_hugoniot(solver, left, false);
    expect_rankine_hugoniot(solver, right, true);
  }
  {
    SCOPED_TRACE("Toro test 4 left shock");
    const PrimitiveState1D left{1.0, 0.0, 0.01}, right{1.0, 0.0, 100.0};
    expect_rankine_hugoniot(ExactRiemannSolver(left, right, kGamma), left, false);
  }
}

// Inside a left rarefaction fan the flow is isentropic, the Riemann invariant u + 2c/(g-1) is
// that of the left state, and each ray is a characteristic: x/t = u - c.
TEST(ExactRiemann, LeftRarefactionFanIsSimpleWave) {
  const PrimitiveState1D left{1.0, 0.0, 1.0}, right{0.125, 0.0, 0.1};
  const ExactRiemannSolver solver(left, right, kGamma);
  const double c_left = sound_speed(left);
  const double head = left.u - c_left;
  const PrimitiveState1D star = solver.sample(solver.star_velocity() - 1e-9);
  const double tail = star.u - sound_speed(star);
  ASSERT_LT(head, tail);
  const double entropy_left = left.p / std::pow(left.rho, kGamma);
  const double invariant_left = left.u + 2.0 * c_left / (kGamma - 1.0);
  for (int i = 1; i < 100; ++i) {
    const double xi = head + (tail - head) * i / 100.0;
    const PrimitiveState1D s = solver.sample(xi);
    const double c = sound_speed(s);
    EXPECT_NEAR(s.p / std::pow(s.rho, kGamma), entropy_left, 1e-13);
    EXPECT_NEAR(s.u + 2.0 * c / (kGamma - 1.0), invariant_left, 1e-13);
    EXPECT_NEAR(s.u - c, xi, 1e-13);
  }
  // The fan is continuous at both edges.
  const PrimitiveState1D just_inside_head = solver.sample(head + 1e-9);
  const PrimitiveState1D just_inside_tail = solver.sample(tail - 1e-9);
  EXPECT_NEAR(just_inside_head.rho, left.rho, 1e-8);
  EXPECT_NEAR(just_inside_tail.rho, star.rho, 1e-8);
  EXPECT_NEAR(just_inside_tail.p, star.p, 1e-8);
}

// a and b are mirror images of each other (x -> -x): the same rho and p, opposite u.
void expect_mirror_images(const PrimitiveState1D& a, const PrimitiveState1D& b, double tol) {
  EXPECT_NEAR(a.rho, b.rho, tol);
  EXPECT_NEAR(a.u, -b.u, tol);
  EXPECT_NEAR(a.p, b.p, tol);
}

TEST(ExactRiemann, SymmetricDoubleRarefactionIsMirrorSymmetric) {
  const ExactRiemannSolver solver({1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, kGamma);
  EXPECT_EQ(solver.star_velocity(), 0.0);
  for (double xi = 0.05; xi < 3.0; xi += 0.1) {
    expect_mirror_images(solver.sample(-xi), solver.sample(xi), 1e-14);
  }
}

TEST(ExactRiemann, MirroredProblemGivesMirroredSolution) {
  const PrimitiveState1D left{0.445, 0.698, 3.528}, right{0.5, 0.0, 0.571};
  const ExactRiemannSolver solver(left, right, kGamma);
  const ExactRiemannSolver mirrored({right.rho, -right.u, right.p}, {left.rho, -left.u, left.p},
                                    kGamma);
  EXPECT_NEAR(mirrored.star_pressure(), solver.star_pressure(), 1e-13);
  EXPECT_NEAR(mirrored.star_velocity(), -solver.star_velocity(), 1e-13);
  for (double xi = -4.0; xi < 4.0; xi += 0.0731) {
    expect_mirror_images(solver.sample(xi), mirrored.sample(-xi), 1e-12);
  }
}

TEST(ExactRiemann, IdenticalStatesGiveUniformSolution) {
  const PrimitiveState1D s{1.3, 0.7, 2.0};
  const ExactRiemannSolver solver(s, s, kGamma);
  EXPECT_NEAR(solver.star_pressure(), s.p, 1e-14);
  EXPECT_NEAR(solver.star_velocity(), s.u, 1e-14);
  for (double xi = -3.0; xi < 3.0; xi += 0.25) {
    EXPECT_NEAR(solver.sample(xi).rho, s.rho, 1e-13);
  }
}

TEST(ExactRiemann, RejectsVacuumAndBadInput) {
  EXPECT_THROW(ExactRiemannSolver({1.0, -5.0, 0.4}, {1.0, 5.0, 0.4}, kGamma), std::domain_error);
  EXPECT_THROW(ExactRiemannSolver({-1.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, kGamma),
               std::invalid_argument);
  EXPECT_THROW(ExactRiemannSolver({1.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, kGamma), std::invalid_argument);
  EXPECT_THROW(ExactRiemannSolver({1.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, 1.0), std::invalid_argument);
}

// --- conservation of the sampled profile -------------------------------------------------------

struct ConservedIntegrals {
  double mass, momentum, energy;
};

// Midpoint rule for (rho, rho u, rho E) of the profile on [-half_width, half_width] at time t
// (discontinuity at x0 = 0). Each jump costs at most |jump| * h / 2.
ConservedIntegrals integrate_profile(const ExactRiemannSolver& solver, double half_width, double t,
                                     int cells) {
  const double h = 2.0 * half_width / cells;
  ConservedIntegrals sum{0.0, 0.0, 0.0};
  for (int i = 0; i < cells; ++i) {
    const double x = -half_width + (i + 0.5) * h;
    const PrimitiveState1D s = solver.sample(x / t);
    sum.mass += s.rho;
    sum.momentum += s.rho * s.u;
    sum.energy += total_energy(s);
  }
  return {sum.mass * h, sum.momentum * h, sum.energy * h};
}

// Upper bound on every wave speed of the problem: rarefaction edges move at most |u| + c,
// shocks at |u_K| + c_K sqrt((g+1)/(2g) p*/p_K + (g-1)/(2g)).
double wave_speed_bound(const ExactRiemannSolver& solver, const PrimitiveState1D& left,
                        const PrimitiveState1D& right) {
  double bound = 0.0;
  for (const PrimitiveState1D& s : {left, right}) {
    const double ratio = std::max(1.0, solver.star_pressure() / s.p);
    const double mach =
        std::sqrt((kGamma + 1.0) / (2.0 * kGamma) * ratio + (kGamma - 1.0) / (2.0 * kGamma));
    bound = std::max(
        bound, std::max(std::fabs(s.u), std::fabs(solver.star_velocity())) + sound_speed(s) * mach);
  }
  return bound;
}

// With all waves inside [-L, L], d/dt of the integral of U is the flux in at -L minus the flux
// out at L, both those of the untouched initial states.
void expect_profile_conserves(const PrimitiveState1D& left, const PrimitiveState1D& right,
                              int cells, double rel_tol) {
  const ExactRiemannSolver solver(left, right, kGamma);
  const double half_width = 1.0;
  const double t = 0.8 * half_width / wave_speed_bound(solver, left, right);
  // The waves really are inside the window.
  ASSERT_EQ(solver.sample(-half_width / t).rho, left.rho);
  ASSERT_EQ(solver.sample(half_width / t).rho, right.rho);

  const ConservedIntegrals at_t = integrate_profile(solver, half_width, t, cells);
  const double mass_0 = half_width * (left.rho + right.rho);
  const double momentum_0 = half_width * (left.rho * left.u + right.rho * right.u);
  const double energy_0 = half_width * (total_energy(left) + total_energy(right));
  const double mass_change = t * (left.rho * left.u - right.rho * right.u);
  const double momentum_change =
      t * ((left.rho * left.u * left.u + left.p) - (right.rho * right.u * right.u + right.p));
  const double energy_change =
      t * (left.u * (total_energy(left) + left.p) - right.u * (total_energy(right) + right.p));

  const auto tol = [&](double initial, double change) {
    return rel_tol * (std::fabs(initial) + std::fabs(change) + 1e-300);
  };
  EXPECT_NEAR(at_t.mass, mass_0 + mass_change, tol(mass_0, mass_change));
  // Momentum can vanish initially (Sod); measure its error against a characteristic momentum.
  const double momentum_scale =
      mass_0 * (std::fabs(left.u) + std::fabs(right.u) + sound_speed(left) + sound_speed(right));
  EXPECT_NEAR(at_t.momentum, momentum_0 + momentum_change, tol(momentum_scale, momentum_change));
  EXPECT_NEAR(at_t.energy, energy_0 + energy_change, tol(energy_0, energy_change));
}

TEST(ExactRiemann, SampledProfileConservesMassMomentumEnergy) {
  for (const ToroCase& tc : kToroCases) {
    SCOPED_TRACE(tc.name);
    expect_profile_conserves(tc.left, tc.right, 1 << 21, 1e-5);
  }
  SCOPED_TRACE("lax");
  expect_profile_conserves({0.445, 0.698, 3.528}, {0.5, 0.0, 0.571}, 1 << 21, 1e-5);
}

TEST(ExactRiemann, RandomProblemsConserve) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> log_unit(-2.0, 2.0);
  std::uniform_real_distribution<double> velocity(-3.0, 3.0);
  int solved = 0;
  while (solved < 24) {
    const PrimitiveState1D left{std::pow(10.0, log_unit(rng)), velocity(rng),
                                std::pow(10.0, log_unit(rng))};
    const PrimitiveState1D right{std::pow(10.0, log_unit(rng)), velocity(rng),
                                 std::pow(10.0, log_unit(rng))};
    // Skip draws that open a vacuum (or come close: the integrals then lose accuracy).
    if (2.0 * (sound_speed(left) + sound_speed(right)) / (kGamma - 1.0) <
        1.2 * (right.u - left.u)) {
      continue;
    }
    SCOPED_TRACE(testing::Message()
                 << "left (" << left.rho << ", " << left.u << ", " << left.p << ") right ("
                 << right.rho << ", " << right.u << ", " << right.p << ")");
    expect_profile_conserves(left, right, 1 << 18, 1e-4);
    ++solved;
  }
}

}  // namespace
