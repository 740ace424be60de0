#include "liggghts_fixes/fix_gas_pressure_gradient.h"

#include <string>

// clang-format off
#include "atom.h"
#include "error.h"
// clang-format on

#include "liggghts_fixes/fix_args.h"
#include "liggghts_fixes/fix_gas_field.h"
#include "liggghts_fixes/models/sphere.h"

namespace cfddem {

FixGasPressureGradient::FixGasPressureGradient(LAMMPS_NS::LAMMPS* instance, int narg, char** arg)
    : FixGasExchange(instance, narg, arg, {"Fx", "Fy", "Fz"}, {"Fx", "Fy", "Fz", "W"}) {
  KeywordsSeen given;
  for (int iarg = kFirstKeyword; iarg < narg;) {
    given.require_first(error, this, arg[iarg]);
    const int used = parse_refresh_keyword(narg, arg, iarg);
    if (used == 0) reject_unknown_keyword(arg[iarg], "");
    iarg += used;
  }
}

void FixGasPressureGradient::setup(int /*vflag*/) {
  check_sphere_masses();
  set_up_parcels(true);  // as gas/drag; here it only matters after the field changed
}

void FixGasPressureGradient::step_block(int first, int last) {
  const StepArrays a = arrays();  // local: no reloads of its pointers after each store
  for (int i = first; i < last; ++i) {
    if (!a.in_group(i)) continue;
    const double* c = a.row(i);
    const double Fx = c[kFx], Fy = c[kFy], Fz = c[kFz];
    double* f = a.f + 3 * i;
    f[0] += Fx;
    f[1] += Fy;
    f[2] += Fz;
    accumulate_force(a.exchange(i), a.nz(i), Fx, Fy, Fz, a.v + 3 * i);
  }
}

void FixGasPressureGradient::evaluate_fresh(const int* index, int n, const BlockGas& gas) {
  refresh_block(index, n, gas);
  const StepArrays a = step_arrays();
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) a.f[3 * index[j] + k] += a.row(index[j])[kFx + k];
  }
}

void FixGasPressureGradient::refresh_block(const int* index, int n, const BlockGas& gas) {
  for (int j = 0; j < n; ++j) {
    const int i = index[j];
    const double volume = models::sphere_volume(atom->radius[i]);  // also in a 2-D run
    double* c = current_row(i);
    for (int k = 0; k < 3; ++k) c[kFx + k] = -volume * gas.at(i).grad_p[k];
  }
}

}  // namespace cfddem
