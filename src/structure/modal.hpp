// Modal data of a structure: natural frequencies, generalised masses, damping ratios and mode
// shapes at the structural nodes, with the on-disk format of docs/structure.md §1 (a directory with
// nodes.csv and mode1.csv, mode2.csv, ...; the format of data/agard445_modes).
#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace sg::structure {

struct Mode {
  std::string name;         // free text ("first bending"); "mode<N>" when the file gives none
  double freq_hz = 0;       // undamped natural frequency f = ω/2π [Hz]
  double gen_mass = 1;      // generalised mass m = φᵀ M φ [kg for SI shapes]
  double damping = 0;       // viscous damping ratio ζ (ξ'' + 2ζω ξ' + ω² ξ = Q/m)
  std::vector<Vec3> shape;  // φ at the structural nodes, same order as ModalModel::nodes

  double omega() const;  // ω = 2π f [rad/s]
};

struct ModalModel {
  std::vector<Vec3> nodes;  // structural node coordinates [m]
  std::vector<Mode> modes;
};

// Structural node ids and coordinates, in file order.
struct NodeTable {
  std::vector<long> ids;
  std::vector<Vec3> xyz;
};

// A nodes.csv file (header `node,x_m,y_m,z_m`, docs/structure.md §1), ids unique.
NodeTable read_nodes_csv(const std::filesystem::path& path);

// Reads the modal directory `dir` (nodes.csv + mode1.csv .. modeN.csv, N ≥ 1, consecutive).
// Throws sg::InputError with one line naming the file, line and column or key on any defect:
// missing file or header, non-numeric value, wrong node count, duplicated or unknown node id,
// missing frequency / generalised mass / damping, non-positive frequency or mass, negative ζ.
ModalModel read_modal(const std::filesystem::path& dir);

// Writes `model` to `dir` in the same format, atomically: everything goes to a sibling temporary
// directory first, which then replaces `dir` by rename; a reader never sees a half-written set.
// An existing `dir` may only hold nodes.csv, mode*.csv and triangles.csv (anything else:
// InputError, nothing is touched; triangles.csv is not carried over). 17 significant digits
// are written, so values read back bit for bit.
void write_modal(const ModalModel& model, const std::filesystem::path& dir);

// Axis map from the file frame to the solver frame: solver component d = sign[d] · file component
// axes[d]. The reference files use x streamwise, y spanwise, z normal; the CFD frame is x
// streamwise, y normal (lift), z spanwise: kFileToCfd = {0, 2, 1}. A pure permutation with odd
// parity mirrors the wing (immaterial for a symmetric wall-mounted semispan); give sign {1,1,-1}
// to keep the handedness. `axes` must be a permutation of {0,1,2} and signs ±1 (else InputError).
inline constexpr std::array<int, 3> kFileToCfd = {0, 2, 1};
ModalModel to_frame(const ModalModel& model, std::array<int, 3> axes,
                    std::array<int, 3> sign = {1, 1, 1});

// Throws sg::InputError unless every mode has nodes.size() shape entries and positive f, m.
void check_modal(const ModalModel& model, const std::string& what);

}  // namespace sg::structure
