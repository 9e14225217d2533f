#include "vsgrasp/base/data_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

namespace vsgrasp {

namespace fs = std::filesystem;

namespace {

// <exe>/../share/vsgrasp: the installed layout.
fs::path share_dir() {
  const std::string exe = executable_dir();
  if (exe.empty()) return {};
  return fs::path(exe).parent_path() / "share" / "vsgrasp";
}

// The value of NAME in <exe>/../vsgrasp-data-paths.txt (the build tree), if there is one.
std::optional<std::string> build_tree_entry(const std::string& name) {
  const std::string exe = executable_dir();
  if (exe.empty()) return std::nullopt;
  std::ifstream in(fs::path(exe).parent_path() / "vsgrasp-data-paths.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq != std::string::npos && line.compare(0, eq, name) == 0 && eq == name.size()) return line.substr(eq + 1);
  }
  return std::nullopt;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool is_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

}  // namespace

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string models_dir() {
  if (const char* env = std::getenv("VSGRASP_MODELS"); env && *env) return env;
  const fs::path installed = share_dir() / "models";
  if (is_folder(installed)) return installed.string();
  if (auto source = build_tree_entry("models"); source && is_folder(*source)) return *source;
  return installed.string();
}

std::string generated_model_file(const std::string& name) {
  const fs::path in_models = fs::path(models_dir()) / name;
  if (is_file(in_models)) return in_models.string();
  if (const fs::path installed = share_dir() / "models" / name; is_file(installed)) return installed.string();
  // The build tree's: also where a file not made yet goes (vsgrasp-learn-box's default --out).
  if (auto generated = build_tree_entry("generated_models")) return (fs::path(*generated) / name).string();
  return in_models.string();
}

std::string data_file(const std::string& name) {
  const fs::path installed = share_dir() / name;
  if (is_file(installed)) return installed.string();
  if (auto source = build_tree_entry(name); source && is_file(*source)) return *source;
  return installed.string();
}

}  // namespace vsgrasp
