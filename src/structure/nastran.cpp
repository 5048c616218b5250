#include "structure/nastran.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <string_view>

#include "core/error.hpp"
#include "core/text.hpp"

namespace sg::structure {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string upper(std::string s) {
  for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// The lines of a text file ('\r' of CRLF files removed).
std::vector<std::string> read_lines(const fs::path& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error("{}: cannot open the {} (missing file?)", path.string(), what);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  return lines;
}

std::vector<std::string> tokens(std::string_view s) {
  std::vector<std::string> t;
  std::size_t p = 0;
  while (p < s.size()) {
    while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
    const std::size_t b = p;
    while (p < s.size() && !std::isspace(static_cast<unsigned char>(s[p]))) ++p;
    if (p > b) t.emplace_back(s.substr(b, p - b));
  }
  return t;
}

bool parse_real(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(v);
}

bool parse_int(const std::string& s, long& v) {
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s[0])) || s[0] == '-')) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtol(s.c_str(), &end, 10);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

// A real field of the bulk data: 1.5, 1.5E-3, 1.5D-3 and NASTRAN's short forms 1.5-3, .5+2.
bool bulk_real(std::string s, double& v) {
  for (char& c : s)
    if (c == 'D' || c == 'd') c = 'E';
  if (s.find_first_of("Ee") == std::string::npos) {
    const std::size_t sign = s.find_first_of("+-", 1);
    if (sign != std::string::npos) s = s.substr(0, sign) + 'E' + s.substr(sign);
  }
  return parse_real(s, v);
}

// A heading of the printout in NASTRAN's letter-spaced style ("S T R E S S E S ..."): at least
// five capital letters in a row, each followed by one space.
bool spaced_title(std::string_view s) {
  int run = 0;
  for (std::size_t i = 0; i + 2 < s.size(); ++i) {
    const bool letter = std::isupper(static_cast<unsigned char>(s[i])) && s[i + 1] == ' ' &&
                        std::isupper(static_cast<unsigned char>(s[i + 2])) &&
                        (i == 0 || s[i - 1] == ' ');
    if (letter) {
      if (++run >= 4) return true;
      ++i;
    } else {
      run = 0;
    }
  }
  return false;
}

// One mode as the file gives it: frequency, generalised mass and the rows (grid id, T1–T3).
struct RawMode {
  int line = 0;  // where its eigenvector (or punch $EIGENVALUE) begins
  double freq_hz = 0, gen_mass = 1;
  std::vector<long> ids;
  std::vector<Vec3> t;
  std::vector<int> row_line;
};

void add_row(RawMode& m, long id, const Vec3& t, int line) {
  m.ids.push_back(id);
  m.t.push_back(t);
  m.row_line.push_back(line);
}

// The .f06 printout: the eigenvalue table and the eigenvector blocks (which may run over several
// pages, each repeating the block's heading). Data lines begin with a blank (column 1 holds the
// printer's carriage control on heading lines).
std::map<int, RawMode> read_f06(const std::string& file, const std::vector<std::string>& lines) {
  std::map<int, RawMode> modes;
  struct Row {
    double cycles = 0, mass = 0;
    int line = 0;
  };
  std::map<int, Row> table;
  enum class State { None, Table, Vector } state = State::None;
  RawMode* current = nullptr;
  int current_number = 0;
  bool table_seen = false;
  const std::string vector_mark = "R E A L   E I G E N V E C T O R   N O .";
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string& s = lines[l];
    const int lineno = int(l) + 1;
    if (s.find("R E A L   E I G E N V A L U E S") != std::string::npos) {
      state = State::Table;
      table_seen = true;
      continue;
    }
    if (const std::size_t at = s.find(vector_mark); at != std::string::npos) {
      long n = 0;
      const auto t = tokens(std::string_view(s).substr(at + vector_mark.size()));
      if (t.empty() || !parse_int(t[0], n) || n < 1 || n > 100000)
        input_error("{}:{}: expected a mode number after 'R E A L   E I G E N V E C T O R   N O .'",
                    file, lineno);
      // A block continued on a new page repeats its heading; a new block starts a new mode.
      if (!current || current_number != int(n)) {
        if (modes.count(int(n)))
          input_error("{}:{}: eigenvector of mode {} given twice (first at line {})", file, lineno,
                      n, modes[int(n)].line);
        current = &modes[int(n)];
        current->line = lineno;
        current_number = int(n);
      }
      state = State::Vector;
      continue;
    }
    if (s.empty() || s[0] != ' ') continue;  // a page heading or carriage-control line
    if (spaced_title(s)) {
      state = State::None;
      current = nullptr;
      continue;
    }
    const std::vector<std::string> t = tokens(s);
    long first = 0;
    if (t.empty() || !parse_int(t[0], first)) continue;  // column headings, EIGENVALUE = ...
    if (state == State::Table) {
      Row r;
      double v[6];
      bool ok = t.size() == 7;
      for (int k = 0; ok && k < 6; ++k) ok = parse_real(t[1 + k], v[k]);
      if (!ok || first < 1)
        input_error(
            "{}:{}: eigenvalue table row: expected MODE NO., EXTRACTION ORDER, EIGENVALUE, "
            "RADIANS, CYCLES, GENERALIZED MASS, GENERALIZED STIFFNESS (7 numbers), got '{}'",
            file, lineno, trim(s));
      r.cycles = v[3];
      r.mass = v[4];
      r.line = lineno;
      if (!table.emplace(int(std::min(first, 1000000L)), r).second)
        input_error("{}:{}: mode {} given twice in the eigenvalue table", file, lineno, first);
    } else if (state == State::Vector) {
      double v[6];
      bool ok = t.size() == 8 && (t[1] == "G" || t[1] == "S" || t[1] == "E");
      for (int k = 0; ok && k < 6; ++k) ok = parse_real(t[2 + k], v[k]);
      if (!ok)
        input_error(
            "{}:{}: eigenvector row of mode {}: expected POINT ID, TYPE (G, S or E) and T1, T2, "
            "T3, R1, R2, R3, got '{}'",
            file, lineno, current_number, trim(s));
      if (t[1] == "G") add_row(*current, first, {v[0], v[1], v[2]}, lineno);
    }
  }
  if (modes.empty())
    input_error(
        "{}: no 'R E A L   E I G E N V E C T O R' block (request the eigenvectors with "
        "DISPLACEMENT = ALL or VECTOR = ALL in the case control)",
        file);
  if (!table_seen)
    input_error(
        "{}: no 'R E A L   E I G E N V A L U E S' table (it gives the frequencies and the "
        "generalised masses)",
        file);
  for (auto& [n, m] : modes) {
    const auto r = table.find(n);
    if (r == table.end())
      input_error("{}:{}: mode {} has an eigenvector but no row in the eigenvalue table", file,
                  m.line, n);
    m.freq_hz = r->second.cycles;
    m.gen_mass = r->second.mass;
    if (!(m.freq_hz > 0))
      input_error(
          "{}:{}: mode {}: frequency {} Hz: expected a positive frequency (a rigid-body mode? "
          "the modal model takes elastic modes only)",
          file, r->second.line, n, m.freq_hz);
    if (!(m.gen_mass > 0))
      input_error("{}:{}: mode {}: generalised mass {}: expected a positive value", file,
                  r->second.line, n, m.gen_mass);
  }
  return modes;
}

// The punch file: 80-column records (72 of data, a sequence number in 73–80); after
// $EIGENVECTOR, each $EIGENVALUE = λ MODE = n record starts a mode, then per point one line
// "id type T1 T2 T3" and one "-CONT- R1 R2 R3". Blocks of other results are skipped.
std::map<int, RawMode> read_punch(const std::string& file, const std::vector<std::string>& lines) {
  std::map<int, RawMode> modes;
  enum class Section { None, Eigenvector, Other } section = Section::None;
  RawMode* current = nullptr;
  bool pending = false;  // a T row waits for its -CONT- line
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string s = lines[l].size() > 72 ? lines[l].substr(0, 72) : lines[l];
    const int lineno = int(l) + 1;
    if (trim(s).empty()) continue;
    if (s[0] == '$') {
      const std::string key = upper(trim(s.substr(1, s.find('=') - 1)));
      if (key == "EIGENVECTOR") {
        section = Section::Eigenvector;
        current = nullptr;
      } else if (key == "EIGENVALUE") {
        if (section != Section::Eigenvector) continue;
        // "$EIGENVALUE = <λ>  MODE = <n>"
        const auto t = tokens(s.substr(s.find('=') + 1));
        double lambda = 0;
        long n = 0;
        if (t.size() != 4 || !parse_real(t[0], lambda) || upper(t[1]) != "MODE" || t[2] != "=" ||
            !parse_int(t[3], n) || n < 1 || n > 100000)
          input_error("{}:{}: expected '$EIGENVALUE = <eigenvalue>  MODE = <n>', got '{}'", file,
                      lineno, trim(s));
        if (modes.count(int(n)))
          input_error("{}:{}: eigenvector of mode {} given twice (first at line {})", file, lineno,
                      n, modes[int(n)].line);
        if (!(lambda > 0))
          input_error(
              "{}:{}: mode {}: eigenvalue {}: expected a positive eigenvalue (a rigid-body mode? "
              "the modal model takes elastic modes only)",
              file, lineno, n, lambda);
        current = &modes[int(n)];
        current->line = lineno;
        current->freq_hz = std::sqrt(lambda) / (2 * std::numbers::pi);
      } else if (key != "TITLE" && key != "SUBTITLE" && key != "LABEL" && key != "SUBCASE ID" &&
                 key != "REAL OUTPUT") {
        section = Section::Other;  // another result ($DISPLACEMENTS, $ELEMENT STRESSES, ...)
        current = nullptr;
      }
      if (pending) input_error("{}:{}: expected the -CONT- line of the point above", file, lineno);
      continue;
    }
    if (section != Section::Eigenvector) continue;
    const std::vector<std::string> t = tokens(s);
    double v[3];
    const bool cont = t[0] == "-CONT-";
    bool ok = t.size() == (cont ? 4u : 5u);
    for (int k = 0; ok && k < 3; ++k) ok = parse_real(t[t.size() - 3 + k], v[k]);
    if (cont) {
      if (!pending)
        input_error("{}:{}: a -CONT- line without a point line before it", file, lineno);
      if (!ok) input_error("{}:{}: expected '-CONT- R1 R2 R3', got '{}'", file, lineno, trim(s));
      pending = false;
      continue;
    }
    long id = 0;
    if (pending) input_error("{}:{}: expected the -CONT- line of the point above", file, lineno);
    if (!ok || !parse_int(t[0], id) || !(t[1] == "G" || t[1] == "S" || t[1] == "E"))
      input_error("{}:{}: expected 'POINT-ID TYPE T1 T2 T3' (TYPE G, S or E), got '{}'", file,
                  lineno, trim(s));
    if (!current)
      input_error("{}:{}: eigenvector data before its '$EIGENVALUE = ... MODE = ...' record", file,
                  lineno);
    if (t[1] == "G") add_row(*current, id, {v[0], v[1], v[2]}, lineno);
    pending = true;
  }
  if (pending) input_error("{}: ends without the -CONT- line of its last point", file);
  if (modes.empty())
    input_error(
        "{}: no eigenvectors ($EIGENVECTOR and $EIGENVALUE records; punch them with "
        "DISPLACEMENT(PUNCH) = ALL)",
        file);
  return modes;
}

}  // namespace

bool is_nastran_modes(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  return ext == ".f06" || ext == ".pch" || ext == ".punch";
}

NodeTable read_bulk_grids(const fs::path& bdf) {
  const std::string file = bdf.string();
  const std::vector<std::string> lines = read_lines(bdf, "bulk data file");
  std::size_t first = 0, last = lines.size();
  for (std::size_t l = 0; l < lines.size(); ++l)
    if (upper(trim(lines[l])).rfind("BEGIN BULK", 0) == 0) {
      first = l + 1;
      break;
    }
  NodeTable t;
  std::map<long, int> seen;  // id → line
  bool include = false;
  for (std::size_t l = first; l < last; ++l) {
    const std::string& s = lines[l];
    const int lineno = int(l) + 1;
    const std::string lead = upper(trim(s));
    if (lead.empty() || lead[0] == '$') continue;
    if (lead.rfind("ENDDATA", 0) == 0) break;
    if (lead.rfind("INCLUDE", 0) == 0) include = true;
    const bool free = s.find(',') != std::string::npos;
    std::vector<std::string> f;  // the card's fields: name, ID, CP, X1, X2, X3, CD
    if (free) {
      std::size_t p = 0;
      for (;;) {
        const std::size_t c = s.find(',', p);
        f.push_back(trim(std::string_view(s).substr(p, c == std::string::npos ? c : c - p)));
        if (c == std::string::npos) break;
        p = c + 1;
      }
    } else {
      f.push_back(trim(std::string_view(s).substr(0, std::min(s.find_first_of(" \t"), 8ul))));
    }
    const std::string name = upper(f[0]);
    if (name != "GRID" && name != "GRID*") continue;
    if (s.find('\t') != std::string::npos)
      input_error("{}:{}: GRID card with a tab: write its fields with spaces or commas", file,
                  lineno);
    if (!free) {
      auto field = [](const std::string& line, std::size_t at, std::size_t width) {
        return at < line.size() ? trim(std::string_view(line).substr(at, width)) : std::string();
      };
      if (name == "GRID") {
        for (int k = 1; k <= 6; ++k) f.push_back(field(s, 8 * k, 8));
      } else {
        // Large field: ID, CP, X1, X2 on this line, X3, CD on the continuation ('*' in column 1).
        for (int k = 0; k < 4; ++k) f.push_back(field(s, 8 + 16 * k, 16));
        if (l + 1 >= last || lines[l + 1].empty() || lines[l + 1][0] != '*')
          input_error(
              "{}:{}: large-field GRID* card without its continuation line ('*' in "
              "column 1, then X3 and CD)",
              file, lineno);
        ++l;
        for (int k = 0; k < 2; ++k) f.push_back(field(lines[l], 8 + 16 * k, 16));
      }
    }
    f.resize(std::max<std::size_t>(f.size(), 7));
    long id = 0;
    if (!parse_int(f[1], id) || id < 1)
      input_error("{}:{}: GRID: field 2 (ID): expected a positive integer, got '{}'", file, lineno,
                  f[1]);
    for (int k : {2, 6})
      if (!f[k].empty() && f[k] != "0")
        input_error(
            "{}:{}: GRID {}: {} = {}: only the basic coordinate system is read (leave {} blank "
            "or 0; export the grid in basic coordinates)",
            file, lineno, id, k == 2 ? "CP" : "CD", f[k], k == 2 ? "CP" : "CD");
    Vec3 x;
    for (int d = 0; d < 3; ++d) {
      const std::string& v = f[3 + d];
      if (v.empty()) continue;  // a blank real field is 0.0
      if (!bulk_real(v, x[d]))
        input_error("{}:{}: GRID {}: field X{}: expected a real number, got '{}'", file, lineno, id,
                    d + 1, v);
    }
    if (const auto [it, fresh] = seen.emplace(id, lineno); !fresh)
      input_error("{}:{}: GRID {} given twice (first at line {})", file, lineno, id, it->second);
    t.ids.push_back(id);
    t.xyz.push_back(x);
  }
  if (t.ids.empty())
    input_error("{}: no GRID cards{}{}", file, first > 0 ? " after BEGIN BULK" : "",
                include ? " (INCLUDE statements are not followed: give the file with the GRID "
                          "cards)"
                        : "");
  return t;
}

ModalModel read_nastran_modes(const fs::path& modes_path, const fs::path& grid_path) {
  const std::string file = modes_path.string();
  if (!is_nastran_modes(modes_path))
    input_error("{}: expected a NASTRAN .f06 or .pch (punch) file", file);
  const std::vector<std::string> lines = read_lines(modes_path, "NASTRAN modes file");
  const std::map<int, RawMode> raw = lower(modes_path.extension().string()) == ".f06"
                                         ? read_f06(file, lines)
                                         : read_punch(file, lines);
  int expect = 1;
  for (const auto& [n, m] : raw)
    if (n != expect++)
      input_error(
          "{}: eigenvector of mode {} missing (the modes must be numbered 1..N without gaps; "
          "the file has {} up to mode {})",
          file, expect - 1, raw.size(), raw.rbegin()->first);
  const NodeTable grid = lower(grid_path.extension().string()) == ".csv"
                             ? read_nodes_csv(grid_path)
                             : read_bulk_grids(grid_path);
  std::map<long, std::size_t> index;
  for (std::size_t k = 0; k < grid.ids.size(); ++k) index.emplace(grid.ids[k], k);
  ModalModel model;
  model.nodes = grid.xyz;
  for (const auto& [n, m] : raw) {
    Mode mode;
    mode.name = fmt::format("mode{}", n);
    mode.freq_hz = m.freq_hz;
    mode.gen_mass = m.gen_mass;
    mode.damping = 0;
    mode.shape.assign(grid.ids.size(), Vec3{});
    std::vector<bool> seen(grid.ids.size(), false);
    for (std::size_t r = 0; r < m.ids.size(); ++r) {
      const auto it = index.find(m.ids[r]);
      if (it == index.end())
        input_error("{}:{}: mode {}: grid point {} is not in {}", file, m.row_line[r], n, m.ids[r],
                    grid_path.string());
      if (seen[it->second])
        input_error("{}:{}: mode {}: grid point {} given twice", file, m.row_line[r], n, m.ids[r]);
      seen[it->second] = true;
      mode.shape[it->second] = m.t[r];
    }
    const auto missing = std::find(seen.begin(), seen.end(), false);
    if (missing != seen.end())
      input_error(
          "{}:{}: mode {}: no eigenvector value for grid point {} of {} (the mode has {} of its "
          "{} grid points: a truncated file, or a vector output set that leaves points out?)",
          file, m.line, n, grid.ids[std::size_t(missing - seen.begin())], grid_path.string(),
          std::count(seen.begin(), seen.end(), true), grid.ids.size());
    model.modes.push_back(std::move(mode));
  }
  check_modal(model, file);
  return model;
}

}  // namespace sg::structure
