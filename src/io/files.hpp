// Small file utilities: atomic writes (temporary file, fsync, rename), output directories.
#pragma once
#include <string>

namespace sg {

// Writes `content` to `path` through `path.tmp`, fsync'ed and renamed (the directory fsync'ed
// too), so a crash mid-write leaves the previous file intact. Throws InputError naming the path
// on failure.
void write_file_atomic(const std::string& path, const std::string& content);

// The memory a new allocation can get: MemAvailable of /proc/meminfo, or less where the
// process's cgroup (v2 memory.max − memory.current) allows less. `source` says which.
struct AvailableMemory {
  double bytes = 0;
  std::string source;
};
AvailableMemory available_memory();

// Creates `dir` (and parents) and checks that a file can be written there; InputError otherwise.
void prepare_output_dir(const std::string& dir);

}  // namespace sg
