#include "cfd/case_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cfd/format.hpp"

namespace cfd {

namespace {

// "an integer", "a float".
std::string with_article(const std::string& noun) {
  return (std::string("aeiou").find(noun.front()) != std::string::npos ? "an " : "a ") + noun;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    default:
      return "date/time";
  }
}

// Splits "a.b[2].c" style keys on '.' (array indices stay attached to their component).
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream stream(key);
  std::string part;
  while (std::getline(stream, part, '.')) parts.push_back(part);
  return parts;
}

toml::table parse_or_throw(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& error) {
    std::ostringstream message;
    message << name << ":" << error.source().begin.line << ":" << error.source().begin.column
            << ": TOML syntax error: " << error.description();
    throw CaseError(message.str());
  }
}

}  // namespace

CaseFile::CaseFile(toml::table table, std::string name)
    : root_(std::move(table)), name_(std::move(name)) {}

std::string read_input_file(const std::string& path, const std::string& what) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error) throw CaseError(path + ": cannot open " + what + " (" + error.message() + ")");
  if (std::filesystem::is_directory(status))
    throw CaseError(path + ": is a directory, not a " + what);
  // A FIFO blocked the open for ever, a device may never end.
  if (!std::filesystem::is_regular_file(status))
    throw CaseError(path + ": not a regular file, not a " + what);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw CaseError(path + ": cannot open " + what);
  // An input file is a few kB; /proc files look regular and may still be large or endless.
  constexpr size_t kMaxBytes = 16 << 20;
  std::string text;
  char chunk[1 << 16];
  while (file.read(chunk, sizeof chunk) || file.gcount() > 0) {
    text.append(chunk, static_cast<size_t>(file.gcount()));
    if (text.size() > kMaxBytes) throw CaseError(path + ": larger than 16 MiB, not a " + what);
  }
  // A failed read (/proc/self/mem: EIO) used to be taken as the end of an empty file.
  if (file.bad()) throw CaseError(path + ": cannot read " + what);
  return text;
}

CaseFile::CaseFile(const std::string& path) : name_(path) {
  root_ = parse_or_throw(read_input_file(path, "case file"), path);
}

CaseFile CaseFile::from_string(const std::string& toml_text, const std::string& name) {
  return CaseFile(parse_or_throw(toml_text, name), name);
}

std::string CaseFile::directory() const {
  const auto slash = name_.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : name_.substr(0, slash);
}

void CaseFile::set_override(const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw CaseError("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  if (key.find('[') != std::string::npos)  // would otherwise be silently ignored
    throw CaseError("--set " + assignment + ": an element of an array of tables cannot be set");
  // Empty parts would be dropped ("grid.nx." set grid.nx, "grid." replaced all of [grid]), and
  // lines after the first would be read as other keys and dropped.
  if (key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    throw CaseError("--set " + assignment + ": key '" + key + "' has an empty part");
  if (assignment.find_first_of("\n\r") != std::string::npos)
    throw CaseError("--set " + assignment + ": must be on one line");
  // The later value used to win without a word (as --out given twice, an error); so did a table
  // set whole after one of its keys ("grid.nx=40" then "grid={nx=41, ...}").
  if (const auto earlier = overrides_.find(key); earlier != overrides_.end())
    throw CaseError("command line: --set of key '" + key + "' given twice ('" + earlier->second +
                    "', '" + assignment + "')");
  const auto inside = [](const std::string& outer, const std::string& inner) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           inner[outer.size()] == '.';
  };
  for (const auto& [earlier_key, earlier] : overrides_)
    if (inside(earlier_key, key) || inside(key, earlier_key))
      throw CaseError("command line: --set of key '" + key + "' overlaps the --set of '" +
                      earlier_key + "' ('" + earlier + "', '" + assignment + "')");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);  // a bare word: take it as a string
  }
  const auto parts = split_key(key);
  toml::table* table = &root_;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    toml::node* child = table->get(parts[k]);
    if (child == nullptr) {
      table->insert_or_assign(parts[k], toml::table{});
      child = table->get(parts[k]);
    }
    if (!child->is_table()) {
      const bool array_of_tables = child->is_array_of_tables();
      throw CaseError(name_ + " (--set " + assignment + "): '" + parts[k] + "' is " +
                      (array_of_tables ? "an array of tables ([[" + parts[k] +
                                             "]]), whose entries --set cannot reach: edit them in "
                                             "the file"
                                       : with_article(type_name(*child)) + ", not a table"));
    }
    table = child->as_table();
  }
  table->insert_or_assign(parts.back(), *parsed.get("v"));
  overrides_[key] = assignment;
}

void CaseFile::reject_plain_value_parents(const std::string& key) const {
  const auto parts = split_key(key);
  std::string prefix;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    prefix = prefix.empty() ? parts[k] : prefix + "." + parts[k];
    const toml::node* parent = root_.at_path(prefix).node();
    if (parent != nullptr && !parent->is_table())
      fail(prefix, "expected a table ([" + prefix + "] ...), got " + type_name(*parent));
  }
}

const toml::node* CaseFile::find(const std::string& key) const {
  const toml::node* node = root_.at_path(key).node();
  if (node == nullptr) {
    reject_plain_value_parents(key);
    return nullptr;
  }
  // Mark the key and all its parents as read.
  std::string prefix;
  for (const auto& part : split_key(key)) {
    const std::string base = part.substr(0, part.find('['));  // "porosity[0]" -> "porosity"
    used_.insert(prefix.empty() ? base : prefix + "." + base);
    prefix = prefix.empty() ? part : prefix + "." + part;
    used_.insert(prefix);
  }
  return node;
}

namespace {
// Levenshtein distance (insertions, deletions, substitutions), for misspelling hints.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substituted = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substituted});
    }
  }
  return row[b.size()];
}

std::string lower_case(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The path of a key in `table` (prefix: its own path) that reads as `key` but for letter case.
std::string same_but_for_case(const toml::table& table, const std::string& prefix,
                              const std::string& key) {
  for (const auto& [name, value] : table) {
    const std::string own(name.str());
    std::string path = prefix.empty() ? own : prefix + "." + own;
    if (lower_case(path) == lower_case(key)) return path;
    if (const toml::table* inner = value.as_table();
        inner != nullptr && lower_case(key).rfind(lower_case(path) + ".", 0) == 0)
      if (std::string found = same_but_for_case(*inner, path, key); !found.empty()) return found;
  }
  return "";
}
}  // namespace

const toml::node& CaseFile::require(const std::string& key) const {
  const toml::node* node = find(key);
  if (node != nullptr) return *node;
  // A key of the same table one or two letters longer or shorter is likely the one meant (one of
  // the same length is as likely another valid key: x_max for x_min, ny for nx).
  const size_t dot = key.rfind('.');
  const std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = key.substr(dot == std::string::npos ? 0 : dot + 1);
  const toml::table* siblings = table.empty() ? &root_ : root_.at_path(table).as_table();
  std::string hint;
  if (siblings != nullptr)
    for (const auto& [sibling, value] : *siblings) {
      const std::string other(sibling.str());
      if (other.size() != name.size() && edit_distance(other, name) <= 2)
        hint += (hint.empty() ? "; the file has '" : "', '") +
                (table.empty() ? other : table + "." + other);
    }
  if (hint.empty()) {  // [DEM] for [dem]: TOML keys are case-sensitive
    const std::string other = same_but_for_case(root_, "", key);
    if (!other.empty() && other != key)
      fail(key, "missing (required); the file has '" + other + "': keys are case-sensitive");
  }
  fail(key, "missing (required)" + (hint.empty() ? "" : hint + "': misspelt?"));
}

void CaseFile::fail(const std::string& key, const std::string& what) const {
  // A value that came from the command line is named with its --set, not blamed on the file:
  // the --set of this key, of a table holding it, or of a key inside it.
  const auto from_command_line = [&]() -> std::string {
    const auto within = [](const std::string& inner, const std::string& outer) {
      return inner == outer || inner.rfind(outer + ".", 0) == 0;
    };
    for (const auto& [set_key, assignment] : overrides_)
      if (within(key, set_key) || within(set_key, key)) return " (--set " + assignment + ")";
    return {};
  };
  throw CaseError(name_ + from_command_line() + ": key '" + key + "': " + what);
}

bool CaseFile::has(const std::string& key) const {
  // Asking for an optional key makes its table known, so that a misspelt sibling is reported by
  // its own name (not as an unknown table).
  reject_plain_value_parents(key);
  const auto parts = split_key(key);
  std::string prefix;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    prefix = prefix.empty() ? parts[k] : prefix + "." + parts[k];
    if (root_.at_path(prefix).node() != nullptr) used_.insert(prefix);
  }
  return root_.at_path(key).node() != nullptr;
}

namespace {
// A float or an integer (which a double may round) as a double; false for any other type.
bool as_number(const toml::node& node, double& number) {
  if (auto value = node.value_exact<double>()) {
    number = *value;
    return true;
  }
  if (auto value = node.value_exact<int64_t>()) {
    number = static_cast<double>(*value);
    return true;
  }
  return false;
}
}  // namespace

double CaseFile::get_double(const std::string& key) const {
  const toml::node& node = require(key);
  double value = 0.0;
  if (!as_number(node, value)) fail(key, "expected a number, got " + type_name(node));
  if (!std::isfinite(value)) fail(key, "must be a finite number");
  return value;
}

double CaseFile::get_double(const std::string& key, double fallback) const {
  return has(key) ? get_double(key) : fallback;
}

long CaseFile::get_int(const std::string& key) const {
  const toml::node& node = require(key);
  if (auto value = node.value_exact<int64_t>()) return static_cast<long>(*value);
  fail(key, "expected an integer, got " + type_name(node));
}

long CaseFile::get_int(const std::string& key, long fallback) const {
  return has(key) ? get_int(key) : fallback;
}

std::string CaseFile::get_string(const std::string& key) const {
  const toml::node& node = require(key);
  if (auto value = node.value_exact<std::string>()) return *value;
  fail(key, "expected a string, got " + type_name(node));
}

std::string CaseFile::get_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? get_string(key) : fallback;
}

namespace {
bool is_control(unsigned char c) { return std::iscntrl(c) != 0; }
}  // namespace

bool has_control_character(const std::string& text) {
  return std::any_of(text.begin(), text.end(), is_control);
}

void CaseFile::reject_control_characters(const std::string& key, const std::string& text) const {
  const auto at = std::find_if(text.begin(), text.end(), is_control);
  if (at != text.end())
    fail(key, format_text("contains the control character U+%04X (at position %zu): not allowed "
                          "in a path or a value passed on",
                          static_cast<unsigned>(static_cast<unsigned char>(*at)),
                          static_cast<size_t>(at - text.begin())));
}

std::string CaseFile::get_plain_string(const std::string& key) const {
  std::string text = get_string(key);
  reject_control_characters(key, text);
  return text;
}

std::string CaseFile::get_plain_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? get_plain_string(key) : fallback;
}

bool CaseFile::get_bool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const toml::node& node = require(key);
  if (auto value = node.value_exact<bool>()) return *value;
  fail(key, "expected true or false, got " + type_name(node));
}

std::string CaseFile::get_scalar_text(const std::string& key) const {
  const toml::node& node = require(key);
  if (auto text = node.value_exact<std::string>()) return *text;
  if (auto integer = node.value_exact<int64_t>()) return std::to_string(*integer);
  if (auto number = node.value_exact<double>()) {
    std::ostringstream text;
    text.precision(17);
    text << *number;
    return text.str();
  }
  fail(key, "expected a string or a number, got " + type_name(node));
}

std::vector<double> CaseFile::get_double_array(const std::string& key) const {
  const toml::node& node = require(key);
  const toml::array* array = node.as_array();
  if (array == nullptr) fail(key, "expected an array of numbers, got " + type_name(node));
  std::vector<double> values;
  for (const auto& element : *array) {
    // Integers as for a single number: toml++'s value<double>() refused one a double cannot
    // hold exactly (2^63 - 1) as "an element of type integer".
    double value = 0.0;
    if (!as_number(element, value))
      fail(key, "expected an array of numbers, found an element of type " + type_name(element) +
                    " (element " + std::to_string(values.size()) + ")");
    if (!std::isfinite(value))
      fail(key, "element " + std::to_string(values.size()) + " must be a finite number");
    values.push_back(value);
  }
  return values;
}

std::vector<std::string> CaseFile::table_keys(const std::string& key) const {
  std::vector<std::string> keys;
  const toml::node* node = find(key);
  if (node == nullptr) return keys;
  if (!node->is_table()) fail(key, "expected a table, got " + type_name(*node));
  for (const auto& entry : *node->as_table()) keys.emplace_back(entry.first.str());
  return keys;
}

size_t CaseFile::array_size(const std::string& key) const {
  const toml::node* node = find(key);
  if (node == nullptr) return 0;
  const toml::array* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables())
    fail(key, "expected an array of tables ([[" + key + "]]), got " + type_name(*node));
  return array->size();
}

double CaseFile::get_positive(const std::string& key) const {
  const double value = get_double(key);
  if (!(value > 0.0)) fail(key, "must be > 0, got " + format_number(value));
  return value;
}

double CaseFile::get_positive(const std::string& key, double fallback) const {
  return has(key) ? get_positive(key) : fallback;
}

std::string CaseFile::get_choice(const std::string& key, const std::vector<std::string>& allowed,
                                 const std::string& fallback) const {
  std::string value = get_string(key, fallback);
  for (const auto& option : allowed)
    if (value == option) return value;
  std::string list;
  for (const auto& option : allowed) list += (list.empty() ? "" : ", ") + option;
  fail(key, "unknown value '" + value + "' (expected one of: " + list + ")");
}

void CaseFile::collect_unused(const toml::node& node, const std::string& prefix,
                              std::vector<std::string>& unused) const {
  if (const toml::table* table = node.as_table()) {
    for (const auto& [name, child] : *table) {
      const std::string own(name.str());
      // A quoted key with a dot ("grid.nx" = 400) is one key of that name, which no dotted
      // path reaches: it matched the used path grid.nx and was silently ignored.
      if (own.find('.') != std::string::npos) {
        unused.push_back((prefix.empty() ? "" : prefix + ".") + "\"" + own + "\"");
        continue;
      }
      const std::string key = prefix.empty() ? own : prefix + "." + own;
      if (used_.count(key) == 0)
        unused.push_back(key);
      else
        collect_unused(child, key, unused);
    }
  } else if (const toml::array* array = node.as_array(); array && array->is_array_of_tables()) {
    for (size_t k = 0; k < array->size(); ++k)
      collect_unused(*array->get(k), prefix + "[" + std::to_string(k) + "]", unused);
  }
}

void CaseFile::reject_unused_keys() const {
  std::vector<std::string> unused;
  collect_unused(root_, "", unused);
  if (!unused.empty())
    throw CaseError(name_ + ": unknown key '" + unused.front() + "' (" +
                    (unused.front().find('"') != std::string::npos
                         ? "a quoted key with a dot is one key of that name, not a path: write "
                           "it unquoted"
                         : "misspelt, or not used by this kind of run") +
                    ")");
}

}  // namespace cfd
