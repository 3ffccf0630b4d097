// One word for a POSIX shell command line (the replay commands a sweep prints, the
// gnuplot call of `glparity stability`, the tests' command lines).
#pragma once
#include <string>

namespace glp {

/// `s` as it is when it holds only characters no shell treats specially, else in single
/// quotes (a ' inside as '\''). The empty string is ''.
inline std::string shellWord(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=+,-") ==
                        std::string::npos)
    return s;
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace glp
