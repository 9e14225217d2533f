#pragma once
// Internal to the checked_decode_*.cpp files: a cursor over an LCM buffer that
// the hand-written walkers step through field by field, and the driver that
// runs cap, fingerprint, walk, decode and the size check in that order.
//
// LCM's wire format: big-endian; a top-level message starts with its 8-byte
// fingerprint, nested types have none; int8/boolean/byte 1 byte, int16 2,
// int32/float 4, int64/double 8; a string is an int32 length that counts the
// terminating NUL, then that many bytes; a variable array is as many elements
// as its count field (read earlier in the message) says.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <utility>

#include "vsgrasp/checked_decode/checked_decode.hpp"

namespace vsgrasp::wire {

// Bounds shared by many fields (one line of justification each).
constexpr int32_t kMaxJoints = 64;         // Pepper reports about 20 joints; 64 leaves room for another robot model
constexpr int32_t kMaxNameBytes = 256;     // joint, frame, link and host names are identifiers
constexpr int32_t kMaxTextBytes = 4096;    // reasons, messages, paths, device strings: PATH_MAX
constexpr int32_t kMaxModeBytes = 64;      // enumerated words ("pbvs", "plumb_bob", "qr")
constexpr std::size_t kSmallCap = 1u << 20;  // 1 MiB: the largest non-image message is a few KiB

class Cursor {
 public:
  Cursor(const void* data, std::size_t size, const char* type)
      : p_(static_cast<const uint8_t*>(data)), size_(size), type_(type) {}

  bool good() const { return outcome_.kind == DecodeOutcome::Ok; }
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return size_ - pos_; }
  const char* type() const { return type_; }
  DecodeOutcome take_outcome() { return std::move(outcome_); }

  // The 8-byte fingerprint of a top-level message.
  bool fingerprint(int64_t expected) {
    int64_t h = 0;
    if (!i64("fingerprint", &h)) return false;
    if (h != expected)
      return fail(DecodeOutcome::WrongType, "fingerprint " + hex(h) + " is not " + type_ + "'s " + hex(expected));
    return true;
  }
  // `n` fixed-size elements of `bytes` each that the walk need not read.
  bool skip(const char* field, std::size_t bytes, std::size_t n = 1) {
    if (n != 0 && bytes > left() / n) return truncated(field, bytes * n);
    pos_ += bytes * n;
    return true;
  }
  bool i8(const char* field, int8_t* v) {
    if (left() < 1) return truncated(field, 1);
    *v = static_cast<int8_t>(p_[pos_++]);
    return true;
  }
  bool i32(const char* field, int32_t* v) {
    if (left() < 4) return truncated(field, 4);
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u = (u << 8) | p_[pos_++];
    *v = static_cast<int32_t>(u);
    return true;
  }
  bool i64(const char* field, int64_t* v) {
    if (left() < 8) return truncated(field, 8);
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u = (u << 8) | p_[pos_++];
    *v = static_cast<int64_t>(u);
    return true;
  }
  // An int32 count of a variable array whose elements take at least
  // `min_element_bytes` each: 0 <= count <= max, and the elements must fit in
  // the bytes left.
  bool count(const char* field, int32_t max, std::size_t min_element_bytes, int32_t* n) {
    if (!i32(field, n)) return false;
    if (*n < 0) return bad_count(field, *n, "is negative");
    if (*n > max) return bad_count(field, *n, "is over the cap " + std::to_string(max));
    if (min_element_bytes > 0 && static_cast<std::size_t>(*n) > left() / min_element_bytes)
      return fail(DecodeOutcome::Truncated, name(field) + " = " + std::to_string(*n) + " needs " +
                                                std::to_string(static_cast<std::size_t>(*n) * min_element_bytes) +
                                                " bytes, " + std::to_string(left()) + " left");
    return true;
  }
  // A string of at most max_bytes characters (the NUL not counted).
  bool string(const char* field, int32_t max_bytes) {
    int32_t len = 0;
    if (!i32(field, &len)) return false;
    if (len < 1) return bad_count(field, len, "is a string length below 1 (it counts the NUL)");
    if (len - 1 > max_bytes) return bad_count(field, len, "is over the string cap " + std::to_string(max_bytes + 1));
    if (static_cast<std::size_t>(len) > left())
      return fail(DecodeOutcome::Truncated, name(field) + " string length " + std::to_string(len) +
                                                ", " + std::to_string(left()) + " bytes left");
    const uint8_t* s = p_ + pos_;
    if (s[len - 1] != 0) return fail(DecodeOutcome::Invalid, name(field) + " has no NUL terminator");
    if (std::memchr(s, 0, static_cast<std::size_t>(len - 1)) != nullptr)
      return fail(DecodeOutcome::Invalid, name(field) + " has a NUL inside the string");
    pos_ += static_cast<std::size_t>(len);
    return true;
  }
  // A per-type rule broken.
  bool invalid(const std::string& why) { return fail(DecodeOutcome::Invalid, name(why.c_str())); }
  // "type.nested[i].field", for the reasons.
  std::string name(const char* field) const { return std::string(type_) + "." + prefix_ + field; }
  bool bad_count(const char* field, int64_t value, const std::string& what) {
    return fail(DecodeOutcome::BadCount, name(field) + " = " + std::to_string(value) + " " + what);
  }
  bool fail(DecodeOutcome::Kind kind, std::string why) {
    if (good()) outcome_ = DecodeOutcome{kind, std::move(why)};
    return false;
  }

 private:
  bool truncated(const char* field, std::size_t need) {
    return fail(DecodeOutcome::Truncated, name(field) + " needs " + std::to_string(need) +
                                              " bytes at offset " + std::to_string(pos_) + ", " +
                                              std::to_string(left()) + " left");
  }
  static std::string hex(int64_t v) {
    static const char* d = "0123456789abcdef";
    std::string s = "0x";
    for (int i = 60; i >= 0; i -= 4) s += d[(static_cast<uint64_t>(v) >> i) & 0xf];
    return s;
  }

  friend class Nest;
  const uint8_t* p_;
  std::size_t size_;
  std::string prefix_;  // the nested field being walked, "markers[2]."
  std::size_t pos_ = 0;
  const char* type_;
  DecodeOutcome outcome_;
};

// While alive, the cursor's reasons name fields inside a nested type:
// Nest n(c, "markers", i) gives "tracked_pose_t.markers[2].score".
class Nest {
 public:
  Nest(Cursor& c, const char* field) : c_(c), saved_(c.prefix_.size()) { c.prefix_ += std::string(field) + "."; }
  Nest(Cursor& c, const char* field, int32_t i) : c_(c), saved_(c.prefix_.size()) {
    c.prefix_ += std::string(field) + "[" + std::to_string(i) + "].";
  }
  ~Nest() { c_.prefix_.resize(saved_); }
  Nest(const Nest&) = delete;
  Nest& operator=(const Nest&) = delete;

 private:
  Cursor& c_;
  std::size_t saved_;
};

// Runs the five steps for a top-level decode of Msg. `walk(Cursor&)` steps
// over the message body (after the fingerprint) and returns false on refusal.
template <class Msg, class Walk>
DecodeOutcome run_checked(const void* data, std::size_t size, Msg* out, std::size_t cap, Walk walk) {
  const char* type = Msg::getTypeName();
  if (size > cap)
    return {DecodeOutcome::TooLarge,
            std::string(type) + ": buffer of " + std::to_string(size) + " bytes is over the cap " + std::to_string(cap)};
  if (data == nullptr && size > 0) return {DecodeOutcome::Invalid, std::string(type) + ": null buffer"};
  Cursor c(data, size, type);
  if (!c.fingerprint(Msg::getHash()) || !walk(c)) return c.take_outcome();
  if (c.left() != 0)
    return {DecodeOutcome::TrailingBytes, std::string(type) + ": " + std::to_string(c.left()) +
                                              " bytes after the message's " + std::to_string(c.pos())};
  try {
    Msg m{};
    const int used = m.decode(data, 0, static_cast<int>(size));
    if (used < 0) return {DecodeOutcome::Invalid, std::string(type) + ": lcm-gen's decode refused the buffer"};
    if (static_cast<std::size_t>(used) != size)
      return {DecodeOutcome::TrailingBytes, std::string(type) + ": decode used " + std::to_string(used) + " of " +
                                                std::to_string(size) + " bytes"};
    *out = std::move(m);
  } catch (const std::exception& e) {
    return {DecodeOutcome::Invalid, std::string(type) + ": decode threw: " + e.what()};
  } catch (...) {
    return {DecodeOutcome::Invalid, std::string(type) + ": decode threw"};
  }
  return {};
}

}  // namespace vsgrasp::wire

// Defines decode_checked<T> and max_encoded_size<T> from a cap and a walker
// `bool walk_NAME(Cursor&)` of the message body.
#define VSGRASP_DEFINE_CHECKED_DECODE(T, CAP, WALK)                                          \
  template <>                                                                               \
  DecodeOutcome decode_checked<T>(const void* data, std::size_t size, T* out) {              \
    return wire::run_checked(data, size, out, CAP, [](wire::Cursor& c) { return WALK(c); }); \
  }                                                                                         \
  template <>                                                                               \
  std::size_t max_encoded_size<T>() {                                                       \
    return CAP;                                                                             \
  }
