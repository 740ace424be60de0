// Tabulated forms of the Re-dependent parts of the correlations, for the fixes' per-parcel,
// per-step evaluation: the exact functions (drag_models.h, heat_models.h) cost one log and up to
// eight exp per parcel and step, several times the DEM step itself. The exact functions stay the
// reference and the fall-back outside the table; tests/fixes/test_gas_models.cpp bounds the
// difference (TabulatedModels.*).
//
// Grid: in each binary octave [2^e, 2^(e+1)) of Re the nodes are 2^e (1 + k/128), k = 0..127.
// The cell of Re and the position in it are bits of the double (exponent and the top 7 mantissa
// bits give the cell, the other 45 bits the fraction), so a look-up needs no log. Within a cell
// the values are linear in Re: relative cell width <= 1/128, so the error is below
// (1/128)^2/8 · Re^2 |f''| — about 1e-6 of f for the power laws and fitted curves here.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "liggghts_fixes/models/drag_models.h"
#include "liggghts_fixes/models/heat_models.h"

namespace cfddem::models {

template <int Columns>
class OctaveGridTable {
 public:
  static constexpr int kMantissaBits = 7;            // 128 cells per octave
  static constexpr int kShift = 52 - kMantissaBits;  // fraction bits within a cell

  // Nodes over [2^min_exponent, 2^max_exponent]; f(Re, out) writes the Columns values at Re.
  template <class Values>
  OctaveGridTable(int min_exponent, int max_exponent, Values&& f)
      : first_node_(bits_of(std::ldexp(1.0, min_exponent)) >> kShift),
        cells_((bits_of(std::ldexp(1.0, max_exponent)) >> kShift) - first_node_),
        values_((cells_ + 1) * Columns) {
    for (std::uint64_t j = 0; j <= cells_; ++j) {
      const std::uint64_t bits = (first_node_ + j) << kShift;
      double Re;
      std::memcpy(&Re, &bits, sizeof Re);
      f(Re, &values_[j * Columns]);
    }
  }

  // Interpolated values at Re into out[0..Columns); false (out untouched) unless
  // 2^min_exponent <= Re < 2^max_exponent (also for negative Re and NaN).
  bool lookup(double Re, double* out) const {
    const std::uint64_t bits = bits_of(Re);
    const std::uint64_t cell = (bits >> kShift) - first_node_;  // wraps below the range
    if (cell >= cells_) return false;
    const double t = static_cast<double>(bits & ((std::uint64_t{1} << kShift) - 1)) *
                     (1.0 / static_cast<double>(std::uint64_t{1} << kShift));
    const double* a = &values_[cell * Columns];
    for (int k = 0; k < Columns; ++k) out[k] = a[k] + t * (a[Columns + k] - a[k]);
    return true;
  }

 private:
  static std::uint64_t bits_of(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  }

  std::uint64_t first_node_, cells_;
  std::vector<double> values_;  // (cells_ + 1) rows of Columns values
};

// Φ(Re, M) of the drag laws with the Re-curves tabulated (ln Re and the four Parmar curves) over
// 2^-10 <= Re < 2^20 (about 1e-3 to 1e6); the blend in M is ling_blend, as in the exact model.
class TabulatedDragFactor {
 public:
  TabulatedDragFactor();
  // ≈ drag_factor(law, Re, M): tabulated for ling and clift_gauvin, exact otherwise.
  double operator()(DragLaw law, double Re, double M) const {
    double v[5];
    if (law == DragLaw::ling || law == DragLaw::clift_gauvin) {
      if (table_.lookup(Re, v)) {
        return law == DragLaw::clift_gauvin ? v[1] : ling_blend(M, v[0], {v[1], v[2], v[3], v[4]});
      }
    }
    return drag_factor(law, Re, M);
  }
  // The same for n parcels, Phi[j] = (*this)(law, Re[j], M[j]). For ling at M <= 1 the table
  // look-ups are followed by a branch-free blend over the block, which vectorises; parcels at
  // M > 1 (the blend has exp) or outside the table are evaluated one by one.
  void evaluate(DragLaw law, int n, const double* Re, const double* M, double* Phi) const;

 private:
  OctaveGridTable<5> table_;
};

// Gunn's Nu with Re^0.2 and Re^0.7 tabulated over 2^-10 <= Re < 2^20, exact outside.
class TabulatedGunnNusselt {
 public:
  TabulatedGunnNusselt();
  // ≈ gunn_nusselt_cbrt_pr(alpha_g, Re, cbrt_Pr), one parcel (the reference of evaluate(), which
  // the heat fix uses).
  double operator()(double alpha_g, double Re, double cbrt_Pr) const {
    double powers[2];
    if (!table_.lookup(Re, powers)) return gunn_nusselt_cbrt_pr(alpha_g, Re, cbrt_Pr);
    return gunn_nusselt_from_powers(alpha_g, powers[0], powers[1], cbrt_Pr);
  }
  // The same for n parcels, Nu[j] = (*this)(alpha_g[j], Re[j], cbrt_Pr[j]): the look-ups, then
  // the correlation over the block in a loop that vectorises; outside the table one by one.
  void evaluate(int n, const double* alpha_g, const double* Re, const double* cbrt_Pr,
                double* Nu) const;

 private:
  OctaveGridTable<2> table_;
};

// The process-wide tables (built on first use, a few ms; read-only afterwards).
const TabulatedDragFactor& tabulated_drag_factor();
const TabulatedGunnNusselt& tabulated_gunn_nusselt();

}  // namespace cfddem::models
