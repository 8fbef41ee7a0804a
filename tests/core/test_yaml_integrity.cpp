// Site files and templates that a careless edit or a damaged disk changed: a key given twice, a
// flipped bit with its count fixed up, a count deleted, a grid too large, a huge value quoted.
#include <cbostm/core/error.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include "error_of.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace {

using cbostm::test::error_of;
using cbostm::test::TempDir;

const char* kSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [2.8, 0.0, 0.8], size: [0.6, 0.5, 1.0] }
    grid: [7, 5, 10]
    labels: [present, missing, obstructed]
)";

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(YamlIntegrity, ASiteKeyGivenTwiceIsRefusedWithItsLine) {
  TempDir dir;
  const std::string site = kSite;
  auto msg = error_of([&] { (void)cbostm::load_site(dir.write("a.yaml", site + "objects:\n  - id: other\n")); });
  EXPECT_TRUE(has(msg, "a.yaml:7: objects: key given twice in one map (first on line 1)")) << msg;
  msg = error_of([&] { (void)cbostm::load_site(dir.write("b.yaml", site + "    grid: [2, 2, 2]\n")); });
  EXPECT_TRUE(has(msg, "b.yaml:7: grid: key given twice")) << msg;
  msg = error_of([&] {
    (void)cbostm::load_site(dir.write("c.yaml", replaced(site, "    model:", "    id: ext_2\n    model:")));
  });
  EXPECT_TRUE(has(msg, "c.yaml:3: id: key given twice in one map (first on line 2)")) << msg;
  msg = error_of([&] {
    (void)cbostm::load_site(dir.write("d.yaml", replaced(site, "size: [0.6, 0.5, 1.0]", "size: [1, 1, 1], size: [2, 2, 2]")));
  });
  EXPECT_TRUE(has(msg, "d.yaml:4: size: key given twice")) << msg;
}

TEST(YamlIntegrity, OneGridLimitWhateverShiftSearchSays) {
  TempDir dir;
  const std::string big = replaced(kSite, "grid: [7, 5, 10]", "grid: [1024, 1024, 4]");
  for (const std::string extra : {"", "    shift_search: true\n", "    shift_search: false\n"}) {
    const auto msg = error_of([&] { (void)cbostm::load_site(dir.write("big.yaml", big + extra)); });
    EXPECT_TRUE(has(msg, "big.yaml:5: grid: 4194304 cells; at most 1048576")) << extra << msg;
  }
  EXPECT_EQ(error_of([&] {
              (void)cbostm::load_site(dir.write("ok.yaml", replaced(kSite, "grid: [7, 5, 10]", "grid: [1024, 1024, 1]")));
            }),
            "(no error)");
}

TEST(YamlIntegrity, AHugeValueIsQuotedShort) {
  TempDir dir;
  const std::string huge(3'000'000, '7');
  const auto msg = error_of([&] {
    (void)cbostm::load_site(dir.write("huge.yaml", replaced(kSite, "grid: [7, 5, 10]", "grid: [7, 5, 1" + huge + "x]")));
  });
  EXPECT_TRUE(has(msg, "huge.yaml:5: grid: expected a whole number, found '1777")) << msg.substr(0, 300);
  EXPECT_TRUE(has(msg, "\u2026 (3000002 bytes)")) << msg.substr(0, 300);
  EXPECT_LT(msg.size(), 300u);
}

class TemplateIntegrity : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = cbostm::load_site(dir_.write("site.yaml", kSite));
    cbostm::Template t;
    const cbostm::ObjectSpec& o = site_.objects[0];
    t.object_id = o.id;
    t.label = "present";
    t.grid = o.grid;
    t.fingerprint = cbostm::area_fingerprint(o);
    t.bits = cbostm::Signature(o.grid.cells());
    for (std::size_t i = 0; i < t.bits.size(); i += 3) t.bits.set(i);
    cbostm::write_template_file(dir_ / "t.yaml", t);
    good_ = slurp(dir_ / "t.yaml");
    occupied_ = t.bits.count();
  }
  std::string read_error(const std::string& text) {
    return error_of([&] { (void)cbostm::read_template_file(dir_.write("bad.yaml", text)); });
  }
  TempDir dir_;
  cbostm::Site site_;
  std::string good_;
  std::size_t occupied_ = 0;
};

TEST_F(TemplateIntegrity, WrittenWithAChecksumThatReadsBack) {
  EXPECT_TRUE(has(good_, "format: cbostm-template/3\n")) << good_;
  EXPECT_TRUE(has(good_, "checksum: \"fnv1a64:")) << good_;
  EXPECT_EQ(read_error(good_), "(no error)");
}

TEST_F(TemplateIntegrity, AFlippedBitWithItsCountFixedUpIsRefused) {
  std::string text = good_;
  const auto layer = text.find("  - \"") + 5;
  ASSERT_EQ(text[layer], '1');
  text[layer] = '0';
  text = replaced(text, "occupied: " + std::to_string(occupied_), "occupied: " + std::to_string(occupied_ - 1));
  const auto msg = read_error(text);
  EXPECT_TRUE(has(msg, "bad.yaml:") && has(msg, "checksum:") && has(msg, "damaged or edited; re-record it")) << msg;
}

TEST_F(TemplateIntegrity, ADeletedCountOrChecksumIsRefused) {
  auto msg = read_error(replaced(good_, "occupied: " + std::to_string(occupied_) + "\n", ""));
  EXPECT_TRUE(has(msg, "bad.yaml:2: occupied: missing (required)")) << msg;
  const auto from = good_.find("checksum:");
  msg = read_error(good_.substr(0, from) + good_.substr(good_.find('\n', from) + 1));
  EXPECT_TRUE(has(msg, "bad.yaml:2: checksum: missing (required)")) << msg;
}

TEST_F(TemplateIntegrity, AKeyGivenTwiceIsRefused) {
  const std::string bits = good_.substr(good_.find("bits:\n"));
  const auto msg = read_error(good_ + bits);
  EXPECT_TRUE(has(msg, "bad.yaml:") && has(msg, "bits: key given twice in one map")) << msg;
}

TEST_F(TemplateIntegrity, Version1FilesWithoutAChecksumStillLoad) {
  const auto from = good_.find("checksum:");
  std::string v1 = good_.substr(0, from) + good_.substr(good_.find('\n', from) + 1);
  v1 = replaced(v1, "cbostm-template/3", "cbostm-template/1");
  EXPECT_EQ(read_error(v1), "(no error)");
  // but not a version 2 file relabelled as version 1 to dodge its checksum
  EXPECT_TRUE(has(read_error(replaced(good_, "cbostm-template/3", "cbostm-template/1")), "checksum:"));
}

}  // namespace
