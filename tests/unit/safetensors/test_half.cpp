// float <-> IEEE half / bfloat16 helpers, checked exhaustively against c10::Half / c10::BFloat16
// (LibTorch's own conversions, round to nearest even) and on hand-picked special values.
#include <gtest/gtest.h>

#include <c10/util/BFloat16.h>
#include <c10/util/Half.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "vtla/core/safetensors.hpp"

namespace vtla {
namespace {

uint32_t bits_of(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
float float_of(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

TEST(Half, WideningIsExactForEveryBitPattern) {
  for (uint32_t h = 0; h <= 0xffff; ++h) {
    const float mine = half_to_float(static_cast<uint16_t>(h));
    const float ref = static_cast<float>(c10::Half(static_cast<uint16_t>(h), c10::Half::from_bits()));
    if (std::isnan(ref)) {
      EXPECT_TRUE(std::isnan(mine)) << std::hex << h;
      EXPECT_EQ(std::signbit(mine), std::signbit(ref)) << std::hex << h;
    } else {
      EXPECT_EQ(bits_of(mine), bits_of(ref)) << std::hex << h;
    }
    // And narrowing back is the identity (NaN stays NaN).
    const uint16_t back = float_to_half(mine);
    if (std::isnan(mine)) {
      EXPECT_EQ(back & 0x7c00, 0x7c00);
      EXPECT_NE(back & 0x3ff, 0);
    } else {
      EXPECT_EQ(back, h) << std::hex << h;
    }
  }
}

TEST(Half, NarrowingMatchesLibTorchOnMidpointsAndRandomFloats) {
  // Every midpoint between consecutive finite halves (exact in float): ties go to even.
  for (uint32_t h = 0; h < 0x7bff; ++h) {
    const float a = half_to_float(static_cast<uint16_t>(h));
    const float b = half_to_float(static_cast<uint16_t>(h + 1));
    const float mid = a + (b - a) / 2;
    const uint16_t expect = (h % 2 == 0) ? h : h + 1;
    ASSERT_EQ(float_to_half(mid), expect) << std::hex << h;
    ASSERT_EQ(float_to_half(-mid), expect | 0x8000) << std::hex << h;
    ASSERT_EQ(float_to_half(mid), c10::Half(mid).x) << std::hex << h;
  }
  std::mt19937 rng(7);
  for (int i = 0; i < 2'000'000; ++i) {
    const float f = float_of(rng());
    if (std::isnan(f)) continue;
    ASSERT_EQ(float_to_half(f), c10::Half(f).x) << f;
  }
}

TEST(Half, SpecialValues) {
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xfc00);
  EXPECT_EQ(float_to_half(65504.0f), 0x7bff);
  EXPECT_EQ(float_to_half(65519.0f), 0x7bff);
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);  // the tie above the maximum rounds to infinity
  EXPECT_EQ(float_to_half(1e10f), 0x7c00);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);  // tie -> even (zero)
  EXPECT_EQ(float_to_half(std::ldexp(1.5f, -25)), 0x0001);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::denorm_min()), 0x0000);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::denorm_min()), 0x8000);
  EXPECT_EQ(float_to_half(1.0f), 0x3c00);
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3c00);  // tie -> even
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(3.0f, -11)), 0x3c02);  // tie -> even (up)
  const uint16_t nan = float_to_half(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7c00, 0x7c00);
  EXPECT_NE(nan & 0x0200, 0) << "quiet";
  EXPECT_TRUE(std::isnan(half_to_float(0x7c01)));  // signalling NaN payload survives widening
  EXPECT_EQ(half_to_float(0x0001), std::ldexp(1.0f, -24));
  EXPECT_EQ(half_to_float(0x7bff), 65504.0f);
}

TEST(BFloat16, WideningExactAndNarrowingMatchesLibTorch) {
  for (uint32_t h = 0; h <= 0xffff; ++h) {
    const float f = bf16_to_float(static_cast<uint16_t>(h));
    const float ref = static_cast<float>(c10::BFloat16(static_cast<uint16_t>(h), c10::BFloat16::from_bits()));
    ASSERT_EQ(bits_of(f), bits_of(ref)) << std::hex << h;
    if (!std::isnan(f)) ASSERT_EQ(float_to_bf16(f), h) << std::hex << h;
  }
  std::mt19937 rng(11);
  for (int i = 0; i < 2'000'000; ++i) {
    const float f = float_of(rng());
    if (std::isnan(f)) {
      const uint16_t b = float_to_bf16(f);
      ASSERT_EQ(b & 0x7f80, 0x7f80);
      ASSERT_NE(b & 0x7f, 0) << "NaN stays NaN";
      continue;
    }
    ASSERT_EQ(float_to_bf16(f), c10::BFloat16(f).x) << f;
  }
  EXPECT_EQ(float_to_bf16(1.0f + std::ldexp(1.0f, -8)), 0x3f80);  // tie -> even
  EXPECT_EQ(float_to_bf16(1.0f + std::ldexp(3.0f, -8)), 0x3f82);
  EXPECT_EQ(float_to_bf16(std::numeric_limits<float>::max()), 0x7f80);  // rounds up to infinity
  EXPECT_EQ(float_to_bf16(-0.0f), 0x8000);
  // A NaN whose payload sits only in the low 16 bits must not turn into infinity.
  EXPECT_TRUE(std::isnan(bf16_to_float(float_to_bf16(float_of(0x7f800001u)))));
}

}  // namespace
}  // namespace vtla
