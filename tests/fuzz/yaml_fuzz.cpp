// libFuzzer target: yaml-cpp behind our Field (core/common/yaml_fields.h), the front door of every
// scenario, catalog and robot description. Any text must parse or fail with RestockError, and
// every typed read of every node must return or throw RestockError: nothing else may escape.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/yaml_fields.h"

namespace {

void Walk(const restock::Field& f, int depth) {
  if (depth > 32) return;
  try {
    if (f.IsMap()) {
      for (const std::string& key : f.Keys()) Walk(f[key], depth + 1);
      f.RequireKeysIn({"name", "seed"});
    } else if (f.IsSequence()) {
      for (size_t i = 0; i < std::min<size_t>(f.Size(), 32); ++i) Walk(f.At(i), depth + 1);
      f.AsDoubles();
      f.AsVec3();
    } else {
      (void)f.ValueText();
      f.AsString();
      f.AsBool();
      f.AsInt();
      f.AsDouble();
    }
  } catch (const restock::RestockError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Walk(restock::Field::Parse(text, "fuzz.yaml"), 0);
  } catch (const restock::RestockError&) {
  }
  return 0;
}
