#include "io/files.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/error.hpp"

namespace sg {

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      input_error("{}: cannot write (check that the directory exists and is writable)", tmp);
    out.write(content.data(), std::streamsize(content.size()));
    out.flush();
    if (!out) input_error("{}: write failed (disk full?)", tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) input_error("{}: cannot rename from {}: {}", path, tmp, ec.message());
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
