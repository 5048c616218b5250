// A small wing grid (48 × 12 × 12 cells, the default's topology) for the operator tests.
#pragma once
#include "gridgen/wing.hpp"

namespace sg::testing {

inline gridgen::WingSpec small_wing() {
  gridgen::WingSpec s;
  s.n_chord = 32;
  s.n_wake = 8;
  s.n_normal = 12;
  s.n_span = 6;
  s.n_tip_closure = 2;
  s.n_outboard = 4;
  return s;
}

}  // namespace sg::testing
