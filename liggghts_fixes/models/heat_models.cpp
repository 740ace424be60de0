#include "liggghts_fixes/models/heat_models.h"

#include <cmath>

namespace cfddem::models {

double gunn_nusselt(double alpha_g, double Re, double Pr) {
  return gunn_nusselt_cbrt_pr(alpha_g, Re, std::cbrt(Pr));
}

double gunn_nusselt_cbrt_pr(double alpha_g, double Re, double cbrt_Pr) {
  // Re^0.2 and Re^0.7 from one log (cheaper than two pow calls per parcel and step).
  double re02 = 0.0, re07 = 0.0;
  if (Re > 0.0) {
    const double lnRe = std::log(Re);
    re02 = std::exp(0.2 * lnRe);
    re07 = std::exp(0.7 * lnRe);
  }
  return gunn_nusselt_from_powers(alpha_g, re02, re07, cbrt_Pr);
}

double convective_heat_rate(double Nu, double kappa_g, double diameter, double T_g, double T_p) {
  constexpr double kPi = 3.14159265358979323846;
  const double h = Nu * kappa_g / diameter;
  return kPi * diameter * diameter * h * (T_g - T_p);
}

double relax_temperature(double T_p, double T_g, double conductance, double heat_capacity,
                         double dt) {
  // exp(-dt/τ) - 1, accurate when dt/τ is tiny (the usual DEM case, ~1e-5). Below 1e-3 the
  // Taylor series to x^4 is exact to round-off (remainder x^5/120 < 1e-17) and much cheaper
  // than expm1.
  const double x = -dt * conductance / heat_capacity;
  const double decay = std::fabs(x) < 1e-3
                           ? x * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0))))
                           : std::expm1(x);
  return T_p + (T_p - T_g) * decay;
}

}  // namespace cfddem::models
