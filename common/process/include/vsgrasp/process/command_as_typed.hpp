#pragma once
// A command line as a user types it from the folder the program runs in: a
// report says how to reproduce its figures, and a path of this machine
// (/home/someone/vsgrasp/build/...) would not work in another checkout.
// Every word that is an absolute path inside the working folder, alone or
// as the value of --option=PATH, is written relative to it; the rest stays.
#include <string>
#include <vector>

namespace vsgrasp::process {

// `word` relative to `cwd` when it is an absolute path inside it (or
// --option=such a path); else unchanged. cwd is absolute, without a final '/'.
std::string relative_word(const std::string& word, const std::string& cwd);

// join_command() of the words, each relative_word()ed against `cwd`
// (default: the current working folder).
std::string command_as_typed(const std::vector<std::string>& argv, const std::string& cwd = "");
std::string command_as_typed(int argc, char** argv);

}  // namespace vsgrasp::process
