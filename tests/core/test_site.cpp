#include <cbostm/core/error.hpp>
#include <cbostm/match/site.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>

namespace {

using cbostm::test::TempDir;

const char* kValidSite = R"(robots:
  r1: { sensor: { xyz: [0.15, 0.0, 1.05], rpy: [-90, 0, -90] } }
  r2: { sensor: { xyz: [0.12, 0.01, 1.02], rpy: [-90, 0, -90] } }
objects:
  - id: door_101
    model: door
    area: { center: [4.0, 2.0, 1.05], size: [1.3, 1.3, 2.1], rpy: [0, 0, 90] }
    grid: [7, 5, 10]
    labels: [closed, open_22.5, open_45, open_67.5, open_90]
    min_points: 2
    reject_below: auto
    on_reject: unknown
  - id: ext_1
    model: extinguisher
    area: { center: [1.0, -2.0, 0.8], size: [0.6, 0.5, 1.0] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
    reject_below: 0.9
    on_reject: obstructed
    score: jaccard
)";

// The message of the error that loading `text` raises.
std::string load_error(const std::string& text) {
  TempDir dir;
  const auto path = dir.write("site.yaml", text);
  try {
    (void)cbostm::load_site(path);
  } catch (const cbostm::Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Site, LoadsTheDocumentedSchema) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kValidSite));
  ASSERT_EQ(site.objects.size(), 2U);
  ASSERT_EQ(site.robots.size(), 2U);
  const auto& door = site.object("door_101");
  EXPECT_EQ(door.model, "door");
  EXPECT_EQ(door.grid, (cbostm::GridShape{7, 5, 10}));
  EXPECT_EQ(door.labels.size(), 5U);
  EXPECT_EQ(door.min_points, 2U);
  EXPECT_EQ(door.reject_below.kind, cbostm::RejectRule::Kind::automatic);
  EXPECT_DOUBLE_EQ(door.area.rpy_deg.z(), 90.0);
  EXPECT_EQ(door.line, 5);
  const auto& ext = site.object("ext_1");
  EXPECT_EQ(ext.reject_below.kind, cbostm::RejectRule::Kind::fixed);
  EXPECT_DOUBLE_EQ(ext.reject_below.threshold, 0.9);
  EXPECT_EQ(ext.on_reject, "obstructed");
  EXPECT_EQ(ext.scoring, cbostm::Scoring::jaccard);
  EXPECT_EQ(door.scoring, cbostm::Scoring::automatic);  // no `score:`: chosen from the templates
  EXPECT_EQ(ext.area.rpy_deg, Eigen::Vector3d::Zero());
  // rpy [-90, 0, -90] puts the optical z axis (forward) along the base's x axis.
  const Eigen::Isometry3d R_T_S = site.robot("r1").R_T_S;
  EXPECT_TRUE((R_T_S.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((R_T_S.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(Site, ErrorsNameFileLineAndKey) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"    min_points: 2", "    min_pionts: 2", ":10: min_pionts: unknown key"},
      {"    model: door\n", "", "model: missing"},
      {"grid: [7, 5, 10]\n    labels: [closed", "grid: [7, 5]\n    labels: [closed", ":8: grid: expected [nx, ny, nz]"},
      {"grid: [7, 5, 10]\n    labels: [closed", "grid: [7, 0, 10]\n    labels: [closed", ":8: grid: each count"},
      {"size: [1.3, 1.3, 2.1]", "size: [1.3, -1, 2.1]", ":7: area.size"},
      {"center: [4.0, 2.0, 1.05]", "center: [4.0, two, 1.05]", ":7: center: expected a number, found 'two'"},
      {"reject_below: 0.9", "reject_below: 1.5", ":18: reject_below: 1.5 is outside [0, 1]"},
      {"on_reject: obstructed", "on_reject: blocked", ":19: on_reject: 'blocked' is not one of the labels"},
      {"score: jaccard", "score: hamming", ":20: score: 'hamming' is not auto, agreement, jaccard or discriminative"},
      {"id: ext_1", "id: door_101", "object 'door_101' is defined twice"},
      {"labels: [present, missing, obstructed]", "labels: [present, present]", "label 'present' appears twice"},
      {"labels: [present, missing, obstructed]", "labels: present", ":17: labels: expected a non-empty list"},
      {"id: ext_1", "id: ext/1", "'ext/1' is not a valid name"},
      {"rpy: [-90, 0, -90] } }\n  r2", "rpy: [-90, 0] } }\n  r2", ":2: rpy: expected a list of 3 numbers"},
      {"    grid: [7, 5, 10]\n    labels: [closed", "    grid: [7, 5, 10\n    labels: [closed", "YAML syntax"},
  };
  for (const auto& c : cases) {
    const std::string msg = load_error(replaced(kValidSite, c.from, c.to));
    EXPECT_NE(msg.find("site.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << msg;
  }
}

TEST(Site, HingeAnglesNameLabelsAndPickTheNearest) {
  TempDir dir;
  const std::string hinged = replaced(
      kValidSite, "    on_reject: unknown\n",
      "    on_reject: unknown\n    hinge: { point: [3.35, 2.0, 0], axis: [0, 0, 1], angles: { closed: 0, open_22.5: 22.5, "
      "open_45: 45, open_67.5: 67.5, open_90: 90 } }\n");
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", hinged));
  const auto& hinge = site.object("door_101").hinge;
  ASSERT_TRUE(hinge.has_value());
  ASSERT_EQ(hinge->angles.size(), 5U);
  EXPECT_EQ(hinge->angles[1], (std::pair<std::string, double>{"open_22.5", 22.5}));
  EXPECT_EQ(hinge->label_at(6.8), "closed");   // a door 6.8 deg ajar
  EXPECT_EQ(hinge->label_at(12.0), "open_22.5");
  EXPECT_EQ(hinge->label_at(-3.0), "closed");
  EXPECT_EQ(hinge->label_at(120.0), "open_90");
  EXPECT_FALSE(cbostm::Hinge{}.label_at(10.0).has_value());

  const std::string base = "hinge: { point: [3.35, 2.0, 0], axis: [0, 0, 1], angles: { closed: 0, open_90: 90 } }";
  const std::string with = replaced(kValidSite, "    on_reject: unknown\n", "    on_reject: unknown\n    " + base + "\n");
  struct Case {
    std::string to, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"angles: { closed: 0, ajar: 10 }", ":13: hinge.angles: 'ajar' is not one of the labels"},
           {"angles: { closed: 0 }", "hinge.angles: expected a map of two or more labels"},
           {"angles: [0, 90]", "hinge.angles: expected a map"},
           {"angles: { closed: 0, open_90: wide }", "hinge.angles: expected a number"},
           {"angels: { closed: 0, open_90: 90 }", "angels: unknown key"},
       }) {
    const std::string msg = load_error(replaced(with, "angles: { closed: 0, open_90: 90 }", c.to));
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << msg;
  }
}

TEST(Site, RejectBelowPerLabel) {
  TempDir dir;
  const std::string per_label = replaced(kValidSite, "reject_below: 0.9", "reject_below: { present: auto, missing: 0.8 }");
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", per_label));
  const cbostm::RejectRule& rule = site.object("ext_1").reject_below;
  EXPECT_EQ(rule.kind, cbostm::RejectRule::Kind::never);
  ASSERT_EQ(rule.per_label.size(), 2U);
  EXPECT_EQ(rule.per_label[0].label, "present");
  EXPECT_EQ(rule.per_label[0].kind, cbostm::RejectRule::Kind::automatic);
  EXPECT_EQ(rule.per_label[1].label, "missing");
  EXPECT_EQ(rule.per_label[1].kind, cbostm::RejectRule::Kind::fixed);
  EXPECT_DOUBLE_EQ(rule.per_label[1].threshold, 0.8);

  // `others`: the labels not listed, judged as `reject_below` alone would judge them.
  const cbostm::Site with_others = cbostm::load_site(
      dir.write("others.yaml", replaced(kValidSite, "reject_below: 0.9", "reject_below: { missing: auto, others: 0.7 }")));
  const cbostm::RejectRule& others = with_others.object("ext_1").reject_below;
  EXPECT_EQ(others.kind, cbostm::RejectRule::Kind::fixed);
  EXPECT_DOUBLE_EQ(others.threshold, 0.7);
  ASSERT_EQ(others.per_label.size(), 1U);
  EXPECT_EQ(others.per_label[0].label, "missing");
  // A label that is called `others` would be ambiguous.
  const std::string named_others = replaced(replaced(kValidSite, "reject_below: 0.9", "reject_below: { others: auto }"),
                                            "labels: [present, missing, obstructed]",
                                            "labels: [present, others, obstructed]");
  EXPECT_NE(load_error(named_others).find("'others' is both a label and the key"), std::string::npos)
      << load_error(named_others);

  struct Case {
    std::string to, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"reject_below: { gone: auto }", ":18: reject_below: 'gone' is not one of the labels"},
           {"reject_below: { present: 1.2 }", ":18: reject_below.present: 1.2 is outside [0, 1]"},
           {"reject_below: { present: [0.9] }", ":18: reject_below.present: expected a number in [0, 1] or auto"},
           {"reject_below: { obstructed: auto }", "'obstructed' is the on_reject label"},
           {"reject_below: {}", ":18: reject_below: expected a map of labels"},
           {"reject_below: { others: auto }", ":18: reject_below: 'others' alone: write reject_below: auto"},
           {"reject_below: { missing: auto, others: 2 }", ":18: reject_below.others: 2 is outside [0, 1]"},
       }) {
    const std::string msg = load_error(replaced(kValidSite, "reject_below: 0.9", c.to));
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << msg;
  }
}

TEST(Site, EmptyOrMissingFileIsAnError) {
  EXPECT_NE(load_error("").find("empty"), std::string::npos);
  EXPECT_NE(load_error("objects: []\n").find("non-empty list"), std::string::npos);
  EXPECT_THROW((void)cbostm::load_site("/nonexistent/site.yaml"), cbostm::Error);
}

TEST(Site, UnknownObjectAndRobotListTheKnownOnes) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kValidSite));
  try {
    (void)site.object("door_102");
    FAIL();
  } catch (const cbostm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("door_101, ext_1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)site.robot("r9"), cbostm::Error);
}

TEST(Site, FingerprintFollowsAreaGridAndMinPoints) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kValidSite));
  cbostm::ObjectSpec door = site.object("door_101");
  const std::string base = cbostm::area_fingerprint(door);
  EXPECT_EQ(base.size(), 16U);
  door.labels.push_back("open_100");  // labels do not change what a signature means
  EXPECT_EQ(cbostm::area_fingerprint(door), base);
  door.area.center.x() += 1e-6;  // below the quantisation
  EXPECT_EQ(cbostm::area_fingerprint(door), base);
  door.area.center.x() += 0.01;
  EXPECT_NE(cbostm::area_fingerprint(door), base);
  door = site.object("door_101");
  door.grid.nz = 11;
  EXPECT_NE(cbostm::area_fingerprint(door), base);
  door = site.object("door_101");
  door.min_points = 3;
  EXPECT_NE(cbostm::area_fingerprint(door), base);
}

}  // namespace

namespace {

TEST(Site, ExpectationsAndStates) {
  cbostm::test::TempDir dir;
  const auto path = dir.write("site.yaml", R"(objects:
  - id: door_1
    model: door
    area: { center: [0, 0, 1], size: [1, 1, 2] }
    grid: [7, 5, 10]
    labels: [closed, open_45, open_90]
    states: { open_45: open, open_90: open }
    expect:
      state: closed
      during: ["20:00-07:00", "12:00-12:30"]
      position_tolerance: 0.10
      rotation_tolerance: 10
      confirm: 3
)");
  const auto site = cbostm::load_site(path);
  const auto& d = site.objects[0];
  EXPECT_EQ(d.state_of("open_45"), "open");
  EXPECT_EQ(d.state_of("closed"), "closed");
  ASSERT_TRUE(d.expect.has_value());
  EXPECT_EQ(d.expect->states, std::vector<std::string>{"closed"});
  ASSERT_EQ(d.expect->during.size(), 2U);
  EXPECT_TRUE(d.expect->during[0].contains(23 * 60));
  EXPECT_TRUE(d.expect->during[0].contains(6 * 60 + 59));
  EXPECT_FALSE(d.expect->during[0].contains(7 * 60));
  EXPECT_FALSE(d.expect->during[0].contains(12 * 60));
  EXPECT_TRUE(d.expect->during[1].contains(12 * 60 + 10));
  EXPECT_DOUBLE_EQ(*d.expect->position_tolerance, 0.10);
  EXPECT_EQ(d.expect->confirm, 3);

  std::string text = R"(objects:
  - id: door_1
    model: door
    area: { center: [0, 0, 1], size: [1, 1, 2] }
    grid: [7, 5, 10]
    labels: [closed, open_45]
    expect: { state: ajar, during: "25:00-07:00" }
)";
  try {
    (void)cbostm::load_site(dir.write("bad.yaml", text));
    FAIL();
  } catch (const cbostm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:7: expect.state: 'ajar' is not a state"), std::string::npos) << e.what();
  }
  text.replace(text.find("ajar"), 4, "open_45");
  try {
    (void)cbostm::load_site(dir.write("bad.yaml", text));
    FAIL();
  } catch (const cbostm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("during: '25:00-07:00' is not a time window"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST(Site, PoseSearchOptions) {
  TempDir dir;
  const std::string with_pose = replaced(kValidSite, "    score: jaccard\n",
                                         "    score: jaccard\n    pose: { search: yaw, viewpoint: false, min_fitness: 0.4 }\n");
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", with_pose));
  const auto& ext = site.object("ext_1");
  EXPECT_EQ(ext.pose.search, cbostm::PoseSpec::Search::yaw);
  EXPECT_FALSE(ext.pose.viewpoint);
  ASSERT_TRUE(ext.pose.min_fitness.has_value());
  EXPECT_DOUBLE_EQ(*ext.pose.min_fitness, 0.4);
  const auto& door = site.object("door_101");  // absent: the defaults
  EXPECT_EQ(door.pose.search, cbostm::PoseSpec::Search::full);
  EXPECT_TRUE(door.pose.viewpoint);
  EXPECT_FALSE(door.pose.min_fitness.has_value());

  for (const auto& [bad, expect] : std::vector<std::pair<std::string, std::string>>{
           {"pose: { search: spiral }", ":21: pose.search: 'spiral' is not full, yaw or nearby"},
           {"pose: { viewpoint: no }", ":21: viewpoint: expected true or false, found 'no'"},
           {"pose: { min_fitness: 1.5 }", ":21: pose.min_fitness: 1.5 is outside [0, 1]"},
       }) {
    const std::string msg = load_error(replaced(kValidSite, "    score: jaccard\n", "    score: jaccard\n    " + bad + "\n"));
    EXPECT_NE(msg.find(expect), std::string::npos) << "expected '" << expect << "' in: " << msg;
  }
  EXPECT_NE(load_error(replaced(kValidSite, "    score: jaccard\n", "    score: jaccard\n    pose: { serch: yaw }\n"))
                .find("serch: unknown key"),
            std::string::npos);
}

}  // namespace
