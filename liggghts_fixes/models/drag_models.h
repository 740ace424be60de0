// Quasi-steady drag correlations for a single sphere in a compressible gas (DESIGN.md §3).
//
// Plain C++: no LIGGGHTS types, so the correlations are unit-tested on their own. Every factor is
// a dimensionless multiplier of Stokes drag 3 pi mu d (u_g - u_p).
#pragma once

#include <algorithm>
#include <cmath>

#include "liggghts_fixes/models/sphere.h"

namespace cfddem::models {

// Below this Re every law is Stokes drag to within round-off; it also keeps ln Re finite.
inline constexpr double kReStokes = 1e-12;

// Which Φ(Re, M) a drag fix uses, so a user can switch the corrections off one at a time.
enum class DragLaw {
  ling,              // Parmar et al. (2010) Φ(Re, M) as used by Ling et al. (compressible)
  clift_gauvin,      // Φ_std: incompressible standard drag curve incl. the drag crisis term
  schiller_naumann,  // 1 + 0.15 Re^0.687 (incompressible, Re < ~800)
  stokes             // Φ = 1 (creeping flow)
};

// Φ_std = (1 + 0.15 Re^0.687) + (Re/24)·0.42/(1 + 42500/Re^1.16): Clift & Gauvin standard curve,
// the M -> 0 limit of Parmar et al. (2010).
double clift_gauvin_factor(double Re);

// Φ = 1 + 0.15 Re^0.687: Schiller & Naumann (1933).
double schiller_naumann_factor(double Re);

// Φ(Re, M) = C_D Re / 24 of Parmar, Haselbacher & Balachandar, AIAA J. 48 (2010) 1273, as used by
// Ling et al.: interpolation in M between fitted curves at M = 0, 0.6 (critical), 1 and 1.75,
// piecewise linear below M = 0.6 and through a quadratic Lagrange blend in ln Re above it.
double ling_drag_factor(double Re, double M);

// The pieces of ling_drag_factor, shared with its tabulated form (tabulated_models.h):
// the four fitted curves of Parmar et al. (2010), functions of Re alone, at M = 0 (the standard
// curve), 0.6 (critical), 1 and 1.75 ...
struct LingCurves {
  double standard, critical, mach1, mach175;
};
LingCurves ling_curves(double Re, double lnRe);
// ... and their interpolation in M (for Re >= kReStokes): ling_drag_factor(Re, M) =
// ling_blend(M, ln Re, ling_curves(Re, ln Re)). Defined below, inline, because the drag fix
// evaluates it per parcel on every refresh (with the tabulated curves): as an out-of-line call
// it cost a quarter of the refresh.
namespace detail {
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

inline constexpr LagrangeNodes kSubsonicNodes = make_nodes(6.48, 9.28, 12.21);    // 0.6 < M <= 1
inline constexpr LagrangeNodes kSupersonicNodes = make_nodes(6.48, 8.93, 12.21);  // 1 < M < 1.75

inline double lagrange_in_log_re(double lnRe, const LagrangeNodes& n, const double f[3]) {
  const double d0 = lnRe - n.C[0], d1 = lnRe - n.C[1], d2 = lnRe - n.C[2];
  return f[0] * d1 * d2 * n.inv_denominator[0] + f[1] * d0 * d2 * n.inv_denominator[1] +
         f[2] * d0 * d1 * n.inv_denominator[2];
}
}  // namespace detail

// The critical Mach number of Parmar et al. (2010): Φ is linear in M below it.
inline constexpr double kCriticalMach = 0.6;

// ling_blend by Mach range: below the critical M (linear in M), ...
inline double ling_blend_subcritical(double M, const LingCurves& c) {
  return c.standard + (c.critical - c.standard) * (M / kCriticalMach);
}

// ... for 0.6 < M <= 1 (ξ) ...
inline double ling_blend_subsonic(double M, double lnRe, const LingCurves& c) {
  const double M2 = M * M, M3 = M2 * M;
  const double f[3] = {-1.884 + 8.422 * M - 13.70 * M2 + 8.162 * M3,
                       -2.228 + 10.35 * M - 16.96 * M2 + 9.840 * M3,
                       4.362 - 16.91 * M + 19.84 * M2 - 6.296 * M3};
  const double xi = detail::lagrange_in_log_re(lnRe, detail::kSubsonicNodes, f);
  return c.critical + (c.mach1 - c.critical) * xi;
}

// ... and for 1 < M < 1.75 (η).
inline double ling_blend_supersonic(double M, double lnRe, const LingCurves& c) {
  const double M2 = M * M, M3 = M2 * M;
  const double f[3] = {
      -2.963 + 4.392 * M - 1.169 * M2 - 0.027 * M3 - 0.233 * std::exp((1.0 - M) / 0.011),
      -6.617 + 12.11 * M - 6.501 * M2 + 1.182 * M3 - 0.174 * std::exp((1.0 - M) / 0.010),
      -5.866 + 11.57 * M - 6.665 * M2 + 1.312 * M3 - 0.350 * std::exp((1.0 - M) / 0.012)};
  const double eta = detail::lagrange_in_log_re(lnRe, detail::kSupersonicNodes, f);
  return c.mach1 + (c.mach175 - c.mach1) * eta;
}

inline double ling_blend(double M, double lnRe, const LingCurves& c) {
  M = std::max(M, 0.0);
  if (M <= kCriticalMach) return ling_blend_subcritical(M, c);
  if (M <= 1.0) return ling_blend_subsonic(M, lnRe, c);
  if (M < 1.75) return ling_blend_supersonic(M, lnRe, c);
  return c.mach175;
}

// Ψ(φ) = (1 + 2φ)/(1 - φ)^3 with φ = min(φ, φ_cap): volume-fraction correction of the Sangani et
// al. (1991) form used in reproductions of the Ling curtain case (φ = particle volume fraction).
// This and the functions below are inline and branch-free: the drag fix evaluates them for blocks
// of parcels in loops the compiler vectorises.
inline double volume_fraction_factor(double phi, double phi_cap) {
  const double p = std::clamp(phi, 0.0, std::max(phi_cap, 0.0));
  const double q = 1.0 - p;
  return (1.0 + 2.0 * p) / (q * q * q);
}

// Re = rho_g |u_g - u_p| d / mu_g.
inline double reynolds_number(double rho_g, double slip_speed, double diameter, double mu_g) {
  return rho_g * slip_speed * diameter / mu_g;
}

// M = |u_g - u_p| / a_g; 0 without a speed of sound (incompressible gas).
inline double mach_number(double slip_speed, double sound_speed) {
  return sound_speed > 0.0 ? slip_speed / sound_speed : 0.0;
}

// 3 pi mu_g d: the Stokes drag coefficient, K = 3 pi mu_g d Φ Ψ.
inline double stokes_coefficient(double mu_g, double diameter) {
  return 3.0 * kPi * mu_g * diameter;
}

// Ψ at the particle volume fraction 1 - alpha_g; 1 with phi_cap < 0 (the correction off).
inline double volume_fraction_correction(double alpha_g, double phi_cap) {
  return phi_cap < 0.0 ? 1.0 : volume_fraction_factor(1.0 - alpha_g, phi_cap);
}

// K = 3 pi mu_g d Φ Ψ, so that F = K (u_g - u_p) [kg/s].
inline double drag_coefficient(double mu_g, double diameter, double Phi, double Psi) {
  return stokes_coefficient(mu_g, diameter) * Phi * Psi;
}

// Φ of the chosen law at (Re, M).
double drag_factor(DragLaw law, double Re, double M);

// Inputs of the drag on one real sphere.
struct DragInput {
  double rho_g = 0.0;           // gas density [kg/m^3]
  double mu_g = 0.0;            // gas dynamic viscosity [Pa s]
  double sound_speed = 0.0;     // gas speed of sound [m/s]
  double alpha_g = 1.0;         // gas volume fraction [-]
  double diameter = 0.0;        // sphere diameter [m]
  double u_rel[3] = {0, 0, 0};  // slip velocity u_g - u_p [m/s]
};

// Result: the force on the sphere and the dimensionless groups that produced it.
struct DragResult {
  double force[3] = {0, 0, 0};  // [N]
  double Re = 0.0;              // rho_g |u_g - u_p| d / mu_g
  double M = 0.0;               // |u_g - u_p| / a_g
  double Phi = 1.0;             // Φ(Re, M) of the chosen law
  double Psi = 1.0;             // Ψ(φ), 1 when the volume-fraction factor is off
  double coefficient = 0.0;     // K = 3 pi mu d Φ Ψ, so that force = K (u_g - u_p) [kg/s]
};

// F = 3 pi mu d (u_g - u_p) Φ(Re, M) Ψ(φ) (DESIGN.md eq. 23), φ = 1 - alpha_g.
// phi_cap < 0 switches Ψ off (Ψ = 1).
DragResult drag_force(DragLaw law, const DragInput& in, double phi_cap);

}  // namespace cfddem::models
