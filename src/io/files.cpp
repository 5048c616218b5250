#include "io/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <tuple>

#include "core/error.hpp"
#include "par/comm.hpp"

namespace sg {

void write_file_atomic(const std::string& path, const std::string& content) {
  if (!par::root()) return;  // a distributed run's files are written by its root rank
  const std::string tmp = path + ".tmp";
  // On any failure the temporary goes and `path` stays as it was (a full disk or a file-size
  // limit, ulimit -f: main ignores SIGXFSZ, so the write fails with EFBIG instead).
  auto fail = [&](int fd, const char* what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    input_error("{}: {}: {}; the previous {} (if any) is kept", path, what, std::strerror(err),
                std::filesystem::path(path).filename().string());
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(-1, "cannot create the temporary file (is the directory writable?)", errno);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(fd, "write failed", n < 0 ? errno : ENOSPC);
    done += std::size_t(n);
  }
  // On disk before the rename, so that not even a power cut leaves a half-written file in place.
  if (::fsync(fd) != 0) fail(fd, "write failed", errno);
  if (::close(fd) != 0) fail(-1, "write failed", errno);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(-1, "cannot rename the temporary file onto it", ec.value());
  // The rename itself: sync the directory (best effort).
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

namespace {

// A number from a one-value file (cgroup), or -1 (missing, or "max": no limit).
double read_bytes(const std::string& path) {
  std::ifstream in(path);
  double v = -1;
  if (!(in >> v)) return -1;
  return v;
}

}  // namespace

AvailableMemory available_memory() {
  AvailableMemory m{-1, ""};
  std::ifstream info("/proc/meminfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("MemAvailable:", 0) == 0) {
      std::istringstream ls(line.substr(13));
      double kb = 0;
      if (ls >> kb) m = {kb * 1024, "MemAvailable of /proc/meminfo"};
    }
  // The cgroup's limit: v2 (unified) or v1 (memory controller), as seen from inside it. A v1
  // "no limit" is a huge number, which the comparison leaves aside.
  for (auto [limit, usage, what] :
       {std::tuple{"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current", "cgroup v2"},
        std::tuple{"/sys/fs/cgroup/memory/memory.limit_in_bytes",
                   "/sys/fs/cgroup/memory/memory.usage_in_bytes", "cgroup v1"}}) {
    const double l = read_bytes(limit), u = read_bytes(usage);
    if (l > 0 && u >= 0 && (m.bytes < 0 || l - u < m.bytes))
      m = {std::max(0.0, l - u), std::string(what) + " memory limit less usage"};
  }
  if (m.bytes < 0) m = {1e300, "unknown (no /proc/meminfo)"};
  return m;
}

void prepare_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!par::root()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    input_error("{}: cannot create the output directory: {}", dir,
                ec ? ec.message() : "a file of that name exists");
  const std::string probe = (fs::path(dir) / ".write-test").string();
  {
    std::ofstream out(probe);
    if (!out) input_error("{}: output directory is not writable", dir);
  }
  fs::remove(probe, ec);
}

}  // namespace sg
