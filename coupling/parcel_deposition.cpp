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

}  // namespace coupling
