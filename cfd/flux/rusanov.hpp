#pragma once
// Rusanov (local Lax-Friedrichs): central flux plus scalar dissipation at the largest local wave
// speed, F = (F_L + F_R)/2 - s_max (U_R - U_L)/2, s_max = max(|Vn_L| + c_L, |Vn_R| + c_R).
// Rusanov, USSR Comput. Math. Math. Phys. 1 (1962) 304-320. Robust and cheap, but it smears
// contacts (it does not preserve a stationary density jump).

#include <cmath>

#include "cfd/flux/face_state.hpp"
#include "cfd/flux/face_state_ops.hpp"

namespace cfd {

/// Rusanov / local Lax-Friedrichs flux of (rho, rho u, rho v, rho E) through a face of unit area
/// with unit normal (nx, ny) pointing from L to R.
inline Flux rusanov_flux(const FaceState& L, const FaceState& R, double nx, double ny) {
  const double vn_L = normal_velocity(L, nx, ny);
  const double vn_R = normal_velocity(R, nx, ny);
  const double s_max = select_max(std::fabs(vn_L) + L.c, std::fabs(vn_R) + R.c);

  const Flux F_L = physical_flux(L, vn_L, nx, ny);
  const Flux F_R = physical_flux(R, vn_R, nx, ny);
  const ConservedState U_L = conserved_state(L);
  const ConservedState U_R = conserved_state(R);

  const double half_s = 0.5 * s_max;
  return {0.5 * (F_L.mass + F_R.mass) - half_s * (U_R.rho - U_L.rho),
          0.5 * (F_L.mom_x + F_R.mom_x) - half_s * (U_R.mom_x - U_L.mom_x),
          0.5 * (F_L.mom_y + F_R.mom_y) - half_s * (U_R.mom_y - U_L.mom_y),
          0.5 * (F_L.energy + F_R.energy) - half_s * (U_R.rho_E - U_L.rho_E)};
}

}  // namespace cfd
