#include "driver/run_settings.hpp"

namespace driver {

RunSettings read_run_settings(const cfd::CaseFile& file, const std::string& out_override) {
  RunSettings settings;
  settings.t_end = file.get_positive("time.t_end");
  settings.max_steps = file.get_int("time.max_steps", 0);
  if (settings.max_steps < 0) file.fail("time.max_steps", "must be >= 0 (0 = no limit)");

  std::string stem = file.name();
  stem = stem.substr(stem.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  settings.output_dir = file.get_string("output.dir", "results/" + stem);
  if (!out_override.empty()) settings.output_dir = out_override;
  settings.probe_interval = file.get_double("output.probe_interval", 0.0);
  settings.field_interval = file.get_double("output.field_interval", 0.0);
  settings.progress_interval = file.get_double("output.progress_interval", 5.0);
  if (settings.probe_interval < 0.0) file.fail("output.probe_interval", "must be >= 0");
  if (settings.field_interval < 0.0) file.fail("output.field_interval", "must be >= 0");
  if (!(settings.progress_interval > 0.0)) file.fail("output.progress_interval", "must be > 0");

  for (const auto& name : file.table_keys("probes")) {
    const std::string key = "probes." + name;
    const std::vector<double> point = file.get_double_array(key);
    if (point.size() != 2) file.fail(key, "expected [x, y]");
    settings.probes.push_back(cfd::Probe{name, point[0], point[1]});
  }
  return settings;
}

}  // namespace driver
