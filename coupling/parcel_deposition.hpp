#pragma once
// Parcels -> gas (eqs. 24-27): parcel volume, momentum and energy spread onto cells with the
// same stencil weights the interpolation uses, so the gas receives exactly what the parcels
// lost. Fields are per cell (with ghosts, indexed like the solver's) and in SI totals (m^3,
// N, W per unit depth); divide by the cell volume for per-volume sources.

#include <vector>

#include "cfd/gas_solver.hpp"
#include "coupling/cell_stencil.hpp"

namespace coupling {

struct CellDeposits {
  std::vector<double> particle_volume, force_x, force_y, power;

  explicit CellDeposits(size_t cells = 0) { resize(cells); }
  void resize(size_t cells);
  void clear();
  /// Adds one parcel's contribution with the stencil's value weights.
  void add(const CellStencil& stencil, double volume, double fx, double fy, double energy_rate);
  /// Completes the deposit: ghost-cell shares go to their owners (GasSolver::fold_ghost_deposits).
  void fold(const cfd::GasSolver& solver);
};

/// With dem.pressure_gradient_reaction = deposited: subtracts from the per-volume momentum
/// sources mx, my (owned cells) the share phi grad p of the gas's alpha_g grad p term, face by
/// face as that term has it, phi_f = 1 - (alpha_L + alpha_R) / 2, from the solver's p and alpha_g
/// (ghosts filled).
void subtract_phi_grad_p(const cfd::GasSolver& solver, std::vector<double>& mx,
                         std::vector<double>& my);

}  // namespace coupling
