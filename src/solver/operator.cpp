#include "solver/operator.hpp"

#include <cmath>
#include <numbers>

namespace sg {

Primitive freestream(real mach, real alpha_deg, real beta_deg, const Gas& gas) {
  const real a = alpha_deg * std::numbers::pi / 180, b = beta_deg * std::numbers::pi / 180;
  Primitive s;
  s.rho = 1;
  s.p = 1 / gas.gamma;
  s.q = {mach * std::cos(a) * std::cos(b), mach * std::sin(a) * std::cos(b), mach * std::sin(b)};
  return s;
}

Primitive farfield_state(const FlowParams& fp, Vec3 x) {
  if (!fp.vortex.enabled || fp.vortex.circulation == 0) return fp.inf;
  const Primitive& inf = fp.inf;
  const real U = std::hypot(inf.q.x, inf.q.y), c2inf = fp.gas.gamma * inf.p / inf.rho;
  const real M2 = U * U / c2inf, beta = std::sqrt(std::max(real(0), 1 - M2));
  const real alpha = std::atan2(inf.q.y, inf.q.x);
  const real dx = x.x - fp.vortex.centre.x, dy = x.y - fp.vortex.centre.y;
  const real r = std::hypot(dx, dy), th = std::atan2(dy, dx);
  const real s = std::sin(th - alpha);
  const real f = fp.vortex.circulation * beta / (2 * std::numbers::pi * r * (1 - M2 * s * s));
  Primitive b;
  b.q = {inf.q.x + f * std::sin(th), inf.q.y - f * std::cos(th), inf.q.z};
  const real gm1 = fp.gas.gamma - 1;
  const real c2 = c2inf + 0.5 * gm1 * (dot(inf.q, inf.q) - dot(b.q, b.q));
  b.rho = inf.rho * std::pow(c2 / c2inf, 1 / gm1);
  b.p = inf.p * std::pow(b.rho / inf.rho, fp.gas.gamma);
  return b;
}

namespace {

template <class F>
void each_face_cell(const FaceView& v, F&& f) {
  par::for_lines(v.nm, [&](int m) {
    for (int l = 0; l < v.nl; ++l) f(l, m);
  });
}

}  // namespace

void fill_ghosts(Level& lv, const FlowParams& fp) {
  for (const auto& bf : lv.boundaries) {
    FlowBlock& b = lv.blocks[bf.view.block];
    const FaceView& v = bf.view;
    const int d = side_dir(v.side);
    if (!b.geo.active[d]) continue;  // no flux crosses an inactive direction: ghosts unused
    // The BC kind is resolved here, once per patch; the inner loops are plain.
    auto inward_normal = [&](int l, int m) {
      const Vec3 S = b.geo.face(d, v.face(l, m));
      return (v.sign / norm(S)) * S;
    };
    const bool moving = !bf.vbn.empty();
    switch (bf.type) {
      case BcType::Wall:
      case BcType::Symmetry:
        each_face_cell(v, [&](int l, int m) {
          // (q − q_b)·n = 0: on a moving grid n is the face's own normal; with transpiration
          // it is the normal of the displaced wall, imposed on the mean face (DESIGN.md §2).
          const int f = l + v.nl * m;
          const Vec3 n = moving ? bf.normal[f] : inward_normal(l, m);
          const real vb = moving ? bf.vbn[f] : 0.0;
          for (int g = 1; g <= NG; ++g)
            b.W.set(v.ghost(l, m, g), bc::mirror_ghost(b.W.at(v.interior(l, m, g)), n, vb));
        });
        break;
      case BcType::Farfield:
        each_face_cell(v, [&](int l, int m) {
          const long c = v.interior(l, m, 1);
          const Index3 ci = b.lay().cell(c);
          const Primitive inf =
              farfield_state(fp, b.geo.centre[b.interior_index(ci.i, ci.j, ci.k)]);
          const real vb = moving ? -bf.vbn[l + v.nl * m] : 0.0;  // outward speed of the boundary
          const State g = bc::farfield_ghost(b.W.at(c), -inward_normal(l, m), inf, fp.gas, vb);
          for (int k = 1; k <= NG; ++k) b.W.set(v.ghost(l, m, k), g);
        });
        break;
    }
  }
  for (const auto& cc : lv.connections) {
    Field& dst = lv.blocks[cc.block_a].W;
    const Field& src = lv.blocks[cc.block_b].W;
    for (int c = 0; c < NVAR; ++c)
      for (std::size_t n = 0; n < cc.dst.size(); ++n) dst.c[c][cc.dst[n]] = src.c[c][cc.src[n]];
  }
  for (auto& b : lv.blocks) {
    const long n = b.lay().size;
    const real gm1 = fp.gas.gamma - 1;
    const real *r = b.W.c[0].data(), *mx = b.W.c[1].data(), *my = b.W.c[2].data(),
               *mz = b.W.c[3].data(), *e = b.W.c[4].data();
    real* p = b.p.data();
    par::for_range(n, [=](long c) SG_INLINE {
      p[c] = gm1 * (e[c] - 0.5 * (mx[c] * mx[c] + my[c] * my[c] + mz[c] * mz[c]) / r[c]);
    });
  }
}

namespace {

// r^σ, with the usual σ = ⅔ as ∛(r²): a third of the cost of std::pow.
inline real ratio_power(real r, real sigma) {
  return sigma == 2.0 / 3 ? std::cbrt(r * r) : std::pow(r, sigma);
}

}  // namespace

void spectral_radii(Level& lv, const FlowParams& fp) {
  for (auto& b : lv.blocks) {
    const Layout& L = b.lay();
    par::for_each(L.interior(), [&](int i, int j, int k) {
      const long c = L.idx(i, j, k);
      const Primitive pr = to_primitive(b.W.at(c), fp.gas);
      real lam[3];
      for (int d = 0; d < 3; ++d) {
        lam[d] = 0;
        if (b.geo.active[d]) {
          // |q·S − ω| + c|S| on the mean face of the cell, ω the face volume rate of a moving grid
          const Vec3 s = 0.5 * (b.geo.face(d, c) + b.geo.face(d, c + L.stride(d)));
          const real w = b.geo.omega[d].empty()
                             ? 0.0
                             : 0.5 * (b.geo.omega[d][c] + b.geo.omega[d][c + L.stride(d)]);
          lam[d] = std::abs(dot(pr.q, s) - w) + sound_speed(pr.rho, pr.p, fp.gas) * norm(s);
        }
        b.lam[d][c] = lam[d];
      }
      // Martinelli's scaling: φ_d = 1 + Σ_{e≠d} (λ_e/λ_d)^σ, so that the dissipation of a
      // stretched cell follows the larger spectral radius.
      for (int d = 0; d < 3; ++d) {
        real phi = 1;
        if (b.geo.active[d])
          for (int e = 0; e < 3; ++e)
            if (e != d && b.geo.active[e]) phi += ratio_power(lam[e] / lam[d], fp.diss.sigma);
        b.scale[d][c] = phi;
      }
    });
  }
  // Ghosts: zero gradient at boundaries, the neighbour's value (direction mapped) across
  // connections.
  for (const auto& bf : lv.boundaries) {
    FlowBlock& b = lv.blocks[bf.view.block];
    const FaceView& v = bf.view;
    if (!b.geo.active[side_dir(v.side)]) continue;
    each_face_cell(v, [&](int l, int m) {
      for (int d = 0; d < 3; ++d)
        for (int g = 1; g <= NG; ++g) {
          b.lam[d][v.ghost(l, m, g)] = b.lam[d][v.interior(l, m, 1)];
          b.scale[d][v.ghost(l, m, g)] = b.scale[d][v.interior(l, m, 1)];
        }
    });
  }
  for (const auto& cc : lv.connections) {
    FlowBlock& a = lv.blocks[cc.block_a];
    const FlowBlock& b = lv.blocks[cc.block_b];
    for (int d = 0; d < 3; ++d) {
      const int db = cc.dir_map[d];
      for (std::size_t n = 0; n < cc.dst.size(); ++n) {
        a.lam[d][cc.dst[n]] = b.lam[db][cc.src[n]];
        a.scale[d][cc.dst[n]] = b.scale[db][cc.src[n]];
      }
    }
  }
}

namespace {

// Face fluxes normal to direction D: convective into Fc, dissipative into Fd.
template <int D, bool Matrix>
void face_fluxes(FlowBlock& b, const FlowParams& fp, bool dissipation) {
  const Layout& L = b.lay();
  const long s = L.stride(D);
  const auto& S = b.geo.S[D];
  const real* p = b.p.data();
  const real* omega = b.geo.omega[D].empty() ? nullptr : b.geo.omega[D].data();
  par::for_each(L.faces(D), [&](int i, int j, int k) SG_INLINE {
    const long r = L.idx(i, j, k), l = r - s;
    const Vec3 area{S[0][r], S[1][r], S[2][r]};
    const State wl = b.W.at(l), wr = b.W.at(r);
    // G·S = F(W)·S − ω W on a face sweeping the volume rate ω (DESIGN.md §2).
    if (omega)
      b.Fc.set(r,
               0.5 * (flux(wl, p[l], area) + flux(wr, p[r], area)) - (0.5 * omega[r]) * (wl + wr));
    else
      b.Fc.set(r, 0.5 * (flux(wl, p[l], area) + flux(wr, p[r], area)));
    if (!dissipation) return;
    const real nu_l = pressure_sensor(p[l - s], p[l], p[r]);
    const real nu_r = pressure_sensor(p[l], p[r], p[r + s]);
    const State x = jst_difference(b.W.at(l - s), wl, wr, b.W.at(r + s), nu_l, nu_r, fp.diss);
    if constexpr (Matrix) {
      const real phi = 0.5 * (b.scale[D][l] + b.scale[D][r]);
      b.Fd.set(r,
               phi * matrix_abs(0.5 * (wl + wr), area, x, fp.gas, fp.diss, omega ? omega[r] : 0.0));
    } else {
      const real lam = 0.5 * (b.lam[D][l] * b.scale[D][l] + b.lam[D][r] * b.scale[D][r]);
      b.Fd.set(r, lam * x);
    }
  });
}

// Cell residual from face fluxes: out(c) = F(c + s) − F(c).
template <int D>
void accumulate(FlowBlock& b, Field& R, const Field& F, bool first) {
  const Layout& L = b.lay();
  const long s = L.stride(D);
  par::for_each(L.interior(), [&](int i, int j, int k) {
    const long c = L.idx(i, j, k);
    for (int q = 0; q < NVAR; ++q) {
      const real v = F.c[q][c + s] - F.c[q][c];
      R.c[q][c] = first ? v : R.c[q][c] + v;
    }
  });
}

// Dissipation blended into Rd: Rd ← β Dnew + (1 − β) Rd; Dnew accumulated in R as scratch.
template <int D>
void sweep(FlowBlock& b, const FlowParams& fp, bool dissipation, bool first) {
  if (fp.diss.kind == DissipationParams::Kind::Matrix && !fp.diss.first_order)
    face_fluxes<D, true>(b, fp, dissipation);
  else
    face_fluxes<D, false>(b, fp, dissipation);
  accumulate<D>(b, b.Rc, b.Fc, first);
  if (dissipation) accumulate<D>(b, b.R, b.Fd, first);
}

}  // namespace

void residual(Level& lv, const FlowParams& fp, bool dissipation, real beta) {
  for (auto& b : lv.blocks) {
    bool first = true;
    if (b.geo.active[0]) {
      sweep<0>(b, fp, dissipation, first);
      first = false;
    }
    if (b.geo.active[1]) {
      sweep<1>(b, fp, dissipation, first);
      first = false;
    }
    if (b.geo.active[2]) {
      sweep<2>(b, fp, dissipation, first);
      first = false;
    }
    if (!dissipation) continue;
    const Layout& L = b.lay();
    par::for_each(L.interior(), [&](int i, int j, int k) {
      const long c = L.idx(i, j, k);
      for (int q = 0; q < NVAR; ++q)
        b.Rd.c[q][c] = beta == 1 ? b.R.c[q][c] : beta * b.R.c[q][c] + (1 - beta) * b.Rd.c[q][c];
    });
  }
}

}  // namespace sg
