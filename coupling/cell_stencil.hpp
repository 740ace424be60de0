#pragma once
// Where a point sits on the gas grid, as weights on cells: the one object both directions of the
// coupling use, so that what is interpolated to a parcel and what it deposits back share weights.
//
//   triangle (default): barycentric weights on the triangulated mesh of cell centres (each quad
//                       of four centres split along its rising diagonal); exact for linear fields.
//   cell:               the containing cell alone (the nearest-cell sums of the paper's
//                       eqs. 24-27).
//
// The pressure gradient at a point (`dem.grad_p`), with alpha_g feedback the reaction of the
// gas's alpha_g grad p and -p d(alpha_g)/dt terms, can be exact for one of the two
// (docs/coupling.md):
//   interpolant (default, triangle only): the gradient of the triangle's linear interpolant. The
//       gas's -p_c d(alpha_c)/dt, with alpha_c from these weights, is then the work sum n_z F.u_p
//       (up to the time stepping and the alpha_g floor); the momentum only to discretisation
//       level (8 % of the exchanged momentum with 2 mm cells, docs/validation/shock_curtain.md).
//   central: the weighted sum of the stencil cells' central differences (p_{i+1} - p_{i-1}) / 2h.
//       The gas's alpha_g grad p term takes face values alpha_f = (alpha_L + alpha_R) / 2, so the
//       momentum it removes is sum_faces phi_f (p_R - p_L) A, which is what the parcels receive
//       (up to the boundary faces and the time stepping); the work then only to discretisation
//       level. `cell` always takes these (its interpolant is piecewise constant).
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
enum class PressureGradient { interpolant, central };

/// Up to three cells with weights (summing to 1) for values, and up to twelve with weights for the
/// gradient (d/dx, d/dy): the interpolant's, or the weighted central differences of those cells.
struct CellStencil {
  int count = 0;
  std::array<int, 3> cell{};
  std::array<double, 3> weight{};
  int gradient_count = 0;
  std::array<int, 12> gradient_cell{};
  std::array<double, 12> d_dx{}, d_dy{};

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
  StencilBuilder(const cfd::GasSolver& solver, Interpolation method,
                 PressureGradient grad_p = PressureGradient::interpolant)
      : solver_(solver), method_(method), grad_p_(grad_p) {}
  /// Stencil of point (x, y); returns false if the point is outside this rank's reach: its slab
  /// plus one ghost column in x, the domain in y, plus a ghost row beyond a periodic y side.
  bool build(double x, double y, CellStencil& stencil) const;
  /// Whether (x, y) lies outside the gas domain across a side that is not periodic. Across a
  /// periodic side a parcel is still in the gas: LIGGGHTS wraps it back only at its next
  /// re-neighbouring, and until then the ghosts there hold the wrapped cells and deposits into
  /// them are folded across the side (GasSolver::fold_ghost_deposits). A one-row gas has no
  /// y extent: y never puts a point outside it.
  bool beyond_a_non_periodic_side(double x, double y) const;
  /// (x, y) moved onto the gas domain across its non-periodic sides (a parcel that has just left
  /// sees the gas at the side), and in y onto the row of a one-row gas; unchanged across periodic
  /// sides.
  std::array<double, 2> onto_the_domain(double x, double y) const;

 private:
  bool periodic_x() const {
    return solver_.config().boundary[cfd::kXMin].type == cfd::BoundaryType::periodic;
  }
  bool periodic_y() const {
    return !solver_.grid().is_1d() &&
           solver_.config().boundary[cfd::kYMin].type == cfd::BoundaryType::periodic;
  }
  void set_central_gradient(CellStencil& s) const;

  const cfd::GasSolver& solver_;
  Interpolation method_;
  PressureGradient grad_p_;
};

// Inline: it runs per parcel in the sampling and the deposition loops.
inline bool StencilBuilder::build(double x, double y, CellStencil& s) const {
  const cfd::Grid& grid = solver_.grid();
  const cfd::Slab& slab = solver_.slab();
  const double dx = grid.dx(), dy = grid.dy();
  // Position in local cell units: cell i spans [i, i + 1), its centre at i + 0.5.
  const double gx = (x - grid.x_min) / dx - slab.i_begin;
  const double gy = (y - grid.y_min) / dy;
  const double y_reach = periodic_y() ? 1.0 : 0.0;
  if (!(gx >= -1.0 && gx <= slab.nx_local + 1.0 && gy >= -y_reach && gy <= grid.ny + y_reach))
    return false;

  if (method_ == Interpolation::cell) {
    // Cell i spans [i, i + 1); a point on a non-periodic edge of the domain belongs to the edge
    // cell, not to the ghost beyond (a mirror image at a wall, the imposed state at an inflow).
    int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
    if (!periodic_x()) {
      if (slab.i_begin == 0) i = std::max(i, 0);
      if (slab.i_begin + slab.nx_local == grid.nx) i = std::min(i, slab.nx_local - 1);
    }
    if (!periodic_y()) j = std::clamp(j, 0, grid.ny - 1);
    s.count = 1;
    s.cell[0] = solver_.index(i, j);
    s.weight[0] = 1.0;
    set_central_gradient(s);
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
    if (grad_p_ == PressureGradient::central) {
      set_central_gradient(s);
    } else {
      s.gradient_count = 2;
      s.gradient_cell[0] = s.cell[0], s.gradient_cell[1] = s.cell[1];
      s.d_dx[0] = -1.0 / dx, s.d_dx[1] = 1.0 / dx;
      s.d_dy[0] = s.d_dy[1] = 0.0;
    }
    return true;
  }
  const double eta = cy - j;
  const int c00 = solver_.index(i, j), c10 = solver_.index(i + 1, j), c01 = solver_.index(i, j + 1),
            c11 = solver_.index(i + 1, j + 1);
  s.count = 3;
  const bool lower_right = xi >= eta;
  if (lower_right) {  // triangle (00, 10, 11)
    s.cell = {c00, c10, c11};
    s.weight = {1.0 - xi, xi - eta, eta};
  } else {  // triangle (00, 01, 11)
    s.cell = {c00, c01, c11};
    s.weight = {1.0 - eta, eta - xi, xi};
  }
  if (grad_p_ == PressureGradient::central) {
    set_central_gradient(s);
    return true;
  }
  // The interpolant's gradient: the differences along the triangle's two legs.
  s.gradient_count = 3;
  const double d_dx[3] = {lower_right ? -1.0 / dx : 0.0, lower_right ? 1.0 / dx : -1.0 / dx,
                          lower_right ? 0.0 : 1.0 / dx};
  const double d_dy[3] = {lower_right ? 0.0 : -1.0 / dy, lower_right ? -1.0 / dy : 1.0 / dy,
                          lower_right ? 1.0 / dy : 0.0};
  for (int k = 0; k < 3; ++k) {
    s.gradient_cell[k] = s.cell[k];
    s.d_dx[k] = d_dx[k];
    s.d_dy[k] = d_dy[k];
  }
  return true;
}

inline bool StencilBuilder::beyond_a_non_periodic_side(double x, double y) const {
  const cfd::Grid& grid = solver_.grid();
  return (!periodic_x() && (x < grid.x_min || x > grid.x_max)) ||
         (!grid.is_1d() && !periodic_y() && (y < grid.y_min || y > grid.y_max));
}

inline std::array<double, 2> StencilBuilder::onto_the_domain(double x, double y) const {
  const cfd::Grid& grid = solver_.grid();
  return {periodic_x() ? x : std::clamp(x, grid.x_min, grid.x_max),
          periodic_y() ? y : std::clamp(y, grid.y_min, grid.y_max)};
}

// Each stencil cell's central differences, through the ghosts next to it (the first ghost layer's
// use the second), times its weight; in one row, d/dx only. A point up to a cell beyond the slab
// (a parcel LIGGGHTS has not yet migrated) or beyond a periodic y side (one it has not yet
// wrapped) has stencil cells in the outer ghost column or row, which has no neighbour outward:
// there the one-sided difference (exact for linear fields too).
inline void StencilBuilder::set_central_gradient(CellStencil& s) const {
  const cfd::Grid& grid = solver_.grid();
  const double half_inv_dx = 0.5 / grid.dx(), half_inv_dy = 0.5 / grid.dy();
  const int row = solver_.row_stride();
  // A cell's column within its row: 0 and row - 1 are the outermost ghost columns; its row:
  // 0 and rows - 1 the outermost ghost rows.
  const int first_column = 0, last_column = row - 1;
  const int last_row = grid.ny + 2 * cfd::kGhostLayers - 1;
  int n = 0;
  auto add = [&](int cell, double d_dx, double d_dy) {
    s.gradient_cell[n] = cell;
    s.d_dx[n] = d_dx;
    s.d_dy[n] = d_dy;
    ++n;
  };
  for (int k = 0; k < s.count; ++k) {
    const int c = s.cell[k];
    const double w = s.weight[k];
    const int column = c % row;
    const int right = column == last_column ? c : c + 1, left = column == first_column ? c : c - 1;
    const double x_weight = (right - left == 2 ? half_inv_dx : 2.0 * half_inv_dx) * w;
    add(right, x_weight, 0.0);
    add(left, -x_weight, 0.0);
    if (!grid.is_1d()) {
      const int row_of_c = c / row;
      const int up = row_of_c == last_row ? c : c + row, down = row_of_c == 0 ? c : c - row;
      const double y_weight = (up - down == 2 * row ? half_inv_dy : 2.0 * half_inv_dy) * w;
      add(up, 0.0, y_weight);
      add(down, 0.0, -y_weight);
    }
  }
  s.gradient_count = n;
}

}  // namespace coupling
