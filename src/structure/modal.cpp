#include "structure/modal.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"

namespace sg::structure {

namespace fs = std::filesystem;

double Mode::omega() const {
  return 2 * std::numbers::pi * freq_hz;
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

// A CSV file of this format: '#' comment lines (kept, for the mode parameters), one header line,
// then data rows, all with the header's column count.
struct CsvTable {
  std::string file;  // for messages
  std::vector<std::string> comments;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_line;  // 1-based line number of each row
};

CsvTable read_csv(const fs::path& path) {
  CsvTable t;
  t.file = path.string();
  std::ifstream in(path);
  if (!in) input_error("{}: cannot open (missing file?)", t.file);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string s = trim(line);
    if (s.empty()) continue;
    if (s[0] == '#') {
      t.comments.push_back(s.substr(1));
      continue;
    }
    auto cells = split_csv(s);
    if (t.header.empty()) {
      t.header = std::move(cells);
      continue;
    }
    if (cells.size() != t.header.size())
      input_error("{}:{}: expected {} columns as in the header, got {}", t.file, lineno,
                  t.header.size(), cells.size());
    t.rows.push_back(std::move(cells));
    t.row_line.push_back(lineno);
  }
  if (t.header.empty()) input_error("{}: no header line (expected a CSV header)", t.file);
  return t;
}

void expect_header(const CsvTable& t, const std::vector<std::string>& names) {
  bool ok = t.header.size() >= names.size();
  for (std::size_t k = 0; ok && k < names.size(); ++k) ok = t.header[k] == names[k];
  if (!ok) {
    std::string want;
    for (const auto& n : names) want += (want.empty() ? "" : ",") + n;
    input_error("{}: header must start with '{}'", t.file, want);
  }
}

double parse_number(const CsvTable& t, std::size_t row, std::size_t col) {
  const std::string& s = t.rows[row][col];
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    input_error("{}:{}: column '{}': expected a number, got '{}'", t.file, t.row_line[row],
                t.header[col], s);
  return v;
}

long parse_id(const CsvTable& t, std::size_t row) {
  const std::string& s = t.rows[row][0];
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
    input_error("{}:{}: column 'node': expected an integer node id, got '{}'", t.file,
                t.row_line[row], s);
  return v;
}

// Finds "<key> = <number> [unit]" in the comment lines (key case-insensitive; an occurrence of
// the key not followed by '=' is prose and skipped). Returns the value and the unit word.
struct KeyValue {
  double value = 0;
  std::string unit;
};

std::optional<KeyValue> find_key(const CsvTable& t, const std::string& key) {
  std::optional<KeyValue> found;
  auto lower = [](std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const std::string& comment : t.comments) {
    const std::string lc = lower(comment);
    for (std::size_t pos = lc.find(key); pos != std::string::npos; pos = lc.find(key, pos + 1)) {
      std::size_t p = pos + key.size();
      while (p < lc.size() && lc[p] == ' ') ++p;
      if (p >= lc.size() || lc[p] != '=') continue;
      ++p;
      const char* begin = comment.c_str() + p;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin || !std::isfinite(v))
        input_error("{}: comment key '{}': expected a number after '='", t.file, key);
      if (found) input_error("{}: comment key '{}' given twice", t.file, key);
      std::string rest(end);
      rest = trim(rest.substr(0, rest.find(';')));
      found = KeyValue{v, rest.substr(0, rest.find(' '))};
    }
  }
  return found;
}

std::optional<std::string> find_name(const CsvTable& t) {
  for (const std::string& comment : t.comments) {
    const std::string c = trim(comment);
    if (c.rfind("name", 0) != 0) continue;
    const std::string rest = trim(c.substr(4));
    if (!rest.empty() && rest[0] == '=') return trim(rest.substr(1));
  }
  return std::nullopt;
}

Mode read_mode(const fs::path& path, const std::map<long, std::size_t>& index) {
  const CsvTable t = read_csv(path);
  expect_header(t, {"node", "ux", "uy", "uz"});
  Mode m;
  m.name = find_name(t).value_or(path.stem().string());
  const auto f = find_key(t, "natural frequency");
  if (!f) input_error("{}: missing comment key 'natural frequency = <f> Hz'", t.file);
  if (f->unit == "Hz" || f->unit == "hz")
    m.freq_hz = f->value;
  else if (f->unit == "rad/s")
    m.freq_hz = f->value / (2 * std::numbers::pi);
  else
    input_error("{}: comment key 'natural frequency': expected unit Hz or rad/s, got '{}'", t.file,
                f->unit);
  if (!(m.freq_hz > 0))
    input_error("{}: comment key 'natural frequency': expected a positive value, got {}", t.file,
                f->value);
  const auto mass = find_key(t, "generalized mass");
  if (!mass) input_error("{}: missing comment key 'generalized mass = <m>'", t.file);
  if (!(mass->value > 0))
    input_error("{}: comment key 'generalized mass': expected a positive value, got {}", t.file,
                mass->value);
  m.gen_mass = mass->value;
  const auto zeta = find_key(t, "damping");
  if (!zeta) input_error("{}: missing comment key 'damping = <zeta>'", t.file);
  if (!(zeta->value >= 0))
    input_error("{}: comment key 'damping': expected a damping ratio >= 0, got {}", t.file,
                zeta->value);
  m.damping = zeta->value;

  if (t.rows.size() != index.size())
    input_error("{}: expected {} node rows as in nodes.csv, got {}", t.file, index.size(),
                t.rows.size());
  m.shape.assign(index.size(), Vec3{});
  std::vector<bool> seen(index.size(), false);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const long id = parse_id(t, r);
    const auto it = index.find(id);
    if (it == index.end())
      input_error("{}:{}: node id {} is not in nodes.csv", t.file, t.row_line[r], id);
    if (seen[it->second]) input_error("{}:{}: node id {} given twice", t.file, t.row_line[r], id);
    seen[it->second] = true;
    for (int d = 0; d < 3; ++d) m.shape[it->second][d] = parse_number(t, r, 1 + d);
  }
  return m;
}

// The numbers N of the files mode<N>.csv in `dir`.
std::set<int> mode_numbers(const fs::path& dir) {
  std::set<int> n;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string f = e.path().filename().string();
    if (f.size() <= 8 || f.rfind("mode", 0) != 0 || f.substr(f.size() - 4) != ".csv") continue;
    const std::string digits = f.substr(4, f.size() - 8);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(c); }))
      continue;
    n.insert(std::atoi(digits.c_str()));
  }
  return n;
}

std::string fmt17(double v) {
  return fmt::format("{:.17g}", v);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) input_error("{}: cannot write", path.string());
}

}  // namespace

void check_modal(const ModalModel& model, const std::string& what) {
  if (model.nodes.empty()) input_error("{}: modal model has no nodes", what);
  if (model.modes.empty()) input_error("{}: modal model has no modes", what);
  for (std::size_t k = 0; k < model.modes.size(); ++k) {
    const Mode& m = model.modes[k];
    if (m.shape.size() != model.nodes.size())
      input_error("{}: mode {} has {} shape values, expected {} (one per node)", what, k + 1,
                  m.shape.size(), model.nodes.size());
    if (!(m.freq_hz > 0)) input_error("{}: mode {}: frequency must be positive", what, k + 1);
    if (!(m.gen_mass > 0))
      input_error("{}: mode {}: generalised mass must be positive", what, k + 1);
    if (!(m.damping >= 0)) input_error("{}: mode {}: damping ratio must be >= 0", what, k + 1);
  }
}

NodeTable read_nodes_csv(const fs::path& path) {
  const CsvTable nodes = read_csv(path);
  expect_header(nodes, {"node", "x_m", "y_m", "z_m"});
  if (nodes.rows.empty()) input_error("{}: no node rows", nodes.file);
  NodeTable t;
  std::set<long> seen;
  for (std::size_t r = 0; r < nodes.rows.size(); ++r) {
    const long id = parse_id(nodes, r);
    if (!seen.insert(id).second)
      input_error("{}:{}: node id {} given twice", nodes.file, nodes.row_line[r], id);
    t.ids.push_back(id);
    t.xyz.push_back(
        {parse_number(nodes, r, 1), parse_number(nodes, r, 2), parse_number(nodes, r, 3)});
  }
  return t;
}

ModalModel read_modal(const fs::path& dir) {
  if (!fs::is_directory(dir)) input_error("{}: modal directory not found", dir.string());
  NodeTable nodes = read_nodes_csv(dir / "nodes.csv");
  ModalModel model;
  model.nodes = std::move(nodes.xyz);
  std::map<long, std::size_t> index;
  for (std::size_t r = 0; r < nodes.ids.size(); ++r) index.emplace(nodes.ids[r], r);
  const std::set<int> numbers = mode_numbers(dir);
  if (numbers.empty() || *numbers.begin() != 1)
    input_error("{}: missing file (expected mode1.csv)", (dir / "mode1.csv").string());
  int expect = 1;
  for (int n : numbers) {
    if (n != expect)
      input_error("{}: missing file (mode files must be numbered 1..N without gaps)",
                  (dir / fmt::format("mode{}.csv", expect)).string());
    model.modes.push_back(read_mode(dir / fmt::format("mode{}.csv", n), index));
    ++expect;
  }
  return model;
}

void write_modal(const ModalModel& model, const fs::path& dir_in) {
  const fs::path dir = dir_in.lexically_normal().filename().empty()
                           ? dir_in.lexically_normal().parent_path()
                           : dir_in.lexically_normal();
  check_modal(model, dir.string());
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) input_error("{}: exists and is not a directory", dir.string());
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      const bool ours = f == "nodes.csv" || f == "triangles.csv" ||
                        (f.rfind("mode", 0) == 0 && f.size() > 8 && f.ends_with(".csv"));
      if (!ours)
        input_error("{}: refusing to replace a directory that holds '{}' (not modal data)",
                    dir.string(), f);
    }
  }
  static std::atomic<int> counter{0};
  const std::string tag = fmt::format("{}.{}", ::getpid(), counter++);
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  const fs::path tmp = parent / (dir.filename().string() + ".tmp-" + tag);
  const fs::path old = parent / (dir.filename().string() + ".old-" + tag);
  try {
    fs::create_directories(tmp);
    std::string text =
        "# stillgrid modal data: structural nodes (format: docs/structure.md)\n"
        "# Units: metres.\nnode,x_m,y_m,z_m\n";
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      text += fmt::format("{},{},{},{}\n", i + 1, fmt17(model.nodes[i].x), fmt17(model.nodes[i].y),
                          fmt17(model.nodes[i].z));
    write_text(tmp / "nodes.csv", text);
    for (std::size_t k = 0; k < model.modes.size(); ++k) {
      const Mode& m = model.modes[k];
      text = fmt::format("# stillgrid modal data: mode {} of {} (format: docs/structure.md)\n",
                         k + 1, model.modes.size());
      if (!m.name.empty()) text += fmt::format("# name = {}\n", m.name);
      text += fmt::format(
          "# Mode {}: natural frequency = {} Hz; generalized mass = {}; damping = "
          "{}\nnode,ux,uy,uz\n",
          k + 1, fmt17(m.freq_hz), fmt17(m.gen_mass), fmt17(m.damping));
      for (std::size_t i = 0; i < m.shape.size(); ++i)
        text += fmt::format("{},{},{},{}\n", i + 1, fmt17(m.shape[i].x), fmt17(m.shape[i].y),
                            fmt17(m.shape[i].z));
      write_text(tmp / fmt::format("mode{}.csv", k + 1), text);
    }
    // Swap in: the old set (if any) moves aside, the complete new set takes its name.
    const bool had = fs::exists(dir);
    if (had) fs::rename(dir, old);
    fs::rename(tmp, dir);
    if (had) fs::remove_all(old);
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    input_error("{}: cannot write modal data ({})", dir.string(), e.what());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

ModalModel to_frame(const ModalModel& model, std::array<int, 3> axes, std::array<int, 3> sign) {
  std::array<int, 3> sorted = axes;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != std::array<int, 3>{0, 1, 2})
    input_error("modal axis map: axes must be a permutation of {{0,1,2}}, got {{{},{},{}}}",
                axes[0], axes[1], axes[2]);
  for (int s : sign)
    if (s != 1 && s != -1) input_error("modal axis map: signs must be +1 or -1, got {}", s);
  auto map = [&](Vec3 a) {
    Vec3 b;
    for (int d = 0; d < 3; ++d) b[d] = sign[d] * a[axes[d]];
    return b;
  };
  ModalModel out = model;
  for (auto& p : out.nodes) p = map(p);
  for (auto& m : out.modes)
    for (auto& u : m.shape) u = map(u);
  return out;
}

}  // namespace sg::structure
