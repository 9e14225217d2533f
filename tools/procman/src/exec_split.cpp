#include "vsgrasp/procman/exec_split.hpp"

#include <cctype>

namespace vsgrasp::procman {
namespace {

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

struct Word {
  std::string text;
  // Position of the first '=' that was neither quoted nor escaped, and
  // whether everything before it was unquoted literal text.
  std::size_t assign_at = std::string::npos;
  bool prefix_plain = true;
};

}  // namespace

ExecLine split_exec(const std::string& s, const EnvLookup& env) {
  std::vector<Word> words;
  std::size_t i = 0;
  const std::size_t n = s.size();

  // Expands $NAME / ${NAME} starting at s[i] == '$'; appends to out.
  auto expand = [&](std::string& out) {
    const std::size_t start = i;
    ++i;  // '$'
    const bool braces = i < n && s[i] == '{';
    if (braces) ++i;
    std::size_t j = i;
    if (j < n && is_name_start(s[j])) {
      ++j;
      while (j < n && is_name_char(s[j])) ++j;
    }
    const std::string name = s.substr(i, j - i);
    bool ok = !name.empty();
    if (braces) ok = ok && j < n && s[j] == '}';
    const std::size_t end = braces ? (ok ? j + 1 : j) : j;
    if (ok) {
      const auto v = env ? env(name) : std::nullopt;
      if (v) {
        out += *v;
        i = end;
        return;
      }
    }
    out += s.substr(start, (ok ? end : std::max(end, start + 1)) - start);
    i = ok ? end : std::max(end, start + 1);
  };

  while (i < n) {
    while (i < n && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
    if (i >= n) break;
    Word w;
    bool quoted_so_far = false;
    while (i < n && !(s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) {
      const char c = s[i];
      if (c == '\'') {
        const std::size_t close = s.find('\'', i + 1);
        if (close == std::string::npos) throw ExecError("unterminated single quote in: " + s);
        w.text += s.substr(i + 1, close - i - 1);
        i = close + 1;
        quoted_so_far = true;
      } else if (c == '"') {
        ++i;
        bool closed = false;
        while (i < n) {
          const char d = s[i];
          if (d == '"') {
            ++i;
            closed = true;
            break;
          }
          if (d == '\\' && i + 1 < n && (s[i + 1] == '"' || s[i + 1] == '\\' || s[i + 1] == '$' || s[i + 1] == '`')) {
            w.text += s[i + 1];
            i += 2;
          } else if (d == '\\' && i + 1 < n && s[i + 1] == '\n') {
            i += 2;
          } else if (d == '$') {
            expand(w.text);
          } else {
            w.text += d;
            ++i;
          }
        }
        if (!closed) throw ExecError("unterminated double quote in: " + s);
        quoted_so_far = true;
      } else if (c == '\\') {
        if (i + 1 < n) {
          if (s[i + 1] != '\n') w.text += s[i + 1];
          i += 2;
        } else {
          ++i;  // a trailing backslash is dropped
        }
        quoted_so_far = true;
      } else if (c == '$') {
        expand(w.text);
        quoted_so_far = true;  // expanded text never makes an assignment
      } else {
        if (c == '=' && w.assign_at == std::string::npos) {
          w.assign_at = w.text.size();
          w.prefix_plain = !quoted_so_far;
        }
        w.text += c;
        ++i;
      }
    }
    words.push_back(std::move(w));
  }

  ExecLine line;
  std::size_t k = 0;
  for (; k < words.size(); ++k) {
    const Word& w = words[k];
    if (w.assign_at == std::string::npos || !w.prefix_plain || w.assign_at == 0) break;
    const std::string name = w.text.substr(0, w.assign_at);
    bool valid = is_name_start(name[0]);
    for (char c : name) valid = valid && is_name_char(c);
    if (!valid) break;
    line.env.emplace_back(name, w.text.substr(w.assign_at + 1));
  }
  for (; k < words.size(); ++k) line.argv.push_back(words[k].text);
  if (line.argv.empty()) throw ExecError("no program to run in: " + s);
  return line;
}

}  // namespace vsgrasp::procman
