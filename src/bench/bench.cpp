#include "bench/bench.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench/peak.hpp"
#include "core/error.hpp"
#include "io/case_setup.hpp"
#include "io/files.hpp"
#include "io/output.hpp"
#include "solver/multigrid.hpp"

namespace sg::bench {

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of the calling thread. With one thread it is the solver's own time, free of the time
// the thread spent descheduled, so it stays meaningful on a machine shared with other work.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Best wall time (and, separately, best CPU time of the calling thread) of `reps` calls of f
// after one untimed warm-up call (first touch of the arrays, thread start-up, branch history).
struct Seconds {
  double wall, cpu;
};

template <class F>
Seconds best_seconds(int reps, F&& f) {
  f();
  Seconds best{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    f();
    best.cpu = std::min(best.cpu, thread_cpu_seconds() - c0);
    best.wall = std::min(best.wall, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Machine bandwidth: STREAM triad.

// a[i] = b[i] + s c[i] on three arrays of 2^25 doubles (768 MiB together, far beyond any cache),
// split into static chunks by the dispatcher. Counted as STREAM counts it: 24 bytes per element
// (read b and c, write a). The write-allocate read of a that an ordinary store also causes is not
// counted, so the memory bus carries 32/24 of the reported figure; the solver byte model below
// counts its writes the same way, so the two are comparable.
class Triad {
 public:
  static constexpr long kElements = 1L << 25;
  static constexpr int kBytesPerElement = 24;

  Triad() : a_(new double[kElements]), b_(new double[kElements]), c_(new double[kElements]) {
    // First touch with the partition of the timed loop, so that pages sit near their thread.
    over([&](long lo, long hi) {
      for (long i = lo; i < hi; ++i) a_[i] = 0, b_[i] = 1, c_[i] = 2;
    });
  }

  // Best of `reps` timed sweeps, in GB/s (10^9 bytes per second).
  double gbps(int threads, int reps) {
    par::set_threads(threads);
    const double s = 3;
    double* __restrict a = a_.get();
    const double* __restrict b = b_.get();
    const double* __restrict c = c_.get();
    const double t = best_seconds(reps, [&] {
                       over([&](long lo, long hi) {
                         for (long i = lo; i < hi; ++i) a[i] = b[i] + s * c[i];
                       });
                       benchmark::ClobberMemory();
                     }).wall;
    if (a[kElements / 2] != 7) throw std::logic_error("triad: wrong result");
    return double(kBytesPerElement) * kElements / t * 1e-9;
  }

 private:
  static constexpr long kChunk = 1L << 15;  // 256 KiB per array and chunk
  template <class F>
  void over(F&& f) {
    par::for_lines(int(kElements / kChunk), kElements,
                   [&](int l) { f(l * kChunk, (l + 1) * kChunk); });
  }
  std::unique_ptr<double[]> a_, b_, c_;
};

// ---------------------------------------------------------------------------------------------
// Test problem.

// A smooth curvilinear box of n³ cells (sheared, curved, non-orthogonal, like the tests'
// curved_map): slip wall on k = 0, far field on the other five faces.
Grid bench_grid(int n) {
  Grid g;
  Block b;
  b.name = "bench";
  b.cells = {n, n, n};
  b.nodes.resize(std::size_t(n + 1) * (n + 1) * (n + 1));
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const real s = real(i) / n, t = real(j) / n, u = real(k) / n;
        b.node(i, j, k) = {s + 0.1 * std::sin(3 * t) + 0.05 * u,
                           t + 0.15 * s * s + 0.1 * std::sin(2 * u), u + 0.1 * s * t};
      }
  g.blocks.push_back(std::move(b));
  for (int s = 0; s < 6; ++s) {
    const bool wall = Side(s) == Side::KMin;
    g.patches.push_back({0, whole_face(g.blocks[0], Side(s)),
                         wall ? BcType::Wall : BcType::Farfield, wall ? "wall" : "farfield"});
  }
  return g;
}

// Free stream plus a smooth density/pressure pulse with a swirl inside the block, so that the
// pressure switch, the eigenvalue limiters of the matrix dissipation and the far-field Riemann
// invariants all see non-trivial states (a uniform state would make the JST terms vanish).
void set_initial_state(Level& lv, const FlowParams& fp) {
  for (auto& b : lv.blocks) {
    const Layout& L = b.lay();
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i) {
          const Vec3 r = b.geo.centre[b.interior_index(i, j, k)] - Vec3{0.55, 0.6, 0.5};
          const real g = std::exp(-dot(r, r) / 0.04);
          Primitive s = fp.inf;
          s.rho *= 1 + 0.1 * g;
          s.p *= 1 + 0.3 * g;
          s.q += g * Vec3{-r.y, r.x, 0.5 * r.z};
          b.W.set(L.idx(i, j, k), to_conservative(s, fp.gas));
        }
  }
}

FlowParams bench_flow(DissipationParams::Kind kind) {
  FlowParams fp;
  fp.inf = freestream(0.5, 2.0, 1.0, fp.gas);
  fp.diss.kind = kind;
  return fp;
}

std::vector<Field> snapshot(const Level& lv) {
  std::vector<Field> s;
  for (const auto& b : lv.blocks) s.push_back(b.W);
  return s;
}

void restore(Level& lv, const std::vector<Field>& s) {
  for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib) lv.blocks[ib].W = s[ib];
}

// ---------------------------------------------------------------------------------------------
// Byte and flop model of one residual evaluation (fill_ghosts + spectral_radii + residual with
// dissipation, β = 1) on a grid at rest, read off src/solver/operator.cpp (a moving grid also
// reads the face volume rates ω_d, one more array per direction in face fluxes and radii).
//
// Counting rules. Every distinct double array a loop touches costs 8 bytes per loop point, read
// or written (a read-modify-write array counts twice); writes carry no write-allocate read, as in
// the triad. Neighbours along i, j and k (W at l − s and r + s, S at c + s) are assumed to come
// from cache: the march goes one i line at a time along j through the k planes and keeps about
// four i lines of W and p per plane live, in four planes (the k faces reach from k − 1 to k + 2),
// and the i line whose Rc and Rd the j and k faces complete is one of them. The line buffers of
// the march (cell velocities and sensors, three lines of face fluxes: 46 lines of nᵢ + 2 doubles
// per thread) live in L1, and its plane of k-face fluxes (10 lines per j line) in L2 and L3;
// neither is memory traffic. Loops over boundary faces (ghost states, ghost spectral radii) are
// O(n²) and left out. Flops are counted from the source with +, −, ×, ÷, √, |·|, max and pow one
// flop each (pow, ÷ and √ cost far more cycles than one); the cube root of the directional
// scaling is counted as its first guess and three Halley steps.
struct LoopCost {
  std::string loop;
  double extent;      // loop points per interior cell (ghost layers and the extra face included)
  int reads, writes;  // distinct double arrays
  double flops;       // per loop point
  double bytes_per_cell() const { return extent * 8.0 * (reads + writes); }
};

// Flops per loop point, counted from the source.
constexpr double kPressureFlops = 9;    // p = (γ−1)(E − ½|m|²/ρ)
constexpr double kCellStateFlops = 16;  // spectral_radii: 1/ρ, q, p, c
constexpr double kRadiusFlops = 21;     // per direction: ½(S_c + S_c+s) 6, |q·S| + c|S| 15
constexpr double kPowerFlops = 26;   // λ², ∛'s first guess (1) and three Halley steps (8 each)
constexpr double kScalingFlops = 2;  // per direction: Σ_e λ_e^σ (1) and its ratio (1)
constexpr double kCellLineFlops = 11;    // per cell and sweep: q = m/ρ (4), sensor ν (7)
constexpr double kConvectiveFlops = 38;  // q·S twice (10), F(W)·S twice (18), ½ sum (10)
constexpr double kJstFlops = 39;         // ε₂, ε₄ (4), ε₂ΔW − ε₄Δ³W (35)
constexpr double kScalarFlops = 9;       // face λφ (4) and its product with the difference (5)
constexpr double kMatrixFlops = 118;     // c and |S| (9), |A|X (102), φ (7)
constexpr double kDifferenceFlops = 2;   // per component: F(c + s) − F(c), added to R

std::vector<LoopCost> residual_loops(const Layout& L, const std::array<bool, 3>& active,
                                     bool matrix) {
  const double cells = double(L.interior().count());
  int na = 0;
  for (bool a : active) na += a;
  std::vector<LoopCost> v;
  // fill_ghosts: pressure over the whole layout, ghosts included.
  v.push_back({"fill_ghosts pressure", L.size / cells, NVAR, 1, kPressureFlops});
  // spectral_radii: W, S of the active directions (both faces of the cell from one array); λ_d,
  // φ_d of all three.
  v.push_back({"spectral_radii", 1, NVAR + 3 * na, 6,
               kCellStateFlops + (kRadiusFlops + kPowerFlops + kScalingFlops) * na});
  // The face side of a sweep reads W (5) and p once per face point, and per direction S_d (3)
  // and φ_d (matrix) or λ_d and φ_d (scalar); the cell quantities (q, ν) of the n_d + 2 cells of
  // a line are counted with the n_d + 1 faces. The cell side differences F(c + s) − F(c) of the
  // line buffers into Rc and (β = 1) Rd: written by the first direction, added to by the others.
  const int per_dir = 3 + (matrix ? 1 : 2);
  const double face_flops =
      kCellLineFlops + kConvectiveFlops + kJstFlops + (matrix ? kMatrixFlops : kScalarFlops);
  // All active directions in one march: W, p read and Rc, Rd written once (a cell line's R is
  // still in cache when its j and then its k differences add to it). The k faces compute the
  // cell quantities of both of their cells, so those of every cell twice.
  std::string dirs;
  double faces = 0, march_flops = 0;
  for (int d = 0; d < 3; ++d)
    if (active[d]) {
      dirs += "ijk"[d];
      faces += L.faces(d).count() / cells;
      march_flops += face_flops + (d == 2 ? kCellLineFlops : 0);
    }
  if (na > 0) {
    v.push_back({"march " + dirs + ": faces", faces / na, NVAR + 1 + na * per_dir, 0, march_flops});
    v.push_back({"march " + dirs + ": Rc, Rd", 1, 0, 2 * NVAR,
                 (1.0 + (na - 1) * kDifferenceFlops) * 2 * NVAR});
  }
  return v;
}

struct ResidualModel {
  std::vector<LoopCost> loops;
  double bytes = 0, flops = 0;  // per interior cell
  double minimal_bytes = 0;
};

// Minimal traffic of a residual: read W (5), the face area vectors of the active directions
// (3 each: every face is shared by two cells, so one face array per direction) and the volume;
// write R (5). Pressure, spectral radii, scaling and face fluxes are recomputed, never stored.
ResidualModel residual_model(const Layout& L, const std::array<bool, 3>& active, bool matrix) {
  ResidualModel m;
  m.loops = residual_loops(L, active, matrix);
  for (const auto& l : m.loops) {
    m.bytes += l.bytes_per_cell();
    m.flops += l.extent * l.flops;
  }
  int na = 0;
  for (bool a : active) na += a;
  m.minimal_bytes = 8.0 * (NVAR + 3 * na + 1 + NVAR);
  return m;
}

// ---------------------------------------------------------------------------------------------
// Solver timings.

// ns per (fine) interior cell: wall time, and CPU time of the calling thread (equal to the work
// with one thread; with several it leaves out the other threads and says little).
struct Timings {
  Seconds residual{}, residual_scalar{}, stage{}, wcycle{};
};

Timings time_solver(Multigrid& mg, const FlowParams& fp, const FlowParams& fp_scalar,
                    const RkParams& rk, int threads) {
  par::set_threads(threads);
  Level& lv = mg.fine();
  const double ns = 1e9 / double(lv.cells);
  auto per_cell = [&](Seconds s, double share) {
    return Seconds{ns * s.wall / share, ns * s.cpu / share};
  };
  Timings t;
  // Best of many: with two threads one descheduled thread stalls the other at every barrier, and
  // an evaluation takes only tens of milliseconds.
  t.residual = per_cell(best_seconds(20, [&] { evaluate(lv, fp); }), 1);
  t.residual_scalar = per_cell(best_seconds(10, [&] { evaluate(lv, fp_scalar); }), 1);
  // One stage = one fifth of a full RK cycle: the cycle's once-per-cycle work (copy to W0,
  // spectral radii, time step, RMS) is shared out over its five stages, three of which evaluate
  // the dissipation.
  t.stage = per_cell(best_seconds(3, [&] { rk_cycle(lv, fp, rk); }), 5);
  t.wcycle = per_cell(best_seconds(3, [&] { mg.cycle(); }), 1);
  return t;
}

// ---------------------------------------------------------------------------------------------
// Thread independence.

struct Comparison {
  bool identical = true;
  long differing = 0;  // values that differ
  double max_abs = 0;  // largest difference
};

Comparison compare(const std::vector<Field>& a, const std::vector<Field>& b) {
  Comparison c;
  for (std::size_t ib = 0; ib < a.size(); ++ib)
    for (int q = 0; q < NVAR; ++q) {
      const auto &x = a[ib].c[q], &y = b[ib].c[q];
      if (std::memcmp(x.data(), y.data(), x.size() * sizeof(real)) == 0) continue;
      c.identical = false;
      for (std::size_t n = 0; n < x.size(); ++n)
        if (std::memcmp(&x[n], &y[n], sizeof(real)) != 0) {
          ++c.differing;
          c.max_abs = std::max(c.max_abs, std::abs(x[n] - y[n]));
        }
    }
  return c;
}

struct ThreadCheck {
  Comparison rk, wcycle;
};

// From one start state: `cycles` RK cycles, and separately one W-cycle, with 1 thread and with
// all, comparing every state array of the fine level bit for bit (ghosts included). A W-cycle is
// a function of the fine state alone (every other array is overwritten before it is read), so
// restoring W is enough.
ThreadCheck check_threads(Multigrid& mg, const FlowParams& fp, const RkParams& rk, int all,
                          int cycles) {
  Level& lv = mg.fine();
  const std::vector<Field> start = snapshot(lv);
  auto run = [&](int threads, const std::function<void()>& advance) {
    par::set_threads(threads);
    restore(lv, start);
    advance();
    return snapshot(lv);
  };
  const auto rk_run = [&] {
    for (int c = 0; c < cycles; ++c) rk_cycle(lv, fp, rk);
  };
  const auto mg_run = [&] { mg.cycle(); };
  ThreadCheck t;
  t.rk = compare(run(1, rk_run), run(all, rk_run));
  t.wcycle = compare(run(1, mg_run), run(all, mg_run));
  return t;
}

// ---------------------------------------------------------------------------------------------
// Machine description.

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      return p == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", p + 1));
    }
  return "unknown";
}

std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "GCC " __VERSION__;
#else
  return "unknown";
#endif
}

// 1, 5 and 15 minute load averages: other processes on the cores distort the timings (most of
// all the multi-threaded ones, whose barriers wait for a descheduled thread).
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return f ? a + " " + b + " " + c : "unknown";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// ---------------------------------------------------------------------------------------------
// Google Benchmark kernel suite (--kernels).

struct KernelContext {
  Grid grid;
  Level lv;
  FlowParams fp, fp_scalar;
  RkParams rk;
  std::vector<Field> start;
  long cells = 0;
};

void register_kernel(const std::string& name, KernelContext& ctx, int all,
                     std::function<void()> kernel, bool restore_state) {
  auto* bm = benchmark::RegisterBenchmark(
      name.c_str(), [&ctx, kernel, restore_state](benchmark::State& st) {
        par::set_threads(int(st.range(0)));
        for (auto _ : st) {
          if (restore_state) {  // rk_cycle advances W: every iteration from the same state
            st.PauseTiming();
            restore(ctx.lv, ctx.start);
            st.ResumeTiming();
          }
          kernel();
        }
        st.SetItemsProcessed(st.iterations() * ctx.cells);
        st.counters["time_per_cell"] =
            benchmark::Counter(double(ctx.cells), benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
      });
  bm->ArgName("threads")->Arg(1);
  if (all > 1) bm->Arg(all);
  bm->UseRealTime()->Unit(benchmark::kMillisecond);
}

int run_kernels(const BenchOptions& o, int n, int all) {
  KernelContext ctx;
  ctx.grid = bench_grid(n);
  ctx.fp = bench_flow(DissipationParams::Kind::Matrix);
  ctx.fp_scalar = bench_flow(DissipationParams::Kind::Scalar);
  ctx.lv = make_fine_level(ctx.grid, "bench grid", ctx.fp.inf, ctx.fp.gas);
  ctx.cells = ctx.lv.cells;
  set_initial_state(ctx.lv, ctx.fp);
  ctx.start = snapshot(ctx.lv);
  // Every array a kernel reads filled once, so that each kernel can run on its own.
  Level& lv = ctx.lv;
  evaluate(lv, ctx.fp);
  local_time_step(lv, ctx.rk);
  for (std::size_t ib = 0; ib < lv.blocks.size(); ++ib)
    for (int q = 0; q < NVAR; ++q)
      for (long c = 0; c < lv.blocks[ib].lay().size; ++c)
        lv.op[ib].R.c[q][c] = lv.op[ib].Rc.c[q][c] - lv.op[ib].Rd.c[q][c];

  const FlowParams &fp = ctx.fp, &fps = ctx.fp_scalar;
  register_kernel(
      "fill_ghosts", ctx, all, [&] { fill_ghosts(lv, fp); }, false);
  register_kernel(
      "spectral_radii", ctx, all, [&] { spectral_radii(lv, fp); }, false);
  register_kernel(
      "residual/convective", ctx, all, [&] { residual(lv, fp, false, 0.0); }, false);
  register_kernel(
      "residual/scalar", ctx, all, [&] { residual(lv, fps, true, 1.0); }, false);
  register_kernel(
      "residual/matrix", ctx, all, [&] { residual(lv, fp, true, 1.0); }, false);
  // Smoothing R in place again and again costs the same as smoothing it once.
  register_kernel(
      "smooth_residual", ctx, all, [&] { smooth_residual(lv, ctx.rk); }, false);
  register_kernel(
      "rk_cycle", ctx, all, [&] { rk_cycle(lv, fp, ctx.rk); }, true);

  std::vector<std::string> args{"stillgrid bench --kernels"};
  args.insert(args.end(), o.benchmark_args.begin(), o.benchmark_args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  int argc = int(argv.size());
  benchmark::Initialize(&argc, argv.data());
  if (benchmark::ReportUnrecognizedArguments(argc, argv.data())) return 1;
  fmt::print("stillgrid bench --kernels: {}³ = {} cells, {} thread(s) available, {}\n", n,
             ctx.cells, all, cpu_model());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  par::set_threads(all);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Report.

void print_table(const nlohmann::json& j, const ResidualModel& m) {
  const int threads = j["threads"];
  const std::string all = fmt::format("{} thread{}", threads, threads == 1 ? "" : "s");
  fmt::print("stillgrid bench: {} ({} logical CPUs), {}, built for {}\n",
             j["cpu"].get<std::string>(), j["logical_cpus"].get<int>(),
             j["compiler"].get<std::string>(), j["compiled_isa"].get<std::string>());
  fmt::print("block {}³ = {} cells (curvilinear box, wall + far field), {} dissipation, {}\n",
             j["block_cells_per_direction"].get<int>(), j["cells"].get<long>(),
             j["dissipation"].get<std::string>(), j["date"].get<std::string>());
  fmt::print("load average (1, 5, 15 min) at start {}, at end {}\n\n",
             j["load_average_at_start"].get<std::string>(),
             j["load_average_at_end"].get<std::string>());
  fmt::print("{:<40} {:>12} {:>12} {:>14}\n", "", "1 thread", all, "1 thread, CPU");
  // One row: 1 thread (wall), all threads (wall) and, where measured, 1 thread (its CPU time).
  auto row = [&](const char* what, const char* k1, const char* kall, const char* kcpu) {
    auto cell = [&](const char* k) { return k ? fmt::format("{:.1f}", j[k].get<double>()) : ""; };
    fmt::print("{:<40} {:>12} {:>12} {:>14}\n", what, cell(k1), cell(kall), cell(kcpu));
  };
  row("triad bandwidth [GB/s] (24 B/element)", "triad_GBps_1thread", "triad_GBps", nullptr);
  row("peak flop rate [GFLOP/s] (FMA = 2)", "peak_GFLOPs_1thread", "peak_GFLOPs", nullptr);
  row("residual, matrix diss. [ns/cell]", "residual_ns_per_cell_1thread", "residual_ns_per_cell",
      "residual_cpu_ns_per_cell_1thread");
  row("residual, scalar diss. [ns/cell]", "residual_scalar_ns_per_cell_1thread",
      "residual_scalar_ns_per_cell", "residual_scalar_cpu_ns_per_cell_1thread");
  row("RK stage = rk_cycle / 5 [ns/cell]", "stage_ns_per_cell_1thread", "stage_ns_per_cell",
      "stage_cpu_ns_per_cell_1thread");
  row("W-cycle, 3 levels [ns/fine cell]", "wcycle_ns_per_cell_1thread", "wcycle_ns_per_cell",
      "wcycle_cpu_ns_per_cell_1thread");
  row("residual flop rate [GFLOP/s]", "residual_GFLOPs_1thread", "residual_GFLOPs", nullptr);
  fmt::print("\nresidual model (per cell and evaluation, {} dissipation):\n",
             j["dissipation"].get<std::string>());
  for (const auto& l : m.loops)
    fmt::print("  {:<26} {:>6.3f} pts  {:>2} rd {:>2} wr  {:>7.1f} B  {:>6.1f} flop\n", l.loop,
               l.extent, l.reads, l.writes, l.bytes_per_cell(), l.extent * l.flops);
  fmt::print("  {:<26} {:>7.1f} B/cell, {:.0f} flop/cell\n", "implementation",
             j["residual_bytes_per_cell_model"].get<double>(),
             j["residual_flops_per_cell"].get<double>());
  fmt::print("  {:<26} {:>7.1f} B/cell (W, S of active directions, V in; R out)\n", "minimal",
             j["residual_bytes_per_cell_minimal"].get<double>());
  fmt::print(
      "  roofline bound (minimal bytes / triad, {}): {:.2f} ns/cell; measured residual is "
      "{:.1f}x it (target <= 3)\n",
      all, j["roofline_ns_per_cell"].get<double>(), j["residual_over_roofline"].get<double>());
  fmt::print("  implementation bytes / triad ({}): {:.2f} ns/cell\n", all,
             j["model_bytes_ns_per_cell"].get<double>());
  fmt::print(
      "  implementation flops / peak ({}): {:.2f} ns/cell; measured residual is {:.1f}x it\n\n",
      all, j["flop_floor_ns_per_cell"].get<double>(), j["residual_over_flop_floor"].get<double>());
  fmt::print("memory per cell (3-level multigrid): {:.0f} B\n",
             j["memory_bytes_per_cell"].get<double>());
  fmt::print("1 vs {}: bit identical: {} (RK cycles: {}, W-cycle: {})\n", all,
             j["bit_identical_threads"].get<bool>(), j["bit_identical_rk"].get<bool>(),
             j["bit_identical_wcycle"].get<bool>());
}

}  // namespace

// Cost of one physical step of each wall method on the CT5 case (cases/naca0012_ct5: its grid,
// multigrid and inner-iteration settings), in one run: from the same partly converged steady
// flow, `steps` steps of each method with a fixed number of inner W-cycles, so the two differ
// only by the work outside the cycles (moving grid: new grid, metrics, swept volumes and coarse
// levels every step; transpiration: the wall arrays) and, for transpiration2, by the Taylor term
// of its wall condition (once per step for the ghost cells, docs/theory.md (T.14), and at every
// evaluation of the loads).
nlohmann::json time_unsteady_methods(int steps, int inner) {
  const CaseConfig c = load_case(std::string(STILLGRID_SOURCE_DIR) + "/cases/naca0012_ct5");
  const Grid grid = make_case_grid(c);
  const FlowParams fp = make_flow_params(c);
  const ReferenceValues ref = make_reference(c);
  const PrescribedMotion motion = make_motion(c, fp);
  const MultigridParams mp = make_multigrid_params(c);
  Multigrid start(grid, "ct5", fp, c.rk, mp);
  start.set_reference(ref);
  for (int n = 0; n < 100; ++n) start.cycle();
  nlohmann::json j{{"case", "naca0012_ct5"},
                   {"cells", grid.cell_count()},
                   {"steps_timed", steps},
                   {"inner_cycles_per_step", inner},
                   {"steps_per_period", c.time.params.steps_per_period}};
  double wcycle = 0;
  const auto methods = {WallMethod::MovingGrid, WallMethod::Transpiration,
                        WallMethod::Transpiration2};
  auto key_of = [](WallMethod m) {
    std::string k = wall_method_name(m);
    std::replace(k.begin(), k.end(), '-', '_');
    return k;
  };
  for (auto method : methods) {
    Multigrid mg = start;
    UnsteadyParams up = c.time.params;
    up.method = method;
    up.inner_cycles = inner;
    up.inner_drop = 99;  // exactly `inner` cycles per step
    up.force_tol = 0;
    UnsteadySolver s(mg, grid, fp, ref, motion, up);
    s.step();  // the first (BDF1) step, untimed
    const double cpu0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int n = 0; n < steps; ++n) s.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = thread_cpu_seconds() - cpu0;
    const std::string key = key_of(method);
    j[key] = {{"seconds_per_step", wall / steps},
              {"seconds_per_period", wall / steps * up.steps_per_period},
              {"main_thread_cpu_seconds_per_step", cpu / steps}};
    if (wcycle == 0) {
      const auto w0 = std::chrono::steady_clock::now();
      for (int n = 0; n < 5; ++n) mg.cycle();
      wcycle = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() / 5;
    }
  }
  j["wcycle_seconds"] = wcycle;
  for (auto method : methods)
    j[key_of(method)]["outside_cycles_seconds_per_step"] =
        j[key_of(method)]["seconds_per_step"].get<double>() - inner * wcycle;
  // The second-order wall's cost against the first-order one, from the same run (CPU time of the
  // main thread, less noisy than wall time on a shared machine).
  j["transpiration2_over_transpiration"] =
      j["transpiration2"]["main_thread_cpu_seconds_per_step"].get<double>() /
      j["transpiration"]["main_thread_cpu_seconds_per_step"].get<double>();
  j["note"] =
      "same start, same grid and time step, fixed inner W-cycles per step; seconds_per_period = "
      "48 such steps (the case's own inner stop averages about 11 cycles per step for both)";
  return j;
}

int run_bench(const BenchOptions& o) {
  const int all = par::threads();
  const int n = o.cells > 0 ? o.cells : (o.kernels ? 64 : 100);
  if (n < 8 || n % 4 != 0)
    input_error("bench --cells {}: expected a multiple of 4 (three multigrid levels), at least 8",
                n);
  if (!o.kernels && !o.benchmark_args.empty())
    input_error("bench: unknown argument '{}' (Google Benchmark flags need --kernels)",
                o.benchmark_args.front());
  if (o.kernels) return run_kernels(o, n, all);

  const FlowParams fp = bench_flow(DissipationParams::Kind::Matrix);
  const FlowParams fp_scalar = bench_flow(DissipationParams::Kind::Scalar);
  const RkParams rk;  // defaults: CFL 3, residual smoothing on
  const std::string load_start = load_average();

  fmt::print("stillgrid bench: triad bandwidth ...\n");
  std::fflush(stdout);
  double triad_1 = 0, triad_all = 0;
  {
    Triad tr;
    triad_all = tr.gbps(all, 10);
    triad_1 = all > 1 ? tr.gbps(1, 10) : triad_all;
  }

  fmt::print("stillgrid bench: peak flop rate ...\n");
  std::fflush(stdout);
  const PeakFlops peak_all = peak_flops(all, 5);
  const PeakFlops peak_1 = all > 1 ? peak_flops(1, 5) : peak_all;

  fmt::print("stillgrid bench: building the {}³ block and 3 multigrid levels ...\n", n);
  std::fflush(stdout);
  par::set_threads(all);
  const Grid grid = bench_grid(n);
  Multigrid mg(grid, "bench grid", fp, rk, {3, 2});
  Level& lv = mg.fine();
  set_initial_state(lv, fp);
  const ResidualModel model = residual_model(lv.blocks[0].lay(), lv.blocks[0].geo.active, true);

  // Thread independence first, from the initial state, then the timings (which advance W).
  fmt::print("stillgrid bench: 1 vs {} threads, 3 RK cycles and 1 W-cycle ...\n", all);
  std::fflush(stdout);
  const ThreadCheck tc = check_threads(mg, fp, rk, all, 3);

  fmt::print("stillgrid bench: timing the solver ...\n");
  std::fflush(stdout);
  const Timings t_all = time_solver(mg, fp, fp_scalar, rk, all);
  const Timings t_1 = all > 1 ? time_solver(mg, fp, fp_scalar, rk, 1) : t_all;
  par::set_threads(all);
  const std::string load_end = load_average();
  std::string state = "ok";
  try {
    check_state(lv, fp.gas);
  } catch (const DivergenceError& e) {
    state = e.what();
  }

  nlohmann::json j;
  j["date"] = utc_now();
  j["cpu"] = cpu_model();
  j["logical_cpus"] = omp_get_num_procs();
  j["load_average_at_start"] = load_start;
  j["load_average_at_end"] = load_end;
  j["compiler"] = compiler();
  j["compiled_isa"] = kernel_isa();
  j["threads"] = all;
  j["cells"] = lv.cells;
  j["block_cells_per_direction"] = n;
  j["dissipation"] = "matrix";
  j["triad_GBps"] = triad_all;
  j["triad_GBps_1thread"] = triad_1;
  j["triad_bytes_per_array"] = Triad::kElements * 8;
  j["triad_note"] =
      "a = b + s*c, 3 arrays of 2^25 doubles, best of 10; 24 bytes per element "
      "(write-allocate not counted)";
  j["peak_GFLOPs"] = peak_all.gflops;
  j["peak_GFLOPs_1thread"] = peak_1.gflops;
  j["peak_note"] = fmt::format(
      "16 independent chains x = a*x + b per thread in {} ({} doubles per vector), a fused "
      "multiply-add counted as 2 flops, best of 5",
      peak_all.isa, peak_all.lanes);
  j["residual_bytes_per_cell_model"] = model.bytes;
  j["residual_bytes_per_cell_minimal"] = model.minimal_bytes;
  j["residual_flops_per_cell"] = model.flops;
  j["roofline_ns_per_cell"] = model.minimal_bytes / triad_all;  // B / (GB/s) = ns
  j["model_bytes_ns_per_cell"] = model.bytes / triad_all;
  j["flop_floor_ns_per_cell"] = model.flops / peak_all.gflops;  // flop / (GFLOP/s) = ns
  j["residual_ns_per_cell"] = t_all.residual.wall;
  j["residual_ns_per_cell_1thread"] = t_1.residual.wall;
  j["residual_cpu_ns_per_cell_1thread"] = t_1.residual.cpu;
  j["residual_over_roofline"] = t_all.residual.wall / (model.minimal_bytes / triad_all);
  j["residual_over_flop_floor"] = t_all.residual.wall / (model.flops / peak_all.gflops);
  j["residual_GFLOPs"] = model.flops / t_all.residual.wall;
  j["residual_GFLOPs_1thread"] = model.flops / t_1.residual.wall;
  j["residual_scalar_ns_per_cell"] = t_all.residual_scalar.wall;
  j["residual_scalar_ns_per_cell_1thread"] = t_1.residual_scalar.wall;
  j["residual_scalar_cpu_ns_per_cell_1thread"] = t_1.residual_scalar.cpu;
  j["stage_ns_per_cell"] = t_all.stage.wall;
  j["stage_ns_per_cell_1thread"] = t_1.stage.wall;
  j["stage_cpu_ns_per_cell_1thread"] = t_1.stage.cpu;
  j["stage_note"] = "full rk_cycle (5 stages, dissipation at 1, 3, 5, residual smoothing) / 5";
  j["wcycle_ns_per_cell"] = t_all.wcycle.wall;
  j["wcycle_ns_per_cell_1thread"] = t_1.wcycle.wall;
  j["wcycle_cpu_ns_per_cell_1thread"] = t_1.wcycle.cpu;
  j["timing_note"] =
      "best of several repetitions after a warm-up; *_ns_per_cell wall time, "
      "*_cpu_ns_per_cell_1thread CPU time of the one thread (robust to other load)";
  j["wcycle_note"] = "Multigrid::cycle(), 3 levels, gamma = 2, per fine cell";
  j["memory_bytes_per_cell"] = double(mg.memory_bytes()) / double(lv.cells);
  j["bit_identical_threads"] = tc.rk.identical && tc.wcycle.identical;
  j["bit_identical_rk"] = tc.rk.identical;
  j["bit_identical_wcycle"] = tc.wcycle.identical;
  j["bit_identical_note"] = fmt::format(
      "fine-level W (ghosts included) after 3 rk_cycle and after 1 W-cycle from the same state, "
      "1 vs {} threads; differing values: {} (RK, max |diff| {:.3g}), {} (W-cycle, max |diff| "
      "{:.3g})",
      all, tc.rk.differing, tc.rk.max_abs, tc.wcycle.differing, tc.wcycle.max_abs);
  j["state_after_bench"] = state;
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& l : model.loops)
    loops.push_back({{"loop", l.loop},
                     {"points_per_cell", l.extent},
                     {"arrays_read", l.reads},
                     {"arrays_written", l.writes},
                     {"bytes_per_cell", l.bytes_per_cell()},
                     {"flops_per_cell", l.extent * l.flops}});
  j["residual_model"] = {
      {"evaluation", "fill_ghosts + spectral_radii + residual(dissipation, beta = 1)"},
      {"implementation_rule",
       "8 B per distinct double array per loop point, read or written; neighbours from cache; "
       "no write-allocate; boundary-face loops (O(n^2)) not counted"},
      {"minimal_rule", "read W (5), face areas (3 per active direction), volume (1); write R (5)"},
      {"flop_rule", "+ - * / sqrt abs max pow counted as one flop each"},
      {"loops", loops}};

  fmt::print("stillgrid bench: one CT5 physical step of each wall method ...\n");
  std::fflush(stdout);
  j["unsteady_methods"] = time_unsteady_methods(6, 10);

  fmt::print("\n");
  print_table(j, model);
  {
    const auto& u = j["unsteady_methods"];
    fmt::print("CT5 ({} cells), {} inner W-cycles per step, {} threads:\n", u["cells"].get<long>(),
               u["inner_cycles_per_step"].get<int>(), all);
    for (const char* key : {"moving_grid", "transpiration", "transpiration2"})
      fmt::print(
          "  {:<14} {:7.4f} s per step ({:.4f} s outside the cycles), {:6.2f} s per period\n", key,
          u[key]["seconds_per_step"].get<double>(),
          u[key]["outside_cycles_seconds_per_step"].get<double>(),
          u[key]["seconds_per_period"].get<double>());
    fmt::print("  transpiration2 / transpiration: {:.3f} (main-thread CPU time per step)\n",
               u["transpiration2_over_transpiration"].get<double>());
  }
  if (state != "ok") fmt::print(stderr, "stillgrid bench: warning: {}\n", state);
  if (!o.json.empty()) {
    const auto dir = std::filesystem::path(o.json).parent_path();
    if (!dir.empty()) prepare_output_dir(dir.string());
    write_json(o.json, j);
    fmt::print("figures written to {}\n", o.json);
  }
  return 0;
}

}  // namespace sg::bench
