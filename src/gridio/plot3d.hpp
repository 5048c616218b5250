// Plot3D multi-block whole 3D grids (no iblank): nblocks; ni nj nk per block; then all x, all y,
// all z per block, i fastest.
#pragma once
#include <string>

#include "mesh/grid.hpp"

namespace sg {

// Reads ASCII, raw binary (little-endian int32 header, float64 or float32 coordinates) or
// Fortran unformatted (4-byte record markers, float64 or float32) files; the format and the
// precision are detected. Blocks are named "block1", "block2", ...; the file holds no patches or
// connections (callers add boundary conditions and call find_connections).
Grid read_plot3d(const std::string& path);

// Writes Fortran-unformatted float64 records (binary) or ASCII. Writes `<path>.tmp` and renames
// it, so a failed write never leaves a partial file at `path`.
void write_plot3d(const std::string& path, const Grid& g, bool binary = true);

}  // namespace sg
