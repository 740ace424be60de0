#include "liggghts_fixes/fix_gas_field.h"

#include <cmath>
#include <cstring>
#include <string>

// clang-format off
#include "atom.h"
#include "error.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"

namespace cfddem {

namespace {
long long g_field_instances = 0;
}  // namespace

FixGasField::FixGasField(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : Fix(instance, narg, arg), instance_(++g_field_instances) {
  require_si_units(error, this, update->unit_style);
  // The prescribed subclass parses its own keywords and calls parse_nz_keyword for nz.
  if (std::strcmp(style, "gas/field/external") != 0) return;
  KeywordsSeen given;
  for (int iarg = 3; iarg < narg;) {
    given.require_first(error, this, arg[iarg]);
    int used = parse_nz_keyword(narg, arg, iarg);
    if (used == 0) used = parse_sample_keyword(narg, arg, iarg);
    if (used == 0) reject_unknown_keyword(error, this, arg[iarg], "nz and sample");
    iarg += used;
  }
}

int FixGasField::parse_sample_keyword(int narg, char** arg, int iarg) {
  if (std::strcmp(arg[iarg], "sample") != 0) return 0;
  require_values(error, this, narg, arg, iarg, 1);
  const std::string value = arg[iarg + 1];
  if (value != "every_step" && value != "on_update") {
    const std::string msg = "keyword 'sample' expects every_step or on_update, got '" + value + "'";
    error->fix_error(FLERR, this, msg.c_str());
  }
  sample_every_step_ = value == "every_step";
  return 2;
}

int FixGasField::parse_nz_keyword(int narg, char** arg, int iarg) {
  if (std::strcmp(arg[iarg], "nz") != 0) return 0;
  require_values(error, this, narg, arg, iarg, 1);
  if (std::strcmp(arg[iarg + 1], "property") == 0) {
    require_values(error, this, narg, arg, iarg, 2);
    nz_property_ = arg[iarg + 2];
    return 3;
  }
  nz_value_ = parse_positive(error, this, "nz", arg[iarg + 1]);
  return 2;
}

void FixGasField::init() {
  cache_valid_ = false;
  setup_pending_ = true;
  if (!nz_property_.empty()) {
    nz_fix_ = modify->find_fix_property(nz_property_.c_str(), "property/atom", "scalar", 0, 0,
                                        style, false);
    if (!nz_fix_) {
      const std::string msg = "nz property '" + nz_property_ + "' is not a 'fix property/atom " +
                              nz_property_ + " scalar ...'";
      error->fix_error(FLERR, this, msg.c_str());
    }
  }
}

void FixGasField::require_positive_nz(int parcels_groupbit) {
  if (!nz_fix_) return;
  const double* nz = nz_fix_->vector_atom;
  const long bad_parcel = first_parcel_where(atom, world, parcels_groupbit, [nz](int i) {
    return !(nz[i] > 0.0 && std::isfinite(nz[i]));
  });
  if (bad_parcel < 0) return;
  const std::string msg = "nz property '" + nz_property_ +
                          "' must be a finite number > 0 for every parcel, and parcel " +
                          std::to_string(bad_parcel) +
                          "'s is not (it would give the gas the opposite of its exchange)";
  error->fix_error(FLERR, this, msg.c_str());
}

void FixGasField::attach(const GasField* field) {
  field_ = field;
  gas_updated();
}

bool FixGasField::cache_holds_local_parcels() const {
  const int nlocal = atom->nlocal;
  if (cache_tags_.size() != static_cast<std::size_t>(nlocal)) return false;
  const LAMMPS_NS::tagint* tag = atom->tag;
  bool same = true;
  for (int i = 0; i < nlocal; ++i) same &= tag[i] == cache_tags_[i];
  return same;
}

const GasAtPoint* FixGasField::gas_at_local_parcels() {
  const int nlocal = atom->nlocal;
  if (cache_valid_ && cache_.size() == static_cast<std::size_t>(nlocal)) {
    if (cache_step_ == update->ntimestep) return cache_.data();
    if (!sample_every_step_ && cache_holds_local_parcels()) {
      cache_step_ = update->ntimestep;
      return cache_.data();
    }
  }
  require_field();
  cache_.resize(static_cast<std::size_t>(nlocal));
  if (nlocal > 0) field_->sample(nlocal, atom->x[0], cache_.data());
  if (!sample_every_step_) cache_tags_.assign(atom->tag, atom->tag + nlocal);
  cache_step_ = update->ntimestep;
  cache_valid_ = true;
  return cache_.data();
}

const GasAtPoint* FixGasField::gas_at_atoms(int first, int last, GasAtPoint* scratch) {
  const bool sampled_this_step = cache_valid_ && cache_step_ == update->ntimestep &&
                                 cache_.size() == static_cast<std::size_t>(atom->nlocal);
  if (!sample_every_step_ || sampled_this_step) return gas_at_local_parcels() + first;
  require_field();
  field_->sample(last - first, atom->x[first], scratch);
  return scratch;
}

void FixGasField::require_field() {
  if (field_) return;
  error->fix_error(FLERR, this,
                   "no gas field attached (gas/field/external needs FixGasField::attach() from "
                   "the coupling before the run; use gas/field/prescribed in scripts). A script "
                   "coupled by cfddem must not 'run': cfddem runs it");
}

FixGasField* FixGasField::find(LAMMPS_NS::LAMMPS* instance, const char* id) {
  const int index = instance->modify->find_fix(id);
  if (index < 0) return nullptr;
  return dynamic_cast<FixGasField*>(instance->modify->fix[index]);
}

int FixGasField::modify_param(int /*narg*/, char** arg) {
  const std::string msg = "fix_modify: unknown keyword '" + std::string(arg[0]) +
                          "' (a gas field fix takes none; reset_exchange belongs to the gas/drag, "
                          "gas/pressure_gradient and gas/heat/gunn fixes)";
  error->fix_error(FLERR, this, msg.c_str());
  return 0;
}

}  // namespace cfddem
