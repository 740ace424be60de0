#pragma once
// Small helpers shared by the numerical fluxes: branch-free min/max, the conserved vector of a face
// state and the exact (physical) Euler flux through a face. Header-only and inline: the flux
// kernels are templated into the solver loops.

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "cfd/flux/face_state.hpp"

namespace cfd {

/// min/max that compile to one minsd/maxsd. With std::min/std::max GCC threads jumps through the
/// clamps of the flux formulas (the clamped value is a known constant on one path) and emits
/// data-dependent branches; on random face data that made SLAU2 2.4x slower. The intrinsics are
/// opaque to that transformation. Semantics as (a < b ? a : b) and (a > b ? a : b).
inline double branchless_min(double a, double b) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_min_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
  return a < b ? a : b;
#endif
}

inline double branchless_max(double a, double b) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(a), _mm_set_sd(b)));
#else
  return a > b ? a : b;
#endif
}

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

inline Flux physical_flux(const FaceState& s, double nx, double ny) {
  return physical_flux(s, normal_velocity(s, nx, ny), nx, ny);
}

}  // namespace cfd
