#pragma once
// Hostile LCM datagrams: for each type of the contract, the buffers a peer on
// the bus could send to crash a subscriber or make it allocate gigabytes
// (issue 11). Every one of them must be refused by decode_checked, counted,
// and leave the receiving process alive.
#include <cstdint>
#include <string>
#include <vector>

namespace vsgrasp::hostile {

struct Datagram {
  std::string name;  // the case, one of case_names()
  std::vector<uint8_t> bytes;
};

// A channel of the contract (lcmtypes/README.md) and the name of its type
// ("image_t", "orders2_t", ...).
struct ContractChannel {
  std::string channel;
  std::string type;
};
const std::vector<ContractChannel>& contract_channels();
// The type of a contract channel; "" if the channel is not in the contract.
std::string type_of_channel(const std::string& channel);

// Every case, in the order battery() returns them:
//   short (3 bytes), fingerprint-only, truncated (the last byte cut),
//   trailing-garbage (16 bytes more), other-fingerprint (another type's),
//   count-negative and count-2^31-1 (the first count field), string-length--1
//   and string-length-0 (the first string), image-size--5 (image_t only: the
//   40-byte image with size -5 of the issue), oversize-17MiB (with oversize).
const std::vector<std::string>& case_names();

// The datagrams of every case that applies to `type` (a type of the contract).
// Throws std::invalid_argument for an unknown type.
std::vector<Datagram> battery(const std::string& type, bool oversize);

}  // namespace vsgrasp::hostile
