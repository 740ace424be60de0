#pragma once
// What a run does besides solving: how long, what it writes and where ([time], [output], [probes]).

#include <string>
#include <vector>

#include "cfd/case_file.hpp"
#include "cfd/output.hpp"

namespace driver {

struct RunSettings {
  double t_end = 0.0;
  long max_steps = 0;  // 0 = no limit
  std::string output_dir;
  double probe_interval = 0.0;     // simulated seconds between probe lines; 0 = every step
  double field_interval = 0.0;     // simulated seconds between field snapshots; 0 = start and end
  double progress_interval = 5.0;  // wall seconds between progress lines
  std::vector<cfd::Probe> probes;
  std::vector<double> field_times;     // extra snapshot times (absolute), sorted
  double row_history_y = 0.0;          // pressure along the row of cells at this y ...
  double row_history_interval = -1.0;  // ... every this many seconds (< 0: off; 0: every step)
  double t_impact = -1.0;              // from the case, < 0 if none
  std::vector<std::string> warnings;   // about these settings (printed by main)
  // What the run was made from, for summary.json (set by main): the code's version (git describe
  // at build time), the case file's absolute path and the --set assignments in their order.
  std::string code_version, case_file;
  std::vector<std::string> overrides;
};

/// An output `interval` (of `key`) that would write more than `max_files` files (snapshots,
/// dumps) over `t_end` is an error naming the key and the count.
void reject_too_many_files(const cfd::CaseFile& file, const std::string& key, double interval,
                           double t_end, double max_files);

/// Reads [time], [output] and [probes]; `out_override` (from --out) wins over output.dir.
/// t_impact (< 0 if none) gives meaning to the *_after_impact keys; probes and the history row
/// must lie in `grid`.
RunSettings read_run_settings(const cfd::CaseFile& file, const std::string& out_override,
                              double t_impact, const cfd::Grid& grid);

}  // namespace driver
