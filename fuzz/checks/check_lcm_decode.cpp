// Every LCM type's receive path as the processes use it: LcmNode hands each
// buffer to decode_checked<Msg> (vsgrasp/checked_decode/checked_decode.hpp). Byte 0 picks the
// type (lcm_types.hpp), the rest is the buffer. The contract: decode_checked
// never throws; on Ok the message re-encodes to exactly the buffer; on any
// refusal the output message is left as it was; a buffer over the type's cap
// is never Ok.
#include <cstring>
#include <vector>

#include "contract.hpp"
#include "vsgrasp/checked_decode/checked_decode.hpp"
#include "vsgrasp/fuzz_checks/lcm_types.hpp"

namespace vsgrasp::fuzz {

namespace {

template <class Msg>
std::vector<std::uint8_t> encode(const Msg& m) {
  const int n = m.getEncodedSize();
  std::vector<std::uint8_t> out(n > 0 ? static_cast<std::size_t>(n) : 0);
  if (n > 0 && m.encode(out.data(), 0, n) != n) out.clear();
  return out;
}

template <class Msg>
void check_type(const char* type, const std::uint8_t* data, std::size_t size) {
  const std::string s = std::string("lcm_decode ") + type;
  static const std::vector<std::uint8_t> untouched = encode(Msg());
  Msg m = Msg();  // value-initialised: lcm-gen types have no constructor
  DecodeOutcome r;
  try {
    r = decode_checked<Msg>(data, size, &m);
  } catch (const std::exception& e) {
    throw ContractViolation(s + ": decode_checked threw " + type_name(e) + ": " + e.what());
  } catch (...) {
    throw ContractViolation(s + ": decode_checked threw a non-std exception");
  }
  if (!r.ok()) {
    require(!r.why.empty(), s.c_str(), std::string("refused (") + decode_kind_name(r.kind) + ") without a reason");
    require(encode(m) == untouched, s.c_str(), std::string("refused (") + r.why + ") but changed the output message");
    return;
  }
  require(size <= max_encoded_size<Msg>(), s.c_str(),
          "accepted " + std::to_string(size) + " bytes, over the cap of " + std::to_string(max_encoded_size<Msg>()));
  const std::vector<std::uint8_t> again = encode(m);
  require(again.size() == size && (size == 0 || std::memcmp(again.data(), data, size) == 0), s.c_str(),
          "accepted, but re-encodes to " + std::to_string(again.size()) + " different bytes (of " +
              std::to_string(size) + ")");
}

}  // namespace

void check_lcm_decode(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t* buf = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % kLcmTypeCount) {
#define VSGRASP_FUZZ_CASE(i, T, name) \
  case i: check_type<T>(#name, buf, n); break;
    VSGRASP_FUZZ_LCM_TYPES(VSGRASP_FUZZ_CASE)
#undef VSGRASP_FUZZ_CASE
  }
}

}  // namespace vsgrasp::fuzz
