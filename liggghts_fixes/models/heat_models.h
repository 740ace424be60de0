// Convective heat transfer between gas and one sphere (DESIGN.md §3, eqs. 18–21).
//
// Plain C++: no LIGGGHTS types.
#pragma once

#include <cmath>

#include "liggghts_fixes/models/sphere.h"

namespace cfddem::models {

// Nu = (7 - 10α + 5α²)(1 + 0.7 Re^0.2 Pr^(1/3)) + (1.33 - 2.4α + 1.2α²) Re^0.7 Pr^(1/3):
// Gunn, Int. J. Heat Mass Transfer 21 (1978) 467, α = gas volume fraction.
double gunn_nusselt(double alpha_g, double Re, double Pr);
// The same with Pr^(1/3) precomputed (the heat fix's constant-Pr case).
double gunn_nusselt_cbrt_pr(double alpha_g, double Re, double cbrt_Pr);
// The same from Re^0.2 and Re^0.7 (given exactly, or from the table of tabulated_models.h).
inline double gunn_nusselt_from_powers(double alpha_g, double re02, double re07, double cbrt_Pr) {
  const double a = alpha_g;
  return (7.0 - 10.0 * a + 5.0 * a * a) * (1.0 + 0.7 * re02 * cbrt_Pr) +
         (1.33 - 2.4 * a + 1.2 * a * a) * re07 * cbrt_Pr;
}

// π d² h with h = Nu κ/d: the conductance between gas and sphere [W/K]. Inline: the heat fix
// evaluates it per parcel.
inline double heat_conductance(double Nu, double kappa_g, double diameter) {
  return kPi * diameter * kappa_g * Nu;
}

// h = Nu κ/d and Q = π d² h (T_g - T_p): heat rate into the sphere [W].
double convective_heat_rate(double Nu, double kappa_g, double diameter, double T_g, double T_p);

// Exact solution over dt of m c dT/dt = π d² h (T_g - T) for h and T_g held constant:
// T(dt) = T_g + (T - T_g) exp(-dt/τ) = T + (T - T_g) decay, τ = m c / (π d² h), with
// decay = exp(x) - 1 and x = -dt/τ. Stable for any dt/τ. Inline: the heat fix evaluates them per
// parcel.
inline double relaxation_exponent(double conductance /* π d² h [W/K] */,
                                  double heat_capacity /* m c [J/K] */, double dt) {
  return -dt * conductance / heat_capacity;
}
// |x| is tiny in DEM (~1e-6 to 1e-5): below kRelaxationSeriesLimit the Taylor series of exp(x) - 1
// to x^5 is exact to round-off (relative remainder x^5/720 < 2e-18) and much cheaper than expm1.
constexpr double kRelaxationSeriesLimit = 1e-3;
inline double relaxation_decay_series(double x) {
  return x * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0)))));
}
inline double relaxation_decay(double conductance, double heat_capacity, double dt) {
  const double x = relaxation_exponent(conductance, heat_capacity, dt);
  return std::fabs(x) < kRelaxationSeriesLimit ? relaxation_decay_series(x) : std::expm1(x);
}
// The same from x = relaxation_exponent(...) for n parcels: the series in a loop that vectorises,
// then expm1 one parcel at a time where |x| is too large for the series.
inline void relaxation_decays(int n, const double* x, double* decay) {
  for (int j = 0; j < n; ++j) decay[j] = relaxation_decay_series(x[j]);
  for (int j = 0; j < n; ++j) {
    if (!(std::fabs(x[j]) < kRelaxationSeriesLimit)) decay[j] = std::expm1(x[j]);
  }
}

inline double relax_temperature(double T_p, double T_g, double decay) {
  return T_p + (T_p - T_g) * decay;
}

}  // namespace cfddem::models
