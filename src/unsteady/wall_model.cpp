#include "unsteady/wall_model.hpp"

#include "core/error.hpp"
#include "motion/wall_motion.hpp"
#include "solver/wall_taylor.hpp"
#include "unsteady/unsteady.hpp"

namespace sg {

namespace {

// The grid moves with the wall. Metrics at t_{n+1}, face volume rates from the swept volumes,
//   ω = (3 δV^{n+1} − δV^n)/(2Δt) (BDF2) or δV^{n+1}/Δt (BDF1),
// so Σ_faces ω = (3V^{n+1} − 4V^n + V^{n−1})/(2Δt): the discrete GCL of the BDF term.
class MovingGridWall final : public WallModel {
 public:
  MovingGridWall(const Grid& base, GridAtTime grid_at)
      : base_(base), current_(base), grid_n_(base), grid_at_(std::move(grid_at)) {}

  void start(Multigrid& mg, const SurfaceMotion& wall) override {
    // The grid at t = 0 may be displaced (a plunge h₀ sin(ωt + φ) with φ ≠ 0): start from it, at
    // rest, with the flow as it is (exact for a translation).
    current_ = grid_at_ ? grid_at_(0) : moved_grid(base_, wall);
    set_geometry(mg, current_, as_is);
    grid_n_ = current_;
    dV_.assign(base_.blocks.size(), {});
    dVnext_ = dV_;
  }

  void move(Multigrid& mg, real t, real dt, const SurfaceMotion& wall, bool bdf2) override {
    const Grid next = grid_at_ ? grid_at_(t) : moved_grid(base_, wall);
    set_geometry(mg, next, [&](std::size_t ib, BlockGeometry& g) {
      auto dv = swept_volumes(grid_n_.blocks[ib], next.blocks[ib], g);
      for (int d = 0; d < 3; ++d) {
        if (dv[d].empty()) continue;
        g.omega[d].resize(dv[d].size());
        const bool two = bdf2 && !dV_[ib][d].empty();
        for (std::size_t f = 0; f < dv[d].size(); ++f)
          g.omega[d][f] = two ? (3 * dv[d][f] - dV_[ib][d][f]) / (2 * dt) : dv[d][f] / dt;
      }
      dVnext_[ib] = std::move(dv);
    });
    current_ = next;
  }

  void accept() override {
    grid_n_ = current_;
    std::swap(dV_, dVnext_);
  }

  const Grid& grid() const override { return current_; }

  void save(UnsteadyState& s) const override {
    s.dV = dV_;
    for (const auto& b : grid_n_.blocks) s.nodes.push_back(b.nodes);
  }

  void restore(Multigrid& mg, const UnsteadyState& s, const SurfaceMotion&, real) override {
    const std::size_t nb = base_.blocks.size();
    SG_ASSERT(s.nodes.size() == nb && s.dV.size() == nb);
    current_ = base_;
    for (std::size_t ib = 0; ib < nb; ++ib) {
      SG_ASSERT(s.nodes[ib].size() == base_.blocks[ib].nodes.size());
      current_.blocks[ib].nodes = s.nodes[ib];
    }
    set_geometry(mg, current_, as_is);
    grid_n_ = current_;
    dV_ = s.dV;
  }

 private:
  // The fine geometry of grid g to every level, each block's completed by finish(ib, geometry)
  // (the face volume rates).
  template <class Finish>
  void set_geometry(Multigrid& mg, const Grid& g, Finish&& finish) {
    std::vector<BlockGeometry> geos;
    for (std::size_t ib = 0; ib < g.blocks.size(); ++ib) {
      const auto active = mg.fine().blocks[ib].geo.active;
      if (!mg.fine().mine(int(ib))) {  // another rank's block
        geos.push_back(layout_only(g.blocks[ib], active));
        continue;
      }
      geos.push_back(compute_geometry(g.blocks[ib], "moved grid", active));
      finish(ib, geos.back());
    }
    mg.set_fine_geometry(std::move(geos), g);
  }
  static void as_is(std::size_t, BlockGeometry&) {}

  Grid base_, current_, grid_n_;  // at rest, at the last level set (t_{n+1}), at t_n
  GridAtTime grid_at_;
  std::vector<std::array<std::vector<real>, 3>> dV_;      // face swept volumes t_{n−1} → t_n
  std::vector<std::array<std::vector<real>, 3>> dVnext_;  // and t_n → t_{n+1}
};

// The grid never moves; the wall boundaries carry the displaced face normals and the wall
// velocity (and, for the second order, the displacement of each face).
class TranspirationWall final : public WallModel {
 public:
  TranspirationWall(const Grid& base, bool second_order)
      : base_(base), second_order_(second_order) {}

  void start(Multigrid&, const SurfaceMotion&) override {}

  void move(Multigrid& mg, real, real, const SurfaceMotion& wall, bool) override {
    const WallArrays w = transpiration_wall(base_, wall);
    mg.set_wall_motion(w.area, w.vbn, w.centre);
    if (second_order_) set_wall_displacement(mg.fine(), w.disp, w.mean_centre);
  }

  // The second-order term is evaluated once per physical step, from the extrapolated start of
  // the inner iterations (T.14, docs/theory.md §7b).
  void begin_iterations(Multigrid& mg) override {
    if (second_order_) freeze_wall_taylor(mg.fine());
  }

  const Grid& grid() const override { return base_; }

  void save(UnsteadyState& s) const override { s.dV.assign(base_.blocks.size(), {}); }

  void restore(Multigrid& mg, const UnsteadyState& s, const SurfaceMotion& wall, real dt) override {
    // The wall lives in the boundary arrays, not in the state: set it as step n left it. The next
    // step sets it anew; a run restarted at its end takes no step and reports this wall.
    if (s.step > 0) move(mg, s.step * dt, dt, wall, true);
  }

 private:
  Grid base_;
  bool second_order_;
};

}  // namespace

std::unique_ptr<WallModel> make_wall_model(WallMethod m, const Grid& base, GridAtTime grid_at) {
  if (m == WallMethod::MovingGrid)
    return std::make_unique<MovingGridWall>(base, std::move(grid_at));
  return std::make_unique<TranspirationWall>(base, m == WallMethod::Transpiration2);
}

}  // namespace sg
