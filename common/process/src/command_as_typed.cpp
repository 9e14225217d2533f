#include "vsgrasp/process/command_as_typed.hpp"

#include <filesystem>

#include "vsgrasp/process/shell_quote.hpp"

namespace vsgrasp::process {

std::string relative_word(const std::string& word, const std::string& cwd) {
  if (cwd.empty() || cwd[0] != '/') return word;
  const std::string base = cwd.back() == '/' ? cwd : cwd + "/";
  std::string prefix, path = word;
  if (word.rfind("--", 0) == 0) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) return word;
    prefix = word.substr(0, eq + 1);
    path = word.substr(eq + 1);
  }
  if (path == base.substr(0, base.size() - 1)) return prefix + ".";
  if (path.rfind(base, 0) != 0 || path.size() == base.size()) return word;
  return prefix + path.substr(base.size());
}

std::string command_as_typed(const std::vector<std::string>& argv, const std::string& cwd) {
  std::string base = cwd;
  if (base.empty()) {
    std::error_code ec;
    base = std::filesystem::current_path(ec).string();
    if (ec) base.clear();
  }
  std::vector<std::string> words;
  words.reserve(argv.size());
  for (const auto& w : argv) words.push_back(relative_word(w, base));
  return join_command(words);
}

std::string command_as_typed(int argc, char** argv) {
  return command_as_typed(std::vector<std::string>(argv, argv + argc));
}

}  // namespace vsgrasp::process
