// The ESF peer: descriptor shape, distances, and exact nearest neighbour.
#include <cbostm/core/error.hpp>
#include <cbostm/peers/esf.hpp>

#include <gtest/gtest.h>

#include <numeric>
#include <random>

namespace {

using cbostm::peers::EsfHistogram;
using cbostm::peers::HistogramDistance;

// Points on the surface of a w x h x d box, uniformly by face area.
std::vector<Eigen::Vector3f> box_surface(float w, float h, float d, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  const float areas[3] = {w * h, w * d, h * d};
  const float total = areas[0] + areas[1] + areas[2];
  std::vector<Eigen::Vector3f> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const float pick = u(rng) * total;
    const float side = u(rng) < 0.5F ? 0.0F : 1.0F;
    if (pick < areas[0]) pts.emplace_back(u(rng) * w, u(rng) * h, side * d);
    else if (pick < areas[0] + areas[1]) pts.emplace_back(u(rng) * w, side * h, u(rng) * d);
    else pts.emplace_back(side * w, u(rng) * h, u(rng) * d);
  }
  return pts;
}

TEST(EsfDescriptor, TooFewPointsGiveAnAllZeroHistogram) {
  const EsfHistogram h = cbostm::peers::esf_descriptor({Eigen::Vector3f(1, 2, 3), Eigen::Vector3f::Constant(NAN)});
  EXPECT_EQ(std::accumulate(h.begin(), h.end(), 0.0), 0.0);
}

TEST(EsfDescriptor, HasSixHundredFortyNonNegativeBinsWithMass) {
  const EsfHistogram h = cbostm::peers::esf_descriptor(box_surface(1.0F, 0.5F, 0.2F, 3000, 1));
  double sum = 0.0;
  for (float v : h) {
    EXPECT_GE(v, 0.0F);
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

TEST(EsfDescriptor, NaNPointsAreIgnored) {
  auto pts = box_surface(1.0F, 0.5F, 0.2F, 2000, 2);
  const EsfHistogram clean = cbostm::peers::esf_descriptor(pts);
  for (int i = 0; i < 500; ++i) pts.emplace_back(Eigen::Vector3f::Constant(NAN));
  const EsfHistogram with_nan = cbostm::peers::esf_descriptor(pts);
  // Same points, same second (PCL reseeds from the clock): nearly the same histogram.
  EXPECT_LT(cbostm::peers::histogram_distance(clean, with_nan, HistogramDistance::l1),
            0.5 * std::accumulate(clean.begin(), clean.end(), 0.0));
}

TEST(HistogramDistance, L1AndChiSquare) {
  EsfHistogram a{}, b{};
  a[0] = 1.0F;
  b[0] = 3.0F;
  a[5] = 2.0F;
  EXPECT_DOUBLE_EQ(cbostm::peers::histogram_distance(a, b, HistogramDistance::l1), 4.0);
  EXPECT_DOUBLE_EQ(cbostm::peers::histogram_distance(a, b, HistogramDistance::chi_square), 4.0 / 4.0 + 4.0 / 2.0);
  EXPECT_DOUBLE_EQ(cbostm::peers::histogram_distance(a, a, HistogramDistance::chi_square), 0.0);
}

TEST(NearestNeighbour, FindsTheClosestReferenceAndBreaksTiesByOrder) {
  cbostm::peers::NearestNeighbour nn(HistogramDistance::l1);
  EXPECT_THROW((void)nn.nearest(EsfHistogram{}), cbostm::Error);
  EsfHistogram a{}, b{}, q{};
  a[0] = 1.0F;
  b[1] = 1.0F;
  nn.add(a, "a");
  nn.add(b, "b");
  q[1] = 0.9F;
  EXPECT_EQ(nn.nearest(q).label, "b");
  EXPECT_NEAR(nn.nearest(q).distance, 0.1, 1e-6);
  EXPECT_EQ(nn.nearest(EsfHistogram{}).label, "a");  // equally far from both
}

TEST(NearestNeighbour, SeparatesAFlatPanelFromACube) {
  cbostm::peers::NearestNeighbour nn;
  for (std::uint64_t s = 0; s < 3; ++s) {
    nn.add(cbostm::peers::esf_descriptor(box_surface(1.0F, 1.0F, 0.02F, 2000, 10 + s)), "panel");
    nn.add(cbostm::peers::esf_descriptor(box_surface(0.5F, 0.5F, 0.5F, 2000, 20 + s)), "cube");
  }
  EXPECT_EQ(nn.nearest(cbostm::peers::esf_descriptor(box_surface(1.1F, 0.9F, 0.03F, 1500, 99))).label, "panel");
  EXPECT_EQ(nn.nearest(cbostm::peers::esf_descriptor(box_surface(0.45F, 0.5F, 0.55F, 1500, 98))).label, "cube");
}

}  // namespace
