// The one-frame API says what is wrong (an error, or a status the caller must look at), never an
// empty answer, and in words of the library: files, keys and lines, no command-line options.
#include <cbostm/core/error.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/match/recorder.hpp>

#include "temp_dir.hpp"
#include "test_frames.hpp"

#include <gtest/gtest.h>

namespace {

using cbostm::test::Box;
using cbostm::test::TempDir;

const char* kSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.85, 0.0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
    on_reject: obstructed
)";

cbostm::Frame frame_of(bool present, std::uint64_t seed) {
  std::vector<Box> boxes = {{{3.0, -3.0, 0.0}, {3.1, 3.0, 3.0}}, {{-1, -3, -0.1}, {4, 3, 0.0}}};
  if (present) boxes.push_back({{2.84, -0.08, 0.45}, {3.0, 0.08, 1.05}});
  return cbostm::test::render_boxes(boxes, cbostm::test::look_at({0.8, 0.1, 1.0}, {3.0, 0.1, 0.8}), {}, seed);
}

// Messages are the library's: they name files and objects, never a flag or a subcommand.
void expect_library_words(const std::string& message) {
  EXPECT_EQ(message.find("--"), std::string::npos) << message;
  EXPECT_EQ(message.find("cboscan"), std::string::npos) << message;
}

TEST(Inspector, AnEmptyOrMissingStoreIsAStatusNamingIt) {
  const TempDir dir;
  const auto site = dir.write("site.yaml", kSite);
  for (const auto& store : {dir / "missing", dir / "empty"}) {
    if (store.filename() == "empty") std::filesystem::create_directories(store);
    const cbostm::Inspector inspector(site, store);
    const cbostm::FrameInspection r = inspector.inspect(frame_of(true, 1));
    EXPECT_EQ(r.status, cbostm::FrameInspection::Status::no_templates);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(r.objects.empty());
    EXPECT_NE(r.message.find(store.string()), std::string::npos) << r.message;
    expect_library_words(r.message);
  }
}

class InspectorWithTemplates : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = cbostm::load_site(dir_.write("site.yaml", kSite));
    std::vector<cbostm::Template> templates;
    for (std::uint64_t i = 0; i < 4; ++i)
      for (const bool present : {true, false}) {
        const auto f = frame_of(present, 10 + i + (present ? 0 : 50));
        templates.push_back(
            cbostm::record_template(f, f.W_T_S, site_.objects[0], present ? "present" : "missing", "", ""));
      }
    inspector_.emplace(site_, std::move(templates));
  }
  TempDir dir_;
  cbostm::Site site_;
  std::optional<cbostm::Inspector> inspector_;
};

TEST_F(InspectorWithTemplates, AnswersWhatTheFrameShows) {
  const cbostm::FrameInspection r = inspector_->inspect(frame_of(true, 7));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.objects.size(), 1U);
  EXPECT_EQ(r.objects[0].object_id(), "ext_1");
  EXPECT_EQ(r.objects[0].label, "present");
  EXPECT_EQ(r.objects[0].state, "present");
  EXPECT_EQ(r.objects[0].pose_status, cbostm::PoseStatus::no_reference);  // no template keeps a reference
  EXPECT_FALSE(r.objects[0].pose.has_value());
}

// The per-frame answer a stream publishes: its objects as classify --json has them, one line.
TEST_F(InspectorWithTemplates, AFramesAnswerIsOneJsonLineWithItsObjects) {
  const cbostm::FrameInspection r = inspector_->inspect(frame_of(true, 7));
  ASSERT_TRUE(r.ok()) << r.message;
  const std::string json =
      cbostm::frame_answer_json({"/camera/points@12.000000001", 12.000000001, "processed", "", 3.5, r.objects});
  EXPECT_EQ(json.find('\n'), std::string::npos) << json;
  EXPECT_EQ(json.rfind("{\"source\":\"/camera/points@12.000000001\",\"stamp\":12.000000001,\"status\":\"processed\","
                       "\"latency_ms\":3.5,\"objects\":[",
                       0),
            0U)
      << json;
  EXPECT_NE(json.find(cbostm::inspection_json(r.objects[0], "/camera/points@12.000000001")), std::string::npos) << json;
  // Skipped: the reason, escaped, and no objects.
  const std::vector<cbostm::ObjectInspection> none;
  const std::string skipped = cbostm::frame_answer_json({"t@1", std::nullopt, "skipped", "no \"z\"\n", std::nullopt, none});
  EXPECT_EQ(skipped, R"({"source":"t@1","stamp":null,"status":"skipped","reason":"no \"z\"\n","objects":[]})");
}

TEST_F(InspectorWithTemplates, AnObjectTheSiteDoesNotKnowThrowsNamingTheSite) {
  cbostm::InspectOptions only;
  only.object = "ext_9";
  try {
    (void)inspector_->inspect(frame_of(true, 7), only);
    FAIL() << "no error";
  } catch (const cbostm::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ext_9"), std::string::npos) << m;
    EXPECT_NE(m.find("site.yaml"), std::string::npos) << m;
    expect_library_words(m);
  }
}

TEST_F(InspectorWithTemplates, AFrameThatShowsNoAreaIsAStatus) {
  cbostm::Frame away = frame_of(true, 7);
  away.W_T_S = cbostm::test::look_at({0.8, 0.1, 1.0}, {-3.0, 0.1, 0.8});  // the camera turned round
  away.width = static_cast<std::uint32_t>(away.points.size());  // unorganised: no view cone to go by
  away.height = 1;
  away.source = "away.pcd";
  const cbostm::FrameInspection r = inspector_->inspect(away);
  EXPECT_EQ(r.status, cbostm::FrameInspection::Status::nothing_in_view);
  EXPECT_TRUE(r.objects.empty());
  EXPECT_NE(r.message.find("away.pcd"), std::string::npos) << r.message;
  expect_library_words(r.message);
}

TEST_F(InspectorWithTemplates, AViewWithoutASensorPoseNeedsOneGiven) {
  const cbostm::Frame f = frame_of(true, 7);
  const cbostm::FrameView bare(f.points.data(), f.width, f.height, {});
  EXPECT_THROW((void)inspector_->inspect(bare), cbostm::Error);
  const cbostm::FrameInspection r = inspector_->inspect(bare, f.W_T_S);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.objects[0].label, "present");
}

}  // namespace
