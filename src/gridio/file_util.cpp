#include "gridio/file_util.hpp"

namespace sg::detail {

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) input_error("{}: no such file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error("{}: cannot open for reading", path);
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) input_error("{}: cannot read its size: {}", path, ec.message());
  std::string bytes(size, '\0');
  in.read(bytes.data(), std::streamsize(size));
  if (std::size_t(in.gcount()) != size)
    input_error("{}: read error after {} of {} bytes", path, in.gcount(), size);
  return bytes;
}

}  // namespace sg::detail
