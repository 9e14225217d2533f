#pragma once
// Splits a command's exec string into environment assignments and argv, as
// a Bourne shell would split a simple command, without running a shell:
//  - words are separated by blanks; 'single quotes' are literal; "double
//    quotes" keep blanks and honour \" \\ \$ \`; a backslash outside quotes
//    escapes the next character;
//  - $NAME and ${NAME} are replaced by the variable (outside single quotes);
//    an unknown variable is left as written (libbot2's deputy does the same);
//  - leading words NAME=value (NAME an identifier, the '=' not quoted) are
//    environment assignments for the command, as in libbot2 ("DISPLAY=:1 xterm").
// No globbing, pipes, redirections or command substitution: those characters
// are ordinary.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "vsgrasp/procman/config.hpp"

namespace vsgrasp::procman {

struct ExecLine {
  std::vector<std::pair<std::string, std::string>> env;  // in order
  std::vector<std::string> argv;
};

class ExecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws ExecError on an unterminated quote or when no program is left.
ExecLine split_exec(const std::string& exec, const EnvLookup& env = process_environment());

}  // namespace vsgrasp::procman
