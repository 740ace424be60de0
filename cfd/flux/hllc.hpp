#pragma once
// HLLC: HLL with the contact wave restored (two star states separated by the contact speed S*).
// Toro, Spruce & Speares, Shock Waves 4 (1994) 25-34; star states as in Toro, "Riemann Solvers and
// Numerical Methods for Fluid Dynamics", 3rd ed., sec. 10.4. Wave speeds: Davis (1988) estimates
// S_L = min(Vn_L - c_L, Vn_R - c_R), S_R = max(Vn_L + c_L, Vn_R + c_R); they need no Roe average
// and so no gas model (c comes with each state).

#include "cfd/flux/face_state.hpp"
#include "cfd/flux/face_state_ops.hpp"

namespace cfd {

/// HLLC flux (Toro, Spruce & Speares 1994; Davis wave speeds) of (rho, rho u, rho v, rho E)
/// through a face of unit area with unit normal (nx, ny) pointing from L to R.
inline Flux hllc_flux(const FaceState& L, const FaceState& R, double nx, double ny) {
  const double vn_L = normal_velocity(L, nx, ny);
  const double vn_R = normal_velocity(R, nx, ny);
  const double s_L = select_min(vn_L - L.c, vn_R - R.c);
  const double s_R = select_max(vn_L + L.c, vn_R + R.c);

  // Contact speed. The denominator is strictly negative (s_L < vn_L, s_R > vn_R). With the Davis
  // speeds s_L < s_star < s_R holds strictly for any gas with rho c^2 > p (every ideal gas), so
  // the star-state factor 1/(s_K - s_star) below is finite.
  const double rho_rel_L = L.rho * (s_L - vn_L);
  const double rho_rel_R = R.rho * (s_R - vn_R);
  const double s_star = (R.p - L.p + rho_rel_L * vn_L - rho_rel_R * vn_R) / (rho_rel_L - rho_rel_R);

  // Only the side K of the contact the face lies on is needed. Clamping its wave speed to the
  // face (min(s_L,0) resp. max(s_R,0)) turns F*_K = F_K + s_K (U*_K - U_K) into plain F_K when
  // that wave moves away from the face, so no further branch is needed. K is picked value by
  // value with selects, which the solver's vectorised face loop turns into blends.
  const bool left_of_contact = s_star >= 0.0;
  const auto pick = [left_of_contact](double l, double r) { return left_of_contact ? l : r; };
  const FaceState K = {pick(L.rho, R.rho), pick(L.u, R.u), pick(L.v, R.v),
                       pick(L.p, R.p),     pick(L.c, R.c), pick(L.H, R.H)};
  const double vn_K = pick(vn_L, vn_R);
  const double s_K = pick(s_L, s_R);
  const double s_K_at_face = pick(select_min(s_L, 0.0), select_max(s_R, 0.0));

  const ConservedState U = conserved_state(K);
  const Flux F = physical_flux(K, vn_K, nx, ny);

  // Star state U*_K = rho_K (s_K - vn_K)/(s_K - s*) (1, u + (s*-vn) n, E + (s*-vn)(s* + p/(rho
  // (s_K - vn)))). The ratio is formed first so that, at a stationary contact (s* = vn_K = 0), it
  // is exactly 1 and U*_K equals U_K bitwise: the flux is then exactly F_K (rest preserved).
  const double star_ratio = (s_K - vn_K) / (s_K - s_star);
  const double dvn = s_star - vn_K;
  const ConservedState U_star = {
      star_ratio * K.rho, star_ratio * (K.rho * (K.u + dvn * nx)),
      star_ratio * (K.rho * (K.v + dvn * ny)),
      star_ratio * (U.rho_E + dvn * (K.rho * s_star + K.p / (s_K - vn_K)))};

  return {F.mass + s_K_at_face * (U_star.rho - U.rho),
          F.mom_x + s_K_at_face * (U_star.mom_x - U.mom_x),
          F.mom_y + s_K_at_face * (U_star.mom_y - U.mom_y),
          F.energy + s_K_at_face * (U_star.rho_E - U.rho_E)};
}

}  // namespace cfd
