// The automatic flutter search of `stillgrid flutter` without a --vf list: from the runs done so
// far (any V_f, any order) the next V_f values to run, or the result. A pure function of the runs,
// so a stopped search resumes from its finished runs, and it is tested on synthetic damping
// curves without the solver.
//
//   bracketing   from the start V_f, geometric steps (the first `step`, then doubling, or the
//                secant extrapolation of the last two dampings where that is nearer) upwards while
//                every run is stable, downwards while the lowest run is unstable, within
//                [lo, hi]; a range exhausted without a sign change is NoBracket, never an
//                extrapolation.
//   refinement   the lowest destabilising bracket [a, b] (ζ(a) > 0 ≥ ζ(b)): regula falsi
//                v* = a − ζ_a (b − a)/(ζ_b − ζ_a); with two or more runs per round the points
//                v*(1 ∓ 0.9 tol) straddle it, so a good estimate closes the bracket in one
//                round; with one run per round an estimate stalled within tol of a bracket end is
//                moved to 2 tol past that end (the remedy of the Illinois variant for a one-sided
//                regula falsi). A diverged unstable end (no ζ) is approached by trisection.
//   stop         when the zero is known to ±tol·V_f (it lies in [a, b], whose larger distance to
//                the interpolated V_f is the uncertainty), or to the V_f the scatter of the
//                damping identification spans, σ_ζ / |dζ/dV_f|, if that is larger; or at the run
//                limit. The result says which.
#pragma once
#include <string>
#include <vector>

#include "driver/flutter.hpp"

namespace sg::driver {

struct SearchStep {
  enum class Kind { Run, Done, NoBracket };
  Kind kind = Kind::Run;
  std::vector<double> next;  // Run: the V_f values to run now (ascending, none run before)
  FlutterPoint point;        // Done: V_f, ω_f/ω_α, bracket, other crossings
  double uncertainty = 0;    // Done: ± on V_f (absolute)
  std::string limited_by;    // Done: "tolerance", "identification scatter" or "run limit"
  std::string message;       // Done / NoBracket: what was found, in words
};

SearchStep next_search_step(const std::vector<FlutterRun>& runs, const SearchOptions& o);

// The options as given on the command line: InputError naming the option on a bad value.
void check_search_options(const SearchOptions& o);

}  // namespace sg::driver
