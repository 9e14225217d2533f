#include "vsgrasp/lcm_relay/channel_pattern.hpp"

namespace vsgrasp::relay {

std::string glob_to_regex(const std::string& glob) {
  std::string out;
  for (std::size_t i = 0; i < glob.size(); ++i) {
    const char c = glob[i];
    switch (c) {
      case '*': out += ".*"; break;
      case '?': out += '.'; break;
      case '[': {
        const std::size_t close = glob.find(']', i + 2);
        if (close == std::string::npos) throw PatternError("unterminated '[' in the glob '" + glob + "'");
        std::string set = glob.substr(i + 1, close - i - 1);
        if (!set.empty() && set[0] == '!') set[0] = '^';
        std::string escaped;
        for (char s : set) {
          if (s == '\\') escaped += "\\\\";
          else escaped += s;
        }
        out += "[" + escaped + "]";
        i = close;
        break;
      }
      default:
        if (std::string("\\^$.|+(){}").find(c) != std::string::npos) out += '\\';
        out += c;
    }
  }
  return out;
}

ChannelPattern::ChannelPattern(const std::string& text) : text_(text) {
  if (text.empty()) throw PatternError("empty channel pattern");
  if (text.rfind("re:", 0) == 0) {
    regex_text_ = text.substr(3);
    if (regex_text_.empty()) throw PatternError("empty regular expression in '" + text + "'");
  } else {
    regex_text_ = glob_to_regex(text);
  }
  try {
    regex_ = std::regex(regex_text_, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw PatternError("bad regular expression '" + regex_text_ + "': " + e.what());
  }
}

}  // namespace vsgrasp::relay
