#include "driver/run_settings.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cfd/format.hpp"

namespace driver {

void reject_too_many_files(const cfd::CaseFile& file, const std::string& key, double interval,
                           double t_end, double max_files) {
  if (interval > 0.0 && t_end / interval > max_files)
    file.fail(key, "would write t_end / interval = " + cfd::format_number(t_end / interval) +
                       " files, more than the limit of " + cfd::format_number(max_files));
}

RunSettings read_run_settings(const cfd::CaseFile& file, const std::string& out_override,
                              double t_impact, const cfd::Grid& grid) {
  RunSettings settings;
  settings.t_impact = t_impact;
  auto require_impact = [&](const std::string& key) {
    if (t_impact < 0.0)
      file.fail(key, "needs an initial shock with initial.impact_x (to define t_impact)");
  };
  if (file.has("time.t_end") == file.has("time.t_end_after_impact"))
    file.fail("time.t_end", "give exactly one of time.t_end and time.t_end_after_impact");
  if (file.has("time.t_end")) {
    settings.t_end = file.get_positive("time.t_end");
  } else {
    require_impact("time.t_end_after_impact");
    settings.t_end = t_impact + file.get_positive("time.t_end_after_impact");
  }
  settings.max_steps = file.get_int("time.max_steps", 0);
  if (settings.max_steps < 0) file.fail("time.max_steps", "must be >= 0 (0 = no limit)");

  std::string stem = file.name();
  stem = stem.substr(stem.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  settings.output_dir = file.get_plain_string("output.dir", "results/" + stem);
  if (settings.output_dir.empty()) file.fail("output.dir", "must not be empty");
  if (!out_override.empty()) settings.output_dir = out_override;
  settings.probe_interval = file.get_double("output.probe_interval", 0.0);
  settings.field_interval = file.get_double("output.field_interval", 0.0);
  settings.progress_interval = file.get_double("output.progress_interval", 5.0);
  if (settings.probe_interval < 0.0) file.fail("output.probe_interval", "must be >= 0");
  if (settings.field_interval < 0.0) file.fail("output.field_interval", "must be >= 0");
  if (!(settings.progress_interval > 0.0)) file.fail("output.progress_interval", "must be > 0");
  // Every snapshot is a file and the XDMF index is rewritten after each (its cost grows with the
  // square of their number): more than 1000 is a typo (a unit too small), not a choice.
  reject_too_many_files(file, "output.field_interval", settings.field_interval, settings.t_end,
                        1000.0);

  if (file.has("output.field_times_after_impact")) {
    require_impact("output.field_times_after_impact");
    for (double t : file.get_double_array("output.field_times_after_impact")) {
      if (!(std::isfinite(t) && t_impact + t >= 0.0))
        file.fail("output.field_times_after_impact",
                  "each time must be finite and not before the start of the run (t_impact + t >= "
                  "0, t_impact = " +
                      cfd::format_number(t_impact) + " s), got " + cfd::format_number(t));
      settings.field_times.push_back(t_impact + t);
    }
    std::sort(settings.field_times.begin(), settings.field_times.end());
    // Times after the end were dropped without a word (a t_end shortened with --set).
    const long late = std::count_if(settings.field_times.begin(), settings.field_times.end(),
                                    [&](double t) { return t > settings.t_end * (1.0 + 1e-12); });
    if (late > 0)
      settings.warnings.push_back(
          file.name() + ": key 'output.field_times_after_impact': " + std::to_string(late) +
          " of the times lie after the end of the run (t_impact + t > t_end = " +
          cfd::format_number(settings.t_end) + " s): no snapshot there");
  }
  if (file.has("output.row_history_y")) {
    settings.row_history_y = file.get_double("output.row_history_y");
    if (!(settings.row_history_y >= grid.y_min && settings.row_history_y <= grid.y_max))
      file.fail("output.row_history_y", "lies outside the domain's y range [" +
                                            cfd::format_number(grid.y_min) + ", " +
                                            cfd::format_number(grid.y_max) + "]");
    settings.row_history_interval = file.get_double("output.row_history_interval", 0.0);
    if (settings.row_history_interval < 0.0)
      file.fail("output.row_history_interval", "must be >= 0");
  }

  for (const auto& name : file.table_keys("probes")) {
    // The name heads probes.csv's columns and is read back as a dotted key (where '[' starts an
    // array index: "a[0]" was reported missing).
    if (name.empty() || name.find_first_of(".[],\"") != std::string::npos ||
        cfd::has_control_character(name))
      file.fail("probes", "probe name '" + name +
                              "': a name must be non-empty, without '.', '[', ']', ',', '\"' or "
                              "control characters (it heads columns of probes.csv)");
    const std::string key = "probes." + name;
    const std::vector<double> point = file.get_double_array(key);
    if (point.size() != 2) file.fail(key, "expected [x, y]");
    if (!(point[0] >= grid.x_min && point[0] <= grid.x_max && point[1] >= grid.y_min &&
          point[1] <= grid.y_max))
      file.fail(key, "lies outside the domain [" + cfd::format_number(grid.x_min) + ", " +
                         cfd::format_number(grid.x_max) + "] x [" + cfd::format_number(grid.y_min) +
                         ", " + cfd::format_number(grid.y_max) + "]");
    settings.probes.push_back(cfd::Probe{name, point[0], point[1]});
  }
  return settings;
}

}  // namespace driver
