#pragma once
// One run of a case: set-up, time loop, outputs. With a DemCoupling the step is the coupled one
// of coupling/dem_coupling.hpp (DEM sub-cycle, deposit, gas step); without, a plain gas step.

#include <mpi.h>

#include <memory>
#include <string>

#include "cfd/gas_case.hpp"
#include "coupling/dem_coupling.hpp"
#include "driver/run_settings.hpp"

namespace driver {

class Run {
 public:
  Run(const cfd::GasCase& gas_case, RunSettings settings, const coupling::DemSettings* dem,
      MPI_Comm comm);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;
  /// Runs to t_end; returns the failure message if the gas went unphysical (empty if not).
  std::string run();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace driver
