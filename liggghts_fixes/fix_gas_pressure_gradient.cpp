#include "liggghts_fixes/fix_gas_pressure_gradient.h"

#include <string>

// clang-format off
#include "atom.h"
#include "error.h"
// clang-format on

#include "liggghts_fixes/fix_gas_field.h"

namespace cfddem {

FixGasPressureGradient::FixGasPressureGradient(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixGasExchange(instance, narg, arg, {"Fx", "Fy", "Fz"}, {"Fx", "Fy", "Fz", "W"}) {
  for (int iarg = first_keyword_; iarg < narg;) {
    const int used = parse_every_keyword(narg, arg, iarg);
    if (used == 0) {
      const std::string msg = std::string("unknown keyword '") + arg[iarg] + "'";
      error->fix_error(FLERR, this, msg.c_str());
    }
    iarg += used;
  }
}

void FixGasPressureGradient::setup(int /*vflag*/) {
  check_sphere_masses();
  reapply_or_evaluate_forces();  // as gas/drag; here it only matters after the field changed
}

void FixGasPressureGradient::post_force(int /*vflag*/) {
  const StepArrays a = step_arrays();
  for_each_parcel(
      [this](const int* index, int n, const GasAtPoint* gas) { store_forces(index, n, gas); },
      [&a](int first, int last) {
        for (int i = first; i < last; ++i) {
          if (!a.in_group(i)) continue;
          const double* c = a.row(i);
          const double F[3] = {c[0], c[1], c[2]};
          double* f = a.f + 3 * i;
          for (int k = 0; k < 3; ++k) f[k] += F[k];
          accumulate_force(a.exchange(i), a.nz(i), F, a.v + 3 * i);
        }
      });
}

void FixGasPressureGradient::evaluate_fresh_forces(const int* index, int n, const GasAtPoint* gas) {
  store_forces(index, n, gas);
  const StepArrays a = step_arrays();
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) a.f[3 * index[j] + k] += a.row(index[j])[k];
  }
}

void FixGasPressureGradient::store_forces(const int* index, int n, const GasAtPoint* gas) {
  constexpr double kPi = 3.14159265358979323846;
  for (int j = 0; j < n; ++j) {
    const int i = index[j];
    const double r = atom->radius[i];
    const double volume = 4.0 / 3.0 * kPi * r * r * r;  // real sphere, also in a 2-D run
    double* c = current_row(i);
    for (int k = 0; k < 3; ++k) c[k] = -volume * gas[i].grad_p[k];
  }
}

}  // namespace cfddem
