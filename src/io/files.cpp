#include "io/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/error.hpp"

namespace sg {

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    input_error("{}: cannot write (check that the directory exists and is writable)", tmp);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      input_error("{}: write failed: {}", tmp, std::strerror(err));
    }
    done += std::size_t(n);
  }
  // On disk before the rename, so that not even a power cut leaves a half-written file in place.
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    input_error("{}: write failed (disk full?): {}", tmp, std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) input_error("{}: cannot rename from {}: {}", path, tmp, ec.message());
  // The rename itself: sync the directory (best effort).
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void prepare_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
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
