// Quasi-steady drag correlations for a single sphere in a compressible gas (DESIGN.md §3).
//
// Plain C++: no LIGGGHTS types, so the correlations are unit-tested on their own. Every factor is
// a dimensionless multiplier of Stokes drag 3 pi mu d (u_g - u_p).
#pragma once

#include <cmath>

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
// ling_blend(M, ln Re, ling_curves(Re, ln Re)).
double ling_blend(double M, double lnRe, const LingCurves& curves);

// Ψ(φ) = (1 + 2φ)/(1 - φ)^3 with φ = min(φ, φ_cap): volume-fraction correction of the Sangani et
// al. (1991) form used in reproductions of the Ling curtain case (φ = particle volume fraction).
double volume_fraction_factor(double phi, double phi_cap);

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

// The same with Φ(Re, M) given by `phi` (the drag fix passes its tabulated Φ).
template <class PhiOfReM>
DragResult drag_force_with(const DragInput& in, double phi_cap, PhiOfReM&& phi) {
  DragResult out;
  const double slip =
      std::sqrt(in.u_rel[0] * in.u_rel[0] + in.u_rel[1] * in.u_rel[1] + in.u_rel[2] * in.u_rel[2]);
  out.Re = in.rho_g * slip * in.diameter / in.mu_g;
  out.M = in.sound_speed > 0.0 ? slip / in.sound_speed : 0.0;
  out.Phi = phi(out.Re, out.M);
  out.Psi = phi_cap < 0.0 ? 1.0 : volume_fraction_factor(1.0 - in.alpha_g, phi_cap);
  constexpr double kPi = 3.14159265358979323846;
  out.coefficient = 3.0 * kPi * in.mu_g * in.diameter * out.Phi * out.Psi;
  for (int k = 0; k < 3; ++k) out.force[k] = out.coefficient * in.u_rel[k];
  return out;
}

}  // namespace cfddem::models
