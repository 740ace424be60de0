#include "coupling/dem_settings.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace coupling {

namespace {

// A character of a LIGGGHTS variable name: letters, digits and underscores.
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// The script without its comments: as LIGGGHTS reads it, a '#' outside quotes ends the line.
std::string without_comments(const std::string& text) {
  std::string kept;
  kept.reserve(text.size());
  char quote = 0;  // the open quote, if any
  bool comment = false;
  for (const char c : text) {
    if (c == '\n') {
      kept += c;
      quote = 0, comment = false;
      continue;
    }
    if (comment) continue;
    if (quote == 0 && c == '#') {
      comment = true;
      continue;
    }
    if (c == '"' || c == '\'') quote = quote == 0 ? c : (quote == c ? 0 : quote);
    kept += c;
  }
  return kept;
}

// Whether a LIGGGHTS script (or a file it reads on with `include` or `jump`) refers to variable
// `name` (${name}, v_name, or $n for a one-letter name) outside comments; true also when such a
// file cannot be followed (its name has a variable, it cannot be opened), so as not to guess.
// `seen`: the files read so far (scripts may read each other).
bool script_refers_to(const std::string& script, const std::string& name,
                      std::set<std::string>& seen) {
  if (!seen.insert(script).second) return false;
  // Not read whole as it comes: an `include /dev/zero` ate the memory, a FIFO hung.
  const std::string body = without_comments(cfd::read_input_file(script, "LIGGGHTS script"));
  // `form` followed by a character that cannot continue a name (${name} ends by itself).
  const auto refers = [&](const std::string& form) {
    for (size_t at = body.find(form); at != std::string::npos; at = body.find(form, at + 1)) {
      const size_t end = at + form.size();
      if (form.back() == '}' || end == body.size() || !is_name_char(body[end])) return true;
    }
    return false;
  };
  if (refers("${" + name + "}") || refers("v_" + name) || (name.size() == 1 && refers("$" + name)))
    return true;
  std::istringstream lines(body);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string command, other;
    if (!(words >> command >> other) || (command != "include" && command != "jump") ||
        other == "SELF")
      continue;
    std::error_code missing;
    if (other.find('$') != std::string::npos || !std::filesystem::exists(other, missing))
      return true;
    if (script_refers_to(other, name, seen)) return true;
  }
  return false;
}

}  // namespace

bool read_dem_settings(const cfd::CaseFile& file, DemSettings& settings) {
  if (!file.has("dem")) return false;
  const std::string script = file.get_plain_string("dem.script");
  settings.script =
      (!script.empty() && script[0] == '/') ? script : file.directory() + "/" + script;
  // The overload with an error code: a name too long or a symbolic-link loop threw a bare
  // "filesystem error".
  std::error_code error;
  if (!std::filesystem::is_regular_file(settings.script, error) || !std::ifstream(settings.script))
    file.fail("dem.script", "cannot open LIGGGHTS script '" + settings.script + "'" +
                                (error ? " (" + error.message() + ")" : ""));
  settings.interpolation =
      file.get_choice("dem.interpolation", {"triangle", "cell"}, "triangle") == "cell"
          ? Interpolation::cell
          : Interpolation::triangle;
  // The cell stencil's interpolant is piecewise constant: its gradient is the central one.
  const bool cell = settings.interpolation == Interpolation::cell;
  const std::string grad_p =
      file.get_choice("dem.grad_p", {"interpolant", "central"}, cell ? "central" : "interpolant");
  if (cell && grad_p == "interpolant")
    file.fail("dem.grad_p",
              "'interpolant' needs dem.interpolation = \"triangle\" (the cell stencil's "
              "interpolant is piecewise constant; it takes 'central')");
  settings.grad_p = grad_p == "central" ? PressureGradient::central : PressureGradient::interpolant;
  settings.two_way = file.get_bool("dem.two_way", true);
  settings.alpha_g_feedback = file.get_bool("dem.alpha_g_feedback", true);
  settings.deposit_pressure_gradient =
      file.get_choice("dem.pressure_gradient_reaction", {"alpha_g_term", "deposited"},
                      "alpha_g_term") == "deposited";
  settings.alpha_g_min = file.get_double("dem.alpha_g_min", settings.alpha_g_min);
  if (!(settings.alpha_g_min > 0.0 && settings.alpha_g_min < 1.0))
    file.fail("dem.alpha_g_min", "must be in (0, 1)");
  settings.particle_interval = file.get_double("dem.particle_interval", 0.0);
  settings.dump_interval = file.get_double("dem.dump_interval", 0.0);
  if (settings.particle_interval < 0.0) file.fail("dem.particle_interval", "must be >= 0");
  if (settings.dump_interval < 0.0) file.fail("dem.dump_interval", "must be >= 0");
  // Numbers and strings alike reach the script as text, as on LIGGGHTS' command line.
  for (const auto& name : file.table_keys("dem.variables")) {
    // LIGGGHTS' own rule; a '.' or '[' would also be read as part of the key ("missing").
    const bool plain_name = !name.empty() && std::all_of(name.begin(), name.end(), is_name_char);
    if (!plain_name)
      file.fail("dem.variables", "variable name '" + name +
                                     "': a LIGGGHTS variable name is letters, digits and "
                                     "underscores");
    settings.variables[name] = file.get_scalar_text("dem.variables." + name);
    file.reject_control_characters("dem.variables." + name, settings.variables[name]);
    // LIGGGHTS accepts any -var; a misspelt name would leave the script's default in force.
    std::set<std::string> seen;
    bool used = false;
    try {
      used = script_refers_to(settings.script, name, seen);
    } catch (const cfd::CaseError& unreadable) {
      file.fail("dem.script", std::string("reading the LIGGGHTS script '") + settings.script +
                                  "' and the files it includes for dem.variables." + name + ": " +
                                  unreadable.what());
    }
    if (!used)
      file.fail("dem.variables." + name, "the LIGGGHTS script '" + settings.script +
                                             "' never uses variable '" + name + "' (no ${" + name +
                                             "} or v_" + name + " in it)");
  }
  return true;
}

}  // namespace coupling
