#pragma once
// What a run does besides solving: how long, what it writes and where ([time], [output], [probes]).

#include <string>
#include <vector>

#include "cfd/case_file.hpp"
#include "cfd/output.hpp"

namespace driver {

struct RunSettings {
  double t_end = 0.0;
  long max_steps = 0;             // 0 = no limit
  std::string output_dir;
  double probe_interval = 0.0;    // simulated seconds between probe lines; 0 = every step
  double field_interval = 0.0;    // simulated seconds between field snapshots; 0 = start and end
  double progress_interval = 5.0; // wall seconds between progress lines
  std::vector<cfd::Probe> probes;
};

/// Reads [time], [output] and [probes]; `out_override` (from --out) wins over output.dir.
RunSettings read_run_settings(const cfd::CaseFile& file, const std::string& out_override);

}  // namespace driver
