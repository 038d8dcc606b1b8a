// 64-bit FNV-1a over bytes, chainable: the content hash behind core's caches (distance fields,
// OpenSCAD renders) and the fingerprints of grasp batches. Collisions between the few thousand
// things one run hashes are not a practical concern; it is not a cryptographic hash.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace ff {

inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;

inline std::uint64_t fnv1a_64(const void* data, std::size_t bytes, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}
inline std::uint64_t fnv1a_64(std::string_view s, std::uint64_t h = kFnvOffset) { return fnv1a_64(s.data(), s.size(), h); }

}  // namespace ff
