#pragma once
// Where the processes of a trial are: next to vsgrasp-trials itself (the
// build puts every binary in build/bin), else on $PATH.
#include <string>

namespace vsgrasp::trials {

// Folder of /proc/self/exe ("" if unknown).
std::string self_dir();
// dir/name if it is an executable file, else the first on `path_env`
// (a $PATH-like list), else "".
std::string find_binary(const std::string& name, const std::string& dir, const std::string& path_env);
// find_binary with $PATH.
std::string find_binary(const std::string& name, const std::string& dir);

}  // namespace vsgrasp::trials
