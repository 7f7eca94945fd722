// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib and PNG use it) over a byte
// string: the integrity check of the files datri writes for other processes to load (policy
// files). It detects any burst error up to 32 bits and flipped bits anywhere with probability
// 1 - 2^-32; it is not a signature (anyone can recompute it).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace datri {

namespace detail {
constexpr std::array<std::uint32_t, 256> MakeCrc32Table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}
inline constexpr std::array<std::uint32_t, 256> kCrc32Table = MakeCrc32Table();
}  // namespace detail

// `crc` continues a previous call's result, so a file can be checked in pieces.
constexpr std::uint32_t Crc32(std::string_view bytes, std::uint32_t crc = 0) {
  crc = ~crc;
  for (char ch : bytes)
    crc = detail::kCrc32Table[(crc ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

}  // namespace datri
