// Fix style gas/pressure_gradient: F = -V_p ∇p_g on each parcel (one real particle).
//
//   fix ID group gas/pressure_gradient FIELD_ID [every N] [on_update yes|no]
//
// ∇p_g is re-sampled every N DEM steps (default 1) and, with on_update yes, after each update of
// the gas field.
// Per-atom output: Fx Fy Fz | n_z·Fx n_z·Fy n_z·Fz n_z·F·u_p | owner ID.
#pragma once

#include "liggghts_fixes/fix_gas_exchange.h"

namespace cfddem {

class FixGasPressureGradient : public FixGasExchange {
 public:
  // This step's per-real-particle columns of the per-atom array (then the exchange columns).
  enum Column { kFx, kFy, kFz };

  FixGasPressureGradient(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);

  void setup(int vflag) override;

 private:
  // F = -V_p ∇p: stores it and adds it to atom->f.
  void evaluate_fresh(const int* index, int n, const BlockGas& gas) override;
  // F = -V_p ∇p for parcels index[0..n): stores it only.
  void refresh_block(const int* index, int n, const BlockGas& gas) override;
  void step_block(int first, int last) override;
};

}  // namespace cfddem
