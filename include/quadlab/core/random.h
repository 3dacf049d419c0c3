// Reproducible random numbers (Monte Carlo campaigns, seeded sensor noise; docs/montecarlo.md,
// "Determinism").
//
// Every run of a campaign draws from its own streams, derived from (campaign seed, run index,
// stream number) by the SplitMix64 finaliser, so a run's numbers depend on nothing else: not on
// the thread that simulates it, not on the shard it belongs to, not on the other runs.
//
//   stream_seed(seed, run, stream) = mix(mix(mix(seed) ⊕ run) ⊕ stream)      mix = SplitMix64
//
// The engine is std::mt19937_64 seeded with that single 64-bit value (its output sequence is
// fixed by the C++ standard). The standard library's distributions are NOT used (their algorithms
// differ between libstdc++, libc++ and MSVC): uniform numbers take the top 53 bits of the engine
// output, normal numbers use Marsaglia's polar method with a logarithm computed here from basic
// IEEE operations (portable_log), so the samples are bit-identical on every IEEE-754 platform that
// does not contract a·b + c into fused multiply–adds (x86-64 GCC/Clang defaults do not).
#pragma once

#include <cstdint>
#include <random>

namespace quadlab {

/// The SplitMix64 finaliser of x + 0x9E3779B97F4A7C15 (Steele, Lea & Flood 2014): a bijection of
/// 64-bit integers whose output bits each depend on every input bit.
std::uint64_t splitmix64(std::uint64_t x);

/// Seed of stream `stream` of run `run` of the campaign with seed `seed` (file comment).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t run, std::uint64_t stream);

/// Natural logarithm of x > 0 (finite) from frexp, +, −, ×, ÷ only: x = m·2^e with m in
/// [√½, √2), ln m = 2·atanh(s) with s = (m − 1)/(m + 1) by its series to s²³, plus e·ln 2 split
/// into a high and a low part. Relative error below 2e-16 (checked against std::log in the unit
/// tests). Returns −∞ for 0 and NaN for negative or NaN input.
double portable_log(double x);

/// A random stream: std::mt19937_64 plus portable uniform and normal sampling. Not thread-safe;
/// each run owns its streams.
class Rng {
 public:
  /// Seeds the engine with `seed` (typically stream_seed(...)).
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1): the top 53 bits of one engine output times 2⁻⁵³.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b): a + (b − a)·uniform01().
  double uniform(double a, double b) { return a + (b - a) * uniform01(); }
  /// Standard normal N(0, 1) by Marsaglia's polar method (pairs; the second value of a pair is
  /// returned by the next call).
  double normal();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace quadlab
