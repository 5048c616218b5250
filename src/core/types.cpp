#include "core/types.hpp"

namespace sg {
const char* side_name(Side s) {
  static const char* names[] = {"imin", "imax", "jmin", "jmax", "kmin", "kmax"};
  return names[static_cast<int>(s)];
}
}  // namespace sg
