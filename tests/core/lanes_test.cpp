#include "core/lanes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/rng.h"

#pragma GCC diagnostic ignored "-Wpsabi"  // lane vectors by value in a test, as in the kernel

namespace condor::lanes {
namespace {

// f applied to the values v, kWidth lanes at a time (this test's width is the build's baseline).
template <class F>
std::vector<double> lane_map(const std::vector<double>& v, F f) {
  std::vector<double> out(v.size());
  for (std::size_t k = 0; k < v.size(); k += kWidth) {
    Doubles x = broadcast(0.0);
    for (int l = 0; l < kWidth && k + std::size_t(l) < v.size(); ++l) x[l] = v[k + std::size_t(l)];
    const Doubles y = f(x);
    for (int l = 0; l < kWidth && k + std::size_t(l) < v.size(); ++l)
      out[k + std::size_t(l)] = y[l];
  }
  return out;
}

TEST(Lanes, SplitMixConstantsAndSeedingAreTheScalarRngs) {
  static_assert(kGamma == Rng::kGamma);
  Rngs lanes{};
  Words streams;
  for (int l = 0; l < kWidth; ++l)
    streams[l] = std::uint64_t(1000 + 7 * l) << (l % 3 == 0 ? 32 : 0);
  lanes.seed(0x5eedULL, streams);
  for (int l = 0; l < kWidth; ++l) {
    EXPECT_EQ(lanes.state[l], Rng(0x5eedULL, streams[l]).state()) << "lane " << l;
  }
}

TEST(Lanes, EachStreamDrawsWhatAScalarRngDraws) {
  Rng scalar[kWidth];
  Rngs lanes{};
  for (int l = 0; l < kWidth; ++l) {
    scalar[l] = Rng(11, std::uint64_t(100 + l));
    lanes.state[l] = scalar[l].state();
  }
  // Lanes advance only under their mask: odd lanes draw every time, even lanes every third.
  for (int k = 0; k < 300; ++k) {
    Masks m;
    for (int l = 0; l < kWidth; ++l) m[l] = (l % 2 == 1 || k % 3 == 0) ? -1 : 0;
    const Words w = lanes.next(m);
    for (int l = 0; l < kWidth; ++l) {
      if (m[l]) {
        ASSERT_EQ(w[l], scalar[l].next_u64()) << "lane " << l << " draw " << k;
      }
    }
  }
  for (int l = 0; l < kWidth; ++l) EXPECT_EQ(lanes.state[l], scalar[l].state());
}

TEST(Lanes, UniformEqualsTheScalarUniform) {
  Rng scalar(3, 9);
  Rngs lanes{};
  for (int l = 0; l < kWidth; ++l) lanes.state[l] = scalar.state();
  const Masks all = Masks(broadcast(0.0) == 0.0);
  for (int k = 0; k < 1000; ++k) {
    const Doubles u = lanes.uniform(all);
    const double expected = scalar.uniform();
    for (int l = 0; l < kWidth; ++l) ASSERT_EQ(u[l], expected);
  }
}

// exp to 2 ulp over the whole range it serves, lane by lane, with a different x in each lane.
TEST(Lanes, ExpNonpositiveIsWithinTwoUlpOfStdExp) {
  double worst = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; k += kWidth) {
    Doubles x;
    for (int l = 0; l < kWidth; ++l) x[l] = -700.0 * double(k + l) / double(n);
    const Doubles e = exp_nonpositive(x);
    for (int l = 0; l < kWidth; ++l) {
      const double ref = std::exp(x[l]);
      worst = std::max(worst, std::abs(e[l] - ref) / ref);
    }
  }
  EXPECT_LT(worst, 2.0 * std::numeric_limits<double>::epsilon()) << "worst relative error";
}

TEST(Lanes, ExpNonpositiveEdgeCases) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> e = lane_map({0.0, -0.0, -1e-300, -700.0, -800.0, -inf, nan, 5.0},
                                         [](Doubles x) { return exp_nonpositive(x); });
  EXPECT_EQ(e[0], 1.0);
  EXPECT_EQ(e[1], 1.0);
  EXPECT_EQ(e[2], 1.0);
  EXPECT_NEAR(e[3], std::exp(-700.0), 2e-16 * std::exp(-700.0));
  EXPECT_EQ(e[4], e[3]) << "clamped at -700";
  EXPECT_EQ(e[5], e[3]) << "clamped at -700";
  EXPECT_TRUE(std::isnan(e[6])) << "NaN must stay NaN, so a NaN energy change is rejected";
  EXPECT_EQ(e[7], 1.0) << "clamped at 0";
}

TEST(Lanes, TanPiIsOddAndWithinTwoAndAHalfUlpOfTan) {
  // Against tan(pi v) in long double (64-bit significand: the argument and tanl round far below
  // a double ulp), over the whole range that matters, |v| < 0.4995; exactly odd, and finite up to
  // the grid's extreme v = +-(1/2 - 2^-33).
  double worst = 0.0;
  Rng rng(5, 0);
  for (int k = 0; k < 20000; ++k) {
    Doubles v;
    for (int l = 0; l < kWidth; ++l) v[l] = 0.999 * (rng.uniform() - 0.5);
    const Doubles t = tan_pi(v), t_neg = tan_pi(-v);
    for (int l = 0; l < kWidth; ++l) {
      ASSERT_EQ(t_neg[l], -t[l]);
      const long double ref =
          std::tan(3.141592653589793238462643383279502884L * static_cast<long double>(v[l]));
      const long double got = static_cast<long double>(t[l]);
      if (ref != 0.0L) worst = std::max(worst, static_cast<double>(std::abs((got - ref) / ref)));
    }
  }
  EXPECT_LT(worst, 2.5 * std::numeric_limits<double>::epsilon());
  const double edge = 0.5 - 0x1.0p-33;
  const std::vector<double> t = lane_map({edge, -edge, 0.25, -0.25, 0.0, 0.125, 0.375, 1e-9},
                                         [](Doubles v) { return tan_pi(v); });
  EXPECT_TRUE(std::isfinite(t[0]));
  EXPECT_NEAR(t[0], 1.0 / (3.14159265358979323846 * 0x1.0p-33), 1e-6 * t[0]);
  EXPECT_EQ(t[1], -t[0]);
  EXPECT_NEAR(t[2], 1.0, 2e-16);
  EXPECT_EQ(t[4], 0.0);
  EXPECT_NEAR(t[5], std::sqrt(2.0) - 1.0, 4e-16);
  EXPECT_NEAR(t[6], std::sqrt(2.0) + 1.0, 1e-15);
  EXPECT_NEAR(t[7], 3.14159265358979323846e-9, 1e-24);
}

TEST(Lanes, SplitUniformsAreSymmetricAboutOneHalf) {
  const std::uint64_t words[4] = {0, ~0ULL, 0xffffffffULL, 0xffffffff00000000ULL};
  for (const std::uint64_t w : words) {
    Doubles high, low;
    split_uniforms(broadcast_word(w), high, low);
    const double h = high[kWidth - 1], lo = low[kWidth - 1];
    EXPECT_EQ(h, (double(w >> 32) + 0.5) * 0x1.0p-32);
    EXPECT_EQ(lo, (double(w & 0xffffffffULL) + 0.5) * 0x1.0p-32);
    EXPECT_GT(h, 0.0);
    EXPECT_LT(h, 1.0);
  }
  Doubles high, low;
  split_uniforms(broadcast_word(0), high, low);
  EXPECT_EQ(high[0], 0x1.0p-33);
  split_uniforms(broadcast_word(~0ULL), high, low);
  EXPECT_EQ(low[0], 1.0 - 0x1.0p-33);
  EXPECT_EQ(high[0] - 0.5, -(0x1.0p-33 - 0.5)) << "the grid is symmetric about 1/2";
  // Complementary halves land symmetrically about 1/2, so u - 1/2 is odd in the draw.
  for (const std::uint64_t w : {0xffffffffULL, 0xffffffff00000000ULL, 0x12345678edcba987ULL}) {
    split_uniforms(broadcast_word(w), high, low);
    EXPECT_EQ(high[0] - 0.5, -(low[0] - 0.5)) << std::hex << w;
  }
}

TEST(Lanes, SelectAnyAndCount) {
  Masks m{};
  int expected = 0;
  for (int l = 0; l < kWidth; ++l) {
    m[l] = l % 3 == 0 ? -1 : 0;
    expected += l % 3 == 0;
  }
  EXPECT_TRUE(any(m));
  EXPECT_EQ(count(m), expected);
  EXPECT_FALSE(any(Masks{}));
  EXPECT_EQ(count(Masks{}), 0);
  const Doubles a = broadcast(1.0), b = broadcast(-2.5);
  const Doubles s = select(m, a, b);
  for (int l = 0; l < kWidth; ++l) EXPECT_EQ(s[l], m[l] ? 1.0 : -2.5);
  // Bitwise: a NaN, an infinity and signed zeros pass through unchanged.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Doubles odd = select(m, broadcast(nan), broadcast(-0.0));
  for (int l = 0; l < kWidth; ++l) {
    if (m[l]) {
      EXPECT_TRUE(std::isnan(odd[l]));
    } else {
      EXPECT_TRUE(std::signbit(odd[l]) && odd[l] == 0.0);
    }
  }
}

// The lanes' integer <-> double conversions are exact, so they equal the scalar casts bit for bit
// (the kernel's results must not depend on whether an instruction set has conversion
// instructions).
TEST(Lanes, IntegerConversionsAreTheScalarCasts) {
  std::vector<std::uint64_t> words = {
      0, 1, 2, 0xffffffffULL, 0x100000000ULL, (1ULL << 52) - 1, (1ULL << 52), (1ULL << 53) - 1};
  Rng rng(3, 0);
  for (int k = 0; k < 4000; ++k) words.push_back(rng.next_u64() >> (11 + k % 40));
  for (std::size_t k = 0; k < words.size(); k += kWidth) {
    Words w;
    for (int l = 0; l < kWidth; ++l) w[l] = words[std::min(words.size() - 1, k + std::size_t(l))];
    const Doubles wide = from_53_bit_words(w);
    const Doubles narrow = from_small_words(w & ((1ULL << 52) - 1));
    for (int l = 0; l < kWidth; ++l) {
      ASSERT_EQ(wide[l], double(w[l])) << w[l];
      ASSERT_EQ(narrow[l], double(w[l] & ((1ULL << 52) - 1))) << w[l];
    }
  }
  std::vector<double> reals = {0.0, -0.0, 0.25, 0.5, 1.0, 1.5, 2.5, 3.5, 0x1.0p50 + 0.5};
  for (const double whole : {1.0, 2.0, 7.0, 1000.0, 0x1.0p40}) {
    reals.push_back(std::nextafter(whole, 0.0));
    reals.push_back(std::nextafter(whole, 2.0 * whole));
  }
  for (int k = 0; k < 4000; ++k) reals.push_back(rng.uniform() * std::ldexp(1.0, k % 51));
  for (std::size_t k = 0; k < reals.size(); k += kWidth) {
    Doubles f;
    for (int l = 0; l < kWidth; ++l) f[l] = reals[std::min(reals.size() - 1, k + std::size_t(l))];
    const Words t = truncate_small(f);
    for (int l = 0; l < kWidth; ++l) ASSERT_EQ(t[l], std::uint64_t(f[l])) << f[l];
  }
}

}  // namespace
}  // namespace condor::lanes
