// The simulator's reference models carry outward normals, and `write_dataset` writes them into
// references/<object>.pcd so that a pose reference read back has outward_normals set.
// Oracle: the renderer's own ray caster. From 2 mm out along a sample's normal, a ray back along
// -normal must hit the scene about 2 mm away: that holds only if the normal points out of the
// solid (a ray starting inside a solid does not hit it). That hidden samples are left out is
// checked by count only (the chair).
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/pose/pose_reference.hpp>
#include <cbostm/synth/dataset.hpp>
#include <cbostm/synth/objects.hpp>
#include <cbostm/synth/reference_models.hpp>
#include <cbostm/synth/scene.hpp>
#include <cbostm/synth/world.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace cbostm::synth {
namespace {

constexpr double kOut = 0.002;  // [m]

// Samples of `s` (in the scene's world frame) whose normal does not pass the ray test.
std::size_t failing_normals(const Scene& scene, const SurfaceSamples& s) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d n = s.normals[i].cast<double>();
    const Eigen::Vector3d from = s.points[i].cast<double>() + kOut * n;
    const auto hit = cast_ray(scene, from, -n, 2 * kOut);
    if (!hit || std::abs(hit->t - kOut) > 5e-4 || std::abs(n.norm() - 1.0) > 1e-5) ++bad;
  }
  return bad;
}

TEST(ReferenceNormals, EverySampleOfBoxChairAndDoorLeafFacesOut) {
  Scene box;
  add_carton(box, Eigen::Isometry3d::Identity(), {0.40, 0.30, 0.25});
  Scene chair;
  add_chair(chair, Eigen::Isometry3d::Identity());
  Scene door;  // leaf, handles, frame and architrave: contacts between boxes and rods
  add_door(door, Eigen::Isometry3d::Identity(), 30.0);
  for (const Scene* s : {&box, &chair, &door}) {
    const SurfaceSamples samples = sample_surface_with_normals(*s, 0.01);
    ASSERT_EQ(samples.normals.size(), samples.points.size());
    ASSERT_GT(samples.points.size(), 1000u);
    EXPECT_EQ(failing_normals(*s, samples), 0u) << samples.points.size() << " samples";
  }
  // The chair's legs meet the seat: their top caps and the seat under them are not surface.
  std::size_t all = 0;
  for (const Primitive& p : chair.primitives()) {
    Scene one;
    if (p.shape == Shape::box) one.add_box(p.W_T_P, 2.0 * p.half, p.material);
    if (p.shape == Shape::cylinder) one.add_cylinder(p.W_T_P, p.half.x(), 2.0 * p.half.z(), p.material);
    all += sample_surface(one, 0.01).size();
  }
  EXPECT_LT(sample_surface(chair, 0.01).size(), all);
}

TEST(ReferenceNormals, ModelsOfTheStandardWorldHaveUnitOutwardNormalsInO) {
  const World world = standard_world({"door", "box", "chair"}, 1);
  for (const char* id : {"box_401", "chair_501", "door_101", "door_102"}) {
    const auto model = reference_model(world.object(id), 0.01);
    ASSERT_TRUE(model) << id;
    ASSERT_EQ(model->normals.size(), model->points.size()) << id;
    // Outward in O: placed in the world, each sample's normal passes the ray test in the scene
    // of the object at that pose (a door 30 deg open, so that the leaf's edge clears the jamb).
    Scene scene;
    const ObjectSetup& o = world.object(id);
    Eigen::Isometry3d W_T_O = model->W_T_O;
    if (o.model == Model::box) add_carton(scene, W_T_O, {0.40, 0.30, 0.25});
    if (o.model == Model::chair) add_chair(scene, W_T_O);
    if (o.model == Model::door) {
      const DoorGeometry g{.hinge_left = o.hinge_left};
      add_door(scene, o.W_T_F, 30.0, g);
      W_T_O = door_leaf_pose(o.W_T_F, 30.0, g);
    }
    SurfaceSamples in_W;
    for (std::size_t i = 0; i < model->points.size(); ++i) {
      in_W.points.push_back((W_T_O * model->points[i].cast<double>()).cast<float>());
      in_W.normals.push_back((W_T_O.linear() * model->normals[i].cast<double>()).cast<float>());
    }
    EXPECT_EQ(failing_normals(scene, in_W), 0u) << id;
  }
}

TEST(ReferenceNormals, WrittenReferencesCarryThemAndReadAsOutward) {
  const test::TempDir tmp;
  DatasetOptions o;
  o.out = tmp / "ds";
  o.train = 0;
  o.test = 0;
  o.scenes = {"box", "chair"};
  o.robots = 1;
  (void)write_dataset(o);
  const World world = standard_world(o.scenes, o.robots, o.seed, o.noise);
  for (const char* id : {"box_401", "chair_501"}) {
    const auto model = reference_model(world.object(id));
    ASSERT_TRUE(model);
    const Frame f = read_frame(o.out / "references" / (std::string(id) + ".pcd"));
    ASSERT_EQ(f.normals.size(), model->normals.size()) << id;
    EXPECT_EQ(std::memcmp(f.normals.data(), model->normals.data(), f.normals.size() * sizeof(Eigen::Vector3f)), 0);
    const PoseReference ref = reference_from_cloud(f, f.W_T_S);
    EXPECT_TRUE(ref.outward_normals) << id;
    EXPECT_EQ(ref.normals.size(), ref.points.size()) << id;
    EXPECT_EQ(ref.points.size(), f.points.size()) << id;
  }
}

TEST(ReferenceNormals, CloudWithoutNormalsOrWithUnusableOnes) {
  Frame f;
  for (int i = 0; i < 12; ++i) f.points.emplace_back(0.01f * i, 0.0f, 0.0f);
  f.width = 12;
  const PoseReference plain = reference_from_cloud(f, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(plain.outward_normals);
  EXPECT_TRUE(plain.normals.empty());

  f.normals.assign(12, Eigen::Vector3f(0.0f, 0.0f, 2.0f));
  f.normals[3] = Eigen::Vector3f::Zero();
  f.normals[4] = Eigen::Vector3f(NAN, 0.0f, 1.0f);
  const PoseReference with = reference_from_cloud(f, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(with.outward_normals);
  ASSERT_EQ(with.points.size(), 10u);  // the points with a zero or NaN normal leave with it
  ASSERT_EQ(with.normals.size(), 10u);
  EXPECT_EQ(with.points[3], f.points[5]);
  EXPECT_TRUE(with.normals[0].isApprox(Eigen::Vector3f::UnitZ()));  // made unit

  f.normals.pop_back();
  EXPECT_THROW((void)reference_from_cloud(f, Eigen::Isometry3d::Identity()), Error);
}

}  // namespace
}  // namespace cbostm::synth
