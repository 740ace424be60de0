#pragma once
// SLAU2: AUSM-family flux with the SLAU mass flux and a pressure flux whose dissipation scales with
// the local speed instead of the Mach number, for shock stability at high speed and low dissipation
// at low speed. Kitamura & Shima, J. Comput. Phys. 245 (2013) 62-83 (mass flux from Shima &
// Kitamura, AIAA J. 49 (2011) 1693-1709). Formula as in DESIGN.md section 3 "Numerics".

#include <cmath>

#include "cfd/flux/face_state.hpp"
#include "cfd/flux/face_state_ops.hpp"

namespace cfd {

namespace slau2_detail {

// The cubic pressure-splitting polynomials of AUSM. Evaluated at the Mach number clamped to
// [-1, 1] they give the supersonic limits (1 or 0) exactly for |m| >= 1, so one formula covers
// both regimes without a branch.
inline double beta_plus(double m) {
  const double mc = select_min(select_max(m, -1.0), 1.0);
  return 0.25 * (2.0 - mc) * (mc + 1.0) * (mc + 1.0);
}

inline double beta_minus(double m) {
  const double mc = select_min(select_max(m, -1.0), 1.0);
  return 0.25 * (2.0 + mc) * (mc - 1.0) * (mc - 1.0);
}

}  // namespace slau2_detail

/// SLAU2 flux (Kitamura & Shima, JCP 245 (2013)) of (rho, rho u, rho v, rho E) through a face of
/// unit area with unit normal (nx, ny) pointing from L to R.
inline Flux slau2_flux(const FaceState& L, const FaceState& R, double nx, double ny) {
  const double vn_L = normal_velocity(L, nx, ny);
  const double vn_R = normal_velocity(R, nx, ny);
  const double c_bar = 0.5 * (L.c + R.c);
  const double inv_c_bar = 1.0 / c_bar;
  const double m_L = vn_L * inv_c_bar;
  const double m_R = vn_R * inv_c_bar;

  // Speed scale sqrt(|V|^2 averaged): sets the low-Mach pressure-diffusion switch chi and the
  // SLAU2 pressure dissipation.
  const double speed = std::sqrt(0.5 * (L.u * L.u + L.v * L.v + R.u * R.u + R.v * R.v));
  const double mach_hat = select_min(1.0, speed * inv_c_bar);
  const double chi = (1.0 - mach_hat) * (1.0 - mach_hat);

  // g > 0 only in expansions (m_L < 0 < m_R); it shifts the mass-flux dissipation to each side's
  // own normal speed there.
  const double g = -select_max(select_min(m_L, 0.0), -1.0) * select_min(select_max(m_R, 0.0), 1.0);
  const double abs_vn_L = std::fabs(vn_L);
  const double abs_vn_R = std::fabs(vn_R);
  const double abs_vn_bar = (L.rho * abs_vn_L + R.rho * abs_vn_R) / (L.rho + R.rho);
  const double abs_vn_plus = (1.0 - g) * abs_vn_bar + g * abs_vn_L;
  const double abs_vn_minus = (1.0 - g) * abs_vn_bar + g * abs_vn_R;

  const double mass_flux = 0.5 * (L.rho * (vn_L + abs_vn_plus) + R.rho * (vn_R - abs_vn_minus) -
                                  chi * inv_c_bar * (R.p - L.p));

  const double b_plus = slau2_detail::beta_plus(m_L);
  const double b_minus = slau2_detail::beta_minus(m_R);
  const double p_face = 0.5 * (L.p + R.p) + 0.5 * (b_plus - b_minus) * (L.p - R.p) +
                        speed * (b_plus + b_minus - 1.0) * 0.5 * (L.rho + R.rho) * c_bar;

  // m*(psi_L + psi_R)/2 + |m|*(psi_L - psi_R)/2 written as the exact upwind split: for m > 0 the
  // right weight is exactly 0 and the left weight exactly m.
  const double mass_L = 0.5 * (mass_flux + std::fabs(mass_flux));
  const double mass_R = 0.5 * (mass_flux - std::fabs(mass_flux));
  return {mass_flux, mass_L * L.u + mass_R * R.u + p_face * nx,
          mass_L * L.v + mass_R * R.v + p_face * ny, mass_L * L.H + mass_R * R.H};
}

}  // namespace cfd
