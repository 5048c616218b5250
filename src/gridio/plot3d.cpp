#include "gridio/plot3d.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

#include "core/error.hpp"
#include "gridio/file_util.hpp"

namespace sg {
namespace {

// ---- Little-endian values, whatever the host's byte order -----------------------------------

std::uint32_t load_u32(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
         std::uint32_t(b[3]) << 24;
}
std::int32_t load_i32(const char* p) {
  return std::bit_cast<std::int32_t>(load_u32(p));
}
double load_f64(const char* p) {
  return std::bit_cast<double>(std::uint64_t(load_u32(p)) | std::uint64_t(load_u32(p + 4)) << 32);
}
float load_f32(const char* p) {
  return std::bit_cast<float>(load_u32(p));
}

void store_u32(std::string& out, std::uint32_t v) {
  for (int s = 0; s < 32; s += 8) out.push_back(char((v >> s) & 0xff));
}
void store_i32(std::string& out, std::int32_t v) {
  store_u32(out, std::bit_cast<std::uint32_t>(v));
}
void store_f64(std::string& out, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  store_u32(out, std::uint32_t(bits));
  store_u32(out, std::uint32_t(bits >> 32));
}

// ---- Blocks ---------------------------------------------------------------------------------

std::size_t node_count(Index3 n) {
  return std::size_t(n.i) * n.j * n.k;
}

std::size_t total_nodes(const std::vector<Index3>& dims) {
  std::size_t n = 0;
  for (const auto& d : dims) n += node_count(d);
  return n;
}

// Node dimensions of block b (0-based) as read; a finite-volume block needs at least one cell per
// direction, and the product must stay far below what would overflow the index arithmetic.
Index3 checked_dims(const std::string& path, int b, std::int64_t ni, std::int64_t nj,
                    std::int64_t nk) {
  if (ni < 2 || nj < 2 || nk < 2)
    input_error("{}: block {}: dimensions {} x {} x {}, expected at least 2 nodes per direction",
                path, b + 1, ni, nj, nk);
  constexpr std::int64_t kMaxDim = std::numeric_limits<int>::max();
  if (ni > kMaxDim || nj > kMaxDim || nk > kMaxDim || double(ni) * double(nj) * double(nk) > 0x1p36)
    input_error("{}: block {}: dimensions {} x {} x {} are too large (corrupt header?)", path,
                b + 1, ni, nj, nk);
  return {int(ni), int(nj), int(nk)};
}

Block empty_block(int b, Index3 nodes) {
  Block block{fmt::format("block{}", b + 1), {nodes.i - 1, nodes.j - 1, nodes.k - 1}, {}};
  block.nodes.resize(node_count(nodes));
  return block;
}

// Plot3D stores all x, then all y, then all z of a block; value(n) returns the n-th of those.
template <class Value>
void fill_block(Block& b, Value&& value) {
  const std::size_t n = b.nodes.size();
  for (std::size_t p = 0; p < n; ++p) b.nodes[p].x = value(p);
  for (std::size_t p = 0; p < n; ++p) b.nodes[p].y = value(n + p);
  for (std::size_t p = 0; p < n; ++p) b.nodes[p].z = value(2 * n + p);
}

// NaN or infinite coordinates (a damaged file, or bytes read as the wrong type) would pass into
// the connection search and the metrics; they are an error naming the block and the node.
void check_finite(const std::string& path, int b, const Block& block) {
  const Index3 n = block.node_dims();
  for (std::size_t p = 0; p < block.nodes.size(); ++p)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(block.nodes[p][d]))
        input_error("{}: block {}: node ({},{},{}) has {} = {}, expected a finite coordinate", path,
                    b + 1, p % n.i, p / n.i % n.j, p / (std::size_t(n.i) * n.j), "xyz"[d],
                    block.nodes[p][d]);
}

const char* precision_name(int bytes) {
  return bytes == 8 ? "float64" : "float32";
}

// Blocks from the concatenated coordinate bytes of a binary file, `bytes` per value.
Grid decode_binary(const std::string& path, const std::vector<Index3>& dims, std::string_view data,
                   int bytes) {
  Grid g;
  std::size_t pos = 0;
  for (int b = 0; b < int(dims.size()); ++b) {
    const std::size_t n = node_count(dims[b]);
    const std::size_t left = (data.size() - pos) / bytes;
    if (left < 3 * n)
      input_error("{}: block {}: expected 3*{} {} coordinates, file ends after {}", path, b + 1, n,
                  precision_name(bytes), left);
    Block block = empty_block(b, dims[b]);
    const char* p = data.data() + pos;
    if (bytes == 8)
      fill_block(block, [&](std::size_t v) { return load_f64(p + 8 * v); });
    else
      fill_block(block, [&](std::size_t v) { return real(load_f32(p + 4 * v)); });
    check_finite(path, b, block);
    pos += 3 * n * bytes;
    g.blocks.push_back(std::move(block));
  }
  if (pos != data.size())
    input_error("{}: {} bytes of trailing data after the last block", path, data.size() - pos);
  return g;
}

// ---- Raw binary: int32 nblocks, int32 dims, then coordinates --------------------------------

Grid read_raw(const std::string& path, const std::string& bytes) {
  if (bytes.size() < 4)
    input_error("{}: file ends inside the header ({} bytes)", path, bytes.size());
  const std::int64_t nblocks = load_i32(bytes.data());
  if (nblocks < 1)
    input_error("{}: header gives {} blocks, expected at least 1 (not a Plot3D file?)", path,
                nblocks);
  if (std::uint64_t(bytes.size()) < 4 + 12 * std::uint64_t(nblocks))
    input_error(
        "{}: file ends inside the block dimensions (header gives {} blocks; not a "
        "little-endian Plot3D file?)",
        path, nblocks);
  std::vector<Index3> dims;
  for (int b = 0; b < nblocks; ++b) {
    const char* p = bytes.data() + 4 + 12 * b;
    dims.push_back(checked_dims(path, b, load_i32(p), load_i32(p + 4), load_i32(p + 8)));
  }
  const std::string_view data = std::string_view(bytes).substr(4 + 12 * nblocks);
  // Exactly 12 bytes per node is float32; anything else is judged as float64 (truncated or not).
  const int size = data.size() == 12 * total_nodes(dims) ? 4 : 8;
  return decode_binary(path, dims, data, size);
}

// ---- Fortran unformatted: each record framed by its int32 byte length -----------------------

struct Record {
  std::string_view data;  // what the file holds of it
  std::size_t declared;   // length in the leading marker
};

bool looks_fortran(const std::string& bytes) {
  if (bytes.size() < 8) return false;
  const std::int64_t len = load_i32(bytes.data());
  return (len == 4 || len == 12) && bytes.size() >= std::size_t(len) + 8 &&
         load_i32(bytes.data() + 4 + len) == len;
}

std::vector<Record> fortran_records(const std::string& path, const std::string& bytes) {
  std::vector<Record> records;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    if (bytes.size() - pos < 4)
      input_error("{}: {} bytes of trailing data after the last record", path, bytes.size() - pos);
    const std::int64_t len = load_i32(bytes.data() + pos);
    if (len < 0) input_error("{}: corrupt Fortran record marker {} at byte {}", path, len, pos);
    const std::size_t body = pos + 4;
    if (body + len + 4 > bytes.size()) {  // truncated: keep what is there for the message
      records.push_back({std::string_view(bytes).substr(body), std::size_t(len)});
      break;
    }
    if (load_i32(bytes.data() + body + len) != len)
      input_error("{}: Fortran record at byte {}: trailing marker {} does not match its length {}",
                  path, pos, load_i32(bytes.data() + body + len), len);
    records.push_back({std::string_view(bytes).substr(body, len), std::size_t(len)});
    pos = body + len + 4;
  }
  return records;
}

std::vector<Index3> fortran_dims(const std::string& path, const std::vector<Record>& recs,
                                 std::size_t& next) {
  // A 12-byte first record is the single-block variant without the nblocks record.
  const bool single = recs[0].declared == 12;
  const std::int64_t nblocks = single ? 1 : load_i32(recs[0].data.data());
  if (nblocks < 1) input_error("{}: header gives {} blocks, expected at least 1", path, nblocks);
  const std::size_t d = single ? 0 : 1;
  if (recs.size() <= d || recs[d].data.size() != 12 * std::size_t(nblocks) ||
      recs[d].declared != recs[d].data.size())
    input_error("{}: block dimension record holds {} bytes, expected 12 per block for {} blocks",
                path, recs.size() > d ? recs[d].data.size() : 0, nblocks);
  std::vector<Index3> dims;
  for (int b = 0; b < nblocks; ++b) {
    const char* p = recs[d].data.data() + 12 * b;
    dims.push_back(checked_dims(path, b, load_i32(p), load_i32(p + 4), load_i32(p + 8)));
  }
  next = d + 1;
  return dims;
}

// The precision follows from the first coordinate record: one block's x, y and z together (the
// usual layout), one coordinate of a block, or the whole grid at once.
int fortran_precision(const std::string& path, const std::vector<Index3>& dims,
                      const Record& first) {
  const std::size_t n = node_count(dims[0]), all = total_nodes(dims);
  for (int size : {8, 4})
    if (first.declared == 3 * n * size || first.declared == n * size ||
        first.declared == 3 * all * size)
      return size;
  input_error(
      "{}: block 1: coordinate record of {} bytes, expected 3*{}*8 (float64) or 3*{}*4 "
      "(float32)",
      path, first.declared, n, n);
}

Grid read_fortran(const std::string& path, const std::string& bytes) {
  const std::vector<Record> recs = fortran_records(path, bytes);
  std::size_t next = 0;
  const std::vector<Index3> dims = fortran_dims(path, recs, next);
  if (next == recs.size())
    input_error("{}: block 1: expected 3*{} coordinates, file ends after 0", path,
                node_count(dims[0]));
  const int size = fortran_precision(path, dims, recs[next]);
  std::string data;
  for (std::size_t r = next; r < recs.size(); ++r) data.append(recs[r].data);
  Grid g = decode_binary(path, dims, data, size);
  if (recs.back().data.size() != recs.back().declared)
    input_error("{}: the last Fortran record is truncated ({} of {} bytes)", path,
                recs.back().data.size(), recs.back().declared);
  return g;
}

// ---- ASCII: whitespace-separated numbers -----------------------------------------------------

bool looks_ascii(const std::string& bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 4096);
  return std::all_of(bytes.begin(), bytes.begin() + n, [](char c) {
    return std::strchr(" \t\r\n0123456789+-.eEdD,", c) != nullptr && c != '\0';
  });
}

class Tokens {
 public:
  explicit Tokens(std::string_view s) : s_(s) {}
  // Next token, empty at the end. Commas separate like blanks (Fortran list-directed output).
  std::string_view next() {
    while (pos_ < s_.size() && is_blank(s_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < s_.size() && !is_blank(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  std::size_t line() const { return 1 + std::count(s_.begin(), s_.begin() + pos_, '\n'); }
  std::size_t bytes_left() const { return s_.size() - pos_; }
  std::size_t count_left() const {
    Tokens rest(s_.substr(pos_));
    std::size_t n = 0;
    while (!rest.next().empty()) ++n;
    return n;
  }

 private:
  static bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',';
  }
  std::string_view s_;
  std::size_t pos_ = 0;
};

bool parse_int(std::string_view tok, std::int64_t& v) {
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc() && end == tok.data() + tok.size();
}

// Accepts Fortran's 1.0D+00 as well as 1.0e+00 and a leading '+'.
bool parse_real(std::string_view tok, real& v) {
  char buf[64];
  if (tok.empty() || tok.size() >= sizeof buf) return false;
  std::size_t n = 0;
  for (char c : tok.substr(tok[0] == '+' ? 1 : 0)) buf[n++] = (c == 'd' || c == 'D') ? 'e' : c;
  const auto [end, ec] = std::from_chars(buf, buf + n, v);
  return ec == std::errc() && end == buf + n;
}

std::int64_t ascii_int(const std::string& path, Tokens& t, const std::string& what) {
  const std::string_view tok = t.next();
  std::int64_t v = 0;
  if (tok.empty()) input_error("{}: file ends before the {}", path, what);
  if (!parse_int(tok, v))
    input_error("{}: line {}: '{}' is not an integer ({})", path, t.line(), tok, what);
  return v;
}

Grid read_ascii(const std::string& path, const std::string& bytes) {
  Tokens t(bytes);
  const std::int64_t nblocks = ascii_int(path, t, "number of blocks");
  if (nblocks < 1) input_error("{}: {} blocks, expected at least 1", path, nblocks);
  std::vector<Index3> dims;
  for (int b = 0; b < nblocks; ++b) {
    const std::string what = fmt::format("dimensions of block {} of {}", b + 1, nblocks);
    const std::int64_t ni = ascii_int(path, t, what), nj = ascii_int(path, t, what),
                       nk = ascii_int(path, t, what);
    dims.push_back(checked_dims(path, b, ni, nj, nk));
  }
  Grid g;
  for (int b = 0; b < nblocks; ++b) {
    const std::size_t n = node_count(dims[b]);
    auto truncated = [&](std::size_t got) {
      input_error("{}: block {}: expected 3*{} coordinates, file ends after {}", path, b + 1, n,
                  got);
    };
    // Every number takes at least two bytes: no allocation for a header the file cannot back.
    if (3 * n > t.bytes_left() / 2 + 1) truncated(t.count_left());
    Block block = empty_block(b, dims[b]);
    std::size_t got = 0;
    fill_block(block, [&](std::size_t) {
      const std::string_view tok = t.next();
      real v = 0;
      if (tok.empty()) truncated(got);
      if (!parse_real(tok, v))
        input_error("{}: line {}: '{}' is not a number (block {} coordinates)", path, t.line(), tok,
                    b + 1);
      ++got;
      return v;
    });
    g.blocks.push_back(std::move(block));
  }
  if (const std::string_view tok = t.next(); !tok.empty())
    input_error("{}: line {}: trailing data '{}' after the last block", path, t.line(), tok);
  return g;
}

// ---- Writers ---------------------------------------------------------------------------------

void write_record(std::ostream& out, const std::string& path, const std::string& body) {
  if (body.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
    input_error("{}: a block of {} bytes does not fit one Fortran record", path, body.size());
  std::string marker;
  store_u32(marker, std::uint32_t(body.size()));
  out.write(marker.data(), 4);
  out.write(body.data(), std::streamsize(body.size()));
  out.write(marker.data(), 4);
}

void write_fortran(std::ostream& out, const std::string& path, const Grid& g) {
  std::string head;
  store_i32(head, std::int32_t(g.blocks.size()));
  write_record(out, path, head);
  head.clear();
  for (const auto& b : g.blocks) {
    const Index3 n = b.node_dims();
    for (int d = 0; d < 3; ++d) store_i32(head, n[d]);
  }
  write_record(out, path, head);
  for (const auto& b : g.blocks) {
    std::string body;
    body.reserve(24 * b.nodes.size());
    for (int d = 0; d < 3; ++d)
      for (const Vec3& p : b.nodes) store_f64(body, p[d]);
    write_record(out, path, body);
  }
}

void write_ascii(std::ostream& out, const Grid& g) {
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}\n", g.blocks.size());
  for (const auto& b : g.blocks)
    fmt::format_to(std::back_inserter(buf), "{} {} {}\n", b.cells.i + 1, b.cells.j + 1,
                   b.cells.k + 1);
  out.write(buf.data(), std::streamsize(buf.size()));
  for (const auto& b : g.blocks)
    for (int d = 0; d < 3; ++d) {
      buf.clear();
      // Shortest representation that reads back to the same double.
      for (std::size_t p = 0; p < b.nodes.size(); ++p)
        fmt::format_to(std::back_inserter(buf), "{}{}", b.nodes[p][d], p % 4 == 3 ? '\n' : ' ');
      buf.push_back('\n');
      out.write(buf.data(), std::streamsize(buf.size()));
    }
}

}  // namespace

Grid read_plot3d(const std::string& path) {
  const std::string bytes = detail::read_file_bytes(path);
  if (bytes.empty()) input_error("{}: file is empty", path);
  if (looks_ascii(bytes)) return read_ascii(path, bytes);
  if (looks_fortran(bytes)) return read_fortran(path, bytes);
  return read_raw(path, bytes);
}

void write_plot3d(const std::string& path, const Grid& g, bool binary) {
  detail::write_stream_atomically(path, [&](std::ostream& out) {
    if (binary)
      write_fortran(out, path, g);
    else
      write_ascii(out, g);
  });
}

}  // namespace sg
