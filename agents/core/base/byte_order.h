// Little-endian uint32 fields of the files datri writes (policy files, checkpoints), and their
// hex form in error messages.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace datri {

inline std::uint32_t ReadU32Le(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

inline void AppendU32Le(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

inline std::string Hex32(std::uint32_t v) {
  char buf[11];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

}  // namespace datri
