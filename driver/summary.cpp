#include "driver/summary.hpp"

#include <cmath>
#include <cstddef>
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

// Length of the well-formed UTF-8 sequence at text[k] (Unicode 15, table 3-7), 0 if there is
// none: JSON text is UTF-8, and a path or --set value may hold any bytes.
size_t utf8_length(const std::string& text, size_t k) {
  const auto byte = [&](size_t j) { return static_cast<unsigned char>(text[j]); };
  const unsigned lead = byte(k);
  if (lead < 0x80) return 1;
  size_t length = 0;
  unsigned low = 0x80, high = 0xBF;  // the range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;   // no overlong forms
    if (lead == 0xED) high = 0x9F;  // no surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;  // nothing beyond U+10FFFF
  } else {
    return 0;
  }
  if (k + length > text.size() || byte(k + 1) < low || byte(k + 1) > high) return 0;
  for (size_t j = k + 2; j < k + length; ++j)
    if (byte(j) < 0x80 || byte(j) > 0xBF) return 0;
  return length;
}

std::string json_string(const std::string& value) {
  std::string quoted = "\"";
  for (size_t k = 0; k < value.size(); ++k) {
    const char ch = value[k];
    if (static_cast<unsigned char>(ch) >= 0x80) {
      const size_t length = utf8_length(value, k);
      if (length == 0) {
        quoted += "\\ufffd";  // a byte that is not UTF-8: the replacement character
      } else {
        quoted.append(value, k, length);
        k += length - 1;
      }
      continue;
    }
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
