// The PointNet peer's input (normalisation, sampling) and, when built with libtorch, its training.
#include <cbostm/core/error.hpp>
#include <cbostm/peers/pointnet.hpp>
#include <cbostm/core/rotation.hpp>

#include <gtest/gtest.h>

#include <set>

namespace {

TEST(PointNetInput, TheAreaBoxBecomesTheUnitCube) {
  cbostm::AreaBox area;
  area.center = {2.0, 1.0, 1.0};
  area.size = {1.0, 0.5, 2.0};
  area.rpy_deg = {0.0, 0.0, 90.0};
  const Eigen::Isometry3d W_T_A = area.W_T_A();
  const std::vector<Eigen::Vector3f> corners_W = {
      (W_T_A * Eigen::Vector3d(0.5, 0.25, 1.0)).cast<float>(), (W_T_A * Eigen::Vector3d(-0.5, -0.25, -1.0)).cast<float>(),
      area.center.cast<float>(), Eigen::Vector3f::Constant(NAN)};
  const auto u = cbostm::peers::normalise_to_area(corners_W, area);
  ASSERT_EQ(u.size(), 3U);  // the NaN point is dropped
  EXPECT_TRUE(u[0].isApprox(Eigen::Vector3f(1, 1, 1), 1e-5F));
  EXPECT_TRUE(u[1].isApprox(Eigen::Vector3f(-1, -1, -1), 1e-5F));
  EXPECT_LT(u[2].norm(), 1e-5F);
}

TEST(PointNetInput, SamplingIsDeterministicAndWithoutReplacementWhenItCanBe) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.emplace_back(static_cast<float>(i), 0.0F, 0.0F);
  std::mt19937_64 a(5), b(5);
  const auto sa = cbostm::peers::sample_points(pts, 40, a);
  const auto sb = cbostm::peers::sample_points(pts, 40, b);
  ASSERT_EQ(sa.size(), 40U);
  EXPECT_EQ(sa, sb);
  std::set<float> distinct;
  for (const auto& p : sa) distinct.insert(p.x());
  EXPECT_EQ(distinct.size(), 40U);

  std::mt19937_64 c(5);
  const auto more = cbostm::peers::sample_points(pts, 250, c);
  ASSERT_EQ(more.size(), 250U);
  std::set<float> all;
  for (const auto& p : more) all.insert(p.x());
  EXPECT_EQ(all.size(), 100U);  // every point is there at least once

  std::mt19937_64 d(5);
  const auto empty = cbostm::peers::sample_points({}, 8, d);
  ASSERT_EQ(empty.size(), 8U);
  EXPECT_EQ(empty.front(), Eigen::Vector3f::Zero());
}

// Two classes a point network tells apart at once: a flat sheet low in the box, a pole upright.
std::vector<Eigen::Vector3f> crop_of(int label, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::normal_distribution<float> n(0.0F, 0.02F);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 200; ++i) {
    if (label == 0) pts.emplace_back(u(rng), u(rng), -0.8F + n(rng));
    else pts.emplace_back(0.3F + n(rng), n(rng), u(rng));
  }
  return pts;
}

cbostm::peers::PointNetOptions small_options() {
  cbostm::peers::PointNetOptions o;
  o.points = 64;
  o.epochs = 30;
  o.batch_size = 8;
  o.seed = 3;
  return o;
}

TEST(PointNet, RefusesToRunWithoutLibtorch) {
  if (cbostm::peers::pointnet_available()) GTEST_SKIP() << "built with libtorch";
  EXPECT_THROW(cbostm::peers::PointNetClassifier({"a", "b"}), cbostm::Error);
}

TEST(PointNet, RejectsBadOptionsAndInput) {
  if (!cbostm::peers::pointnet_available()) GTEST_SKIP() << "built without libtorch";
  EXPECT_THROW(cbostm::peers::PointNetClassifier({"only"}), cbostm::Error);
  auto bad = small_options();
  bad.dropout = 1.0;
  EXPECT_THROW(cbostm::peers::PointNetClassifier({"a", "b"}, bad), cbostm::Error);
  cbostm::peers::PointNetClassifier net({"a", "b"}, small_options());
  EXPECT_THROW((void)net.predict({}), cbostm::Error);  // not trained yet
  EXPECT_THROW((void)net.train({{}, {}}, {0, 2}), cbostm::Error);
}

TEST(PointNet, LearnsTwoSeparableShapesReproducibly) {
  if (!cbostm::peers::pointnet_available()) GTEST_SKIP() << "built without libtorch";
  std::mt19937_64 rng(11);
  std::vector<std::vector<Eigen::Vector3f>> crops;
  std::vector<std::size_t> labels;
  for (int i = 0; i < 16; ++i) {
    labels.push_back(static_cast<std::size_t>(i % 2));
    crops.push_back(crop_of(i % 2, rng));
  }
  cbostm::peers::PointNetClassifier a({"sheet", "pole"}, small_options());
  const auto ra = a.train(crops, labels);
  ASSERT_EQ(ra.epoch_loss.size(), 30U);
  EXPECT_LT(ra.epoch_loss.back(), ra.epoch_loss.front());
  EXPECT_DOUBLE_EQ(ra.train_accuracy, 1.0) << "last loss " << ra.epoch_loss.back();
  EXPECT_EQ(a.predict(crop_of(0, rng)), 0U);
  EXPECT_EQ(a.predict(crop_of(1, rng)), 1U);

  cbostm::peers::PointNetClassifier b({"sheet", "pole"}, small_options());
  const auto rb = b.train(crops, labels);
  EXPECT_EQ(ra.epoch_loss, rb.epoch_loss);  // same seed, one thread: the same run
}

}  // namespace
