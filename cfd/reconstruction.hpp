#pragma once
// Face reconstruction of one primitive variable from cell averages (MUSCL family).
// Each scheme gives the increment from the cell value to the value on its right face,
//   q_{i+1/2}^L = q_i + increment(dq_minus, dq_plus),   dq_minus = q_i - q_{i-1}, dq_plus = q_{i+1} - q_i,
// and, by mirror symmetry, q_{i-1/2}^R = q_i - increment(dq_plus, dq_minus).
// A uniform field gives a zero increment exactly, which the well-balanced rest state relies on.

#include <algorithm>
#include <cmath>

namespace cfd {

inline double minmod(double a, double b) {
  return a * b <= 0.0 ? 0.0 : (a > 0.0 ? std::min(a, b) : std::max(a, b));
}

/// First order (Godunov): piecewise constant.
struct FirstOrder {
  static constexpr int ghost_layers = 1;
  double increment(double, double) const { return 0.0; }
};

/// van Leer's kappa-scheme with minmod limiting (Anderson, Thomas & van Leer, AIAA J. 24 (1986));
/// kappa = 1/3 is the third-order-upwind-biased variant the paper uses, b = (3 - kappa)/(1 - kappa)
/// the largest compression that keeps it TVD.
struct MusclMinmod {
  static constexpr int ghost_layers = 2;
  double kappa = 1.0 / 3.0;
  double increment(double dq_minus, double dq_plus) const {
    const double b = (3.0 - kappa) / (1.0 - kappa);
    return 0.25 * ((1.0 - kappa) * minmod(dq_minus, b * dq_plus) +
                   (1.0 + kappa) * minmod(dq_plus, b * dq_minus));
  }
};

/// Second-order MUSCL with van Leer's harmonic limiter (van Leer, J. Comput. Phys. 14 (1974)).
struct MusclVanLeer {
  static constexpr int ghost_layers = 2;
  double increment(double dq_minus, double dq_plus) const {
    const double product = dq_minus * dq_plus;
    return product <= 0.0 ? 0.0 : product / (dq_minus + dq_plus);
  }
};

}  // namespace cfd
