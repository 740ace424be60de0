#include "coupling/cfd_gas_field.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "cfd/transport.hpp"

namespace coupling {

void CfdGasField::sample(int n, const double* x, cfddem::GasAtPoint* out) const {
  const double t0 = MPI_Wtime();
  std::visit(
      [&](const auto& gas) {
        CellStencil stencil;
        for (int k = 0; k < n; ++k) {
          const auto [px, py] = stencils_.onto_the_domain(x[3 * k], x[3 * k + 1]);
          if (!stencils_.build(px, py, stencil)) {
            std::ostringstream message;
            message << "parcel at (" << x[3 * k] << ", " << x[3 * k + 1]
                    << ") m is outside MPI rank " << solver_.rank()
                    << "'s gas slab and halo: the LIGGGHTS decomposition must"
                    << " match the gas slabs (use 'processors * 1 1' and the same x extent)";
            // Found on this rank alone, inside a LIGGGHTS step: with other ranks waiting in
            // LIGGGHTS' communication, an exception would leave them hanging, so stop them all.
            if (solver_.ranks() > 1) {
              std::fprintf(stderr, "cfddem: error: %s\n", message.str().c_str());
              MPI_Abort(solver_.comm(), 1);
            }
            throw std::runtime_error(message.str());
          }
          cfddem::GasAtPoint& g = out[k];
          g.rho = stencil.value(solver_.rho().data());
          g.u[0] = stencil.value(solver_.u().data());
          g.u[1] = stencil.value(solver_.v().data());
          g.u[2] = 0.0;
          g.p = stencil.value(solver_.p().data());
          stencil.gradient(solver_.p().data(), g.grad_p[0], g.grad_p[1]);
          g.grad_p[2] = 0.0;
          g.alpha_g = stencil.value(alpha_g_.data());
          // T from the interpolated rho and p keeps the gas equation of state exact at the parcel.
          g.T = cfd::temperature(gas, g.rho, g.p);
          const cfd::AirTransport transport = transport_(g.T);
          g.mu = transport.viscosity;
          g.kappa = transport.thermal_conductivity;
          g.sound_speed = gas.sound_speed(g.T);
          g.cp = gas.cp(g.T);
        }
      },
      solver_.gas());
  seconds_ += MPI_Wtime() - t0;
}

}  // namespace coupling
