#include "liggghts_fixes/fix_gas_drag.h"

#include <cmath>
#include <cstdio>
#include <string>

// clang-format off
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "update.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"
#include "liggghts_fixes/fix_gas_field.h"

namespace cfddem {

namespace {
// Refresh state (not output): the parcel velocity at the last refresh and that step.
enum RefreshState { kUpx, kUpy, kUpz, kRefreshedAt, kRefreshStateColumns };
}  // namespace

FixGasDrag::FixGasDrag(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixGasExchange(instance, narg, arg, {"Fx", "Fy", "Fz", "Re", "M", "K", "ugx", "ugy", "ugz"},
                     {"Fx", "Fy", "Fz", "W"}, kRefreshStateColumns) {
  bool volume_fraction = true;
  KeywordsSeen given;
  for (int iarg = kFirstKeyword; iarg < narg;) {
    given.require_first(error, this, arg[iarg]);
    if (const int used = parse_refresh_keyword(narg, arg, iarg)) {
      iarg += used;
      continue;
    }
    const std::string key = arg[iarg];
    if (key != "law" && key != "phi_cap" && key != "volume_fraction")
      reject_unknown_keyword(arg[iarg], "law, phi_cap, volume_fraction");
    require_values(error, this, narg, arg, iarg, 1);
    const std::string value = arg[iarg + 1];
    if (key == "law") {
      if (value == "ling") {
        law_ = models::DragLaw::ling;
      } else if (value == "clift_gauvin") {
        law_ = models::DragLaw::clift_gauvin;
      } else if (value == "schiller_naumann") {
        law_ = models::DragLaw::schiller_naumann;
      } else if (value == "stokes") {
        law_ = models::DragLaw::stokes;
      } else {
        const std::string msg =
            "keyword 'law' expects ling, clift_gauvin, schiller_naumann or "
            "stokes, got '" +
            value + "'";
        error->fix_error(FLERR, this, msg.c_str());
      }
    } else if (key == "phi_cap") {
      phi_cap_ = parse_positive(error, this, key, arg[iarg + 1], true);
      if (phi_cap_ >= 1.0) error->fix_error(FLERR, this, "keyword 'phi_cap' must be below 1");
    } else {  // volume_fraction: on or off whatever the order, the cap kept for `on`
      if (value != "on" && value != "off") {
        const std::string msg = "keyword 'volume_fraction' expects on or off, got '" + value + "'";
        error->fix_error(FLERR, this, msg.c_str());
      }
      volume_fraction = value == "on";
    }
    iarg += 2;
  }
  if (!volume_fraction) phi_cap_ = -1.0;
}

void FixGasDrag::setup(int /*vflag*/) {
  check_sphere_masses();
  set_up_parcels(true);
}

// inline: GCC left it out of line (two callers), a call per parcel and step.
inline void FixGasDrag::apply_force(const StepArrays& a, int i, double F[3]) {
  // F = K (u_g - u_p) with the parcel's current velocity: between refreshes only K and u_g are
  // frozen, so the drag still follows the parcel's acceleration step by step.
  double* c = a.row(i);
  const double* u_p = a.v + 3 * i;
  double* f = a.f + 3 * i;
  const double K = c[kCoefficient];
  for (int k = 0; k < 3; ++k) F[k] = K * (c[kUgx + k] - u_p[k]);
  for (int k = 0; k < 3; ++k) {
    c[kFx + k] = F[k];
    f[k] += F[k];
  }
}

void FixGasDrag::evaluate_fresh(const int* index, int n, const BlockGas& gas) {
  refresh_block(index, n, gas);
  const StepArrays a = step_arrays();
  double F[3];
  for (int j = 0; j < n; ++j) apply_force(a, index[j], F);
}

void FixGasDrag::begin_step() {
  if (refreshing()) last_refresh_step_ = update->ntimestep;
}

void FixGasDrag::step_block(int first, int last) {
  const StepArrays a = arrays();  // local: no reloads of its pointers after each store
  for (int i = first; i < last; ++i) {
    if (!a.in_group(i)) continue;
    double F[3];
    apply_force(a, i, F);
    accumulate_force(a.exchange(i), a.nz(i), F[0], F[1], F[2], a.v + 3 * i);
  }
}

bool FixGasDrag::refreshed_this_step() const { return last_refresh_step_ == update->ntimestep; }

double FixGasDrag::reynolds(int i) const { return reynolds_[i]; }

void FixGasDrag::record_instability(const int* index, int n, const double* K, const double* mass) {
  if (instability_.found) return;  // the first is where it started
  int worst = 0;
  for (int j = 1; j < n; ++j) {
    if (K[j] / mass[j] > K[worst] / mass[worst]) worst = j;
  }
  const int i = index[worst];
  const double number = update->dt * K[worst] / mass[worst];
  if (!warned_) {
    const std::string msg = label() + ": step " + std::to_string(update->ntimestep) + ", parcel " +
                            std::to_string(atom->tag[i]) +
                            ": dt K/m_p = " + message_number(number) +
                            " >= 2, the explicit drag is unstable (reduce the timestep)";
    // LIGGGHTS prints warnings on rank 0 only (its screen and log); the parcel may be elsewhere.
    if (comm->me == 0) {
      error->warning(FLERR, msg.c_str());
    } else {
      std::fprintf(stderr, "WARNING on proc %d: %s\n", comm->me, msg.c_str());
    }
    warned_ = true;
  }
  instability_ = {true,
                  number,
                  static_cast<long>(atom->tag[i]),
                  {atom->x[i][0], atom->x[i][1]},
                  static_cast<long long>(update->ntimestep)};
}

void FixGasDrag::refresh_block(const int* index, int n, const BlockGas& gas) {
  // The coefficient acts for the next L steps (L = N with `every N`), so it is evaluated at the
  // parcel velocity predicted for the middle of them, u_p + (L-1)/2 × (change of u_p per step
  // since the parcel's last refresh): freezing K then costs an error of second order in L dt, not
  // first. Not for parcels without an earlier refresh, nor in a gas field defined since (the
  // old change of u_p says nothing of the new gas); at L = 1 there is nothing to predict.
  const bool predicting = every() > 1;
  const double half_interval = (refresh_interval() - 1) / 2.0;
  const double now = static_cast<double>(update->ntimestep);
  // Structure of arrays over the block: the gather and scatter loops move the data, the loops in
  // between are branch-free arithmetic on contiguous arrays, which GCC vectorises (sqrt and the
  // divisions eight at a time with AVX-512); Φ's table look-ups stay scalar.
  double slip[3][kBlock], rho[kBlock], mu[kBlock], sound_speed[kBlock], alpha[kBlock],
      diameter[kBlock], mass[kBlock];
  double** v = atom->v;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  if (reynolds_.size() < static_cast<std::size_t>(atom->nlocal)) reynolds_.resize(atom->nmax);
  for (int j = 0; j < n; ++j) {
    const int i = index[j];
    const GasAtPoint& g = gas.at(i);
    double u_p[3] = {v[i][0], v[i][1], v[i][2]};
    if (predicting) {
      double* state = refresh_state(i);
      const double since = now - state[kRefreshedAt];  // steps
      if (since > 0.0 && evaluated(i) && !field_replaced()) {
        const double lead = half_interval / since;
        for (int k = 0; k < 3; ++k) u_p[k] += lead * (v[i][k] - state[kUpx + k]);
      }
      for (int k = 0; k < 3; ++k) state[kUpx + k] = v[i][k];
      state[kRefreshedAt] = now;
    }
    for (int k = 0; k < 3; ++k) slip[k][j] = g.u[k] - u_p[k];
    rho[j] = g.rho;
    mu[j] = g.mu;
    sound_speed[j] = g.sound_speed;
    alpha[j] = g.alpha_g;
    diameter[j] = 2.0 * radius[i];
    mass[j] = rmass[i];
  }
  double Re[kBlock], M[kBlock], Phi[kBlock], K[kBlock];
  for (int j = 0; j < n; ++j) {
    const double speed =
        std::sqrt(slip[0][j] * slip[0][j] + slip[1][j] * slip[1][j] + slip[2][j] * slip[2][j]);
    Re[j] = models::reynolds_number(rho[j], speed, diameter[j], mu[j]);
    M[j] = models::mach_number(speed, sound_speed[j]);
  }
  // Φ from the table (tabulated_models.h): the exact Φ costs a log and up to eight exp.
  phi_table_->evaluate(law_, n, Re, M, Phi);
  const double cap = phi_cap_, dt = update->dt;
  int beyond_limit = 0;
  for (int j = 0; j < n; ++j) {
    K[j] = models::drag_coefficient(mu[j], diameter[j], Phi[j],
                                    models::volume_fraction_correction(alpha[j], cap));
    beyond_limit |= dt * K[j] >= kStabilityLimit * mass[j];
  }
  require_finite("drag coefficient K", index, n, K);
  if (beyond_limit) record_instability(index, n, K, mass);
  for (int j = 0; j < n; ++j) {
    double* c = current_row(index[j]);
    c[kRe] = Re[j];
    reynolds_[index[j]] = Re[j];
    c[kMach] = M[j];
    c[kCoefficient] = K[j];
    for (int k = 0; k < 3; ++k) c[kUgx + k] = gas.at(index[j]).u[k];
  }
}

}  // namespace cfddem
