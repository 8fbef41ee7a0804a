// Registration to the static surroundings (issue 16): a frame rendered with a known mount error
// gets it back; a bare wall corrects only what a wall can tell; a frame that does not show the
// static part falls back to the believed pose and says why; a robot's mount error is estimated
// over its frames and an outlier frame is left out.
#include <cbostm/core/error.hpp>
#include <cbostm/pose/static_registration.hpp>
#include <cbostm/synth/world.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace cbostm {
namespace {

double degrees(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi; }

Eigen::Isometry3d turned(double roll_deg, double pitch_deg, double yaw_deg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double k = std::numbers::pi / 180.0;
  T.linear() = (Eigen::AngleAxisd(yaw_deg * k, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_deg * k, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_deg * k, Eigen::Vector3d::UnitX()))
                  .toRotationMatrix();
  T.translation() = t;
  return T;
}

// The building without pose noise, so that every frame's believed pose is its true one unless a
// test moves the mount. The full 640x480 sensor: at 320x240 the fit took a 1.1 deg pitch for a
// 5.5 cm lift (measured while writing this test), which a robot's own camera does not do.
struct QuietBuilding {
  synth::World world = synth::standard_world({"door"}, 1, 7, synth::PoseNoise{0, 0, 0, 0, 0, 0});
  synth::FrameRequest request(const std::string& label, std::uint64_t seed) const {
    synth::FrameRequest req;
    req.object = "door_101";
    req.label = label;
    req.seed = seed;
    req.person_probability = 0.0;
    req.clutter_probability = 0.0;
    return req;
  }
  StaticReference reference() const {
    StaticReferenceBuilder builder(world.object("door_101").area);
    std::uint64_t seed = 1;
    for (const char* label : {"closed", "open_22.5", "open_45", "open_67.5", "open_90"})
      for (int i = 0; i < 2; ++i) {
        const synth::SynthFrame f = synth::render_object_frame(world, request(label, seed++));
        builder.add(f.frame, f.frame.W_T_S);
      }
    return builder.build();
  }
};

TEST(StaticRegistration, AFrameFromAMisalignedMountIsPutBackWhereItWas) {
  const QuietBuilding b;
  const StaticReference ref = b.reference();
  ASSERT_FALSE(ref.empty());
  EXPECT_EQ(ref.frames, 10u);
  const StaticRegistration registration(b.world.object("door_101").area, ref);

  // The camera tipped 1.5 deg down, rolled 1 deg and 2 cm off: what a knocked bracket does.
  synth::FrameRequest req = b.request("open_45", 99);
  const Eigen::Isometry3d knocked = b.world.robot("r1").R_T_S_true * turned(1.0, 1.5, 0.5, {0.02, -0.01, 0.01});
  req.R_T_S_true = knocked;
  const synth::SynthFrame f = synth::render_object_frame(b.world, req);
  const Eigen::Isometry3d& truth = f.truth.sensor_pose;
  ASSERT_GT(degrees(f.frame.W_T_S.linear().transpose() * truth.linear()), 1.5);

  const FrameRegistration r = registration.register_frame(f.frame, f.frame.W_T_S);
  ASSERT_TRUE(r.applied) << r.reason;
  EXPECT_GT(r.fitness, 0.6);
  EXPECT_LT((r.W_T_S.translation() - truth.translation()).norm(), 0.01);
  EXPECT_LT(degrees(r.W_T_S.linear().transpose() * truth.linear()), 0.3);
  // The same correction seen in the sensor frame.
  EXPECT_TRUE((f.frame.W_T_S * r.mount_correction).isApprox(r.W_T_S, 1e-9));
}

TEST(StaticRegistration, AFrameThatDoesNotShowTheStaticPartKeepsItsPoseAndSaysWhy) {
  const QuietBuilding b;
  const StaticRegistration registration(b.world.object("door_101").area, b.reference());
  synth::SynthFrame f = synth::render_object_frame(b.world, b.request("closed", 5));
  // Everything but a sliver of the image returned nothing (a lens covered, a black sheet).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < f.frame.points.size(); ++i)
    if (i % f.frame.width > 20) f.frame.points[i] = Eigen::Vector3f(nan, nan, nan);
  const FrameRegistration r = registration.register_frame(f.frame, f.frame.W_T_S);
  EXPECT_FALSE(r.applied);
  EXPECT_NE(r.reason.find("static part barely seen"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.W_T_S.isApprox(f.frame.W_T_S, 0.0));

  const StaticRegistration none(b.world.object("door_101").area, StaticReference{});
  EXPECT_EQ(none.register_frame(f.frame, f.frame.W_T_S).reason, "no static reference recorded");
}

// A wall x = 2 m (normal along x) seen from the origin, as points on a 1 cm grid.
std::vector<Eigen::Vector3f> wall_points(const Eigen::Isometry3d& W_T_S) {
  std::vector<Eigen::Vector3f> points;
  const Eigen::Isometry3d S_T_W = W_T_S.inverse();
  for (double y = -1.0; y <= 1.0; y += 0.01)
    for (double z = -0.5; z <= 1.5; z += 0.01) points.push_back((S_T_W * Eigen::Vector3d(2.0, y, z)).cast<float>());
  return points;
}

TEST(StaticRegistration, ABareWallCorrectsOnlyWhatAWallCanTell) {
  AreaBox area;
  area.center = {2.0, 0.0, 0.5};
  area.size = {0.4, 0.6, 0.6};
  RegistrationOptions options;
  options.voxel = 0.03;
  std::vector<Eigen::Vector3f> points_W = wall_points(Eigen::Isometry3d::Identity());
  StaticReference ref;
  for (const auto& p : points_W)
    if (std::abs(p.y()) > 0.4 || std::abs(p.z() - 0.5) > 0.4) {  // the wall around the area
      ref.points.push_back(p);
      ref.normals.push_back(Eigen::Vector3f(-1, 0, 0));
    }
  const StaticRegistration registration(area, ref, options);
  // The robot believes it is 4 cm further from the wall and 5 cm to the side than it is.
  const Eigen::Isometry3d believed = turned(0, 0, 0, {-0.04, 0.05, 0.0});
  const std::vector<Eigen::Vector3f> seen = wall_points(Eigen::Isometry3d::Identity());  // truth = identity
  const FrameRegistration r = registration.register_frame(FrameView(seen), believed);
  ASSERT_TRUE(r.applied) << r.reason;
  EXPECT_NEAR(r.W_T_S.translation().x(), 0.0, 0.003);   // the wall tells the distance
  EXPECT_NEAR(r.W_T_S.translation().y(), 0.05, 0.005);  // not where along it: the believed stays
  EXPECT_LT(r.fixed_directions, 6);
  EXPECT_GE(r.fixed_directions, 3);

  RegistrationOptions broken;
  broken.voxel = 0.0;
  try {
    StaticReferenceBuilder bad(area, broken);
    FAIL() << "a voxel of 0 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("registration: voxel must be > 0"), std::string::npos) << e.what();
  }
}

TEST(StaticRegistration, AMountErrorIsLearntOverFramesAndAnOutlierIsLeftOut) {
  RegistrationOptions options;
  MountBiasEstimator estimator(options, 1000.0, 5);
  const Eigen::Isometry3d mount = turned(0.8, -1.2, 0.0, {0.0, 0.0, 0.015});
  const Eigen::Isometry3d W_T_S = turned(-90, 0, -90, {1.0, 2.0, 1.05});  // looking along x
  FrameRegistration r;
  r.applied = true;
  r.mount_correction = mount;
  r.information = Information6d::Identity() * 1e7;  // every direction seen well
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(estimator.add(r, W_T_S));
  const MountPrior p = estimator.prior();
  EXPECT_EQ(p.frames, 20u);
  EXPECT_LT((p.mount.translation() - mount.translation()).norm(), 0.002);
  EXPECT_LT(degrees(p.mount.linear().transpose() * mount.linear()), 0.05);

  FrameRegistration wild = r;
  wild.mount_correction = turned(0, 4.0, 0, {0.0, 0.1, 0.0});
  EXPECT_FALSE(estimator.add(wild, W_T_S));
  FrameRegistration uncorrected;
  EXPECT_FALSE(estimator.add(uncorrected, W_T_S));
  EXPECT_EQ(estimator.frames(), 20u);
}

}  // namespace
}  // namespace cbostm
