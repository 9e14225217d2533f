#pragma once
// Quoting for a POSIX shell: a word as it must be typed, and a command line
// as one string (for logs, reports and commands to paste).
#include <string>
#include <vector>

namespace vsgrasp::process {

// s unchanged when the shell reads it as one plain word, else in single
// quotes (each ' written as '\'').
std::string shell_quote(const std::string& s);

// The words, each shell_quote()d, joined by spaces.
std::string join_command(const std::vector<std::string>& argv);

}  // namespace vsgrasp::process
