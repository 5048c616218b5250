#include "mesh/grid.hpp"

#include "core/error.hpp"

namespace sg {

const char* bc_name(BcType t) {
  switch (t) {
    case BcType::Wall: return "wall";
    case BcType::Farfield: return "farfield";
    case BcType::Symmetry: return "symmetry";
  }
  return "?";
}

long Grid::cell_count() const {
  long n = 0;
  for (const auto& b : blocks) n += b.cell_count();
  return n;
}

FaceRange whole_face(const Block& b, Side s) {
  const int d = side_dir(s);
  FaceRange r{{0, 0, 0}, b.cells};
  if (side_high(s)) r.begin[d] = b.cells[d];
  else r.end[d] = 0;
  return r;
}

Side FaceRange::side(const Block& b) const {
  for (int d = 0; d < 3; ++d) {
    if (begin[d] != end[d]) continue;
    if (begin[d] == 0) return make_side(d, false);
    if (begin[d] == b.cells[d]) return make_side(d, true);
  }
  input_error("block '{}': range ({},{},{})-({},{},{}) does not lie on a block face", b.name,
              begin.i, begin.j, begin.k, end.i, end.j, end.k);
}

}  // namespace sg
