// Fix style gas/field/external: the point where a gas field meets the LIGGGHTS parcels.
//
//   fix ID group gas/field/external [nz value | nz property NAME] [sample every_step | on_update]
//
// It holds a (non-owning) GasField pointer that C++ code attaches after the script has created
// the fix, samples it at the local parcels for the force/heat fixes naming this ID, and carries
// the coarse-graining multiplicity n_z (real particles per parcel) that those fixes apply to the
// exchange they accumulate. `sample every_step` (default) samples at each DEM step, a block of
// parcels at a time as the fixes' pass needs it (gas_at_atoms); `sample on_update` samples all
// local parcels into a cache, again only when the field has changed (gas_updated(), which the
// coupling calls after each gas step) or the rank's parcels have changed (created, lost,
// migrated or re-sorted).
// gas/field/prescribed (fix_gas_field_prescribed.h) is the same fix with a built-in field.
#pragma once

// clang-format off
#include "fix.h"
// clang-format on

#include <string>
#include <vector>

#include "liggghts_fixes/gas_field.h"

namespace cfddem {

class FixGasField : public LAMMPS_NS::Fix {
 public:
  FixGasField(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  ~FixGasField() override = default;

  int setmask() override { return 0; }  // does nothing on its own in the time step
  void init() override;
  // Takes no fix_modify keyword of its own: says so, naming the fix and the keyword (LIGGGHTS
  // would say only "Illegal fix_modify command").
  int modify_param(int narg, char** arg) override;

  // ---- C++ interface for the coupling ------------------------------------------------------
  // Attach the field to sample (not owned; must outlive its use). nullptr detaches.
  void attach(const GasField* field);
  const GasField* field() const { return field_; }
  // Force the next gas_at_local_parcels() to re-sample (e.g. the parcels were re-sorted).
  void invalidate_cache() { cache_valid_ = false; }
  // Called by each exchange fix's setup(): the set-up may have migrated or sorted the parcels
  // since the sample of this timestep (the last step of the previous run), so the first call
  // after init() re-samples; the others share that sample.
  void begin_setup() {
    if (setup_pending_) invalidate_cache(), setup_pending_ = false;
  }
  // Called by each exchange fix's setup(), on every rank: stops with an error naming the
  // property unless n_z > 0 (and finite) for every parcel of the group `parcels_groupbit`. The
  // constant `nz` is checked when parsed; a property/atom value may be anything.
  void require_positive_nz(int parcels_groupbit);
  // The gas has changed (the coupling calls it after each gas step): re-sample, and count it
  // for the exchange fixes' `on_update yes`.
  void gas_updated() {
    invalidate_cache();
    ++updates_;
  }
  // Number of gas_updated() and attach() calls so far.
  long long updates() const { return updates_; }
  // Stops with an error unless a field is attached (collective: call it on every rank).
  void require_field();
  // Tells this fix from one defined since under the same ID (an exchange fix then re-evaluates).
  long long instance() const { return instance_; }

  // The gas at atom->x[i] for 0 <= i < atom->nlocal, sampled at most once per time step.
  const GasAtPoint* gas_at_local_parcels();
  // The gas at the local atoms [first, last): element i - first for atom i. With `sample
  // every_step` they are sampled into `scratch` (room for last - first values), unless this
  // step's sample of all parcels exists already; otherwise it is that sample, from
  // gas_at_local_parcels(). Sampling a block at a time keeps the values in the cache while the
  // fixes of one post_force pass read them (fix_gas_exchange.h).
  const GasAtPoint* gas_at_atoms(int first, int last, GasAtPoint* scratch);

  // Real particles represented by local parcel i (per unit depth in a 2-D run).
  double nz(int i) const { return nz_fix_ ? nz_fix_->vector_atom[i] : nz_value_; }
  // Per-atom n_z array of this step (property/atom reallocates as atoms arrive, so ask again
  // after re-neighbouring), or nullptr when n_z is the constant nz_value().
  const double* nz_per_atom() const { return nz_fix_ ? nz_fix_->vector_atom : nullptr; }
  double nz_value() const { return nz_value_; }

  // The gas/field/* fix with this ID, or nullptr if there is none (or it is another style).
  static FixGasField* find(LAMMPS_NS::LAMMPS* instance, const char* id);

 protected:
  // Parses `nz ...` at arg[iarg]; returns how many arguments it consumed (0: not an nz keyword).
  int parse_nz_keyword(int narg, char** arg, int iarg);
  // Owned field of the prescribed subclass.
  void attach_owned(const GasField* field) { field_ = field; }

 private:
  // `sample every_step | on_update` (gas/field/external only); returns the arguments consumed.
  int parse_sample_keyword(int narg, char** arg, int iarg);
  // True if the local parcels are the ones (same IDs, same order) the cache was sampled for.
  bool cache_holds_local_parcels() const;

  const GasField* field_ = nullptr;
  std::vector<GasAtPoint> cache_;
  std::vector<LAMMPS_NS::tagint> cache_tags_;  // atom IDs of the cached rows (sample on_update)
  bool cache_valid_ = false;
  bool setup_pending_ = false;  // init() has run, no setup() yet
  long long updates_ = 0;
  long long instance_;
  bool sample_every_step_ = true;
  LAMMPS_NS::bigint cache_step_ = -1;

  double nz_value_ = 1.0;
  std::string nz_property_;  // name of a `fix property/atom NAME scalar ...`, if used
  LAMMPS_NS::Fix* nz_fix_ = nullptr;
};

}  // namespace cfddem
