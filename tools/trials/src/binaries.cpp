#include "vsgrasp/trials/binaries.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <vector>

namespace vsgrasp::trials {

namespace {

bool executable_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::string self_dir() {
  std::vector<char> buf(4096);
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return "";
  std::string p(buf.data(), static_cast<std::size_t>(n));
  const auto slash = p.rfind('/');
  return slash == std::string::npos ? "" : p.substr(0, slash);
}

std::string find_binary(const std::string& name, const std::string& dir, const std::string& path_env) {
  if (name.find('/') != std::string::npos) return executable_file(name) ? name : "";
  if (!dir.empty() && executable_file(dir + "/" + name)) return dir + "/" + name;
  std::stringstream ss(path_env);
  std::string d;
  while (std::getline(ss, d, ':')) {
    if (d.empty()) continue;
    if (executable_file(d + "/" + name)) return d + "/" + name;
  }
  return "";
}

std::string find_binary(const std::string& name, const std::string& dir) {
  const char* p = std::getenv("PATH");
  return find_binary(name, dir, p ? p : "");
}

}  // namespace vsgrasp::trials
