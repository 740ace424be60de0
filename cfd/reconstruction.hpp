#pragma once
// Face reconstruction of one primitive variable from cell averages (MUSCL family).
// Each scheme gives the increment from the cell value to the value on its right face,
//   q_{i+1/2}^L = q_i + increment(dq_minus, dq_plus),
//   dq_minus = q_i - q_{i-1},  dq_plus = q_{i+1} - q_i,
// and, by mirror symmetry, q_{i-1/2}^R = q_i - increment(dq_plus, dq_minus).
// A uniform field gives a zero increment exactly, which the well-balanced rest state relies on.

#include <algorithm>
#include <cmath>

#include "cfd/inline.hpp"

namespace cfd {

/// The smaller in magnitude of a and b if they have the same sign, else 0 (branch-free so that
/// the reconstruction loops vectorise).
CFD_INLINE double minmod(double a, double b) {
  const double same_sign = std::copysign(0.5, a) + std::copysign(0.5, b);
  return same_sign * std::min(std::fabs(a), std::fabs(b));
}

/// First order (Godunov): piecewise constant.
struct FirstOrder {
  CFD_INLINE double increment(double, double) const { return 0.0; }
};

/// van Leer's kappa-scheme with minmod limiting (Anderson, Thomas & van Leer, AIAA J. 24 (1986));
/// kappa = 1/3 is the third-order-upwind-biased variant the paper uses, b = (3 - kappa)/(1 - kappa)
/// the largest compression that keeps it TVD.
class MusclMinmod {
 public:
  explicit MusclMinmod(double kappa = 1.0 / 3.0)
      : b_((3.0 - kappa) / (1.0 - kappa)),
        weight_minus_(0.25 * (1.0 - kappa)),
        weight_plus_(0.25 * (1.0 + kappa)) {}
  CFD_INLINE double increment(double dq_minus, double dq_plus) const {
    return weight_minus_ * minmod(dq_minus, b_ * dq_plus) +
           weight_plus_ * minmod(dq_plus, b_ * dq_minus);
  }

 private:
  double b_, weight_minus_, weight_plus_;
};

/// Second-order MUSCL with van Leer's harmonic limiter (van Leer, J. Comput. Phys. 14 (1974)).
struct MusclVanLeer {
  CFD_INLINE double increment(double dq_minus, double dq_plus) const {
    const double product = dq_minus * dq_plus;
    const bool smooth = product > 0.0;
    return smooth ? product / (smooth ? dq_minus + dq_plus : 1.0) : 0.0;
  }
};

/// Left and right face values of one variable on a line of n faces. Face f lies between cells
/// q[f] and q[f + stride] (stride 1 across x-faces, the row length across y-faces).
template <class Reconstructor>
void reconstruct_line(const Reconstructor& scheme, const double* __restrict q, int stride, int n,
                      double* __restrict left, double* __restrict right) {
  for (int f = 0; f < n; ++f) {
    const double d_minus = q[f] - q[f - stride];
    const double d_centre = q[f + stride] - q[f];
    const double d_plus = q[f + 2 * stride] - q[f + stride];
    left[f] = q[f] + scheme.increment(d_minus, d_centre);
    right[f] = q[f + stride] - scheme.increment(d_plus, d_centre);
  }
}

}  // namespace cfd
