// The ranks of a distributed run (MPI) as the rest of the code sees them: who am I, how many are
// we, and the few collective operations the solver needs. comm.cpp is the only file that names
// MPI; a build without MPI, or a process that did not start MPI (the Python module, the tests),
// is one rank and every operation here is a local no-op or copy.
#pragma once
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <vector>

#include "core/types.hpp"

namespace sg::par {

// Starts MPI for the life of the object when the build has it and the process was launched by
// mpirun (or asked for it); the destructor finalises. Holds nothing otherwise.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

bool mpi_built();  // the build links MPI
int rank();        // 0 when not distributed
int size();        // 1 when not distributed
inline bool distributed() {
  return size() > 1;
}
inline bool root() {
  return rank() == 0;
}

// Ends every rank at once with `code` as the exit status (MPI_Abort): a rank that fails alone
// must not leave the others waiting in a collective. Only returns when not distributed.
[[noreturn]] void abort_all(int code);

// Every rank's `mine` bytes, concatenated in rank order, on every rank; counts[r] is rank r's
// share.
std::vector<char> allgather_bytes(const void* mine, std::size_t bytes,
                                  std::vector<std::size_t>& counts);
// root's n bytes at data, on every rank.
void broadcast_bytes(void* data, std::size_t bytes, int root);
real max_all(real x);
long sum_all(long x);
void barrier();

// Non-blocking point-to-point messages of reals for the halo exchange: post the receives and
// the sends, then wait for all of them.
class Messages {
 public:
  void receive(real* data, std::size_t n, int from, int tag);
  void send(const real* data, std::size_t n, int to, int tag);
  void wait();  // every posted message has completed
  ~Messages();

 private:
  std::vector<void*> requests_;
};
// Bytes and messages sent by this rank so far (the halo's cost, docs/performance.md).
struct Traffic {
  long messages = 0;
  long bytes = 0;
};
Traffic& traffic();

// Every rank's items (trivially copyable), concatenated in rank order, on every rank.
template <class T>
std::vector<T> allgather(const std::vector<T>& mine) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!distributed()) return mine;
  std::vector<std::size_t> counts;
  const std::vector<char> all = allgather_bytes(mine.data(), mine.size() * sizeof(T), counts);
  std::vector<T> out(all.size() / sizeof(T));
  if (!all.empty()) std::memcpy(out.data(), all.data(), all.size());
  return out;
}

}  // namespace sg::par
