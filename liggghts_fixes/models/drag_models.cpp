#include "liggghts_fixes/models/drag_models.h"

#include <algorithm>
#include <cmath>

namespace cfddem::models {
namespace {

// The four fitted curves of Parmar et al. (2010) share one shape:
// (1 + a Re^b) + (Re/24) c / (1 + e / Re^g).
// Powers are taken as exp(b ln Re) from one shared ln Re: the drag fix evaluates this for every
// parcel every DEM step, and exp is several times cheaper than pow.
double fitted_curve(double Re, double lnRe, double a, double b, double c, double e, double g) {
  return (1.0 + a * std::exp(b * lnRe)) + (Re * (c / 24.0)) / (1.0 + e * std::exp(-g * lnRe));
}

// Quadratic Lagrange interpolation in ln Re through the nodes C1, C2, C3 with values f1, f2, f3:
// the blending weight ξ (subcritical side) or η (supersonic side) of Parmar et al.
// The node denominators 1/∏(C_i - C_j) are compile-time constants: this runs per parcel and step.
struct LagrangeNodes {
  double C[3];
  double inv_denominator[3];
};

constexpr LagrangeNodes make_nodes(double c1, double c2, double c3) {
  return {{c1, c2, c3},
          {1.0 / ((c1 - c2) * (c1 - c3)), 1.0 / ((c2 - c1) * (c2 - c3)),
           1.0 / ((c3 - c1) * (c3 - c2))}};
}

constexpr LagrangeNodes kSubsonicNodes = make_nodes(6.48, 9.28, 12.21);    // 0.6 < M <= 1
constexpr LagrangeNodes kSupersonicNodes = make_nodes(6.48, 8.93, 12.21);  // 1 < M < 1.75

double lagrange_in_log_re(double lnRe, const LagrangeNodes& n, const double f[3]) {
  const double d0 = lnRe - n.C[0], d1 = lnRe - n.C[1], d2 = lnRe - n.C[2];
  return f[0] * d1 * d2 * n.inv_denominator[0] + f[1] * d0 * d2 * n.inv_denominator[1] +
         f[2] * d0 * d1 * n.inv_denominator[2];
}

}  // namespace

LingCurves ling_curves(double Re, double lnRe) {
  return {fitted_curve(Re, lnRe, 0.15, 0.687, 0.42, 42500.0, 1.16),
          fitted_curve(Re, lnRe, 0.15, 0.684, 0.513, 483.0, 0.669),
          fitted_curve(Re, lnRe, 0.118, 0.813, 0.69, 3550.0, 0.793),
          fitted_curve(Re, lnRe, 0.107, 0.867, 0.646, 861.0, 0.634)};
}

double ling_blend(double M, double lnRe, const LingCurves& c) {
  M = std::max(M, 0.0);
  if (M <= 0.6) return c.standard + (c.critical - c.standard) * (M / 0.6);
  if (M <= 1.0) {
    const double M2 = M * M, M3 = M2 * M;
    const double f[3] = {-1.884 + 8.422 * M - 13.70 * M2 + 8.162 * M3,
                         -2.228 + 10.35 * M - 16.96 * M2 + 9.840 * M3,
                         4.362 - 16.91 * M + 19.84 * M2 - 6.296 * M3};
    const double xi = lagrange_in_log_re(lnRe, kSubsonicNodes, f);
    return c.critical + (c.mach1 - c.critical) * xi;
  }
  if (M < 1.75) {
    const double M2 = M * M, M3 = M2 * M;
    const double f[3] = {
        -2.963 + 4.392 * M - 1.169 * M2 - 0.027 * M3 - 0.233 * std::exp((1.0 - M) / 0.011),
        -6.617 + 12.11 * M - 6.501 * M2 + 1.182 * M3 - 0.174 * std::exp((1.0 - M) / 0.010),
        -5.866 + 11.57 * M - 6.665 * M2 + 1.312 * M3 - 0.350 * std::exp((1.0 - M) / 0.012)};
    const double eta = lagrange_in_log_re(lnRe, kSupersonicNodes, f);
    return c.mach1 + (c.mach175 - c.mach1) * eta;
  }
  return c.mach175;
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

double volume_fraction_factor(double phi, double phi_cap) {
  const double p = std::clamp(phi, 0.0, std::max(phi_cap, 0.0));
  const double q = 1.0 - p;
  return (1.0 + 2.0 * p) / (q * q * q);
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
  return drag_force_with(in, phi_cap, [law](double Re, double M) { return drag_factor(law, Re, M); });
}

}  // namespace cfddem::models
