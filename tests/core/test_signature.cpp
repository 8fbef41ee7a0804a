#include <cbostm/core/signature.hpp>

#include <gtest/gtest.h>

#include <random>

namespace {

TEST(Signature, SetTestCountAcrossWordBoundaries) {
  cbostm::Signature s(350);  // the seed's 7x5x10 grid: six 64-bit words, the last one partial
  for (std::size_t i : {0UL, 63UL, 64UL, 127UL, 349UL}) s.set(i);
  EXPECT_EQ(s.count(), 5U);
  EXPECT_TRUE(s.test(64));
  EXPECT_FALSE(s.test(65));
  s.set(64, false);
  EXPECT_EQ(s.count(), 4U);
}

TEST(Signature, AgreementMatchesABitByBitCount) {
  std::mt19937_64 rng(3);
  std::bernoulli_distribution bit(0.3);
  for (int round = 0; round < 50; ++round) {
    cbostm::Signature a(350);
    cbostm::Signature b(350);
    std::size_t agree = 0, both = 0, either = 0;
    for (std::size_t i = 0; i < 350; ++i) {
      const bool x = bit(rng), y = bit(rng);
      a.set(i, x);
      b.set(i, y);
      agree += x == y;
      both += x && y;
      either += x || y;
    }
    EXPECT_EQ(cbostm::agreeing_bits(a, b), agree);
    EXPECT_EQ(cbostm::common_bits(a, b), both);
    EXPECT_EQ(cbostm::union_bits(a, b), either);
  }
}

TEST(Signature, SeedExampleTable41) {
  // Table 4.1: 0111000111 against the laptop template 0111001111 agrees on 9 of 10 bits.
  auto from = [](const char* bits) {
    cbostm::Signature s(10);
    for (std::size_t i = 0; i < 10; ++i) s.set(i, bits[i] == '1');
    return s;
  };
  EXPECT_EQ(cbostm::agreeing_bits(from("0111000111"), from("0111001111")), 9U);
  EXPECT_EQ(cbostm::agreeing_bits(from("0111000111"), from("0101100000")), 5U);
  EXPECT_EQ(cbostm::agreeing_bits(from("0111000111"), from("1010011001")), 3U);
}

}  // namespace
