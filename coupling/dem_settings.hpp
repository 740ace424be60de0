#pragma once
// The [dem] table of a case file: the LIGGGHTS script a coupled run drives and how it is coupled.

#include <map>
#include <string>

#include "cfd/case_file.hpp"
#include "coupling/cell_stencil.hpp"

namespace coupling {

struct DemSettings {
  std::string script;  // LIGGGHTS input, path resolved from the case file
  Interpolation interpolation = Interpolation::triangle;
  // The parcels' grad p (cell_stencil.hpp): which of momentum and work it closes exactly.
  PressureGradient grad_p = PressureGradient::interpolant;
  bool two_way = true;  // false: gas -> parcels only
  // false: the gas keeps alpha_g = 1 (parcels exchange momentum/energy only; their models still
  // see their volume fraction)
  bool alpha_g_feedback = true;
  // With alpha_g feedback, what stands in for the reaction of the parcels' pressure-gradient
  // force: the gas's alpha_g grad p term (the paper's eq. 2), or the force deposited like the
  // drag, with the share phi grad p of that term taken back out of the gas (docs/coupling.md).
  bool deposit_pressure_gradient = false;
  double alpha_g_min = 0.36;                     // close-packing floor of alpha_g (alpha_p <= 0.64)
  double particle_interval = 0.0;                // s between particles.csv lines; 0 = every step
  double dump_interval = 0.0;                    // s between LIGGGHTS parcel dumps; 0 = none
  std::map<std::string, std::string> variables;  // passed to the script as -var NAME VALUE
};

/// Reads [dem]; returns false if the case has none (a gas-only run).
bool read_dem_settings(const cfd::CaseFile& file, DemSettings& settings);

}  // namespace coupling
