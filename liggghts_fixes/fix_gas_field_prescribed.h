// Fix style gas/field/prescribed: a gas field given in the input script.
//
//   fix ID group gas/field/prescribed u ux uy uz p P T T [keyword values ...]
//
// Uniform gas state with a constant pressure gradient, p(x) = p + grad_p·(x - x_ref). Unset
// quantities follow from the others for air as a calorically perfect gas (see
// docs/fixes/gas_field.md): rho = p/(R T), a = sqrt(gamma R T), cp = gamma R/(gamma - 1),
// mu and kappa by Sutherland's law.
#pragma once

#include <memory>

#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/models/prescribed_gas_field.h"

namespace cfddem {

class FixGasFieldPrescribed : public FixGasField {
 public:
  FixGasFieldPrescribed(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixGasFieldPrescribed() override = default;

  const models::PrescribedGasField& prescribed() const { return *prescribed_; }

 private:
  std::unique_ptr<models::PrescribedGasField> prescribed_;
};

}  // namespace cfddem
