#include "liggghts_fixes/fix_gas_field_prescribed.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

// clang-format off
#include "error.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"

namespace cfddem {

FixGasFieldPrescribed::FixGasFieldPrescribed(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixGasField(instance, narg, arg) {
  GasAtPoint s;
  double x_ref[3] = {0.0, 0.0, 0.0};
  // Negative = "not given": derived below from p, T, gamma and R.
  double rho = -1.0, mu = -1.0, kappa = -1.0, sound_speed = -1.0, cp = -1.0;
  double gamma = 1.4, R = 287.05;
  bool have_u = false, have_p = false, have_T = false;

  KeywordsSeen given;
  for (int iarg = 3; iarg < narg;) {
    given.require_first(error, this, arg[iarg]);
    const std::string key = arg[iarg];
    auto number = [&](int k) { return parse_number(error, this, key, arg[iarg + k]); };
    auto positive = [&](int k) { return parse_positive(error, this, key, arg[iarg + k]); };
    if (key == "u" || key == "grad_p" || key == "x_ref") {
      require_values(error, this, narg, arg, iarg, 3);
      double* target = key == "u" ? s.u : (key == "grad_p" ? s.grad_p : x_ref);
      for (int k = 0; k < 3; ++k) target[k] = number(k + 1);
      have_u = have_u || key == "u";
      iarg += 4;
      continue;
    }
    if (const int used = parse_nz_keyword(narg, arg, iarg)) {
      iarg += used;
      continue;
    }
    require_values(error, this, narg, arg, iarg, 1);
    if (key == "p") {
      s.p = positive(1);
      have_p = true;
    } else if (key == "T") {
      s.T = positive(1);
      have_T = true;
    } else if (key == "rho") {
      rho = positive(1);
    } else if (key == "alpha_g") {
      s.alpha_g = positive(1);
      if (s.alpha_g > 1.0) error->fix_error(FLERR, this, "keyword 'alpha_g' must be in (0, 1]");
    } else if (key == "mu") {
      mu = positive(1);
    } else if (key == "kappa") {
      kappa = positive(1);
    } else if (key == "sound_speed") {
      sound_speed = positive(1);
    } else if (key == "cp") {
      cp = positive(1);
    } else if (key == "gamma") {
      gamma = positive(1);
      if (gamma <= 1.0) error->fix_error(FLERR, this, "keyword 'gamma' must be > 1");
    } else if (key == "R") {
      R = positive(1);
    } else {
      reject_unknown_keyword(error, this, arg[iarg],
                             "u, p, T, grad_p, x_ref, rho, alpha_g, mu, kappa, sound_speed, cp, "
                             "gamma, R and nz");
    }
    iarg += 2;
  }
  if (!have_u || !have_p || !have_T) {
    error->fix_error(FLERR, this, "keywords 'u', 'p' and 'T' are required");
  }
  s.rho = rho > 0.0 ? rho : s.p / (R * s.T);
  s.mu = mu > 0.0 ? mu : models::sutherland_viscosity_air(s.T);
  s.kappa = kappa > 0.0 ? kappa : models::sutherland_conductivity_air(s.T);
  s.sound_speed = sound_speed > 0.0 ? sound_speed : std::sqrt(gamma * R * s.T);
  s.cp = cp > 0.0 ? cp : gamma * R / (gamma - 1.0);
  // Values derived from extreme ones (at T = 1e-300 K mu underflows to 0) would reach the parcels
  // as NaN.
  const std::pair<const char*, double> derived[] = {{"rho", s.rho},
                                                    {"mu", s.mu},
                                                    {"kappa", s.kappa},
                                                    {"sound_speed", s.sound_speed},
                                                    {"cp", s.cp}};
  for (const auto& [name, value] : derived) {
    if (!(value > 0.0 && std::isfinite(value))) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "the gas's %s (given, or derived from p, T and the gas constants) is %g, not "
                    "a finite number > 0",
                    name, value);
      error->fix_error(FLERR, this, text);
    }
  }

  prescribed_ = std::make_unique<models::PrescribedGasField>(s, x_ref);
  attach_owned(prescribed_.get());
}

}  // namespace cfddem
