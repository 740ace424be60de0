#pragma once
// Small helpers shared by the numerical fluxes: min/max as selects, the conserved vector of a
// face state and the exact (physical) Euler flux through a face. Header-only and inline: the flux
// kernels are templated into the solver's face loops, which the compiler vectorises.

#include "cfd/flux/face_state.hpp"

namespace cfd {

/// min/max written as selects, (a < b ? a : b) and (a > b ? a : b), so that they vectorise to
/// vminpd/vmaxpd in the solver's `omp simd` face loops. (SSE scalar intrinsics, used before, are
/// opaque to the vectoriser; std::min/max returning references made GCC thread jumps through the
/// clamps.) Out of a vectorised loop they may compile to branches.
inline double select_min(double a, double b) { return a < b ? a : b; }
inline double select_max(double a, double b) { return a > b ? a : b; }

/// Conserved variables per unit volume of one face state: (rho, rho u, rho v, rho E).
struct ConservedState {
  double rho, mom_x, mom_y, rho_E;
};

/// Velocity component along the unit normal (nx, ny).
inline double normal_velocity(const FaceState& s, double nx, double ny) {
  return s.u * nx + s.v * ny;
}

/// (rho, rho u, rho v, rho E) of a face state. rho E = rho H - p (E = H - p/rho, times rho) needs
/// no division and no gas model.
inline ConservedState conserved_state(const FaceState& s) {
  return {s.rho, s.rho * s.u, s.rho * s.v, s.rho * s.H - s.p};
}

/// Exact Euler flux of one state through a face of unit area with unit normal (nx, ny), given its
/// normal velocity vn = u nx + v ny: (rho vn, rho u vn + p nx, rho v vn + p ny, rho H vn).
inline Flux physical_flux(const FaceState& s, double vn, double nx, double ny) {
  const double mass = s.rho * vn;
  return {mass, mass * s.u + s.p * nx, mass * s.v + s.p * ny, mass * s.H};
}

}  // namespace cfd
