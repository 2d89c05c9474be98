#include "core/common/expected.h"

namespace restock {

const char* ToString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kParseError: return "parse error";
    case ErrorCode::kLinkLost: return "link lost";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kUnavailable: return "unavailable";
    case ErrorCode::kInternal: return "internal error";
  }
  return "unknown error";
}

void ThrowInvalid(const std::string& message) {
  throw RestockError(MakeError(ErrorCode::kInvalidArgument, message));
}

}  // namespace restock
