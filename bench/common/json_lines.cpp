#include "bench/common/json_lines.h"

#include <filesystem>

#include "core/common/expected.h"

namespace restock {

JsonLines::JsonLines(const std::string& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  file_.open(path);
  if (!file_) ThrowInvalid("cannot write '" + path + "'");
}

void JsonLines::Append(const nlohmann::json& record) {
  if (file_.is_open()) file_ << record.dump() << std::endl;
}

}  // namespace restock
