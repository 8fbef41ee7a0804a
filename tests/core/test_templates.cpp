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

cbostm::Template make_template(const cbostm::ObjectSpec& o, const std::string& label, std::uint64_t pattern) {
  cbostm::Template t;
  t.object_id = o.id;
  t.label = label;
  t.robot = "r1";
  t.grid = o.grid;
  t.fingerprint = cbostm::area_fingerprint(o);
  t.source = "train/ext_1/" + label + "/r1_000001.pcd";
  t.recorded_at = "2026-12-12T16:40:00Z";
  t.points = 1234;
  t.bits = cbostm::Signature(o.grid.cells());
  for (std::size_t i = 0; i < t.bits.size(); ++i) t.bits.set(i, (pattern >> (i % 61)) & 1U);
  return t;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Templates, FileRoundTripsAndIsReadable) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  const auto t = make_template(site.objects[0], "present", 0x5a5a5a5a12345ULL);
  cbostm::write_template_file(dir / "t.yaml", t);
  const auto back = cbostm::read_template_file(dir / "t.yaml");
  EXPECT_EQ(back.bits, t.bits);
  EXPECT_EQ(back.object_id, "ext_1");
  EXPECT_EQ(back.label, "present");
  EXPECT_EQ(back.robot, "r1");
  EXPECT_EQ(back.grid, t.grid);
  EXPECT_EQ(back.fingerprint, t.fingerprint);
  EXPECT_EQ(back.points, 1234U);
  // Human-readable: one quoted line per z layer of five 7-digit rows.
  const std::string text = slurp(dir / "t.yaml");
  EXPECT_NE(text.find("grid: [7, 5, 10]"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 24);
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temp file left: " << e.path();
}

TEST(Templates, DamagedFilesAreRefusedWithFileAndLine) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  cbostm::write_template_file(dir / "t.yaml", make_template(site.objects[0], "present", 77));
  const std::string good = slurp(dir / "t.yaml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return dir.write("bad.yaml", s);
  };
  auto msg = error_of([&] { (void)cbostm::read_template_file(with("bits:\n", "bits: [\n")); });
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  // A flipped bit in the body no longer agrees with the count in the header.
  const auto layer = good.find("  - \"") + 5;
  std::string flipped = good;
  flipped[layer] = flipped[layer] == '0' ? '1' : '0';
  dir.write("bad.yaml", flipped);
  msg = error_of([&] { (void)cbostm::read_template_file(dir / "bad.yaml"); });
  EXPECT_NE(msg.find("occupied"), std::string::npos) << msg;
  msg = error_of([&] { (void)cbostm::read_template_file(with("0", "2")); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  msg = error_of([&] { (void)cbostm::read_template_file(with("format: cbostm-template/3", "format: other/9")); });
  EXPECT_NE(msg.find("format"), std::string::npos) << msg;
  msg = error_of([&] { (void)cbostm::read_template_file(with("grid: [7, 5, 10]", "grid: [7, 5, 9]")); });
  EXPECT_NE(msg.find("expected 9 layers"), std::string::npos) << msg;
  msg = error_of([&] { (void)cbostm::read_template_file(dir.write("cut.yaml", good.substr(0, good.size() / 2))); });
  EXPECT_NE(msg.find("cut.yaml"), std::string::npos) << msg;
}

TEST(Templates, ShiftedReadsRoundTripAndAreChecked) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  auto t = make_template(site.objects[0], "present", 0x5a5a5a5a12345ULL);
  for (std::uint64_t k = 1; k < cbostm::search_shifts().size(); ++k)
    t.shifted.push_back(make_template(site.objects[0], "present", 0x9e3779b97f4a7c15ULL * k).bits);
  cbostm::write_template_file(dir / "t.yaml", t);
  const auto back = cbostm::read_template_file(dir / "t.yaml");
  ASSERT_EQ(back.shifted.size(), 8U);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(back.shifted[i], t.shifted[i]) << i;

  const std::string good = slurp(dir / "t.yaml");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return dir.write("bad.yaml", s);
  };
  auto msg = error_of([&] { (void)cbostm::read_template_file(with("shift: [0, -1]", "shift: [0, 1]")); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("shifted.shift: entry 2 must be [0, -1]"), std::string::npos) << msg;
  // One entry cut off: the file is refused, not read with seven.
  const std::size_t last = good.rfind("  - shift:");
  msg = error_of([&] { (void)cbostm::read_template_file(dir.write("short.yaml", good.substr(0, last))); });
  EXPECT_NE(msg.find("short.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("shifted: expected the 8 shifts"), std::string::npos) << msg;
  t.shifted.pop_back();
  EXPECT_THROW(cbostm::write_template_file(dir / "seven.yaml", t), cbostm::Error);
}

TEST(Templates, AnotherGridOrAreaIsRefusedNotCompared) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  const auto& o = site.objects[0];
  auto t = make_template(o, "present", 5);
  t.grid = {8, 5, 10};
  t.bits = cbostm::Signature(t.grid.cells());
  std::string msg = error_of([&] { cbostm::check_template_against(t, o, site.path); });
  EXPECT_NE(msg.find("recorded on a 8x5x10 grid"), std::string::npos) << msg;
  t = make_template(o, "present", 5);
  t.fingerprint = "0000000000000000";
  msg = error_of([&] { cbostm::check_template_against(t, o, site.path); });
  EXPECT_NE(msg.find("changed"), std::string::npos) << msg;
  t = make_template(o, "open", 5);
  msg = error_of([&] { cbostm::check_template_against(t, o, site.path); });
  EXPECT_NE(msg.find("'open' is not a label"), std::string::npos) << msg;
}

TEST(Templates, StoreSeesNewFilesAndRefusesBadOnes) {
  TempDir dir;
  const cbostm::Site site = cbostm::load_site(dir.write("site.yaml", kSite));
  cbostm::TemplateStore store(dir / "templates");
  EXPECT_TRUE(store.refresh(site));  // a missing store is empty, not an error
  EXPECT_TRUE(store.all().empty());
  const auto first = store.add(make_template(site.objects[0], "present", 1));
  EXPECT_TRUE(store.refresh(site));
  EXPECT_EQ(store.for_object("ext_1").size(), 1U);
  EXPECT_FALSE(store.refresh(site));  // nothing changed: no reload
  (void)store.add(make_template(site.objects[0], "missing", 2));
  EXPECT_TRUE(store.refresh(site));
  EXPECT_EQ(store.all().size(), 2U);

  // A template recorded before the area moved is refused with its file named.
  auto moved = make_template(site.objects[0], "present", 3);
  moved.fingerprint = "ffffffffffffffff";
  cbostm::write_template_file(dir / "templates/ext_1/old.yaml", moved);
  const std::string msg = error_of([&] { store.refresh(site); });
  EXPECT_NE(msg.find("old.yaml"), std::string::npos) << msg;

  // The lenient store of a long run skips it and says why.
  cbostm::TemplateStore lenient(dir / "templates", cbostm::TemplateStore::OnBadFile::skip);
  EXPECT_TRUE(lenient.refresh(site));
  EXPECT_EQ(lenient.all().size(), 2U);
  ASSERT_EQ(lenient.problems().size(), 1U);
  EXPECT_NE(lenient.problems()[0].find("old.yaml"), std::string::npos);
  std::filesystem::remove(first);
  EXPECT_TRUE(lenient.refresh(site));
  EXPECT_EQ(lenient.all().size(), 1U);
}

}  // namespace
