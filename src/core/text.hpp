// Small text helpers shared by the readers of the input files and the command-line lists.
#pragma once
#include <cctype>
#include <string>
#include <string_view>

namespace sg {

// s without its leading and trailing white space (spaces, tabs, '\r', '\n').
inline std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

}  // namespace sg
