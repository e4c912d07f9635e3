// The simulator's samplers (sim/random.h, docs/simulation.md "Random numbers"): values derived by
// hand from the engine's raw outputs, edge cases on scripted outputs, moments and a chi-square on
// any standard library, and with libstdc++ bit-for-bit equality with its std:: distributions
// (the recordings made before the samplers existed used those).

#include "ocslam/sim/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ocslam/core/chi_square.h"

namespace ocslam {
namespace {

constexpr std::uint64_t kMax64 = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kTwoTo63 = std::uint64_t{1} << 63;
constexpr std::uint64_t kTwoTo62 = std::uint64_t{1} << 62;

std::uint64_t bitsOf(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// An engine that returns the given outputs in turn: reaches the edge cases (a clamp at 1, a
/// rejected pair, r2 = 1) that the Mersenne Twister reaches only by rare chance.
class ScriptedEngine {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return kMax64; }
  explicit ScriptedEngine(std::vector<std::uint64_t> outputs) : outputs_(std::move(outputs)) {}
  result_type operator()() {
    if (next_ >= outputs_.size())  // a sampler that asks for more cannot be the documented one
      throw std::out_of_range("the sampler asked for more than the " +
                              std::to_string(outputs_.size()) + " scripted outputs");
    return outputs_[next_++];
  }
  std::size_t used() const { return next_; }

 private:
  std::vector<std::uint64_t> outputs_;
  std::size_t next_ = 0;
};

// The first outputs of a default-constructed (seed 5489) std::mt19937_64; the standard fixes
// them (EngineIsTheStandardsMersenneTwister checks). The values of the tests below are derived
// from them by hand, following docs/simulation.md: exact integer arithmetic for the integers,
// the documented IEEE double operations for the uniforms, 60-digit decimals for the normals.
const std::vector<std::uint64_t> kRaw = {
    14514284786278117030ULL, 4620546740167642908ULL, 13109570281517897720ULL,
    17462938647148434322ULL, 355488278567739596ULL,  7469126240319926998ULL,
    4635995468481642529ULL,  418970542659199878ULL,  9604170989252516556ULL,
    6358044926049913402ULL,  5058016125798318033ULL, 10349215569089701407ULL};

TEST(Random, EngineIsTheStandardsMersenneTwister) {
  sim::Engine engine;  // the default seed, 5489
  for (std::size_t i = 0; i < kRaw.size(); ++i) EXPECT_EQ(engine(), kRaw[i]) << "output " << i;
  sim::Engine fresh;
  fresh.discard(9999);
  EXPECT_EQ(fresh(), 9981545732273789042ULL);  // the 10000th output the standard requires
}

TEST(Random, UniformUnitIsTheOutputRoundedToADoubleTimesTwoToMinus64) {
  // round53(x) 2^-64 of the first four outputs.
  const double expected[] = {0x1.92da3239eded6p-1, 0x1.007deb1e2f204p-2, 0x1.6bdd196d57c8bp-1,
                             0x1.e4b1a45a9b722p-1};
  sim::Engine engine;
  for (double e : expected) EXPECT_EQ(bitsOf(sim::uniformUnit(engine)), bitsOf(e)) << e;

  // 0, 1 and 2^53 + 1 (which rounds to the even 2^53) are exact or rounded as documented; the
  // outputs from 2^64 - 2^10 (half-way, rounds to the even 2^64) up give 1 - 2^-53, as does
  // 2^64 - 2^11 exactly.
  ScriptedEngine edges(
      {0, 1, (std::uint64_t{1} << 53) + 1, kMax64, kMax64 - 1023, kMax64 - 1024, kMax64 - 2047});
  EXPECT_EQ(bitsOf(sim::uniformUnit(edges)), bitsOf(0.0));
  EXPECT_EQ(sim::uniformUnit(edges), 0x1p-64);
  EXPECT_EQ(sim::uniformUnit(edges), 0x1p-11);
  EXPECT_EQ(sim::uniformUnit(edges), 1.0 - 0x1p-53);
  EXPECT_EQ(sim::uniformUnit(edges), 1.0 - 0x1p-53);
  EXPECT_EQ(sim::uniformUnit(edges), 1.0 - 0x1p-53);
  EXPECT_EQ(sim::uniformUnit(edges), 1.0 - 0x1p-53);
}

TEST(Random, UniformRealIsUTimesTheWidthPlusA) {
  // u 8 + (-3) with the u above, each operation rounded.
  const double expected[] = {0x1.a5b46473dbdacp+1, -0x1.fe085387437f0p-1, 0x1.57ba32daaf916p+1,
                             0x1.24b1a45a9b722p+2};
  sim::Engine engine;
  for (double e : expected) EXPECT_EQ(bitsOf(sim::uniformReal(engine, -3.0, 5.0)), bitsOf(e)) << e;
}

/// The normals are products of a correctly rounded sqrt and division with a log that a math
/// library gives within about 1 ulp, not always correctly rounded: 4 ulp covers the propagated
/// error. (glibc's results differ from the correctly rounded ones in 2 of these 6 by 1 ulp.)
constexpr double kNormalRelativeTolerance = 4 * std::numeric_limits<double>::epsilon();

TEST(Random, NormalIsThePolarMethodWithItsSavedSecondValue) {
  // Pairs of the outputs above: (x, y) = (2 u1 - 1, 2 u2 - 1), r2 = x^2 + y^2 is 0.578, 0.976,
  // 0.961 (all accepted); y m first, then x m, m = sqrt(-2 ln(r2) / r2).
  const double expected[] = {-0.687125849028183925582244229477437724742185207901050020486706,
                             0.789845949116993722421688447227000370005633819483256429922941,
                             0.201126154863233734221852075206505569480830719142435352936571,
                             0.0948613133376301953898607610716948327612414762184128734425726,
                             -0.0550407762924228364519064402305013452958781690399894332041541,
                             -0.278236497468723168794612824608785058909397761913111257438218};
  sim::Engine engine;
  sim::StandardNormal normal;
  for (double e : expected)
    EXPECT_NEAR(normal(engine), e, kNormalRelativeTolerance * std::abs(e)) << e;
  EXPECT_EQ(engine(), kRaw[6]) << "six normals from three pairs take six outputs";
}

TEST(Random, NormalRejectsPairsOutsideTheUnitDiscAndAtTheCentre) {
  // Outputs 3 2^62, 2^62, 2^63 give u = 3/4, 1/4, 1/2 and x or y = 0.5, -0.5, 0. The pairs
  // (0.9, 0.9) (r2 = 1.62) and (0, 0) (r2 = 0) are rejected, then (x, y) = (0.5, -0.5): r2 = 1/2,
  // m = sqrt(4 ln 2) = 2 sqrt(ln 2): first y m = -sqrt(ln 2), then x m = sqrt(ln 2).
  const std::uint64_t u95 = 17524406870024074035ULL;  // 0.95 2^64 rounded: x = 0.9 (close)
  ScriptedEngine engine({u95, u95, kTwoTo63, kTwoTo63, 3 * kTwoTo62, kTwoTo62});
  sim::StandardNormal normal;
  const double sqrt_ln2 = 0.832554611157697756353165;
  EXPECT_NEAR(normal(engine), -sqrt_ln2, kNormalRelativeTolerance * sqrt_ln2);
  EXPECT_EQ(engine.used(), 6u);
  EXPECT_NEAR(normal(engine), sqrt_ln2, kNormalRelativeTolerance * sqrt_ln2);
  EXPECT_EQ(engine.used(), 6u) << "the second value is the saved one";
}

TEST(Random, NormalAtRadiusOneGivesPositiveZeros) {
  // r2 = 1 exactly is accepted; -2 ln(1) / 1 = -0 and m = sqrt(-0) = -0, so the products are
  // signed zeros; both draws come out +0. (x, y) = (-1, 0), then (0, -1).
  ScriptedEngine engine({0, kTwoTo63, kTwoTo63, 0});
  sim::StandardNormal normal;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(bitsOf(normal(engine)), bitsOf(0.0)) << "draw " << i;
}

TEST(Random, IntegerIsTheHighHalfOfTheProductWithRejection) {
  // [0, 2^63]: c = 2^63 + 1, 2^64 mod c = 2^63 - 1; the low half of x c is x + (x odd ? 2^63 :
  // 0) mod 2^64, so outputs 1, 4, 5 (even, below 2^63 - 1) are rejected; the draw is floor(x c /
  // 2^64) = x >> 1 for these.
  {
    sim::Engine engine;
    const std::uint64_t expected[] = {7257142393139058515ULL, 6554785140758948860ULL,
                                      8731469323574217161ULL, 2317997734240821264ULL};
    for (std::uint64_t e : expected) EXPECT_EQ(sim::uniformInteger(engine, 0, kTwoTo63), e);
    EXPECT_EQ(engine(), kRaw[7]) << "seven outputs for four draws, three rejected";
  }
  // [5, 14]: floor(10 x / 2^64) + 5 (2^64 mod 10 = 6: no low half of these is below it).
  {
    sim::Engine engine;
    for (std::uint64_t e : {12u, 7u, 12u, 14u, 5u, 9u})
      EXPECT_EQ(sim::uniformInteger(engine, 5, 14), e);
  }
  // The whole range returns the output itself.
  {
    sim::Engine engine;
    for (std::uint64_t raw : kRaw) EXPECT_EQ(sim::uniformInteger(engine, 0, kMax64), raw);
  }
  // [10, 12]: c = 3, 2^64 mod 3 = 1. Output 0 (product 0) is rejected twice; 2^63 gives
  // 3 2^63 = 2^64 + 2^63: high 1, low 2^63, accepted: 11.
  ScriptedEngine engine({0, 0, kTwoTo63});
  EXPECT_EQ(sim::uniformInteger(engine, 10, 12), 11u);
  EXPECT_EQ(engine.used(), 3u);
  // A single value needs one output and returns it.
  ScriptedEngine one({kMax64});
  EXPECT_EQ(sim::uniformInteger(one, 42, 42), 42u);
  EXPECT_EQ(one.used(), 1u);
}

// ---- moments, on any standard library ----------------------------------------------------------

constexpr std::size_t kDraws = 1'000'000;
/// Bounds of the moment checks: 5 standard errors of the sample statistic. The seeds are fixed,
/// so a check is deterministic; a correct sampler fails one with probability below 1e-6.
constexpr double kSigmas = 5.0;
/// The chi-square checks' level: fails a correct sampler with this probability.
constexpr double kChiSquareLevel = 1e-6;

struct SampleMoments {
  double mean = 0, variance = 0, fourth = 0;  // central
};
SampleMoments momentsOf(const std::vector<double>& x) {
  SampleMoments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) {
    const double d2 = (v - m.mean) * (v - m.mean);
    m.variance += d2;
    m.fourth += d2 * d2;
  }
  m.variance /= static_cast<double>(x.size());
  m.fourth /= static_cast<double>(x.size());
  return m;
}

TEST(Random, NormalHasMeanZeroVarianceOneKurtosisThreeAndIndependentPairs) {
  sim::Engine engine(11);
  sim::StandardNormal normal;
  std::vector<double> z(kDraws);
  for (double& v : z) v = normal(engine);
  const SampleMoments m = momentsOf(z);
  const double n = static_cast<double>(kDraws);
  EXPECT_LT(std::abs(m.mean), kSigmas / std::sqrt(n));
  EXPECT_LT(std::abs(m.variance - 1.0), kSigmas * std::sqrt(2.0 / n));  // Var(z^2) = 2
  EXPECT_LT(std::abs(m.fourth - 3.0), kSigmas * std::sqrt(96.0 / n));   // E z^8 - 9 = 96
  // The two values of a pair (returned, then saved) are uncorrelated.
  double pair_sum = 0;
  for (std::size_t i = 0; i + 1 < kDraws; i += 2) pair_sum += z[i] * z[i + 1];
  EXPECT_LT(std::abs(pair_sum / (n / 2)), kSigmas / std::sqrt(n / 2));
  // Tails: P(|z| > 3) = 0.0026998 (a binomial count of n draws).
  const double p3 = 0.0026997960632601866;
  std::size_t beyond3 = 0;
  for (double v : z) beyond3 += std::abs(v) > 3.0;
  EXPECT_LT(std::abs(static_cast<double>(beyond3) - n * p3), kSigmas * std::sqrt(n * p3));
}

TEST(Random, UniformRealHasTheMomentsOfItsInterval) {
  const std::pair<double, double> intervals[] = {{0.0, 1.0}, {-3.0, 5.0}, {0.0, 93.6}};
  for (const auto& [a, b] : intervals) {
    sim::Engine engine(23);
    std::vector<double> x(kDraws);
    for (double& v : x) v = sim::uniformReal(engine, a, b);
    const SampleMoments m = momentsOf(x);
    const double n = static_cast<double>(kDraws), w = b - a;
    const std::string what = "[" + std::to_string(a) + ", " + std::to_string(b) + ")";
    EXPECT_LT(std::abs(m.mean - (a + b) / 2), kSigmas * w / std::sqrt(12.0 * n)) << what;
    // Var((x - mean)^2) = w^4 / 80 - w^4 / 144 = w^4 / 180.
    EXPECT_LT(std::abs(m.variance - w * w / 12), kSigmas * w * w / std::sqrt(180.0 * n)) << what;
    for (double v : x) {
      ASSERT_GE(v, a) << what;
      ASSERT_LT(v, b) << what;
    }
  }
}

/// Chi-square of the counts of `bins` equal classes of [0, c) over kDraws draws of [0, c - 1].
double integerChiSquare(std::uint64_t c, std::uint64_t bins, std::uint64_t seed) {
  sim::Engine engine(seed);
  std::vector<double> counts(bins, 0.0);
  const std::uint64_t per_bin = c / bins;  // c is a multiple of bins
  for (std::size_t i = 0; i < kDraws; ++i)
    counts[sim::uniformInteger(engine, 0, c - 1) / per_bin] += 1;
  const double expected = static_cast<double>(kDraws) / static_cast<double>(bins);
  double chi2 = 0;
  for (double k : counts) chi2 += (k - expected) * (k - expected) / expected;
  return chi2;
}

TEST(Random, UniformIntegerHistogramsPassAChiSquareTest) {
  // Small counts, and c = 3 2^62 in three classes: 2^64 mod c = 2^62, so a draw taken modulo c
  // without rejection would put half of the draws in the first class.
  const std::pair<std::uint64_t, std::uint64_t> cases[] = {
      {10, 10}, {7, 7}, {2, 2}, {1000, 10}, {3 * kTwoTo62, 3}};
  for (const auto& [c, bins] : cases) {
    const double chi2 = integerChiSquare(c, bins, 31);
    EXPECT_LT(chi2, core::chiSquareQuantile(1.0 - kChiSquareLevel, static_cast<double>(bins - 1)))
        << "c = " << c << " in " << bins << " classes";
  }
}

// ---- the independent truth on libstdc++: its std:: distributions ------------------------------

#ifdef __GLIBCXX__

/// Engines seeded as the simulator seeds its streams, and plainly.
std::vector<sim::Engine> testEngines() {
  std::vector<sim::Engine> engines;
  for (std::uint32_t seed : {1u, 7u, 2024u}) {
    std::seed_seq seq{seed, 0u, 2u};
    engines.emplace_back(seq);
    engines.emplace_back(seed);
  }
  return engines;
}

TEST(Random, NormalEqualsLibstdcxxBitForBit) {
  for (sim::Engine mine : testEngines()) {
    sim::Engine theirs = mine;
    sim::StandardNormal normal;
    std::normal_distribution<double> reference(0.0, 1.0);
    std::size_t differences = 0;
    for (std::size_t i = 0; i < kDraws; ++i)
      differences += bitsOf(normal(mine)) != bitsOf(reference(theirs));
    EXPECT_EQ(differences, 0u);
    EXPECT_EQ(mine(), theirs()) << "the same number of engine outputs";
  }
}

TEST(Random, UniformRealEqualsLibstdcxxBitForBit) {
  const std::pair<double, double> intervals[] = {
      {0.0, 1.0}, {0.0, 93.6}, {-3.0, 5.0}, {1e6, 1e6 + 1e-3}, {-1e-300, 1e-300}};
  for (const auto& [a, b] : intervals) {
    for (sim::Engine mine : testEngines()) {
      sim::Engine theirs = mine;
      std::uniform_real_distribution<double> reference(a, b);
      std::size_t differences = 0;
      for (std::size_t i = 0; i < kDraws; ++i)
        differences += bitsOf(sim::uniformReal(mine, a, b)) != bitsOf(reference(theirs));
      EXPECT_EQ(differences, 0u) << "[" << a << ", " << b << ")";
    }
  }
}

TEST(Random, UniformIntegerEqualsLibstdcxxBitForBit) {
  const std::pair<std::uint64_t, std::uint64_t> ranges[] = {{0, 0},
                                                            {0, 1},
                                                            {0, 9},
                                                            {3, 57},
                                                            {0, kTwoTo63},
                                                            {0, kMax64 - 1},
                                                            {0, kMax64},
                                                            {1, kMax64},
                                                            {kTwoTo62, kTwoTo62 + 12345},
                                                            {0, 3 * kTwoTo62 - 1}};
  for (const auto& [a, b] : ranges) {
    for (sim::Engine mine : testEngines()) {
      sim::Engine theirs = mine;
      std::uniform_int_distribution<std::uint64_t> reference(a, b);
      std::size_t differences = 0;
      for (std::size_t i = 0; i < kDraws; ++i)
        differences += sim::uniformInteger(mine, a, b) != reference(theirs);
      EXPECT_EQ(differences, 0u) << "[" << a << ", " << b << "]";
      EXPECT_EQ(mine(), theirs()) << "the same number of engine outputs";
    }
  }
  // The simulator's use: a partial Fisher-Yates, [i, 54] for i = 0, 1, ..., as std::size_t.
  for (sim::Engine mine : testEngines()) {
    sim::Engine theirs = mine;
    std::size_t differences = 0;
    for (std::size_t k = 0; k < kDraws; ++k) {
      const std::size_t i = k % 55;
      std::uniform_int_distribution<std::size_t> reference(i, 54);
      differences += sim::uniformInteger(mine, i, 54) != reference(theirs);
    }
    EXPECT_EQ(differences, 0u);
  }
}

#endif  // __GLIBCXX__

}  // namespace
}  // namespace ocslam
