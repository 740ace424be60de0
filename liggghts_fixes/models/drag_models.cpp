#include "liggghts_fixes/models/drag_models.h"

#include <cmath>

namespace cfddem::models {
namespace {

// The four fitted curves of Parmar et al. (2010) share one shape:
// (1 + a Re^b) + (Re/24) c / (1 + e / Re^g).
// Powers are taken as exp(b ln Re) from one shared ln Re (exp is several times cheaper than pow):
// this is the reference the fixes' tables are built from, and their fall-back outside them.
double fitted_curve(double Re, double lnRe, double a, double b, double c, double e, double g) {
  return (1.0 + a * std::exp(b * lnRe)) + (Re * (c / 24.0)) / (1.0 + e * std::exp(-g * lnRe));
}

}  // namespace

LingCurves ling_curves(double Re, double lnRe) {
  return {fitted_curve(Re, lnRe, 0.15, 0.687, 0.42, 42500.0, 1.16),
          fitted_curve(Re, lnRe, 0.15, 0.684, 0.513, 483.0, 0.669),
          fitted_curve(Re, lnRe, 0.118, 0.813, 0.69, 3550.0, 0.793),
          fitted_curve(Re, lnRe, 0.107, 0.867, 0.646, 861.0, 0.634)};
}

double clift_gauvin_factor(double Re) {
  if (Re < kReStokes) return 1.0;
  return ling_curves(Re, std::log(Re)).standard;
}

double schiller_naumann_factor(double Re) {
  if (Re < kReStokes) return 1.0;
  return 1.0 + 0.15 * std::pow(Re, 0.687);
}

double ling_drag_factor(double Re, double M) {
  if (Re < kReStokes) return 1.0;
  const double lnRe = std::log(Re);
  return ling_blend(M, lnRe, ling_curves(Re, lnRe));
}

double drag_factor(DragLaw law, double Re, double M) {
  switch (law) {
    case DragLaw::ling:
      return ling_drag_factor(Re, M);
    case DragLaw::clift_gauvin:
      return clift_gauvin_factor(Re);
    case DragLaw::schiller_naumann:
      return schiller_naumann_factor(Re);
    case DragLaw::stokes:
      break;
  }
  return 1.0;
}

DragResult drag_force(DragLaw law, const DragInput& in, double phi_cap) {
  DragResult out;
  const double slip =
      std::sqrt(in.u_rel[0] * in.u_rel[0] + in.u_rel[1] * in.u_rel[1] + in.u_rel[2] * in.u_rel[2]);
  out.Re = reynolds_number(in.rho_g, slip, in.diameter, in.mu_g);
  out.M = mach_number(slip, in.sound_speed);
  out.Phi = drag_factor(law, out.Re, out.M);
  out.Psi = volume_fraction_correction(in.alpha_g, phi_cap);
  out.coefficient = drag_coefficient(in.mu_g, in.diameter, out.Phi, out.Psi);
  for (int k = 0; k < 3; ++k) out.force[k] = out.coefficient * in.u_rel[k];
  return out;
}

}  // namespace cfddem::models
