// One-dimensional point distributions used to place grid nodes along curves.
#pragma once
#include <vector>

namespace sg::gridgen {

// Growth ratio r of a geometric distribution of n cells with first cell `first` and total
// length `total`: first·(rⁿ − 1)/(r − 1) = total (r < 1 when first·n > total).
double geometric_ratio(int n, double total, double first);

// Node positions 0 = s_0 < … < s_n = total with s_{k+1} − s_k = first·r^k.
std::vector<double> geometric_distribution(int n, double total, double first);

// Vinokur's two-sided stretching (J. Comput. Phys. 50, 1983): n cells on [0, 1] with end
// spacings ds0 (at 0) and ds1 (at 1), smooth (tanh or tan family) in between. Node positions,
// s_0 = 0 and s_n = 1 exactly.
std::vector<double> vinokur_distribution(int n, double ds0, double ds1);

}  // namespace sg::gridgen
