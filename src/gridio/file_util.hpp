// File helpers shared by the grid readers and writers (internal to sg_gridio).
#pragma once
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace sg::detail {

// Whole file as bytes; InputError naming the path when it cannot be read.
std::string read_file_bytes(const std::string& path);

// Runs write(tmp) for tmp = `<path>.tmp`, then renames tmp onto path. If write throws or the
// rename fails, tmp is removed and `path` is left as it was (an InputError says so).
template <class Write>
void write_atomically(const std::string& path, Write&& write) {
  const std::string tmp = path + ".tmp";
  try {
    write(tmp);
  } catch (const InputError& e) {
    std::remove(tmp.c_str());
    throw InputError(fmt::format("{}; the previous {} (if any) is kept", e.what(),
                                 std::filesystem::path(path).filename().string()));
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    input_error("{}: cannot rename {} onto it: {}", path, tmp, ec.message());
  }
}

// write_atomically for stream writers: opens the binary stream, checks it after flushing.
template <class Write>
void write_stream_atomically(const std::string& path, Write&& write) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) input_error("{}: cannot create {}", path, tmp);
    write(out);
    out.flush();
    out.close();
    if (out.fail()) input_error("{}: writing {} failed (disk full?)", path, tmp);
  });
}

}  // namespace sg::detail
