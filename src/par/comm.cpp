#include "par/comm.hpp"

#include <cstdlib>

#ifdef STILLGRID_MPI
#include <mpi.h>
#endif

namespace sg::par {

#ifdef STILLGRID_MPI

namespace {
bool active() {
  int on = 0, off = 0;
  MPI_Initialized(&on);
  if (on) MPI_Finalized(&off);
  return on && !off;
}
// Started by a launcher: Open MPI, MPICH and Slurm's PMI set these.
bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_PROCID"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launched() || active()) return;
  int provided = 0;
  // OpenMP threads inside a rank; only the thread that called MPI_Init talks to MPI.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // Errors end the run with a message instead of being returned and ignored.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
}
MpiSession::~MpiSession() {
  if (active()) MPI_Finalize();
}
bool mpi_built() {
  return true;
}
int rank() {
  if (!active()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int size() {
  if (!active()) return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}
void abort_all(int code) {
  if (distributed()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}
std::vector<char> allgather_bytes(const void* mine, std::size_t bytes,
                                  std::vector<std::size_t>& counts) {
  const int n = size();
  std::vector<long> len(n);
  long b = long(bytes);
  MPI_Allgather(&b, 1, MPI_LONG, len.data(), 1, MPI_LONG, MPI_COMM_WORLD);
  std::vector<int> cnt(n), off(n);
  long total = 0;
  counts.resize(n);
  for (int r = 0; r < n; ++r) {
    counts[r] = std::size_t(len[r]);
    cnt[r] = int(len[r]);
    off[r] = int(total);
    total += len[r];
  }
  std::vector<char> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(mine, int(bytes), MPI_BYTE, all.data(), cnt.data(), off.data(), MPI_BYTE,
                 MPI_COMM_WORLD);
  return all;
}
void broadcast_bytes(void* data, std::size_t bytes, int root) {
  if (!distributed()) return;
  // In pieces below 2 GB: MPI's counts are ints.
  constexpr std::size_t kPiece = std::size_t(1) << 30;
  for (std::size_t o = 0; o < bytes; o += kPiece)
    MPI_Bcast(static_cast<char*>(data) + o, int(std::min(kPiece, bytes - o)), MPI_BYTE, root,
              MPI_COMM_WORLD);
}
real max_all(real x) {
  if (!distributed()) return x;
  real m = x;
  MPI_Allreduce(&x, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}
long sum_all(long x) {
  if (!distributed()) return x;
  long s = x;
  MPI_Allreduce(&x, &s, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  return s;
}
void barrier() {
  if (distributed()) MPI_Barrier(MPI_COMM_WORLD);
}
void Messages::receive(real* data, std::size_t n, int from, int tag) {
  auto* r = new MPI_Request;
  MPI_Irecv(data, int(n), MPI_DOUBLE, from, tag, MPI_COMM_WORLD, r);
  requests_.push_back(r);
}
void Messages::send(const real* data, std::size_t n, int to, int tag) {
  auto* r = new MPI_Request;
  MPI_Isend(data, int(n), MPI_DOUBLE, to, tag, MPI_COMM_WORLD, r);
  requests_.push_back(r);
  traffic().messages += 1;
  traffic().bytes += long(n * sizeof(real));
}
void Messages::wait() {
  for (void* r : requests_) {
    MPI_Wait(static_cast<MPI_Request*>(r), MPI_STATUS_IGNORE);
    delete static_cast<MPI_Request*>(r);
  }
  requests_.clear();
}

#else  // one rank

MpiSession::MpiSession(int&, char**&) {}
MpiSession::~MpiSession() = default;
bool mpi_built() {
  return false;
}
int rank() {
  return 0;
}
int size() {
  return 1;
}
void abort_all(int code) {
  std::exit(code);
}
std::vector<char> allgather_bytes(const void* mine, std::size_t bytes,
                                  std::vector<std::size_t>& counts) {
  counts.assign(1, bytes);
  const char* p = static_cast<const char*>(mine);
  return std::vector<char>(p, p + bytes);
}
void broadcast_bytes(void*, std::size_t, int) {}
real max_all(real x) {
  return x;
}
long sum_all(long x) {
  return x;
}
void barrier() {}
// A single rank has no remote neighbours: the halo never posts a message.
void Messages::receive(real*, std::size_t, int, int) {}
void Messages::send(const real*, std::size_t, int, int) {}
void Messages::wait() {}

#endif

Messages::~Messages() {
  wait();
}
Traffic& traffic() {
  static Traffic t;
  return t;
}

}  // namespace sg::par
