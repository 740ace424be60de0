// A prescribed gas: one uniform state plus a constant pressure gradient.
//
// Used by the `gas/field/prescribed` fix style and by tests; plain C++.
#pragma once

#include "liggghts_fixes/gas_field.h"

namespace cfddem::models {

// μ(T) of air by Sutherland's law, μ = 1.716e-5 (T/273.15)^1.5 (273.15 + 110.4)/(T + 110.4).
double sutherland_viscosity_air(double T);

// κ(T) of air by Sutherland's form, κ = 0.0241 (T/273.15)^1.5 (273.15 + 194)/(T + 194).
double sutherland_conductivity_air(double T);

// Every quantity uniform except p, which is linear: p(x) = p_ref + grad_p · (x - x_ref).
class PrescribedGasField final : public GasField {
 public:
  explicit PrescribedGasField(const GasAtPoint& state_at_reference, const double x_ref[3]);
  void sample(int n, const double* x, GasAtPoint* out) const override;
  const GasAtPoint& state_at_reference() const { return state_; }

 private:
  GasAtPoint state_;
  double x_ref_[3];
};

}  // namespace cfddem::models
