#include "driver/summary.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace driver {

namespace {

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";  // JSON has no NaN/inf
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);  // round-trip precision
  return text;
}

std::string json_string(const std::string& value) {
  std::string quoted = "\"";
  for (const char ch : value) {
    switch (ch) {
      case '"':
        quoted += "\\\"";
        break;
      case '\\':
        quoted += "\\\\";
        break;
      case '\n':
        quoted += "\\n";
        break;
      case '\t':
        quoted += "\\t";
        break;
      case '\r':
        quoted += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {  // JSON forbids raw control characters
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(ch));
          quoted += escaped;
        } else {
          quoted += ch;
        }
    }
  }
  return quoted + "\"";
}

}  // namespace

void JsonSummary::add(const std::string& key, double value) {
  entries_.emplace_back(key, json_number(value));
}
void JsonSummary::add(const std::string& key, long value) {
  entries_.emplace_back(key, std::to_string(value));
}
void JsonSummary::add(const std::string& key, const std::string& value) {
  entries_.emplace_back(key, json_string(value));
}
void JsonSummary::add(const std::string& key,
                      const std::vector<std::pair<std::string, double>>& object) {
  std::string text = "{";
  for (size_t k = 0; k < object.size(); ++k)
    text += (k ? ", " : "") + json_string(object[k].first) + ": " + json_number(object[k].second);
  entries_.emplace_back(key, text + "}");
}

void JsonSummary::add_strings(const std::string& key, const std::vector<std::string>& strings) {
  std::string text = "[";
  for (size_t k = 0; k < strings.size(); ++k) text += (k ? ", " : "") + json_string(strings[k]);
  entries_.emplace_back(key, text + "]");
}

void JsonSummary::write(const std::string& path) const {
  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << "{\n";
  for (size_t k = 0; k < entries_.size(); ++k)
    file << "  " << json_string(entries_[k].first) << ": " << entries_[k].second
         << (k + 1 < entries_.size() ? ",\n" : "\n");
  file << "}\n";
}

}  // namespace driver
