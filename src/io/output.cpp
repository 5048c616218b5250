#include "io/output.hpp"

#include <fmt/format.h>

#include "gridio/cgns_io.hpp"
#include "io/files.hpp"

namespace sg {

void write_history_csv(const std::string& path, const std::vector<CycleRecord>& h) {
  std::string s = "cycle,residual,drop_orders,CL,CD,CM,seconds\n";
  for (const auto& r : h)
    s += fmt::format("{},{:.10e},{:.6f},{:.10f},{:.10f},{:.10f},{:.4f}\n", r.cycle, r.residual,
                     r.drop, r.forces.CL, r.forces.CD, r.forces.CM, r.seconds);
  write_file_atomic(path, s);
}

void write_surface_csv(const std::string& path, const std::vector<SurfacePoint>& pts) {
  std::string s = "x,y,z,nx,ny,nz,Cp,entropy,patch\n";
  for (const auto& p : pts)
    s += fmt::format("{:.10f},{:.10f},{:.10f},{:.8f},{:.8f},{:.8f},{:.10f},{:.4e},{}\n", p.x.x,
                     p.x.y, p.x.z, p.normal.x, p.normal.y, p.normal.z, p.cp, p.entropy, p.patch);
  write_file_atomic(path, s);
}

void write_solution_cgns(const std::string& path, const Grid& g, const Level& fine,
                         const FlowParams& fp) {
  const char* names[] = {"Density",  "VelocityX", "VelocityY",   "VelocityZ",
                         "Pressure", "Mach",      "CoefPressure"};
  std::vector<CellField> fields(7);
  for (int f = 0; f < 7; ++f) fields[f].name = names[f];
  // A distributed run: the root gathers the other ranks' blocks and writes the one file.
  std::vector<Field> gathered;
  if (!fine.part.owner.empty()) {
    const int nb = int(fine.blocks.size());
    gathered.resize(nb);
    par::gather_to_root(fine.part, nb, [&](int ib) {
      Field& w = fine.mine(ib) ? const_cast<Field&>(fine.blocks[ib].W) : gathered[ib];
      std::vector<std::vector<real>*> a;
      for (auto& c : w.c) a.push_back(&c);
      return a;
    });
    if (!par::root()) return;
  }
  for (std::size_t ib = 0; ib < fine.blocks.size(); ++ib) {
    const FlowBlock& b = fine.blocks[ib];
    const Field& W = gathered.empty() || fine.mine(int(ib)) ? b.W : gathered[ib];
    const Layout& L = b.lay();
    std::vector<std::vector<double>> v(7, std::vector<double>(std::size_t(L.n.i) * L.n.j * L.n.k));
    long n = 0;
    for (int k = 0; k < L.n.k; ++k)
      for (int j = 0; j < L.n.j; ++j)
        for (int i = 0; i < L.n.i; ++i, ++n) {
          const Primitive pr = to_primitive(W.at(L.idx(i, j, k)), fp.gas);
          const real c = sound_speed(pr.rho, pr.p, fp.gas);
          const double vals[7] = {pr.rho,
                                  pr.q.x,
                                  pr.q.y,
                                  pr.q.z,
                                  pr.p,
                                  norm(pr.q) / c,
                                  pressure_coefficient(pr.p, fp.inf)};
          for (int f = 0; f < 7; ++f) v[f][n] = vals[f];
        }
    for (int f = 0; f < 7; ++f) fields[f].values.push_back(std::move(v[f]));
  }
  write_cgns(path, g, fields);
}

void write_json(const std::string& path, const nlohmann::json& j) {
  write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace sg
