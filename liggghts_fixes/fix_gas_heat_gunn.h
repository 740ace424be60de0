// Fix style gas/heat/gunn: convective heating of each parcel by the gas (DESIGN.md eqs. 18–21).
//
//   fix ID group gas/heat/gunn FIELD_ID cp VALUE [T0 VALUE] [prandtl VALUE|gas] [every N]
//                                     [on_update yes|no]
//
// Q = π d² h (T_g - T_p), h = Nu κ_g / d, Nu of Gunn (1978), for one real particle; the parcel
// temperature obeys m_p c_pp dT_p/dt = Q and is stored in the per-atom property Temp (the one
// LIGGGHTS' own heat fixes use; dump it as f_Temp[0]). Per-atom output:
//   Q Nu G Tg decay | n_z·Q | owner ID   (Q = heat rate actually delivered over the last DEM
//   step, G = π d² h [W/K], decay = exp(-dt/τ) - 1 of one step; G, T_g and decay are
//   re-evaluated every N DEM steps, default 1, and with on_update yes after each gas update).
#pragma once

#include "liggghts_fixes/fix_gas_exchange.h"

namespace cfddem {

class FixGasDrag;

class FixGasHeatGunn : public FixGasExchange {
 public:
  // This step's per-real-particle columns of the per-atom array (then the exchange column).
  enum Column { kQ, kNu, kConductance, kTg, kDecay };

  FixGasHeatGunn(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);

  void post_create() override;
  void init() override;
  void setup(int vflag) override;

  // Per-atom temperature of this step (property/atom Temp).
  double* temperature() const;

 private:
  void begin_step() override;
  // The decay factor exp(-dt/τ) - 1 of every evaluated parcel, for the present dt and masses.
  void update_decay();
  // Stops with an error naming the first parcel of the group whose Temp is not finite and > 0
  // (the script's property/atom Temp, or `set ... property/atom Temp`); collective.
  void check_temperatures();
  void refresh_block(const int* index, int n, const BlockGas& gas) override;
  void evaluate_fresh(const int* index, int n, const BlockGas& gas) override;
  void step_block(int first, int last) override;

  double cp_particle_ = -1.0;  // c_pp [J/kg/K]
  double T0_ = -1.0;           // initial temperature if Temp does not exist yet (< 0: unset)
  double prandtl_ = 0.7;       // < 0: Pr = mu cp / kappa from the gas
  LAMMPS_NS::Fix* temp_fix_ = nullptr;
  int temp_index_ = -1;  // temp_fix_'s index in modify->fix at the last init()
  // A gas/drag fix before this one on the same field and group: its Re of this step is ours
  // (same gas, same parcel velocity), which saves a square root and a division per parcel.
  const FixGasDrag* re_source_ = nullptr;
  // The dt of the stored decay factors; this step's re_source_ if it has refreshed (else null).
  double dt_ = 0.0;
  const FixGasDrag* shared_re_ = nullptr;
  // The step of the last check_temperatures() (at a set-up, or at a run's first step without one).
  long long temperatures_checked_at_ = -1;
};

}  // namespace cfddem
