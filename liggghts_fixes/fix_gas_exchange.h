// Common base of the gas–parcel fixes (gas/drag, gas/pressure_gradient, gas/heat/gunn).
//
// Each fix computes, per DEM step, a quantity for ONE real particle of each parcel and applies it
// to the parcel (which moves like one real particle). It also accumulates, per parcel,
//   n_z × (that quantity)   summed over the DEM steps since the last reset,
// which is what the coupling deposits into the gas with the opposite sign.
//
// Per-atom storage (also the fix's per-atom output array, f_ID[1..N] in dumps):
//   [ current columns | exchange columns | owner ]
// current  = this step's per-real-particle values (force, Re, ...; fix-specific),
// exchange = n_z-weighted sums since the last reset, migrating with the parcel between ranks,
// owner    = the atom ID the row was last evaluated for. A row whose owner is not the atom's ID
//            (a parcel created since, whatever stale data LIGGGHTS left in its slot) counts as
//            not evaluated, and its exchange sums start from zero.
// Global vector output (f_ID[k] in thermo) = exchange columns summed over all parcels, then
// the number of DEM steps they are summed over.
// A fix may also keep per-parcel state that only its refresh reads (refresh_state(i)): a separate
// array, not output, migrating with the parcel, so that the rows the per-step passes stream
// through stay short.
//
// One pass for adjacent fixes: gas exchange fixes on the same gas field that follow each other
// among the post_force fixes (no other post_force fix between them) do their work
// in one pass over the parcels, run by the first of them: block by block of kBlock atoms, the
// block's gas is sampled once and each fix refreshes and steps the block in turn, while its gas,
// v, f and the fixes' rows are in the cache. Each parcel's forces are added in the fixes' order,
// so the results are those of separate passes, to the bit.
#pragma once

// clang-format off
#include "atom.h"
#include "fix.h"
// clang-format on

#include <cstddef>
#include <string>
#include <vector>

#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/gas_field.h"

namespace cfddem {

class FixGasExchange : public LAMMPS_NS::Fix {
 public:
  ~FixGasExchange() override;

  // ---- C++ interface for the coupling ------------------------------------------------------
  // The exchange columns of a force fix (gas/drag, gas/pressure_gradient): Σ n_z F and
  // Σ n_z F·u_p; of gas/heat/gunn: Σ n_z Q.
  enum ForceExchangeColumn { kSumFx, kSumFy, kSumFz, kSumWork };
  enum HeatExchangeColumn { kSumQ };
  // Number of exchange columns (4 for a force fix, 1 for the heat).
  int exchange_columns() const { return static_cast<int>(exchange_names_.size()); }
  // n_z-weighted sum over DEM steps since the last reset for local parcel i (0 <= i < nlocal).
  double exchange(int i, int k) const { return peratom_[i][n_current_ + k]; }
  // The same for local parcel i as a pointer to its exchange_columns() values.
  const double* exchange_row(int i) const { return peratom_[i] + n_current_; }
  // DEM steps accumulated since the last reset (divide by it for a step average; multiply the
  // sums by the DEM dt for an impulse / energy).
  long long steps_accumulated() const { return steps_accumulated_; }
  // Zero every parcel's exchange sums and the step count (collective-free, local data only).
  void reset_exchange();
  const std::string& gas_field_id() const { return field_id_; }

  // The gas exchange fix (any of the three styles) with this ID, or nullptr.
  static FixGasExchange* find(LAMMPS_NS::LAMMPS* instance, const char* id);

  // ---- LIGGGHTS hooks ----------------------------------------------------------------------
  int setmask() override;
  // Records each parcel's mass and radius at the end of a run, for the next set-up.
  void post_run() override;
  // Finds the gas field fix.
  void init() override;
  // The pass over the local parcels (the first fix of adjacent ones does it for all, the others
  // nothing), block by block of kBlock consecutive atoms: for each fix in turn, on its refresh
  // steps refresh_block() for the block's group members, otherwise for those not evaluated yet;
  // then step_block() over the block.
  void post_force(int vflag) final;
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  double compute_vector(int k) override;
  void* extract(const char* name, int& dim) override;
  int modify_param(int narg, char** arg) override;
  double memory_usage() override;

 protected:
  // arg[3] must be the ID of a gas/field/* fix; the keywords start at kFirstKeyword.
  FixGasExchange(LAMMPS_NS::LAMMPS* instance, int narg, char** arg,
                 std::vector<std::string> current_names, std::vector<std::string> exchange_names,
                 int refresh_state_columns = 0);

  // Parses `every N` or `on_update yes|no` at arg[iarg]; returns the arguments consumed (0: not
  // one of these keywords).
  int parse_refresh_keyword(int narg, char** arg, int iarg);
  // Stops naming `keyword` and the keywords this fix takes: `own` (e.g. "law, phi_cap"; may be
  // empty), then those of parse_refresh_keyword.
  void reject_unknown_keyword(const char* keyword, const std::string& own);
  // True on the DEM steps where the gas is re-sampled and the coefficients (drag K, conductance G,
  // pressure-gradient force) are re-evaluated: every `every` steps (default: every step) and,
  // with `on_update yes`, at the first step after the gas field was updated. Decided at the start
  // of each post_force.
  bool refreshing() const { return due_; }
  int every() const { return every_; }
  // True from the init() that found the gas field fix redefined until the next refresh step.
  bool field_replaced() const { return field_replaced_; }
  // Steps the coefficients of this step's refresh will act for: to the next multiple of `every`,
  // and with `on_update yes` at most to the end of the run (the coupling updates the gas between
  // its runs).
  int refresh_interval() const;

  // Parcels per block of the post_force pass (see post_force): the refresh's scratch arrays
  // stay small, the vectorised loops long enough (16, 64 and 256 measured the same).
  static constexpr int kBlock = 64;

  // The gas at the atoms of a block: at(i) for local atom i.
  struct BlockGas {
    const GasAtPoint* base = nullptr;  // nullptr: not sampled yet
    int first = 0;
    const GasAtPoint& at(int i) const { return base[i - first]; }
  };

  // What a per-step pass reads and writes, hoisted out of its loop. LIGGGHTS' per-atom vectors
  // and the fix's rows are contiguous (v[i][k] = v[0][3 i + k]), so the pass indexes flat arrays
  // and the compiler need not reload a row pointer per parcel.
  struct StepArrays {
    const int* mask = nullptr;
    int groupbit = 0;
    const double* v = nullptr;  // 3 per atom
    double* f = nullptr;        // 3 per atom
    double* rows = nullptr;     // row_stride per atom: current columns, then exchange columns
    int row_stride = 0, exchange_offset = 0;
    const double* nz_atom = nullptr;  // nullptr: n_z is nz_const for every parcel
    double nz_const = 1.0;

    bool in_group(int i) const { return (mask[i] & groupbit) != 0; }
    double* row(int i) const { return rows + static_cast<std::ptrdiff_t>(i) * row_stride; }
    double* exchange(int i) const { return row(i) + exchange_offset; }
    double nz(int i) const { return nz_atom ? nz_atom[i] : nz_const; }
  };
  // Valid until the atom arrays next change (all null while there are no local atoms).
  StepArrays step_arrays() const;

  // ---- The fix's work in a post_force pass, block by block of kBlock consecutive atoms ----
  // Called once per step before the blocks (e.g. to read the step's dt).
  virtual void begin_step() {}
  // Re-evaluate the coefficients of parcels index[0..n) (group members, n <= kBlock) from the
  // gas: on refresh steps for every group member, otherwise for parcels not evaluated yet.
  // Refreshing a block at a time lets it gather its inputs into short contiguous arrays and
  // compute in loops the compiler vectorises.
  virtual void refresh_block(const int* index, int n, const BlockGas& gas) = 0;
  // This step's force or heat for the group's parcels among atoms [first, last), with the
  // stored coefficients, and its exchange.
  virtual void step_block(int first, int last) = 0;
  // This step's arrays for step_block (set before the blocks).
  const StepArrays& arrays() const { return arrays_; }

  // Exchange of a force (Fx, Fy, Fz) acting this step on a parcel with velocity u_p, into its
  // exchange columns e: Σ n_z F and Σ n_z F·u_p (F as scalars: they stay in registers).
  static void accumulate_force(double* e, double nz, double Fx, double Fy, double Fz,
                               const double* u_p) {
    e[kSumFx] += nz * Fx;
    e[kSumFy] += nz * Fy;
    e[kSumFz] += nz * Fz;
    e[kSumWork] += nz * (Fx * u_p[0] + Fy * u_p[1] + Fz * u_p[2]);
  }

  // Helpers for the subclasses.
  // "Fix STYLE (id ID)", as LIGGGHTS' Error::fix_error starts its messages: for warnings and for
  // messages built before an error->one or error->all.
  std::string label() const {
    return "Fix " + std::string(style) + " (id " + std::string(id) + ")";
  }
  double* current_row(int i) { return peratom_[i]; }
  // Whether parcel i has the mass and radius it had at the end of the last run.
  bool same_size_as_at_the_last_run(int i) const;
  // The refresh_state_columns values of parcel i (zero for a new parcel's slot); the base keeps
  // kSizeColumns more after them (the parcel's mass and radius at the end of the last run).
  static constexpr int kSizeColumns = 2;
  double* refresh_state(int i) { return refresh_state_[i]; }
  bool evaluated(int i) const;
  // Marks row i as belonging to atom i; zeroes its exchange sums if it did not before.
  void mark_evaluated(int i);
  // False only if this step certainly holds the same local parcels in the same slots as the
  // previous post_force of this fix: LIGGGHTS creates, deletes, migrates and sorts atoms only on
  // re-neighbouring steps (or between runs), so between those the owner checks can be skipped.
  bool parcels_may_have_changed() const;
  // Parcels of the group among local atoms [first, last) into index[]; returns their number.
  int group_parcels(int first, int last, int* index) const;
  // Call once at the end of each accumulating post_force.
  void count_step();
  // True if the stored current values belong to the present timestep (valid for re-use in
  // setup() of a run that continues the previous one).
  bool stored_values_are_current() const;
  // setup(): parcels without stored values (the first run, parcels new or renumbered since)
  // get evaluate_fresh() from the gas, so that the outputs at a run's start are theirs and their
  // sums start from zero. With `forces` (columns 0-2 = F), a run that continues the previous one
  // re-applies the force of its last step instead of re-evaluating it at the half-kicked
  // velocity, so every evaluation acts for exactly one dt (half at the end of its step, half at
  // the start of the next), which is what the exchange sums record; otherwise every parcel is
  // evaluated afresh. That first half-kick is not part of any exchange. Without `forces` (heat),
  // parcels that have coefficients keep them. In a gas field defined since, every parcel is
  // evaluated afresh. Stops with an error, on every rank, if the field has no gas attached.
  void set_up_parcels(bool forces);
  // Evaluate parcels index[0..n) from the gas and store this step's values; a force fix also
  // adds its force to atom->f (the rows are marked evaluated afterwards).
  virtual void evaluate_fresh(const int* index, int n, const BlockGas& gas) = 0;

  // Stops (an error of this rank) naming the fix, the step and the first parcel of index[0..n)
  // whose refreshed `what` (values[j]) is not a finite number: its velocity or the gas at it lies
  // beyond what the correlations take (a prescribed u of 1e200 m/s makes Re infinite), and the
  // parcels would go on with NaN.
  void require_finite(const char* what, const int* index, int n, const double* values) const;
  // Stops with an error naming the fix unless the parcel's mass is the real sphere's
  // rho_p 4/3 pi r^3 (LIGGGHTS gives 2-D parcels a disc mass unless told otherwise).
  void check_sphere_masses();
  // A fix on an empty group (a misplaced region, a misspelt group) is legal LIGGGHTS but most
  // likely a mistake: one warning, at the first set-up that finds it empty (collective).
  void warn_once_if_the_group_is_empty();
  void check_no_twin_on_the_same_parcels();  // at set-up, on every rank
  void check_no_twin_on_new_parcels();       // during a run, where parcels may have been added
  long local_parcels_shared_with(const LAMMPS_NS::Fix& other) const;
  std::string twin_message(long shared, const LAMMPS_NS::Fix& other) const;

  static constexpr int kFirstKeyword = 4;
  FixGasField* field_ = nullptr;
  int every_ = 1;
  bool on_update_ = false;

 private:
  // Whether this step refreshes (see refreshing()).
  bool refresh_scheduled() const;
  // Fills pass_ with this fix and the adjacent ones after it (see "One pass for adjacent
  // fixes"); false if an earlier adjacent fix leads the pass.
  bool collect_pass();
  // This step's state, before the blocks.
  void begin_pass();
  // Refreshes (if due) or completes (new parcels) the block [first, last), then steps it; samples
  // the block's gas into `scratch` if it is the first fix of the pass to need it.
  void process_block(int first, int last, BlockGas& gas, GasAtPoint* scratch);

  std::string field_id_;
  // This step's pass (this fix first; see collect_pass) and the gas of one of its blocks.
  std::vector<FixGasExchange*> pass_;
  std::vector<GasAtPoint> block_gas_;
  // This step's state, set before the blocks.
  bool due_ = false, check_ = false;
  long long field_updates_seen_ = -1;  // field_->updates() at the last refresh
  long long field_instance_ = -1;      // field_->instance() at the last init()
  int field_index_ = -1;               // its index in modify->fix at the last init()
  bool field_replaced_ = false;        // since the last refresh
  bool warned_empty_group_ = false, warned_on_update_ = false;
  StepArrays arrays_;
  std::vector<std::string> current_names_, exchange_names_;
  int n_current_ = 0, n_columns_ = 0;
  double** peratom_ = nullptr;
  int n_state_ = 0;
  double** refresh_state_ = nullptr;
  long long steps_accumulated_ = 0;
  LAMMPS_NS::bigint last_step_ = -1;
  int nlocal_at_last_step_ = -1;
  std::vector<double> global_sums_;
  LAMMPS_NS::bigint global_sums_step_ = -1;
  long long global_sums_count_ = -1;
  LAMMPS_NS::bigint global_sums_natoms_ = -1;
};

}  // namespace cfddem
