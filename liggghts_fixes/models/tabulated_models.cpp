#include "liggghts_fixes/models/tabulated_models.h"

#include <algorithm>
#include <cmath>

namespace cfddem::models {
namespace {
constexpr int kMinExponent = -10;  // 2^-10 ≈ 9.8e-4
constexpr int kMaxExponent = 20;   // 2^20 ≈ 1.05e6
// Parcels per pass of a block evaluation: the look-ups' scratch arrays stay in L1.
constexpr int kChunk = 64;
}  // namespace

TabulatedDragFactor::TabulatedDragFactor()
    : table_(kMinExponent, kMaxExponent, [](double Re, double* out) {
        const double lnRe = std::log(Re);
        const LingCurves c = ling_curves(Re, lnRe);
        out[0] = lnRe;
        out[1] = c.standard;
        out[2] = c.critical;
        out[3] = c.mach1;
        out[4] = c.mach175;
      }) {}

void TabulatedDragFactor::evaluate(DragLaw law, int n, const double* Re, const double* M,
                                   double* Phi) const {
  if (law != DragLaw::ling) {
    for (int j = 0; j < n; ++j) Phi[j] = (*this)(law, Re[j], M[j]);
    return;
  }
  for (int first = 0; first < n; first += kChunk) {
    const int m = std::min(kChunk, n - first);
    const double* Re_chunk = Re + first;
    const double* M_chunk = M + first;
    double* Phi_chunk = Phi + first;
    double v[5][kChunk];  // ln Re and the four curves, as laid out in the table
    bool tabulated[kChunk];
    for (int j = 0; j < m; ++j) {
      double row[5] = {};
      tabulated[j] = table_.lookup(Re_chunk[j], row);
      for (int k = 0; k < 5; ++k) v[k][j] = row[k];
    }
    // Both blends computed, one selected: no branch, so the loop vectorises.
    for (int j = 0; j < m; ++j) {
      const double Mj = std::max(M_chunk[j], 0.0);
      const LingCurves c{v[1][j], v[2][j], v[3][j], v[4][j]};
      const double subcritical = ling_blend_subcritical(Mj, c);
      const double subsonic = ling_blend_subsonic(Mj, v[0][j], c);
      Phi_chunk[j] = Mj <= kCriticalMach ? subcritical : subsonic;
    }
    for (int j = 0; j < m; ++j) {  // M > 1 and outside the table: one parcel at a time
      if (!tabulated[j] || M_chunk[j] > 1.0) Phi_chunk[j] = (*this)(law, Re_chunk[j], M_chunk[j]);
    }
  }
}

TabulatedGunnNusselt::TabulatedGunnNusselt()
    : table_(kMinExponent, kMaxExponent, [](double Re, double* out) {
        out[0] = std::pow(Re, 0.2);
        out[1] = std::pow(Re, 0.7);
      }) {}

void TabulatedGunnNusselt::evaluate(int n, const double* alpha_g, const double* Re,
                                    const double* cbrt_Pr, double* Nu) const {
  for (int first = 0; first < n; first += kChunk) {
    const int m = std::min(kChunk, n - first);
    double re02[kChunk], re07[kChunk];
    bool tabulated[kChunk];
    for (int j = 0; j < m; ++j) {
      double powers[2] = {};
      tabulated[j] = table_.lookup(Re[first + j], powers);
      re02[j] = powers[0];
      re07[j] = powers[1];
    }
    for (int j = 0; j < m; ++j) {
      Nu[first + j] =
          gunn_nusselt_from_powers(alpha_g[first + j], re02[j], re07[j], cbrt_Pr[first + j]);
    }
    for (int j = 0; j < m; ++j) {
      if (!tabulated[j]) {
        Nu[first + j] = gunn_nusselt_cbrt_pr(alpha_g[first + j], Re[first + j], cbrt_Pr[first + j]);
      }
    }
  }
}

const TabulatedDragFactor& tabulated_drag_factor() {
  static const TabulatedDragFactor table;
  return table;
}

const TabulatedGunnNusselt& tabulated_gunn_nusselt() {
  static const TabulatedGunnNusselt table;
  return table;
}

}  // namespace cfddem::models
