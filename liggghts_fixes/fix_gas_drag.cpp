#include "liggghts_fixes/fix_gas_drag.h"

#include <string>

// clang-format off
#include "atom.h"
#include "error.h"
#include "update.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"
#include "liggghts_fixes/fix_gas_field.h"

namespace cfddem {

namespace {
// Current (per-real-particle) columns of the per-atom array.
enum Column { kFx, kFy, kFz, kRe, kMach, kCoefficient, kUgx, kUgy, kUgz };
}  // namespace

FixGasDrag::FixGasDrag(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixGasExchange(instance, narg, arg, {"Fx", "Fy", "Fz", "Re", "M", "K", "ugx", "ugy", "ugz"},
                     {"Fx", "Fy", "Fz", "W"}) {
  for (int iarg = first_keyword_; iarg < narg;) {
    if (const int used = parse_every_keyword(narg, arg, iarg)) {
      iarg += used;
      continue;
    }
    const std::string key = arg[iarg];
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
    } else if (key == "volume_fraction") {
      if (value == "off") {
        phi_cap_ = -1.0;
      } else if (value != "on") {
        const std::string msg = "keyword 'volume_fraction' expects on or off, got '" + value + "'";
        error->fix_error(FLERR, this, msg.c_str());
      }
    } else {
      const std::string msg = "unknown keyword '" + key + "'";
      error->fix_error(FLERR, this, msg.c_str());
    }
    iarg += 2;
  }
}

void FixGasDrag::setup(int /*vflag*/) {
  check_sphere_masses();
  reapply_or_evaluate_forces();
}

void FixGasDrag::evaluate_fresh_force(int i, const GasAtPoint& gas) {
  refresh_coefficient(i, gas);
  apply_force(i);
}

void FixGasDrag::post_force(int /*vflag*/) {
  if (refresh_due()) last_refresh_step_ = update->ntimestep;
  for_each_parcel([this](int i, const GasAtPoint& gas) { refresh_coefficient(i, gas); },
                  [this](int i, double nz) {
                    apply_force(i);
                    accumulate_force(i, nz, current_row(i));
                  });
}

bool FixGasDrag::refreshed_this_step() const { return last_refresh_step_ == update->ntimestep; }

double FixGasDrag::reynolds(int i) const { return array_atom[i][kRe]; }

// inline: called per parcel and refresh from the post_force loop, where the call itself cost
// about a tenth of the refresh.
inline void FixGasDrag::refresh_coefficient(int i, const GasAtPoint& gas) {
  models::DragInput in;
  in.rho_g = gas.rho;
  in.mu_g = gas.mu;
  in.sound_speed = gas.sound_speed;
  in.alpha_g = gas.alpha_g;
  in.diameter = 2.0 * atom->radius[i];
  const double* vi = atom->v[i];
  for (int k = 0; k < 3; ++k) in.u_rel[k] = gas.u[k] - vi[k];
  // Φ from the table (tabulated_models.h): the exact Φ costs a log and up to eight exp.
  const models::DragResult r = models::drag_force_with(
      in, phi_cap_, [this](double Re, double M) { return (*phi_table_)(law_, Re, M); });

  double* c = current_row(i);
  c[kRe] = r.Re;
  c[kMach] = r.M;
  c[kCoefficient] = r.coefficient;
  c[kUgx] = gas.u[0];
  c[kUgy] = gas.u[1];
  c[kUgz] = gas.u[2];
  mark_evaluated(i);
}

void FixGasDrag::apply_force(int i) {
  // F = K (u_g - u_p) with the parcel's current velocity: between refreshes only K and u_g are
  // frozen, so the drag still follows the parcel's acceleration step by step.
  double* c = current_row(i);
  const double* vi = atom->v[i];
  double* fi = atom->f[i];
  for (int k = 0; k < 3; ++k) {
    c[kFx + k] = c[kCoefficient] * (c[kUgx + k] - vi[k]);
    fi[k] += c[kFx + k];
  }
}

}  // namespace cfddem
