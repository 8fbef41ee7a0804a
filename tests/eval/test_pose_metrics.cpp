// Pose-error aggregation (percentiles, reasons), scoring against a symmetric truth, symmetry
// detection on model clouds, the truth reader, and the simulator's references and hinges.
#include "eval_test_util.hpp"

#include <cbostm/match/classifier.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/pose/pose_estimator.hpp>
#include <cbostm/eval/pose_metrics.hpp>
#include <cbostm/eval/pose_truth.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/reference_models.hpp>
#include <cbostm/synth/world.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace cbostm {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Percentile, LinearBetweenClosestRanks) {
  // Sorted 1..5: rank h = (n - 1) p / 100.
  const std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_DOUBLE_EQ(percentile(v, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 3.0);
  EXPECT_DOUBLE_EQ(percentile(v, 95), 4.8);  // h = 3.8
  EXPECT_DOUBLE_EQ(percentile(v, 100), 5.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({7}, 95), 7.0);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
  EXPECT_DOUBLE_EQ(percentile({kNaN, 2.0, kNaN, 4.0}, 50), 3.0);  // NaN skipped
  EXPECT_THROW((void)percentile(v, 101), Error);
  EXPECT_THROW((void)percentile(v, kNaN), Error);
}

TEST(Percentile, MatchesNumpyOn20Values) {
  // numpy.percentile(range(1, 21), 95) = 19.05
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  EXPECT_NEAR(percentile(v, 95), 19.05, 1e-12);
  const ErrorStats s = error_stats(v);
  EXPECT_EQ(s.count, 20U);
  EXPECT_DOUBLE_EQ(s.median, 10.5);
  EXPECT_DOUBLE_EQ(s.max, 20.0);
  const ErrorStats none = error_stats({kNaN});
  EXPECT_EQ(none.count, 0U);
  EXPECT_TRUE(std::isnan(none.median));
}

PoseObservation observed(const std::string& model, double pos, double rot, double angle) {
  PoseObservation o;
  o.model = model;
  o.truth_pose = true;
  o.truth_angle = !std::isnan(angle);
  o.estimated = true;
  o.position_m = pos;
  o.rotation_deg = rot;
  o.angle_error_deg = angle;
  return o;
}

PoseObservation missed(const std::string& model, const std::string& reason) {
  PoseObservation o;
  o.model = model;
  o.truth_pose = true;
  o.reason = reason;
  return o;
}

TEST(ComputePoseMetrics, PerModelWithReasons) {
  std::vector<PoseObservation> obs{
      observed("box", 0.01, 1.0, kNaN),
      missed("door", "fitness too low: 0.21 < 0.25"),
      observed("door", 0.0, 2.0, 2.0),
      observed("box", 0.03, 3.0, kNaN),
      missed("door", "too few points: 12 after thinning to 0.010 m voxels, need 50"),
      missed("door", "fitness too low: 0.11 < 0.25"),
      observed("box", 0.02, 2.0, kNaN),
  };
  PoseObservation no_truth;  // neither pose nor angle: not counted
  no_truth.model = "window";
  obs.push_back(no_truth);

  const auto m = compute_pose_metrics(obs);
  ASSERT_EQ(m.size(), 2U);
  EXPECT_EQ(m[0].model, "box");
  EXPECT_EQ(m[0].frames, 3U);
  EXPECT_EQ(m[0].with_pose, 3U);
  EXPECT_EQ(m[0].without_pose, 0U);
  EXPECT_DOUBLE_EQ(m[0].position_m.median, 0.02);
  EXPECT_DOUBLE_EQ(m[0].rotation_deg.max, 3.0);
  EXPECT_NEAR(m[0].rotation_deg.p95, 2.9, 1e-12);
  EXPECT_EQ(m[0].angle_deg.count, 0U);

  EXPECT_EQ(m[1].model, "door");
  EXPECT_EQ(m[1].frames, 4U);
  EXPECT_EQ(m[1].with_pose, 1U);
  EXPECT_EQ(m[1].without_pose, 3U);
  ASSERT_EQ(m[1].reasons.size(), 2U);
  EXPECT_EQ(m[1].reasons[0], (std::pair<std::string, std::size_t>{"fitness too low", 2}));
  EXPECT_EQ(m[1].reasons[1], (std::pair<std::string, std::size_t>{"too few points", 1}));
  EXPECT_DOUBLE_EQ(m[1].angle_deg.median, 2.0);

  const std::string table = pose_metrics_table(m);
  EXPECT_THAT(table, HasSubstr("3 (fitness too low: 2, too few points: 1)"));
  // Box: position 1, 2, 3 cm and rotation 1, 2, 3 deg give the same row figures.
  const std::string box_row = table.substr(table.find("\nbox"), table.find("\ndoor") - table.find("\nbox"));
  const std::size_t first = box_row.find("2.00 / 2.90 / 3.00");
  ASSERT_NE(first, std::string::npos) << table;
  EXPECT_NE(box_row.find("2.00 / 2.90 / 3.00", first + 1), std::string::npos) << table;
}

TEST(ReasonKind, TextBeforeTheColon) {
  EXPECT_EQ(reason_kind("did not converge: last step 7 mm"), "did not converge");
  EXPECT_EQ(reason_kind("no reference recorded"), "no reference recorded");
  EXPECT_EQ(reason_kind(""), "no pose");
}

Eigen::Isometry3d turn(const Eigen::Vector3d& axis, double deg, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

TEST(ScorePose, LeastOverTheSymmetries) {
  PoseTruth truth;
  truth.W_T_O = turn(Eigen::Vector3d::UnitZ(), 30.0, {1.0, 2.0, 0.125});
  PoseEstimate est;
  // The box fitted the other way round (half turn about its z) and 2 deg further, 1 cm off.
  est.W_T_O = *truth.W_T_O * turn(Eigen::Vector3d::UnitZ(), 182.0);
  est.W_T_O.translation() += Eigen::Vector3d(0.01, 0.0, 0.0);
  est.fitness = 0.9;

  const PoseObservation plain = score_pose(truth, &est, "");
  EXPECT_NEAR(plain.rotation_deg, 178.0, 1e-6);  // without symmetries: nearly upside down

  const std::vector<Eigen::Isometry3d> sym{turn(Eigen::Vector3d::UnitX(), 180), turn(Eigen::Vector3d::UnitY(), 180),
                                           turn(Eigen::Vector3d::UnitZ(), 180)};
  const PoseObservation o = score_pose(truth, &est, "", sym);
  EXPECT_TRUE(o.estimated);
  EXPECT_NEAR(o.rotation_deg, 2.0, 1e-6);
  EXPECT_NEAR(o.position_m, 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(o.fitness, 0.9);
  EXPECT_TRUE(std::isnan(o.angle_error_deg));  // no angle in the truth

  truth.angle_deg = 31.0;
  est.angle_deg = 29.5;
  EXPECT_NEAR(score_pose(truth, &est, "", sym).angle_error_deg, 1.5, 1e-12);
  est.angle_deg = -179.0;  // 210 deg apart is a 150 deg turn
  EXPECT_NEAR(score_pose(truth, &est, "", sym).angle_error_deg, 150.0, 1e-9);

  const PoseObservation none = score_pose(truth, nullptr, "fitness too low: 0.1 < 0.5");
  EXPECT_FALSE(none.estimated);
  EXPECT_EQ(none.reason, "fitness too low: 0.1 < 0.5");
  EXPECT_TRUE(std::isnan(none.rotation_deg));
}

TEST(ModelSymmetries, BoxHasItsThreeHalfTurnsChairAndLeafNone) {
  synth::World world = synth::standard_world({"door", "box", "chair"}, 1);
  const auto box = synth::reference_model(world.object("box_401"));
  ASSERT_TRUE(box);
  const auto s = model_symmetries(box->points);
  ASSERT_EQ(s.size(), 3U);  // 0.40 x 0.30 x 0.25: no quarter turns
  for (const auto& S : s) {
    EXPECT_NEAR(rotation_angle_deg(S.linear(), Eigen::Matrix3d::Identity()), 180.0, 1e-9);
    EXPECT_NEAR(S.translation().norm(), 0.0, 1e-12);
  }
  EXPECT_TRUE(model_symmetries(synth::reference_model(world.object("chair_501"))->points).empty());
  EXPECT_TRUE(model_symmetries(synth::reference_model(world.object("door_101"))->points).empty());

  // A cube has 23 besides the identity.
  synth::Scene cube;
  synth::add_carton(cube, Eigen::Isometry3d::Identity(), {0.3, 0.3, 0.3});
  EXPECT_EQ(model_symmetries(synth::sample_surface(cube, 0.01)).size(), 23U);
  EXPECT_TRUE(model_symmetries({}).empty());
  EXPECT_THROW((void)model_symmetries(box->points, 0.0), Error);
}

TEST(SynthReferences, DoorLeafInOAndHingeSignMatchesTheTruthAngle) {
  synth::World world = synth::standard_world({"door"}, 1);
  for (const char* id : {"door_101", "door_102"}) {
    const synth::ObjectSetup& door = world.object(id);
    const auto model = synth::reference_model(door);
    ASSERT_TRUE(model) << id;
    const synth::DoorGeometry g{.hinge_left = door.hinge_left};
    EXPECT_TRUE(model->W_T_O.isApprox(synth::door_leaf_pose(door.W_T_F, 0.0, g))) << id;
    // Leaf and handles only: |x| within the leaf (0.80 m), y within the handles, below the head.
    const double side = door.hinge_left ? 1.0 : -1.0;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const auto& p : model->points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_NEAR(side > 0 ? lo.x() : -hi.x(), 0.0, 1e-4) << id;
    EXPECT_NEAR(side > 0 ? hi.x() : -lo.x(), 0.80, 1e-4) << id;
    EXPECT_GT(lo.y(), -0.12f) << id;
    EXPECT_LT(hi.y(), 0.08f) << id;
    EXPECT_NEAR(lo.z(), 0.01, 1e-4) << id;
    EXPECT_NEAR(hi.z(), 2.04, 1e-4) << id;
    EXPECT_GT(model->points.size(), 100000U) << id;  // both faces at 5 mm

    const auto hinge = synth::object_hinge(door);
    ASSERT_TRUE(hinge) << id;
    EXPECT_TRUE(hinge->point.isApprox(model->W_T_O.translation())) << id;
    for (double a : {10.0, 31.0, 88.0})
      EXPECT_NEAR(hinge_angle_deg(synth::door_leaf_pose(door.W_T_F, a, g), model->W_T_O, *hinge), a, 1e-9) << id;
  }
  EXPECT_FALSE(synth::object_hinge(synth::standard_world({"box"}, 1).object("box_401")));
}

TEST(SynthReferences, BoxAndChairInTheTruthFrame) {
  synth::World world = synth::standard_world({"box", "chair", "window"}, 1);
  const auto box = synth::reference_model(world.object("box_401"));
  ASSERT_TRUE(box);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const auto& p : box->points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(0.20f, 0.15f, 0.125f), 1e-3f));  // O at the centre
  EXPECT_TRUE(lo.isApprox(-hi, 1e-3f));
  EXPECT_NEAR(box->W_T_O.translation().z(), 0.125, 1e-12);  // resting on the floor
  const auto chair = synth::reference_model(world.object("chair_501"));
  ASSERT_TRUE(chair);
  EXPECT_TRUE(chair->W_T_O.isApprox(world.object("chair_501").W_T_F));
  EXPECT_FALSE(synth::reference_model(world.object("window_201")));
  EXPECT_THROW((void)synth::sample_surface(synth::Scene{}, 0.0), Error);
}

TEST(ReadPoseTruth, PoseAngleAndErrors) {
  evaltest::ScratchDir dir;
  const auto ok = dir.write("a.truth.yaml",
                            "object: door_101\nlabel: open_45\nangle: 41.5\n"
                            "pose: { xyz: [1.6, 4.16, 0], rpy: [0, 0, 41.5] }\n"
                            "sensor_pose: { xyz: [1, 2, 1.05], rpy: [-90, 0, -90] }\n");
  const PoseTruth t = read_pose_truth(ok);
  ASSERT_TRUE(t.W_T_O && t.angle_deg);
  EXPECT_DOUBLE_EQ(*t.angle_deg, 41.5);
  EXPECT_TRUE(t.W_T_O->isApprox(pose_from_xyz_rpy_deg({1.6, 4.16, 0}, {0, 0, 41.5})));
  ASSERT_TRUE(t.W_T_S);
  EXPECT_TRUE(t.W_T_S->isApprox(pose_from_xyz_rpy_deg({1, 2, 1.05}, {-90, 0, -90})));
  EXPECT_TRUE(read_pose_truth(dir / "missing.truth.yaml").empty());
  EXPECT_TRUE(read_pose_truth(dir.write("b.truth.yaml", "label: present\n")).empty());
  EXPECT_EQ(truth_sidecar_of("x/r1_000001.pcd"), std::filesystem::path("x/r1_000001.truth.yaml"));

  const auto bad = dir.write("c.truth.yaml", "label: open\npose: { xyz: [1, 2], rpy: [0, 0, 0] }\n");
  try {
    (void)read_pose_truth(bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.truth.yaml:2"));
    EXPECT_THAT(e.what(), HasSubstr("xyz"));
  }
  const auto bad_angle = dir.write("d.truth.yaml", "angle: wide\n");
  EXPECT_THROW((void)read_pose_truth(bad_angle), Error);
  const auto bad_key = dir.write("e.truth.yaml", "pose: { xyz: [1, 2, 3], rpy: [0, 0, 0], q: 1 }\n");
  EXPECT_THROW((void)read_pose_truth(bad_key), Error);
}

}  // namespace
}  // namespace cbostm
