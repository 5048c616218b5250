// Test helper: the stillgrid executable (STILLGRID_EXE) run as a child process, one thread, its
// output to a log file, optionally under a resource limit (setrlimit).
#pragma once
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sg::testing {

// Starts `stillgrid <args>` with `limit` on `resource` when resource >= 0; its pid.
inline pid_t start_stillgrid(const std::vector<std::string>& args, const std::string& log,
                             int resource = -1, rlim_t limit = 0) {
  std::vector<std::string> argv_s = {STILLGRID_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    setenv("OMP_NUM_THREADS", "1", 1);
    if (resource >= 0) {
      const rlimit r{limit, limit};
      if (setrlimit(resource, &r) != 0) _exit(126);
    }
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The exit code of a child, or minus the signal that ended it.
inline int wait_child(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// `stillgrid <args>` as above, to its end: the exit code, or minus the signal that ended it
// (126: the limit could not be set).
inline int run_stillgrid(const std::vector<std::string>& args, const std::string& log,
                         int resource = -1, rlim_t limit = 0) {
  return wait_child(start_stillgrid(args, log, resource, limit));
}

inline std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace sg::testing
