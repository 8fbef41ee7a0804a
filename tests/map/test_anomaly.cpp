// The anomaly detector on its own: observations in, alert events out, with explicit times.
#include <cbostm/map/anomaly.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

namespace {

using cbostm::AlertEvent;
using cbostm::AnomalyDetector;
using cbostm::AnomalyKind;
using cbostm::ObjectObservation;

const char* kSite = R"(objects:
  - id: ext
    model: extinguisher
    area: { center: [0, 0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
    on_reject: obstructed
    expect: { state: present, position_tolerance: 0.10, rotation_tolerance: 10, confirm: 2 }
  - id: door
    model: door
    area: { center: [0, 3, 1], size: [1, 1, 2] }
    grid: [7, 5, 10]
    labels: [closed, open_45, open_90]
    states: { open_45: open, open_90: open }
    expect: { state: closed, during: ["20:00-07:00"], confirm: 3 }
  - id: shelf
    model: shelf
    area: { center: [0, 6, 1], size: [1, 1, 2] }
    grid: [7, 5, 10]
    labels: [full, empty]
  - id: gate
    model: door
    area: { center: [0, 9, 1], size: [1, 1, 2] }
    grid: [7, 5, 10]
    labels: [closed, open]
    hinge: { point: [0.5, 9, 0], axis: [0, 0, 1] }
    expect: { state: [closed, open], position_tolerance: 0.10, rotation_tolerance: 10, confirm: 2 }
)";

// Midnight UTC of 2026-01-05.
constexpr double kDay = 1767571200.0;
double at(int hour, int minute = 0) { return kDay + 3600.0 * hour + 60.0 * minute; }

class Anomaly : public ::testing::Test {
 protected:
  Anomaly() : site_(load()), detector_(site_, cbostm::LocalClock{0}) {}
  cbostm::Site load() { return cbostm::load_site(dir_.write("site.yaml", kSite)); }

  std::vector<AlertEvent> see(const std::string& object, const std::string& label, double stamp,
                              std::optional<Eigen::Isometry3d> pose = std::nullopt,
                              std::optional<Eigen::Isometry3d> expected = std::nullopt) {
    ObjectObservation o;
    o.id = ++next_id_;
    o.object_id = object;
    o.stamp = stamp;
    o.robot = "r1";
    o.label = label;
    o.state = site_.object(object).state_of(label);
    o.W_T_O = pose;
    o.expected_W_T_O = expected;
    return detector_.observe(o);
  }

  cbostm::test::TempDir dir_;
  cbostm::Site site_;
  AnomalyDetector detector_;
  std::int64_t next_id_ = 0;
};

TEST_F(Anomaly, RaisedOnceAfterConfirmAndClearedOnceWhenBackInOrder) {
  EXPECT_TRUE(see("ext", "present", at(10)).empty());
  EXPECT_TRUE(see("ext", "missing", at(11)).empty());  // one observation is not enough
  const auto raised = see("ext", "missing", at(12));
  ASSERT_EQ(raised.size(), 1u);
  EXPECT_EQ(raised[0].type, AlertEvent::Type::raised);
  EXPECT_EQ(raised[0].kind, AnomalyKind::missing);
  EXPECT_EQ(raised[0].stamp, at(12));
  EXPECT_EQ(raised[0].evidence, (std::vector<std::int64_t>{2, 3}));
  for (int h = 13; h < 16; ++h) EXPECT_TRUE(see("ext", "missing", at(h)).empty()) << "raised once, stays open";
  EXPECT_TRUE(see("ext", "present", at(16)).empty());
  const auto cleared = see("ext", "present", at(17));
  ASSERT_EQ(cleared.size(), 1u);
  EXPECT_EQ(cleared[0].type, AlertEvent::Type::cleared);
  EXPECT_EQ(cleared[0].kind, AnomalyKind::missing);
  EXPECT_EQ(cleared[0].evidence, (std::vector<std::int64_t>{7, 8}));
  EXPECT_TRUE(see("ext", "present", at(18)).empty());
}

TEST_F(Anomaly, OneNoisyFrameDoesNotFlap) {
  EXPECT_TRUE(see("ext", "missing", at(1)).empty());
  EXPECT_TRUE(see("ext", "present", at(2)).empty());
  EXPECT_TRUE(see("ext", "missing", at(3)).empty());
  EXPECT_TRUE(see("ext", "present", at(4)).empty());
  ASSERT_EQ(see("ext", "missing", at(5)).size(), 0u);
  ASSERT_EQ(see("ext", "missing", at(6)).size(), 1u);
  // Open now: a single good frame between bad ones does not clear it.
  EXPECT_TRUE(see("ext", "present", at(7)).empty());
  EXPECT_TRUE(see("ext", "missing", at(8)).empty());
  EXPECT_TRUE(see("ext", "present", at(9)).empty());
  EXPECT_TRUE(detector_.track("ext").of(AnomalyKind::missing).open);
}

TEST_F(Anomaly, ObstructedAndUnknownAreTheirOwnKinds) {
  (void)see("ext", "obstructed", at(1));
  const auto e = see("ext", "obstructed", at(2));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].kind, AnomalyKind::obstructed);
  (void)see("door", "unknown", at(12));
  (void)see("door", "unknown", at(13));
  const auto u = see("door", "unknown", at(14));
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].kind, AnomalyKind::unknown);
  EXPECT_EQ(to_string(u[0].kind), std::string("unknown"));
}

TEST_F(Anomaly, UnexpectedStateOnlyInsideTheWindowWhichCrossesMidnight) {
  for (int h = 9; h < 19; ++h) EXPECT_TRUE(see("door", "open_45", at(h)).empty()) << "open by day is fine";
  EXPECT_TRUE(see("door", "open_45", at(23, 50)).empty());
  EXPECT_TRUE(see("door", "open_90", at(24, 10)).empty());  // after midnight, still in the window
  const auto raised = see("door", "open_45", at(24 + 2));
  ASSERT_EQ(raised.size(), 1u);
  EXPECT_EQ(raised[0].kind, AnomalyKind::unexpected_state);
  EXPECT_EQ(raised[0].state, "open");
  EXPECT_NE(raised[0].detail.find("expected closed during 20:00-07:00"), std::string::npos) << raised[0].detail;
  // The window ends at 07:00: the door still open, but now allowed, and that clears the alert.
  EXPECT_TRUE(see("door", "open_45", at(24 + 6, 59)).empty());  // 06:59 still inside
  EXPECT_TRUE(see("door", "open_45", at(24 + 7)).empty());
  EXPECT_TRUE(see("door", "open_45", at(24 + 8)).empty());
  const auto cleared = see("door", "open_45", at(24 + 9));
  ASSERT_EQ(cleared.size(), 1u);
  EXPECT_EQ(cleared[0].type, AlertEvent::Type::cleared);
}

TEST_F(Anomaly, LocalTimeFromAnExplicitOffset) {
  const cbostm::LocalClock utc{0}, paris{60}, newyork{-300};
  EXPECT_EQ(utc.minute_of_day(at(19, 30)), 19 * 60 + 30);
  EXPECT_EQ(paris.minute_of_day(at(19, 30)), 20 * 60 + 30);
  EXPECT_EQ(newyork.minute_of_day(at(2)), 21 * 60);  // the day before, local time
  EXPECT_EQ(utc.minute_of_day(at(23, 59) + 59.9), 23 * 60 + 59);
  // 19:30 UTC is inside 20:00-07:00 in Paris but not in London.
  AnomalyDetector in_paris(site_, paris);
  ObjectObservation o{1, "door", at(19, 30), "r1", "open_90", "open", std::nullopt, std::nullopt};
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(in_paris.observe(o).empty());
  EXPECT_EQ(in_paris.observe(o).size(), 1u);
}

TEST_F(Anomaly, MovedAndRotatedAgainstTheFirstPoseSeenInOrder) {
  const Eigen::Isometry3d home = cbostm::pose_from_xyz_rpy_deg({1, 2, 0.8}, {0, 0, 30});
  EXPECT_TRUE(see("ext", "present", at(1), home).empty());
  ASSERT_TRUE(detector_.track("ext").reference.has_value());
  const Eigen::Isometry3d nudged = cbostm::pose_from_xyz_rpy_deg({1.05, 2, 0.8}, {0, 0, 35});
  EXPECT_TRUE(see("ext", "present", at(2), nudged).empty());
  EXPECT_TRUE(see("ext", "present", at(3), nudged).empty()) << "within both tolerances";
  const Eigen::Isometry3d moved = cbostm::pose_from_xyz_rpy_deg({1.3, 2, 0.8}, {0, 0, 30});
  EXPECT_TRUE(see("ext", "present", at(4), moved).empty());
  EXPECT_TRUE(see("ext", "present", at(5)).empty()) << "no pose: neither confirms nor refutes";
  const auto m = see("ext", "present", at(6), moved);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].kind, AnomalyKind::moved);
  const Eigen::Isometry3d turned = cbostm::pose_from_xyz_rpy_deg({1.3, 2, 0.8}, {0, 0, 50});
  EXPECT_TRUE(see("ext", "present", at(7), turned).empty());
  const auto r = see("ext", "present", at(8), turned);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].kind, AnomalyKind::rotated);
  EXPECT_NE(r[0].detail.find("turned 20.0 deg"), std::string::npos) << r[0].detail;
  (void)see("ext", "present", at(9), home);
  const auto back = see("ext", "present", at(10), home);
  ASSERT_EQ(back.size(), 2u);  // moved and rotated both cleared
  EXPECT_EQ(back[0].type, AlertEvent::Type::cleared);
  EXPECT_EQ(back[1].type, AlertEvent::Type::cleared);
}

TEST_F(Anomaly, TheReferencesPoseIsWhereTheObjectBelongs) {
  // The first pose seen is already off: against the reference's W_T_O it is moved from the start.
  const Eigen::Isometry3d belongs = cbostm::pose_from_xyz_rpy_deg({1, 2, 0.8}, {0, 0, 0});
  const Eigen::Isometry3d off = cbostm::pose_from_xyz_rpy_deg({1.25, 2, 0.8}, {0, 0, 0});
  EXPECT_TRUE(see("ext", "present", at(1), off, belongs).empty());
  const auto m = see("ext", "present", at(2), off, belongs);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].kind, AnomalyKind::moved);
  EXPECT_NE(m[0].detail.find("moved 0.250 m"), std::string::npos) << m[0].detail;
  ASSERT_TRUE(detector_.track("ext").reference.has_value());
  EXPECT_TRUE(detector_.track("ext").reference->isApprox(belongs));
  // Re-recorded where it stands now: the new reference's pose clears it.
  (void)see("ext", "present", at(3), off, off);
  EXPECT_EQ(see("ext", "present", at(4), off, off).size(), 1u);
}

TEST_F(Anomaly, AHingedObjectsPoseIsItsOpeningNotAMove) {
  const Eigen::Isometry3d closed = cbostm::pose_from_xyz_rpy_deg({0.5, 9, 0}, {0, 0, 0});
  const Eigen::Isometry3d open = cbostm::pose_from_xyz_rpy_deg({0.5, 9, 0}, {0, 0, 80});
  for (int h = 1; h < 6; ++h) EXPECT_TRUE(see("gate", h < 2 ? "closed" : "open", at(h), h < 2 ? closed : open, closed).empty());
  EXPECT_FALSE(detector_.track("gate").reference.has_value());
}

TEST_F(Anomaly, WithoutExpectationOnlyMissingObstructedAndUnknownAlert) {
  for (int h = 0; h < 5; ++h) EXPECT_TRUE(see("shelf", h % 2 ? "full" : "empty", at(h)).empty());
  (void)see("shelf", "unknown", at(6));
  EXPECT_EQ(see("shelf", "unknown", at(7)).size(), 1u);  // default confirm 2
}

TEST_F(Anomaly, TracksSurviveARestart) {
  (void)see("ext", "missing", at(1));
  AnomalyDetector restarted(site_, cbostm::LocalClock{0});
  restarted.restore("ext", detector_.track("ext"));
  ObjectObservation o{99, "ext", at(2), "r2", "missing", "missing", std::nullopt, std::nullopt};
  const auto e = restarted.observe(o);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].evidence, (std::vector<std::int64_t>{1, 99}));
  EXPECT_EQ(e[0].robot, "r2");
}

TEST_F(Anomaly, UnknownObjectsAndKindNamesAreErrors) {
  ObjectObservation o{1, "nope", at(1), "r1", "present", "present", std::nullopt, std::nullopt};
  EXPECT_THROW((void)detector_.observe(o), cbostm::Error);
  EXPECT_EQ(cbostm::anomaly_kind_from_string("unexpected_state"), AnomalyKind::unexpected_state);
  EXPECT_THROW((void)cbostm::anomaly_kind_from_string("gone"), cbostm::Error);
}

}  // namespace
