// A small airfoil C grid (96 × 16 cells, 3 multigrid levels) for the unsteady and coupling tests.
#pragma once
#include "gridgen/airfoil.hpp"

namespace sg::testing {

inline gridgen::CGridSpec small_cgrid() {
  gridgen::CGridSpec s;
  s.n_airfoil = 64;
  s.n_wake = 16;
  s.n_normal = 16;
  return s;
}

}  // namespace sg::testing
