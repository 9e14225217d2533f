#pragma once
// Configuration files (YAML or XML) read into one tree whose every node
// remembers its file and line, so that an error names the file, the key and
// the problem: "models/grasp_offset.yaml:4: key 'oMh.translation': expected 3
// numbers, got 2".
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace vsgrasp {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigNode {
 public:
  enum class Kind { Null, Scalar, Map, Sequence };

  Kind kind() const { return kind_; }
  bool is_map() const { return kind_ == Kind::Map; }
  bool is_sequence() const { return kind_ == Kind::Sequence; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  // Dotted path from the root, e.g. "tracker.klt.max_features".
  const std::string& path() const { return path_; }

  // Map access. child() throws ConfigError if the key is missing.
  bool has(const std::string& key) const;
  const ConfigNode& child(const std::string& key) const;
  std::vector<std::string> keys() const;  // in file order
  // Sequence access.
  std::size_t size() const { return items_.size(); }
  const ConfigNode& at(std::size_t i) const;

  // Scalar conversions; throw ConfigError naming file, line, key, problem.
  std::string as_string() const;
  double as_double() const;
  int as_int() const;
  bool as_bool() const;
  // A sequence of numbers, or a scalar of numbers separated by blanks or
  // commas (as XML files write them). n > 0 requires exactly n numbers.
  std::vector<double> as_doubles(std::size_t n = 0) const;

  // child(key).as_X(), and the fallback forms for optional keys.
  std::string get_string(const std::string& key) const { return child(key).as_string(); }
  double get_double(const std::string& key) const { return child(key).as_double(); }
  int get_int(const std::string& key) const { return child(key).as_int(); }
  bool get_bool(const std::string& key) const { return child(key).as_bool(); }
  std::vector<double> get_doubles(const std::string& key, std::size_t n = 0) const {
    return child(key).as_doubles(n);
  }
  std::string get_string(const std::string& key, const std::string& fallback) const;
  double get_double(const std::string& key, double fallback) const;
  int get_int(const std::string& key, int fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;

  // "file:line: key 'path': what"
  [[noreturn]] void fail(const std::string& what) const;

  // Builders used by the parsers.
  static std::shared_ptr<ConfigNode> make(Kind kind, std::string file, int line, std::string path);
  void set_scalar(std::string value) { scalar_ = std::move(value); }
  void add_child(const std::string& key, std::shared_ptr<ConfigNode> node);
  void add_item(std::shared_ptr<ConfigNode> node) { items_.push_back(std::move(node)); }
  void set_kind(Kind k) { kind_ = k; }

 private:
  Kind kind_ = Kind::Null;
  std::string file_;
  int line_ = 0;
  std::string path_;
  std::string scalar_;
  std::vector<std::pair<std::string, std::shared_ptr<ConfigNode>>> children_;
  std::vector<std::shared_ptr<ConfigNode>> items_;
};

// Loads by extension: .yaml / .yml (yaml-cpp) or .xml (tinyxml2; elements
// become keys, repeated elements a sequence, attributes keys too). A missing
// or unreadable file, or a syntax error, throws ConfigError with file and line.
std::shared_ptr<const ConfigNode> load_config(const std::string& path);
std::shared_ptr<const ConfigNode> parse_yaml(const std::string& text, const std::string& name);
std::shared_ptr<const ConfigNode> parse_xml(const std::string& text, const std::string& name);

}  // namespace vsgrasp
