#pragma once
// 1-D Riemann problems with their exact solutions (Sod, Lax, a single Mach 1.66 moving shock), for
// the verification tests and the scheme map (bench/scheme_map.cpp).

#include <functional>
#include <string>

#include "cfd/gas_model.hpp"
#include "cfd/gas_solver.hpp"
#include "cfd/shock_relations.hpp"
#include "support/exact_riemann.hpp"

namespace cfd_test {

/// A 1-D problem on [x_min, x_max] with a discontinuity at x_split and its exact solution.
struct RiemannProblem {
  std::string name;
  double gamma, R;
  double x_min, x_max, x_split, t_end;
  cfd::GasPrimitive left, right;
  std::function<PrimitiveState1D(double x)> exact;  // exact solution at t_end
};

inline RiemannProblem riemann_problem(const std::string& name, PrimitiveState1D left,
                                      PrimitiveState1D right, double t_end) {
  RiemannProblem problem{name,
                         1.4,
                         1.0,
                         0.0,
                         1.0,
                         0.5,
                         t_end,
                         {left.rho, left.u, 0.0, left.p},
                         {right.rho, right.u, 0.0, right.p},
                         {}};
  const cfd_test::ExactRiemannSolver exact(left, right, problem.gamma);
  problem.exact = [exact, problem](double x) {
    return exact.sample((x - problem.x_split) / problem.t_end);
  };
  return problem;
}

/// Sod (1978): rarefaction, contact and shock, t = 0.2.
inline RiemannProblem sod() {
  return riemann_problem("Sod", {1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 0.2);
}

/// Lax (1954): a stronger contact and shock, t = 0.14.
inline RiemannProblem lax() {
  return riemann_problem("Lax", {0.445, 0.698, 3.528}, {0.5, 0.0, 0.571}, 0.14);
}

/// A Mach 1.66 shock into calorically perfect air at 101325 Pa, 293 K, starting at x = 0.25 m and
/// moving 0.5 m: the exact solution is the same single jump displaced by W t.
inline RiemannProblem moving_shock() {
  const cfd::CaloricallyPerfectGas air{1.4, 287.05};
  const double p1 = 101325.0, T1 = 293.0;
  const cfd::NormalShock shock = cfd::moving_normal_shock(air, 1.66, p1, T1);
  RiemannProblem problem;
  problem.name = "Mach 1.66 shock";
  problem.gamma = air.gamma;
  problem.R = air.R;
  problem.x_min = 0.0;
  problem.x_max = 1.0;
  problem.x_split = 0.25;
  problem.t_end = 0.5 / shock.shock_speed;
  problem.left = {shock.post.rho, shock.post.u, 0.0, shock.post.p};
  problem.right = {p1 / (air.R * T1), 0.0, 0.0, p1};
  const double x_shock = problem.x_split + shock.shock_speed * problem.t_end;
  const cfd::GasPrimitive post = problem.left, ahead = problem.right;
  problem.exact = [=](double x) {
    const cfd::GasPrimitive& s = x < x_shock ? post : ahead;
    return PrimitiveState1D{s.rho, s.u, s.p};
  };
  return problem;
}

}  // namespace cfd_test
