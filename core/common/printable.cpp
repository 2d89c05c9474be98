#include "core/common/printable.h"

#include <cstdio>

namespace restock {

std::string Printable(const std::string& text, size_t max_chars) {
  std::string out;
  for (unsigned char c : text.substr(0, max_chars)) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    }
  }
  return text.size() > max_chars ? out + "..." : out;
}

}  // namespace restock
