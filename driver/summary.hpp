#pragma once
// summary.json: a flat, ordered JSON object of what a run did (docs/outputs.md lists the keys).

#include <string>
#include <utility>
#include <vector>

namespace driver {

class JsonSummary {
 public:
  void add(const std::string& key, double value);
  void add(const std::string& key, long value);
  void add(const std::string& key, const std::string& value);
  /// A nested object of numbers, e.g. the wall-time split.
  void add(const std::string& key, const std::vector<std::pair<std::string, double>>& object);
  /// An array of strings, e.g. the warnings.
  void add_strings(const std::string& key, const std::vector<std::string>& strings);
  void write(const std::string& path) const;

 private:
  std::vector<std::pair<std::string, std::string>> entries_;  // key, JSON text of the value
};

}  // namespace driver
