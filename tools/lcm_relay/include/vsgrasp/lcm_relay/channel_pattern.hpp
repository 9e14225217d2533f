#pragma once
// A channel pattern of the relay: a shell glob (`CAMERA_BOTTOM*`, `*_COMMAND`,
// `?`, `[...]`) or, with the prefix `re:`, a regular expression. Either way it
// must match the whole channel name, as LCM's own subscriptions do.
#include <regex>
#include <stdexcept>
#include <string>

namespace vsgrasp::relay {

class PatternError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The glob as an (extended POSIX and ECMAScript compatible) regex: `*` -> `.*`,
// `?` -> `.`, `[...]` kept (`[!...]` -> `[^...]`), everything else escaped.
// Throws PatternError on an unterminated bracket.
std::string glob_to_regex(const std::string& glob);

class ChannelPattern {
 public:
  // Throws PatternError on an empty pattern or a bad regex.
  explicit ChannelPattern(const std::string& text);

  bool matches(const std::string& channel) const { return std::regex_match(channel, regex_); }
  const std::string& text() const { return text_; }
  // The regex it stands for (what an LCM subscription would take).
  const std::string& regex() const { return regex_text_; }

 private:
  std::string text_, regex_text_;
  std::regex regex_;
};

}  // namespace vsgrasp::relay
