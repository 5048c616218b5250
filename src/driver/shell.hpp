// Command lines printed for the user to paste back (how to resume a run or a sweep).
#pragma once
#include <string>

namespace sg::driver {

// An argument as the shell reads it back: single-quoted unless it is plain.
inline std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-+=.,/:@%") == std::string::npos)
    return a;
  std::string q = "'";
  for (char ch : a) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace sg::driver
