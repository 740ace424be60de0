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
// Global vector output (f_ID[k] in thermo) = exchange columns summed over all parcels.
#pragma once

// clang-format off
#include "atom.h"
#include "fix.h"
// clang-format on

#include <algorithm>
#include <string>
#include <vector>

#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/gas_field.h"

namespace cfddem {

class FixGasField;

class FixGasExchange : public LAMMPS_NS::Fix {
 public:
  ~FixGasExchange() override;

  // ---- C++ interface for the coupling ------------------------------------------------------
  // Number and names of exchange columns (e.g. Fx Fy Fz W, or Q).
  int exchange_columns() const { return static_cast<int>(exchange_names_.size()); }
  const std::string& exchange_name(int k) const { return exchange_names_[k]; }
  // n_z-weighted sum over DEM steps since the last reset for local parcel i (0 <= i < nlocal).
  double exchange(int i, int k) const { return peratom_[i][n_current_ + k]; }
  // The same for local parcel i as a pointer to its exchange_columns() values.
  const double* exchange_row(int i) const { return peratom_[i] + n_current_; }
  // DEM steps accumulated since the last reset (divide by it for a step average; multiply the
  // sums by the DEM dt for an impulse / energy).
  long long steps_accumulated() const { return steps_accumulated_; }
  // Zero every parcel's exchange sums and the step count (collective-free, local data only).
  void reset_exchange();
  FixGasField* gas_field() const { return field_; }
  const std::string& gas_field_id() const { return field_id_; }

  // The gas exchange fix (any of the three styles) with this ID, or nullptr.
  static FixGasExchange* find(LAMMPS_NS::LAMMPS* instance, const char* id);

  // ---- LIGGGHTS hooks ----------------------------------------------------------------------
  int setmask() override;
  void init() override;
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
  // arg[3] must be the ID of a gas/field/* fix; `first_keyword` is set to 4.
  FixGasExchange(LAMMPS_NS::LAMMPS* instance, int narg, char** arg,
                 std::vector<std::string> current_names, std::vector<std::string> exchange_names);

  // Parses `every N` at arg[iarg]; returns the arguments consumed (0: not that keyword).
  int parse_every_keyword(int narg, char** arg, int iarg);
  // True on DEM steps where the gas is re-sampled and the coefficients (drag K, conductance G,
  // pressure-gradient force) are re-evaluated: every `every` steps (default: every step).
  bool refresh_due() const;
  int every() const { return every_; }

  // Parcels per block of a post_force pass (see for_each_parcel): the refresh's scratch arrays
  // stay small, the vectorised loops long enough (16, 64 and 256 measured the same).
  static constexpr int kBlock = 64;

  // One post_force pass over the group's local parcels: on refresh steps block by block,
  // refresh(index, n, gas) for the block's n parcels, then step(i, n_z) for each of them;
  // between refreshes step(i, n_z) for every parcel, after refresh(&i, 1, gas) for a parcel not
  // evaluated yet. Then counts the step. Refreshing a block at a time lets the refresh gather
  // its inputs into short contiguous arrays and compute in loops the compiler vectorises. A
  // template so that the lambdas inline into the loop.
  template <class RefreshBlock, class Step>
  void for_each_parcel(RefreshBlock&& refresh, Step&& step);
  // Exchange of a force F acting on parcel i this step: Σ n_z F and Σ n_z F·u_p.
  void accumulate_force(int i, double nz, const double F[3]) {
    double* e = peratom_[i] + n_current_;
    const double* vi = atom->v[i];
    for (int k = 0; k < 3; ++k) e[k] += nz * F[k];
    e[3] += nz * (F[0] * vi[0] + F[1] * vi[1] + F[2] * vi[2]);
  }

  // Helpers for the subclasses.
  double* current_row(int i) { return peratom_[i]; }
  int n_current() const { return n_current_; }
  double* exchange_row_mutable(int i) { return peratom_[i] + n_current_; }
  bool evaluated(int i) const;
  // Marks row i as belonging to atom i; zeroes its exchange sums if it did not before.
  void mark_evaluated(int i);
  // Parcels of the group among local atoms [first, last) into index[]; returns their number.
  int group_parcels(int first, int last, int* index) const;
  // Call once at the end of each accumulating post_force.
  void count_step();
  // True if the stored current values belong to the present timestep (valid for re-use in
  // setup() of a run that continues the previous one).
  bool stored_values_are_current() const;
  // setup() of the force fixes (columns 0-2 = F): a run that continues the previous one
  // re-applies the force of its last step instead of re-evaluating it at the half-kicked
  // velocity, so every evaluation acts for exactly one dt (half at the end of its step, half at
  // the start of the next), which is what the exchange sums record. Parcels without a stored
  // value (first run, new parcels) get evaluate_fresh_forces(), not accumulated: that first
  // half-kick is not part of any exchange.
  void reapply_or_evaluate_forces();
  // Evaluate the force on parcels index[0..n) from the gas, store it in columns 0-2 and add it
  // to atom->f (the rows are marked evaluated afterwards).
  virtual void evaluate_fresh_forces(const int* /*index*/, int /*n*/, const GasAtPoint* /*gas*/) {}

  // Stops with an error naming the fix unless the parcel's mass is the real sphere's
  // rho_p 4/3 pi r^3 (LIGGGHTS gives 2-D parcels a disc mass unless told otherwise).
  void check_sphere_masses();

  FixGasField* field_ = nullptr;
  int first_keyword_ = 4;
  int every_ = 1;

 private:
  std::string field_id_;
  std::vector<std::string> current_names_, exchange_names_;
  int n_current_ = 0, n_columns_ = 0;
  double** peratom_ = nullptr;
  long long steps_accumulated_ = 0;
  LAMMPS_NS::bigint last_step_ = -1;
  std::vector<double> global_sums_;
  LAMMPS_NS::bigint global_sums_step_ = -1;
  long long global_sums_count_ = -1;
};

template <class RefreshBlock, class Step>
void FixGasExchange::for_each_parcel(RefreshBlock&& refresh, Step&& step) {
  const bool due = refresh_due();
  const GasAtPoint* gas = due ? field_->gas_at_local_parcels() : nullptr;
  const int nlocal = atom->nlocal;
  const double* nz_atom = field_->nz_per_atom();
  const double nz_const = field_->nz_value();
  const int* mask = atom->mask;
  if (due) {
    int parcels[kBlock];
    for (int first = 0; first < nlocal; first += kBlock) {
      const int n = group_parcels(first, std::min(first + kBlock, nlocal), parcels);
      refresh(parcels, n, gas);
      for (int j = 0; j < n; ++j) mark_evaluated(parcels[j]);
      for (int j = 0; j < n; ++j) step(parcels[j], nz_atom ? nz_atom[parcels[j]] : nz_const);
    }
  } else {
    // Between refreshes only parcels new since the last one need the gas: one at a time, in the
    // same pass as the step (two passes per block were slower here, at 30 276 parcels).
    for (int i = 0; i < nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      if (!evaluated(i)) {
        if (!gas) gas = field_->gas_at_local_parcels();
        refresh(&i, 1, gas);
        mark_evaluated(i);
      }
      step(i, nz_atom ? nz_atom[i] : nz_const);
    }
  }
  count_step();
}

}  // namespace cfddem
