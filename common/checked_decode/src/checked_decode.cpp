// The names of the decode outcomes; the walkers are in checked_decode_*.cpp.
#include "vsgrasp/checked_decode/checked_decode.hpp"

namespace vsgrasp {

const char* decode_kind_name(DecodeOutcome::Kind kind) {
  switch (kind) {
    case DecodeOutcome::Ok: return "ok";
    case DecodeOutcome::TooLarge: return "too_large";
    case DecodeOutcome::BadCount: return "bad_count";
    case DecodeOutcome::Truncated: return "truncated";
    case DecodeOutcome::WrongType: return "wrong_type";
    case DecodeOutcome::TrailingBytes: return "trailing_bytes";
    case DecodeOutcome::Invalid: return "invalid";
  }
  return "unknown";
}

}  // namespace vsgrasp
