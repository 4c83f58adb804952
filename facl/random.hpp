#pragma once
// Seeding: every component owns a std::mt19937_64 seeded from the run seed and a stream name, so
// that runs are reproducible bit for bit and components never share a generator (docs/design.md 1.6).
#include <cstdint>
#include <random>
#include <string_view>

namespace tdswitch::facl {

// splitmix64 finaliser: spreads nearby inputs over the whole 64-bit space.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t stream_seed(std::uint64_t run_seed, std::string_view stream) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a of the stream name
  for (char c : stream) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return mix64(run_seed ^ mix64(h));
}

using Rng = std::mt19937_64;

inline Rng make_rng(std::uint64_t run_seed, std::string_view stream) {
  return Rng(stream_seed(run_seed, stream));
}

}  // namespace tdswitch::facl
