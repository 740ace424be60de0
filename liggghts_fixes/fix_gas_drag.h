// Fix style gas/drag: quasi-steady drag of the gas on each parcel (DESIGN.md eq. 23).
//
//   fix ID group gas/drag FIELD_ID [law ling|clift_gauvin|schiller_naumann|stokes]
//                                  [phi_cap VALUE | volume_fraction off]
//                                  [every N] [on_update yes|no]
//
// F = K (u_g - u_p), K = 3 pi mu d Φ(Re, M) Ψ(φ), for one real particle, added to the parcel.
// K and u_g are re-evaluated every N DEM steps (default 1) and, with on_update yes, after each
// update of the gas field; K at the velocity predicted for the middle of the steps it acts for.
// F uses the current u_p every step.
// Per-atom output: Fx Fy Fz Re M K ugx ugy ugz | n_z·Fx n_z·Fy n_z·Fz n_z·F·u_p | owner ID.
#pragma once

#include <vector>

#include "liggghts_fixes/fix_gas_exchange.h"
#include "liggghts_fixes/models/drag_models.h"
#include "liggghts_fixes/models/tabulated_models.h"

namespace cfddem {

class FixGasDrag : public FixGasExchange {
 public:
  // This step's per-real-particle columns of the per-atom array (then the exchange columns).
  enum Column { kFx, kFy, kFz, kRe, kMach, kCoefficient, kUgx, kUgy, kUgz };

  FixGasDrag(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);

  void setup(int vflag) override;

  double phi_cap() const { return phi_cap_; }  // < 0: Ψ switched off

  // For gas/heat/gunn on the same field and group (it needs the same Re): true if this step's
  // post_force refreshes every parcel of the group, so that reynolds(i) belongs to this step once
  // this fix has processed parcel i (in a pass shared with the heat fix, block by block, before
  // the heat fix's refresh of the block).
  bool refreshed_this_step() const;
  double reynolds(int i) const;

  // The drag is integrated explicitly: each step multiplies the slip by 1 - dt K/m_p, so it is
  // stable only for dt K/m_p < kStabilityLimit. Where a refresh on this rank first found a parcel
  // beyond it since the last clear (the worst parcel of that block; a warning, once per rank,
  // names it too), for the coupling to stop the run with.
  static constexpr double kStabilityLimit = 2.0;
  struct Instability {
    bool found = false;
    double stability_number = 0.0;  // dt K/m_p
    long tag = 0;                   // the parcel
    double x[2] = {0.0, 0.0};       // where it was
    long long step = 0;             // LIGGGHTS timestep
  };
  const Instability& instability() const { return instability_; }
  void clear_instability() { instability_ = {}; }

 private:
  void evaluate_fresh(const int* index, int n, const BlockGas& gas) override;
  void begin_step() override;
  // Re-evaluates the K (and Re, M) of the parcels from the gas and their velocities (predicted
  // for the middle of the steps K will act for); stores u_g, and u_p and the step as refresh
  // state.
  void refresh_block(const int* index, int n, const BlockGas& gas) override;
  void step_block(int first, int last) override;
  // F = K (u_g - u_p) with the stored K, u_g: stores F, adds it to atom->f and returns it in F.
  static void apply_force(const StepArrays& a, int i, double F[3]);
  // Records the worst parcel of the first block where dt K/m_p reached kStabilityLimit.
  void record_instability(const int* index, int n, const double* K, const double* mass);
  Instability instability_;
  bool warned_ = false;

  models::DragLaw law_ = models::DragLaw::ling;
  LAMMPS_NS::bigint last_refresh_step_ = -1;
  // Re of local parcel i at its last refresh, also in the rows: gas/heat/gunn reads it from this
  // contiguous copy, which stays in cache where the rows (a cache line and more per parcel) do not.
  std::vector<double> reynolds_;
  double phi_cap_ = 0.3;
  const models::TabulatedDragFactor* phi_table_ = &models::tabulated_drag_factor();
};

}  // namespace cfddem
