#pragma once
// Bytes as lower-case hex digits (GUID prefixes in messages and admission lists).
#include <cstddef>
#include <cstdint>
#include <string>

namespace cosim::detail {

inline std::string hex(const std::uint8_t* bytes, std::size_t count) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    out += digits[bytes[i] >> 4];
    out += digits[bytes[i] & 0xf];
  }
  return out;
}

}  // namespace cosim::detail
