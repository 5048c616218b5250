#include "io/config.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/conditions.hpp"

namespace sg {

namespace {

// While parse_case runs: where every section records each key it reads with its final value
// (from the file, an override or the default), for CaseConfig::resolved.
thread_local std::map<std::string, std::string>* g_resolved = nullptr;

// A section of the case file: typed reads with defaults and ranges; at the end every key that was
// not read is an error.
class Section {
 public:
  Section(const toml::table* t, std::string name, std::string file)
      : t_(t), name_(std::move(name)), file_(std::move(file)) {}

  template <class T>
  void read(const char* key, T& out) {
    read_value(key, out);
    if (!g_resolved) return;
    if constexpr (std::is_same_v<T, std::string>)
      (*g_resolved)[qualified(key)] = fmt::format("\"{}\"", out);
    else
      (*g_resolved)[qualified(key)] = fmt::format("{}", out);
  }
  template <class T>
  void read_value(const char* key, T& out) {
    used_.insert(key);
    if (!t_) return;
    const toml::node* n = t_->get(key);
    if (!n) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (!n->is_boolean()) fail(key, "a boolean (true or false)", *n);
      out = *n->value<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!n->is_integer()) fail(key, "an integer", *n);
      out = T(*n->value<int64_t>());
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!n->is_number()) fail(key, "a number", *n);
      out = T(*n->value<double>());
    } else {
      if (!n->is_string()) fail(key, "a string", *n);
      out = *n->value<std::string>();
    }
  }
  template <class T>
  void read(const char* key, T& out, T lo, T hi) {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      // Checked as read, before narrowing: 2^32 + 8 must not pass as 8.
      std::int64_t v = out;
      read(key, v);
      check_range(key, v, std::int64_t(lo), std::int64_t(hi));
      out = T(v);
    } else {
      read(key, out);
      check_range(key, out, lo, hi);
    }
  }
  void read_choice(const char* key, std::string& out, std::initializer_list<const char*> allowed) {
    read(key, out);
    for (const char* a : allowed)
      if (out == a) return;
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + '"' + a + '"';
    input_error("{}: {} = \"{}\" is not allowed; expected one of {}", file_, qualified(key),
                one_line(out), list);
  }
  void read_vec3(const char* key, Vec3& out) {
    read_vec3_value(key, out);
    if (g_resolved)
      (*g_resolved)[qualified(key)] = fmt::format("[{}, {}, {}]", out.x, out.y, out.z);
  }
  void read_vec3_value(const char* key, Vec3& out) {
    used_.insert(key);
    if (!t_) return;
    const toml::node* n = t_->get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3 ||
        !std::all_of(a->begin(), a->end(), [](const toml::node& e) { return e.is_number(); }))
      fail(key, "an array of three numbers", *n);
    for (int d = 0; d < 3; ++d) out[d] = *(*a)[d].value<double>();
  }
  bool has(const char* key) const { return t_ && t_->get(key); }
  const toml::table* table() const { return t_; }
  void mark(const char* key) { used_.insert(key); }
  void finish() const {
    if (!t_) return;
    for (const auto& [k, v] : *t_) {
      if (used_.count(std::string(k.str()))) continue;
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      if (name_.empty())
        input_error("{}: unknown section [{}] (known top-level names: {})", file_,
                    one_line(std::string(k.str())), known);
      input_error("{}: unknown key '{}' (known keys in [{}]: {})", file_,
                  qualified(one_line(std::string(k.str())).c_str()), name_, known);
    }
  }

 private:
  // "section.key", or "key" at the top level.
  std::string qualified(const char* key) const {
    return name_.empty() ? std::string(key) : name_ + "." + key;
  }
  // A value as shown in a message: on one line and at most 60 characters.
  static std::string one_line(std::string s) {
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
  }
  template <class T>
  void check_range(const char* key, T v, T lo, T hi) const {
    if (!(v >= lo && v <= hi))
      input_error("{}: {} = {} is out of range; expected a value in [{}, {}]", file_,
                  qualified(key), v, lo, hi);
  }
  [[noreturn]] void fail(const char* key, const char* expected, const toml::node& n) const {
    std::ostringstream os;
    n.visit([&](const auto& v) { os << v; });
    input_error("{}: {} = {} has the wrong type; expected {}", file_, qualified(key),
                one_line(os.str()), expected);
  }
  const toml::table* t_;
  std::string name_, file_;
  std::set<std::string> used_;
};

// Applies "section.key=value" to the parsed table (values parsed as TOML, bare words as strings).
void apply_override(toml::table& root, const std::string& ov, const std::string& file) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0) input_error("--set {}: expected section.key=value", ov);
  const std::string path = ov.substr(0, eq), value = ov.substr(eq + 1);
  const auto dot = path.rfind('.');
  if (dot == std::string::npos)
    input_error("--set {}: expected a dotted key such as flow.mach", ov);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);  // a bare word: a string
  }
  toml::table* t = &root;
  std::stringstream segs(path.substr(0, dot));
  std::string seg;
  while (std::getline(segs, seg, '.')) {
    if (!t->contains(seg)) t->insert(seg, toml::table{});
    toml::table* next = (*t)[seg].as_table();
    if (!next) input_error("--set {}: '{}' in {} is not a section", ov, seg, file);
    t = next;
  }
  t->insert_or_assign(path.substr(dot + 1), *parsed.get("v"));
}

constexpr const char* kSections[] = {"grid",      "flow",      "numerics",   "solver",
                                     "multigrid", "reference", "output",     "time",
                                     "motion",    "wall",      "aeroelastic"};

bool is_section(const std::string& name) {
  return std::any_of(std::begin(kSections), std::end(kSections),
                     [&](const char* s) { return name == s; });
}

const toml::table* sub(const toml::table& root, const char* name, const std::string& file) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) input_error("{}: '{}' must be a section [{}]", file, name, name);
  return n->as_table();
}

void read_grid(const toml::table& root, GridConfig& g, const std::string& file) {
  Section s(sub(root, "grid", file), "grid", file);
  s.read_choice("type", g.type, {"naca", "wing", "plot3d", "cgns"});
  s.read("airfoil", g.airfoil);
  s.read("sharp_te", g.sharp_te);
  s.read("ni", g.ni, 8, 1 << 16);
  s.read("nj", g.nj, 4, 1 << 16);
  s.read("n_wake", g.n_wake, 0, 1 << 15);
  s.read("farfield", g.farfield, 20.0, 1e4);
  s.read("wall_spacing", g.wall_spacing, 0.0, 0.1);
  if (g.type == "naca" || g.type == "wing") {
    s.read("wake_aspect", g.wake_aspect, 0.0, 1e6);
    if (g.wake_aspect > 0 && g.wake_aspect < 1)
      input_error(
          "{}: grid.wake_aspect = {}: expected 0 (the wall spacing along the whole wake cut) or a "
          "largest length/height of the wake cells >= 1",
          file, g.wake_aspect);
  }
  s.read("span", g.span, 1e-6, 1e6);
  s.read("smoothing", g.smoothing, -1, 100000);
  if (g.type == "wing") {
    s.read("root_chord", g.root_chord, 1e-6, 1e6);
    s.read("tip_chord", g.tip_chord, 1e-6, 1e6);
    s.read("semispan", g.semispan, 1e-6, 1e6);
    s.read("sweep_deg", g.sweep_deg, -60.0, 70.0);
    s.read("n_span", g.n_span, 2, 1 << 14);
    s.read("n_tip_closure", g.n_tip_closure, 1, 1 << 14);
    s.read("n_outboard", g.n_outboard, 1, 1 << 14);
    s.read("refinement", g.refinement, 0, 4);
    s.read("span_farfield", g.span_farfield, 10.0, 1e4);
    s.read("tip_spacing", g.tip_spacing, 0.0, 1e6);
    s.read("span_relax", g.span_relax);
  }
  s.read("file", g.file);
  s.read("sub_blocks", g.sub_blocks, 0, 1 << 16);
  s.mark("bc");
  if (s.has("bc")) {
    const toml::array* arr = s.table()->get("bc")->as_array();
    if (!arr || !arr->is_array_of_tables())
      input_error("{}: grid.bc must be an array of tables [[grid.bc]]", file);
    for (std::size_t n = 0; n < arr->size(); ++n) {
      BcSpec b;
      Section bs((*arr)[n].as_table(), fmt::format("grid.bc[{}]", n + 1), file);
      for (const char* required : {"face", "type"})
        if (!bs.has(required))
          input_error(
              "{}: [[grid.bc]] entry {} has no '{}' (expected face, type and optionally "
              "block, name)",
              file, n + 1, required);
      bs.read("block", b.block, 1, 1 << 20);
      bs.read_choice("face", b.face, {"imin", "imax", "jmin", "jmax", "kmin", "kmax"});
      bs.read_choice("type", b.type, {"wall", "farfield", "symmetry"});
      bs.read("name", b.name);
      bs.finish();
      g.bc.push_back(b);
    }
  }
  s.finish();
  if (g.type != "naca" && g.type != "wing" && g.file.empty())
    input_error("{}: grid.type = \"{}\" needs grid.file", file, g.type);
  if (g.type == "naca" && g.n_wake * 2 >= g.ni)
    input_error(
        "{}: grid.n_wake = {} leaves no cells on the airfoil; expected 2*n_wake < grid.ni "
        "= {}",
        file, g.n_wake, g.ni);
}

std::filesystem::path case_file_of(const std::string& path) {
  std::filesystem::path p(path);
  return std::filesystem::is_directory(p) ? p / "case.toml" : p;
}

std::string read_text(const std::filesystem::path& p, const std::string& who) {
  std::ifstream in(p);
  if (!in)
    input_error(
        "{}cannot open the case file (expected a case directory with case.toml or a .toml "
        "file)",
        who);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Lays `over` onto `base`: a section present in both merges key by key, anything else (a value,
// an array such as [[grid.bc]]) replaces the base's.
void merge_onto(toml::table& base, const toml::table& over) {
  for (const auto& [k, v] : over) {
    toml::table* b = base[k].as_table();
    if (b && v.is_table())
      merge_onto(*b, *v.as_table());
    else
      base.insert_or_assign(k, v);
  }
}

// The file paths of a base case are relative to its own folder: made absolute before the derived
// case (in another folder) resolves them. "@data/..." and the built-in "plate" stay as they are.
void anchor_paths(toml::table& root, const std::filesystem::path& folder) {
  const std::pair<const char*, const char*> keys[] = {{"grid", "file"},
                                                      {"aeroelastic", "modes"},
                                                      {"aeroelastic", "nodes"},
                                                      {"aeroelastic", "conditions"}};
  for (const auto& [section, key] : keys) {
    toml::table* t = root[section].as_table();
    toml::value<std::string>* v = t ? (*t)[key].as_string() : nullptr;
    if (!v || v->get().empty() || v->get().starts_with('@') || v->get() == "plate" ||
        std::filesystem::path(v->get()).is_absolute())
      continue;
    v->get() = std::filesystem::absolute(folder / v->get()).lexically_normal().string();
  }
}

// The case file's table, its `base` (another case, a folder or .toml relative to this file)
// read first and this file's keys laid over it; `chain` holds the files above, for cycles.
toml::table case_table(const std::string& text, const std::string& source,
                       std::vector<std::string>& chain) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    input_error("{}:{}:{}: malformed TOML: {}", source, b.line, b.column, e.description());
  }
  const toml::node* b = root.get("base");
  if (!b) return root;
  const std::optional<std::string> rel = b->value<std::string>();
  if (!rel || rel->empty())
    input_error(
        "{}: base must be the path of another case (a folder with case.toml or a .toml "
        "file, relative to this file)",
        source);
  const std::filesystem::path file = case_file_of(
      (std::filesystem::path(source).parent_path() / *rel).lexically_normal().string());
  const std::string who = fmt::format("{}: base = \"{}\": {}: ", source, *rel, file.string());
  std::error_code ec;
  const std::string id = std::filesystem::weakly_canonical(file, ec).string();
  chain.push_back(std::filesystem::weakly_canonical(source, ec).string());
  if (std::find(chain.begin(), chain.end(), id) != chain.end())
    input_error(
        "{}the cases' bases form a loop (expected a chain that ends in a case without base)", who);
  toml::table merged = case_table(read_text(file, who), file.string(), chain);
  merged.erase("name");
  anchor_paths(merged, file.parent_path());
  root.erase("base");
  merge_onto(merged, root);
  return merged;
}

}  // namespace

CaseConfig parse_case(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides) {
  std::vector<std::string> chain;
  toml::table root = case_table(text, source, chain);
  for (const auto& ov : overrides) apply_override(root, ov, source);

  CaseConfig c;
  c.file = source;
  g_resolved = &c.resolved;
  struct Reset {
    ~Reset() { g_resolved = nullptr; }
  } reset;
  {
    Section s(&root, "", source);
    for (const char* k : kSections) s.mark(k);
    s.read("name", c.name);
    for (const auto& [k, v] : root)
      if (std::string(k.str()) != "name" && !v.is_table() && !is_section(std::string(k.str())))
        input_error(
            "{}: unknown top-level key '{}' (expected name, base or the sections grid, flow, "
            "numerics, solver, multigrid, reference, output, time, motion, wall, aeroelastic)",
            source, k.str());
    s.finish();
  }
  read_grid(root, c.grid, source);
  bool mach_given = false;  // aeroelastic.condition sets it
  {
    Section s(sub(root, "flow", source), "flow", source);
    mach_given = s.has("mach");
    s.read("mach", c.flow.mach, 0.01, 10.0);
    s.read("alpha_deg", c.flow.alpha_deg, -90.0, 90.0);
    s.read("beta_deg", c.flow.beta_deg, -90.0, 90.0);
    s.read("gamma", c.flow.gamma, 1.01, 2.0);
    if (s.has("farfield_vortex")) {
      bool on = false;
      s.read("farfield_vortex", on);
      c.flow.farfield_vortex = on ? 1 : 0;
    }
    s.mark("farfield_vortex");
    s.finish();
  }
  {
    Section s(sub(root, "numerics", source), "numerics", source);
    std::string kind = c.dissipation.kind == DissipationParams::Kind::Matrix ? "matrix" : "scalar";
    s.read_choice("dissipation", kind, {"matrix", "scalar"});
    c.dissipation.kind =
        kind == "matrix" ? DissipationParams::Kind::Matrix : DissipationParams::Kind::Scalar;
    s.read("k2", c.dissipation.k2, 0.0, 4.0);
    s.read("k4", c.dissipation.k4, 0.0, 0.25);
    s.read("sigma", c.dissipation.sigma, 0.0, 1.0);
    s.read("vl", c.dissipation.vl, 0.0, 1.0);
    s.read("vn", c.dissipation.vn, 0.0, 1.0);
    s.read("k2_coarse", c.dissipation.k2_coarse, 0.0, 2.0);
    s.finish();
  }
  {
    Section s(sub(root, "solver", source), "solver", source);
    s.read("cfl", c.rk.cfl, 0.01, 20.0);
    s.read("smoothing", c.rk.smoothing);
    s.read("cfl_star", c.rk.cfl_star, 0.1, 10.0);
    s.read("psi", c.rk.psi, 0.0, 1.0);
    s.read("max_cycles", c.steady.max_cycles, 1, 10000000);
    s.read("residual_drop", c.steady.residual_drop, 0.0, 16.0);
    s.finish();
  }
  {
    Section s(sub(root, "multigrid", source), "multigrid", source);
    s.read("levels", c.multigrid.levels, 1, 8);
    s.read_choice("cycle", c.multigrid.cycle, {"V", "W"});
    s.read("post_smoothing", c.multigrid.post_smoothing, 0, 4);
    s.read("fmg_cycles", c.multigrid.fmg_cycles, 0, 100000);
    s.finish();
  }
  {
    Section s(sub(root, "reference", source), "reference", source);
    c.reference_area_given = s.has("area");
    s.read("area", c.reference.area, 1e-12, 1e12);
    s.read("length", c.reference.length, 1e-12, 1e12);
    s.read_vec3("moment_point", c.reference.moment_point);
    s.finish();
  }
  {
    Section s(sub(root, "time", source), "time", source);
    c.time.enabled = s.table() != nullptr;
    c.resolved["time"] = c.time.enabled ? "present" : "absent";
    UnsteadyParams& u = c.time.params;
    s.read("steps_per_period", u.steps_per_period, 4, 100000);
    s.read("periods", u.periods, 1, 10000);
    s.read("inner_cycles", u.inner_cycles, 1, 100000);
    s.read("inner_drop", u.inner_drop, 0.0, 16.0);
    s.read("force_tol", u.force_tol, 0.0, 1.0);
    s.read("periodic_tol", u.periodic_tol, 0.0, 1.0);
    s.read("structure_tol", u.structure_tol, 0.0, 1.0);
    s.finish();
  }
  {
    Section s(sub(root, "motion", source), "motion", source);
    MotionConfig& m = c.motion;
    s.read("pitch_amp_deg", m.pitch_amp_deg, -45.0, 45.0);
    s.read("reduced_frequency", m.reduced_frequency, 0.0, 100.0);
    s.read_vec3("pivot", m.pivot);
    s.read("plunge_amp", m.plunge_amp, -10.0, 10.0);
    s.read("plunge_phase_deg", m.plunge_phase_deg, -360.0, 360.0);
    s.read_choice("mode", m.mode, {"none", "camber", "bending"});
    s.read("mode_amp", m.mode_amp, -1.0, 1.0);
    s.read("mode_phase_deg", m.mode_phase_deg, -360.0, 360.0);
    s.finish();
  }
  {
    Section s(sub(root, "wall", source), "wall", source);
    std::string method = "moving-grid";
    s.read_choice("method", method, {"moving-grid", "transpiration", "transpiration2"});
    c.time.params.method = method == "moving-grid"     ? WallMethod::MovingGrid
                           : method == "transpiration" ? WallMethod::Transpiration
                                                       : WallMethod::Transpiration2;
    s.finish();
  }
  {
    Section s(sub(root, "aeroelastic", source), "aeroelastic", source);
    AeroelasticConfig& a = c.aeroelastic;
    a.enabled = s.table() != nullptr;
    c.resolved["aeroelastic"] = a.enabled ? "present" : "absent";
    s.read("modes", a.modes);
    s.read("nodes", a.nodes);
    std::vector<int> axes(a.axes.begin(), a.axes.end());
    if (s.has("axes")) {
      const toml::array* arr = s.table()->get("axes")->as_array();
      axes.clear();
      for (std::size_t i = 0; arr && i < arr->size(); ++i)
        if (auto v = (*arr)[i].value<int64_t>()) axes.push_back(int(*v));
      std::vector<int> sorted = axes;
      std::sort(sorted.begin(), sorted.end());
      if (sorted != std::vector<int>{0, 1, 2})
        input_error("{}: aeroelastic.axes: expected a permutation of [0, 1, 2]", source);
      for (int d = 0; d < 3; ++d) a.axes[d] = axes[d];
    }
    s.mark("axes");
    c.resolved["aeroelastic.axes"] = fmt::format("[{}, {}, {}]", a.axes[0], a.axes[1], a.axes[2]);
    s.read("n_modes", a.n_modes, 1, 100);
    s.read("mass_ratio", a.mass_ratio, 1e-3, 1e6);
    s.read("vf", a.vf, 1e-4, 100.0);
    s.read("b_s", a.b_s, 1e-6, 1e6);
    s.read("omega_alpha", a.omega_alpha, 1e-6, 1e9);
    s.read("rho_mu", a.rho_mu, 1e-9, 1e9);
    s.read("length_unit", a.length_unit, 1e-9, 1e9);
    s.read("zeta", a.zeta, -1.0, 1.0);
    s.read("initial_mode", a.initial_mode, 1, 100);
    s.read("initial_velocity", a.initial_velocity, -1e6, 1e6);
    s.read("steps_per_cycle", a.steps_per_cycle, 4, 100000);
    s.read("duration", a.duration, 1e-9, 1e6);
    s.read("identify_from", a.identify_from, 0.0, 0.9);
    s.read("conditions", a.conditions);
    s.read("condition", a.condition, 0.0, 10.0);
    s.read("pulse_mode", a.pulse_mode, 0, 100);
    s.read("pulse_amplitude", a.pulse_amplitude, -1e3, 1e3);
    s.read("pulse_width", a.pulse_width, 0.0, 1e3);
    const bool mu_given = s.has("mass_ratio");
    s.finish();
    if (a.condition > 0) {
      // One row of the conditions table: the Mach number and mass ratio of a test point; its
      // density must be the one the flutter parameters give, ρ∞ = (ρμ)/μ.
      if (a.conditions.empty())
        input_error("{}: aeroelastic.condition = {} needs aeroelastic.conditions (the table)",
                    source, a.condition);
      for (auto [given, key] :
           {std::pair{mach_given, "flow.mach"}, std::pair{mu_given, "aeroelastic.mass_ratio"}})
        if (given)
          input_error(
              "{}: {} is given together with aeroelastic.condition = {}, which sets it from {}; "
              "give one of them (aeroelastic.condition = 0: no table row)",
              source, key, a.condition, a.conditions);
      const std::string table = resolve_case_path(a.conditions, source);
      const FlutterCondition row =
          find_condition(read_flutter_conditions(table), a.condition, a.conditions,
                         fmt::format("{}: aeroelastic.condition", source));
      if (row.density && std::abs(*row.density * row.mass_ratio - a.rho_mu) > 1e-3 * a.rho_mu)
        input_error(
            "{}: aeroelastic.condition = {}: the table {} gives rho mu = {} * {} = {:.4f} "
            "kg/m3, but aeroelastic.rho_mu = {}",
            source, a.condition, a.conditions, *row.density, row.mass_ratio,
            *row.density * row.mass_ratio, a.rho_mu);
      c.flow.mach = row.mach;
      a.mass_ratio = row.mass_ratio;
      c.resolved["flow.mach"] = fmt::format("{}", c.flow.mach);
      c.resolved["aeroelastic.mass_ratio"] = fmt::format("{}", a.mass_ratio);
    }
    if (a.enabled && !c.time.enabled)
      input_error("{}: [aeroelastic] needs a [time] section (inner iterations)", source);
    if (a.enabled && a.pulse_mode > a.n_modes)
      input_error("{}: aeroelastic.pulse_mode = {}: expected at most aeroelastic.n_modes = {}",
                  source, a.pulse_mode, a.n_modes);
    if (a.enabled && a.initial_mode > a.n_modes)
      input_error("{}: aeroelastic.initial_mode = {}: expected at most aeroelastic.n_modes = {}",
                  source, a.initial_mode, a.n_modes);
  }
  if (c.time.enabled && !c.aeroelastic.enabled && c.motion.reduced_frequency <= 0)
    input_error("{}: motion.reduced_frequency must be > 0 for an unsteady case ([time] present)",
                source);
  c.time.params.alpha_mean_deg = c.flow.alpha_deg;
  {
    Section s(sub(root, "output", source), "output", source);
    s.read("monitor_every", c.output.monitor_every, 1, 1000000);
    s.read("residual_peak", c.output.residual_peak);
    s.read("cgns", c.output.cgns);
    s.read("checkpoint_every", c.output.checkpoint_every, 0, 100000000);
    s.finish();
  }
  return c;
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  const fs::path p = case_file_of(path);
  CaseConfig c = parse_case(read_text(p, p.string() + ": "), p.string(), overrides);
  if (c.name.empty()) c.name = p.parent_path().filename().string();
  // Grid files are relative to the case file.
  if (!c.grid.file.empty() && fs::path(c.grid.file).is_relative())
    c.grid.file = (p.parent_path() / c.grid.file).string();
  return c;
}

std::string restart_settings(const CaseConfig& c) {
  std::string s;
  for (const auto& [key, value] : c.resolved)
    if (!restart_may_change(key)) s += key + " = " + value + "\n";
  return s;
}

bool steady_start_may_change(const std::string& key) {
  static const char* const unsteady_only[] = {"aeroelastic.vf",
                                              "aeroelastic.zeta",
                                              "aeroelastic.initial_mode",
                                              "aeroelastic.initial_velocity",
                                              "aeroelastic.steps_per_cycle",
                                              "aeroelastic.duration",
                                              "aeroelastic.identify_from",
                                              "aeroelastic.pulse_mode",
                                              "aeroelastic.pulse_amplitude",
                                              "aeroelastic.pulse_width"};
  return restart_may_change(key) || key.starts_with("time.") || key.starts_with("motion.") ||
         std::find(std::begin(unsteady_only), std::end(unsteady_only), key) !=
             std::end(unsteady_only);
}

std::string steady_stage_settings(const std::string& restart_settings) {
  std::istringstream is(restart_settings);
  std::string out;
  for (std::string line; std::getline(is, line);)
    if (!steady_start_may_change(line.substr(0, line.find(" = ")))) out += line + "\n";
  return out;
}

bool restart_may_change(const std::string& key) {
  return key.starts_with("output.") || key == "solver.max_cycles" || key == "time.periods" ||
         key == "time.max_steps";
}

}  // namespace sg
