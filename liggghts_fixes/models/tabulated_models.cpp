#include "liggghts_fixes/models/tabulated_models.h"

#include <cmath>

namespace cfddem::models {
namespace {
constexpr int kMinExponent = -10;  // 2^-10 ≈ 9.8e-4
constexpr int kMaxExponent = 20;   // 2^20 ≈ 1.05e6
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

TabulatedGunnNusselt::TabulatedGunnNusselt()
    : table_(kMinExponent, kMaxExponent, [](double Re, double* out) {
        out[0] = std::pow(Re, 0.2);
        out[1] = std::pow(Re, 0.7);
      }) {}

const TabulatedDragFactor& tabulated_drag_factor() {
  static const TabulatedDragFactor table;
  return table;
}

const TabulatedGunnNusselt& tabulated_gunn_nusselt() {
  static const TabulatedGunnNusselt table;
  return table;
}

}  // namespace cfddem::models
