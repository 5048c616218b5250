// `stillgrid run`: a case from its file to its results.
#pragma once
#include <string>
#include <vector>

namespace sg::app {

struct RunOptions {
  std::string case_path;
  std::vector<std::string> overrides;
  std::string output;  // default: results/<case name>
  bool quiet = false;
};

// Returns the process exit code (0 converged, 2 not converged, 3 diverged).
int run_case(const RunOptions& o);

}  // namespace sg::app
