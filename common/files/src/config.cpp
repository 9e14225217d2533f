#include "vsgrasp/files/config.hpp"

#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vsgrasp {

std::shared_ptr<ConfigNode> ConfigNode::make(Kind kind, std::string file, int line, std::string path) {
  auto n = std::make_shared<ConfigNode>();
  n->kind_ = kind;
  n->file_ = std::move(file);
  n->line_ = line;
  n->path_ = std::move(path);
  return n;
}

void ConfigNode::add_child(const std::string& key, std::shared_ptr<ConfigNode> node) {
  children_.emplace_back(key, std::move(node));
}

void ConfigNode::fail(const std::string& what) const {
  std::ostringstream os;
  os << file_;
  if (line_ > 0) os << ":" << line_;
  os << ": ";
  if (!path_.empty()) os << "key '" << path_ << "': ";
  os << what;
  throw ConfigError(os.str());
}

bool ConfigNode::has(const std::string& key) const {
  for (const auto& kv : children_)
    if (kv.first == key) return true;
  return false;
}

const ConfigNode& ConfigNode::child(const std::string& key) const {
  if (kind_ != Kind::Map) fail("expected a map containing '" + key + "'");
  for (const auto& kv : children_)
    if (kv.first == key) return *kv.second;
  fail("missing key '" + key + "'");
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> k;
  for (const auto& kv : children_) k.push_back(kv.first);
  return k;
}

const ConfigNode& ConfigNode::at(std::size_t i) const {
  if (kind_ != Kind::Sequence) fail("expected a sequence");
  if (i >= items_.size())
    fail("index " + std::to_string(i) + " out of range (" + std::to_string(items_.size()) + " items)");
  return *items_[i];
}

std::string ConfigNode::as_string() const {
  if (kind_ != Kind::Scalar) fail("expected a value");
  return scalar_;
}

double ConfigNode::as_double() const {
  const std::string s = as_string();
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (s.find_first_not_of(" \t\r\n", used) != std::string::npos) throw std::invalid_argument(s);
    if (!std::isfinite(v)) fail("expected a finite number, got '" + s + "'");
    return v;
  } catch (const std::logic_error&) {
    fail("expected a number, got '" + s + "'");
  }
}

int ConfigNode::as_int() const {
  const double v = as_double();
  if (v != std::floor(v) || std::abs(v) > 2147483647.0)
    fail("expected an integer, got '" + scalar_ + "'");
  return static_cast<int>(v);
}

bool ConfigNode::as_bool() const {
  std::string s = as_string();
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  if (s == "true" || s == "yes" || s == "on" || s == "1") return true;
  if (s == "false" || s == "no" || s == "off" || s == "0") return false;
  fail("expected true or false, got '" + scalar_ + "'");
}

std::vector<double> ConfigNode::as_doubles(std::size_t n) const {
  std::vector<double> out;
  if (kind_ == Kind::Sequence) {
    for (const auto& item : items_) out.push_back(item->as_double());
  } else if (kind_ == Kind::Scalar) {
    std::string s = scalar_;
    std::replace(s.begin(), s.end(), ',', ' ');
    std::istringstream is(s);
    std::string tok;
    while (is >> tok) {
      try {
        std::size_t used = 0;
        const double v = std::stod(tok, &used);
        if (used != tok.size() || !std::isfinite(v)) throw std::invalid_argument(tok);
        out.push_back(v);
      } catch (const std::logic_error&) {
        fail("expected numbers, got '" + tok + "'");
      }
    }
  } else {
    fail("expected a list of numbers");
  }
  if (n > 0 && out.size() != n)
    fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(out.size()));
  return out;
}

std::string ConfigNode::get_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? child(key).as_string() : fallback;
}
double ConfigNode::get_double(const std::string& key, double fallback) const {
  return has(key) ? child(key).as_double() : fallback;
}
int ConfigNode::get_int(const std::string& key, int fallback) const {
  return has(key) ? child(key).as_int() : fallback;
}
bool ConfigNode::get_bool(const std::string& key, bool fallback) const {
  return has(key) ? child(key).as_bool() : fallback;
}

namespace {

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::shared_ptr<ConfigNode> from_yaml(const YAML::Node& y, const std::string& file, const std::string& path) {
  const int line = y.Mark().line >= 0 ? y.Mark().line + 1 : 0;
  using K = ConfigNode::Kind;
  switch (y.Type()) {
    case YAML::NodeType::Scalar: {
      auto n = ConfigNode::make(K::Scalar, file, line, path);
      n->set_scalar(y.Scalar());
      return n;
    }
    case YAML::NodeType::Sequence: {
      auto n = ConfigNode::make(K::Sequence, file, line, path);
      std::size_t i = 0;
      for (const auto& item : y) n->add_item(from_yaml(item, file, path + "[" + std::to_string(i++) + "]"));
      return n;
    }
    case YAML::NodeType::Map: {
      auto n = ConfigNode::make(K::Map, file, line, path);
      for (const auto& kv : y) {
        const std::string key = kv.first.as<std::string>();
        if (n->has(key)) {
          auto dup = ConfigNode::make(K::Null, file, kv.first.Mark().line + 1, join_path(path, key));
          dup->fail("duplicate key");
        }
        n->add_child(key, from_yaml(kv.second, file, join_path(path, key)));
      }
      return n;
    }
    default: return ConfigNode::make(K::Null, file, line, path);
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::shared_ptr<ConfigNode> from_xml(const tinyxml2::XMLElement* el, const std::string& file,
                                     const std::string& path) {
  using K = ConfigNode::Kind;
  const bool has_children = el->FirstChildElement() != nullptr || el->FirstAttribute() != nullptr;
  if (!has_children) {
    auto n = ConfigNode::make(K::Scalar, file, el->GetLineNum(), path);
    n->set_scalar(trim(el->GetText() ? el->GetText() : ""));
    return n;
  }
  auto n = ConfigNode::make(K::Map, file, el->GetLineNum(), path);
  for (const tinyxml2::XMLAttribute* a = el->FirstAttribute(); a; a = a->Next()) {
    auto s = ConfigNode::make(K::Scalar, file, el->GetLineNum(), join_path(path, a->Name()));
    s->set_scalar(a->Value());
    n->add_child(a->Name(), s);
  }
  // Repeated element names become one sequence under that name.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const tinyxml2::XMLElement*>> groups;
  for (const tinyxml2::XMLElement* c = el->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (!groups.count(c->Name())) order.push_back(c->Name());
    groups[c->Name()].push_back(c);
  }
  for (const auto& name : order) {
    const auto& els = groups[name];
    const std::string p = join_path(path, name);
    if (n->has(name)) ConfigNode::make(K::Null, file, els[0]->GetLineNum(), p)->fail("duplicate key");
    if (els.size() == 1) {
      n->add_child(name, from_xml(els[0], file, p));
    } else {
      auto seq = ConfigNode::make(K::Sequence, file, els[0]->GetLineNum(), p);
      for (std::size_t i = 0; i < els.size(); ++i)
        seq->add_item(from_xml(els[i], file, p + "[" + std::to_string(i) + "]"));
      n->add_child(name, seq);
    }
  }
  return n;
}

}  // namespace

std::shared_ptr<const ConfigNode> parse_yaml(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull())
      return ConfigNode::make(ConfigNode::Kind::Map, name, 1, "");
    return from_yaml(root, name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

std::shared_ptr<const ConfigNode> parse_xml(const std::string& text, const std::string& name) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw ConfigError(name + ":" + std::to_string(doc.ErrorLineNum()) + ": XML syntax error: " +
                      (doc.ErrorStr() ? doc.ErrorStr() : "unknown"));
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root) throw ConfigError(name + ": XML document has no root element");
  auto top = ConfigNode::make(ConfigNode::Kind::Map, name, root->GetLineNum(), "");
  top->add_child(root->Name(), from_xml(root, name, root->Name()));
  return top;
}

std::shared_ptr<const ConfigNode> load_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": read error");
  std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size()
                                                                            : path.find_last_of('.'));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".xml") return parse_xml(ss.str(), path);
  if (ext == ".yaml" || ext == ".yml") return parse_yaml(ss.str(), path);
  throw ConfigError(path + ": unknown config format '" + ext + "' (expected .yaml, .yml or .xml)");
}

}  // namespace vsgrasp
