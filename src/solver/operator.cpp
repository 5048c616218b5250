#include "solver/operator.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "solver/wall_taylor.hpp"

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
  par::for_lines(v.nm, long(v.nl) * v.nm, [&](int m) {
    for (int l = 0; l < v.nl; ++l) f(l, m);
  });
}

}  // namespace

void fill_ghosts(Level& lv, const FlowParams& fp) {
  for (std::size_t ip = 0; ip < lv.boundaries.size(); ++ip) {
    const BoundaryFaces& bf = lv.boundaries[ip];
    if (!lv.mine(bf.view.block)) continue;
    const BoundaryMotion& mo = lv.motion[ip];
    FlowBlock& b = lv.blocks[bf.view.block];
    const FaceView& v = bf.view;
    const int d = side_dir(v.side);
    if (!b.geo.active[d]) continue;  // no flux crosses an inactive direction: ghosts unused
    // The BC kind is resolved here, once per patch; the inner loops are plain.
    auto inward_normal = [&](int l, int m) {
      const Vec3 S = b.geo.face(d, v.face(l, m));
      return (v.sign / norm(S)) * S;
    };
    const bool moving = !mo.vbn.empty(), taylor = !mo.disp.empty();
    switch (bf.type) {
      case BcType::Wall:
      case BcType::Symmetry:
        each_face_cell(v, [&](int l, int m) {
          // (q − q_b)·n = 0: on a moving grid n is the face's own normal; with transpiration
          // it is the normal of the displaced wall, imposed on the mean face (DESIGN.md §2).
          const int f = l + v.nl * m;
          const Vec3 n = moving ? mo.normal[f] : inward_normal(l, m);
          real vb = moving ? mo.vbn[f] : 0.0;
          // Second-order transpiration: the condition holds at the displaced wall (T.10).
          if (taylor)
            vb = bc::displaced_wall_vbn(
                vb, n,
                mo.frozen_dq.empty() ? wall_taylor(b, v, l, m, mo.disp[f]) : mo.frozen_dq[f]);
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
          const real vb = moving ? -mo.vbn[l + v.nl * m] : 0.0;  // outward speed of the boundary
          const State g = bc::farfield_ghost(b.W.at(c), -inward_normal(l, m), inf, fp.gas, vb);
          for (int k = 1; k <= NG; ++k) b.W.set(v.ghost(l, m, k), g);
        });
        break;
    }
  }
  par::exchange(lv.halo, NVAR, [&](int b, int q) { return lv.blocks[b].W.c[q].data(); });
  for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib) {
    if (!lv.mine(int(ib))) continue;
    FlowBlock& b = lv.blocks[ib];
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

// Per-thread line buffers, grown on the first pass over a level only (no allocation once the
// levels have been visited).
real* line_scratch(std::size_t n) {
  thread_local std::vector<real> buf;
  if (buf.size() < n) buf.resize(n);
  return buf.data();
}

// ∛x for a positive normal x (2⁻¹⁰⁰⁰ ≤ x ≤ 2¹⁰⁰⁰) without a library call or a branch, so that a
// loop over cells vectorises: an exponent-thirding first guess (3 % off) and three Halley steps
// y ← y (y³ + 2x)/(y³ + x + y³), the error cubed by each, to about an ulp. A spectral radius is
// |q·S| + c|S| > 0 on any valid grid and state; a non-finite x gives NaN, which the solver's state
// check reports.
SG_INLINE inline real cbrt_positive(real x) {
  // The bits of x divided by 3 in floating point (the integer division has no vector form).
  const auto b = std::bit_cast<std::int64_t>(x);
  real y = std::bit_cast<real>(std::int64_t(real(b) * (1.0 / 3)) + 0x2A9F7893782DA1CEll);
  for (int n = 0; n < 3; ++n) {
    const real y3 = y * y * y;
    y = y * (y3 + 2 * x) / (2 * y3 + x);
  }
  return y;
}

// λ_D and λ_D^σ (σ = ⅔ as ∛(λ²), far cheaper than std::pow) of n cells from flat index c0, the
// cells' velocities and sound speeds in q and cs; the powers are added to sum.
template <bool Moving, bool TwoThirds>
SG_INLINE inline void radius_line(const std::array<const real*, 3>& S, const real* om, long s,
                                  real sigma, long c0, int n, const real* const* q, const real* cs,
                                  real* __restrict lam, real* __restrict pw, real* __restrict sum) {
  const real *sx = S[0] + c0, *sy = S[1] + c0, *sz = S[2] + c0;
  const real *qx = q[0], *qy = q[1], *qz = q[2];
  lam += c0;
  SG_SIMD
  for (int i = 0; i < n; ++i) {
    // |q·S − ω| + c|S| on the mean face of the cell, ω the face volume rate of a moving grid
    const real mx = 0.5 * (sx[i] + sx[i + s]), my = 0.5 * (sy[i] + sy[i + s]),
               mz = 0.5 * (sz[i] + sz[i + s]);
    real u = qx[i] * mx + qy[i] * my + qz[i] * mz;
    if constexpr (Moving) u -= 0.5 * (om[c0 + i] + om[c0 + i + s]);
    const real l = std::abs(u) + cs[i] * std::sqrt(mx * mx + my * my + mz * mz);
    lam[i] = l;
    pw[i] = TwoThirds ? cbrt_positive(l * l) : std::pow(l, sigma);
    sum[i] += pw[i];
  }
}

}  // namespace

void spectral_radii(Level& lv, const FlowParams& fp) {
  const real gamma = fp.gas.gamma, sigma = fp.diss.sigma;
  const bool two_thirds = sigma == 2.0 / 3;
  for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib) {
    if (!lv.mine(int(ib))) continue;
    const FlowBlock& b = lv.blocks[ib];
    OperatorWork& o = lv.op[ib];
    const Layout& L = b.lay();
    const int ni = L.n.i, nj = L.n.j;
    const real *r = b.W.c[0].data(), *mx = b.W.c[1].data(), *my = b.W.c[2].data(),
               *mz = b.W.c[3].data(), *e = b.W.c[4].data();
    par::for_lines(nj * L.n.k, L.interior().count(), [&](int line) {
      const long c0 = L.idx(0, line % nj, line / nj);
      // Cell line buffers: q, c, Σ λ^σ and λ_d^σ per direction.
      real* m = line_scratch(std::size_t(8) * ni);
      real* const q[3] = {m, m + ni, m + 2 * ni};
      real *cs = m + 3 * ni, *sum = m + 4 * ni, *pw[3] = {m + 5 * ni, m + 6 * ni, m + 7 * ni};
      SG_SIMD
      for (int i = 0; i < ni; ++i) {
        const long c = c0 + i;
        const real inv_rho = 1 / r[c];
        const real u = mx[c] * inv_rho, v = my[c] * inv_rho, w = mz[c] * inv_rho;
        const real p = (gamma - 1) * (e[c] - 0.5 * r[c] * (u * u + v * v + w * w));
        q[0][i] = u, q[1][i] = v, q[2][i] = w;
        cs[i] = std::sqrt(gamma * p * inv_rho);
        sum[i] = 0;
      }
      for (int d = 0; d < 3; ++d) {
        real* lam = o.lam[d].data();
        if (!b.geo.active[d]) {
          for (int i = 0; i < ni; ++i) lam[c0 + i] = 0;
          continue;
        }
        const std::array<const real*, 3> S{b.geo.S[d][0].data(), b.geo.S[d][1].data(),
                                           b.geo.S[d][2].data()};
        const real* om = b.geo.omega[d].empty() ? nullptr : b.geo.omega[d].data();
        const long s = L.stride(d);
        const auto run = [&]<bool Moving, bool TwoThirds>() {
          radius_line<Moving, TwoThirds>(S, om, s, sigma, c0, ni, q, cs, lam, pw[d], sum);
        };
        if (om)
          two_thirds ? run.template operator()<true, true>()
                     : run.template operator()<true, false>();
        else
          two_thirds ? run.template operator()<false, true>()
                     : run.template operator()<false, false>();
      }
      // Martinelli's scaling φ_d = 1 + Σ_{e≠d} (λ_e/λ_d)^σ = Σ_e λ_e^σ / λ_d^σ (active e), so
      // that the dissipation of a stretched cell follows the larger spectral radius: one power
      // per direction instead of one per pair.
      for (int d = 0; d < 3; ++d) {
        real* __restrict phi = o.scale[d].data() + c0;
        const real* p = pw[d];
        if (b.geo.active[d]) {
          SG_SIMD
          for (int i = 0; i < ni; ++i) phi[i] = sum[i] / p[i];
        } else {
          for (int i = 0; i < ni; ++i) phi[i] = 1;
        }
      }
    });
  }
  // Ghosts: zero gradient at boundaries, the neighbour's value (direction mapped) across
  // connections.
  for (const auto& bf : lv.boundaries) {
    const FaceView& v = bf.view;
    if (!lv.mine(v.block) || !lv.blocks[v.block].geo.active[side_dir(v.side)]) continue;
    OperatorWork& o = lv.op[v.block];
    each_face_cell(v, [&](int l, int m) {
      for (int d = 0; d < 3; ++d)
        for (int g = 1; g <= NG; ++g) {
          o.lam[d][v.ghost(l, m, g)] = o.lam[d][v.interior(l, m, 1)];
          o.scale[d][v.ghost(l, m, g)] = o.scale[d][v.interior(l, m, 1)];
        }
    });
  }
  par::exchange_directional(lv.halo, [&](int b, int d) { return lv.op[b].lam[d].data(); });
  par::exchange_directional(lv.halo, [&](int b, int d) { return lv.op[b].scale[d].data(); });
}

namespace {

// ---------------------------------------------------------------------------------------------
// The residual sweep. Every face flux is computed once and differenced into the two cells it
// separates while it is still in a buffer: no face-flux arrays in memory, no separate
// accumulation passes. The quantities of a cell that both of its d-faces need (the velocity
// q = m/ρ of the convective projection and the pressure sensor ν) are computed once per face line
// into cell line buffers. Inner loops run along i (contiguous) and are vectorisable; the kind of
// dissipation and a moving grid are template parameters, so they hold no branches.
//
// The three directions go in one march along j through the k planes, so that W is read, and Rc
// and Rd are written, once per call: per cell line its i faces, then the j faces that
// complete it, then the k faces above it, whose fluxes a plane buffer keeps for the cell line
// above (see march).

enum class Diss { None, FirstOrder, Scalar, Matrix };

// The arrays of a block the sweep in direction D reads.
struct SweepIn {
  const real* w[NVAR];
  const real* p;
  const real* S[3];   // S_D components
  const real* omega;  // face volume rates ω_D (moving grid) or nullptr
  const real* lam;    // λ_D
  const real* phi;    // φ_D
};

// Cell quantities of one line of cells, shared by the cells' two faces normal to D.
struct CellLine {
  real *u, *v, *w, *nu;
};

// Fluxes of one line of faces: convective and dissipative.
struct FaceLine {
  real* c[NVAR];
  real* d[NVAR];
  FaceLine shifted(int o) const {
    FaceLine f = *this;
    for (int q = 0; q < NVAR; ++q) f.c[q] += o, f.d[q] += o;
    return f;
  }
};

// Where the differences go: acc ← (first ? 0 : acc) + ΔF, or on the last direction with β ≠ 1
// blend ← β (acc + ΔF) + (1 − β) blend (acc holding the earlier directions, unless first).
struct Target {
  real* acc[NVAR];
  real* blend[NVAR];  // nullptr unless this direction blends
  bool first = true;
  real beta = 1;
};

// q = m/ρ and ν along s for n cells from flat index c0.
template <Diss K>
SG_INLINE inline void cell_line(const SweepIn& a, long c0, long s, int n, const CellLine& o) {
  const real *r = a.w[0] + c0, *mx = a.w[1] + c0, *my = a.w[2] + c0, *mz = a.w[3] + c0;
  const real* p = a.p + c0;
  real* __restrict u = o.u, * __restrict v = o.v, * __restrict w = o.w, * __restrict nu = o.nu;
  SG_SIMD
  for (int i = 0; i < n; ++i) {
    const real ir = 1 / r[i];
    u[i] = mx[i] * ir;
    v[i] = my[i] * ir;
    w[i] = mz[i] * ir;
    if constexpr (K == Diss::Scalar || K == Diss::Matrix)
      nu[i] = pressure_sensor(p[i - s], p[i], p[i + s]);
  }
}

// Fluxes of n faces from flat index r0 (between cells r − s and r), the left cells' quantities
// in cl, the right ones' in cr (index i for face i). Every pointer is a local of the loop, so the
// vectoriser sees plain strided arrays.
template <Diss K, bool Moving>
SG_INLINE inline void face_line(const SweepIn& a, const FlowParams& fp, long r0, long s, int n,
                                const CellLine& cl, const CellLine& cr, const FaceLine& f) {
  const DissipationParams prm = fp.diss;
  const Gas gas = fp.gas;
  const real *w0 = a.w[0] + r0, *w1 = a.w[1] + r0, *w2 = a.w[2] + r0, *w3 = a.w[3] + r0,
             *w4 = a.w[4] + r0, *p = a.p + r0;
  const real *sx = a.S[0] + r0, *sy = a.S[1] + r0, *sz = a.S[2] + r0;
  const real* om = Moving ? a.omega + r0 : nullptr;
  const real *lam = a.lam + r0, *phi = a.phi + r0;
  const real *ul = cl.u, *vl = cl.v, *wl_ = cl.w, *nul = cl.nu;
  const real *ur = cr.u, *vr = cr.v, *wr_ = cr.w, *nur = cr.nu;
  real* __restrict c0 = f.c[0], * __restrict c1 = f.c[1], * __restrict c2 = f.c[2], * __restrict c3 = f.c[3], * __restrict c4 = f.c[4];
  real* __restrict d0 = f.d[0], * __restrict d1 = f.d[1], * __restrict d2 = f.d[2], * __restrict d3 = f.d[3], * __restrict d4 = f.d[4];
  const auto at = [&](long c) SG_INLINE { return State{{w0[c], w1[c], w2[c], w3[c], w4[c]}}; };
  SG_IVDEP
  for (int i = 0; i < n; ++i) {
    const long l = i - s;  // offsets from r0: the face's right cell is i, its left cell i − s
    const Vec3 S{sx[i], sy[i], sz[i]};
    const State wl = at(l), wr = at(i);
    const real Ul = ul[i] * S.x + vl[i] * S.y + wl_[i] * S.z;
    const real Ur = ur[i] * S.x + vr[i] * S.y + wr_[i] * S.z;
    // G·S = F(W)·S − ω W on a face sweeping the volume rate ω (DESIGN.md §2).
    State fc = 0.5 * (flux(wl, p[l], Ul, S) + flux(wr, p[i], Ur, S));
    if constexpr (Moving) fc = fc - (0.5 * om[i]) * (wl + wr);
    c0[i] = fc.v[0], c1[i] = fc.v[1], c2[i] = fc.v[2], c3[i] = fc.v[3], c4[i] = fc.v[4];
    if constexpr (K != Diss::None) {
      State fd;
      if constexpr (K == Diss::FirstOrder) {
        fd = (0.5 * (lam[l] * phi[l] + lam[i] * phi[i])) * (prm.k2_coarse * (wr - wl));
      } else {
        const State x = jst_combination(at(l - s), wl, wr, at(i + s), nul[i], nur[i], prm);
        if constexpr (K == Diss::Scalar) {
          fd = (0.5 * (lam[l] * phi[l] + lam[i] * phi[i])) * x;
        } else {
          const real w = Moving ? om[i] : 0.0;
          fd = (0.5 * (phi[l] + phi[i])) * matrix_abs(0.5 * (wl + wr), S, x, gas, prm, w);
        }
      }
      d0[i] = fd.v[0], d1[i] = fd.v[1], d2[i] = fd.v[2], d3[i] = fd.v[3], d4[i] = fd.v[4];
    }
  }
}

// One component: the n cells from c0 take hi − lo (the flux out of the high face minus the flux
// in through the low face).
SG_INLINE inline void difference(const Target& t, int q, long c0, const real* hi, const real* lo,
                                 int n) {
  real* __restrict acc = t.acc[q] + c0;
  if (t.blend[q]) {
    real* __restrict bl = t.blend[q] + c0;
    const real b = t.beta, b1 = 1 - t.beta;
    if (t.first) {
      SG_SIMD
      for (int i = 0; i < n; ++i) bl[i] = b * (hi[i] - lo[i]) + b1 * bl[i];
    } else {
      SG_SIMD
      for (int i = 0; i < n; ++i) bl[i] = b * (acc[i] + (hi[i] - lo[i])) + b1 * bl[i];
    }
  } else if (t.first) {
    SG_SIMD
    for (int i = 0; i < n; ++i) acc[i] = hi[i] - lo[i];
  } else {
    SG_SIMD
    for (int i = 0; i < n; ++i) acc[i] = acc[i] + (hi[i] - lo[i]);
  }
}

template <Diss K>
SG_INLINE inline void difference(const Target& rc, const Target& rd, long c0, const FaceLine& hi,
                                 const FaceLine& lo, int n) {
  for (int q = 0; q < NVAR; ++q) difference(rc, q, c0, hi.c[q], lo.c[q], n);
  if constexpr (K != Diss::None)
    for (int q = 0; q < NVAR; ++q) difference(rd, q, c0, hi.d[q], lo.d[q], n);
}

// Carves the per-thread scratch into lines of width w (two wider than w): cell lines 0 and 1
// (the j faces' lower and upper cells), 2 (the i line, or the k faces' lower cells) and 3 (the k
// faces' upper cells); face lines 0 and 1 (j) and 2 (i, or k); and nb face lines `below`, one
// per j line of a plane, for the k faces under the cell lines the march reaches next.
struct LineBuffers {
  CellLine cell[4];
  FaceLine face[3];
  FaceLine* below = nullptr;
  LineBuffers(int w, int nb) {
    const std::size_t wl = std::size_t(w) + 2;
    real* m = line_scratch(wl * (4 * 4 + (3 + std::size_t(nb)) * 2 * NVAR));
    for (auto& c : cell) {
      c = {m, m + wl, m + 2 * wl, m + 3 * wl};
      m += 4 * wl;
    }
    const auto carve = [&](FaceLine& f) {
      for (int q = 0; q < NVAR; ++q) {
        f.c[q] = m, m += wl;
        f.d[q] = m, m += wl;
      }
    };
    for (auto& f : face) carve(f);
    thread_local std::vector<FaceLine> lines;  // grown on the first pass over a level only
    if (lines.size() < std::size_t(nb)) lines.resize(nb);
    below = lines.data();
    for (int j = 0; j < nb; ++j) carve(below[j]);
  }
};

// The inputs of the sweep in direction d.
SweepIn sweep_inputs(const FlowBlock& b, const OperatorWork& o, int d, bool moving) {
  SweepIn a;
  for (int q = 0; q < NVAR; ++q) a.w[q] = b.W.c[q].data();
  a.p = b.p.data();
  for (int x = 0; x < 3; ++x) a.S[x] = b.geo.S[d][x].data();
  a.omega = moving ? b.geo.omega[d].data() : nullptr;
  a.lam = o.lam[d].data();
  a.phi = o.scale[d].data();
  return a;
}

// Where the differences of one direction go (convective, dissipative).
struct Targets {
  Target c, d;
};

// The march of one block over the active directions I, J, Kd (targets t[0], t[1], t[2]). A unit
// of work is a run of consecutive k planes (as many runs as threads when the k faces are active,
// else one per plane) and, when there are fewer than 8 planes (a 2D slab), a chunk of i, so that
// every thread has work. Through each plane k the march goes along j; at step jd
//   i: the i faces of cell line jd (cells i0 − 1..i0 + n → faces i0..i0 + n → cells
//      i0..i0 + n − 1) go into R, the line's first differences;
//   j: the face line at jd is differenced with the one at jd − 1 into cell line jd − 1, whose R
//      is still in cache;
//   k: the cell line just completed in i and j takes the k faces above it minus those below,
//      which `below` has kept since plane k − 1; the ones above take their place.
// So every cell takes its i, then its j, then its k differences, whatever the units. A face on a
// unit boundary (an i face between chunks, the k faces under a run's first plane) is computed by
// both units, to the same bits: results do not depend on the number of threads.
template <bool I, bool J, bool Kd, Diss K, bool Moving>
void march(const FlowBlock& b, const OperatorWork& o, const FlowParams& fp,
           const std::array<const Targets*, 3>& t) {
  const Layout& L = b.lay();
  const long sj = L.stride(1), sk = L.stride(2);
  const SweepIn ai = I ? sweep_inputs(b, o, 0, Moving) : SweepIn{};
  const SweepIn aj = J ? sweep_inputs(b, o, 1, Moving) : SweepIn{};
  const SweepIn ak = Kd ? sweep_inputs(b, o, 2, Moving) : SweepIn{};
  const int ni = L.n.i, nj = L.n.j, nk = L.n.k;
  const long points = L.interior().count();
  const int chunks = nk >= 8 ? 1 : std::min((8 + nk - 1) / nk, (ni + 15) / 16);
  const int width = (ni + chunks - 1) / chunks;
  const int runs = Kd ? std::clamp(par::workers(points) / chunks, 1, nk) : nk;
  par::for_lines(runs * chunks, points, [&](int u) {
    const int i0 = (u % chunks) * width, n = std::min(width, ni - i0);
    if (n <= 0) return;
    const int run = u / chunks;
    const int k0 = int(long(run) * nk / runs), k1 = int(long(run + 1) * nk / runs);
    LineBuffers buf(width, Kd ? nj : 0);
    const auto at = [&](int j, int k) { return L.idx(i0, j, k); };
    // The fluxes of the k faces under cell line (j, k) into f.
    const auto k_faces = [&](int j, int k, const FaceLine& f) SG_INLINE {
      cell_line<K>(ak, at(j, k - 1), sk, n, buf.cell[2]);
      cell_line<K>(ak, at(j, k), sk, n, buf.cell[3]);
      face_line<K, Moving>(ak, fp, at(j, k), sk, n, buf.cell[2], buf.cell[3], f);
    };
    const auto k_step = [&](int j, int k) SG_INLINE {
      k_faces(j, k + 1, buf.face[2]);
      difference<K>(t[2]->c, t[2]->d, at(j, k), buf.face[2], buf.below[j], n);
      std::swap(buf.below[j], buf.face[2]);
    };
    if constexpr (Kd)
      for (int j = 0; j < nj; ++j) k_faces(j, k0, buf.below[j]);
    for (int k = k0; k < k1; ++k) {
      if constexpr (J) cell_line<K>(aj, at(-1, k), sj, n, buf.cell[0]);
      for (int jd = 0; jd <= nj; ++jd) {
        const long r0 = at(jd, k);
        if constexpr (I) {
          if (jd < nj) {
            // Cell i at buffer index i − i0 + 1: face i has its left cell at i − i0, its right
            // at i − i0 + 1.
            const CellLine& cl = buf.cell[2];
            cell_line<K>(ai, r0 - 1, 1, n + 2, cl);
            const CellLine cr{cl.u + 1, cl.v + 1, cl.w + 1, cl.nu + 1};
            face_line<K, Moving>(ai, fp, r0, 1, n + 1, cl, cr, buf.face[2]);
            difference<K>(t[0]->c, t[0]->d, r0, buf.face[2].shifted(1), buf.face[2], n);
          }
        }
        if constexpr (J) {
          cell_line<K>(aj, r0, sj, n, buf.cell[1]);
          face_line<K, Moving>(aj, fp, r0, sj, n, buf.cell[0], buf.cell[1], buf.face[1]);
          if (jd > 0) {
            difference<K>(t[1]->c, t[1]->d, r0 - sj, buf.face[1], buf.face[0], n);
            if constexpr (Kd) k_step(jd - 1, k);
          }
          std::swap(buf.cell[0], buf.cell[1]);
          std::swap(buf.face[0], buf.face[1]);
        } else if constexpr (Kd) {
          if (jd < nj) k_step(jd, k);
        }
      }
    }
  });
}

// t[d]: the targets of direction d, nullptr when it is inactive.
template <Diss K, bool Moving>
void sweeps(const FlowBlock& b, const OperatorWork& o, const FlowParams& fp,
            const std::array<const Targets*, 3>& t) {
  const auto run = [&]<bool I, bool J, bool Kd>() { march<I, J, Kd, K, Moving>(b, o, fp, t); };
  switch ((t[0] ? 1 : 0) | (t[1] ? 2 : 0) | (t[2] ? 4 : 0)) {
    case 1:
      return run.template operator()<true, false, false>();
    case 2:
      return run.template operator()<false, true, false>();
    case 3:
      return run.template operator()<true, true, false>();
    case 4:
      return run.template operator()<false, false, true>();
    case 5:
      return run.template operator()<true, false, true>();
    case 6:
      return run.template operator()<false, true, true>();
    case 7:
      return run.template operator()<true, true, true>();
    default:
      return;  // no active direction
  }
}

void sweeps(const FlowBlock& b, const OperatorWork& o, const FlowParams& fp, bool dissipation,
            const std::array<const Targets*, 3>& t) {
  // A moving grid has face volume rates on every active direction (the march reads them for all
  // directions or for none).
  bool moving = false, fixed = false;
  for (int d = 0; d < 3; ++d)
    if (t[d]) (b.geo.omega[d].empty() ? fixed : moving) = true;
  if (moving && fixed)
    throw std::logic_error("residual: face volume rates on some active directions only");
  const auto run = [&]<Diss K>() {
    moving ? sweeps<K, true>(b, o, fp, t) : sweeps<K, false>(b, o, fp, t);
  };
  if (!dissipation)
    run.template operator()<Diss::None>();
  else if (fp.diss.first_order)
    run.template operator()<Diss::FirstOrder>();
  else if (fp.diss.kind == DissipationParams::Kind::Matrix)
    run.template operator()<Diss::Matrix>();
  else
    run.template operator()<Diss::Scalar>();
}

}  // namespace

void residual(Level& lv, const FlowParams& fp, bool dissipation, real beta) {
  for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib) {
    if (!lv.mine(int(ib))) continue;
    const FlowBlock& b = lv.blocks[ib];
    OperatorWork& o = lv.op[ib];
    // Rc takes the convective differences. The dissipative ones go straight into Rd when β = 1;
    // otherwise they are summed in R (scratch) and the last direction blends
    // Rd ← β D + (1 − β) Rd. The first active direction writes, the others add.
    std::array<Targets, 3> t;
    std::array<const Targets*, 3> active{};
    int last = -1;
    for (int d = 0; d < 3; ++d)
      if (b.geo.active[d]) last = d;
    bool first = true;
    for (int d = 0; d <= last; ++d) {
      if (!b.geo.active[d]) continue;
      for (int q = 0; q < NVAR; ++q) {
        t[d].c.acc[q] = o.Rc.c[q].data();
        t[d].c.blend[q] = nullptr;
        t[d].d.acc[q] = beta == 1 ? o.Rd.c[q].data() : o.R.c[q].data();
        t[d].d.blend[q] = d == last && beta != 1 ? o.Rd.c[q].data() : nullptr;
      }
      t[d].c.first = t[d].d.first = first;
      t[d].d.beta = beta;
      active[d] = &t[d];
      first = false;
    }
    sweeps(b, o, fp, dissipation, active);
  }
}

void evaluate(Level& lv, const FlowParams& fp, const Evaluation& e) {
  fill_ghosts(lv, fp);
  if (e.radii) spectral_radii(lv, fp);
  residual(lv, fp, e.dissipation, e.beta);
}

const char* kernel_isa() {
#if defined(__AVX512F__)
  return "AVX-512";
#elif defined(__AVX2__)
  return "AVX2";
#elif defined(__AVX__)
  return "AVX";
#elif defined(__SSE2__)
  return "SSE2";
#else
  return "scalar";
#endif
}

}  // namespace sg
