#pragma once
// Two-way coupling of the gas solver with LIGGGHTS (DESIGN.md section 3, eqs. 24-27).
//
// One coupled step of length dt_cfd = N dt_dem (docs/coupling.md has the diagram):
//   1. DEM: N LIGGGHTS steps; the gas/* fixes sample the gas at time t through CfdGasField and
//      accumulate n_z x (force, force . u_p, heat) per parcel.
//   2. Deposit: f_gp = -(drag impulse)/dt_cfd, s_gp = -(drag work)/dt_cfd, q_gp = -heat/dt_cfd per
//      cell with the interpolation weights; alpha_g(t + dt_cfd) from the parcels' new positions.
//   3. Gas: one step dt_cfd with those sources and alpha_g moving linearly to its new value.
// Both clocks end at t + dt_cfd exactly. The pressure-gradient force needs no deposit by default:
// its reaction is the alpha_g grad p term of the gas momentum equation. It is deposited like the
// drag with dem.alpha_g_feedback = false (alpha_g = 1, no such term) and with
// dem.pressure_gradient_reaction = deposited (the term's share then taken back out;
// docs/coupling.md).

#include <mpi.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cfd/gas_solver.hpp"
#include "coupling/cfd_gas_field.hpp"
#include "coupling/dem_settings.hpp"
#include "coupling/parcel_deposition.hpp"

namespace LAMMPS_NS {
class LAMMPS;
}
namespace cfddem {
class FixGasDrag;
class FixGasField;
class FixGasHeatGunn;
class FixGasPressureGradient;
}  // namespace cfddem

namespace coupling {

/// Per-real-particle means over all parcels (particles.csv columns).
struct ParticleStatistics {
  long parcels = 0;
  double upf = 0.0, dpf = 0.0;  // smallest / largest parcel x
  double u_mean = 0.0, T_mean = 0.0, drag_x_mean = 0.0, pgrad_x_mean = 0.0, contact_x_mean = 0.0,
         heat_mean = 0.0, re_mean = 0.0;
  double momentum_x = 0.0, momentum_y = 0.0;  // sum of n_z m_p v over parcels (per unit depth)
  // Velocity Verlet applies each step's force half at the end of its step and half at the start
  // of the next: dt/2 sum n_z F of the last step is already in the exchange but not yet in v.
  double pending_drag_impulse_x = 0.0, pending_drag_impulse_y = 0.0;
  double pending_pressure_gradient_impulse_x = 0.0, pending_pressure_gradient_impulse_y = 0.0;
  double kinetic_energy = 0.0;  // sum of n_z m_p |v|^2 / 2 (per unit depth)
};

/// Exchange totals since the start of the run (per unit depth, SI): what the parcels received,
/// which the gas gave up (in two-way coupling) but for parcels that have just left the gas
/// domain and that LIGGGHTS removes at its next re-neighbouring (the box's sides are f or p).
struct ExchangeTotals {
  double drag_impulse_x = 0.0, drag_impulse_y = 0.0, drag_work = 0.0, heat = 0.0,
         pressure_gradient_impulse_x = 0.0, pressure_gradient_impulse_y = 0.0,
         pressure_gradient_work = 0.0;
  static constexpr int kCount = 7;  // reduced over MPI as this many doubles

  /// The sum of every rank's totals (collective over comm).
  ExchangeTotals summed_over(MPI_Comm comm) const;
  ExchangeTotals& operator+=(const ExchangeTotals& other);
};

/// dem: LIGGGHTS' steps without the gas sampling; coupling: sampling (interpolation to the
/// parcels), deposition and alpha_g.
struct CouplingTimers {
  double dem = 0.0, coupling = 0.0;
};

class DemCoupling {
 public:
  /// on_liggghts_error: called with LIGGGHTS' ERROR line when a script error is about to stop
  /// the process from inside LIGGGHTS (it exits or aborts the MPI job; see liggghts_screen.hpp).
  DemCoupling(const DemSettings& settings, cfd::GasSolver& solver, const std::string& output_dir,
              const std::function<void(const std::string& error)>& on_liggghts_error = {});
  ~DemCoupling();
  DemCoupling(const DemCoupling&) = delete;
  DemCoupling& operator=(const DemCoupling&) = delete;

  double dem_time_step() const;
  // LIGGGHTS' own version string (e.g. "Version LIGGGHTS-PUBLIC 3.8.0, ..."), for the run record.
  std::string liggghts_version() const;
  /// Sets LIGGGHTS up (`run 0`): forces of the initial state, with the gas state already set.
  void start();
  /// Stops (cfd::UnphysicalState, on every rank) if gas/drag found a parcel beyond the stability
  /// limit of its explicit integration, dt_dem K/m_p < 2, in the last `substeps` DEM steps (0:
  /// at start()'s set-up; the caller checks that once its outputs are open, so that a run
  /// unstable from the start stops like one that becomes so, with its summary).
  void stop_if_drag_unstable(int substeps) const;
  /// Steps 1 and 2 above; the caller then advances the gas by substeps * dem_time_step().
  void advance_parcels_and_deposit(int substeps);
  ParticleStatistics statistics() const;
  const ExchangeTotals& exchange_totals() const { return totals_; }
  long dem_steps() const { return dem_steps_; }
  /// Cells x coupled steps in which alpha_g was held at alpha_g_min.
  long alpha_g_clamped_cell_steps() const { return clamped_cell_steps_; }
  // The warnings printed so far (on rank 0, each once), for summary.json.
  const std::vector<std::string>& warnings() const { return warnings_; }
  CouplingTimers timers() const;
  /// All parcels as CSV on rank 0 (collective):
  /// id,x,y,y0,vx,vy,T,drag_x,pgrad_x,contact_x,heat,re (per real particle; y0 = initial height).
  void write_parcel_snapshot(const std::string& path) const;

 private:
  // Parcel dumps through LIGGGHTS' own dump command (dem.dump_interval).
  void write_dump_every(long dem_steps);
  // Records `text` and prints it as a warning on rank 0.
  void warn(const std::string& text);
  long count_parcels() const;  // on all ranks
  // Parcels leave through the box's f sides silently in LIGGGHTS (thermo_modify lost ignore).
  void warn_once_if_parcels_lost();
  void find_fixes();
  void check_resolution() const;
  void align_decomposition();
  void stop_if_unreachable(long unreachable) const;
  void check_decomposition() const;
  void check_box_against_gas_domain() const;
  void check_parcels_inside_the_box() const;
  // Deposits what the parcels received over the last `substeps` DEM steps (one gas step).
  void deposit(int substeps);
  // alpha_g enters the gas equations (two-way coupling with alpha_g feedback).
  bool gas_feels_alpha_g() const { return settings_.two_way && settings_.alpha_g_feedback; }
  // Parcel i's volume and exchange (fx, fy, power: per unit time) into deposits_ with its
  // stencil, unless it is outside the gas domain across a non-periodic side (beyond a periodic
  // one it is deposited where it is: the ghosts fold across); false if it is beyond this rank's
  // slab and halo.
  bool add_to_deposits(int i, double fx, double fy, double power);
  void compute_alpha_g();
  void alpha_g_from_parcel_volume();
  void record_initial_heights();
  /// Per-parcel columns of the snapshot and statistics (per real particle).
  struct ParcelRow {
    double drag_x, pgrad_x, contact_x, heat, re, T;
  };
  // Local parcel i's row; `temperature` from parcel_temperatures() (nullptr: no heat fix).
  ParcelRow parcel_row(int i, const double* temperature) const;
  const double* parcel_temperatures() const;

  DemSettings settings_;
  cfd::GasSolver& solver_;
  std::string output_dir_;
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  std::FILE* screen_ = nullptr;  // LIGGGHTS' screen (coupling/liggghts_screen.hpp)
  std::unique_ptr<CfdGasField> field_;
  std::vector<cfddem::FixGasField*> field_fixes_;
  cfddem::FixGasDrag* drag_ = nullptr;
  cfddem::FixGasPressureGradient* pressure_gradient_ = nullptr;
  cfddem::FixGasHeatGunn* heat_ = nullptr;
  CellDeposits deposits_;  // parcel volume (for alpha_g) and exchange sources of one gas step
  // 1 - the parcels' volume fraction per cell, with ghosts: what the gas holds with alpha_g
  // feedback, and what the parcels' models (drag Psi, Gunn Nu) see whether or not it is fed back.
  std::vector<double> alpha_g_;
  ExchangeTotals totals_;
  CouplingTimers timers_;
  long dem_steps_ = 0, clamped_cell_steps_ = 0;
  long parcels_ = 0;  // in the DEM after the last sub-cycle
  bool warned_parcels_lost_ = false;
  std::vector<std::string> warnings_;
  std::vector<double> initial_y_by_id_;
};

}  // namespace coupling
