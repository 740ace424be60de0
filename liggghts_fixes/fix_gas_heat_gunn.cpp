#include "liggghts_fixes/fix_gas_heat_gunn.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>

// clang-format off
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "modify.h"
#include "update.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"
#include "liggghts_fixes/fix_gas_drag.h"
#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/models/drag_models.h"
#include "liggghts_fixes/models/heat_models.h"
#include "liggghts_fixes/models/tabulated_models.h"

namespace cfddem {

FixGasHeatGunn::FixGasHeatGunn(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixGasExchange(instance, narg, arg, {"Q", "Nu", "G", "Tg", "decay"}, {"Q"}) {
  // Every keyword here takes one value, hence the fixed stride.
  KeywordsSeen given;
  for (int iarg = kFirstKeyword; iarg < narg; iarg += 2) {
    given.require_first(error, this, arg[iarg]);
    if (parse_refresh_keyword(narg, arg, iarg)) continue;
    const std::string key = arg[iarg];
    if (key != "cp" && key != "T0" && key != "prandtl")
      reject_unknown_keyword(arg[iarg], "cp, T0, prandtl");
    require_values(error, this, narg, arg, iarg, 1);
    if (key == "cp") {
      cp_particle_ = parse_positive(error, this, key, arg[iarg + 1]);
    } else if (key == "T0") {
      T0_ = parse_positive(error, this, key, arg[iarg + 1]);
    } else {  // prandtl
      prandtl_ = std::string(arg[iarg + 1]) == "gas"
                     ? -1.0
                     : parse_positive(error, this, key, arg[iarg + 1], false, "'gas'");
    }
  }
  if (cp_particle_ <= 0.0) {
    error->fix_error(FLERR, this, "keyword 'cp' (particle specific heat, J/kg/K) is required");
  }
}

void FixGasHeatGunn::post_create() {
  // Re-use a Temp property the script defined (e.g. for set region ... property/atom Temp);
  // otherwise create it, as LIGGGHTS' heat/gran does, with T0 as every parcel's initial value.
  temp_fix_ = modify->find_fix_property("Temp", "property/atom", "scalar", 0, 0, style, false);
  if (temp_fix_) {
    if (T0_ > 0.0 && comm->me == 0) {
      const std::string msg = label() +
                              ": keyword 'T0' ignored: the per-atom Temp exists already (from "
                              "the script or an earlier fix) and keeps its values";
      error->warning(FLERR, msg.c_str());
    }
    return;
  }
  if (T0_ <= 0.0) {
    error->fix_error(FLERR, this,
                     "keyword 'T0' is required unless 'fix Temp all property/atom Temp scalar "
                     "yes no no VALUE' is defined before this fix");
  }
  char value[64];
  std::snprintf(value, sizeof value, "%.17g", T0_);
  const char* args[] = {"Temp", "all", "property/atom", "Temp", "scalar", "yes", "no", "no", value};
  temp_fix_ = modify->add_fix_property_atom(9, const_cast<char**>(args), style);
}

void FixGasHeatGunn::init() {
  FixGasExchange::init();
  temp_fix_ = modify->find_fix_property("Temp", "property/atom", "scalar", 0, 0, style, false);
  if (!temp_fix_) error->fix_error(FLERR, this, "per-atom property Temp has been deleted");
  temp_index_ = modify->find_fix(temp_fix_->id);
  re_source_ = nullptr;
  const int me = modify->find_fix(id);
  for (int k = 0; k < me && !re_source_; ++k) {
    const auto* drag = dynamic_cast<const FixGasDrag*>(modify->fix[k]);
    if (drag && drag->groupbit == groupbit && drag->gas_field_id() == gas_field_id()) {
      re_source_ = drag;
    }
  }
  if (modify->n_fixes_style("heat/gran") > 0) {
    error->fix_error(FLERR, this,
                     "cannot be combined with heat/gran* fixes: both would integrate Temp");
  }
}

double* FixGasHeatGunn::temperature() const { return temp_fix_ ? temp_fix_->vector_atom : nullptr; }

void FixGasHeatGunn::check_temperatures() {
  temperatures_checked_at_ = update->ntimestep;
  const double* T_p = temp_fix_->vector_atom;
  const long first_bad = first_parcel_where(
      atom, world, groupbit, [T_p](int i) { return !(T_p[i] > 0.0 && T_p[i] <= DBL_MAX); });
  if (first_bad < 0) return;
  const std::string msg = "parcel " + std::to_string(first_bad) +
                          " (and maybe others): its Temp is not a finite temperature > 0 (in K)";
  error->fix_error(FLERR, this, msg.c_str());
}

void FixGasHeatGunn::setup(int /*vflag*/) {
  check_sphere_masses();
  check_temperatures();
  update_decay();        // masses or dt may have been set between runs
  shared_re_ = nullptr;  // gas/drag's Re is of its last step, not of this set-up
  set_up_parcels(false);
}

void FixGasHeatGunn::evaluate_fresh(const int* index, int n, const BlockGas& gas) {
  refresh_block(index, n, gas);
  // Q at the start of the run: the rate G (T_g - T_p) (a step's Q is the energy gained / dt).
  const double* T_p = temp_fix_->vector_atom;
  for (int j = 0; j < n; ++j) {
    double* c = current_row(index[j]);
    c[kQ] = c[kConductance] * (c[kTg] - T_p[index[j]]);
  }
}

void FixGasHeatGunn::update_decay() {
  dt_ = update->dt;
  const double* rmass = atom->rmass;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit) || !evaluated(i)) continue;
    double* c = current_row(i);
    c[kDecay] = models::relaxation_decay(c[kConductance], rmass[i] * cp_particle_, dt_);
  }
}

void FixGasHeatGunn::begin_step() {
  // Temp redefined since init() (`run ... pre no`): temp_fix_ may point to the deleted fix. The
  // index also moves when a fix before it was removed.
  if (temp_index_ >= modify->nfix || modify->fix[temp_index_] != temp_fix_)
    error->fix_error(FLERR, this,
                     "the per-atom property Temp was redefined, or a fix before it defined or "
                     "removed, after the set-up of this run: a 'run' with 'pre no' must not "
                     "follow that");
  // A run with `pre no` has no set-up to check Temp (`set ... property/atom Temp` between runs).
  if (update->ntimestep == update->firststep + 1 && temperatures_checked_at_ != update->firststep)
    check_temperatures();
  if (update->dt != dt_) update_decay();  // setup() covers runs; fix dt/reset changes dt mid-run
  shared_re_ = re_source_ && re_source_->refreshed_this_step() ? re_source_ : nullptr;
}

void FixGasHeatGunn::refresh_block(const int* index, int n, const BlockGas& gas) {
  // Structure of arrays over the block, as in gas/drag: gathers, Nu (table look-ups, then the
  // correlation vectorised), G and the decay factor in a loop that vectorises (its division eight
  // at a time), scatters.
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  double Re[kBlock], alpha[kBlock], kappa[kBlock], cbrt_Pr[kBlock], diameter[kBlock],
      heat_capacity[kBlock];
  if (shared_re_) {
    for (int j = 0; j < n; ++j) Re[j] = shared_re_->reynolds(index[j]);
  } else {
    double** v = atom->v;
    for (int j = 0; j < n; ++j) {
      const int i = index[j];
      const GasAtPoint& g = gas.at(i);
      const double slip[3] = {g.u[0] - v[i][0], g.u[1] - v[i][1], g.u[2] - v[i][2]};
      const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
      Re[j] = models::reynolds_number(g.rho, speed, 2.0 * radius[i], g.mu);
    }
  }
  const double cbrt_Pr_fixed = prandtl_ > 0.0 ? std::cbrt(prandtl_) : 0.0;
  for (int j = 0; j < n; ++j) {
    const int i = index[j];
    const GasAtPoint& g = gas.at(i);
    alpha[j] = g.alpha_g;
    kappa[j] = g.kappa;
    cbrt_Pr[j] = prandtl_ > 0.0 ? cbrt_Pr_fixed : std::cbrt(g.mu * g.cp / g.kappa);
    diameter[j] = 2.0 * radius[i];
    heat_capacity[j] = rmass[i] * cp_particle_;
  }
  double Nu[kBlock], G[kBlock], x[kBlock], decay[kBlock];
  models::tabulated_gunn_nusselt().evaluate(n, alpha, Re, cbrt_Pr, Nu);
  for (int j = 0; j < n; ++j) {
    G[j] = models::heat_conductance(Nu[j], kappa[j], diameter[j]);
    x[j] = models::relaxation_exponent(G[j], heat_capacity[j], dt_);
  }
  require_finite("heat conductance G", index, n, G);
  models::relaxation_decays(n, x, decay);
  for (int j = 0; j < n; ++j) {
    double* c = current_row(index[j]);
    c[kNu] = Nu[j];
    c[kConductance] = G[j];
    c[kTg] = gas.at(index[j]).T;
    c[kDecay] = decay[j];
  }
}

void FixGasHeatGunn::step_block(int first, int last) {
  // Exact exponential step for h and T_g frozen over dt (with the refresh's decay factor); the
  // heat reported (and deposited) is the energy the parcel actually gained divided by dt, so gas
  // and parcel balance exactly.
  const StepArrays a = arrays();  // locals: no reloads after each store
  double* T_p = temp_fix_->vector_atom;
  const double* rmass = atom->rmass;
  // At dt = 0 (`timestep 0`) the parcel gains nothing and Q is the rate G (T_g - T_p), the limit
  // of the energy gained / dt (energy / 0 would make Q and every later sum NaN).
  const double inv_dt = dt_ > 0.0 ? 1.0 / dt_ : 0.0, cp = cp_particle_;
  for (int i = first; i < last; ++i) {
    if (!a.in_group(i)) continue;
    double* c = a.row(i);
    const double T_old = T_p[i];
    const double T_new = models::relax_temperature(T_old, c[kTg], c[kDecay]);
    const double Q =
        dt_ > 0.0 ? rmass[i] * cp * (T_new - T_old) * inv_dt : c[kConductance] * (c[kTg] - T_old);
    c[kQ] = Q;
    T_p[i] = T_new;
    *a.exchange(i) += a.nz(i) * Q;
  }
}

}  // namespace cfddem
