// libFuzzer target: sg::parse_case on arbitrary text. Comment lines "#set section.key=value" are
// also passed as --set overrides, so the override parser is fuzzed with the same input. Bad input
// must end in sg::InputError; any other exception escapes and aborts (a finding).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "fuzz_util.hpp"
#include "io/config.hpp"

namespace {

// toml++ 3.3.0 (Debian 12) reaches TOML_UNREACHABLE (__builtin_unreachable) in
// is_non_ascii_horizontal_whitespace() when the parser tests some non-ASCII code points for
// whitespace (marzer/tomlplusplus#190, #295): undefined behaviour inside the library, recorded in
// docs/reliability.md. Inputs holding such a code point are skipped so that fuzzing goes on past
// it. The test mirrors the library's own: the code points whose lookup falls to its default case.
bool hits_toml_unreachable(std::string_view s) {
  for (std::size_t p = 0; p < s.size(); ++p) {
    const auto b = static_cast<unsigned char>(s[p]);
    const int extra = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : b >= 0xC0 ? 1 : 0;
    if (extra == 0 || p + extra >= s.size()) continue;
    char32_t c = b & (0x3F >> extra);
    for (int k = 1; k <= extra; ++k) c = c << 6 | (static_cast<unsigned char>(s[p + k]) & 0x3F);
    if (c < U'\xA0' || c > U'\uFEFF' || c == U'\xA0' || c == U'\u3000' || c == U'\uFEFF') continue;
    const auto child = (static_cast<std::uint_least64_t>(c) - 0xA0ull) / 0x3FAull;
    if (!((1ull << child) & 0x7FFFFFFFFFFFF75Eull) && child != 0x05 && child != 0x07) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (hits_toml_unreachable(text)) return 0;
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
  try {
    sg::parse_case(text, "fuzz.toml", overrides);
    sg::fuzz::report_ok("parse_case");
  } catch (const sg::InputError& e) {
    sg::fuzz::report("parse_case", e);
  }
  return 0;
}
