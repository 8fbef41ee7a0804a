// The patrol with poses: a free-standing cabinet whose templates keep a reference cloud is pushed
// aside and turned, then put back. 640x480 frames with depth noise, made in code; the patrol must
// raise `moved` and `rotated` once each after `confirm` frames, and clear each once when it is back.
#include <cbostm/io/frame_io.hpp>
#include <cbostm/pose/object_pose.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/map/patrol_runner.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/match/recorder.hpp>

#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using cbostm::AlertEvent;
using cbostm::AnomalyKind;

const char* kSite = R"(robots:
  r1: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }
objects:
  - id: cabinet_1
    model: cabinet
    area: { center: [3.0, 0.0, 0.55], size: [1.2, 1.2, 1.0] }
    grid: [7, 5, 10]
    labels: [present, missing]
    expect: { state: present, position_tolerance: 0.10, rotation_tolerance: 10, confirm: 2 }
)";

constexpr double kStart = 1767614400.0;  // 2026-01-05T12:00:00Z
const Eigen::Vector3d kHome(3.0, 0.0, 0.35);  // the cabinet's centre (0.5 x 0.3 x 0.7 m) on the floor

// The frame of a robot stopped in front of the cabinet, the cabinet at `centre` turned by `yaw_deg`
// about the vertical (or gone). render_boxes draws axis-aligned boxes only, so the scene is drawn in
// the cabinet's own axes Q (the floor is the same there) and the frame gets the true W_T_S.
cbostm::Frame stop_frame(bool present, const Eigen::Vector3d& centre, double yaw_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> cm(0.0, 0.01);
  const Eigen::Isometry3d W_T_S =
      cbostm::test::look_at({0.6 + cm(rng), 0.3 + cm(rng), 1.2}, {3.0, 0.0 + cm(rng), 0.4});
  const Eigen::Isometry3d W_T_Q = cbostm::pose_from_xyz_rpy_deg(centre, {0, 0, yaw_deg});
  std::vector<cbostm::test::Box> boxes = {{{-30, -30, -centre.z() - 0.1}, {30, 30, -centre.z()}}};
  if (present) boxes.push_back({{-0.25, -0.15, -0.35}, {0.25, 0.15, 0.35}});
  cbostm::Frame f = cbostm::test::render_boxes(boxes, W_T_Q.inverse() * W_T_S, cbostm::test::Camera{}, seed);
  f.W_T_S = W_T_S;
  return f;
}

// Templates as `cboscan record --reference` keeps them: the present ones with their area's points as
// a reference cloud whose object frame is the area's frame.
void record(const cbostm::ObjectSpec& spec, const std::filesystem::path& dir) {
  const cbostm::TemplateStore store(dir);
  for (int i = 0; i < 3; ++i)
    for (const bool present : {true, false}) {
      const cbostm::Frame f = stop_frame(present, kHome, 0.0, 100 + 2 * i + (present ? 0 : 1));
      cbostm::Template t =
          cbostm::record_template(f, f.W_T_S, spec, present ? "present" : "missing", "r1", "2026-01-05T11:00:00Z");
      const auto file = store.path_for(t);
      if (present) {
        t.reference = std::filesystem::path(file).replace_extension(".reference.pcd");
        cbostm::write_reference_cloud(t.reference, cbostm::crop_to_area(f.points, f.W_T_S, spec.area),
                                      spec.area.W_T_A());
      }
      cbostm::write_template_file(file, t);
    }
}

TEST(PatrolPose, MovedAndRotatedAreRaisedOnceAndClearedOnceWhenTheObjectIsBack) {
  cbostm::test::TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  const cbostm::ObjectSpec& spec = site.object("cabinet_1");
  record(spec, dir / "templates");
  cbostm::TemplateStore store(dir / "templates", cbostm::TemplateStore::OnBadFile::skip);
  cbostm::SemanticMap map(dir / "map.db");
  cbostm::PatrolRunner runner(site, store, map, {"r1", cbostm::LocalClock{0}});

  // Pushed 0.20 m aside and turned 25 deg, both beyond the tolerances (0.10 m, 10 deg).
  const Eigen::Vector3d shifted = kHome + Eigen::Vector3d(0.0, 0.20, 0.0);
  const Eigen::Isometry3d motion = cbostm::pose_from_xyz_rpy_deg(shifted, {0, 0, 25}) *
                                   Eigen::Isometry3d(Eigen::Translation3d(-kHome));
  const std::vector<bool> away = {false, false, true, true, true, false, true, false, false, false};
  std::vector<std::vector<AlertEvent>> events;
  for (std::size_t i = 0; i < away.size(); ++i) {
    const auto path = dir / ("frames/r1_" + std::to_string(i) + ".pcd");
    std::filesystem::create_directories(path.parent_path());
    cbostm::write_pcd(path, away[i] ? stop_frame(true, shifted, 25.0, i + 1) : stop_frame(true, kHome, 0.0, i + 1));
    cbostm::PatrolFrameInfo info;
    info.path = path;
    info.stamp = kStart + 600.0 * static_cast<double>(i);
    const cbostm::PatrolOutcome out = runner.process(info);
    ASSERT_EQ(out.status, cbostm::PatrolOutcome::Status::processed) << out.reason;
    EXPECT_TRUE(out.no_pose.empty()) << i << ": " << out.no_pose.front();
    events.push_back(out.events);
  }

  // Raised at the second frame away (after confirm: 2), cleared at the second frame back; the single
  // frame back (5) and the single frame away (6) in between change nothing.
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (i == 3 || i == 8) continue;
    EXPECT_TRUE(events[i].empty()) << "frame " << i << ": " << events[i].size() << " events";
  }
  ASSERT_EQ(events[3].size(), 2u);
  EXPECT_EQ(events[3][0].type, AlertEvent::Type::raised);
  EXPECT_EQ(events[3][0].kind, AnomalyKind::moved);
  EXPECT_NE(events[3][0].detail.find("(tolerance 0.100 m)"), std::string::npos) << events[3][0].detail;
  EXPECT_EQ(events[3][1].kind, AnomalyKind::rotated);
  EXPECT_NE(events[3][1].detail.find("(tolerance 10.0 deg)"), std::string::npos) << events[3][1].detail;
  EXPECT_EQ(events[3][0].evidence.size(), 2u);
  ASSERT_EQ(events[8].size(), 2u);
  EXPECT_EQ(events[8][0].type, AlertEvent::Type::cleared);
  EXPECT_EQ(events[8][0].kind, AnomalyKind::moved);
  EXPECT_EQ(events[8][1].type, AlertEvent::Type::cleared);
  EXPECT_EQ(events[8][1].kind, AnomalyKind::rotated);

  // The poses are in the map: at home the area's frame (the references' W_T_O), away that frame moved.
  const auto history = map.history("cabinet_1");
  ASSERT_EQ(history.size(), away.size());
  for (std::size_t i = 0; i < history.size(); ++i) {
    ASSERT_TRUE(history[i].pose.has_value()) << i;
    const Eigen::Isometry3d truth = away[i] ? motion * spec.area.W_T_A() : spec.area.W_T_A();
    const Eigen::Isometry3d& est = history[i].pose->W_T_O;
    EXPECT_LT((est.translation() - truth.translation()).norm(), 0.03) << i;
    EXPECT_LT(cbostm::rotation_angle_deg(est.linear(), truth.linear()), 2.0) << i;
  }
  const auto alerts = map.alerts();
  ASSERT_EQ(alerts.size(), 2u);
  for (const auto& a : alerts) EXPECT_TRUE(a.cleared.has_value()) << a.kind;
  // Gone: no reference of a label with its state, so no pose (and no complaint about it).
  const auto gone = dir / "frames/r1_gone.pcd";
  cbostm::write_pcd(gone, stop_frame(false, kHome, 0.0, 99));
  cbostm::PatrolFrameInfo info;
  info.path = gone;
  info.stamp = kStart + 600.0 * static_cast<double>(away.size());
  const cbostm::PatrolOutcome out = runner.process(info);
  ASSERT_EQ(out.status, cbostm::PatrolOutcome::Status::processed) << out.reason;
  EXPECT_TRUE(out.no_pose.empty());
  const auto last = map.history("cabinet_1", 1);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].label, "missing");
  EXPECT_FALSE(last[0].pose.has_value());

  const auto track = runner.detector().track("cabinet_1");
  ASSERT_TRUE(track.reference.has_value());
  EXPECT_LT((track.reference->translation() - spec.area.W_T_A().translation()).norm(), 1e-6);
}

}  // namespace
