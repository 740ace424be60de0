#pragma once
// A TOML case file that knows which keys were read, so that a misspelt or unknown key is an error
// instead of being silently ignored. Every error names the file and the dotted key.

#include <toml++/toml.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfd {

/// Any problem with the user's input: the message names the file and the key.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The text of input file `path` (`what` names its kind in messages: "case file"), at most
/// 16 MiB; a CaseError naming the path if it is not a regular file or cannot be read.
std::string read_input_file(const std::string& path, const std::string& what);

/// Whether `text` holds a control character (NUL, newline, tab, ...; iscntrl).
bool has_control_character(const std::string& text);

class CaseFile {
 public:
  /// Parses `path`; throws CaseError on a missing file or a TOML syntax error (with line/column).
  explicit CaseFile(const std::string& path);
  /// For tests and programmatic cases: parses TOML text, `name` is used in messages.
  static CaseFile from_string(const std::string& toml_text, const std::string& name);

  /// Applies `--set key=value`: `value` is read as a TOML value (number, string, array, ...);
  /// a bare word that is not valid TOML is taken as a string.
  void set_override(const std::string& assignment);

  const std::string& name() const { return name_; }
  /// Directory of the case file, for resolving relative paths inside it.
  std::string directory() const;

  bool has(const std::string& key) const;
  double get_double(const std::string& key) const;
  double get_double(const std::string& key, double fallback) const;
  long get_int(const std::string& key) const;
  long get_int(const std::string& key, long fallback) const;
  std::string get_string(const std::string& key) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  /// A string without control characters: for paths and text passed on to C APIs, where a NUL
  /// (\u0000) would cut it short.
  std::string get_plain_string(const std::string& key) const;
  std::string get_plain_string(const std::string& key, const std::string& fallback) const;
  /// Fails naming `key` if `text` (its value) has a control character.
  void reject_control_characters(const std::string& key, const std::string& text) const;
  bool get_bool(const std::string& key, bool fallback) const;
  /// A string, integer or float value as text (numbers with full precision), e.g. to pass on.
  std::string get_scalar_text(const std::string& key) const;
  std::vector<double> get_double_array(const std::string& key) const;

  /// Names of the entries of table `key` (empty if absent); e.g. the probe names.
  std::vector<std::string> table_keys(const std::string& key) const;
  /// Number of tables in the array-of-tables `key` (`[[porosity]]`), 0 if absent.
  size_t array_size(const std::string& key) const;

  /// Convenience checks that throw a CaseError naming the key.
  double get_positive(const std::string& key) const;
  double get_positive(const std::string& key, double fallback) const;
  /// `value` must be one of `allowed`.
  std::string get_choice(const std::string& key, const std::vector<std::string>& allowed,
                         const std::string& fallback) const;

  /// Throws a CaseError naming the first key present in the file that no one read.
  void reject_unused_keys() const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  CaseFile(toml::table table, std::string name);
  /// A table written as a plain value (`gas = "thermally_perfect"`, `--set boundary.x_max=wall`)
  /// would read as absent, its keys taking their defaults: an error naming it instead.
  void reject_plain_value_parents(const std::string& key) const;
  const toml::node* find(const std::string& key) const;
  const toml::node& require(const std::string& key) const;
  void collect_unused(const toml::node& node, const std::string& prefix,
                      std::vector<std::string>& unused) const;

  toml::table root_;
  std::string name_;
  mutable std::set<std::string> used_;
  std::map<std::string, std::string> overrides_;  // key -> its --set assignment
};

}  // namespace cfd
