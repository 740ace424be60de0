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
  return heat_conductance(Nu, kappa_g, diameter) * (T_g - T_p);
}

}  // namespace cfddem::models
