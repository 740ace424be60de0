#pragma once
// The two objects every numerical flux in cfd/flux/ speaks: the gas state on one side of a face
// and the flux through it. Gas-phase quantities only: the volume fraction alpha_g multiplies the
// flux outside, in the finite-volume residual.

namespace cfd {

/// Gas state on one side of a face (SI): density, Cartesian velocity, pressure, speed of sound
/// and total specific enthalpy H = h + |V|^2/2. c and H come from the gas model, so every flux
/// works unchanged for calorically and thermally perfect gases.
struct FaceState {
  double rho, u, v, p, c, H;
};

/// Flux of (rho, rho u, rho v, rho E) through a face of unit area with unit normal (nx, ny);
/// the momentum components include the pressure part.
struct Flux {
  double mass, mom_x, mom_y, energy;
};

}  // namespace cfd
