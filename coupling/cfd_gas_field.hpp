#pragma once
// The gas solver seen through the particle fixes' GasField interface: the gas state at parcel
// positions, interpolated from the cell fields with the coupling's cell stencils, closed with the
// solver's gas model and the air transport properties.

#include "cfd/gas_solver.hpp"
#include "cfd/transport.hpp"
#include "coupling/cell_stencil.hpp"
#include "liggghts_fixes/gas_field.h"

namespace coupling {

class CfdGasField : public cfddem::GasField {
 public:
  /// alpha_g: the cell field (indexed like the solver's, ghosts filled) the parcels see as
  /// alpha_g; it must outlive this object.
  CfdGasField(const cfd::GasSolver& solver, Interpolation method, PressureGradient grad_p,
              const std::vector<double>& alpha_g)
      : solver_(solver), stencils_(solver, method, grad_p), alpha_g_(alpha_g) {}
  /// Points outside the domain across a non-periodic side are moved onto it (a parcel that has
  /// just left still sees the gas at the edge), those beyond a periodic side see the wrapped gas
  /// (StencilBuilder::onto_the_domain); a point beyond this rank's slab and halo is an error:
  /// std::runtime_error on one rank, a message and MPI_Abort on several (the others wait inside
  /// LIGGGHTS' step).
  void sample(int n, const double* x, cfddem::GasAtPoint* out) const override;
  const StencilBuilder& stencils() const { return stencils_; }
  /// Wall seconds spent in sample() (it runs inside LIGGGHTS' steps).
  double seconds() const { return seconds_; }

 private:
  const cfd::GasSolver& solver_;
  StencilBuilder stencils_;
  const std::vector<double>& alpha_g_;
  cfd::AirTransportTable transport_;
  mutable double seconds_ = 0.0;
};

}  // namespace coupling
