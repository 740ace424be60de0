#include "liggghts_fixes/models/prescribed_gas_field.h"

#include <cmath>

namespace cfddem::models {

double sutherland_viscosity_air(double T) {
  constexpr double mu0 = 1.716e-5, T0 = 273.15, S = 110.4;
  return mu0 * std::pow(T / T0, 1.5) * (T0 + S) / (T + S);
}

double sutherland_conductivity_air(double T) {
  constexpr double k0 = 0.0241, T0 = 273.15, S = 194.0;
  return k0 * std::pow(T / T0, 1.5) * (T0 + S) / (T + S);
}

PrescribedGasField::PrescribedGasField(const GasAtPoint& state_at_reference, const double x_ref[3])
    : state_(state_at_reference), x_ref_{x_ref[0], x_ref[1], x_ref[2]} {}

void PrescribedGasField::sample(int n, const double* x, GasAtPoint* out) const {
  for (int i = 0; i < n; ++i) {
    const double* xi = x + 3 * i;
    out[i] = state_;
    out[i].p = state_.p + state_.grad_p[0] * (xi[0] - x_ref_[0]) +
               state_.grad_p[1] * (xi[1] - x_ref_[1]) + state_.grad_p[2] * (xi[2] - x_ref_[2]);
  }
}

}  // namespace cfddem::models
