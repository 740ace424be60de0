#include "coupling/parcel_deposition.hpp"

#include <algorithm>

namespace coupling {

void CellDeposits::resize(size_t cells) {
  for (auto* field : {&particle_volume, &force_x, &force_y, &power}) field->assign(cells, 0.0);
}

void CellDeposits::clear() {
  for (auto* field : {&particle_volume, &force_x, &force_y, &power})
    std::fill(field->begin(), field->end(), 0.0);
}

void CellDeposits::add(const CellStencil& stencil, double volume, double fx, double fy,
                       double energy_rate) {
  for (int k = 0; k < stencil.count; ++k) {
    const int c = stencil.cell[k];
    const double w = stencil.weight[k];
    particle_volume[c] += w * volume;
    force_x[c] += w * fx;
    force_y[c] += w * fy;
    power[c] += w * energy_rate;
  }
}

void CellDeposits::fold(const cfd::GasSolver& solver) {
  for (auto* field : {&particle_volume, &force_x, &force_y, &power})
    solver.fold_ghost_deposits(*field);
}

// The share phi grad p of the gas's alpha_g grad p term (= grad p - phi grad p), face by face as
// that term has it (phi_f = 1 - (alpha_L + alpha_R) / 2), from the state the parcels were given
// (the start of the gas step): summed over the cells it is sum_faces phi_f (p_R - p_L) A, what the
// term gives the gas on the parcels' account; with the deposited force in its place the gas loses
// exactly what the parcels gained, up to the change of p and alpha_g during the gas step.
void subtract_phi_grad_p(const cfd::GasSolver& solver, std::vector<double>& mx,
                         std::vector<double>& my) {
  const cfd::Grid& grid = solver.grid();
  const double* p = solver.p().data();
  const double* alpha = solver.alpha_g().data();
  const int row = solver.row_stride();
  const double half_inv_dx = 0.5 / grid.dx(), half_inv_dy = 0.5 / grid.dy();
  // phi_f (p_nb - p_c) over the face between c and its neighbour nb (both directions of a face).
  auto face = [&](int c, int nb) { return (1.0 - 0.5 * (alpha[c] + alpha[nb])) * (p[nb] - p[c]); };
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < solver.slab().nx_local; ++i) {
      const int c = solver.index(i, j);
      mx[c] -= (face(c, c + 1) - face(c, c - 1)) * half_inv_dx;
      if (!grid.is_1d()) my[c] -= (face(c, c + row) - face(c, c - row)) * half_inv_dy;
    }
}

}  // namespace coupling
