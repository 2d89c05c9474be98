#include "core/common/file_bytes.h"

#include <fstream>

namespace restock {

Expected<std::string> ReadFileBytes(const std::string& path, uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return MakeError(ErrorCode::kNotFound, "file '" + path + "' cannot be opened");
  const std::streamoff size = in.tellg();
  if (size < 0) return MakeError(ErrorCode::kNotFound, "file '" + path + "' cannot be read");
  if (static_cast<uint64_t>(size) > max_bytes)
    return MakeError(ErrorCode::kInvalidArgument, "file '" + path + "' is " + std::to_string(size) +
                                                      " bytes, over the limit of " + std::to_string(max_bytes));
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  if (size > 0 && !in.read(bytes.data(), size))
    return MakeError(ErrorCode::kNotFound, "file '" + path + "' cannot be read");
  return bytes;
}

}  // namespace restock
