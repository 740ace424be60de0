#include "liggghts_fixes/fix_gas_exchange.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <utility>

// clang-format off
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "group.h"
#include "lammps.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"
#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/models/sphere.h"

namespace cfddem {

using namespace LAMMPS_NS::FixConst;

FixGasExchange::FixGasExchange(LAMMPS_NS::LAMMPS* instance, int narg, char** arg,
                               std::vector<std::string> current_names,
                               std::vector<std::string> exchange_names, int refresh_state_columns)
    : Fix(instance, narg, arg),
      block_gas_(kBlock),
      current_names_(std::move(current_names)),
      exchange_names_(std::move(exchange_names)),
      n_state_(refresh_state_columns + kSizeColumns) {
  require_si_units(error, this, update->unit_style);
  if (narg < 4)
    error->fix_error(FLERR, this, "expects the ID of a gas/field/* fix as first argument");
  field_id_ = arg[3];
  // Checked here, before the keywords: with the ID left out (`gas/drag law ling`) the first
  // keyword would be taken for it and the error would blame the next word.
  if (FixGasField::find(lmp, arg[3]) == nullptr) {
    const std::string msg = std::string(
                                "expects the ID of a gas/field/* fix defined before it as "
                                "first argument, got '") +
                            arg[3] + "' (no such gas field fix)";
    error->fix_error(FLERR, this, msg.c_str());
  }
  if (!atom->radius_flag || !atom->rmass_flag) {
    error->fix_error(FLERR, this, "needs per-atom radius and mass (atom_style granular/sphere)");
  }

  n_current_ = static_cast<int>(current_names_.size());
  n_columns_ = n_current_ + static_cast<int>(exchange_names_.size()) + 1;

  peratom_flag = 1;
  size_peratom_cols = n_columns_;
  peratom_freq = 1;
  // Global vector: the exchange columns summed over all parcels (extensive), then the DEM steps
  // they are summed over (intensive: LIGGGHTS' `thermo_modify norm yes` must not divide it).
  vector_flag = 1;
  size_vector = static_cast<int>(exchange_names_.size()) + 1;
  global_freq = 1;
  extvector = -1;
  extlist = new int[size_vector];
  for (int k = 0; k < size_vector; ++k) extlist[k] = k < size_vector - 1 ? 1 : 0;
  global_sums_.assign(exchange_names_.size(), 0.0);

  // Per-atom arrays that follow atoms through sorting and MPI migration.
  create_attribute = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(0);
  for (int i = 0; i < atom->nlocal; ++i) set_arrays(i);
}

FixGasExchange::~FixGasExchange() {
  delete[] extlist;  // LIGGGHTS' Fix leaves it to the fix that made it
  extlist = nullptr;
  atom->delete_callback(id, 0);
  memory->destroy(peratom_);
  memory->destroy(refresh_state_);
}

int FixGasExchange::setmask() { return POST_FORCE; }

void FixGasExchange::post_run() {
  // LIGGGHTS calls post_run for every fix, but post_force only for those in the list its last
  // set-up made: after a fix was added or removed (`unfix`) a `run ... pre no` calls a stale list
  // (shifted indices), and the gas forces and heat silently stopped. Every step of a run in which
  // the fixes act ends in count_step(), on every rank.
  if (update->nsteps > 0 && last_step_ != update->ntimestep) {
    const std::string msg =
        "did not act during the run that just ended (LIGGGHTS never called it): a fix was "
        "defined or removed since the last set-up and the run had 'pre no'; run with 'pre yes' "
        "after changing fixes";
    error->fix_error(FLERR, this, msg.c_str());
  }
  // The sizes the next run's set-up compares with (`set ... diameter/mass` between runs).
  for (int i = 0; i < atom->nlocal; ++i) {
    double* sizes = refresh_state_[i] + n_state_ - kSizeColumns;
    sizes[0] = atom->rmass[i];
    sizes[1] = atom->radius[i];
  }
}

bool FixGasExchange::same_size_as_at_the_last_run(int i) const {
  const double* sizes = refresh_state_[i] + n_state_ - kSizeColumns;
  return sizes[0] == atom->rmass[i] && sizes[1] == atom->radius[i];
}

void FixGasExchange::init() {
  // rRESPA calls post_force_respa, which these fixes do not have: they would act on nothing.
  if (std::strstr(update->integrate_style, "respa") != nullptr)
    error->fix_error(FLERR, this, "does not work with run_style respa (use verlet)");
  field_ = FixGasField::find(lmp, field_id_.c_str());
  if (!field_) {
    const std::string msg = "gas field fix '" + field_id_ +
                            "' not found (first argument must be the ID of a gas/field/external "
                            "or gas/field/prescribed fix)";
    error->fix_error(FLERR, this, msg.c_str());
  }
  if (on_update_ && !warned_on_update_ && std::strcmp(field_->style, "gas/field/prescribed") == 0) {
    warned_on_update_ = true;
    if (comm->me == 0) {
      const std::string msg = label() + ": keyword 'on_update yes' has no effect: its field '" +
                              field_id_ +
                              "' is gas/field/prescribed, which no run updates (the coupling "
                              "updates gas/field/external)";
      error->warning(FLERR, msg.c_str());
    }
  }
  if (modify->find_fix(field_id_.c_str()) > modify->find_fix(id)) {
    // The field was redefined since this fix was created (the constructor requires it before).
    // Not needed for correctness (the field samples lazily) but keeps scripts readable.
    const std::string msg = label() + ": its gas field fix '" + field_id_ + "' is defined after it";
    error->warning(FLERR, msg.c_str());
  }
  // A field defined since the last run under the same ID: the stored coefficients are of the old
  // gas, so they are re-evaluated at the set-up and at the first step, whatever `every`.
  if (field_instance_ >= 0 && field_->instance() != field_instance_) field_replaced_ = true;
  field_instance_ = field_->instance();
  field_index_ = modify->find_fix(field_id_.c_str());
  // Atoms deleted or created between runs may leave the count, and so the cache key, unchanged.
  global_sums_count_ = -1;
}

bool FixGasExchange::collect_pass() {
  // This fix's run of adjacent post_force fixes that are gas exchange fixes on the same field.
  const auto is_post_force = [this](int k) { return (modify->fmask[k] & POST_FORCE) != 0; };
  const auto same_pass = [this](int k) -> FixGasExchange* {
    auto* fix = dynamic_cast<FixGasExchange*>(modify->fix[k]);
    return fix && fix->field_id_ == field_id_ ? fix : nullptr;
  };
  int me = 0;
  while (modify->fix[me] != this) ++me;
  pass_.clear();
  for (int k = me - 1; k >= 0; --k) {
    if (!is_post_force(k)) continue;
    if (same_pass(k)) return false;  // an earlier fix leads the pass
    break;
  }
  for (int k = me; k < modify->nfix; ++k) {
    if (!is_post_force(k)) continue;
    FixGasExchange* fix = same_pass(k);
    if (!fix) break;
    pass_.push_back(fix);
  }
  return true;
}

void FixGasExchange::post_force(int /*vflag*/) {
  // Found again at each step (a few pointer tests), not kept from init(): a fix redefined since
  // the set-up (`run ... pre no`) must get an error, not be skipped or leave a stale pointer.
  if (!collect_pass()) return;  // an earlier fix's pass does this one's work
  for (FixGasExchange* fix : pass_) fix->begin_pass();
  const int nlocal = atom->nlocal;
  for (int first = 0; first < nlocal; first += kBlock) {
    const int last = std::min(first + kBlock, nlocal);
    BlockGas gas;  // sampled when a fix first needs it
    for (FixGasExchange* fix : pass_) fix->process_block(first, last, gas, block_gas_.data());
  }
  for (FixGasExchange* fix : pass_) fix->count_step();
}

void FixGasExchange::begin_pass() {
  if (!field_) {  // init() has not run since the fix was (re)defined
    error->fix_error(FLERR, this,
                     "was defined after the set-up of this run: a 'run' with 'pre no' must not "
                     "follow a new or redefined gas fix");
  }
  // The field fix redefined since init() (`run ... pre no`): field_ points to the deleted one, or
  // to a new one at its address that this fix has not set up for. Compared before any use.
  if (field_index_ >= modify->nfix || modify->fix[field_index_] != field_ ||
      field_->instance() != field_instance_) {
    const std::string msg = "its gas field fix '" + field_id_ +
                            "' was redefined after the set-up of this run: a 'run' with 'pre no' "
                            "must not follow a new or redefined gas fix";
    error->fix_error(FLERR, this, msg.c_str());
  }
  due_ = refresh_scheduled() || field_replaced_;
  if (due_) field_updates_seen_ = field_->updates(), field_replaced_ = false;
  check_ = parcels_may_have_changed();
  if (check_) check_no_twin_on_new_parcels();
  arrays_ = step_arrays();
  begin_step();
}

void FixGasExchange::process_block(int first, int last, BlockGas& gas, GasAtPoint* scratch) {
  if (due_ || check_) {
    int parcels[kBlock];
    int n = group_parcels(first, last, parcels);
    if (!due_) {  // between refreshes only parcels new since the last one need the gas
      int n_new = 0;
      for (int j = 0; j < n; ++j) {
        if (!evaluated(parcels[j])) parcels[n_new++] = parcels[j];
      }
      n = n_new;
    }
    if (n > 0) {
      if (!gas.base) gas = {field_->gas_at_atoms(first, last, scratch), first};
      refresh_block(parcels, n, gas);
      if (check_) {
        for (int j = 0; j < n; ++j) mark_evaluated(parcels[j]);
      }
    }
  }
  step_block(first, last);
}

void FixGasExchange::grow_arrays(int nmax) {
  memory->grow(peratom_, nmax, n_columns_, "gas_exchange:peratom");
  array_atom = peratom_;
  memory->grow(refresh_state_, nmax, n_state_, "gas_exchange:refresh_state");
}

void FixGasExchange::copy_arrays(int i, int j, int /*delflag*/) {
  global_sums_count_ = -1;  // atoms deleted or sorted: the sums may have changed
  std::memcpy(peratom_[j], peratom_[i], sizeof(double) * static_cast<std::size_t>(n_columns_));
  std::memcpy(refresh_state_[j], refresh_state_[i],
              sizeof(double) * static_cast<std::size_t>(n_state_));
}

void FixGasExchange::set_arrays(int i) {
  global_sums_count_ = -1;  // an atom created
  std::memset(peratom_[i], 0, sizeof(double) * static_cast<std::size_t>(n_columns_));
  std::memset(refresh_state_[i], 0, sizeof(double) * static_cast<std::size_t>(n_state_));
}

int FixGasExchange::pack_exchange(int i, double* buf) {
  for (int k = 0; k < n_columns_; ++k) buf[k] = peratom_[i][k];
  for (int k = 0; k < n_state_; ++k) buf[n_columns_ + k] = refresh_state_[i][k];
  return n_columns_ + n_state_;
}

int FixGasExchange::unpack_exchange(int nlocal, double* buf) {
  for (int k = 0; k < n_columns_; ++k) peratom_[nlocal][k] = buf[k];
  for (int k = 0; k < n_state_; ++k) refresh_state_[nlocal][k] = buf[n_columns_ + k];
  return n_columns_ + n_state_;
}

bool FixGasExchange::evaluated(int i) const {
  return peratom_[i][n_columns_ - 1] == static_cast<double>(atom->tag[i]);
}

void FixGasExchange::mark_evaluated(int i) {
  double* row = peratom_[i];
  const double owner = static_cast<double>(atom->tag[i]);
  if (row[n_columns_ - 1] != owner) {
    for (int k = n_current_; k < n_columns_ - 1; ++k) row[k] = 0.0;
    row[n_columns_ - 1] = owner;
  }
}

int FixGasExchange::group_parcels(int first, int last, int* index) const {
  const int* mask = atom->mask;
  int n = 0;
  for (int i = first; i < last; ++i) {
    if (mask[i] & groupbit) index[n++] = i;
  }
  return n;
}

void FixGasExchange::reset_exchange() {
  for (int i = 0; i < atom->nlocal; ++i) {
    for (int k = n_current_; k < n_columns_ - 1; ++k) peratom_[i][k] = 0.0;
  }
  steps_accumulated_ = 0;
  global_sums_count_ = -1;
}

FixGasExchange::StepArrays FixGasExchange::step_arrays() const {
  if (atom->nlocal == 0) return {};  // the arrays may not be allocated yet
  return {atom->mask,        groupbit,   atom->v[0], atom->f[0],
          peratom_[0],       n_columns_, n_current_, field_->nz_per_atom(),
          field_->nz_value()};
}

bool FixGasExchange::parcels_may_have_changed() const {
  return neighbor->ago == 0 || last_step_ <= update->firststep ||
         update->ntimestep != last_step_ + 1 || atom->nlocal != nlocal_at_last_step_;
}

void FixGasExchange::count_step() {
  ++steps_accumulated_;
  last_step_ = update->ntimestep;
  nlocal_at_last_step_ = atom->nlocal;
  global_sums_count_ = -1;
}

int FixGasExchange::parse_refresh_keyword(int narg, char** arg, int iarg) {
  if (std::strcmp(arg[iarg], "on_update") == 0) {
    require_values(error, this, narg, arg, iarg, 1);
    on_update_ = parse_yes_no(error, this, "on_update", arg[iarg + 1]);
    return 2;
  }
  if (std::strcmp(arg[iarg], "every") != 0) return 0;
  require_values(error, this, narg, arg, iarg, 1);
  const double value = parse_positive(error, this, "every", arg[iarg + 1]);
  if (value != std::floor(value) || value > 1e9) {
    const std::string msg =
        std::string("keyword 'every' expects a positive integer, got '") + arg[iarg + 1] + "'";
    error->fix_error(FLERR, this, msg.c_str());
  }
  every_ = static_cast<int>(value);
  return 2;
}

void FixGasExchange::reject_unknown_keyword(const char* keyword, const std::string& own) {
  cfddem::reject_unknown_keyword(error, this, keyword,
                                 (own.empty() ? "" : own + ", ") + "every and on_update");
}

bool FixGasExchange::refresh_scheduled() const {
  // Tied to the global step number and to updates every rank sees, so every rank refreshes on
  // the same steps.
  return every_ == 1 || update->ntimestep % every_ == 0 ||
         (on_update_ && field_->updates() != field_updates_seen_);
}

int FixGasExchange::refresh_interval() const {
  const LAMMPS_NS::bigint to_multiple = every_ - update->ntimestep % every_;
  if (!on_update_) return static_cast<int>(to_multiple);
  const LAMMPS_NS::bigint to_run_end = update->endstep - update->ntimestep + 1;
  return static_cast<int>(std::max<LAMMPS_NS::bigint>(1, std::min(to_multiple, to_run_end)));
}

bool FixGasExchange::stored_values_are_current() const {
  return last_step_ >= 0 && last_step_ == update->ntimestep;
}

void FixGasExchange::set_up_parcels(bool forces) {
  // Here, where every rank is (not in init(): write_data and others init before the coupling
  // attaches its field): a rank without parcels of the group never samples the field, and an
  // error found only on the others would leave it waiting.
  field_->require_field();
  field_->require_positive_nz(groupbit);
  warn_once_if_the_group_is_empty();
  check_no_twin_on_the_same_parcels();
  field_->begin_setup();
  const bool keep = !field_replaced_ && (!forces || stored_values_are_current());
  BlockGas gas;  // this step's sample of all parcels, when first needed
  double** f = atom->f;
  const int nlocal = atom->nlocal;
  int parcels[kBlock], fresh[kBlock];
  for (int first = 0; first < nlocal; first += kBlock) {
    const int n = group_parcels(first, std::min(first + kBlock, nlocal), parcels);
    int n_fresh = 0;
    for (int j = 0; j < n; ++j) {
      const int i = parcels[j];
      // A parcel resized between runs has coefficients (and a force) of its old size.
      if (keep && evaluated(i) && same_size_as_at_the_last_run(i)) {
        if (forces)
          for (int k = 0; k < 3; ++k) f[i][k] += peratom_[i][k];
      } else {
        fresh[n_fresh++] = i;
      }
    }
    if (n_fresh == 0) continue;
    if (!gas.base) gas.base = field_->gas_at_local_parcels();
    evaluate_fresh(fresh, n_fresh, gas);
    for (int j = 0; j < n_fresh; ++j) mark_evaluated(fresh[j]);
  }
}

std::string FixGasExchange::twin_message(long shared, const LAMMPS_NS::Fix& other) const {
  return "acts on " + std::to_string(shared) + " parcels that fix '" + other.id + "' (also " +
         style +
         ") acts on: each would count them once more; give the two fixes groups without "
         "common parcels";
}

long FixGasExchange::local_parcels_shared_with(const LAMMPS_NS::Fix& other) const {
  long shared = 0;
  for (int i = 0; i < atom->nlocal; ++i)
    shared += (atom->mask[i] & groupbit) && (atom->mask[i] & other.groupbit);
  return shared;
}

void FixGasExchange::check_no_twin_on_the_same_parcels() {
  // Two fixes of one style on a parcel would apply its force (or integrate its Temp) twice; the
  // later of the two reports it. Different groups (e.g. two drag laws for two particle types)
  // are fine.
  for (int k = 0; k < modify->find_fix(id); ++k) {
    const LAMMPS_NS::Fix* other = modify->fix[k];
    if (std::strcmp(other->style, style) != 0) continue;
    long shared = local_parcels_shared_with(*other);
    MPI_Allreduce(MPI_IN_PLACE, &shared, 1, MPI_LONG, MPI_SUM, world);
    if (shared > 0) error->fix_error(FLERR, this, twin_message(shared, *other).c_str());
  }
}

void FixGasExchange::check_no_twin_on_new_parcels() {
  // Parcels inserted during a run (insert/*, create_atoms in a `run every`) may join both groups
  // after the set-up's check: looked at where LIGGGHTS may have added parcels, on this rank only
  // (an error of one rank; no collective call off the set-up).
  for (int k = 0; k < modify->nfix && modify->fix[k] != this; ++k) {
    const LAMMPS_NS::Fix* other = modify->fix[k];
    if (std::strcmp(other->style, style) != 0) continue;
    if (const long shared = local_parcels_shared_with(*other)) {
      const std::string msg = label() + " at step " + std::to_string(update->ntimestep) + ": " +
                              twin_message(shared, *other) + " (parcels inserted during the run)";
      error->one(FLERR, msg.c_str());
    }
  }
}

void FixGasExchange::require_finite(const char* what, const int* index, int n,
                                    const double* values) const {
  bool all_finite = true;  // a loop without exits first: it vectorises, and this runs per block
  for (int j = 0; j < n; ++j) all_finite &= std::fabs(values[j]) <= DBL_MAX;
  if (all_finite) return;
  int j = 0;
  while (std::fabs(values[j]) <= DBL_MAX) ++j;
  const std::string msg = label() + " at step " + std::to_string(update->ntimestep) + ": parcel " +
                          std::to_string(atom->tag[index[j]]) + "'s " + what + " is " +
                          message_number(values[j]) +
                          ", not a finite number: its velocity or the gas at it (u, rho, p, T, "
                          "mu) lies beyond what the correlations take";
  error->one(FLERR, msg.c_str());
}

void FixGasExchange::check_sphere_masses() {
  if (!atom->density_flag) return;
  const long first_bad = first_parcel_where(atom, world, groupbit, [this](int i) {
    const double sphere_mass = atom->density[i] * models::sphere_volume(atom->radius[i]);
    return std::fabs(atom->rmass[i] - sphere_mass) > 1e-9 * sphere_mass;
  });
  if (first_bad >= 0) {
    const std::string msg = "parcel " + std::to_string(first_bad) +
                            " (and maybe others): its mass is not the sphere mass "
                            "density*4/3*pi*r^3 (in a 2-D run LIGGGHTS uses the disc mass: set "
                            "the mass explicitly, see docs/liggghts_fixes.md 'Parcels in 2-D')";
    error->fix_error(FLERR, this, msg.c_str());
  }
}

void FixGasExchange::warn_once_if_the_group_is_empty() {
  if (warned_empty_group_ || group->count(igroup) > 0) return;
  warned_empty_group_ = true;
  if (comm->me != 0) return;
  const std::string msg = label() + ": its group '" + group->names[igroup] +
                          "' holds no parcel, so the fix acts on none (parcels inserted into "
                          "the group later are included)";
  error->warning(FLERR, msg.c_str());
}

double FixGasExchange::compute_vector(int k) {
  if (k == exchange_columns()) return static_cast<double>(steps_accumulated_);
  // Thermo may ask for the columns in any order: sum all of them once per state of the sums.
  // Keyed also on the parcel count: atoms deleted between runs change the sums, not the step.
  if (global_sums_count_ != steps_accumulated_ || global_sums_step_ != update->ntimestep ||
      global_sums_natoms_ != atom->natoms) {
    // One sweep over the rows (peratom_ is one contiguous block) per four columns, each summed
    // in a register: summing into local[c] made each addition wait for the store of the previous
    // one. Thermo asks at the start and end of every run, and a coupled run runs LIGGGHTS once
    // per gas step.
    const int ncols = exchange_columns(), nlocal = atom->nlocal;
    std::vector<double> local(static_cast<std::size_t>(ncols), 0.0);
    constexpr int kSweep = 4;
    for (int first = 0; first < ncols && nlocal > 0; first += kSweep) {
      const int m = std::min(kSweep, ncols - first);
      const double* e = peratom_[0] + n_current_ + first;
      double sum[kSweep] = {};
      for (int i = 0; i < nlocal; ++i, e += n_columns_) {
        for (int c = 0; c < kSweep; ++c) {
          if (c < m) sum[c] += e[c];
        }
      }
      std::copy(sum, sum + m, local.begin() + first);
    }
    MPI_Allreduce(local.data(), global_sums_.data(), ncols, MPI_DOUBLE, MPI_SUM, world);
    // Each factor finite but their product not (n_z = 1e308, T0 = 1e308): thermo would print inf
    // and the run end with exit 0. The sums are the same on every rank, so all stop together.
    for (int c = 0; c < ncols; ++c)
      if (!std::isfinite(global_sums_[c])) {
        const std::string msg = "its exchange sum " + exchange_names_[c] + " (f_" +
                                std::string(id) + "[" + std::to_string(c + 1) +
                                "]) is not a finite number at step " +
                                std::to_string(update->ntimestep) +
                                ": n_z (of the gas field fix) or the parcels' or gas state is "
                                "too large for a double";
        error->fix_error(FLERR, this, msg.c_str());
      }
    global_sums_count_ = steps_accumulated_;
    global_sums_step_ = update->ntimestep;
    global_sums_natoms_ = atom->natoms;
  }
  return global_sums_[k];
}

void* FixGasExchange::extract(const char* name, int& dim) {
  if (std::strcmp(name, "peratom") == 0) {
    dim = 2;
    return peratom_;
  }
  if (std::strcmp(name, "steps_accumulated") == 0) {
    dim = 0;
    return &steps_accumulated_;
  }
  return nullptr;
}

int FixGasExchange::modify_param(int /*narg*/, char** arg) {
  if (std::strcmp(arg[0], "reset_exchange") != 0) {
    // LIGGGHTS handles its own fix_modify keywords before asking the fix, and says only
    // "Illegal fix_modify command" for one the fix does not take either.
    const std::string msg = "fix_modify: unknown keyword '" + std::string(arg[0]) +
                            "' (this fix takes reset_exchange, besides LIGGGHTS' own energy)";
    error->fix_error(FLERR, this, msg.c_str());
  }
  reset_exchange();
  return 1;
}

double FixGasExchange::memory_usage() {
  return static_cast<double>(atom->nmax) * (n_columns_ + n_state_) * sizeof(double);
}

FixGasExchange* FixGasExchange::find(LAMMPS_NS::LAMMPS* instance, const char* id) {
  const int index = instance->modify->find_fix(id);
  if (index < 0) return nullptr;
  return dynamic_cast<FixGasExchange*>(instance->modify->fix[index]);
}

}  // namespace cfddem
