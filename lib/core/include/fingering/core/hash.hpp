#pragma once
// FNV-1a, 64 bit: a checksum of bytes (config texts, checkpoint files, states compared between
// builds). Not for security; stable across platforms and compilers.
#include <cstddef>
#include <cstdint>

namespace fingering::core {

inline std::uint64_t fnv1a64(const void* data,
                             std::size_t size,
                             std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace fingering::core
