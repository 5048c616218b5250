// Normal modes from NASTRAN (SOL 103), the form in which an aeroelastician's modes usually come:
// the printout (.f06: the R E A L   E I G E N V A L U E S table and the R E A L   E I G E N V E C T
// O R blocks) or the punch file (.pch, DISP(PUNCH)), at the GRID points of the bulk data (.bdf,
// .dat, .nas, .blk) or of a coordinates table in the nodes.csv format. docs/structure.md §1.1.
#pragma once
#include <filesystem>
#include <vector>

#include "structure/modal.hpp"

namespace sg::structure {

// True for the file names read_nastran_modes takes: *.f06, *.pch, *.punch (any case).
bool is_nastran_modes(const std::filesystem::path& path);

// The GRID points of a bulk data file (small, large and free field; after BEGIN BULK when there
// is one, to ENDDATA), in file order. Coordinates must be in the basic system (CP and CD blank or
// 0). InputError naming the file and line on a malformed card, a repeated id, no GRID card.
NodeTable read_bulk_grids(const std::filesystem::path& bdf);

// The modal model of a .f06 or .pch file at the grid points of `grid` (a bulk data file, or a
// .csv coordinates table as nodes.csv): nodes in the order of `grid`, modes in mode-number order
// (the modes that have eigenvectors, which must be 1..N). From the .f06: the frequency (CYCLES)
// and generalised mass of the eigenvalue table; from the punch: f = √λ / 2π and generalised mass
// 1 (mass-normalised modes, NASTRAN's default; the punch does not carry the masses). Damping 0.
// Translations T1–T3 only (rotations are not needed for the wall motion); scalar points are left
// out. Every mode must give every grid point of `grid` once and no other grid point: a
// truncated or inconsistent file is an InputError naming the file and line, or the mode and
// the missing grid point.
ModalModel read_nastran_modes(const std::filesystem::path& modes,
                              const std::filesystem::path& grid);

}  // namespace sg::structure
