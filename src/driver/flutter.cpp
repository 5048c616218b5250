#include "driver/flutter.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "core/text.hpp"
#include "driver/signals.hpp"
#include "driver/sweep.hpp"
#include "io/config.hpp"
#include "io/files.hpp"

extern char** environ;

namespace sg::driver {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---- pure logic --------------------------------------------------------------------------------

namespace {

std::optional<double> finite_number(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  const double v = j[key].get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

bool same_vf(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

nlohmann::json opt_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string opt_str(const std::optional<double>& v, const char* spec) {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string("-");
}

}  // namespace

std::vector<std::string> comma_list(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = text.find(',', at);
    out.push_back(trim(std::string_view(text).substr(
        at, comma == std::string::npos ? std::string::npos : comma - at)));
    if (comma == std::string::npos) return out;
    at = comma + 1;
  }
}

std::vector<double> parse_vf_list(const std::string& text) {
  const char* usage = "expected comma-separated positive speed indices, e.g. --vf 0.25,0.27,0.29";
  if (trim(text).empty()) input_error("--vf: empty list; {}", usage);
  std::vector<double> out;
  std::set<std::string> names;
  for (const std::string& tok : comma_list(text)) {
    if (tok.empty()) input_error("--vf {}: empty entry; {}", text, usage);
    double v = 0;
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || end != tok.data() + tok.size() || !std::isfinite(v))
      input_error("--vf {}: '{}' is not a number; {}", text, tok, usage);
    if (v <= 0) input_error("--vf {}: {} is not positive; {}", text, tok, usage);
    if (!names.insert(vf_dir_name(v)).second)
      input_error("--vf {}: {} is given twice (V_f values must differ in the first 4 decimals)",
                  text, tok);
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string vf_dir_name(double vf) {
  return fmt::format("vf_{:.4f}", vf);
}

JobPlan plan_jobs(int n_vf, int cores, int jobs_option, int omp_threads_env) {
  cores = std::max(1, cores);
  n_vf = std::max(1, n_vf);
  JobPlan p;
  if (jobs_option > 0)
    p.jobs = jobs_option;
  else if (omp_threads_env > 0)
    p.jobs = std::max(1, cores / omp_threads_env);
  else
    p.jobs = std::min(n_vf, cores);
  p.jobs = std::min(p.jobs, n_vf);
  p.threads = std::max(1, cores / p.jobs);
  return p;
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::Ok:
      return "ok";
    case RunStatus::NotConverged:
      return "not-converged";
    case RunStatus::Diverged:
      return "diverged";
    case RunStatus::Failed:
      break;
  }
  return "failed";
}

FlutterRun classify_run(double vf, int exit_code, const nlohmann::json& summary) {
  FlutterRun r;
  r.vf = vf;
  r.dir = vf_dir_name(vf);
  r.exit_code = exit_code;
  const nlohmann::json ae =
      summary.is_object() && summary.contains("aeroelastic") && summary["aeroelastic"].is_object()
          ? summary["aeroelastic"]
          : nlohmann::json::object();
  r.aeroelastic = ae;
  auto fail = [&](std::string why) {
    r.status = RunStatus::Failed;
    r.damping.reset();
    r.error = std::move(why);
    return r;
  };
  if (exit_code == 3) {
    r.status = RunStatus::Diverged;
    r.freq_hz = finite_number(ae, "freq_hz");
    r.freq_ratio = finite_number(ae, "freq_ratio");
    return r;
  }
  if (exit_code == 1) return fail("bad input (exit code 1)");
  if (exit_code == 130 || exit_code == 143)
    return fail(fmt::format("stopped by {}", exit_code == 130 ? "SIGINT" : "SIGTERM"));
  if (exit_code == 127) return fail("could not execute the run (exit code 127)");
  if (exit_code > 128) return fail(fmt::format("killed by signal {}", exit_code - 128));
  if (exit_code != 0 && exit_code != 2) return fail(fmt::format("exit code {}", exit_code));
  if (!summary.is_object()) return fail("no readable summary.json");
  if (ae.empty()) return fail("summary.json has no \"aeroelastic\" results");
  if (const auto v = finite_number(ae, "vf"); !v || !same_vf(*v, vf))
    return fail(v ? fmt::format("summary.json is for V_f = {}", *v)
                  : std::string("summary.json has no aeroelastic.vf"));
  r.damping = finite_number(ae, "damping");
  if (!r.damping) return fail("summary.json has no finite aeroelastic.damping");
  r.damping_scatter = finite_number(ae, "damping_scatter");
  r.freq_hz = finite_number(ae, "freq_hz");
  r.freq_ratio = finite_number(ae, "freq_ratio");
  r.status = exit_code == 0 ? RunStatus::Ok : RunStatus::NotConverged;
  return r;
}

FlutterRun reused_run(double vf, const nlohmann::json& summary) {
  int code = 0;
  if (summary.is_object()) {
    const std::string stopped =
        summary.contains("stopped") && summary["stopped"].is_string() ? summary["stopped"] : "";
    if (stopped == "diverged")
      code = 3;
    else if (stopped == "SIGINT")
      code = 130;
    else if (stopped == "SIGTERM")
      code = 143;
    else if (!stopped.empty())
      code = 4;
    else if (summary.contains("converged") && summary["converged"] == false)
      code = 2;
  }
  FlutterRun r = classify_run(vf, code, summary);
  r.reused = true;
  return r;
}

ReuseAction reuse_action(double vf, const nlohmann::json& summary, bool has_checkpoint, bool rerun,
                         std::optional<double> recorded_vf) {
  if (rerun) return ReuseAction::Fresh;
  if (!summary.is_object()) return has_checkpoint ? ReuseAction::Restart : ReuseAction::Fresh;
  const nlohmann::json ae = summary.contains("aeroelastic") ? summary["aeroelastic"] : summary;
  const auto v = finite_number(ae, "vf") ? finite_number(ae, "vf") : recorded_vf;
  if (!v || !same_vf(*v, vf)) return ReuseAction::Fresh;  // another run's directory
  nlohmann::json s = summary;
  s["aeroelastic"]["vf"] = *v;  // a diverged run's summary may not hold it
  const FlutterRun r = reused_run(vf, s);
  if (r.usable()) return ReuseAction::Reuse;
  if ((r.exit_code == 130 || r.exit_code == 143) && has_checkpoint) return ReuseAction::Restart;
  return ReuseAction::Fresh;
}

namespace {

// The crossing of the deciding damping (the dominant response of ξ1) through zero.
FlutterPoint find_crossing(std::vector<FlutterRun> runs) {
  std::erase_if(runs, [](const FlutterRun& r) { return !r.usable(); });
  std::sort(runs.begin(), runs.end(),
            [](const FlutterRun& a, const FlutterRun& b) { return a.vf < b.vf; });
  FlutterPoint p;
  if (runs.empty()) {
    p.note = "no run gave a result";
    return p;
  }
  struct Crossing {
    std::size_t k;  // between runs k and k + 1
    bool destabilising;
    std::optional<double> vf, freq_ratio;
  };
  std::vector<Crossing> cr;
  for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
    const FlutterRun &a = runs[k], &b = runs[k + 1];
    if (a.stable() == b.stable()) continue;
    Crossing c{k, a.stable(), std::nullopt, std::nullopt};
    if (a.damping && b.damping) {
      const double t = *a.damping / (*a.damping - *b.damping);
      c.vf = a.vf + t * (b.vf - a.vf);
      if (a.freq_ratio && b.freq_ratio)
        c.freq_ratio = *a.freq_ratio + t * (*b.freq_ratio - *a.freq_ratio);
    }
    cr.push_back(c);
  }
  const FlutterRun &lo = runs.front(), &hi = runs.back();
  if (cr.empty()) {
    p.note = lo.stable()
                 ? fmt::format(
                       "all runs stable: the flutter point lies above V_f = {} (extend the sweep "
                       "upwards)",
                       hi.vf)
                 : fmt::format(
                       "all runs unstable: the flutter point lies below V_f = {} (extend the "
                       "sweep downwards)",
                       lo.vf);
    return p;
  }
  auto chosen =
      std::find_if(cr.begin(), cr.end(), [](const Crossing& c) { return c.destabilising; });
  std::vector<std::string> notes;
  if (chosen == cr.end()) {
    chosen = cr.begin();
    notes.push_back("the damping only rises through zero with V_f (unstable below, stable above)");
  } else if (!lo.stable()) {
    notes.push_back(fmt::format(
        "the lowest run, V_f = {}, is already unstable; the first crossing from stable to "
        "unstable is reported",
        lo.vf));
  }
  const FlutterRun &a = runs[chosen->k], &b = runs[chosen->k + 1];
  p.vf = chosen->vf;
  p.freq_ratio = chosen->freq_ratio;
  p.bracket = {a.vf, b.vf};
  if (!p.vf)
    notes.push_back(fmt::format(
        "the run at V_f = {} diverged: the flutter point lies between V_f = {} and {} (no "
        "damping to interpolate; refine the sweep there)",
        a.damping ? b.vf : a.vf, a.vf, b.vf));
  for (auto it = cr.begin(); it != cr.end(); ++it)
    if (it != chosen)
      p.other_crossings.push_back(it->vf ? *it->vf : 0.5 * (runs[it->k].vf + runs[it->k + 1].vf));
  if (!p.other_crossings.empty())
    notes.push_back(fmt::format("{} sign changes of the damping in the sweep", cr.size()));
  for (std::size_t k = 0; k < notes.size(); ++k) p.note += (k ? "; " : "") + notes[k];
  return p;
}

// A growing component of any generalised coordinate's response (the two poles each one's fit
// keeps, `aeroelastic.modes` of the run) in a run that the deciding response calls stable, at a
// frequency more than 10 % from the deciding one: another branch, which the decision does not
// see (at M = 1.141 a mode-3 branch that the case's step damps, docs/validation.md §6). The
// least damped such component over the runs, or nothing.
std::string hidden_branch_note(const std::vector<FlutterRun>& runs) {
  const FlutterRun* at = nullptr;
  double zeta = 0, freq = 0;
  int mode = 0;
  for (const FlutterRun& r : runs) {
    if (!r.usable() || !r.stable() || !r.freq_hz || !r.aeroelastic.contains("modes")) continue;
    for (const auto& m : r.aeroelastic["modes"]) {
      for (const auto* e : {&m, m.contains("second") ? &m["second"] : nullptr}) {
        if (!e) continue;
        const auto z = finite_number(*e, "zeta"), f = finite_number(*e, "freq_hz");
        if (!z || !f || *z >= zeta || std::abs(*f - *r.freq_hz) <= 0.1 * *r.freq_hz) continue;
        at = &r, zeta = *z, freq = *f, mode = m.value("mode", 0);
      }
    }
  }
  if (!at) return {};
  return fmt::format(
      "at V_f = {} the response of xi{} has a growing component at {:.1f} Hz (zeta = {:.4f}), "
      "another branch than the xi1 response that decides ({:.1f} Hz): the sweep does not see it "
      "(`stillgrid rom` gives the crossings of every branch)",
      at->vf, mode, freq, zeta, *at->freq_hz);
}

}  // namespace

FlutterPoint find_flutter_point(std::vector<FlutterRun> runs) {
  FlutterPoint p = find_crossing(runs);
  if (const std::string h = hidden_branch_note(runs); !h.empty())
    p.note += (p.note.empty() ? "" : "; ") + h;
  return p;
}

nlohmann::json flutter_summary(std::vector<FlutterRun> runs, const FlutterPoint& p) {
  std::sort(runs.begin(), runs.end(),
            [](const FlutterRun& a, const FlutterRun& b) { return a.vf < b.vf; });
  nlohmann::json s;
  s["flutter_vf"] = opt_json(p.vf);
  s["freq_ratio"] = opt_json(p.freq_ratio);
  s["mach"] = nullptr;
  s["mass_ratio"] = nullptr;
  for (const auto& r : runs)
    if (!r.aeroelastic.empty()) {
      for (const char* k : {"mach", "mass_ratio", "omega_alpha"})
        if (const auto v = finite_number(r.aeroelastic, k)) s[k] = *v;
      break;
    }
  if (p.bracket) s["bracket"] = {p.bracket->first, p.bracket->second};
  if (!p.other_crossings.empty()) s["other_crossings"] = p.other_crossings;
  if (!p.note.empty()) s["note"] = p.note;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json j;
    j["vf"] = r.vf;
    j["damping"] = opt_json(r.damping);
    j["freq_hz"] = opt_json(r.freq_hz);
    j["freq_ratio"] = opt_json(r.freq_ratio);
    j["stable"] = r.usable() ? nlohmann::json(r.stable()) : nlohmann::json(nullptr);
    j["status"] = status_name(r.status);
    j["dir"] = r.dir;
    j["reused"] = r.reused;
    if (!r.error.empty()) j["error"] = r.error;
    list.push_back(j);
  }
  s["runs"] = list;
  return s;
}

std::string flutter_table(std::vector<FlutterRun> runs, const FlutterPoint& p) {
  std::sort(runs.begin(), runs.end(),
            [](const FlutterRun& a, const FlutterRun& b) { return a.vf < b.vf; });
  std::string t = fmt::format("{:>8} {:>12} {:>10} {:>8} {:>7}  {}\n", "V_f", "damping", "freq Hz",
                              "w/w_a", "stable", "status");
  for (const auto& r : runs)
    t +=
        fmt::format("{:>8.4f} {:>12} {:>10} {:>8} {:>7}  {}{}\n", r.vf,
                    opt_str(r.damping, "{:.5f}"), opt_str(r.freq_hz, "{:.4f}"),
                    opt_str(r.freq_ratio, "{:.4f}"), r.usable() ? (r.stable() ? "yes" : "no") : "-",
                    status_name(r.status), r.error.empty() ? "" : " (" + r.error + ")");
  if (p.vf)
    t += fmt::format("flutter: V_f = {:.4f}{} (between V_f = {} and {})\n", *p.vf,
                     p.freq_ratio ? fmt::format(", w/w_a = {:.4f}", *p.freq_ratio) : "",
                     p.bracket->first, p.bracket->second);
  else
    t += "flutter: V_f not found\n";
  if (!p.note.empty()) t += "note: " + p.note + "\n";
  return t;
}

std::optional<std::pair<int, int>> parse_step_line(std::string_view line) {
  std::size_t i = line.find_first_not_of(" \t");
  if (i == std::string_view::npos || line.substr(i, 4) != "step") return std::nullopt;
  i += 4;
  const std::size_t j = line.find_first_not_of(' ', i);
  if (j == i || j == std::string_view::npos) return std::nullopt;
  int n = 0, total = 0;
  const char* end = line.data() + line.size();
  auto r1 = std::from_chars(line.data() + j, end, n);
  if (r1.ec != std::errc() || r1.ptr == end || *r1.ptr != '/') return std::nullopt;
  auto r2 = std::from_chars(r1.ptr + 1, end, total);
  if (r2.ec != std::errc() || (r2.ptr != end && *r2.ptr != ' ' && *r2.ptr != '\t'))
    return std::nullopt;
  if (total <= 0 || n < 0) return std::nullopt;
  return std::pair{n, total};
}

std::string child_error_line(const std::string& text) {
  const std::string prefix = "stillgrid: error: ";
  std::istringstream in(text);
  std::string line, last_error, last;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.starts_with(prefix)) last_error = line.substr(prefix.size());
    if (!trim(line).empty()) last = trim(line);
  }
  return !last_error.empty() ? last_error : last;
}

// ---- the sweep ---------------------------------------------------------------------------------

namespace {

std::atomic<int> g_flutter_signal{0};   // the last SIGINT / SIGTERM received
std::atomic<int> g_flutter_signals{0};  // how many

extern "C" void on_flutter_signal(int sig) {
  g_flutter_signal.store(sig);
  g_flutter_signals.fetch_add(1);
}

}  // namespace

// The counters are cleared before the handler is installed.
SweepSignals::SweepSignals()
    : scope_((g_flutter_signal = 0, g_flutter_signals = 0, on_flutter_signal), 0) {}
int SweepSignals::signal() {
  return g_flutter_signals.load() > 0 ? g_flutter_signal.load() : 0;
}

namespace {

// What the sweep records in a run directory when the run ends: its V_f, exit code and identity.
constexpr const char* kRecordFile = "sweep_run.json";

}  // namespace

std::vector<std::string> launcher_words(const std::string& launcher) {
  std::vector<std::string> words;
  std::istringstream in(launcher);
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty())
    input_error("--launcher '{}': expected a command, e.g. \"mpirun -np 4\"", launcher);
  std::string& prog = words.front();
  if (prog.find('/') == std::string::npos) {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string d; std::getline(dirs, d, ':');)
      if (!d.empty() && ::access((d + "/" + prog).c_str(), X_OK) == 0) {
        prog = d + "/" + prog;
        break;
      }
  }
  if (::access(prog.c_str(), X_OK) != 0)
    input_error("--launcher '{}': cannot find the program {}", launcher, prog);
  return words;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

int omp_threads_env() {
  const char* e = std::getenv("OMP_NUM_THREADS");
  if (!e) return 0;
  char* end = nullptr;
  const long n = std::strtol(e, &end, 10);
  return end != e && n > 0 && n < 100000 ? int(n) : 0;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

std::string case_settings_id(const std::string& case_path,
                             const std::vector<std::string>& overrides) {
  std::string settings;
  for (const auto& [key, value] : load_case(case_path, overrides).resolved)
    settings += key + " = " + value + "\n";
  return fmt::format("{:016x}", std::hash<std::string>{}(settings));
}

bool stopped_with_checkpoint(const std::string& dir) {
  const nlohmann::json s = read_json(dir + "/summary.json");
  return s.is_object() && s.contains("stopped") && s["stopped"].is_string() &&
         s["stopped"] != "diverged" && std::filesystem::exists(dir + "/checkpoint.bin");
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What a finished run must share with the present sweep to be reused: the case's settings (its
// base's included), the overrides and the executable (size and modification time: a rebuilt
// solver may compute something else). A V_f match alone reused runs of an older grid generator.
std::string run_identity(const FlutterOptions& o, const std::string& exe) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path bin = fs::canonical(exe, ec);
  const auto size = ec ? 0 : fs::file_size(bin, ec);
  const auto stamp = ec ? 0 : fs::last_write_time(bin, ec).time_since_epoch().count();
  std::string sets;
  for (const auto& s : o.overrides) sets += s + "\n";
  return fmt::format("{} {:016x} {} {}", case_settings_id(o.case_path, o.overrides),
                     std::hash<std::string>{}(sets), size, stamp);
}

}  // namespace

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}h{:02d}m", t / 3600, (t / 60) % 60);
}

namespace {

// A child `stillgrid run`: its stdout through a pipe (progress), its stderr to a log file.
struct Child {
  std::size_t index = 0;  // into the V_f list
  bool steady = false;    // the sweep's steady start (index unused)
  pid_t pid = -1;
  int fd = -1;          // read end of its stdout
  std::string pending;  // an incomplete line
  std::ofstream log;    // its stdout, as stdout.log
  Clock::time_point start;
  std::optional<Clock::time_point> first_time;
  int first_step = 0, step = 0, total = 0;
  int reported_decile = -1;
  bool exited = false;
  int code = 0;
};

// fork + exec of args with env; stdout to a pipe, stderr to err_log, stdin from /dev/null; in a
// process group of its own (a Ctrl-C on the terminal reaches only the sweep, which forwards it
// once), and sent SIGTERM if the sweep dies.
void spawn(Child& c, const std::vector<std::string>& args, const std::vector<std::string>& env,
           const std::string& err_log, bool append) {
  int p[2];
  if (pipe2(p, O_CLOEXEC) != 0) input_error("flutter: cannot create a pipe: {}", strerror(errno));
  std::vector<char*> av, ev;
  for (const auto& a : args) av.push_back(const_cast<char*>(a.c_str()));
  av.push_back(nullptr);
  for (const auto& e : env) ev.push_back(const_cast<char*>(e.c_str()));
  ev.push_back(nullptr);
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC);
  const int err = ::open(err_log.c_str(), flags, 0644);
  if (err < 0) input_error("{}: cannot write: {}", err_log, strerror(errno));
  const int null_in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) input_error("flutter: cannot start a run: {}", strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(143);
    dup2(p[1], 1);
    dup2(err, 2);
    if (null_in >= 0) dup2(null_in, 0);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    execve(av[0], av.data(), ev.data());
    const char msg[] = "stillgrid: error: cannot execute the stillgrid executable\n";
    [[maybe_unused]] auto n = write(2, msg, sizeof(msg) - 1);
    _exit(127);
  }
  setpgid(pid, pid);  // also here, against the race with the first kill()
  ::close(p[1]);
  ::close(err);
  if (null_in >= 0) ::close(null_in);
  fcntl(p[0], F_SETFL, fcntl(p[0], F_GETFL) | O_NONBLOCK);
  c.pid = pid;
  c.fd = p[0];
  c.start = Clock::now();
}

// One line per V_f: redrawn in place on a terminal, else printed at start, per 10% and at the end.
class Progress {
 public:
  Progress(const std::vector<double>& vf, bool tty, std::string prefix = "")
      : vf_(vf), text_(vf.size()), tty_(tty), prefix_(std::move(prefix)) {}
  void set(std::size_t k, std::string text, bool print_now) {
    text_[k] = std::move(text);
    if (!tty_ && print_now) fmt::print("{}V_f {:.4f}: {}\n", prefix_, vf_[k], text_[k]);
    if (!tty_) std::fflush(stdout);
  }
  void draw(bool force = false) {
    if (!tty_) return;
    const auto now = Clock::now();
    if (!force && drawn_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::string out;
    if (drawn_) out += fmt::format("\x1b[{}A", vf_.size());
    for (std::size_t k = 0; k < vf_.size(); ++k)
      out += fmt::format("\r\x1b[K{}V_f {:.4f}: {}\n", prefix_, vf_[k], text_[k].substr(0, 66));
    fmt::print("{}", out);
    std::fflush(stdout);
    drawn_ = true;
  }

 private:
  std::vector<double> vf_;
  std::vector<std::string> text_;
  bool tty_;
  std::string prefix_;
  bool drawn_ = false;
  Clock::time_point last_{};
};

std::string bar(double frac) {
  const int n = std::clamp(int(frac * 20 + 1e-9), 0, 20);
  return "[" + std::string(n, '#') + std::string(20 - n, '.') + "]";
}

}  // namespace

std::string case_stem(const std::string& case_path) {
  fs::path p = fs::path(case_path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.extension() == ".toml") p = p.stem() == "case" ? p.parent_path() : p.stem();
  const std::string s = p.filename().string();
  return s.empty() ? "case" : s;
}

std::string flutter_output_dir(const FlutterOptions& o) {
  return o.output.empty() ? "results/flutter_" + case_stem(o.case_path) : o.output;
}

namespace {

std::string run_result_text(const FlutterRun& r, double seconds) {
  std::string t;
  if (r.status == RunStatus::Diverged)
    t = "diverged (unstable)";
  else if (r.usable())
    t = fmt::format("zeta = {:.5f}{}{}", *r.damping,
                    r.freq_hz ? fmt::format(", {:.4g} Hz", *r.freq_hz) : "",
                    r.status == RunStatus::NotConverged ? " (not converged)" : "");
  else
    t = "FAILED: " + r.error;
  if (r.reused) return "reused: " + t;
  return fmt::format("done in {}: {}", clock_text(seconds), t);
}

}  // namespace

SweepContext make_sweep_context(const std::string& case_path, const std::string& dir,
                                const std::vector<std::string>& overrides,
                                const FlutterOptions& o) {
  SweepContext c;
  c.case_path = case_path;
  c.dir = dir;
  c.overrides = overrides;
  c.exe = !o.executable.empty() ? o.executable : "/proc/self/exe";
  FlutterOptions id = o;
  id.overrides = overrides;
  c.identity = run_identity(id, c.exe);
  if (!o.launcher.empty()) {
    // The launcher execs the executable by name in another process: the real path, not
    // /proc/self/exe. Its runs are not those of another launcher (a rank count without
    // grid.sub_blocks changes the bits).
    std::error_code ec;
    c.exe = fs::canonical(c.exe, ec).string();
    c.launcher = launcher_words(o.launcher);
    c.identity += " launcher " + o.launcher;
  }
  c.jobs_option = o.jobs;
  c.rerun = o.rerun;
  c.command = o.command;
  prepare_output_dir(dir);
  return c;
}

namespace {

// The V_f directories of a sweep directory that hold a finished run of this identity.
std::vector<FlutterRun> finished_runs(const SweepContext& ctx) {
  std::vector<FlutterRun> out;
  std::error_code ec;
  if (ctx.rerun) return out;
  for (const auto& e : fs::directory_iterator(ctx.dir, ec)) {
    if (!e.is_directory() || !e.path().filename().string().starts_with("vf_")) continue;
    const nlohmann::json rec = read_json((e.path() / kRecordFile).string());
    const auto vf = finite_number(rec, "vf");
    if (!vf || !rec.contains("identity") || rec["identity"] != ctx.identity ||
        e.path().filename().string() != vf_dir_name(*vf))
      continue;
    const nlohmann::json s = read_json((e.path() / "summary.json").string());
    if (reuse_action(*vf, s, false, false, vf) == ReuseAction::Reuse)
      out.push_back(reused_run(*vf, s));
  }
  return out;
}

// Runs (or reuses) the V_f values in ctx.dir, in parallel; returns those that ended. A run with
// bad input throws InputError (the others are stopped); a SIGINT / SIGTERM stops the batch, the
// runs keeping their checkpoints (g_flutter_signal says which).
std::vector<FlutterRun> run_batch(SweepContext& ctx, const std::vector<double>& vf,
                                  const std::string& prefix = "") {
  const std::string& dir = ctx.dir;
  const JobPlan plan =
      plan_jobs(int(vf.size()), available_cores(), ctx.jobs_option, omp_threads_env());
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (!std::string_view(*e).starts_with("OMP_NUM_THREADS=")) env.emplace_back(*e);
  env.push_back(fmt::format("OMP_NUM_THREADS={}", plan.threads));
  const bool tty = isatty(1) != 0;
  Progress progress(vf, tty, prefix);
  std::vector<std::optional<FlutterRun>> results(vf.size());
  std::vector<ReuseAction> action(vf.size());
  std::vector<std::size_t> queue;
  for (std::size_t k = 0; k < vf.size(); ++k) {
    const std::string rd = dir + "/" + vf_dir_name(vf[k]);
    const nlohmann::json s = read_json(rd + "/summary.json");
    const nlohmann::json rec = read_json(rd + "/" + kRecordFile);
    const std::optional<double> recorded = finite_number(rec, "vf");
    // A finished run of another case file, other overrides or another build is run again.
    const bool same =
        rec.is_object() && rec.contains("identity") && rec["identity"] == ctx.identity;
    action[k] =
        reuse_action(vf[k], s, fs::exists(rd + "/checkpoint.bin"), ctx.rerun || !same, recorded);
    if (action[k] == ReuseAction::Reuse) {
      results[k] = reused_run(vf[k], s);
      progress.set(k, run_result_text(*results[k], 0), true);
    } else {
      queue.push_back(k);
      progress.set(k, action[k] == ReuseAction::Restart ? "waiting (to restart)" : "waiting",
                   false);
    }
  }
  fmt::print("{}{} V_f values, {} to run ({} at a time, {} thread(s) each), in {}\n", prefix,
             vf.size(), queue.size(), plan.jobs, plan.threads, dir);
  std::fflush(stdout);
  progress.draw(true);
  // The case's steady flow, computed once for the sweep (`run --steady-only`): every new run
  // starts from it (`--steady-start`), the same bits as computing its own (RunOptions). A run
  // restarted from its own checkpoint does not need it.
  const std::string steady_dir = dir + "/steady";
  bool need_steady = false, steady_restart = false, use_start = true;
  for (std::size_t k : queue) need_steady = need_steady || action[k] != ReuseAction::Restart;
  if (need_steady && !ctx.rerun) {
    const nlohmann::json rec = read_json(steady_dir + "/" + kRecordFile);
    const nlohmann::json s = read_json(steady_dir + "/summary.json");
    const bool same = rec.is_object() && rec.value("identity", "") == ctx.identity;
    need_steady =
        !(same && s.is_object() && s.value("steady_only", false) && !s.contains("stopped"));
    // One stopped by a signal goes on from its checkpoint, as the runs do.
    steady_restart = same && stopped_with_checkpoint(steady_dir);
  }
  std::vector<Child> running;
  std::size_t next = 0;
  int forwarded = 0;                       // signals passed on to the children
  std::optional<std::string> abort_error;  // a run with bad input: stop the sweep
  auto stopping = [&] { return g_flutter_signals.load() > 0 || abort_error.has_value(); };

  auto handle_line = [&](Child& c, const std::string& line) {
    if (c.log) c.log << line << std::endl;  // flushed: `tail -f stdout.log` follows the run
    const auto st = parse_step_line(line);
    if (!st || c.steady) return;
    const auto now = Clock::now();
    if (!c.first_time) {
      c.first_time = now;
      c.first_step = st->first;
    }
    c.step = st->first;
    c.total = st->second;
    const double elapsed = std::chrono::duration<double>(now - c.start).count();
    const double rate_time = std::chrono::duration<double>(now - *c.first_time).count();
    const int done = c.step - c.first_step;
    const double left = done > 0 ? rate_time / done * (c.total - c.step) : NAN;
    const double frac = double(c.step) / c.total;
    const int decile = std::min(10, int(frac * 10 + 1e-9));
    const bool print = decile > c.reported_decile;
    if (print) c.reported_decile = decile;
    progress.set(
        c.index,
        fmt::format("{} {:3.0f}% step {}/{} {} elapsed, {} left", bar(frac), 100 * frac, c.step,
                    c.total, clock_text(elapsed), done > 0 ? clock_text(left) : "?"),
        print);
  };
  auto read_child = [&](Child& c) {
    char buf[8192];
    while (c.fd >= 0) {
      const ssize_t n = ::read(c.fd, buf, sizeof(buf));
      if (n > 0) {
        c.pending.append(buf, std::size_t(n));
        std::size_t at;
        while ((at = c.pending.find_first_of("\r\n")) != std::string::npos) {
          handle_line(c, c.pending.substr(0, at));
          c.pending.erase(0, at + 1);
        }
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      if (!c.pending.empty()) handle_line(c, c.pending);
      c.pending.clear();
      ::close(c.fd);  // end of file (or an error)
      c.fd = -1;
    }
  };

  try {
    while ((!stopping() && next < queue.size()) || !running.empty()) {
      if (need_steady && running.empty() && !stopping()) {
        // Alone, with the threads of all the slots.
        prepare_output_dir(steady_dir);
        std::error_code ec;
        if (!steady_restart) fs::remove(steady_dir + "/summary.json", ec);
        std::vector<std::string> args = ctx.launcher;
        args.insert(args.end(), {ctx.exe, "run", ctx.case_path, "--steady-only"});
        for (const auto& s : ctx.overrides) args.insert(args.end(), {"--set", s});
        args.insert(args.end(), {steady_restart ? "--restart" : "--output", steady_dir});
        // The record first: a start stopped by a signal is then restarted by this sweep only.
        write_file_atomic(steady_dir + "/" + kRecordFile,
                          nlohmann::json{{"identity", ctx.identity}}.dump() + "\n");
        std::vector<std::string> all = env;
        all.back() = fmt::format("OMP_NUM_THREADS={}", plan.jobs * plan.threads);
        Child c;
        c.steady = true;
        c.log.open(steady_dir + "/stdout.log", steady_restart ? std::ios::app : std::ios::trunc);
        spawn(c, args, all, steady_dir + "/stderr.log", steady_restart);
        fmt::print("{}steady start (pid {}, output {})\n", prefix, c.pid, steady_dir);
        std::fflush(stdout);
        running.push_back(std::move(c));
      }
      // Start runs while there are free slots.
      while (!need_steady && !stopping() && next < queue.size() &&
             int(running.size()) < plan.jobs) {
        const std::size_t k = queue[next++];
        const std::string rd = dir + "/" + vf_dir_name(vf[k]);
        prepare_output_dir(rd);
        std::vector<std::string> args = ctx.launcher;
        args.insert(args.end(), {ctx.exe, "run", ctx.case_path, "--set",
                                 fmt::format("aeroelastic.vf={}", vf[k])});
        const bool restart = action[k] == ReuseAction::Restart;
        if (!restart) {
          std::error_code ec;
          fs::remove(rd + "/summary.json", ec);  // a stale one must not pass for this run's
          fs::remove(rd + "/" + kRecordFile, ec);
          args.insert(args.end(), {"--output", rd});
          if (use_start) args.insert(args.end(), {"--steady-start", steady_dir});
        }
        for (const auto& s : ctx.overrides) args.insert(args.end(), {"--set", s});
        if (restart) args.insert(args.end(), {"--restart", rd});
        Child c;
        c.index = k;
        c.log.open(rd + "/stdout.log", restart ? std::ios::app : std::ios::trunc);
        spawn(c, args, env, rd + "/stderr.log", restart);
        progress.set(
            k, fmt::format("{} (pid {}, output {})", restart ? "restarting" : "started", c.pid, rd),
            true);
        running.push_back(std::move(c));
      }
      if (running.empty()) continue;  // nothing more to start, or stopping
      // Forward each signal received to the runs (they stop cleanly, a second one at once).
      for (int n = g_flutter_signals.load(); forwarded < n; ++forwarded)
        for (auto& c : running)
          if (!c.exited) kill(c.pid, g_flutter_signal.load());
      std::vector<pollfd> fds;
      for (auto& c : running)
        if (c.fd >= 0) fds.push_back({c.fd, POLLIN, 0});
      if (!fds.empty())
        poll(fds.data(), fds.size(), 200);  // EINTR on a signal: handled above next time
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (auto& c : running) read_child(c);
      // Reap the runs that ended.
      for (auto it = running.begin(); it != running.end();) {
        Child& c = *it;
        int st = 0;
        const pid_t w = waitpid(c.pid, &st, WNOHANG);
        if (w != c.pid) {
          ++it;
          continue;
        }
        read_child(c);
        if (c.fd >= 0) ::close(c.fd);
        c.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        if (c.steady) {
          // Short of its residual drop (2) it is the start each run would have made itself.
          // Diverged (3): the runs compute their own and are classified as before.
          if (c.code == 0 || c.code == 2 || c.code == 3) {
            need_steady = false;
            use_start = c.code != 3;
          } else if (c.code != 130 && c.code != 143 && !abort_error) {
            const std::string line = child_error_line(slurp(steady_dir + "/stderr.log"));
            abort_error = fmt::format("the steady start ({}) ended with exit code {}{}", steady_dir,
                                      c.code, line.empty() ? "" : ": " + line);
          }
          it = running.erase(it);
          continue;
        }
        const std::string rd = dir + "/" + vf_dir_name(vf[c.index]);
        write_file_atomic(
            rd + "/" + kRecordFile,
            nlohmann::json{{"vf", vf[c.index]}, {"exit_code", c.code}, {"identity", ctx.identity}}
                    .dump() +
                "\n");
        FlutterRun r = classify_run(vf[c.index], c.code, read_json(rd + "/summary.json"));
        const double secs = std::chrono::duration<double>(Clock::now() - c.start).count();
        if (r.usable()) {
          ctx.run_seconds += secs;
          ++ctx.runs_done;
        }
        if (!r.usable() && c.code != 130 && c.code != 143) {
          const std::string line = child_error_line(slurp(rd + "/stderr.log"));
          if (!line.empty()) r.error += ": " + line;
          if (c.code == 1 && !abort_error) {
            abort_error = fmt::format("run V_f = {} ({}): {}", vf[c.index], rd,
                                      line.empty() ? "bad input (exit code 1)" : line);
            for (auto& other : running)
              if (other.pid != c.pid) kill(other.pid, SIGTERM);
          }
        }
        progress.set(c.index, run_result_text(r, secs), true);
        results[c.index] = std::move(r);
        it = running.erase(it);
      }
      progress.draw();
    }
  } catch (...) {
    for (auto& c : running) {
      if (c.fd >= 0) ::close(c.fd);  // a run blocked on a full pipe gets EPIPE
      kill(c.pid, SIGTERM);
      while (waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
    throw;
  }
  progress.draw(true);
  if (abort_error) throw InputError(*abort_error);
  std::vector<FlutterRun> runs;
  for (auto& r : results)
    if (r) runs.push_back(*r);
  return runs;
}

}  // namespace

// The plot of a sweep directory; a missing Python or matplotlib is only a warning.
void run_plot_script(const std::string& script_name, const std::vector<std::string>& args,
                     const std::string& what) {
  const std::string script = STILLGRID_SOURCE_DIR "/scripts/" + script_name;
  const std::string py = "/usr/bin/python3";
  if (access(py.c_str(), X_OK) != 0) {
    fmt::print(stderr, "stillgrid: warning: {} not found; {} not written\n", py, what);
    return;
  }
  std::vector<std::string> all = {py, script};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> av;
  for (auto& x : all) av.push_back(x.data());
  av.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(py.c_str(), av.data());
    _exit(127);
  }
  int st = 0, seen = g_flutter_signals.load();
  pid_t w = -1;
  while (pid > 0 && (w = waitpid(pid, &st, 0)) < 0 && errno == EINTR)
    if (g_flutter_signals.load() > seen) {  // a Ctrl-C while plotting stops the plot
      seen = g_flutter_signals.load();
      kill(pid, g_flutter_signal.load());
    }
  if (pid < 0 || w != pid || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
    fmt::print(stderr, "stillgrid: warning: {} {} failed; {} not written\n", py, script, what);
}

namespace {

void print_stop(const char* what, int sig, int done, std::size_t total,
                const std::string& command) {
  fmt::print(stderr,
             "stillgrid: flutter {} stopped by {}: {} of {} runs finished; the stopped runs kept "
             "their checkpoints\n",
             what, sig == SIGINT ? "SIGINT" : "SIGTERM", done, total);
  fmt::print(stderr,
             "stillgrid: resume with the same command (finished runs are reused, stopped ones "
             "restarted; --rerun runs all again): {}\n",
             command);
}

// The flutter mode of a search: the coupled mode at the flutter frequency, by the amplitudes of
// the generalised coordinates in the run nearest the crossing (largest = 1).
nlohmann::json flutter_mode(const FlutterRun& r) {
  nlohmann::json m = nlohmann::json::object();
  if (!r.aeroelastic.contains("modes") || !r.aeroelastic["modes"].is_array()) return m;
  std::vector<double> amp;
  for (const auto& e : r.aeroelastic["modes"]) {
    const auto a = finite_number(e, "amplitude");
    const auto f = finite_number(e, "freq_hz");
    const bool same = f && r.freq_hz && std::abs(*f - *r.freq_hz) <= 0.05 * *r.freq_hz;
    amp.push_back(a && same ? std::abs(*a) : 0.0);
  }
  const double top = amp.empty() ? 0 : *std::max_element(amp.begin(), amp.end());
  if (top <= 0) return m;
  std::string label;
  for (std::size_t i = 0; i < amp.size(); ++i) {
    amp[i] /= top;
    if (amp[i] >= 0.1) label += fmt::format("{}{}", label.empty() ? "mode " : "+", i + 1);
  }
  m["participation"] = amp;
  m["label"] = label;
  m["freq_hz"] = opt_json(r.freq_hz);
  return m;
}

}  // namespace

SearchOptions search_options(const FlutterOptions& o) {
  SearchOptions so = o.search;
  if (o.range.size() == 2) {
    so.lo = o.range[0];
    so.hi = o.range[1];
  }
  return so;
}

double case_vf(const std::string& case_path, const std::vector<std::string>& overrides) {
  return load_case(case_path, overrides).aeroelastic.vf;
}

SearchOutcome search_flutter(SweepContext& ctx, const SearchOptions& so,
                             const std::string& prefix) {
  SearchOutcome out;
  std::vector<FlutterRun> runs = finished_runs(ctx);
  out.reused = int(runs.size());
  while (true) {
    const SearchStep st = next_search_step(runs, so);
    out.step = st;
    if (st.kind != SearchStep::Kind::Run) break;
    fmt::print("{}search: running V_f = {:.4f}\n", prefix, fmt::join(st.next, ", "));
    std::fflush(stdout);
    std::vector<FlutterRun> got = run_batch(ctx, st.next, prefix);
    for (auto& r : got) runs.push_back(std::move(r));
    if (g_flutter_signals.load() > 0) {
      out.stopped = g_flutter_signal.load();
      break;
    }
    // A run that failed (not diverged) gives no damping: running it again would fail again.
    for (double v : st.next)
      if (std::none_of(runs.begin(), runs.end(), [&](const FlutterRun& r) {
            return r.usable() && vf_dir_name(r.vf) == vf_dir_name(v);
          })) {
        out.failed = fmt::format("the run at V_f = {} failed (see {}/{}/stderr.log)", v, ctx.dir,
                                 vf_dir_name(v));
        break;
      }
    if (!out.failed.empty()) break;
  }
  out.runs = runs;
  // The run nearest the crossing on the unstable side names the flutter mode.
  if (out.step.kind == SearchStep::Kind::Done && out.step.point.bracket)
    for (const auto& r : runs)
      if (r.vf == out.step.point.bracket->second ||
          (r.vf == out.step.point.bracket->first && out.mode.empty()))
        if (r.usable() && r.damping) out.mode = flutter_mode(r);
  nlohmann::json s = flutter_summary(runs, out.step.point);
  s["case"] = ctx.case_path;
  s["overrides"] = ctx.overrides;
  nlohmann::json sr;
  sr["result"] = out.step.kind == SearchStep::Kind::Done        ? "found"
                 : out.step.kind == SearchStep::Kind::NoBracket ? "no-bracket"
                                                                : "incomplete";
  sr["message"] = out.failed.empty() ? out.step.message : out.failed;
  if (out.step.kind == SearchStep::Kind::Done) {
    sr["uncertainty"] = out.step.uncertainty;
    sr["limited_by"] = out.step.limited_by;
  }
  sr["tolerance"] = so.tol;
  sr["range"] = {so.lo, so.hi};
  sr["start"] = so.start;
  sr["runs_used"] = runs.size();
  sr["runs_reused"] = out.reused;
  s["search"] = sr;
  s["flutter_mode"] = out.mode;
  s["complete"] = out.stopped == 0 && out.failed.empty();
  if (out.stopped) s["stopped"] = out.stopped == SIGINT ? "SIGINT" : "SIGTERM";
  write_file_atomic(ctx.dir + "/summary.json", s.dump(2) + "\n");
  out.summary = s;
  return out;
}

int run_flutter(const FlutterOptions& o) {
  if (o.jobs < 0) input_error("--jobs {}: expected a positive number of parallel runs", o.jobs);
  for (const auto& s : o.overrides)
    if (trim(s.substr(0, s.find('='))) == "aeroelastic.vf")
      input_error("--set {}: the sweep sets aeroelastic.vf for each run; give the values with --vf",
                  s);
  const std::vector<double> vf = o.vf ? parse_vf_list(*o.vf) : std::vector<double>{};
  SearchOptions so = search_options(o);
  const bool search = !o.vf;
  if (search) {
    if (so.start <= 0) so.start = case_vf(o.case_path, o.overrides);
    so.per_round =
        o.jobs > 0 ? o.jobs : std::max(1, available_cores() / std::max(1, omp_threads_env()));
    check_search_options(so);
  }
  const std::string dir = flutter_output_dir(o);
  SweepContext ctx = make_sweep_context(o.case_path, dir, o.overrides, o);
  SweepSignals signals;

  if (search) {
    const SearchOutcome r = search_flutter(ctx, so);
    fmt::print("\n{}", flutter_table(r.runs, r.step.point));
    fmt::print("search: {}\n", r.summary["search"]["message"].get<std::string>());
    if (r.mode.contains("label"))
      fmt::print("flutter mode: {} (participation {:.2f})\n", r.mode["label"].get<std::string>(),
                 fmt::join(r.mode["participation"].get<std::vector<double>>(), " : "));
    fmt::print("runs used: {} ({} reused, {} run now); summary: {}/summary.json\n", r.runs.size(),
               r.reused, int(r.runs.size()) - r.reused, dir);
    std::fflush(stdout);
    if (r.stopped) {
      const int done = int(std::count_if(r.runs.begin(), r.runs.end(),
                                         [](const FlutterRun& x) { return x.usable(); }));
      print_stop("search", r.stopped, done, r.runs.size(), o.command);
      return 128 + r.stopped;
    }
    run_plot_script("plot_flutter.py", {dir}, dir + "/flutter.png");
    if (!r.failed.empty()) {
      fmt::print(stderr, "stillgrid: flutter search: {}\n", r.failed);
      return 2;
    }
    if (r.step.kind != SearchStep::Kind::Done) {
      fmt::print(stderr, "stillgrid: flutter search: no flutter point: {}\n", r.step.message);
      return 2;
    }
    return 0;
  }

  const std::vector<FlutterRun> runs = run_batch(ctx, vf);
  const int sig = g_flutter_signal.load();
  const FlutterPoint point = find_flutter_point(runs);
  nlohmann::json s = flutter_summary(runs, point);
  s["case"] = o.case_path;
  s["complete"] = sig == 0 && runs.size() == vf.size();
  if (sig) s["stopped"] = sig == SIGINT ? "SIGINT" : "SIGTERM";
  write_file_atomic(dir + "/summary.json", s.dump(2) + "\n");
  fmt::print("\n{}", flutter_table(runs, point));
  fmt::print("summary: {}/summary.json\n", dir);
  std::fflush(stdout);
  if (sig) {
    const int done = int(
        std::count_if(runs.begin(), runs.end(), [](const FlutterRun& r) { return r.usable(); }));
    print_stop("sweep", sig, done, vf.size(), o.command);
    return 128 + sig;
  }
  run_plot_script("plot_flutter.py", {dir}, dir + "/flutter.png");
  const bool all =
      std::all_of(runs.begin(), runs.end(), [](const FlutterRun& r) { return r.usable(); });
  if (!all)
    fmt::print(stderr,
               "stillgrid: some runs failed; see their stderr.log; rerun the same command "
               "to run them again\n");
  return all ? 0 : 2;
}

}  // namespace sg::driver
