#pragma once
// Where a point sits on the gas grid, as weights on cells: the one object both directions of the
// coupling use, so that what is interpolated to a parcel and what it deposits back share weights.
//
//   triangle (default): barycentric weights on the triangulated mesh of cell centres (each quad
//                       of four centres split along its rising diagonal); exact for linear fields.
//   cell:               the containing cell alone (the nearest-cell sums of the paper's eqs.
//   24-27).
//
// Near the domain edge the stencil uses the first ghost layer, whose values the boundary
// conditions set (a mirror image at walls); deposits there are folded back by
// GasSolver::fold_ghost_deposits.

#include <algorithm>
#include <array>
#include <cmath>

#include "cfd/gas_solver.hpp"

namespace coupling {

enum class Interpolation { triangle, cell };

/// Up to three cells with weights (summing to 1) for values, and up to four with weights for the
/// gradient of the interpolated field (d/dx, d/dy).
struct CellStencil {
  int count = 0;
  std::array<int, 3> cell{};
  std::array<double, 3> weight{};
  int gradient_count = 0;
  std::array<int, 4> gradient_cell{};
  std::array<double, 4> d_dx{}, d_dy{};

  double value(const double* field) const {
    double sum = 0.0;
    for (int k = 0; k < count; ++k) sum += weight[k] * field[cell[k]];
    return sum;
  }
  void gradient(const double* field, double& dfdx, double& dfdy) const {
    dfdx = dfdy = 0.0;
    for (int k = 0; k < gradient_count; ++k) {
      dfdx += d_dx[k] * field[gradient_cell[k]];
      dfdy += d_dy[k] * field[gradient_cell[k]];
    }
  }
};

class StencilBuilder {
 public:
  StencilBuilder(const cfd::GasSolver& solver, Interpolation method)
      : solver_(solver), method_(method) {}
  /// Stencil of point (x, y); returns false if the point is outside this rank's reach (its slab
  /// plus one ghost column) or outside the domain in y.
  bool build(double x, double y, CellStencil& stencil) const;

 private:
  const cfd::GasSolver& solver_;
  Interpolation method_;
};

// Inline: it runs per parcel in the sampling and the deposition loops.
inline bool StencilBuilder::build(double x, double y, CellStencil& s) const {
  const cfd::Grid& grid = solver_.grid();
  const cfd::Slab& slab = solver_.slab();
  const double dx = grid.dx(), dy = grid.dy();
  // Position in local cell units: cell i spans [i, i + 1), its centre at i + 0.5.
  const double gx = (x - grid.x_min) / dx - slab.i_begin;
  const double gy = (y - grid.y_min) / dy;
  if (!(gx >= -1.0 && gx <= slab.nx_local + 1.0 && gy >= 0.0 && gy <= grid.ny)) return false;

  if (method_ == Interpolation::cell) {
    const int i = static_cast<int>(std::floor(gx)), j = std::min(grid.ny - 1, static_cast<int>(gy));
    s.count = 1;
    s.cell[0] = solver_.index(i, j);
    s.weight[0] = 1.0;
    // Central differences of the cell values, through the ghosts at the sides (at a wall, whose
    // ghost mirrors the cell, (p_1 - p_0) / (2 dy)). Not the gradient of the piecewise-constant
    // field this stencil deposits into, so with alpha_g feedback -p d(alpha_g)/dt matches the
    // pressure-gradient work only to discretisation level (docs/coupling.md).
    s.gradient_count = grid.is_1d() ? 2 : 4;
    s.gradient_cell = {solver_.index(i + 1, j), solver_.index(i - 1, j), solver_.index(i, j + 1),
                       solver_.index(i, j - 1)};
    s.d_dx = {0.5 / dx, -0.5 / dx, 0.0, 0.0};
    s.d_dy = {0.0, 0.0, 0.5 / dy, -0.5 / dy};
    return true;
  }

  // Lower-left centre (i, j) of the quad of centres around the point, and local coordinates.
  const double cx = gx - 0.5, cy = gy - 0.5;
  const int i = static_cast<int>(std::floor(cx));
  const int j = grid.is_1d() ? 0 : static_cast<int>(std::floor(cy));
  const double xi = cx - i;
  if (grid.is_1d()) {  // linear along x only
    s.count = 2;
    s.cell = {solver_.index(i, 0), solver_.index(i + 1, 0), 0};
    s.weight = {1.0 - xi, xi, 0.0};
    s.gradient_count = 2;
    s.gradient_cell = {solver_.index(i, 0), solver_.index(i + 1, 0), 0, 0};
    s.d_dx = {-1.0 / dx, 1.0 / dx, 0.0, 0.0};
    s.d_dy = {0.0, 0.0, 0.0, 0.0};
    return true;
  }
  const double eta = cy - j;
  const int c00 = solver_.index(i, j), c10 = solver_.index(i + 1, j), c01 = solver_.index(i, j + 1),
            c11 = solver_.index(i + 1, j + 1);
  s.count = 3;
  s.gradient_count = 3;
  if (xi >= eta) {  // lower-right triangle (00, 10, 11)
    s.cell = {c00, c10, c11};
    s.weight = {1.0 - xi, xi - eta, eta};
    s.d_dx = {-1.0 / dx, 1.0 / dx, 0.0, 0.0};
    s.d_dy = {0.0, -1.0 / dy, 1.0 / dy, 0.0};
  } else {  // upper-left triangle (00, 01, 11)
    s.cell = {c00, c01, c11};
    s.weight = {1.0 - eta, eta - xi, xi};
    s.d_dx = {0.0, -1.0 / dx, 1.0 / dx, 0.0};
    s.d_dy = {-1.0 / dy, 1.0 / dy, 0.0, 0.0};
  }
  s.gradient_cell = {s.cell[0], s.cell[1], s.cell[2], 0};
  return true;
}

}  // namespace coupling
