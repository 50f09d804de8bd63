// The calibration kernel: see calibration.h.
#include "bench/calibration.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hrad {
namespace {

// Keeps a value alive without a store the optimiser could drop.
template <typename T>
void Keep(const T& v) {
  asm volatile("" : : "g"(&v) : "memory");
}

double FloatingPart() {
  double a[8][8], b[8][8], c[8][8];
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      a[i][j] = 1.0 / (1 + i + j);
      b[i][j] = (i == j) ? 1.0 : 1e-3 * (i - j);
    }
  double sum = 0;
  for (int rep = 0; rep < 120000; ++rep) {
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) {
        double s = 0;
        for (int k = 0; k < 8; ++k) s += a[i][k] * b[k][j];
        c[i][j] = s;
      }
    for (int i = 0; i < 8; ++i) {
      const double d = std::sqrt(c[i][i] * c[i][i] + 1.0);
      for (int j = 0; j < 8; ++j) a[i][j] = c[i][j] / d;
    }
    sum += a[rep & 7][(rep >> 3) & 7];
    Keep(a);
  }
  return sum;
}

uint64_t MemoryPart() {
  // A single cycle through 1 Mi slots (4 MiB) in a scrambled order: every step a dependent
  // load the prefetcher cannot guess.
  constexpr uint32_t kSlots = 1u << 20;
  static const std::vector<uint32_t> next = [] {
    std::vector<uint32_t> order(kSlots), link(kSlots);
    for (uint32_t i = 0; i < kSlots; ++i) order[i] = i;
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (uint32_t i = kSlots - 1; i > 0; --i) {  // Fisher-Yates, SplitMix64 draws
      x += 0x9E3779B97F4A7C15ull;
      uint64_t z = x;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      const uint32_t j = static_cast<uint32_t>(z % (i + 1));
      std::swap(order[i], order[j]);
    }
    for (uint32_t i = 0; i < kSlots; ++i) link[order[i]] = order[(i + 1) % kSlots];
    return link;
  }();
  uint32_t at = 0;
  uint64_t sum = 0;
  for (uint32_t step = 0; step < 2 * kSlots; ++step) {
    at = next[at];
    sum += at;
  }
  return sum;
}

}  // namespace

double CalibrationSeconds() {
  MemoryPart();  // the table is built once, outside the timing
  const auto t0 = std::chrono::steady_clock::now();
  const double f = FloatingPart();
  const uint64_t m = MemoryPart();
  const auto t1 = std::chrono::steady_clock::now();
  Keep(f);
  Keep(m);
  return std::chrono::duration<double>(t1 - t0).count();
}

}  // namespace hrad
