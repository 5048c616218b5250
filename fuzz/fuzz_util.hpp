// Shared by the fuzz targets: with SG_FUZZ_VERBOSE set in the environment, the InputError that
// ends each input is printed (to see what a corpus file exercises: ./fuzz_plot3d file...).
#pragma once
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"

namespace sg::fuzz {

inline void report(const char* stage, const InputError& e) {
  static const bool verbose = std::getenv("SG_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s: InputError: %s\n", stage, e.what());
}

inline void report_ok(const char* stage) {
  static const bool verbose = std::getenv("SG_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s: ok\n", stage);
}

}  // namespace sg::fuzz
