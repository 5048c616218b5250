// Structure-of-arrays storage of the five conservative components on a block layout.
#pragma once
#include <array>
#include <vector>

#include "flow/gas.hpp"

namespace sg {

struct Field {
  std::array<std::vector<real>, NVAR> c;

  void resize(long n, real v = 0) {
    for (auto& a : c) a.assign(n, v);
  }
  State at(long i) const {
    State s;
    for (int k = 0; k < NVAR; ++k) s.v[k] = c[k][i];
    return s;
  }
  void set(long i, const State& s) {
    for (int k = 0; k < NVAR; ++k) c[k][i] = s.v[k];
  }
  void add(long i, const State& s) {
    for (int k = 0; k < NVAR; ++k) c[k][i] += s.v[k];
  }
};

}  // namespace sg
