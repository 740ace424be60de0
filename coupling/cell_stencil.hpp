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

#include <array>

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
  Interpolation method() const { return method_; }

 private:
  const cfd::GasSolver& solver_;
  Interpolation method_;
};

}  // namespace coupling
