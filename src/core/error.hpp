// Errors the user can act on: one line that names the file, key or block and what was expected.
#pragma once
#include <fmt/format.h>
#include <stdexcept>
#include <string>

namespace sg {

// Bad input (case file, grid file, command line). The message is shown to the user as is.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The solution became unphysical (NaN, negative density or pressure).
struct DivergenceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class... Args>
[[noreturn]] void input_error(fmt::format_string<Args...> f, Args&&... args) {
  throw InputError(fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace sg

#define SG_ASSERT(cond)                                                           \
  do {                                                                            \
    if (!(cond))                                                                  \
      throw std::logic_error(                                                     \
          fmt::format("internal error: {} at {}:{}", #cond, __FILE__, __LINE__)); \
  } while (0)
