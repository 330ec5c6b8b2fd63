#pragma once
// Independent lanes of double-precision arithmetic for the sweep kernel (core/sweep_kernel.cpp),
// which updates kWidth cells of one colour at once, one per lane.
//
// Written with GCC/Clang vector extensions, one native register per lane vector, so one source
// compiles to AVX-512, AVX2 or SSE2 in the kernel's objects (core/sweep_kernel.h). Every lane
// operation is an IEEE operation on that lane alone and the build disables multiply-add contraction
// (-ffp-contract=off, cmake/CondorCompileOptions.cmake), so a lane's result is the same on every
// instruction set and does not depend on what the other lanes hold. (The per-sweep constants of
// the sweep kernel use libm's atan, which glibc does not promise to round alike on every CPU.)
//
// All functions are always inlined, and they live in an inline namespace named after the
// instruction set the including object is compiled for (CONDOR_LANES_ISA, set by the build for
// each kernel object), so that copies compiled for different instruction sets never merge at link
// time. This header includes no other condor header for the same reason.

#include <cstdint>
#include <cstring>

#ifndef CONDOR_LANES_ISA
#define CONDOR_LANES_ISA generic
#endif

// Lane vectors are passed by value only between always-inlined functions, so GCC's note that
// their ABI differs between ISA levels (-Wpsabi) does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace condor::lanes {
inline namespace CONDOR_LANES_ISA {

/// Lanes per vector: one native register of doubles on the instruction set compiled for (8 with
/// AVX-512, 4 with AVX2, 2 with SSE2). Wider generic vectors would be split into registers, and
/// GCC then lowers their comparisons lane by lane. No result depends on the width: lanes never
/// mix.
#if defined(__AVX512F__)
#define CONDOR_LANES_WIDTH 8
#elif defined(__AVX2__)
#define CONDOR_LANES_WIDTH 4
#else
#define CONDOR_LANES_WIDTH 2
#endif
inline constexpr int kWidth = CONDOR_LANES_WIDTH;

using Doubles = double __attribute__((vector_size(8 * kWidth)));
using Words = std::uint64_t __attribute__((vector_size(8 * kWidth)));
using Masks = std::int64_t __attribute__((vector_size(8 * kWidth)));  ///< lane true = -1, false = 0

#define CONDOR_LANES_INLINE [[gnu::always_inline]] inline

CONDOR_LANES_INLINE Doubles broadcast(double v) {
  Doubles d;  // not Doubles{} + v, which turns -0.0 into +0.0
  for (int l = 0; l < kWidth; ++l) d[l] = v;
  return d;
}
CONDOR_LANES_INLINE Words broadcast_word(std::uint64_t v) {
  Words w;
  for (int l = 0; l < kWidth; ++l) w[l] = v;
  return w;
}
CONDOR_LANES_INLINE Doubles load(const double* p) {
  Doubles v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
CONDOR_LANES_INLINE void store(double* p, Doubles v) {
  std::memcpy(p, &v, sizeof v);
}
// A lane of m is all ones (true) or all zeros, so select is bitwise: (a & m) | (b & ~m). GCC
// lowers `m ? a : b` of 8-wide vectors lane by lane with a branch per lane where the mask is
// computed (measured: docs/annealing.md); bitwise operations always stay in
// vector registers (one vpternlogq on AVX-512). AVX2 has a blend by the mask's sign bits, one
// instruction for the three: the same result, since a lane's bits are all equal.
CONDOR_LANES_INLINE Words select(Masks m, Words a, Words b) {
#if defined(__AVX2__) && !defined(__AVX512F__)
  using Bytes = char __attribute__((vector_size(32)));
  return Words(__builtin_ia32_pblendvb256(Bytes(b), Bytes(a), Bytes(m)));
#else
  const Words w = Words(m);
  return (a & w) | (b & ~w);
#endif
}
CONDOR_LANES_INLINE Doubles select(Masks m, Doubles a, Doubles b) {
#if defined(__AVX2__) && !defined(__AVX512F__)
  Doubles dm;
  std::memcpy(&dm, &m, sizeof dm);
  return __builtin_ia32_blendvpd256(b, a, dm);
#else
  Words wa, wb;
  std::memcpy(&wa, &a, sizeof wa);
  std::memcpy(&wb, &b, sizeof wb);
  const Words r = select(m, wa, wb);
  Doubles d;
  std::memcpy(&d, &r, sizeof d);
  return d;
#endif
}
/// v unchanged, but opaque to the optimiser. Read lanes of a vector through it: GCC otherwise
/// rebuilds the lane it reads from the scalar operations that made the vector, which turns the
/// vector comparisons behind a mask into scalar ones, one per lane.
template <class V>
CONDOR_LANES_INLINE V opaque(V v) {
  asm("" : "+m"(v));
  return v;
}
CONDOR_LANES_INLINE bool any(Masks m) {
  m = opaque(m);
  std::int64_t r = 0;
  for (int l = 0; l < kWidth; ++l) r |= m[l];
  return r != 0;
}
CONDOR_LANES_INLINE int count(Masks m) {
  m = opaque(m);
  int n = 0;
  for (int l = 0; l < kWidth; ++l) n += m[l] != 0;
  return n;
}
CONDOR_LANES_INLINE Doubles as_doubles(Words w) {
  Doubles d;
  std::memcpy(&d, &w, sizeof d);
  return d;
}
CONDOR_LANES_INLINE Words as_words(Doubles d) {
  Words w;
  std::memcpy(&w, &d, sizeof w);
  return w;
}

// Conversions between 64-bit integer and double lanes. AVX-512 (DQ) has instructions for them;
// AVX2 and SSE2 have none, and GCC converts such vectors one lane at a time through scalar
// registers (an extract, a scalar conversion and an insert per lane). The integers the kernel
// converts are small, so below them the conversions are done exactly in the lanes with the
// 2^52 bias: for 0 <= n < 2^52 the double 2^52 + n holds n in its low mantissa bits. Every
// result is exact, hence the same bits as the conversion instruction.
inline constexpr std::uint64_t kBias52 = 0x4330000000000000ULL;  // the bits of 2^52

/// double(n) for n < 2^52 in every lane, exactly.
CONDOR_LANES_INLINE Doubles from_small_words(Words n) {
#if defined(__AVX512DQ__)
  using Signed = std::int64_t __attribute__((vector_size(8 * kWidth)));
  return __builtin_convertvector(Signed(n), Doubles);
#else
  return as_doubles(n | kBias52) - 0x1.0p52;
#endif
}

/// double(n) for n < 2^53 in every lane, exactly: its high and low 32 bits apart.
CONDOR_LANES_INLINE Doubles from_53_bit_words(Words n) {
#if defined(__AVX512DQ__)
  using Signed = std::int64_t __attribute__((vector_size(8 * kWidth)));
  return __builtin_convertvector(Signed(n), Doubles);
#else
  // 2^32 hi is exact, and so is 2^32 hi + lo = n (< 2^53).
  return from_small_words(n >> 32) * 0x1.0p32 + from_small_words(n & 0xffffffffULL);
#endif
}

/// The integer part of f (truncation, as a C++ cast) for 0 <= f < 2^51 in every lane.
CONDOR_LANES_INLINE Words truncate_small(Doubles f) {
#if defined(__AVX512DQ__)
  using Signed = std::int64_t __attribute__((vector_size(8 * kWidth)));
  return Words(__builtin_convertvector(f, Signed));
#else
  // f + 2^52 rounds f to the nearest integer r, held in the low bits; r - 1 where r > f.
  const Doubles biased = f + 0x1.0p52;
  const Masks above = (biased - 0x1.0p52) > f;
  return (as_words(biased) - kBias52) + Words(above);  // a true lane is -1
#endif
}

/// SplitMix64's increment and output function, as in core/rng.h (Rng::kGamma, mix64; a test
/// checks that they agree).
inline constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;
CONDOR_LANES_INLINE Words mix64(Words z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// kWidth SplitMix64 streams (core/rng.h), one per lane. next(m) advances only the lanes of m,
/// so each lane draws exactly the sequence a scalar Rng with the same state would.
struct Rngs {
  Words state;

  /// Lane l <- the state of Rng(seed, stream[l]).
  CONDOR_LANES_INLINE void seed(std::uint64_t seed, Words stream) {
    state = mix64(broadcast_word(seed) ^ mix64(stream + kGamma)) ^ mix64(stream);
  }
  CONDOR_LANES_INLINE Words next(Masks m) {
    state += select(m, broadcast_word(kGamma), broadcast_word(0));
    return mix64(state);
  }
  /// Uniform in [0, 1) with 53 bits: Rng::uniform.
  CONDOR_LANES_INLINE Doubles uniform(Masks m) { return to_unit53(next(m)); }

  [[gnu::always_inline]] static inline Doubles to_unit53(Words w) {
    return from_53_bit_words(w >> 11) * 0x1.0p-53;
  }
};

/// exp(x) for x in [-700, 0], within 2 ulp (about 1 measured); lanes outside are clamped into it
/// (NaN stays NaN). Used only for the Metropolis test u < exp(-dE / eta), whose u is a multiple of
/// 2^-53, so the clamp at -700 (exp = 1e-304) never changes a decision except for u = 0 exactly.
/// Cody-Waite reduction x = n ln2 + r, |r| <= ln2 / 2, and the Taylor series of exp(r) to r^13
/// (truncation below 5e-18 relative).
CONDOR_LANES_INLINE Doubles exp_nonpositive(Doubles x) {
  x = select(x < broadcast(-700.0), broadcast(-700.0), x);
  x = select(x > broadcast(0.0), broadcast(0.0), x);
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits: n * hi is exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer in the low bits
  const Doubles t = x * kLog2e + kShifter;
  const Doubles n = t - kShifter;
  const Doubles r = (x - n * kLn2Hi) - n * kLn2Lo;
  // Estrin's scheme, a shorter dependency chain than Horner's: pairs c_k + c_k+1 r of the Taylor
  // coefficients c_k = 1/k!, joined with r^2, r^4, r^8.
  const Doubles r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const Doubles p01 = 1.0 + r, p23 = 0.5 + r * (1.0 / 6.0);
  const Doubles p45 = 1.0 / 24.0 + r * (1.0 / 120.0), p67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const Doubles p89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const Doubles p1011 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const Doubles p1213 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const Doubles q0 = p01 + r2 * p23, q1 = p45 + r2 * p67, q2 = p89 + r2 * p1011;
  const Doubles p = (q0 + r4 * q1) + r8 * (q2 + r4 * p1213);
  // 2^n from the low bits of t, which hold n (-1010 <= n <= 0) in two's complement.
  const Words two_n = (as_words(t) + 1023) << 52;
  return p * as_doubles(two_n);
}

/// The two 32-bit halves of each word as uniforms (k + 1/2) 2^-32 in (0, 1): a grid symmetric
/// about 1/2, so u - 1/2 is odd-symmetric and never +-1/2.
CONDOR_LANES_INLINE void split_uniforms(Words w, Doubles& high, Doubles& low) {
  high = (from_small_words(w >> 32) + 0.5) * 0x1.0p-32;
  low = (from_small_words(w & 0xffffffffULL) + 0.5) * 0x1.0p-32;
}

/// tan(pi v) for v in (-1/2, 1/2): the standard Cauchy variate of inverse CDF at u = v + 1/2
/// (no rejection loop, so all lanes finish together). Exactly odd in v. The argument reduction
/// y = pi min(|v|, 1/2 - |v|) <= pi/4 (1/2 - |v| is exact for |v| >= 1/4) rounds by 1/2 ulp; then
/// the eighth convergent of Lambert's continued fraction, tan y = y P(y^2) / Q(y^2) with integer
/// coefficients (relative error below 9e-19 for y <= pi/4), written as
/// tan y = y + y t N(t) / Q(t), N = (P - Q) / t, so that the leading term is exact; for
/// |v| > 1/4, cot y = Q / (y (Q + t N)). Within 2 ulp of tan(pi v) (tested against long double).
CONDOR_LANES_INLINE Doubles tan_pi(Doubles v) {
  const Masks negative = v < 0.0;
  const Doubles av = select(negative, -v, v);
  const Masks far = av > 0.25;
  const Doubles y = 3.14159265358979323846 * select(far, 0.5 - av, av);
  const Doubles t = y * y, t2 = t * t;
  // N(t) = 11486475 - 810810 t + 12870 t^2 - 44 t^3,
  // Q(t) = 34459425 - 16216200 t + 945945 t^2 - 13860 t^3 + 45 t^4 (Estrin's scheme).
  const Doubles n = (11486475.0 - 810810.0 * t) + t2 * (12870.0 - 44.0 * t);
  const Doubles q =
      ((34459425.0 - 16216200.0 * t) + t2 * (945945.0 - 13860.0 * t)) + 45.0 * (t2 * t2);
  const Doubles tn = t * n;
  const Doubles ratio = select(far, q, y * tn) / select(far, y * (q + tn), q);
  const Doubles r = select(far, ratio, y + ratio);
  return select(negative, -r, r);
}

#undef CONDOR_LANES_INLINE

}  // namespace CONDOR_LANES_ISA
}  // namespace condor::lanes

#pragma GCC diagnostic pop
