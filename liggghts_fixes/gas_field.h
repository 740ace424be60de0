// The gas as the particle fixes see it: the state at a point, sampled in batches.
//
// Plain C++ with no LIGGGHTS and no cfd/ types. The coupling implements GasField by interpolating
// the CFD fields and attaches it to a `gas/field/external` fix (see fix_gas_field.h); scripts that
// prescribe the gas use `gas/field/prescribed` instead. The force and heat fixes only ever read
// GasAtPoint values.
#pragma once

namespace cfddem {

// Gas quantities at one point (SI units).
struct GasAtPoint {
  double rho = 0.0;              // density [kg/m^3]
  double u[3] = {0, 0, 0};       // velocity [m/s]
  double p = 0.0;                // pressure [Pa]
  double grad_p[3] = {0, 0, 0};  // pressure gradient [Pa/m]
  double T = 0.0;                // temperature [K]
  double alpha_g = 1.0;          // gas volume fraction [-]
  double mu = 0.0;               // dynamic viscosity [Pa s]
  double kappa = 0.0;            // thermal conductivity [W/m/K]
  double sound_speed = 0.0;      // speed of sound [m/s]
  double cp = 0.0;               // specific heat at constant pressure [J/kg/K]; only read by
                                 // `gas/heat/gunn ... prandtl gas` (Pr = mu cp / kappa)
};

// A gas field that can be sampled at many points with one virtual call.
class GasField {
 public:
  virtual ~GasField() = default;

  // Fill out[i] with the gas state at x[3i], x[3i+1], x[3i+2] for 0 <= i < n. Called with the
  // positions of a block of the MPI rank's local parcels (`sample every_step`: at most 64 per
  // call, once per DEM step for fixes that share a pass) or of all of them (`sample on_update`,
  // run set-up); must not keep the pointers. In a 2-D run the z coordinate may be ignored.
  virtual void sample(int n, const double* x, GasAtPoint* out) const = 0;
};

}  // namespace cfddem
