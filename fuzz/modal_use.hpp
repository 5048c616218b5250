// Shared by fuzz_modal and fuzz_nastran: what an aeroelastic run does with a modal model once it
// is read: to_frame into the CFD frame, check_modal, and the thin-plate spline from the nodes to
// four planform points (interpolate_modes, plane of axes 0, 2, as in a run). InputError ends it.
#pragma once
#include <vector>

#include "fuzz_util.hpp"
#include "structure/interpolation.hpp"
#include "structure/modal.hpp"

namespace sg::fuzz {

inline void use_modal_model(const sg::structure::ModalModel& model) {
  try {
    const sg::structure::ModalModel cfd = sg::structure::to_frame(model, sg::structure::kFileToCfd);
    sg::structure::check_modal(cfd, "fuzz");
    // Planform points in the CFD frame (x streamwise, z spanwise), the plane of the run's spline.
    const std::vector<sg::Vec3> targets = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0.5, 0.1, 0.5}};
    sg::structure::TpsOptions tps;
    tps.plane_axes = {0, 2};
    sg::structure::interpolate_modes(cfd, targets, tps);
    report_ok("interpolate_modes");
  } catch (const sg::InputError& e) {
    report("interpolate_modes", e);
  }
}

}  // namespace sg::fuzz
