#pragma once
// The simulator's random numbers (docs/simulation.md, "Random numbers"): samplers on the
// std::mt19937_64 stream whose algorithms are ocslam's own and written down, so that a seed
// gives the same recording with any standard library.
//
// The C++ standard fixes the engine's output (and std::seed_seq's), but not the algorithms of
// std::normal_distribution, std::uniform_real_distribution and std::uniform_int_distribution:
// each standard library has its own. These samplers use the algorithms libstdc++ (GCC 12) uses
// for a 64-bit engine and doubles, so every recording made before them is unchanged, but they
// are defined here, not by a library: a uniform from one engine output, the polar method with
// its saved second value, and multiply-and-reject for integers.
//
// They take any engine whose outputs are all 64 bits (Engine in the simulator; tests give them
// scripted outputs). Arithmetic is IEEE double, rounded to nearest, no operation fused.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace ocslam::sim {

/// The engine of every stream: 64-bit Mersenne Twister (its output is fixed by the standard).
using Engine = std::mt19937_64;

namespace detail {

template <class Engine64>
constexpr bool kAll64Bits =
    Engine64::min() == 0 && Engine64::max() == std::numeric_limits<std::uint64_t>::max();

/// The 128-bit product x c as its high and low 64 bits, from 32-bit halves (no 128-bit type).
struct Product128 {
  std::uint64_t high = 0, low = 0;
};
inline Product128 multiply(std::uint64_t x, std::uint64_t c) {
  constexpr std::uint64_t kLow32 = 0xffffffffULL;
  constexpr int kHalf = 32;
  const std::uint64_t x_lo = x & kLow32, x_hi = x >> kHalf;
  const std::uint64_t c_lo = c & kLow32, c_hi = c >> kHalf;
  const std::uint64_t lo_lo = x_lo * c_lo, hi_lo = x_hi * c_lo;
  const std::uint64_t lo_hi = x_lo * c_hi, hi_hi = x_hi * c_hi;
  // At most (2^32 - 1) + (2^32 - 1) + (2^32 - 1)^2 = 2^64 - 1: no overflow.
  const std::uint64_t cross = (lo_lo >> kHalf) + (hi_lo & kLow32) + lo_hi;
  return {hi_hi + (hi_lo >> kHalf) + (cross >> kHalf), (cross << kHalf) | (lo_lo & kLow32)};
}

}  // namespace detail

/// u in [0, 1) from one engine output x: x rounded to the nearest double (ties to even), times
/// 2^-64 (exact); an x that rounds up to 2^64 gives the largest double below 1, 1 - 2^-53.
template <class Engine64>
double uniformUnit(Engine64& engine) {
  static_assert(detail::kAll64Bits<Engine64>, "the samplers need 64-bit engine outputs");
  constexpr double kTwoToMinus64 = 0x1p-64;
  constexpr double kBelowOne = 1.0 - 0x1p-53;
  const double u = static_cast<double>(std::uint64_t{engine()}) * kTwoToMinus64;
  return u < 1.0 ? u : kBelowOne;
}

/// A uniform real in [a, b) (a < b, finite): u (b - a) + a, in that order, u from uniformUnit.
/// For u close to 1 the rounding of the sum can give b itself.
template <class Engine64>
double uniformReal(Engine64& engine, double a, double b) {
  return uniformUnit(engine) * (b - a) + a;
}

/// A uniform integer in [a, b] (a <= b), one engine output x per attempt: with the count
/// c = b - a + 1, the high 64 bits of the 128-bit product x c are the draw (minus a) and its low
/// 64 bits decide rejection: redraw while low < 2^64 mod c (computed only once low < c). The
/// whole 64-bit range (c = 2^64) returns x itself.
template <class Engine64>
std::uint64_t uniformInteger(Engine64& engine, std::uint64_t a, std::uint64_t b) {
  static_assert(detail::kAll64Bits<Engine64>, "the samplers need 64-bit engine outputs");
  const std::uint64_t span = b - a;  // c - 1
  if (span == std::numeric_limits<std::uint64_t>::max()) return engine();
  const std::uint64_t count = span + 1;
  detail::Product128 p = detail::multiply(engine(), count);
  if (p.low < count) {
    // 2^64 mod c: the products whose low half is below it are the 2^64 mod c outputs in excess
    // of a multiple of c, which would favour some draws; they are drawn again.
    const std::uint64_t threshold = (std::uint64_t{0} - count) % count;
    while (p.low < threshold) p = detail::multiply(engine(), count);
  }
  return p.high + a;
}

/// Standard normal draws by the polar method. A call with no saved value draws pairs
/// x = 2 u1 - 1, y = 2 u2 - 1 (u from uniformUnit, u1 first) until 0 < r2 = x^2 + y^2 <= 1,
/// returns y m with m = sqrt(-2 ln(r2) / r2) and saves x m, which the next call returns. A
/// returned zero is always +0.
class StandardNormal {
 public:
  template <class Engine64>
  double operator()(Engine64& engine) {
    double z = 0.0;
    if (has_saved_) {
      has_saved_ = false;
      z = saved_;
    } else {
      double x = 0.0, y = 0.0, r2 = 0.0;
      do {
        x = 2.0 * uniformUnit(engine) - 1.0;
        y = 2.0 * uniformUnit(engine) - 1.0;
        r2 = x * x + y * y;
      } while (r2 > 1.0 || r2 == 0.0);
      const double m = std::sqrt(-2.0 * std::log(r2) / r2);
      saved_ = x * m;
      has_saved_ = true;
      z = y * m;
    }
    // At r2 = 1 the multiplier is sqrt(-0) = -0, so z may be -0; adding +0 makes it +0.
    return z + 0.0;
  }

 private:
  double saved_ = 0.0;
  bool has_saved_ = false;
};

}  // namespace ocslam::sim
