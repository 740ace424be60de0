#pragma once
// Smooth 2-D flows with exact solutions on periodic boxes (a density wave, the isentropic vortex),
// for the convergence tests and the scheme map (bench/scheme_map.cpp).

#include <cmath>
#include <functional>
#include <string>

#include "cfd/gas_solver.hpp"

namespace cfd_test {

constexpr double kSmoothGamma = 1.4;
constexpr double kSmoothPi = 3.14159265358979323846;

struct SmoothProblem {
  std::string name;
  double x_min, x_max, y_min, y_max, t_end;
  std::function<cfd::GasPrimitive(double x, double y)> initial;
  std::function<cfd::GasPrimitive(double x, double y)> exact;  // at t_end
};

/// rho = 1 + 0.2 sin(2 pi (x + y)), u = v = 1, p = 1 on the unit square: after t = 0.25 the wave
/// has moved by (0.25, 0.25), half a wavelength along the diagonal, so the exact solution is
/// rho = 1 - 0.2 sin(2 pi (x + y)) with the same uniform u, v and p.
inline SmoothProblem density_wave() {
  SmoothProblem problem{"density wave", 0.0, 1.0, 0.0, 1.0, 0.25, {}, {}};
  problem.initial = [](double x, double y) {
    return cfd::GasPrimitive{1.0 + 0.2 * std::sin(2.0 * kSmoothPi * (x + y)), 1.0, 1.0, 1.0};
  };
  problem.exact = [](double x, double y) {
    return cfd::GasPrimitive{1.0 - 0.2 * std::sin(2.0 * kSmoothPi * (x + y)), 1.0, 1.0, 1.0};
  };
  return problem;
}

/// Isentropic vortex (Yee, Sandham & Djomehri 1999; Shu 1998) of strength 5 centred in the
/// periodic box [-5, 5]^2, carried by a mean flow (1, 1) for t = 10: one crossing of the box,
/// so the exact solution equals the initial field. R = 1, so T = p / rho.
inline SmoothProblem isentropic_vortex() {
  SmoothProblem problem{"isentropic vortex", -5.0, 5.0, -5.0, 5.0, 10.0, {}, {}};
  problem.initial = [](double x, double y) {
    constexpr double kStrength = 5.0;
    const double r2 = x * x + y * y;
    const double bump = std::exp(0.5 * (1.0 - r2));
    const double du = kStrength / (2.0 * kSmoothPi) * bump;
    const double dT = -(kSmoothGamma - 1.0) * kStrength * kStrength /
                      (8.0 * kSmoothGamma * kSmoothPi * kSmoothPi) * std::exp(1.0 - r2);
    const double T = 1.0 + dT;
    const double rho = std::pow(T, 1.0 / (kSmoothGamma - 1.0));
    return cfd::GasPrimitive{rho, 1.0 - y * du, 1.0 + x * du, rho * T};
  };
  problem.exact = problem.initial;
  return problem;
}

}  // namespace cfd_test
