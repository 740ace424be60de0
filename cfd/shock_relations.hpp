#pragma once
// Rankine-Hugoniot relations for a moving normal shock and for its reflection from a rigid wall,
// solved with the gas model's own h(T) so they hold for thermally perfect gases too (the
// closed-form ideal-gas relations are only the starting guess). Used to set shock-tube inflow
// states and as test references.

#include <cmath>
#include <stdexcept>
#include <string>

#include "cfd/format.hpp"

namespace cfd {

/// Lab-frame gas state [kg/m^3, m/s, Pa, K].
struct ShockState {
  double rho, u, p, T;
};

/// State behind a shock and the shock's lab-frame speed [m/s] (sign = direction along x).
struct NormalShock {
  ShockState post;
  double shock_speed;
};

namespace detail {

/// Ideal-gas density ratio across a normal shock of Mach number m (relative to the gas ahead).
inline double ideal_gas_density_ratio(double gamma, double m) {
  return (gamma + 1.0) * m * m / ((gamma - 1.0) * m * m + 2.0);
}

/// Newton's method on residual(r) for the density ratio r, from r_start. `residual` returns
/// {value, derivative}. Steps are limited so r never crosses to the no-shock side r <= 1.
template <class Residual>
double solve_density_ratio(Residual residual, double r_start, const char* who) {
  constexpr int kMaxIterations = 50;
  constexpr double kRelativeTolerance = 1e-13;
  double r = r_start;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const auto [value, derivative] = residual(r);
    double r_next = r - value / derivative;
    if (!(r_next > 0.5 * (1.0 + r))) r_next = 0.5 * (1.0 + r);  // also catches NaN
    const double step = r_next - r;
    r = r_next;
    if (std::abs(step) <= kRelativeTolerance * r) return r;
  }
  throw std::runtime_error(std::string(who) +
                           ": Rankine-Hugoniot iteration did not converge (last density ratio " +
                           format_number(r) + ")");
}

struct ValueAndDerivative {
  double value, derivative;
};

}  // namespace detail

/// Normal shock of Mach number `mach` (shock speed over the frozen sound speed ahead) moving in +x
/// into gas at rest at p1 [Pa], T1 [K]. Mass, momentum and energy are conserved with the gas's
/// h(T) and p = rho R T, converged to ~1e-13 in the density ratio.
template <class Gas>
NormalShock moving_normal_shock(const Gas& gas, double mach, double p1, double T1) {
  if (!(mach > 1.0))
    throw std::invalid_argument("moving_normal_shock: shock Mach number must be > 1, got " +
                                format_number(mach));
  if (!(p1 > 0.0))
    throw std::invalid_argument("moving_normal_shock: pressure ahead must be > 0 Pa, got " +
                                format_number(p1));
  if (!(T1 > 0.0))
    throw std::invalid_argument("moving_normal_shock: temperature ahead must be > 0 K, got " +
                                format_number(T1));

  const double R = gas.gas_constant();
  const double rho1 = p1 / (R * T1);
  const double W = mach * gas.sound_speed(T1);
  const double h1 = gas.enthalpy(T1);

  // In the shock frame gas enters at W and leaves at W/r, r = rho2/rho1. Mass and momentum give
  // p2(r) = p1 + rho1 W^2 (1 - 1/r); the state equation gives T2(r) = p2/(rho1 r R); energy
  // leaves E(r) = h(T2) - h1 - W^2/2 (1 - 1/r^2) = 0. E(1) = 0 for any gas (no shock), so Newton
  // works on G(r) = E(r)/(r - 1), which has only the shock root.
  auto deflated_energy_residual = [&](double r) {
    const double p2 = p1 + rho1 * W * W * (1.0 - 1.0 / r);
    const double dp2_dr = rho1 * W * W / (r * r);
    const double T2 = p2 / (rho1 * r * R);
    const double dT2_dr = (dp2_dr * r - p2) / (rho1 * R * r * r);
    const double E = gas.enthalpy(T2) - h1 - 0.5 * W * W * (1.0 - 1.0 / (r * r));
    const double dE_dr = gas.cp(T2) * dT2_dr - W * W / (r * r * r);
    const double G = E / (r - 1.0);
    return detail::ValueAndDerivative{G, (dE_dr - G) / (r - 1.0)};
  };
  const double r_start = detail::ideal_gas_density_ratio(gas.gamma_at(T1), mach);
  const double r =
      detail::solve_density_ratio(deflated_energy_residual, r_start, "moving_normal_shock");

  const double p2 = p1 + rho1 * W * W * (1.0 - 1.0 / r);
  const double rho2 = r * rho1;
  return {{rho2, W * (1.0 - 1.0 / r), p2, p2 / (rho2 * R)}, W};
}

/// Shock reflected from a rigid wall at rest, given the incident shock's post-shock state (gas
/// moving at u > 0 toward the wall, in +x). The returned state is at rest (u = 0) and the
/// shock speed is negative (the reflected shock moves in -x).
template <class Gas>
NormalShock reflected_shock(const Gas& gas, const ShockState& incident_post) {
  // Plain copies: C++17 lambdas cannot capture structured bindings.
  const double rho2 = incident_post.rho, u2 = incident_post.u;
  const double p2 = incident_post.p, T2 = incident_post.T;
  if (!(u2 > 0.0))
    throw std::invalid_argument(
        "reflected_shock: gas must move toward the wall (u > 0) for a reflected shock, got u = " +
        format_number(u2) + " m/s");
  if (!(rho2 > 0.0 && p2 > 0.0 && T2 > 0.0))
    throw std::invalid_argument("reflected_shock: incident post-shock rho, p and T must be > 0");

  const double R = gas.gas_constant();
  const double h2 = gas.enthalpy(T2);

  // In the reflected shock's frame gas 2 enters at w2 and leaves at w3 = w2/r (r = rho3/rho2);
  // the wall brings gas 3 to rest, so w2 - w3 = u2, i.e. w2 = u2 r/(r - 1). Then momentum gives
  // p3 = p2 + rho2 w2 u2, state T3 = p3/(rho3 R), and energy
  // E(r) = h(T3) - h2 - u2^2 (r + 1)/(2 (r - 1)) = 0 (no trivial root here: E -> +inf as r -> 1).
  auto energy_residual = [&](double r) {
    const double T3 = p2 / (rho2 * R * r) + u2 * u2 / (R * (r - 1.0));
    const double dT3_dr = -p2 / (rho2 * R * r * r) - u2 * u2 / (R * (r - 1.0) * (r - 1.0));
    const double E = gas.enthalpy(T3) - h2 - 0.5 * u2 * u2 * (r + 1.0) / (r - 1.0);
    const double dE_dr = gas.cp(T3) * dT3_dr + u2 * u2 / ((r - 1.0) * (r - 1.0));
    return detail::ValueAndDerivative{E, dE_dr};
  };
  // Ideal-gas start: the velocity jump across a shock of Mach m is 2a/(gamma + 1) (m - 1/m),
  // which for a jump u2 is a quadratic in the reflected Mach number m.
  const double gamma2 = gas.gamma_at(T2);
  const double k = 0.5 * u2 * (gamma2 + 1.0) / gas.sound_speed(T2);
  const double reflected_mach = 0.5 * k + std::sqrt(0.25 * k * k + 1.0);
  const double r_start = detail::ideal_gas_density_ratio(gamma2, reflected_mach);
  const double r = detail::solve_density_ratio(energy_residual, r_start, "reflected_shock");

  const double w3 = u2 / (r - 1.0);
  const double p3 = p2 + rho2 * u2 * u2 * r / (r - 1.0);
  const double rho3 = r * rho2;
  return {{rho3, 0.0, p3, p3 / (rho3 * R)}, -w3};
}

}  // namespace cfd
