// SplitMix64's finaliser: the solver's deterministic per-sample hashing (jittered rays,
// culling directions, shot order), so that runs are reproducible bit for bit.
#pragma once

#include <cstdint>

namespace hrad {

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// What a visibility seed (SolveOptions::visibility_seed) mixes into the ray hashes: nothing
// for seed 0, so the default draw is the same with or without it.
inline uint64_t SeedDraw(int64_t seed) {
  return seed == 0 ? 0 : SplitMix64(0x5eed5eedull ^ SplitMix64(static_cast<uint64_t>(seed)));
}

}  // namespace hrad
